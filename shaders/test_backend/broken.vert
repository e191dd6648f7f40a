#version 450
// test_backend: a shader that must not compile (error reporting test).
layout(location = 0) in vec2 a_pos;

void main()
{
	gl_Position = vec4(a_pos, 0.0, 1.0) * undeclared_value;
}

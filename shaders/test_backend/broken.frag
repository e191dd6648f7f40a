#version 450
// test_backend: the fragment half of the broken program (valid on its own).
layout(location = 0) out vec4 frag;

void main()
{
	frag = vec4(1.0);
}

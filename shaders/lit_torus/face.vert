#version 450
// lit_torus, pass 1: a quad filling the cube face +X, its corners coloured.
// C twin: techniques/lit_torus.c, face_vs().
layout(location = 0) in vec2 a_pos;
layout(location = 2) in vec3 a_color;
layout(location = 0) out vec3 v_color;

void main()
{
	v_color = a_color;
	gl_Position = vec4(a_pos, 0.0, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

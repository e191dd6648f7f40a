#version 450
// lit_torus, pass 1: the interpolated corner colours. C twin:
// techniques/lit_torus.c, face_fs().
layout(location = 0) in vec3 v_color;
layout(location = 0) out vec4 frag;

void main()
{
	frag = vec4(v_color, 1.0);
}

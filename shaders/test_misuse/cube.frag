#version 450
// test_misuse: a cube lookup towards +X, scaled and offset by the block's colours.
layout(std140, binding = 0) uniform Params {
	vec4 color_mul;
	vec4 color_add;
	vec4 xform;
	vec4 depth;
};
layout(binding = 1) uniform samplerCube cube;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 frag;

void main()
{
	frag = texture(cube, vec3(1.0, v_uv * 2.0 - 1.0)) * color_mul + color_add;
}

#version 450
// test_backend: one 2D lookup, scaled and offset by the block's colours.
layout(std140, binding = 0) uniform Params {
	vec4 color_mul;
	vec4 color_add;
	vec4 xform;
	vec4 depth;
};
layout(binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 frag;

void main()
{
	frag = texture(tex, v_uv) * color_mul + color_add;
}

#version 450
// test_misuse: a sampler at binding 5, past render.h's texture units 1..4
// (TB_MAX_TEXTURES): the program must be refused on every backend.
layout(std140, binding = 0) uniform Params {
	vec4 color_mul;
	vec4 color_add;
	vec4 xform;
	vec4 depth;
};
layout(binding = 1) uniform sampler2D tex;
layout(binding = 5) uniform sampler2D extra;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 frag;

void main()
{
	frag = (texture(tex, v_uv) + texture(extra, v_uv)) * color_mul + color_add;
}

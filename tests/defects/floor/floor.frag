#version 450
// Planted defects for the negative controls (tests/test_negative.c): the
// floor shader (shaders/floor/floor.frag, as filters draws it) broken one
// way at a time, chosen with --define.
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	float shader_bias;
};
layout(binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 frag;

void main()
{
#if defined(TB_DEFECT_NEAREST)
	// NEAREST where LINEAR was asked (level 0, repeat wrap).
	ivec2 size = textureSize(tex, 0);
	frag = texelFetch(tex, ivec2(fract(v_uv) * vec2(size)), 0);
#elif defined(TB_DEFECT_NO_MIPMAPS)
	// Mipmaps ignored: always level 0.
	frag = textureLod(tex, v_uv, 0.0);
#elif defined(TB_DEFECT_WRONG_LEVEL)
	// The wrong level: one level too coarse.
	frag = texture(tex, v_uv, shader_bias + 1.0);
#elif defined(TB_DEFECT_CLAMP)
	// Clamp where the sampler asks to repeat.
	frag = texture(tex, clamp(v_uv, 0.0, 1.0), shader_bias);
#else
#error "define one of TB_DEFECT_NEAREST, TB_DEFECT_NO_MIPMAPS, TB_DEFECT_WRONG_LEVEL, TB_DEFECT_CLAMP"
#endif
}

#version 450
// Planted defect for the negative controls (tests/test_negative.c): the
// texenv shader with wrong formulas under --define TB_DEFECT_TEXENV_FORMULA
// (without it, the clean shader): DECAL with As and 1 - As swapped,
// MODULATE without the fragment colour (Cs only); the other modes right.
layout(std140, binding = 0) uniform Params {
	vec4 env_color;
	int mode;
	int rgba;
};
layout(binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 1) in vec4 v_color;
layout(location = 0) out vec4 frag;

const int REPLACE = 1, MODULATE = 2, DECAL = 3, BLEND = 4;

void main()
{
	vec4 s = texture(tex, v_uv);
	vec4 p = v_color;
	vec3 c;
	float a;
	if (mode == REPLACE) {
		c = s.rgb;
		a = rgba != 0 ? s.a : p.a;
	} else if (mode == DECAL) {
#ifdef TB_DEFECT_TEXENV_FORMULA
		c = rgba != 0 ? p.rgb * s.a + s.rgb * (1.0 - s.a) : s.rgb; // As and 1 - As swapped
#else
		c = rgba != 0 ? p.rgb * (1.0 - s.a) + s.rgb * s.a : s.rgb;
#endif
		a = p.a;
	} else if (mode == BLEND) {
		c = p.rgb * (1.0 - s.rgb) + env_color.rgb * s.rgb;
		a = rgba != 0 ? p.a * s.a : p.a;
	} else { // MODULATE
#ifdef TB_DEFECT_TEXENV_FORMULA
		c = s.rgb; // Cs only: the fragment colour ignored
#else
		c = p.rgb * s.rgb;
#endif
		a = rgba != 0 ? p.a * s.a : p.a;
	}
	frag = vec4(c, a);
}

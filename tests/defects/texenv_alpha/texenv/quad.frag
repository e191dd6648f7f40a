#version 450
// Planted defect for tests/texenv_rgb_alpha.sh: shaders/texenv/quad.frag
// as it is, except that under --define TB_DEFECT_RGB_STORED_ALPHA an RGB
// texture's sampled alpha is replaced by the alpha that was uploaded into
// it (techniques/texenv.c, rgb_alpha()), filtered LINEAR with CLAMP_TO_EDGE
// as the technique samples it: a device that ignores the RGB format. Without
// the define it is the clean shader (the control of the control).
layout(std140, binding = 0) uniform Params {
	vec4 env_color;
	int mode;
	int rgba;
};
layout(binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 v_uv;
layout(location = 1) in vec4 v_color;
layout(location = 0) out vec4 frag;

#ifdef TB_DEFECT_RGB_STORED_ALPHA
float stored(ivec2 ij, ivec2 size)
{
	ij = clamp(ij, ivec2(0), size - 1);
	return float((ij.x + 2 * ij.y) % 5 * 32) / 255.0;
}

float stored_alpha(vec2 uv)
{
	ivec2 size = textureSize(tex, 0);
	vec2 u = uv * vec2(size) - 0.5;
	ivec2 i = ivec2(floor(u));
	vec2 f = u - floor(u);
	return mix(mix(stored(i, size), stored(i + ivec2(1, 0), size), f.x),
		   mix(stored(i + ivec2(0, 1), size), stored(i + ivec2(1, 1), size), f.x), f.y);
}
#endif

const int REPLACE = 1, MODULATE = 2, DECAL = 3, BLEND = 4;

void main()
{
	vec4 s = texture(tex, v_uv);
	vec4 p = v_color;
#ifdef TB_DEFECT_RGB_STORED_ALPHA
	if (rgba == 0)
		s.a = stored_alpha(v_uv); // the stored alpha, not 1
#endif
	vec3 c;
	float a;
	// An RGB texture samples As = 1, and its rows are the RGBA rows at As = 1
	// (REPLACE's alpha apart): taken from the sampled alpha, so a device that
	// returns an RGB texture's stored alpha shows.
	if (mode == REPLACE) {
		c = s.rgb;
		a = rgba != 0 ? s.a : p.a * s.a; // RGB: Ap
	} else if (mode == DECAL) {
		c = p.rgb * (1.0 - s.a) + s.rgb * s.a; // RGB: Cs
		a = p.a;
	} else if (mode == BLEND) {
		c = p.rgb * (1.0 - s.rgb) + env_color.rgb * s.rgb;
		a = p.a * s.a; // RGB: Ap
	} else { // MODULATE
		c = p.rgb * s.rgb;
		a = p.a * s.a; // RGB: Ap
	}
	frag = vec4(c, a);
}

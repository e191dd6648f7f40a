#version 450
// texenv: the GL 1.x texture environment (compatibility profile 16.1, the
// table in SPEC.md) in GLSL; p = the fragment colour, s = the texture,
// c = the constant colour. C twin: techniques/texenv.c, quad_fs().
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

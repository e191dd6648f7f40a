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
	if (mode == REPLACE) {
		c = s.rgb;
		a = rgba != 0 ? s.a : p.a;
	} else if (mode == DECAL) {
		c = rgba != 0 ? p.rgb * (1.0 - s.a) + s.rgb * s.a : s.rgb;
		a = p.a;
	} else if (mode == BLEND) {
		c = p.rgb * (1.0 - s.rgb) + env_color.rgb * s.rgb;
		a = rgba != 0 ? p.a * s.a : p.a;
	} else { // MODULATE
		c = p.rgb * s.rgb;
		a = rgba != 0 ? p.a * s.a : p.a;
	}
	frag = vec4(c, a);
}

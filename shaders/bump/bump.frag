#version 450
// bump: I = Al Am + Dl Dm max(N.L, 0) + Sl Sm pow(max(R.E, 0), f), R =
// reflect(-L, N) (../shared/SPEC.md, "Phong lighting"), Am = Dm the base
// map (unit 1), Sm = 1, with N by RELIEF: 0 Gouraud (the factors from the
// vertices), 1 the mesh's, 2 the normal map's (unit 2, n = 2c - 1,
// renormalised), 3 from the height map (unit 3, red) by finite differences
// (TAPS 3: forward; 4: central; 5: Sobel, as four bilinear taps half a texel
// off each diagonal), 4 the normal map at the parallax-offset coordinate,
// 5 at the point a ray march of STEPS layers through the height field meets
// it (parallax occlusion; every lookup outside branches, so derivatives
// are defined). Tangent space unless SPACE_WORLD. Planted defects:
// DEFECT_GREEN_FLIP, DEFECT_NO_RENORMALIZE, DEFECT_REFLECT_SIGN,
// DEFECT_DERIV_SCALE (the difference per texel, not per texture unit), DEFECT_PARALLAX_SIGN
// (the parallax offset or the occlusion march toward the eye).
// C twin: techniques/bump.c, fs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	vec4 eye;
	vec4 light;
	vec4 ambient;
	vec4 diffuse;
	vec4 specular;
	vec4 relief;
};
layout(binding = 1) uniform sampler2D base_tex;
layout(binding = 2) uniform sampler2D normal_tex;
layout(binding = 3) uniform sampler2D height_tex;
layout(location = 0) in vec2 v_st;
#if RELIEF == 0
layout(location = 1) in vec2 v_lit;
#elif defined(SPACE_WORLD)
layout(location = 1) in vec3 v_pos;
layout(location = 2) in vec3 v_normal;
layout(location = 3) in vec4 v_tangent;
#else
layout(location = 1) in vec3 v_light;
layout(location = 2) in vec3 v_eye;
#endif
layout(location = 0) out vec4 frag;

float height(vec2 st)
{
	return texture(height_tex, st).r;
}

vec3 map_normal(vec2 st)
{
	vec3 n = texture(normal_tex, st).xyz * 2.0 - 1.0;
	n.y *= relief.y;
#ifdef DEFECT_GREEN_FLIP
	n.y = -n.y;
#endif
#ifndef DEFECT_NO_RENORMALIZE
	n = normalize(n);
#endif
	return n;
}

vec3 phong(vec3 base, vec3 n, vec3 l, vec3 e)
{
	float d = max(dot(n, l), 0.0);
#ifdef DEFECT_REFLECT_SIGN
	vec3 r = reflect(l, n);
#else
	vec3 r = reflect(-l, n);
#endif
	float s = pow(max(dot(r, e), 0.0), specular.w);
	return base * (ambient.rgb + diffuse.rgb * d) + specular.rgb * s;
}

void main()
{
#if RELIEF == 0
	vec3 base = texture(base_tex, v_st).rgb;
	frag = vec4(base * (ambient.rgb + diffuse.rgb * v_lit.x) + specular.rgb * v_lit.y, 1.0);
#else
#ifdef SPACE_WORLD
	vec3 n0 = normalize(v_normal), t = normalize(v_tangent.xyz), b = v_tangent.w * cross(n0, t);
	vec3 l = normalize(light.xyz - v_pos), e = normalize(eye.xyz - v_pos);
	vec3 et = vec3(dot(t, e), dot(b, e), dot(n0, e));
#else
	vec3 l = normalize(v_light), e = normalize(v_eye), et = e;
#endif
	vec2 st = v_st;
	vec3 n, base;
#if RELIEF == 1
	base = texture(base_tex, st).rgb;
	n = vec3(0.0, 0.0, 1.0);
#elif RELIEF == 2
	base = texture(base_tex, st).rgb;
	n = map_normal(st);
#elif RELIEF == 3
	vec2 texel = 1.0 / relief.zw;
#if TAPS == 3
	float h0 = height(st), hs = height(st + vec2(texel.x, 0.0)), ht = height(st + vec2(0.0, texel.y));
	vec2 g = vec2(hs - h0, ht - h0);
#elif TAPS == 4
	float hr = height(st + vec2(texel.x, 0.0)), hl = height(st - vec2(texel.x, 0.0));
	float hu = height(st + vec2(0.0, texel.y)), hd = height(st - vec2(0.0, texel.y));
	vec2 g = 0.5 * vec2(hr - hl, hu - hd);
#else
	vec2 q = 0.5 * texel;
	float ha = height(st + q), hb = height(st + vec2(q.x, -q.y));
	float hc = height(st + vec2(-q.x, q.y)), hd = height(st - q);
	vec2 g = 0.5 * vec2(ha + hb - hc - hd, ha - hb + hc - hd);
#endif
#ifndef DEFECT_DERIV_SCALE
	g *= relief.zw; // per texel to per texture unit
#endif
	n = normalize(vec3(-relief.x * g, 1.0));
	base = texture(base_tex, st).rgb;
#elif RELIEF == 4
#ifdef DEFECT_PARALLAX_SIGN
	st += et.xy * (relief.x * (1.0 - height(st)));
#else
	st -= et.xy * (relief.x * (1.0 - height(st))); // offset limiting: no division by E.z
#endif
	base = texture(base_tex, st).rgb;
	n = map_normal(st);
#else
#ifdef DEFECT_PARALLAX_SIGN
	vec2 dir = et.xy / max(et.z, 0.1) * relief.x;
#else
	vec2 dir = -et.xy / max(et.z, 0.1) * relief.x; // texture units per unit of depth / scale
#endif
	float prev = height(st) - 1.0;                 // ray depth minus the surface's, layer 0
	bool found = prev >= 0.0;
	vec2 hit = found ? st : st + dir;
	for (int i = 1; i <= STEPS; i++) {
		float d = float(i) / float(STEPS);
		float a = d - (1.0 - height(st + dir * d));
		if (!found && a >= 0.0) {
			hit = st + dir * (d - 1.0 / float(STEPS) + prev / (prev - a) / float(STEPS));
			found = true;
		}
		prev = a;
	}
	st = hit;
	base = texture(base_tex, st).rgb;
	n = map_normal(st);
#endif
#ifdef SPACE_WORLD
	n = normalize(t * n.x + b * n.y + n0 * n.z);
#endif
	frag = vec4(phong(base, n, l, e), 1.0);
#endif
}

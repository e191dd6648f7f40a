#version 450
// lit_torus, pass 2: albedo from unit 0, a tangent-space normal from unit 1
// (stored at 0.6 of unit length), Lambert and Phong with a fixed light, and
// the view reflected about that normal looked up in the cube of unit 2 (a
// lookup whose coordinate depends on the normal map's). Planted defects:
// DEFECT_REFLECT_SIGN (I + 2 (N.I) N), DEFECT_NO_NORMALIZE (N left at the
// normal map's length). C twin: techniques/lit_torus.c, torus_fs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	vec4 eye;
	vec4 light;
};
layout(binding = 1) uniform sampler2D albedo_tex;
layout(binding = 2) uniform sampler2D normal_tex;
layout(binding = 3) uniform samplerCube env_tex;
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec4 v_tangent;
layout(location = 3) in vec2 v_st;
layout(location = 0) out vec4 frag;

void main()
{
	vec4 albedo = texture(albedo_tex, v_st);
	vec3 nt = texture(normal_tex, v_st).xyz * 2.0 - 1.0;
	vec3 n0 = normalize(v_normal);
	vec3 t = normalize(v_tangent.xyz);
	vec3 b = v_tangent.w * cross(n0, t);
	vec3 n = t * nt.x + b * nt.y + n0 * nt.z;
#ifndef DEFECT_NO_NORMALIZE
	n = normalize(n);
#endif
	vec3 i = normalize(v_pos - eye.xyz);
#ifdef DEFECT_REFLECT_SIGN
	vec3 r = i + 2.0 * dot(n, i) * n;
#else
	vec3 r = reflect(i, n);
#endif
	vec4 env = texture(env_tex, r);
	float diffuse = max(dot(n, light.xyz), 0.0);
	float spec = pow(max(dot(r, light.xyz), 0.0), 16.0);
	vec3 c = mix(albedo.rgb * (0.2 + 0.8 * diffuse), env.rgb, 0.35) + vec3(0.25 * spec);
	frag = vec4(c, 1.0);
}

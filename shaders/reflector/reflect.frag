#version 450
// reflector (cem_static, cem_dynamic): the base texture (unit 0) and the environment cube (unit 1)
// looked up along R = I - 2 (N.I) N, world space, mixed by the reflection
// factor; the environment lookup carries the LOD bias. Planted defect
// DEFECT_EYE_SPACE_R: R computed in eye space and used as a world-space cube
// coordinate (the inverse view rotation forgotten). C twin:
// bench/scene/reflector.c, tb_reflector_cube_fs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	mat4 view;
	vec4 eye;
	vec4 mix_bias;
};
layout(binding = 1) uniform sampler2D base_tex;
layout(binding = 2) uniform samplerCube env_tex;
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_st;
layout(location = 0) out vec4 frag;

void main()
{
	vec3 n = normalize(v_normal);
	vec3 i = normalize(v_pos - eye.xyz);
	vec3 r = i - 2.0 * dot(n, i) * n;
#ifdef DEFECT_EYE_SPACE_R
	r = mat3(view) * r;
#endif
	vec4 base = texture(base_tex, v_st);
	vec4 env = texture(env_tex, r, mix_bias.y);
	frag = vec4(mix(base.rgb, env.rgb, mix_bias.x), 1.0);
}

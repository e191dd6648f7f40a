#version 450
// cem_dynamic: a ball lit by the sun, colour * (A + (1 - A) max(n . sun, 0)),
// A = 0.35 (TB_ENV_BALL_AMBIENT). C twin: bench/scene/envscene.c,
// tb_env_ball_shade(), through bench/scene/dynscene.c, ball_fs().
layout(std140, binding = 0) uniform Params {
	mat4 view_proj;
	vec4 center_radius;
	vec4 color;
	vec4 sun;
};
layout(location = 0) in vec3 v_normal;
layout(location = 0) out vec4 frag;

const float AMBIENT = 0.35;

void main()
{
	vec3 n = normalize(v_normal);
	float k = AMBIENT + (1.0 - AMBIENT) * max(dot(n, sun.xyz), 0.0);
	frag = vec4(color.rgb * k, 1.0);
}

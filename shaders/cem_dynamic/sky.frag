#version 450
// cem_dynamic: the environment looked up along the pixel's direction in a
// static cube made from the environment function (bench/scene/envscene.h).
// C twin: bench/scene/dynscene.c, sky_fs().
layout(binding = 1) uniform samplerCube env_tex;
layout(location = 0) in vec3 v_dir;
layout(location = 0) out vec4 frag;

void main()
{
	frag = vec4(texture(env_tex, v_dir).rgb, 1.0);
}

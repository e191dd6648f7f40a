#version 450
// cem_dynamic: a ball near the reflector, a unit sphere scaled and moved
// into place. C twin: bench/scene/dynscene.c, ball_vs().
layout(std140, binding = 0) uniform Params {
	mat4 view_proj;
	vec4 center_radius; // xyz: centre in world space, w: radius
	vec4 color;
	vec4 sun;           // xyz: unit direction towards the sun
};
layout(location = 0) in vec3 a_pos;
layout(location = 3) in vec3 a_normal;
layout(location = 0) out vec3 v_normal;

void main()
{
	v_normal = a_normal;
	gl_Position = view_proj * vec4(center_radius.xyz + center_radius.w * a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

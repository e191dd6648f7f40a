#version 450
// reflector: the reflector in world space (the model is the identity), for
// the cube-mapping techniques (cem_static, cem_dynamic). C twin:
// bench/scene/reflector.c, tb_reflector_cube_vs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	mat4 view;        // world to eye (planted defect EYE_SPACE_R only)
	vec4 eye;         // xyz: the eye in world space
	vec4 mix_bias;    // x: the reflection factor, y: LOD bias of the environment lookup
};
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_st;
layout(location = 3) in vec3 a_normal;
layout(location = 0) out vec3 v_pos;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_st;

void main()
{
	v_pos = a_pos;
	v_normal = a_normal;
	v_st = a_st;
	gl_Position = mvp * vec4(a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

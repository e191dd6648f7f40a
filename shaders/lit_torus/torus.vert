#version 450
// lit_torus, pass 2: the torus in world space (the model is the identity).
// C twin: techniques/lit_torus.c, torus_vs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	vec4 eye;   // xyz: the eye in world space
	vec4 light; // xyz: unit direction towards the light
};
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_st;
layout(location = 3) in vec3 a_normal;
layout(location = 4) in vec4 a_tangent;
layout(location = 0) out vec3 v_pos;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_tangent;
layout(location = 3) out vec2 v_st;

void main()
{
	v_pos = a_pos;
	v_normal = a_normal;
	v_tangent = a_tangent;
	v_st = a_st;
	gl_Position = mvp * vec4(a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

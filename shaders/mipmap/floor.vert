#version 450
// mipmap_auto, mipmap_manual: the floor plane receding to the horizon.
// C twin: techniques/mipmap_auto.c and mipmap_manual.c, floor_vs().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
};
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 0) out vec2 v_uv;

void main()
{
	v_uv = a_uv;
	gl_Position = mvp * vec4(a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

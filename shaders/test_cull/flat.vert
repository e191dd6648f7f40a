#version 450
// test_cull: positions given in NDC (x, y, z), one colour per draw.
layout(std140, binding = 0) uniform Params {
	vec4 color;
};
layout(location = 0) in vec3 a_pos;

void main()
{
	gl_Position = vec4(a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

#version 450
// test_misuse: the quad of test_backend/quad.vert, for a program that samples a cube.
layout(std140, binding = 0) uniform Params {
	vec4 color_mul;
	vec4 color_add;
	vec4 xform;  // xy: scale, zw: offset, applied to a_pos
	vec4 depth;  // x: clip z
};
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 0) out vec2 v_uv;

void main()
{
	v_uv = a_uv;
	gl_Position = vec4(a_pos * xform.xy + xform.zw, depth.x, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

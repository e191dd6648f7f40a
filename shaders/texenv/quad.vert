#version 450
// texenv: a screen-filling quad with a colour per corner (the incoming
// fragment colour Cp, Ap) and texture coordinates 0..1.
// C twin: techniques/texenv.c, quad_vs().
layout(std140, binding = 0) uniform Params {
	vec4 env_color; // Cc, BLEND's constant colour
	int mode;       // tb_texenv_mode: 1 REPLACE, 2 MODULATE, 3 DECAL, 4 BLEND
	int rgba;       // 1: the texture has alpha, 0: RGB (sampled alpha is 1)
};
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
layout(location = 0) out vec2 v_uv;
layout(location = 1) out vec4 v_color;

void main()
{
	v_uv = a_uv;
	v_color = a_color;
	gl_Position = vec4(a_pos, 1.0); // already in clip space (identity matrices)
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

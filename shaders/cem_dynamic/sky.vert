#version 450
// cem_dynamic: the environment at infinity behind a cube face. A quad over
// the whole face; each corner carries the world direction its NDC point
// looks along, look + x right + y up (90 degree field of view), linear in
// NDC, so that interpolating it is exact. C twin: bench/scene/dynscene.c,
// sky_vs().
layout(std140, binding = 0) uniform Params {
	vec4 right;
	vec4 up;
	vec4 look;
};
layout(location = 0) in vec2 a_ndc;
layout(location = 0) out vec3 v_dir;

void main()
{
	v_dir = look.xyz + a_ndc.x * right.xyz + a_ndc.y * up.xyz;
	gl_Position = vec4(a_ndc, 0.0, 1.0);
}

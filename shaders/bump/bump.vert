#version 450
// bump: the mesh in world space (the model is the identity). Per vertex,
// either the Phong factors themselves (RELIEF 0, Gouraud), the frame for a
// per-pixel world-space normal (SPACE_WORLD), or the light and eye vectors
// moved into tangent space by the TBN basis (the source document's way).
// Planted defects: DEFECT_HANDEDNESS (the bitangent without the tangent's
// w), DEFECT_WORLD_LIGHT (the light vector left in world space),
// DEFECT_REFLECT_SIGN (reflect(L, N)). C twins: techniques/bump.c,
// vs_vertex(), vs_world(), vs_tangent().
layout(std140, binding = 0) uniform Params {
	mat4 mvp;
	vec4 eye;      // xyz: the camera in world space
	vec4 light;    // xyz: the point light in world space
	vec4 ambient;  // rgb: Al (the material's Am and Dm are the base map, Sm is 1)
	vec4 diffuse;  // rgb: Dl
	vec4 specular; // rgb: Sl; w: the specular power f
	vec4 relief;   // x: scale; y: the normal map's green sign; zw: the height map's size
};
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_st;
layout(location = 3) in vec3 a_normal;
layout(location = 4) in vec4 a_tangent;
layout(location = 0) out vec2 v_st;
#if RELIEF == 0
layout(location = 1) out vec2 v_lit; // max(N.L, 0) and pow(max(R.E, 0), f)
#elif defined(SPACE_WORLD)
layout(location = 1) out vec3 v_pos;
layout(location = 2) out vec3 v_normal;
layout(location = 3) out vec4 v_tangent;
#else
layout(location = 1) out vec3 v_light; // towards the light, tangent space, not normalised
layout(location = 2) out vec3 v_eye;   // towards the eye, likewise
#endif

void main()
{
	v_st = a_st;
#if RELIEF == 0
	vec3 n = normalize(a_normal), l = normalize(light.xyz - a_pos), e = normalize(eye.xyz - a_pos);
#ifdef DEFECT_REFLECT_SIGN
	vec3 r = reflect(l, n);
#else
	vec3 r = reflect(-l, n);
#endif
	v_lit = vec2(max(dot(n, l), 0.0), pow(max(dot(r, e), 0.0), specular.w));
#elif defined(SPACE_WORLD)
	v_pos = a_pos;
	v_normal = a_normal;
	v_tangent = a_tangent;
#else
	vec3 n = normalize(a_normal), t = normalize(a_tangent.xyz);
#ifdef DEFECT_HANDEDNESS
	vec3 b = cross(n, t);
#else
	vec3 b = a_tangent.w * cross(n, t);
#endif
	vec3 l = light.xyz - a_pos, e = eye.xyz - a_pos;
#ifdef DEFECT_WORLD_LIGHT
	v_light = l;
#else
	v_light = vec3(dot(t, l), dot(b, l), dot(n, l));
#endif
	v_eye = vec3(dot(t, e), dot(b, e), dot(n, e));
#endif
	gl_Position = mvp * vec4(a_pos, 1.0);
#ifdef VULKAN
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5; // GL clip z to Vulkan's [0, w]
#endif
}

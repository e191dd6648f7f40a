/* mathx.h - the vector and matrix math and the camera that techniques, the
 * C twins of their shaders and the tests share.
 *
 * Conventions: matrices are column-major like GLSL and std140 (m[col * 4 +
 * row], tb_mat3 m[col * 3 + row]), so a tb_mat4 can be copied into a uniform
 * block as is (a tb_mat3 through tb_mat3_std140, whose columns std140 pads to
 * vec4); right-handed GL conventions: the camera looks down -z, clip z in
 * [-1, 1] (the Vulkan shaders remap z, render.h). Vectors multiply on the
 * right (m * v), so tb_mat4_mul(proj, view) applies view first.
 *
 *   tb_camera cam = tb_camera_make(&(tb_camera_desc){
 *   	.eye = { 0, 1, 3 }, .target = { 0, 0, 0 }, .fovy_deg = 45, .aspect = 1.0f });
 *   tb_mat4 model = tb_mat4_rotate(tb_v3(0, 1, 0), 30);
 *   tb_mat4 mvp = tb_mat4_mul(cam.view_proj, model);
 *   tb_mat3 nm = tb_camera_normal_matrix(&cam, model); // object -> eye space normals
 *   tb_vec3 r = tb_vec3_reflect(tb_vec3_normalize(eye_pos), n);
 *
 * Everything is a pure function on values; nothing allocates. Functions
 * that divide say what a zero input gives.
 */
#ifndef TB_MATHX_H
#define TB_MATHX_H

#include <stdbool.h>

typedef struct tb_vec3 {
	float x, y, z;
} tb_vec3;

typedef struct tb_vec4 {
	float x, y, z, w;
} tb_vec4;

typedef struct tb_mat3 {
	float m[9];
} tb_mat3;

typedef struct tb_mat4 {
	float m[16];
} tb_mat4;

/* Vectors. */
tb_vec3 tb_v3(float x, float y, float z);
tb_vec3 tb_vec3_load(const float p[3]);        /* (p[0], p[1], p[2]) */
void tb_vec3_store(tb_vec3 v, float p[3]);
tb_vec3 tb_vec3_add(tb_vec3 a, tb_vec3 b);
tb_vec3 tb_vec3_sub(tb_vec3 a, tb_vec3 b);     /* a - b */
tb_vec3 tb_vec3_scale(tb_vec3 a, float s);
tb_vec3 tb_vec3_mul(tb_vec3 a, tb_vec3 b);     /* component by component */
tb_vec3 tb_vec3_neg(tb_vec3 a);
float tb_vec3_dot(tb_vec3 a, tb_vec3 b);
tb_vec3 tb_vec3_cross(tb_vec3 a, tb_vec3 b);
float tb_vec3_length(tb_vec3 a);
/* a / |a|, computed in double; the zero vector stays zero (GLSL leaves it
 * undefined: a caller that can meet it decides what it means). */
tb_vec3 tb_vec3_normalize(tb_vec3 a);
/* GLSL reflect: i - 2 (n . i) n, n used as given (the rule assumes unit
 * length). Computed in double and rounded once (tb_ref_reflect uses it). */
tb_vec3 tb_vec3_reflect(tb_vec3 i, tb_vec3 n);

tb_vec4 tb_v4(float x, float y, float z, float w);
tb_vec4 tb_vec4_from3(tb_vec3 v, float w);
tb_vec3 tb_vec4_xyz(tb_vec4 v);
tb_vec4 tb_vec4_add(tb_vec4 a, tb_vec4 b);
tb_vec4 tb_vec4_sub(tb_vec4 a, tb_vec4 b);
tb_vec4 tb_vec4_scale(tb_vec4 a, float s);
float tb_vec4_dot(tb_vec4 a, tb_vec4 b);

/* 3x3 matrices. */
tb_mat3 tb_mat3_identity(void);
tb_mat3 tb_mat3_from_mat4(tb_mat4 m);          /* the upper-left 3x3 */
tb_mat3 tb_mat3_mul(tb_mat3 a, tb_mat3 b);     /* a * b */
tb_vec3 tb_mat3_apply(tb_mat3 m, tb_vec3 v);   /* m * v */
tb_mat3 tb_mat3_transpose(tb_mat3 m);
float tb_mat3_determinant(tb_mat3 m);
/* The inverse by cofactors in double; a singular m (determinant 0) gives
 * the zero matrix, so the mistake shows instead of passing as identity. */
tb_mat3 tb_mat3_inverse(tb_mat3 m);
/* The normal matrix of m: the inverse transpose of its upper 3x3, which
 * keeps normals perpendicular to surfaces under non-uniform scale. Normals
 * it maps are not unit length in general: normalize them after. */
tb_mat3 tb_mat3_normal(tb_mat4 m);
/* A std140 mat3: three columns of vec4, the fourth float of each 0. */
void tb_mat3_std140(tb_mat3 m, float out[12]);

/* 4x4 matrices. */
tb_mat4 tb_mat4_identity(void);
tb_mat4 tb_mat4_mul(tb_mat4 a, tb_mat4 b); /* a * b */
/* fovy in degrees, aspect = width / height: view-space z = -znear maps to
 * NDC z = -1 and z = -zfar to +1 (glFrustum's matrix). */
tb_mat4 tb_mat4_perspective(float fovy_deg, float aspect, float znear, float zfar);
/* gluLookAt: eye to the origin, center onto -z, up into the y-z half plane
 * with y > 0. up must not be parallel to center - eye. */
tb_mat4 tb_mat4_look_at(const float eye[3], const float center[3], const float up[3]);
/* out = m * (v, w). */
void tb_mat4_apply(tb_mat4 m, const float v[3], float w, float out[4]);
tb_vec4 tb_mat4_apply4(tb_mat4 m, tb_vec4 v);   /* m * v */
tb_vec3 tb_mat4_point(tb_mat4 m, tb_vec3 p);    /* xyz of m * (p, 1), no division by w */
tb_vec3 tb_mat4_dir(tb_mat4 m, tb_vec3 d);      /* xyz of m * (d, 0) */
tb_mat4 tb_mat4_transpose(tb_mat4 m);
float tb_mat4_determinant(tb_mat4 m);
/* The inverse by cofactors in double; singular: the zero matrix (as
 * tb_mat3_inverse). */
tb_mat4 tb_mat4_inverse(tb_mat4 m);
tb_mat4 tb_mat4_from_mat3(tb_mat3 m);           /* m in the upper 3x3, (0, 0, 0, 1) around */
tb_mat4 tb_mat4_translate(tb_vec3 t);
tb_mat4 tb_mat4_scale(tb_vec3 s);
/* A rotation by angle_deg counter-clockwise about axis (seen from its tip
 * looking back at the origin; glRotate's matrix). The axis is normalized;
 * a zero axis gives the identity. */
tb_mat4 tb_mat4_rotate(tb_vec3 axis, float angle_deg);

/* A perspective camera. Zero means default, filled in tb_camera_make:
 * eye == target (both zero, say) looks down -z from eye; up (0, 1, 0);
 * fovy 60 degrees; aspect 1; znear 0.1; zfar 100. */
typedef struct tb_camera_desc {
	tb_vec3 eye, target, up;
	float fovy_deg;     /* vertical field of view */
	float aspect;       /* width / height */
	float znear, zfar;  /* distances in front of the eye, 0 < znear < zfar */
} tb_camera_desc;

typedef struct tb_camera {
	tb_camera_desc desc; /* as given, defaults filled */
	tb_mat4 view;        /* world -> eye (tb_mat4_look_at) */
	tb_mat4 proj;        /* eye -> clip (tb_mat4_perspective) */
	tb_mat4 view_proj;   /* proj * view */
	tb_mat4 inv_view;    /* eye -> world: its last column is the eye position */
	tb_mat3 normal;      /* world -> eye normals: tb_mat3_normal(view) */
} tb_camera;

tb_camera tb_camera_make(const tb_camera_desc *desc);
/* The normal matrix of view * model: object-space normals to eye space. */
tb_mat3 tb_camera_normal_matrix(const tb_camera *cam, tb_mat4 model);

#endif

/* mathx.h - the little 4x4 matrix and vector math techniques share.
 *
 * Column-major like GLSL and std140 (m[col * 4 + row]), so a tb_mat4 can be
 * copied into a uniform block as is, and right-handed GL conventions
 * (camera looks down -z, clip z in [-1, 1]).
 */
#ifndef TB_MATHX_H
#define TB_MATHX_H

typedef struct tb_mat4 {
	float m[16];
} tb_mat4;

tb_mat4 tb_mat4_identity(void);
tb_mat4 tb_mat4_mul(tb_mat4 a, tb_mat4 b); /* a * b */
/* fovy in degrees, aspect = width / height. */
tb_mat4 tb_mat4_perspective(float fovy_deg, float aspect, float znear, float zfar);
tb_mat4 tb_mat4_look_at(const float eye[3], const float center[3], const float up[3]);
/* out = m * (v, w). */
void tb_mat4_apply(tb_mat4 m, const float v[3], float w, float out[4]);

#endif

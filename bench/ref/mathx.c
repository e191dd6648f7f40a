/* mathx.c - 4x4 matrices for techniques and the reference (see mathx.h). */
#include "mathx.h"

#include <math.h>

tb_mat4 tb_mat4_identity(void)
{
	return (tb_mat4){ { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 } };
}

tb_mat4 tb_mat4_mul(tb_mat4 a, tb_mat4 b)
{
	tb_mat4 r;
	for (int c = 0; c < 4; c++)
		for (int row = 0; row < 4; row++) {
			float s = 0;
			for (int k = 0; k < 4; k++)
				s += a.m[k * 4 + row] * b.m[c * 4 + k];
			r.m[c * 4 + row] = s;
		}
	return r;
}

tb_mat4 tb_mat4_perspective(float fovy_deg, float aspect, float znear, float zfar)
{
	float f = 1.0f / tanf(fovy_deg * 3.14159265358979f / 360.0f);
	tb_mat4 r = { { 0 } };
	r.m[0] = f / aspect;
	r.m[5] = f;
	r.m[10] = (zfar + znear) / (znear - zfar);
	r.m[11] = -1;
	r.m[14] = 2 * zfar * znear / (znear - zfar);
	return r;
}

static void normalize3(float v[3])
{
	float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	if (l > 0)
		for (int i = 0; i < 3; i++)
			v[i] /= l;
}

static void cross3(const float a[3], const float b[3], float out[3])
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

tb_mat4 tb_mat4_look_at(const float eye[3], const float center[3], const float up[3])
{
	float f[3] = { center[0] - eye[0], center[1] - eye[1], center[2] - eye[2] };
	normalize3(f);
	float s[3], u[3];
	cross3(f, up, s);
	normalize3(s);
	cross3(s, f, u);
	tb_mat4 r = tb_mat4_identity();
	for (int i = 0; i < 3; i++) {
		r.m[i * 4 + 0] = s[i];
		r.m[i * 4 + 1] = u[i];
		r.m[i * 4 + 2] = -f[i];
	}
	r.m[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
	r.m[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
	r.m[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
	return r;
}

void tb_mat4_apply(tb_mat4 m, const float v[3], float w, float out[4])
{
	for (int row = 0; row < 4; row++)
		out[row] = m.m[row] * v[0] + m.m[4 + row] * v[1] + m.m[8 + row] * v[2] + m.m[12 + row] * w;
}

/* test_dynscene.c - the scene a dynamic cube map sees
 * (bench/scene/dynscene.h), on the CPU:
 * - the face cameras against Table 8.19: the direction each face's NDC
 *   corner looks along is the direction tb_ref_cube_face_dir gives for that
 *   face and (s, t) = ((x + 1) / 2, (y + 1) / 2), so a face rendered with
 *   its camera is that face of the cube; the planted wrong up vector (+Y
 *   with -Y's) is not;
 * - the reference's rendering of a face without balls is the environment
 *   cube's own face (each pixel centre falls on a texel centre), face by
 *   face, and a face rendered from another face's camera is not;
 * - the balls: the one above the reflector stays in face +Y over two full
 *   turns, none touches the reflectors, and consecutive frames differ (the
 *   stale-face control depends on it).
 * Standalone: exit status 0 when every check passes.
 */
#include "check.h"
#include "bench/ref/ref.h"
#include "bench/scene/dynscene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double angle_deg(const float a[3], const float b[3])
{
	double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
	double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
	double c = d / (la * lb);
	return acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / 3.14159265358979323846;
}

/* The worst angle between camera and cube-table directions over the face's
 * corners and centre. */
static double camera_error(const tb_camera *cam, int face)
{
	const float *m = cam->inv_view.m; /* columns: right, up, back */
	double worst = 0;
	for (int k = 0; k < 5; k++) {
		float x = k == 4 ? 0 : (k & 1 ? 1.f : -1.f), y = k == 4 ? 0 : (k & 2 ? 1.f : -1.f);
		float cam_dir[3], table[3];
		for (int c = 0; c < 3; c++)
			cam_dir[c] = -m[8 + c] + x * m[c] + y * m[4 + c];
		tb_ref_cube_face_dir(face, (x + 1) / 2, (y + 1) / 2, table);
		double a = angle_deg(cam_dir, table);
		worst = a > worst ? a : worst;
	}
	return worst;
}

static void check_cameras(void)
{
	check_section = "cameras";
	for (int f = 0; f < 6; f++) {
		tb_camera cam = tb_dyn_face_camera(f, NULL);
		CHECK(camera_error(&cam, f) < 1e-3, "face %d: camera and Table 8.19 differ by %.4f degrees", f,
		      camera_error(&cam, f));
	}
	tb_camera wrong = tb_dyn_face_camera(2, tb_cube_face_up[3]);
	CHECK(camera_error(&wrong, 2) > 45, "the planted wrong up vector of +Y is caught (%.1f degrees off)",
	      camera_error(&wrong, 2));
}

/* Max channel difference between the reference's face f (rendered with
 * camera cam, no balls in view) and the environment's face. */
static int face_difference(const tb_dyn_scene *ds, const tb_camera *cam, int f)
{
	int n = ds->env_size, worst = 0;
	tb_ref_target *t = tb_ref_target_create(n, n);
	uint8_t *px = malloc((size_t)n * n * 4);
	tb_env_ball far_away[TB_DYN_BALLS];
	for (int b = 0; b < TB_DYN_BALLS; b++) /* behind the far plane: no ball in view */
		far_away[b] = (tb_env_ball){ .center = { 0, 0, 0 }, .radius = 0.01f };
	tb_dyn_ref_uniforms keep;
	if (!CHECK(t && px && tb_dyn_ref_face(ds, t, cam, far_away, &keep), "face %d renders", f))
		goto out;
	tb_ref_target_rgba8(t, px);
	for (size_t i = 0; i < (size_t)n * n * 4; i++) {
		int d = abs((int)px[i] - (int)ds->env.data[f][0][i]);
		worst = d > worst ? d : worst;
	}
out:
	free(px);
	tb_ref_target_destroy(t);
	return worst;
}

static void check_faces(void)
{
	check_section = "faces";
	tb_dyn_scene ds;
	char err[160];
	if (!CHECK(tb_dyn_scene_init(&ds, 32, err, sizeof err), "scene: %s", err))
		return;
	for (int f = 0; f < 6; f++) {
		tb_camera cam = tb_dyn_face_camera(f, NULL);
		int d = face_difference(&ds, &cam, f);
		CHECK(d <= 1, "face %d rendered is the environment's face %d (max difference %d)", f, f, d);
	}
	tb_camera other = tb_dyn_face_camera(3, NULL);
	int d = face_difference(&ds, &other, 2);
	CHECK(d > 64, "face -Y's camera does not give face +Y (max difference %d)", d);
	tb_dyn_scene_free(&ds);
}

static void check_balls(void)
{
	check_section = "balls";
	tb_env_ball a[TB_DYN_BALLS], b[TB_DYN_BALLS];
	bool above = true, clear = true, moving = true;
	for (int frame = -1; frame <= 144; frame++) { /* 5 degrees a frame: two turns */
		tb_dyn_balls(frame, a);
		tb_dyn_balls(frame + 1, b);
		float s, t;
		above = above && tb_ref_cube_face(a[2].center, &s, &t) == 2;
		for (int k = 0; k < TB_DYN_BALLS; k++) {
			float *c = a[k].center;
			double dist = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
			/* the sphere's radius 1 and the torus's 0.8 + 0.35 */
			clear = clear && dist - a[k].radius > 1.2;
			double step = sqrt(pow(b[k].center[0] - c[0], 2) + pow(b[k].center[2] - c[2], 2));
			moving = moving && step > 0.02;
		}
	}
	CHECK(above, "the ball above the reflector stays in face +Y");
	CHECK(clear, "no ball comes within 0.05 of the reflectors");
	CHECK(moving, "every ball moves at least 0.02 a frame");
}

int main(void)
{
	check_cameras();
	check_faces();
	check_balls();
	return check_summary();
}

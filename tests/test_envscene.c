/* test_envscene.c - the environment-mapping scene (bench/scene/envscene.h):
 * the environment function, the cube faces and the sphere map made from it
 * against the reference's forward rules (tb_ref_cube_face,
 * tb_ref_sphere_map_st), the seams between faces (with planted defects
 * that must be caught), the sphere and torus hits against closed forms and
 * the meshes (tb_mesh_sphere, tb_mesh_torus), the ray-traced ideal at
 * places whose value is known, the second bounce, and (printed) the ideal's time.
 * Standalone: exit status 0 when every check passes.
 */
#include "check.h"
#include "bench/ref/ref.h"
#include "bench/scene/envscene.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846

static uint32_t rng_state = 2463534242u;

/* Uniform in [0, 1] (xorshift32). */
static double rnd(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 17;
	rng_state ^= rng_state << 5;
	return (double)rng_state / 4294967295.0;
}

static void rnd_unit(double v[3])
{
	double l2;
	do {
		for (int k = 0; k < 3; k++)
			v[k] = rnd() * 2 - 1;
		l2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
	} while (l2 < 1e-4 || l2 > 1.0);
	for (int k = 0; k < 3; k++)
		v[k] /= sqrt(l2);
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void normalize3(double v[3])
{
	double l = sqrt(dot3(v, v));
	for (int k = 0; k < 3; k++)
		v[k] /= l;
}

static double angle_deg(const double a[3], const double b[3])
{
	double c = dot3(a, b) / sqrt(dot3(a, a) * dot3(b, b));
	return acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / PI;
}

/* Circular distance of two coordinates that wrap at 1. */
static double wrap_dist(double a, double b)
{
	double d = fabs(a - b);
	d -= floor(d);
	return d > 0.5 ? 1 - d : d;
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int u8(double v)
{
	v = v < 0 ? 0 : v > 1 ? 1 : v;
	return (int)lrint(v * 255.0);
}

/* --- the environment function ------------------------------------------- */

/* The colour before face f's tint. */
static void untint(int f, float c[3])
{
	for (int i = 0; i < 3; i++)
		c[i] = (c[i] - TB_ENV_TINT_WEIGHT * tb_env_face_tint[f][i]) / (1 - TB_ENV_TINT_WEIGHT);
}

static void test_color(void)
{
	check_section = "env color";
	int bad_range = 0, scaled_off = 0;
	for (int k = 0; k < 20000; k++) {
		double u[3];
		rnd_unit(u);
		float d[3] = { (float)(u[0] * 3), (float)(u[1] * 3), (float)(u[2] * 3) }, c[3];
		tb_env_color(d, c);
		for (int i = 0; i < 3; i++)
			bad_range += !(c[i] >= 0 && c[i] <= 1);
		/* any length: the unit direction's colour (float rounding may flip a hard edge) */
		float du[3] = { (float)u[0], (float)u[1], (float)u[2] }, cu[3];
		tb_env_color(du, cu);
		for (int i = 0; i < 3; i++)
			scaled_off += fabsf(c[i] - cu[i]) > 1e-5f;
	}
	CHECK(scaled_off <= 20, "%d channels change when the direction is scaled by 3", scaled_off);
	CHECK_INT("colours out of [0, 1] over 20000 directions", 0, bad_range);

	float c[3];
	tb_env_color((const float[3]){ 0, 0, 0 }, c);
	CHECK(c[0] == 0 && c[1] == 0 && c[2] == 0, "the zero vector is black: (%g,%g,%g)", c[0], c[1], c[2]);

	/* the sun's centre: its colour under the +Z face's blue tint (it lies on +Z) */
	float s, t;
	CHECK_INT("the sun is on +Z", 4, tb_ref_cube_face(tb_env_sun_dir, &s, &t));
	tb_env_color(tb_env_sun_dir, c);
	CHECK_NEAR("sun r", 0.7 * 1.0, c[0], 1e-6);
	CHECK_NEAR("sun g", 0.7 * 0.94, c[1], 1e-6);
	CHECK_NEAR("sun b", 0.7 * 0.72 + 0.3, c[2], 1e-6);

	/* sky over ground, and a parallel: 30 degrees up is darkened by the
	 * line (compared with the face tints taken out) */
	float up[3], down[3], line[3], off[3];
	tb_env_color((const float[3]){ 0.3f, 1, -0.2f }, up);
	tb_env_color((const float[3]){ 0.3f, -1, -0.2f }, down);
	untint(2, up);
	untint(3, down);
	CHECK(up[2] > down[2] + 0.2f, "the sky is bluer than the ground: b %g vs %g", up[2], down[2]);
	double el = 30 * PI / 180, az = 10 * PI / 180, el2 = 33 * PI / 180;
	tb_env_color((const float[3]){ (float)(cos(el) * cos(az)), (float)sin(el), (float)(-cos(el) * sin(az)) }, line);
	tb_env_color((const float[3]){ (float)(cos(el2) * cos(az)), (float)sin(el2), (float)(-cos(el2) * sin(az)) },
		     off);
	untint(0, line);
	untint(0, off);
	for (int i = 0; i < 3; i++)
		CHECK_NEAR("the 30 degree parallel: a quarter of the colour beside it", 0.25 * off[i], line[i], 0.02);
	/* a meridian: 60 degrees from +x towards -z, 10 degrees up */
	double lon = 60 * PI / 180, el3 = 10 * PI / 180, lon2 = 64 * PI / 180;
	tb_env_color((const float[3]){ (float)(cos(el3) * cos(lon)), (float)sin(el3), (float)(-cos(el3) * sin(lon)) },
		     line);
	tb_env_color((const float[3]){ (float)(cos(el3) * cos(lon2)), (float)sin(el3), (float)(-cos(el3) * sin(lon2)) },
		     off);
	untint(5, line);
	untint(5, off);
	for (int i = 0; i < 3; i++)
		CHECK_NEAR("the 60 degree meridian: a quarter of the colour beside it", 0.25 * off[i], line[i], 0.02);

	/* The corner markers by Table 8.19 by hand: each face's (s, t) = (0.11,
	 * 0.11) corner is white under the face's tint, at the world direction
	 * the table gives (sc = tc = -0.78). */
	static const float low_corner[6][3] = {
		{ 1, 0.78f, 0.78f },  { -1, 0.78f, -0.78f }, { -0.78f, 1, -0.78f },
		{ -0.78f, -1, 0.78f }, { -0.78f, 0.78f, 1 }, { 0.78f, 0.78f, -1 },
	};
	for (int f = 0; f < 6; f++) {
		tb_env_color(low_corner[f], c);
		for (int i = 0; i < 3; i++)
			CHECK_NEAR("white marker at the (0, 0) corner under the tint",
				   0.7 + 0.3 * tb_env_face_tint[f][i], c[i], 1e-6);
	}
}

/* --- cube faces ----------------------------------------------------------- */

static void test_face_inverse(void)
{
	check_section = "face inverse";
	int bad = 0, n = 0;
	for (int f = 0; f < 6; f++) {
		for (int k = 0; k < 3000; k++) {
			float s, t;
			if (k < 33 * 33) { /* a grid reaching close to the edges */
				s = (float)((k % 33 + 0.5) / 33);
				t = (float)((k / 33 + 0.5) / 33);
			} else if (k < 33 * 33 + 400) { /* along the edges */
				float e = (float)(1e-4 + 1e-3 * rnd()), a = (float)rnd();
				int side = k % 4;
				s = side == 0 ? e : side == 1 ? 1 - e : a;
				t = side == 2 ? e : side == 3 ? 1 - e : a;
			} else {
				s = (float)rnd(), t = (float)rnd();
				if (s <= 0 || s >= 1 || t <= 0 || t >= 1)
					continue;
			}
			float r[3], s2, t2;
			tb_ref_cube_face_dir(f, s, t, r);
			int f2 = tb_ref_cube_face(r, &s2, &t2);
			n++;
			if (f2 != f || fabsf(s2 - s) > 2e-6f || fabsf(t2 - t) > 2e-6f) {
				if (bad++ < 5)
					CHECK(false, "face %d (%g, %g) -> (%g,%g,%g) -> face %d (%g, %g)", f, s, t,
					      r[0], r[1], r[2], f2, s2, t2);
			}
		}
	}
	CHECK(bad == 0, "%d of %d points do not come back through tb_ref_cube_face", bad, n);

	/* SPEC.md's example backwards: -Y, s = 0.6520, t = 0.4131 is R = (0.287, -0.944, 0.164) */
	float r[3];
	tb_ref_cube_face_dir(3, 0.6520f, 0.4131f, r);
	double a[3] = { r[0], r[1], r[2] }, b[3] = { 0.287, -0.944, 0.164 };
	CHECK(angle_deg(a, b) < 0.01, "SPEC example backwards: (%g,%g,%g), %g degrees off", r[0], r[1], r[2],
	      angle_deg(a, b));
	tb_ref_cube_face_dir(6, 0.5f, 0.5f, r);
	CHECK(r[0] == 0 && r[1] == 0 && r[2] == 0, "face 6 gives the zero vector");
}

/* Every texel against the mean of tb_env_color at its 4x4 sub-texel
 * directions, computed here (1 unit of rounding allowed). */
static void test_faces_texels(int n)
{
	check_section = "cube faces";
	uint8_t *faces[6];
	for (int f = 0; f < 6; f++)
		faces[f] = malloc((size_t)n * n * 4);
	if (!CHECK(tb_env_cube_faces(n, faces), "tb_env_cube_faces(%d)", n))
		goto out;
	const int S = TB_ENV_SUPERSAMPLE;
	int bad = 0, alpha = 0, centre_far = 0;
	for (int f = 0; f < 6; f++)
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++) {
				double sum[3] = { 0, 0, 0 };
				for (int b = 0; b < S; b++)
					for (int a = 0; a < S; a++) {
						float r[3], c[3];
						tb_ref_cube_face_dir(f, (float)((i + (a + 0.5) / S) / n),
								(float)((j + (b + 0.5) / S) / n), r);
						tb_env_color(r, c);
						for (int k = 0; k < 3; k++)
							sum[k] += c[k] / (S * S);
					}
				const uint8_t *p = faces[f] + ((size_t)j * n + i) * 4;
				for (int k = 0; k < 3; k++)
					if (abs(p[k] - u8(sum[k])) > 1 && bad++ < 5)
						CHECK(false, "n %d face %d texel (%d, %d) channel %d: %d, not %d",
						      n, f, i, j, k, p[k], u8(sum[k]));
				alpha += p[3] != 255;
				/* and near the texel centre's own colour where the function is smooth */
				float rc[3], cc[3];
				tb_ref_cube_face_dir(f, (float)((i + 0.5) / n), (float)((j + 0.5) / n), rc);
				tb_env_color(rc, cc);
				centre_far += fabs(cc[0] - p[0] / 255.0) > 0.02 || fabs(cc[2] - p[2] / 255.0) > 0.02;
			}
	CHECK(bad == 0, "n %d: %d channels off the 4x4 mean", n, bad);
	CHECK_INT("alpha not 255", 0, alpha);
	/* lines, markers and the horizon are hard: at a size where they span
	 * texels, only a minority of texels straddles them */
	if (n >= 64)
		CHECK(centre_far < 6 * n * n / 3, "n %d: %d of %d texels far from their centre's colour", n, centre_far,
	      6 * n * n);
	/* the corner markers where Table 8.19 puts them: texel (0.11 n, 0.11 n) of each face */
	if (n >= 64)
		for (int f = 0; f < 6; f++)
			for (int c = 0; c < 4; c++) {
				int i = (int)(0.11 * n), j = i;
				if (c & 1)
					i = n - 1 - i;
				if (c & 2)
					j = n - 1 - j;
				const uint8_t *p = faces[f] + ((size_t)j * n + i) * 4;
				for (int k = 0; k < 3; k++) {
					double v = 0.7 * tb_env_mark_color[c][k] + 0.3 * tb_env_face_tint[f][k];
					CHECK_NEAR("marker texel", u8(v), p[k], 1);
				}
			}
	uint8_t *none[6] = { faces[0], faces[1], faces[2], NULL, faces[4], faces[5] };
	CHECK(!tb_env_cube_faces(n, none), "a NULL face is refused");
	CHECK(!tb_env_cube_faces(0, faces), "n 0 is refused");
out:
	for (int f = 0; f < 6; f++)
		free(faces[f]);
}

/* The texel of face f one step past its edge (i or j is -1 or n), found on
 * the neighbouring face as the reference's seamless rule finds it. */
static const uint8_t *across_edge(uint8_t *const faces[6], int n, int f, int i, int j, int *f2)
{
	float r[3], s, t;
	tb_ref_cube_face_dir(f, (float)((i + 0.5) / n), (float)((j + 0.5) / n), r);
	*f2 = tb_ref_cube_face(r, &s, &t);
	int i2 = (int)floorf(s * n), j2 = (int)floorf(t * n);
	i2 = i2 < 0 ? 0 : i2 >= n ? n - 1 : i2;
	j2 = j2 < 0 ? 0 : j2 >= n ? n - 1 : j2;
	return faces[*f2] + ((size_t)j2 * n + i2) * 4;
}

/* The share of edge texel pairs (a face's edge texel and its neighbour
 * across the edge) whose colours, the face tints taken out, agree within
 * 0.08 per channel; also the count of pairs that stay on the same face
 * (0 for a cube). */
static double seam_agreement(uint8_t *const faces[6], int n, int *same_face)
{
	int pairs = 0, agree = 0;
	*same_face = 0;
	const float w = TB_ENV_TINT_WEIGHT;
	for (int f = 0; f < 6; f++)
		for (int e = 0; e < 4; e++)
			for (int k = 0; k < n; k++) {
				int i = e == 0 ? 0 : e == 1 ? n - 1 : k, j = e == 2 ? 0 : e == 3 ? n - 1 : k;
				int io = e == 0 ? -1 : e == 1 ? n : i, jo = e == 2 ? -1 : e == 3 ? n : j, f2;
				const uint8_t *a = faces[f] + ((size_t)j * n + i) * 4;
				const uint8_t *b = across_edge(faces, n, f, io, jo, &f2);
				*same_face += f2 == f;
				bool ok = true;
				for (int c = 0; c < 3; c++) {
					double ba = (a[c] / 255.0 - w * tb_env_face_tint[f][c]) / (1 - w);
					double bb = (b[c] / 255.0 - w * tb_env_face_tint[f2][c]) / (1 - w);
					ok = ok && fabs(ba - bb) < 0.08;
				}
				pairs++;
				agree += ok;
			}
	return (double)agree / pairs;
}

static void flip_vertically(uint8_t *img, int n)
{
	uint8_t row[4 * 256];
	for (int j = 0; j < n / 2; j++) {
		memcpy(row, img + (size_t)j * n * 4, (size_t)n * 4);
		memcpy(img + (size_t)j * n * 4, img + (size_t)(n - 1 - j) * n * 4, (size_t)n * 4);
		memcpy(img + (size_t)(n - 1 - j) * n * 4, row, (size_t)n * 4);
	}
}

/* Rotates a face by 90 degrees: texel (i, j) from (j, n - 1 - i). */
static void rotate90(uint8_t *img, int n)
{
	uint8_t *tmp = malloc((size_t)n * n * 4);
	memcpy(tmp, img, (size_t)n * n * 4);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			memcpy(img + ((size_t)j * n + i) * 4, tmp + ((size_t)(n - 1 - i) * n + j) * 4, 4);
	free(tmp);
}

static void test_seams(void)
{
	check_section = "seams";
	const int n = 48;
	uint8_t *faces[6];
	for (int f = 0; f < 6; f++)
		faces[f] = malloc((size_t)n * n * 4);
	tb_env_cube_faces(n, faces);
	int same;
	double good = seam_agreement(faces, n, &same);
	CHECK_INT("neighbours across an edge on the same face", 0, same);
	CHECK(good >= 0.95, "faces as made: %.3f of edge texel pairs agree (want >= 0.95)", good);
	printf("seams: %.3f of the edge texel pairs agree, faces as made (n %d)\n", good, n);

	/* the planted defects the seams must show */
	flip_vertically(faces[0], n);
	double flipped = seam_agreement(faces, n, &same);
	flip_vertically(faces[0], n);
	CHECK(flipped < good - 0.05, "+X upside down: %.3f agree, not clearly less than %.3f", flipped, good);

	rotate90(faces[4], n);
	double rotated = seam_agreement(faces, n, &same);
	for (int k = 0; k < 3; k++)
		rotate90(faces[4], n);
	CHECK(rotated < good - 0.05, "+Z rotated: %.3f agree, not clearly less than %.3f", rotated, good);

	uint8_t *swapped[6] = { faces[0], faces[1], faces[2], faces[3], faces[5], faces[4] };
	double swap = seam_agreement(swapped, n, &same);
	CHECK(swap < good - 0.05, "+Z and -Z swapped: %.3f agree, not clearly less than %.3f", swap, good);
	printf("seams: planted defects: +X flipped %.3f, +Z rotated %.3f, +Z/-Z swapped %.3f\n", flipped, rotated,
	       swap);
	for (int f = 0; f < 6; f++)
		free(faces[f]);
}

/* --- sphere map ----------------------------------------------------------- */

static void test_sphere_map(void)
{
	check_section = "sphere map";
	int bad = 0;
	double worst = 0;
	for (int k = 0; k < 20000; k++) {
		double u[3];
		rnd_unit(u);
		if (u[2] < -0.999) /* the rim: the map's inverse is ill-conditioned there */
			continue;
		float r[3] = { (float)u[0], (float)u[1], (float)u[2] }, st[2], back[3];
		tb_ref_sphere_map_st(r, st);
		bool in = tb_env_sphere_dir(st, back);
		double e = 0;
		for (int i = 0; i < 3; i++)
			e = fmax(e, fabs(back[i] - u[i]));
		worst = fmax(worst, e);
		if ((!in || e > 1e-4) && bad++ < 5)
			CHECK(false, "r (%g,%g,%g) -> st (%g, %g) -> (%g,%g,%g)", r[0], r[1], r[2], st[0], st[1],
			      back[0], back[1], back[2]);
	}
	CHECK(bad == 0, "%d directions do not come back (worst %g)", bad, worst);
	printf("sphere map: the inverse of tb_ref_sphere_map_st within %.2g over 20000 directions\n", worst);

	float r[3];
	CHECK(!tb_env_sphere_dir((const float[2]){ 0.02f, 0.03f }, r) && r[0] == 0 && r[1] == 0 && r[2] == -1,
	      "a corner of the map is outside the disc: r = (0, 0, -1)");
	CHECK(tb_env_sphere_dir((const float[2]){ 0.5f, 0.5f }, r) && fabsf(r[2] - 1) < 1e-7f,
	      "the centre is +z (straight back at the eye)");

	static const int sizes[] = { 16, 33 };
	const int S = TB_ENV_SUPERSAMPLE;
	for (size_t z = 0; z < 2; z++) {
		int n = sizes[z], off = 0;
		uint8_t *m = malloc((size_t)n * n * 4);
		if (!CHECK(tb_env_sphere_map(n, m), "tb_env_sphere_map(%d)", n)) {
			free(m);
			continue;
		}
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++) {
				double sum[3] = { 0, 0, 0 };
				for (int b = 0; b < S; b++)
					for (int a = 0; a < S; a++) {
						float st[2] = { (float)((i + (a + 0.5) / S) / n),
								(float)((j + (b + 0.5) / S) / n) },
						      d[3], c[3];
						tb_env_sphere_dir(st, d);
						tb_env_color(d, c);
						for (int k = 0; k < 3; k++)
							sum[k] += c[k] / (S * S);
					}
				const uint8_t *p = m + ((size_t)j * n + i) * 4;
				for (int k = 0; k < 3; k++)
					off += abs(p[k] - u8(sum[k])) > 1;
				off += p[3] != 255;
			}
		CHECK(off == 0, "n %d: %d channels off the 4x4 mean of their directions", n, off);
		float rim[3];
		tb_env_color((const float[3]){ 0, 0, -1 }, rim);
		for (int k = 0; k < 3; k++)
			CHECK_NEAR("the corner texel is the rim's colour (0, 0, -1)", u8(rim[k]), m[k], 0);
		free(m);
	}
	CHECK(!tb_env_sphere_map(0, (uint8_t[4]){ 0 }), "n 0 is refused");
}

/* --- hits ----------------------------------------------------------------- */

static void test_sphere_hit(void)
{
	check_section = "sphere hit";
	tb_env_reflector sp = { .shape = TB_ENV_SPHERE, .radius = 1.3f, .center = { 0.5f, -0.25f, 2 } };
	int hits = 0, bad = 0;
	for (int k = 0; k < 5000; k++) {
		double u[3], o[3], d[3], target[3];
		rnd_unit(u);
		for (int i = 0; i < 3; i++)
			o[i] = sp.center[i] + u[i] * (1.5 + 4 * rnd());
		rnd_unit(target);
		for (int i = 0; i < 3; i++)
			d[i] = sp.center[i] + target[i] * 1.6 * rnd() - o[i];
		double len = 0.5 + rnd() * 2;
		for (int i = 0; i < 3; i++)
			d[i] *= len; /* any length */
		/* closed form: |o + t d - c|^2 = R^2 */
		double oc[3] = { o[0] - sp.center[0], o[1] - sp.center[1], o[2] - sp.center[2] };
		double A = dot3(d, d), B = 2 * dot3(oc, d), C = dot3(oc, oc) - (double)sp.radius * sp.radius;
		double disc = B * B - 4 * A * C, t_ref = (-B - sqrt(disc)) / (2 * A);
		bool expect = disc >= 0 && t_ref > 0;
		float fo[3] = { (float)o[0], (float)o[1], (float)o[2] };
		float fd[3] = { (float)d[0], (float)d[1], (float)d[2] };
		float t, n[3], st[2];
		bool got = tb_env_hit(&sp, fo, fd, &t, n, st);
		if (got != expect) {
			/* a grazing ray may go either way within the float inputs' precision */
			if (!(disc >= 0 && disc < 1e-4 * B * B) && bad++ < 5)
				CHECK(false, "hit %d, expected %d (disc %g)", got, expect, disc);
			continue;
		}
		if (!got)
			continue;
		hits++;
		double p[3], nr[3];
		for (int i = 0; i < 3; i++) {
			p[i] = fo[i] + (double)t * fd[i];
			nr[i] = (p[i] - sp.center[i]) / sp.radius;
		}
		if (fabs(t - t_ref) > 1e-5 * (1 + t_ref) && bad++ < 5)
			CHECK(false, "t %g, closed form %g", t, t_ref);
		double nn[3] = { n[0], n[1], n[2] };
		if (angle_deg(nn, nr) > 0.01 && bad++ < 5)
			CHECK(false, "normal %g degrees off", angle_deg(nn, nr));
		/* mesh.h: s from +x towards -z around y, t from the south pole */
		double s_ref = atan2(-nr[2], nr[0]) / (2 * PI), t_st = acos(fmax(-1, fmin(1, -nr[1]))) / PI;
		s_ref -= floor(s_ref);
		if ((wrap_dist(st[0], s_ref) > 1e-4 || fabs(st[1] - t_st) > 1e-4) && bad++ < 5)
			CHECK(false, "st (%g, %g), expected (%g, %g)", st[0], st[1], s_ref, t_st);
	}
	CHECK(bad == 0, "%d sphere rays disagree with the closed form", bad);
	CHECK(hits > 1000, "only %d of 5000 rays hit", hits);

	/* from inside: the exit, outward normal */
	float t, n[3];
	CHECK(tb_env_hit(&sp, sp.center, (const float[3]){ 0, 0, 2 }, &t, n, NULL), "from the centre: a hit");
	CHECK_NEAR("from the centre: t in units of d", 0.65, t, 1e-6);
	CHECK_NEAR("from the centre: outward normal", 1, n[2], 1e-6);
	CHECK(!tb_env_hit(&sp, (const float[3]){ 0.5f, -0.25f, 5 }, (const float[3]){ 0, 0, 1 }, &t, n, NULL),
	      "pointing away: no hit");

	/* the texture coordinates of tb_mesh_sphere's vertices, from a ray along -normal */
	tb_mesh m;
	if (!CHECK(tb_mesh_sphere(&m, &(tb_mesh_desc){ .segments = 24, .rings = 12, .radius = 1.3f }), "mesh: %s",
		   m.error))
		return;
	int mbad = 0, n_mesh = 0;
	for (int v = 0; v < m.vertex_count; v++) {
		const float *x = m.vertices + (size_t)v * TB_MESH_FLOATS_PER_VERTEX;
		const float *vn = x + TB_MESH_NORMAL, *vst = x + TB_MESH_TEXCOORD;
		if (fabsf(vn[1]) > 0.999f)
			continue; /* the poles: the mesh gives each pole vertex its segment's s */
		float o[3], d[3], st[2];
		for (int i = 0; i < 3; i++)
			o[i] = x[i] + sp.center[i] + 0.5f * vn[i], d[i] = -vn[i];
		n_mesh++;
		if (!tb_env_hit(&sp, o, d, &t, n, st) || wrap_dist(st[0], vst[0]) > 1e-5 ||
		    fabsf(st[1] - vst[1]) > 1e-5) {
			if (mbad++ < 5)
				CHECK(false, "vertex %d st (%g, %g): hit st (%g, %g)", v, vst[0], vst[1], st[0], st[1]);
		}
	}
	CHECK(mbad == 0, "%d of %d sphere vertices: another st", mbad, n_mesh);
	tb_mesh_free(&m);
}

/* Nearest hit of a ray with the triangles of a mesh (Moller-Trumbore, in
 * double), placed at c; the interpolated vertex normal there. */
static bool mesh_hit(const tb_mesh *m, const float c[3], const double o[3], const double d[3], double *t_out,
		     double n_out[3])
{
	double best = INFINITY;
	for (int k = 0; k < m->index_count; k += 3) {
		const float *v[3];
		double p[3][3];
		for (int a = 0; a < 3; a++) {
			v[a] = m->vertices + (size_t)m->indices[k + a] * TB_MESH_FLOATS_PER_VERTEX;
			for (int i = 0; i < 3; i++)
				p[a][i] = (double)v[a][i] + c[i];
		}
		double e1[3], e2[3], s[3], h[3], q[3];
		for (int i = 0; i < 3; i++)
			e1[i] = p[1][i] - p[0][i], e2[i] = p[2][i] - p[0][i], s[i] = o[i] - p[0][i];
		h[0] = d[1] * e2[2] - d[2] * e2[1];
		h[1] = d[2] * e2[0] - d[0] * e2[2];
		h[2] = d[0] * e2[1] - d[1] * e2[0];
		double det = dot3(e1, h);
		if (fabs(det) < 1e-14)
			continue;
		/* a margin on the barycentric bounds: the rays aim at vertices */
		double u = dot3(s, h) / det;
		if (u < -1e-9 || u > 1 + 1e-9)
			continue;
		q[0] = s[1] * e1[2] - s[2] * e1[1];
		q[1] = s[2] * e1[0] - s[0] * e1[2];
		q[2] = s[0] * e1[1] - s[1] * e1[0];
		double w = dot3(d, q) / det;
		if (w < -1e-9 || u + w > 1 + 1e-9)
			continue;
		double t = dot3(e2, q) / det;
		if (t > 1e-9 && t < best) {
			best = t;
			for (int i = 0; i < 3; i++)
				n_out[i] = (1 - u - w) * v[0][TB_MESH_NORMAL + i] + u * v[1][TB_MESH_NORMAL + i] +
					   w * v[2][TB_MESH_NORMAL + i];
		}
	}
	*t_out = best;
	return best < INFINITY;
}

static void test_torus_hit(void)
{
	check_section = "torus hit";
	tb_env_reflector tor = {
		.shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 0.35f, .center = { 0.2f, 0.1f, -0.3f }
	};
	tb_mesh m;
	tb_mesh_desc md = { .segments = 96, .rings = 48, .radius = 1, .minor_radius = 0.35f };
	if (!CHECK(tb_mesh_torus(&m, &md), "mesh: %s", m.error))
		return;

	/* Rays from just off each vertex, aimed at it within 30 degrees of the
	 * inward normal: the nearest hit is the vertex itself (the surface
	 * cannot curve back across so short a ray), which lies on the torus. */
	int bad = 0, tested = 0;
	double worst_pos = 0, worst_ang = 0;
	for (int v = 0; v < m.vertex_count; v++) {
		const float *x = m.vertices + (size_t)v * TB_MESH_FLOATS_PER_VERTEX;
		const float *vn = x + TB_MESH_NORMAL, *vst = x + TB_MESH_TEXCOORD;
		double p[3], tilt[3], d[3];
		for (int i = 0; i < 3; i++)
			p[i] = (double)x[i] + tor.center[i];
		rnd_unit(tilt);
		for (int i = 0; i < 3; i++)
			d[i] = -vn[i] + 0.5 * tilt[i] * rnd();
		normalize3(d);
		if (-(d[0] * vn[0] + d[1] * vn[1] + d[2] * vn[2]) < cos(30 * PI / 180))
			continue;
		double k = 0.01 + 0.19 * rnd();
		float o[3], fd[3], t, n[3], st[2];
		for (int i = 0; i < 3; i++)
			o[i] = (float)(p[i] - k * d[i]), fd[i] = (float)d[i];
		tested++;
		if (!tb_env_hit(&tor, o, fd, &t, n, st)) {
			if (bad++ < 5)
				CHECK(false, "vertex %d: no hit", v);
			continue;
		}
		double e = 0, nn[3] = { n[0], n[1], n[2] }, vnn[3] = { vn[0], vn[1], vn[2] };
		for (int i = 0; i < 3; i++)
			e = fmax(e, fabs(o[i] + (double)t * fd[i] - p[i]));
		worst_pos = fmax(worst_pos, e);
		worst_ang = fmax(worst_ang, angle_deg(nn, vnn));
		if ((e > 1e-4 || angle_deg(nn, vnn) > 0.1 || wrap_dist(st[0], vst[0]) > 1e-4 ||
		     wrap_dist(st[1], vst[1]) > 1e-4) &&
		    bad++ < 5)
			CHECK(false, "vertex %d: %g off, normal %g degrees off, st (%g, %g) vs (%g, %g)", v, e,
			      angle_deg(nn, vnn), st[0], st[1], vst[0], vst[1]);
	}
	CHECK(bad == 0, "%d of %d near rays miss the vertex they aim at", bad, tested);
	CHECK(tested > m.vertex_count / 2, "only %d vertices tested", tested);
	printf("torus: near rays at %d vertices: hit within %.2g of the vertex, normal within %.2g degrees\n", tested,
	       worst_pos, worst_ang);

	/* Rays from afar aimed at vertices: the nearest hit against the mesh's
	 * triangles, within the tessellation's error. */
	int far_bad = 0, far_hits = 0, disagree = 0, nfar = 400;
	double worst_far = 0, worst_far_ang = 0;
	for (int k = 0; k < nfar; k++) {
		int v = (int)(rnd() * (m.vertex_count - 1));
		const float *x = m.vertices + (size_t)v * TB_MESH_FLOATS_PER_VERTEX;
		double u[3], o[3], d[3];
		rnd_unit(u);
		for (int i = 0; i < 3; i++) {
			o[i] = tor.center[i] + u[i] * (2 + 3 * rnd());
			d[i] = (double)x[i] + tor.center[i] - o[i];
		}
		normalize3(d);
		float fo[3] = { (float)o[0], (float)o[1], (float)o[2] };
		float fd[3] = { (float)d[0], (float)d[1], (float)d[2] };
		for (int i = 0; i < 3; i++)
			o[i] = fo[i], d[i] = fd[i];
		float t, n[3];
		double tm, nm[3];
		bool a = tb_env_hit(&tor, fo, fd, &t, n, NULL), b = mesh_hit(&m, tor.center, o, d, &tm, nm);
		if (a != b) {
			/* only a ray grazing the silhouette may pass between mesh and torus */
			double ga = a ? fabs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) : 0;
			double gb = b ? fabs(dot3(d, nm)) / sqrt(dot3(nm, nm)) : 0;
			disagree++;
			if ((ga > 0.15 || gb > 0.15) && far_bad++ < 5)
				CHECK(false, "ray %d: torus %d, mesh %d, and not grazing (|d.n| %g, %g)", k, a, b, ga,
				      gb);
			continue;
		}
		if (!a)
			continue;
		far_hits++;
		/* the hit lies on the torus */
		double q[3];
		for (int i = 0; i < 3; i++)
			q[i] = o[i] + (double)t * d[i] - tor.center[i];
		double rho = sqrt(q[0] * q[0] + q[2] * q[2]);
		double off = fabs(sqrt((rho - tor.radius) * (rho - tor.radius) + q[1] * q[1]) - tor.minor_radius);
		if (off > 1e-5 && far_bad++ < 5)
			CHECK(false, "ray %d: the hit lies %g off the torus", k, off);
		/* The mesh's flat triangles lie within about 1e-3 of the torus
		 * (inside it on the outer half, outside on the inner half); a ray
		 * at incidence i meets the two about 1e-3 / cos i apart, and a ray
		 * near the silhouette may meet one where it misses the other. Within
		 * 75 degrees of the normal: 0.01 in t and 3 degrees; more grazing
		 * rays (at either hit) are only checked to hit the torus itself. */
		double nn[3] = { n[0], n[1], n[2] }, cosi = fabs(dot3(d, nn));
		if (cosi < cos(75 * PI / 180) || fabs(dot3(d, nm)) < cos(75 * PI / 180) * sqrt(dot3(nm, nm)))
			continue;
		worst_far = fmax(worst_far, fabs(t - tm));
		worst_far_ang = fmax(worst_far_ang, angle_deg(nn, nm));
		if ((fabs(t - tm) > 0.01 || angle_deg(nn, nm) > 3) && far_bad++ < 5)
			CHECK(false, "ray %d (cos i %g): t %g, mesh %g; normal %g degrees off", k, cosi, t, tm,
			      angle_deg(nn, nm));
	}
	CHECK(far_bad == 0, "%d of %d far rays disagree with the mesh", far_bad, far_hits);
	CHECK(disagree <= nfar / 25, "%d of %d far rays hit one of torus and mesh only", disagree, nfar);
	CHECK(far_hits > nfar / 2, "only %d of %d far rays hit", far_hits, nfar);
	printf("torus: %d far rays: %d hit, %d (grazing) hit only one of torus and mesh; within 75 degrees of "
	       "the normal |t - t_mesh| <= %.2g, normals within %.2g degrees\n",
	       nfar, far_hits, disagree, worst_far, worst_far_ang);
	tb_mesh_free(&m);

	/* closed cases: down the axis through the hole (a miss), along x through both tubes */
	float t, n[3], st[2];
	tb_env_reflector c0 = { .shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 0.35f };
	CHECK(!tb_env_hit(&c0, (const float[3]){ 0, 5, 0 }, (const float[3]){ 0, -1, 0 }, &t, n, st),
	      "down the axis: through the hole");
	CHECK(tb_env_hit(&c0, (const float[3]){ -5, 0, 0 }, (const float[3]){ 1, 0, 0 }, &t, n, st),
	      "along x: a hit");
	CHECK_NEAR("along x: t at the outer equator of -x", 5 - 1.35, t, 1e-5);
	CHECK_NEAR("along x: normal -x", -1, n[0], 1e-6);
	CHECK_NEAR("along x: s at -x is 1/2", 0.5, st[0], 1e-6);
	CHECK_NEAR("along x: t on the outer equator is 0", 0, wrap_dist(st[1], 0), 1e-6);
	CHECK(tb_env_hit(&c0, (const float[3]){ -1, 0, 0 }, (const float[3]){ 2, 0, 0 }, &t, n, st),
	      "from inside the tube: a hit");
	CHECK_NEAR("from inside the tube: its inner wall, t in units of d", 0.35 / 2, t, 1e-5);
	CHECK_NEAR("from inside the tube: the outward normal points to the axis", 1, n[0], 1e-6);
	CHECK_NEAR("the inner equator: t = 1/2", 0.5, st[1], 1e-6);
	tb_env_reflector badt = { .shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 1 };
	CHECK(!tb_env_hit(&badt, (const float[3]){ -5, 0, 0 }, (const float[3]){ 1, 0, 0 }, &t, n, st),
	      "a tube as thick as the ring: invalid, no hit");
	CHECK(!tb_env_hit(&c0, (const float[3]){ -5, 0, 0 }, (const float[3]){ 0, 0, 0 }, &t, n, st),
	      "a zero direction: no hit");
}

/* --- the ideal ------------------------------------------------------------ */

static void checker(const void *ctx, const float st[2], float rgb[3])
{
	(void)ctx;
	int c = ((int)floorf(st[0] * 8) + (int)floorf(st[1] * 4)) & 1;
	rgb[0] = rgb[1] = rgb[2] = c ? 0.9f : 0.1f;
}

static void test_ideal_sphere(void)
{
	check_section = "ideal sphere";
	/* seen from the front and a little above and to the side, so that
	 * straight back towards the eye is none of the environment's edges */
	tb_env_reflector sp = { .shape = TB_ENV_SPHERE, .radius = 1, .center = { 0.1f, 0.2f, -0.1f } };
	double toward[3] = { 0.42, 0.38, 0.82 };
	normalize3(toward);
	float eye[3];
	for (int i = 0; i < 3; i++)
		eye[i] = (float)(sp.center[i] + 3.5 * toward[i]);
	tb_camera cam = tb_camera_make(&(tb_camera_desc){ .eye = tb_v3(eye[0], eye[1], eye[2]),
							 .target = tb_v3(sp.center[0], sp.center[1], sp.center[2]),
							 .fovy_deg = 45 });
	const int w = 65, h = 65;
	uint8_t *img = malloc((size_t)w * h * 4), *img4 = malloc((size_t)w * h * 4);
	const float bg[3] = { 0.2f, 0.6f, 0.4f };
	tb_env_ideal_desc d = { .reflector = &sp, .view_proj = cam.view_proj, .eye = { eye[0], eye[1], eye[2] },
				.width = w, .height = h, .ss = 1, .mix = 0.75f, .base = checker, .background = bg };
	char err[160] = "";
	if (!CHECK(tb_env_ideal(&d, img, err, sizeof err), "ideal: %s", err))
		goto out;

	/* the centre pixel: its ray through the sphere's centre reflects straight back */
	float back[3], st[2], c[3], tt, n[3];
	float fto[3] = { (float)toward[0], (float)toward[1], (float)toward[2] }, dir[3];
	for (int i = 0; i < 3; i++)
		dir[i] = -fto[i];
	tb_env_color(fto, back);
	CHECK(tb_env_hit(&sp, eye, dir, &tt, n, st), "the centre ray hits");
	checker(NULL, st, c);
	const uint8_t *p = img + ((size_t)(h / 2) * w + w / 2) * 4;
	for (int k = 0; k < 3; k++)
		CHECK_NEAR("centre pixel: 0.75 env(toward the eye) + 0.25 base", u8(0.75 * back[k] + 0.25 * c[k]), p[k],
			   1);
	CHECK_INT("alpha", 255, p[3]);
	/* the corner, outside the silhouette: the background */
	for (int k = 0; k < 3; k++)
		CHECK_NEAR("corner pixel: the background", u8(bg[k]), img[k], 0);

	/* supersampled: the centre stays (the environment is smooth there) */
	d.ss = 0;
	if (CHECK(tb_env_ideal(&d, img4, err, sizeof err), "ideal ss 4: %s", err)) {
		const uint8_t *q = img4 + ((size_t)(h / 2) * w + w / 2) * 4;
		for (int k = 0; k < 3; k++)
			CHECK_NEAR("centre pixel at ss 4: a checker square's inside, the same", p[k], q[k], 2);
		/* the silhouette is antialiased: some pixels lie strictly between background and surface */
		int partial = 0;
		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++) {
				const uint8_t *a = img + ((size_t)y * w + x) * 4, *b = img4 + ((size_t)y * w + x) * 4;
				bool a_bg = a[0] == u8(bg[0]) && a[1] == u8(bg[1]) && a[2] == u8(bg[2]);
				bool b_bg = b[0] == u8(bg[0]) && b[1] == u8(bg[1]) && b[2] == u8(bg[2]);
				partial += a_bg != b_bg;
			}
		CHECK(partial > 20, "ss 4 changes the silhouette's coverage: %d pixels", partial);
	}

	/* no background: the environment directly, along the corner pixel's centre ray */
	d.ss = 1;
	d.background = NULL;
	d.base = NULL;
	if (CHECK(tb_env_ideal(&d, img4, err, sizeof err), "ideal without background: %s", err)) {
		tb_mat4 inv = tb_mat4_inverse(cam.view_proj);
		float nr[4], fr[4], x = 1.0f / w - 1, y = 1.0f / h - 1;
		tb_mat4_apply(inv, (const float[3]){ x, y, -1 }, 1, nr);
		tb_mat4_apply(inv, (const float[3]){ x, y, 1 }, 1, fr);
		float dd[3], e[3];
		for (int k = 0; k < 3; k++)
			dd[k] = fr[k] / fr[3] - nr[k] / nr[3];
		tb_env_color(dd, e);
		for (int k = 0; k < 3; k++)
			CHECK_NEAR("corner pixel: env(d)", u8(e[k]), img4[k], 1);
		const uint8_t *q = img4 + ((size_t)(h / 2) * w + w / 2) * 4;
		for (int k = 0; k < 3; k++)
			CHECK_NEAR("centre pixel, base NULL: 0.75 env(toward the eye)", u8(0.75 * back[k]), q[k], 1);
	}

	/* refusals, each with its reason, the output untouched */
	memset(img4, 7, 4);
	tb_env_ideal_desc e = d;
	e.ss = 17;
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "ss 17"), "ss 17 refused: '%s'", err);
	e = d, e.mix = 1.5f;
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "mix"), "mix 1.5 refused: '%s'", err);
	e = d, e.eye[0] += 1;
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "eye"), "an eye off the camera refused: '%s'",
	      err);
	e = d, e.view_proj = (tb_mat4){ { 0 } };
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "singular"), "a zero view_proj refused: '%s'",
	      err);
	tb_env_reflector bad = { .shape = TB_ENV_SPHERE, .radius = -1 };
	e = d, e.reflector = &bad;
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "reflector"), "radius -1 refused: '%s'", err);
	e = d, e.width = 0;
	CHECK(!tb_env_ideal(&e, img4, err, sizeof err) && strstr(err, "size"), "width 0 refused: '%s'", err);
	CHECK(!tb_env_ideal(&d, NULL, NULL, 0), "a NULL output refused (err NULL)");
	CHECK(img4[0] == 7 && img4[3] == 7, "a refusal leaves the output untouched");
out:
	free(img);
	free(img4);
}

/* The torus seen from above and in front, so that its inner side shows. */
static tb_env_ideal_desc torus_view(const tb_env_reflector *tor, int w, int h, tb_camera *cam)
{
	*cam = tb_camera_make(&(tb_camera_desc){ .eye = tb_v3(0, 1.6f, 2.6f), .target = tb_v3(0, 0, 0), .fovy_deg = 45,
						 .aspect = (float)w / (float)h });
	return (tb_env_ideal_desc){ .reflector = tor, .view_proj = cam->view_proj, .eye = { 0, 1.6f, 2.6f },
				    .width = w, .height = h, .ss = 4, .mix = 0.8f, .base = checker };
}

/* Whether any of pixel (px, py)'s ss x ss rays (as tb_env_ideal places
 * them) hits the torus on its inner side (nearer the axis than the ring),
 * with a margin. */
static bool pixel_sees_inner(const tb_env_ideal_desc *d, int px, int py)
{
	tb_mat4 inv = tb_mat4_inverse(d->view_proj);
	for (int sy = 0; sy < d->ss; sy++)
		for (int sx = 0; sx < d->ss; sx++) {
			float x = (float)((px + (sx + 0.5) / d->ss) / d->width * 2 - 1);
			float y = (float)((py + (sy + 0.5) / d->ss) / d->height * 2 - 1);
			float nr[4], fr[4], dir[3], t;
			tb_mat4_apply(inv, (const float[3]){ x, y, -1 }, 1, nr);
			tb_mat4_apply(inv, (const float[3]){ x, y, 1 }, 1, fr);
			for (int k = 0; k < 3; k++)
				dir[k] = fr[k] / fr[3] - nr[k] / nr[3];
			if (!tb_env_hit(d->reflector, d->eye, dir, &t, NULL, NULL))
				continue;
			double p[3];
			for (int k = 0; k < 3; k++)
				p[k] = d->eye[k] + (double)t * dir[k] - d->reflector->center[k];
			if (sqrt(p[0] * p[0] + p[2] * p[2]) < d->reflector->radius + 0.02)
				return true;
		}
	return false;
}

static void test_second_bounce(void)
{
	check_section = "second bounce";
	tb_env_reflector tor = { .shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 0.4f };
	tb_camera cam;
	const int w = 96, h = 72;
	tb_env_ideal_desc d = torus_view(&tor, w, h, &cam);
	uint8_t *one = malloc((size_t)w * h * 4), *two = malloc((size_t)w * h * 4);
	char err[160] = "";
	bool ok = CHECK(tb_env_ideal(&d, one, err, sizeof err), "one bounce: %s", err);
	d.second_bounce = true;
	ok = CHECK(tb_env_ideal(&d, two, err, sizeof err), "two bounces: %s", err) && ok;
	if (ok) {
		int changed = 0, outside = 0;
		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++) {
				size_t i = ((size_t)y * w + x) * 4;
				if (!memcmp(one + i, two + i, 3))
					continue;
				changed++;
				if (!pixel_sees_inner(&d, x, y) && outside++ < 5)
					CHECK(false, "pixel (%d, %d) changed but none of its rays meets the inner side",
					      x, y);
			}
		CHECK_INT("changed pixels whose rays miss the torus's inner side", 0, outside);
		CHECK(changed > w * h / 100, "the second bounce changes %d pixels, expected some of the inner side",
		      changed);
		printf("second bounce: %d of %d pixels change, all where rays meet the torus's inner side\n", changed,
		       w * h);
	}

	/* The values, at one ray per pixel: where the test finds the centre
	 * ray's reflection meeting the torus again, the one-bounce image holds
	 * mix env(R) + (1 - mix) base and the two-bounce one mix (the second
	 * point's own colour) + (1 - mix) base. The test's rays are float, the
	 * ideal's double: a few pixels on hard edges may differ. */
	d.ss = 1;
	d.second_bounce = false;
	ok = tb_env_ideal(&d, one, err, sizeof err);
	d.second_bounce = true;
	ok = ok && tb_env_ideal(&d, two, err, sizeof err);
	if (CHECK(ok, "ss 1: %s", err)) {
		tb_mat4 inv = tb_mat4_inverse(d.view_proj);
		int rehit = 0, match = 0;
		for (int py = 0; py < h; py++)
			for (int px = 0; px < w; px++) {
				float x = (float)((px + 0.5) / w * 2 - 1), y = (float)((py + 0.5) / h * 2 - 1);
				float nr[4], fr[4], dir[3], t, n[3], st[2], t2, n2[3], st2[2];
				tb_mat4_apply(inv, (const float[3]){ x, y, -1 }, 1, nr);
				tb_mat4_apply(inv, (const float[3]){ x, y, 1 }, 1, fr);
				for (int k = 0; k < 3; k++)
					dir[k] = fr[k] / fr[3] - nr[k] / nr[3];
				double dd[3] = { dir[0], dir[1], dir[2] };
				normalize3(dd);
				for (int k = 0; k < 3; k++)
					dir[k] = (float)dd[k];
				if (!tb_env_hit(&tor, d.eye, dir, &t, n, st))
					continue;
				float p[3], R[3], o2[3], R2[3], e1[3], e2[3], b1[3], b2[3];
				for (int k = 0; k < 3; k++)
					p[k] = d.eye[k] + t * dir[k];
				tb_ref_reflect(dir, n, R);
				for (int k = 0; k < 3; k++)
					o2[k] = p[k] + 1e-4f * n[k];
				if (!tb_env_hit(&tor, o2, R, &t2, n2, st2))
					continue;
				rehit++;
				double lR = sqrt((double)R[0] * R[0] + (double)R[1] * R[1] + (double)R[2] * R[2]);
				for (int k = 0; k < 3; k++)
					R[k] = (float)(R[k] / lR);
				tb_ref_reflect(R, n2, R2);
				tb_env_color(R, e1);
				tb_env_color(R2, e2);
				checker(NULL, st, b1);
				checker(NULL, st2, b2);
				size_t at = ((size_t)py * w + px) * 4;
				const uint8_t *a = one + at, *b = two + at;
				bool same = true;
				for (int k = 0; k < 3; k++) {
					double v1 = d.mix * e1[k] + (1 - d.mix) * b1[k];
					double v2 = d.mix * (d.mix * e2[k] + (1 - d.mix) * b2[k]) + (1 - d.mix) * b1[k];
					same = same && abs(a[k] - u8(v1)) <= 2 && abs(b[k] - u8(v2)) <= 2;
				}
				match += same;
			}
		CHECK(rehit > 50, "only %d centre rays reflect onto the torus", rehit);
		CHECK(match >= 0.9 * rehit, "%d of %d pixels whose reflection meets the torus again hold the one- and "
		      "two-bounce values", match, rehit);
		printf("second bounce: %d of %d pixels whose reflection meets the torus again hold the expected "
		       "one- and two-bounce values\n",
		       match, rehit);
	}
	free(one);
	free(two);
}

static void test_timing(void)
{
	check_section = "timing";
	tb_env_reflector tor = { .shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 0.4f };
	tb_camera cam;
	tb_env_ideal_desc d = torus_view(&tor, 256, 256, &cam);
	uint8_t *img = malloc(256 * 256 * 4);
	char err[160] = "";
	double best = INFINITY, best2 = INFINITY;
	for (int k = 0; k < 3; k++) {
		d.second_bounce = false;
		double t0 = now_s();
		bool ok = tb_env_ideal(&d, img, err, sizeof err);
		double t1 = now_s();
		d.second_bounce = true;
		ok = tb_env_ideal(&d, img, err, sizeof err) && ok;
		double t2 = now_s();
		if (!CHECK(ok, "ideal: %s", err))
			break;
		best = fmin(best, t1 - t0);
		best2 = fmin(best2, t2 - t1);
	}
	printf("timing: ideal of the torus, 256x256, ss 4: %.3f s (second bounce %.3f s), best of 3\n", best, best2);
	/* printed, not asserted: a time limit here fails whenever ctest runs
	 * other tests beside it; the run reports each case's ideal_ms */
	const int n = 256;
	uint8_t *faces[6];
	for (int f = 0; f < 6; f++)
		faces[f] = malloc((size_t)n * n * 4);
	double t0 = now_s();
	tb_env_cube_faces(n, faces);
	double t1 = now_s();
	tb_env_sphere_map(n, faces[0]);
	double t2 = now_s();
	printf("timing: six %dx%d cube faces %.3f s, a %dx%d sphere map %.3f s (4x4 sub-texels each)\n", n, n, t1 - t0,
	       n, n, t2 - t1);
	for (int f = 0; f < 6; f++)
		free(faces[f]);
	free(img);
}

int main(void)
{
	test_color();
	test_face_inverse();
	test_faces_texels(1);
	test_faces_texels(13);
	test_faces_texels(64);
	test_seams();
	test_sphere_map();
	test_sphere_hit();
	test_torus_hit();
	test_ideal_sphere();
	test_second_bounce();
	test_timing();
	return check_summary();
}

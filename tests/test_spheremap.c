/* test_spheremap.c - environment-map coordinates against ../shared/SPEC.md:
 * the sphere-map example and formula (bench/ref/envmap.c), the reflection
 * vector, and the cube-map example through tb_ref_cube_face.
 *
 * Besides the examples, two properties that follow from the formulas and
 * that a wrong sign or a missing term breaks: for a unit r the point lies
 * (1 - rz) / 8 from the map's centre (squared), and with the eye looking
 * down -z a surface of unit normal n maps to (nx/2 + 1/2, ny/2 + 1/2).
 * Standalone: exit status 0 when every check passes.
 */
#include "check.h"
#include "bench/ref/ref.h"

#include <math.h>
#include <stdint.h>

static uint32_t rng_state = 12345u;

/* Uniform in [-1, 1] (xorshift32). */
static float rnd_signed(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 17;
	rng_state ^= rng_state << 5;
	return (float)((double)rng_state / 4294967295.0 * 2.0 - 1.0);
}

/* A random unit vector (rejection from the cube, then normalised). */
static void rnd_unit(float v[3])
{
	double l2;
	do {
		for (int k = 0; k < 3; k++)
			v[k] = rnd_signed();
		l2 = (double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2];
	} while (l2 < 1e-4 || l2 > 1.0);
	for (int k = 0; k < 3; k++)
		v[k] = (float)(v[k] / sqrt(l2));
}

static double dot3(const float a[3], const float b[3])
{
	return (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2];
}

static void test_sphere_map_examples(void)
{
	float st[2];
	check_section = "sphere map";
	/* SPEC.md: for r = (0.287, -0.944, 0.164): s = 0.594, t = 0.191 (3 decimals) */
	tb_ref_sphere_map_st((const float[3]){ 0.287f, -0.944f, 0.164f }, st);
	CHECK_NEAR("SPEC example (0.287,-0.944,0.164): s", 0.594, st[0], 5e-4);
	CHECK_NEAR("SPEC example (0.287,-0.944,0.164): t", 0.191, st[1], 5e-4);
	/* by hand: m = 2 sqrt(0.287^2 + 0.944^2 + 1.164^2) = 3.0518202 */
	CHECK_NEAR("SPEC example s, 6 decimals", 0.287 / 3.0518202 + 0.5, st[0], 1e-6);
	CHECK_NEAR("SPEC example t, 6 decimals", -0.944 / 3.0518202 + 0.5, st[1], 1e-6);

	static const struct {
		float r[3], s, t;
	} cases[] = {
		{ { 0, 0, 1 }, 0.5f, 0.5f },                    /* straight back at the eye: the centre */
		{ { 1, 0, 0 }, 0.8535534f, 0.5f },              /* m = 2 sqrt 2: s = 1/(2 sqrt 2) + 1/2 */
		{ { 0, -1, 0 }, 0.5f, 0.1464466f },             /* t = -1/(2 sqrt 2) + 1/2 */
		{ { -0.6f, 0.8f, 0 }, 0.2878680f, 0.7828427f }, /* m = 2 sqrt 2 */
		{ { 0, 0, -1 }, 1.0f, 0.5f },                   /* m = 0: the rim point from +x */
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		char what[96];
		tb_ref_sphere_map_st(cases[k].r, st);
		snprintf(what, sizeof what, "s of (%g,%g,%g)", cases[k].r[0], cases[k].r[1], cases[k].r[2]);
		CHECK_NEAR(what, cases[k].s, st[0], 1e-6);
		snprintf(what, sizeof what, "t of (%g,%g,%g)", cases[k].r[0], cases[k].r[1], cases[k].r[2]);
		CHECK_NEAR(what, cases[k].t, st[1], 1e-6);
	}
}

/* A unit r lands at squared distance (rx^2 + ry^2) / m^2 = (1 - rz) / 8 from
 * the centre: inside the disc of radius 1/2, on its rim only for -z. */
static void test_sphere_map_disc(void)
{
	int bad = 0;
	check_section = "sphere map";
	for (int n = 0; n < 100000; n++) {
		float r[3], st[2];
		rnd_unit(r);
		if (r[2] < -0.999f) /* m near 0: s and t lose their digits */
			continue;
		tb_ref_sphere_map_st(r, st);
		double ds = st[0] - 0.5, dt = st[1] - 0.5, want = (1.0 - r[2]) / 8.0;
		if (!(fabs(ds * ds + dt * dt - want) <= 1e-6) && bad++ < 5)
			CHECK(false, "r = (%.7g,%.7g,%.7g): |st - 1/2|^2 = %.9g, expected (1 - rz)/8 = %.9g", r[0],
			      r[1], r[2], ds * ds + dt * dt, want);
	}
	CHECK(bad == 0, "%d of 100000 unit directions off the (1 - rz)/8 circle", bad);
}

static void test_reflect(void)
{
	float r[3];
	check_section = "reflect";
	tb_ref_reflect((const float[3]){ 0, 0, -1 }, (const float[3]){ 0, 0, 1 }, r);
	CHECK(r[0] == 0 && r[1] == 0 && r[2] == 1, "reflect (0,0,-1) about (0,0,1): (%g,%g,%g), expected (0,0,1)", r[0],
	      r[1], r[2]);
	tb_ref_reflect((const float[3]){ 1, -1, 0 }, (const float[3]){ 0, 1, 0 }, r);
	CHECK(r[0] == 1 && r[1] == 1 && r[2] == 0, "reflect (1,-1,0) about (0,1,0): (%g,%g,%g), expected (1,1,0)", r[0],
	      r[1], r[2]);
	/* I - 2 (N.I) N keeps the length, flips the normal component, keeps the tangential one */
	int bad = 0;
	for (int k = 0; k < 100000; k++) {
		float i[3], n[3];
		rnd_unit(i);
		rnd_unit(n);
		tb_ref_reflect(i, n, r);
		double in = dot3(i, n), rn = dot3(r, n), t[3];
		for (int c = 0; c < 3; c++)
			t[c] = (r[c] - rn * n[c]) - (i[c] - in * n[c]);
		bool ok = fabs(dot3(r, r) - 1.0) <= 1e-5 && fabs(rn + in) <= 1e-6 &&
			  fabs(t[0]) + fabs(t[1]) + fabs(t[2]) <= 1e-5;
		if (!ok && bad++ < 5)
			CHECK(false, "reflect (%.7g,%.7g,%.7g) about (%.7g,%.7g,%.7g) = (%.7g,%.7g,%.7g)", i[0], i[1],
			      i[2], n[0], n[1], n[2], r[0], r[1], r[2]);
	}
	CHECK(bad == 0, "%d of 100000 reflections wrong", bad);
}

/* The whole fixed-function path (SPEC.md: u unit eye-space position, n'
 * the normal, r = u - 2 n' (n' . u)): looking down -z, r = (2 nz nx,
 * 2 nz ny, 2 nz^2 - 1), m = 4 nz, so s = nx/2 + 1/2 and t = ny/2 + 1/2. */
static void test_sphere_map_normals(void)
{
	const float u[3] = { 0, 0, -1 };
	int bad = 0, n_tested = 0;
	check_section = "sphere map";
	while (n_tested < 100000) {
		float n[3], r[3], st[2];
		rnd_unit(n);
		if (n[2] < 0.05f) /* facing away, or grazing (m = 4 nz near 0) */
			continue;
		n_tested++;
		tb_ref_reflect(u, n, r);
		tb_ref_sphere_map_st(r, st);
		double ws = n[0] / 2.0 + 0.5, wt = n[1] / 2.0 + 0.5;
		if (!(fabs(st[0] - ws) <= 2e-6 && fabs(st[1] - wt) <= 2e-6) && bad++ < 5)
			CHECK(false, "normal (%.7g,%.7g,%.7g): st (%.7g,%.7g), expected (%.7g,%.7g)", n[0], n[1], n[2],
			      st[0], st[1], ws, wt);
	}
	CHECK(bad == 0, "%d of 100000 normals off (nx/2 + 1/2, ny/2 + 1/2)", bad);
}

static void test_cube_example(void)
{
	float s, t;
	check_section = "cube map";
	/* SPEC.md: R = (0.287, -0.944, 0.164) -> -Y, s = 0.6520, t = 0.4131 (4 decimals) */
	int face = tb_ref_cube_face((const float[3]){ 0.287f, -0.944f, 0.164f }, &s, &t);
	CHECK_INT("SPEC cube example: face -Y (3)", 3, face);
	CHECK_NEAR("SPEC cube example: s", 0.6520, s, 5e-5);
	CHECK_NEAR("SPEC cube example: t", 0.4131, t, 5e-5);
	/* -Y: sc = +rx, tc = -rz, |ma| = 0.944 */
	CHECK_NEAR("SPEC cube example: s = (0.287/0.944 + 1)/2", (0.287 / 0.944 + 1) / 2, s, 1e-6);
	CHECK_NEAR("SPEC cube example: t = (-0.164/0.944 + 1)/2", (-0.164 / 0.944 + 1) / 2, t, 1e-6);
}

int main(void)
{
	test_sphere_map_examples();
	test_sphere_map_disc();
	test_reflect();
	test_sphere_map_normals();
	test_cube_example();
	return check_summary();
}

/* test_relief.c - bump mapping's relief (bench/scene/relief.h) and its
 * ray-cast true surface (bench/scene/relief_ideal.h): the height field's
 * values, period and derivatives; the baked maps at known texels; the
 * torus's texture coordinates against tb_mesh_torus's; the ray caster on
 * flat fields, where the surface and its normal are known exactly. */
#include "bench/scene/relief.h"
#include "bench/scene/relief_ideal.h"
#include "bench/ref/ref.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static double frand(unsigned *seed)
{
	*seed = *seed * 1664525u + 1013904223u;
	return (double)(*seed >> 8) / (double)(1u << 24);
}

static double h_at(double u, double v)
{
	double h, du, dv;
	tb_relief_height(u, v, &h, &du, &dv);
	return h;
}

static void field(void)
{
	check_section = "field";
	CHECK_NEAR("mortar at a joint", 0.0, h_at(0, 0), 1e-12);
	CHECK_NEAR("a brick's face", TB_RELIEF_BRICK, h_at(0.1, 0.06), 1e-12);
	CHECK_NEAR("the top of bump (0, 0)", 1.0, h_at(0.25, 0.125), 1e-12);
	unsigned seed = 7;
	double worst_period = 0, worst_grad = 0;
	bool in_range = true;
	for (int i = 0; i < 4000; i++) {
		double u = frand(&seed) * 3 - 1, v = frand(&seed) * 3 - 1, h, du, dv, e = 1e-6;
		tb_relief_height(u, v, &h, &du, &dv);
		in_range &= h >= 0 && h <= 1;
		worst_period = fmax(worst_period, fabs(h - h_at(u + 1, v - 2)));
		/* C1 everywhere (smoothstep bevels, (1 - q)^2 bumps): central differences agree */
		double fu = (h_at(u + e, v) - h_at(u - e, v)) / (2 * e),
		       fv = (h_at(u, v + e) - h_at(u, v - e)) / (2 * e);
		worst_grad = fmax(worst_grad, fmax(fabs(fu - du), fabs(fv - dv)) / (1 + fabs(du) + fabs(dv)));
	}
	CHECK(in_range, "heights in [0, 1]");
	CHECK(worst_period < 1e-9, "period 1 in u and v: worst difference %g", worst_period);
	CHECK(worst_grad < 1e-4, "derivatives against central differences: worst relative error %g", worst_grad);
}

static void maps(void)
{
	check_section = "maps";
	int n = 64;
	uint8_t *h = malloc((size_t)n * n * 4), *up = malloc((size_t)n * n * 4), *down = malloc((size_t)n * n * 4);
	if (!CHECK(h && up && down, "memory")) {
		free(h), free(up), free(down);
		return;
	}
	tb_relief_bake_height(n, h);
	tb_relief_bake_normal(n, TB_RELIEF_SCALE, 1, up);
	tb_relief_bake_normal(n, TB_RELIEF_SCALE, -1, down);
	/* texel (i, j) covers u in [i / n, (i + 1) / n), row j is t = j / n (row 0 = t = 0) */
	const uint8_t *mortar = &h[0], *face = &h[(3 * n + 6) * 4], *flat = &up[(3 * n + 6) * 4];
	CHECK(mortar[0] == 0 && mortar[3] == 255, "height in the mortar corner: %d", mortar[0]);
	CHECK(face[0] == 191 && face[1] == 191 && face[2] == 191, "height on a brick's face: %d", face[0]);
	CHECK(flat[0] == 128 && flat[1] == 128 && flat[2] == 255, "normal on a face: %d,%d,%d", flat[0], flat[1],
	      flat[2]);
	/* the left bevel of the brick at u = 0.5 rises along +u: its normal leans to -u (red below 128) */
	const uint8_t *bevel = &up[(3 * n + 33) * 4];
	CHECK(bevel[0] < 100 && abs(bevel[1] - 128) <= 1, "normal on a rising bevel: %d,%d", bevel[0], bevel[1]);
	/* the bottom bevel of row 0 rises along +v: green below 128 (up), above (down) */
	const uint8_t *gu = &up[(1 * n + 6) * 4], *gd = &down[(1 * n + 6) * 4];
	CHECK(gu[1] < 100 && abs((int)gd[1] - (255 - gu[1])) <= 1 && gu[0] == gd[0],
	      "green conventions: up %d, down %d", gu[1], gd[1]);
	free(h), free(up), free(down);
}

/* Every tb_mesh_torus vertex's (s, t) is the surface's at its position. */
static void torus_st(void)
{
	check_section = "torus st";
	tb_mesh m;
	if (!CHECK(tb_mesh_torus(&m,
	                         &(tb_mesh_desc){
	                             .segments = 64, .rings = 32, .radius = 1, .minor_radius = 0.4f, .repeat = {5, 2}}),
	           "the torus: %s", m.error))
		return;
	tb_relief_surface sf = {.shape = TB_RELIEF_TORUS, .radius = 1, .minor = 0.4, .repeat = {5, 2}};
	double worst = 0;
	for (int k = 0; k < m.vertex_count; k++) {
		const float *v = &m.vertices[(size_t)k * TB_MESH_FLOATS_PER_VERTEX];
		double p[3] = {v[TB_MESH_POSITION], v[TB_MESH_POSITION + 1], v[TB_MESH_POSITION + 2]}, s, t;
		tb_relief_surface_st(&sf, p, &s, &t);
		double ds = fmod(fabs(s - v[TB_MESH_TEXCOORD]), 5), dt = fmod(fabs(t - v[TB_MESH_TEXCOORD + 1]), 2);
		worst = fmax(worst, fmax(fmin(ds, 5 - ds), fmin(dt, 2 - dt)));
	}
	CHECK(worst < 1e-4, "s, t of %d vertices: worst difference %g", m.vertex_count, worst);
	tb_mesh_free(&m);
	double s, t;
	tb_relief_plane_st(-1, 1, &s, &t);
	CHECK(s == 0 && t == 0, "plane corner (-1, 1): %g, %g", s, t);
	tb_relief_plane_st(0, -1, &s, &t);
	CHECK(s == 1 && t == 2, "plane seam (0, -1): %g, %g", s, t);
	tb_relief_plane_st(1, 0, &s, &t);
	CHECK(s == 0 && t == 1, "plane edge (1, 0), mirrored: %g, %g", s, t);
}

/* A flat field: every h the same. */
static void flat_height(const void *ctx, double s, double t, double *h, double *du, double *dv)
{
	(void)s, (void)t;
	*h = *(const double *)ctx;
	*du = *dv = 0;
}

typedef struct probe {
	const tb_relief_surface *sf;
	double worst_normal, worst_place; /* against the exact surface */
	int hits;
} probe;

static void probe_shade(const void *ctx, const double p[3], const double n[3], double s, double t, double rgb[3])
{
	probe *pr = (probe *)ctx;
	const tb_relief_surface *sf = pr->sf;
	double below = sf->depth * (1 - *(const double *)sf->height_ctx), exact[3], place;
	(void)s, (void)t;
	if (sf->shape == TB_RELIEF_PLANE) {
		exact[0] = exact[2] = 0, exact[1] = 1;
		place = fabs(p[1] + below);
	} else { /* the normal points away from the tube's centre circle */
		double rho = sqrt(p[0] * p[0] + p[2] * p[2]),
		       c[3] = {p[0] / rho * sf->radius, 0, p[2] / rho * sf->radius};
		double len = 0;
		for (int k = 0; k < 3; k++)
			len += (p[k] - c[k]) * (p[k] - c[k]);
		len = sqrt(len);
		for (int k = 0; k < 3; k++)
			exact[k] = (p[k] - c[k]) / len;
		place = fabs(len - (sf->minor - below));
	}
	double err = 0;
	for (int k = 0; k < 3; k++)
		err = fmax(err, fabs(n[k] - exact[k]));
	pr->worst_normal = fmax(pr->worst_normal, err);
	pr->worst_place = fmax(pr->worst_place, place);
	pr->hits++;
	rgb[0] = rgb[1] = rgb[2] = 1;
}

static void ideal_flat(int shape, double level)
{
	tb_relief_surface sf = {.shape = shape,
	                        .radius = 1,
	                        .minor = 0.4,
	                        .repeat = {5, 2},
	                        .depth = 0.05,
	                        .height = flat_height,
	                        .height_ctx = &level};
	tb_camera cam = tb_camera_make(
	    &(tb_camera_desc){.eye = {0.3f, 2.2f, 1.9f}, .fovy_deg = 45, .aspect = 1, .znear = 0.3f, .zfar = 10});
	tb_mat4 inv = tb_mat4_inverse(cam.view_proj);
	probe pr = {.sf = &sf};
	uint8_t out[48 * 48 * 4];
	char err[128];
	float clear[4] = {0, 0, 0, 1};
	bool ok = tb_relief_ideal(&sf, inv.m, probe_shade, &pr, clear, 48, 48, 2, out, err, sizeof err);
	const char *what = shape == TB_RELIEF_PLANE ? "plane" : "torus";
	CHECK(ok && pr.hits > 1000, "%s at h = %g: %d hits (%s)", what, level, pr.hits, ok ? "" : err);
	CHECK(pr.worst_place < 1e-5, "%s at h = %g: hits on the surface, worst %g", what, level, pr.worst_place);
	CHECK(pr.worst_normal < 1e-4, "%s at h = %g: exact normals, worst %g", what, level, pr.worst_normal);
	int lit = 0;
	for (int i = 0; i < 48 * 48; i++)
		lit += out[i * 4] == 255;
	CHECK(lit > 0 && lit < 48 * 48, "%s at h = %g: hits and misses in the image (%d lit)", what, level, lit);
}

int main(void)
{
	field();
	maps();
	torus_st();
	for (int shape = TB_RELIEF_PLANE; shape <= TB_RELIEF_TORUS; shape++) {
		check_section = "ideal";
		ideal_flat(shape, 1);   /* the mesh itself */
		ideal_flat(shape, 0.3); /* sunk by 0.7 depth */
	}
	return check_summary();
}

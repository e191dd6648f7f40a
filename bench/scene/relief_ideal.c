/* relief_ideal.c - the displaced plane and torus, ray-cast
 * (bench/scene/relief_ideal.h). */
#include "bench/scene/relief_ideal.h"
#include "bench/scene/relief.h"
#include "bench/ref/mesh.h"
#include "bench/ref/parallel.h"

#include <stdlib.h>

#include <math.h>
#include <stdio.h>

#define PI 3.14159265358979323846
#define BISECTIONS 12 /* the step / 4096: far below a pixel */
#define MAX_STEPS 4000

static void field(const tb_relief_surface *sf, double s, double t, double *h)
{
	double du, dv;
	if (sf->height)
		sf->height(sf->height_ctx, s, t, h, &du, &dv);
	else
		tb_relief_height(s, t, h, &du, &dv);
}

void tb_relief_plane_st(double x, double z, double *s, double *t)
{
	*s = x < 0 ? x + 1 : 1 - x;
	*t = 1 - z;
}

void tb_relief_surface_st(const tb_relief_surface *sf, const double p[3], double *s, double *t)
{
	if (sf->shape == TB_RELIEF_PLANE) {
		tb_relief_plane_st(p[0], p[2], s, t);
		return;
	}
	double rho = sqrt(p[0] * p[0] + p[2] * p[2]);
	double phi = atan2(-p[2], p[0]), theta = atan2(p[1], rho - sf->radius);
	double a = phi / (2 * PI), b = theta / (2 * PI);
	*s = (a - floor(a)) * sf->repeat[0];
	*t = (b - floor(b)) * sf->repeat[1];
}

/* The implicit function: > 0 above the surface, < 0 below. */
static double implicit(const tb_relief_surface *sf, const double p[3])
{
	double s, t, h;
	tb_relief_surface_st(sf, p, &s, &t);
	field(sf, s, t, &h);
	double below = sf->depth * (1 - h);
	if (sf->shape == TB_RELIEF_PLANE)
		return p[1] + below;
	double rho = sqrt(p[0] * p[0] + p[2] * p[2]) - sf->radius;
	return sqrt(rho * rho + p[1] * p[1]) - (sf->minor - below);
}

/* The distance to the mesh itself (the shell's outside): a signed distance
 * for the torus; for the plane the height above y = 0. */
static double shell(const tb_relief_surface *sf, const double p[3])
{
	if (sf->shape == TB_RELIEF_PLANE)
		return p[1];
	double rho = sqrt(p[0] * p[0] + p[2] * p[2]) - sf->radius;
	return sqrt(rho * rho + p[1] * p[1]) - sf->minor;
}

static void at(const double o[3], const double d[3], double t, double p[3])
{
	for (int c = 0; c < 3; c++)
		p[c] = o[c] + t * d[c];
}

/* The first hit along o + t d, t in (0, tmax); false: none. */
static bool trace(const tb_relief_surface *sf, const double o[3], const double d[3], double tmax, double *hit)
{
	double step = sf->depth / 4, t = 0, p[3];
	if (sf->shape == TB_RELIEF_PLANE) {
		if (d[1] >= 0)
			return false;
		t = fmax(0, -o[1] / d[1]); /* the mesh plane y = 0: the relief shows through the square only */
		at(o, d, t, p);
		if (fabs(p[0]) > 1 || fabs(p[2]) > 1)
			return false;
		tmax = fmin(tmax, (-sf->depth - o[1]) / d[1] + step);
	}
	if (sf->shape == TB_RELIEF_TORUS) { /* the bounding sphere: most misses end here */
		double rb = sf->radius + sf->minor, b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
		double c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - rb * rb, disc = b * b - c;
		if (disc < 0 || -b + sqrt(disc) < 0)
			return false;
		t = fmax(0, -b - sqrt(disc));
		tmax = fmin(tmax, -b + sqrt(disc));
	}
	double prev_t = t;
	for (int n = 0; n < MAX_STEPS && t < tmax; n++) {
		at(o, d, t, p);
		double sh = shell(sf, p);
		if (sh > 1e-4 && sf->shape == TB_RELIEF_TORUS) { /* outside the shell: sphere-trace to it */
			prev_t = t;
			t += sh;
			continue;
		}
		if (implicit(sf, p) <= 0) {
			double lo = prev_t, hi = t;
			for (int k = 0; k < BISECTIONS; k++) {
				double mid = 0.5 * (lo + hi);
				at(o, d, mid, p);
				if (implicit(sf, p) <= 0)
					hi = mid;
				else
					lo = mid;
			}
			*hit = hi;
			return true;
		}
		prev_t = t;
		t += step;
	}
	return false;
}

static void normal_at(const tb_relief_surface *sf, const double p[3], double n[3])
{
	const double e = 1e-5;
	double len = 0;
	for (int c = 0; c < 3; c++) {
		double a[3] = {p[0], p[1], p[2]}, b[3] = {p[0], p[1], p[2]};
		a[c] += e;
		b[c] -= e;
		n[c] = (implicit(sf, a) - implicit(sf, b)) / (2 * e);
		len += n[c] * n[c];
	}
	len = sqrt(len);
	for (int c = 0; c < 3; c++)
		n[c] = len > 0 ? n[c] / len : (c == 1);
}

/* m (column-major 4x4) times (x, y, z, 1), divided by w. */
static void unproject(const float m[16], double x, double y, double z, double out[3])
{
	double v[4];
	for (int r = 0; r < 4; r++)
		v[r] = m[0 * 4 + r] * x + m[1 * 4 + r] * y + m[2 * 4 + r] * z + m[3 * 4 + r];
	for (int c = 0; c < 3; c++)
		out[c] = v[c] / v[3];
}

/* What every band of rows of the ideal reads (tb_parallel_bands). */
typedef struct ideal_job {
	const tb_relief_surface *surf;
	const float *inv_view_proj;
	tb_relief_shade_fn shade;
	const void *ctx;
	const float *clear;
	int width, height, ss;
	uint8_t *out;
} ideal_job;

/* One ray through (nx, ny) in normalised device coordinates: its shaded
 * colour, clamped, or the clear colour where it misses. */
static void ray_colour(const ideal_job *j, double nx, double ny, double rgb[3])
{
	double o[3], f[3], d[3], len = 0, t, p[3], n[3], s, tt;
	unproject(j->inv_view_proj, nx, ny, -1, o);
	unproject(j->inv_view_proj, nx, ny, 1, f);
	for (int c = 0; c < 3; c++) {
		d[c] = f[c] - o[c];
		len += d[c] * d[c];
	}
	len = sqrt(len);
	for (int c = 0; c < 3; c++)
		d[c] /= len;
	bool hit = trace(j->surf, o, d, len, &t);
	if (hit) {
		at(o, d, t, p);
		hit = j->surf->shape != TB_RELIEF_PLANE || (fabs(p[0]) <= 1 && fabs(p[2]) <= 1);
	}
	if (!hit) {
		for (int c = 0; c < 3; c++)
			rgb[c] = j->clear[c];
		return;
	}
	normal_at(j->surf, p, n);
	tb_relief_surface_st(j->surf, p, &s, &tt);
	j->shade(j->ctx, p, n, s, tt, rgb);
	for (int c = 0; c < 3; c++)
		rgb[c] = fmin(1, fmax(0, rgb[c]));
}

static void ideal_rows(void *arg, int band, int bands)
{
	const ideal_job *j = arg;
	int ss = j->ss;
	for (int y = band; y < j->height; y += bands)
		for (int x = 0; x < j->width; x++) {
			double sum[3] = {0, 0, 0}, rgb[3];
			for (int k = 0; k < ss; k++)
				for (int i = 0; i < ss; i++) {
					ray_colour(j, 2 * (x + (i + 0.5) / ss) / j->width - 1,
						   2 * (y + (k + 0.5) / ss) / j->height - 1, rgb);
					for (int c = 0; c < 3; c++)
						sum[c] += rgb[c];
				}
			uint8_t *px = &j->out[((size_t)y * (size_t)j->width + (size_t)x) * 4];
			for (int c = 0; c < 3; c++)
				px[c] = (uint8_t)lrint(255 * sum[c] / (ss * ss));
			px[3] = 255;
		}
}

bool tb_relief_ideal(const tb_relief_surface *surf, const float inv_view_proj[16], tb_relief_shade_fn shade,
                     const void *ctx, const float clear[4], int width, int height, int ss, uint8_t *out, char *err,
                     size_t errlen)
{
	if (width <= 0 || height <= 0 || ss <= 0) {
		snprintf(err, errlen, "relief ideal: bad size %dx%d, %d rays a side", width, height, ss);
		return false;
	}
	/* pixels are independent: rows on every core (shade reads its context only) */
	ideal_job j = {surf, inv_view_proj, shade, ctx, clear, width, height, ss, out};
	tb_parallel_bands(height, ideal_rows, &j);
	return true;
}

bool tb_relief_plane_mesh(tb_mesh *m, int cells)
{
	int quads = 2 * cells * 2 * cells;
	*m = (tb_mesh){0};
	if (cells < 1 || cells > 1024) {
		snprintf(m->error, sizeof m->error, "relief plane: %d cells, expected 1..1024", cells);
		return false;
	}
	m->vertices = malloc((size_t)quads * 4 * TB_MESH_STRIDE);
	m->indices = malloc((size_t)quads * 6 * sizeof(uint32_t));
	if (!m->vertices || !m->indices) {
		tb_mesh_free(m);
		snprintf(m->error, sizeof m->error, "relief plane: out of memory");
		return false;
	}
	float step = 1.0f / cells;
	int q = 0;
	for (int j = 0; j < 2 * cells; j++)
		for (int i = 0; i < 2 * cells; i++, q++) {
			float x0 = -1 + step * (float)i, x1 = x0 + step, z0 = 1 - step * (float)j, z1 = z0 - step;
			float corners[4][3] = {{x0, 0, z0}, {x1, 0, z0}, {x1, 0, z1}, {x0, 0, z1}}, st[4][2];
			for (int k = 0; k < 4; k++) {
				double s, t; /* both halves give s = 1 on the seam x = 0 */
				tb_relief_plane_st(corners[k][0], corners[k][2], &s, &t);
				st[k][0] = (float)s;
				st[k][1] = (float)t;
			}
			uint32_t idx[6];
			tb_mesh_quad(m->vertices + (size_t)q * 4 * TB_MESH_FLOATS_PER_VERTEX, idx,
			             (const float(*)[3])corners, (const float(*)[2])st);
			for (int k = 0; k < 6; k++)
				m->indices[q * 6 + k] = idx[k] + (uint32_t)q * 4;
		}
	m->vertex_count = quads * 4;
	m->index_count = quads * 6;
	return true;
}

/* relief.c - the brick height field, its base colours and its maps
 * (bench/scene/relief.h). Pure functions of (u, v); the maps made once per process
 * (bench/ref/kept.h). */
#include "bench/scene/relief.h"

#include <math.h>
#include <string.h>

#include "bench/ref/kept.h"

#define ROWS 4       /* brick rows per tile (along v) */
#define COLS 2       /* bricks per row (along u) */
#define MORTAR 0.012 /* half the mortar's width, texture units */
#define BEVEL 0.02   /* the bevel's width */
#define BUMP_RADIUS 0.06
#define BUMP_HEIGHT (1.0 - TB_RELIEF_BRICK)
#define SUB 4 /* points per texel side the maps average */

/* Brick centres that carry a round bump (row, column). */
static const int bumps[][2] = {{0, 0}, {1, 1}, {2, 0}, {3, 1}};

/* The brick under (u, v): its row and column (wrapped) and the distances
 * to its nearest vertical and horizontal joint, with their derivatives
 * in u and v (+-1). */
typedef struct brick {
	int row, col;
	double du_edge, dv_edge; /* texture units */
	double ddu, ddv;         /* d du_edge / du, d dv_edge / dv */
} brick;

static brick brick_at(double u, double v)
{
	brick b;
	double rv = v * ROWS, fr = floor(rv), fv = rv - fr;
	b.row = ((int)fmod(fr, ROWS) + ROWS) % ROWS;
	double cu = u * COLS + (b.row & 1 ? 0.5 : 0.0), fc = floor(cu), fu = cu - fc;
	b.col = ((int)fmod(fc, COLS) + COLS) % COLS;
	b.du_edge = (fu < 0.5 ? fu : 1 - fu) / COLS;
	b.ddu = fu < 0.5 ? 1 : -1;
	b.dv_edge = (fv < 0.5 ? fv : 1 - fv) / ROWS;
	b.ddv = fv < 0.5 ? 1 : -1;
	return b;
}

/* The bevel: 0 in the mortar, 1 on the brick, smoothstep between (C1). */
static double bevel(double d, double *dd)
{
	double x = (d - MORTAR) / BEVEL;
	if (x <= 0 || x >= 1) {
		*dd = 0;
		return x <= 0 ? 0 : 1;
	}
	*dd = 6 * x * (1 - x) / BEVEL;
	return x * x * (3 - 2 * x);
}

/* (a - b) wrapped into [-1/2, 1/2). */
static double wrap_diff(double a, double b)
{
	double d = a - b;
	return d - floor(d + 0.5);
}

void tb_relief_height(double u, double v, double *h, double *dh_du, double *dh_dv)
{
	brick b = brick_at(u, v);
	double pu_d, pv_d, pu = bevel(b.du_edge, &pu_d), pv = bevel(b.dv_edge, &pv_d);
	double hv = TB_RELIEF_BRICK * pu * pv;
	double gu = TB_RELIEF_BRICK * pu_d * b.ddu * pv, gv = TB_RELIEF_BRICK * pu * pv_d * b.ddv;
	for (size_t k = 0; k < sizeof bumps / sizeof bumps[0]; k++) {
		double cv = (bumps[k][0] + 0.5) / ROWS, cu = (bumps[k][1] + 0.5 - (bumps[k][0] & 1 ? 0.5 : 0.0)) / COLS;
		double x = wrap_diff(u, cu), y = wrap_diff(v, cv), q = (x * x + y * y) / (BUMP_RADIUS * BUMP_RADIUS);
		if (q >= 1)
			continue;
		hv += BUMP_HEIGHT * (1 - q) * (1 - q);
		double dq = -4 * BUMP_HEIGHT * (1 - q) / (BUMP_RADIUS * BUMP_RADIUS); /* d/dq times 2 */
		gu += dq * x;
		gv += dq * y;
	}
	*h = hv;
	*dh_du = gu;
	*dh_dv = gv;
}

void tb_relief_base(double u, double v, double rgb[3])
{
	brick b = brick_at(u, v);
	double d0, d1, on = bevel(b.du_edge, &d0) * bevel(b.dv_edge, &d1);
	/* each brick its own shade of red-brown, from a small hash of its place */
	unsigned k = (unsigned)(b.row * 7 + b.col * 3) * 2654435761u;
	double shade = 0.8 + 0.2 * (double)(k >> 24) / 255.0;
	double brick_rgb[3] = {0.72 * shade, 0.34 * shade, 0.24 * shade};
	double grain = 0.06 * sin(40.0 * u + 7.0 * sin(23.0 * v)) * sin(31.0 * v);
	static const double mortar[3] = {0.66, 0.64, 0.6};
	for (int c = 0; c < 3; c++)
		rgb[c] = mortar[c] + on * (brick_rgb[c] + grain - mortar[c]);
}

static uint8_t unorm8(double x)
{
	x = x < 0 ? 0 : x > 1 ? 1 : x;
	return (uint8_t)lrint(x * 255);
}

/* The maps depend on their kind, size and arguments alone: each made once
 * per process (bench/ref/kept.h; the full suite's option checks prepare
 * 300 bump cases in one process). */
typedef void (*bake_fn)(double u, double v, const double *arg, double out[3]);
static tb_kept kept = TB_KEPT_INIT;

static void bake_texels(int n, uint8_t *rgba, bake_fn fn, const double *arg);

/* Calls fn at SUB x SUB points of texel (i, j) and writes the average of
 * its first three outputs as the texel; a map made before is copied. */
static void bake(int n, uint8_t *rgba, bake_fn fn, const double *arg)
{
	struct {
		bake_fn fn;
		int n;
		double arg[2];
	} key;
	memset(&key, 0, sizeof key); /* the padding too: the key is compared as bytes */
	key.fn = fn;
	key.n = n;
	key.arg[0] = arg ? arg[0] : 0;
	key.arg[1] = arg ? arg[1] : 0;
	size_t bytes = (size_t)n * (size_t)n * 4;
	if (tb_kept_get(&kept, &key, sizeof key, &rgba, 1, bytes))
		return;
	bake_texels(n, rgba, fn, arg);
	tb_kept_put(&kept, &key, sizeof key, &rgba, 1, bytes);
}

static void bake_texels(int n, uint8_t *rgba, bake_fn fn, const double *arg)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double sum[3] = {0, 0, 0}, o[3];
			for (int y = 0; y < SUB; y++)
				for (int x = 0; x < SUB; x++) {
					fn((i + (x + 0.5) / SUB) / n, (j + (y + 0.5) / SUB) / n, arg, o);
					for (int c = 0; c < 3; c++)
						sum[c] += o[c];
				}
			uint8_t *p = &rgba[((size_t)j * (size_t)n + (size_t)i) * 4];
			for (int c = 0; c < 3; c++)
				p[c] = unorm8(sum[c] / (SUB * SUB));
			p[3] = 255;
		}
}

static void height_fn(double u, double v, const double *arg, double out[3])
{
	double du, dv;
	(void)arg;
	tb_relief_height(u, v, &out[0], &du, &dv);
	out[1] = out[2] = out[0];
}

/* arg: scale, ysign. The unit normal encoded as (n + 1) / 2. */
static void normal_fn(double u, double v, const double *arg, double out[3])
{
	double h, du, dv;
	tb_relief_height(u, v, &h, &du, &dv);
	double n[3] = {-arg[0] * du, -arg[0] * dv * arg[1], 1};
	double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
	for (int c = 0; c < 3; c++)
		out[c] = (n[c] / len + 1) / 2;
}

static void base_fn(double u, double v, const double *arg, double out[3])
{
	(void)arg;
	tb_relief_base(u, v, out);
}

void tb_relief_bake_height(int n, uint8_t *rgba)
{
	bake(n, rgba, height_fn, NULL);
}

void tb_relief_bake_normal(int n, double scale, int ysign, uint8_t *rgba)
{
	double arg[2] = {scale, ysign < 0 ? -1 : 1};
	bake(n, rgba, normal_fn, arg);
}

void tb_relief_bake_base(int n, uint8_t *rgba)
{
	bake(n, rgba, base_fn, NULL);
}

/* lookup_range.c - the results the rules allow for one lookup: per-channel
 * colour ranges over a footprint (exact at any size, with min/max pyramids),
 * weight-consistent membership (one set of filter weights for all channels),
 * rho bounds. The lookup verifier's (bench/judge/verify.c) arithmetic; the
 * rules themselves (wrap, texel, seamless edge texel, NEAREST_MIPMAP level,
 * cube face) are the reference's, bench/ref/sample.c, called from here.
 *
 * The small helpers below repeat sample.c's private ones on purpose (the
 * reference keeps them static, and its header shows only rules): the same
 * saturating floor and the same lerp form a + f (b - a), so an exact sample
 * is bit-identical to the corner of its own degenerate range.
 */
#include "bench/judge/lookup_range.h"
#include "bench/ref/scalar.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Footprints of more quads (or texels) than this are split into their
 * boundary, visited quad by quad, and their interior, whose range is the
 * min/max of a rectangle of texels (exact either way). */
#define RANGE_DIRECT_CAP 64

/* Plain compares: for values that are never NaN, and libm's fminf is a call. */
static float minf(float a, float b)
{
	return b < a ? b : a;
}

static float maxf(float a, float b)
{
	return b > a ? b : a;
}

typedef tb__texel_source source; /* bench/ref/scalar.h */

/* --- rho ------------------------------------------------------------------ */

void tb_ref_rho_bounds(float dudx, float dvdx, float dudy, float dvdy, bool vulkan_upper, float *lo, float *hi)
{
	float ux = fabsf(dudx), vx = fabsf(dvdx), uy = fabsf(dudy), vy = fabsf(dvdy);
	*lo = fmaxf(fmaxf(ux, vx), fmaxf(uy, vy));
	*hi = fmaxf(ux + vx, uy + vy) * (vulkan_upper ? sqrtf(2.0f) : 1.0f);
}

/* --- ranges ----------------------------------------------------------------- */

/* Every level NEAREST_MIPMAP may pick for lambda in [a, b] (a > 0), under
 * either legal rounding. */
static void nearest_levels(float a, float b, int levels, int *first, int *last)
{
	int d0 = tb_ref_nearest_level(a, levels, TB_REF_ROUND_GL), d1 = tb_ref_nearest_level(b, levels, TB_REF_ROUND_GL);
	int e0 = tb_ref_nearest_level(a, levels, TB_REF_ROUND_FLOOR);
	int e1 = tb_ref_nearest_level(b, levels, TB_REF_ROUND_FLOOR);
	*first = d0 < e0 ? d0 : e0;
	*last = d1 > e1 ? d1 : e1;
}

static void range_empty(float lo[4], float hi[4])
{
	for (int k = 0; k < 4; k++) {
		lo[k] = INFINITY;
		hi[k] = -INFINITY;
	}
}

static void range_add(float lo[4], float hi[4], const float c[4])
{
	for (int k = 0; k < 4; k++) {
		lo[k] = minf(lo[k], c[k]);
		hi[k] = maxf(hi[k], c[k]);
	}
}

static void range_union(float lo[4], float hi[4], const float lo2[4], const float hi2[4])
{
	for (int k = 0; k < 4; k++) {
		lo[k] = minf(lo[k], lo2[k]);
		hi[k] = maxf(hi[k], hi2[k]);
	}
}

/* Indices one axis visits: texels a..b (NEAREST) or quad origins a..b
 * (LINEAR), the weight at quad a starting at w_lo and at quad b ending at
 * w_hi (interior quads take all of [0,1]). Runs the wrap cannot tell apart
 * are cut short: constant quads past a clamped edge, more than one period
 * of a repeat; widening a weight range there is always sound. */
typedef struct axis {
	int a, b;
	float w_lo, w_hi;
} axis;

static axis axis_range(tb_wrap mode, int n, bool linear, float c0, float c1)
{
	axis x;
	if (c1 < c0) {
		float t = c0;
		c0 = c1;
		c1 = t;
	}
	if (linear) {
		c0 -= 0.5f;
		c1 -= 0.5f;
	}
	x.a = tb__ifloor(c0);
	x.b = tb__ifloor(c1);
	x.w_lo = linear ? tb__fracf(c0) : 0.0f;
	x.w_hi = linear ? tb__fracf(c1) : 1.0f;
	int lo, hi;
	switch (mode) {
	case TB_WRAP_CLAMP_TO_EDGE: /* quads -1 and n-1 are constant */
		lo = linear ? -1 : 0;
		hi = n - 1;
		break;
	case TB_WRAP_CLAMP_TO_BORDER: /* quads -2 and n are all border */
		lo = linear ? -2 : -1;
		hi = n;
		break;
	case TB_WRAP_MIRRORED_REPEAT:
		if (x.b - x.a + 1 > 2 * n) {
			x.a = 0;
			x.b = linear ? 2 * n - 1 : n - 1;
			x.w_lo = 0.0f;
			x.w_hi = 1.0f;
		}
		return x;
	default: /* REPEAT */
		if (x.b - x.a + 1 > n) {
			x.a = 0;
			x.b = n - 1;
			x.w_lo = 0.0f;
			x.w_hi = 1.0f;
		}
		return x;
	}
	if (x.a < lo || x.a > hi) {
		x.a = tb__clampi(x.a, lo, hi);
		x.w_lo = 0.0f;
	}
	if (x.b < lo || x.b > hi) {
		x.b = tb__clampi(x.b, lo, hi);
		x.w_hi = 1.0f;
	}
	return x;
}

/* --- min/max pyramids: exact ranges over large footprints ----------------- */

/* Level p of the pyramid has nodes of 2^p x 2^p texels (clipped at the
 * image's edge), each the min and max RGBA8 of its texels; p = 0 are the
 * texels themselves. */
#define MM_MAX 32
struct tb_ref_minmax {
	int top;               /* the level with one node */
	int w[MM_MAX], h[MM_MAX];
	uint8_t *node[MM_MAX]; /* [1..top]: w*h nodes of 8 bytes, min RGBA then max RGBA */
};

void tb_ref_minmax_free(tb_ref_minmax *m)
{
	if (!m)
		return;
	for (int p = 1; p <= m->top; p++)
		free(m->node[p]);
	free(m);
}

tb_ref_minmax *tb_ref_minmax_build(const tb_ref_image *img)
{
	if (!img->rgba || img->width <= 0 || img->height <= 0)
		return NULL;
	tb_ref_minmax *m = calloc(1, sizeof *m);
	if (!m)
		return NULL;
	m->w[0] = img->width;
	m->h[0] = img->height;
	for (int p = 1; p < MM_MAX && (m->w[p - 1] > 1 || m->h[p - 1] > 1); p++) {
		int w = (m->w[p - 1] + 1) / 2, h = (m->h[p - 1] + 1) / 2;
		uint8_t *n = malloc((size_t)w * (size_t)h * 8);
		if (!n) {
			tb_ref_minmax_free(m);
			return NULL;
		}
		m->top = p;
		m->w[p] = w;
		m->h[p] = h;
		m->node[p] = n;
		for (int j = 0; j < h; j++)
			for (int i = 0; i < w; i++) {
				uint8_t *d = &n[((size_t)j * (size_t)w + (size_t)i) * 8];
				memset(d, 255, 4);
				memset(d + 4, 0, 4);
				for (int cj = 2 * j; cj <= 2 * j + 1 && cj < m->h[p - 1]; cj++)
					for (int ci = 2 * i; ci <= 2 * i + 1 && ci < m->w[p - 1]; ci++) {
						const uint8_t *lo, *hi;
						if (p == 1) {
							lo = hi = img->rgba + ((size_t)cj * (size_t)img->width + (size_t)ci) * 4;
						} else {
							lo = &m->node[p - 1][((size_t)cj * (size_t)m->w[p - 1] + (size_t)ci) * 8];
							hi = lo + 4;
						}
						for (int k = 0; k < 4; k++) {
							d[k] = lo[k] < d[k] ? lo[k] : d[k];
							d[4 + k] = hi[k] > d[4 + k] ? hi[k] : d[4 + k];
						}
					}
			}
	}
	return m;
}

static void range_add8(float lo[4], float hi[4], const uint8_t *mn, const uint8_t *mx)
{
	for (int k = 0; k < 4; k++) {
		lo[k] = minf(lo[k], tb_ref_unorm8[mn[k]]);
		hi[k] = maxf(hi[k], tb_ref_unorm8[mx[k]]);
	}
}

/* Adds the texels of [i0,i1] x [j0,j1] (inside the image) under node
 * (ni, nj) of level p: whole nodes inside the rectangle, children of those
 * it cuts. */
static void mm_visit(const tb_ref_image *img, const tb_ref_minmax *m, int p, int ni, int nj, const int r[4],
		     float lo[4], float hi[4])
{
	int x0 = ni << p, y0 = nj << p;
	int x1 = x0 + (1 << p) - 1, y1 = y0 + (1 << p) - 1;
	x1 = x1 < img->width - 1 ? x1 : img->width - 1;
	y1 = y1 < img->height - 1 ? y1 : img->height - 1;
	if (x1 < r[0] || x0 > r[1] || y1 < r[2] || y0 > r[3])
		return;
	if (p == 0) {
		const uint8_t *t = img->rgba + ((size_t)y0 * (size_t)img->width + (size_t)x0) * 4;
		range_add8(lo, hi, t, t);
		return;
	}
	if (x0 >= r[0] && x1 <= r[1] && y0 >= r[2] && y1 <= r[3]) {
		const uint8_t *n = &m->node[p][((size_t)nj * (size_t)m->w[p] + (size_t)ni) * 8];
		range_add8(lo, hi, n, n + 4);
		return;
	}
	for (int b = 0; b < 2; b++)
		for (int a = 0; a < 2; a++)
			if (2 * ni + a < m->w[p - 1] && 2 * nj + b < m->h[p - 1])
				mm_visit(img, m, p - 1, 2 * ni + a, 2 * nj + b, r, lo, hi);
}

/* Texels [i0,i1] x [j0,j1] of an image (indices inside it). */
static void rect_range(const tb_ref_image *img, const tb_ref_minmax *m, int i0, int i1, int j0, int j1,
		       float lo[4], float hi[4])
{
	if (i0 > i1 || j0 > j1 || !img->rgba)
		return;
	if (m && m->w[0] == img->width && m->h[0] == img->height) {
		mm_visit(img, m, m->top, 0, 0, (const int[4]){ i0, i1, j0, j1 }, lo, hi);
		return;
	}
	for (int j = j0; j <= j1; j++)
		for (int i = i0; i <= i1; i++) {
			const uint8_t *t = img->rgba + ((size_t)j * (size_t)img->width + (size_t)i) * 4;
			range_add8(lo, hi, t, t);
		}
}

/* The wrapped texel intervals an unwrapped index interval [i0, i1] reads:
 * at most three for the repeats (one per period it meets), one for the
 * clamps; border: it also reads the border colour. */
typedef struct pieces {
	int n, lo[3], hi[3];
	bool border;
} pieces;

static pieces wrap_pieces(tb_wrap mode, int size, int i0, int i1)
{
	pieces p = { 0 };
	switch (mode) {
	case TB_WRAP_CLAMP_TO_EDGE:
		p.lo[0] = tb__clampi(i0, 0, size - 1);
		p.hi[0] = tb__clampi(i1, 0, size - 1);
		p.n = 1;
		return p;
	case TB_WRAP_CLAMP_TO_BORDER:
		p.border = i0 < 0 || i1 >= size;
		if (i1 >= 0 && i0 < size) {
			p.lo[0] = i0 > 0 ? i0 : 0;
			p.hi[0] = i1 < size - 1 ? i1 : size - 1;
			p.n = 1;
		}
		return p;
	default: /* REPEAT, MIRRORED_REPEAT: monotonic within each aligned period of size texels */
		if ((long)i1 - i0 + 1 >= 2L * size) {
			p.lo[0] = 0;
			p.hi[0] = size - 1;
			p.n = 1;
			return p;
		}
		for (int k = (int)floorf((float)i0 / (float)size); p.n < 3 && (long)k * size <= i1; k++) {
			long a = (long)k * size > i0 ? (long)k * size : i0, b = (long)k * size + size - 1 < i1 ? (long)k * size + size - 1 : i1;
			int wa = tb_ref_wrap(mode, (int)a, size), wb = tb_ref_wrap(mode, (int)b, size);
			p.lo[p.n] = wa < wb ? wa : wb;
			p.hi[p.n] = wa < wb ? wb : wa;
			p.n++;
		}
		return p;
	}
}

static void src_texel(const source *c, const tb_ref_image *img, int level, int i, int j, float out[4])
{
	if (c->seamless)
		tb_ref_cube_texel_seamless(c->tex, c->face, level, i, j, out);
	else
		tb_ref_texel(img, c->s, i, j, out);
}

/* Every texel of unwrapped [i0,i1] x [j0,j1], exactly. */
static void texel_rect_range(const source *c, const tb_ref_image *img, int level, int i0, int i1, int j0, int j1,
			     float lo[4], float hi[4])
{
	const tb_ref_minmax *m = c->tex ? c->tex->minmax[c->face][level] : NULL;
	if (c->seamless) { /* the face's own texels, then the ring taken from its neighbours */
		float t[4];
		rect_range(img, m, tb__clampi(i0, 0, img->width - 1), tb__clampi(i1, 0, img->width - 1),
			   tb__clampi(j0, 0, img->height - 1), tb__clampi(j1, 0, img->height - 1), lo, hi);
		for (int j = j0; j <= j1; j++) {
			bool row_inside = j >= 0 && j < img->height;
			for (int i = i0; i <= i1; i++) {
				if (row_inside && i == 0 && i1 >= img->width - 1)
					i = img->width; /* the inside is done */
				if (row_inside && i >= 0 && i < img->width)
					continue;
				if (i > i1)
					break;
				src_texel(c, img, level, i, j, t);
				range_add(lo, hi, t);
			}
		}
		return;
	}
	pieces px = wrap_pieces(c->s->wrap_s, img->width, i0, i1), py = wrap_pieces(c->s->wrap_t, img->height, j0, j1);
	for (int b = 0; b < py.n; b++)
		for (int a = 0; a < px.n; a++)
			rect_range(img, m, px.lo[a], px.hi[a], py.lo[b], py.hi[b], lo, hi);
	if (px.border || py.border) /* some column or row of the rectangle is outside */
		range_add(lo, hi, c->s->border_color);
}

static void quads_range(const source *c, int level, const tb_ref_image *img, bool linear, axis x, axis y,
			float lo[4], float hi[4]);

/* A footprint too large to visit quad by quad: the quads on its boundary
 * (partial weights) row by row, the interior (all weights) as the texels
 * it covers. */
static void large_range(const source *c, int level, const tb_ref_image *img, bool linear, axis x, axis y,
			float lo[4], float hi[4])
{
	if (!linear) {
		texel_rect_range(c, img, level, x.a, x.b, y.a, y.b, lo, hi);
		return;
	}
	if (x.b - x.a < 2 || y.b - y.a < 2) {
		quads_range(c, level, img, linear, x, y, lo, hi);
		return;
	}
	quads_range(c, level, img, linear, x, (axis){ y.a, y.a, y.w_lo, 1.0f }, lo, hi);
	quads_range(c, level, img, linear, x, (axis){ y.b, y.b, 0.0f, y.w_hi }, lo, hi);
	axis inner = { y.a + 1, y.b - 1, 0.0f, 1.0f };
	quads_range(c, level, img, linear, (axis){ x.a, x.a, x.w_lo, 1.0f }, inner, lo, hi);
	quads_range(c, level, img, linear, (axis){ x.b, x.b, 0.0f, x.w_hi }, inner, lo, hi);
	/* interior quads x.a+1 .. x.b-1 read texels x.a+1 .. x.b */
	texel_rect_range(c, img, level, x.a + 1, x.b, y.a + 1, y.b, lo, hi);
}

/* Texels of row j, columns i0 .. i0+n-1, each fetched once. */
static void load_row(const source *c, const tb_ref_image *img, int level, const int *wi, int i0, int n, int j,
		     float (*row)[4])
{
	if (c->seamless) {
		for (int k = 0; k < n; k++)
			tb_ref_cube_texel_seamless(c->tex, c->face, level, i0 + k, j, row[k]);
		return;
	}
	int wj = tb_ref_wrap(c->s->wrap_t, j, img->height);
	const uint8_t *base = wj >= 0 && img->rgba ? img->rgba + (size_t)wj * (size_t)img->width * 4 : NULL;
	for (int k = 0; k < n; k++) {
		if (!base || wi[k] < 0) {
			tb__copy4(row[k], c->s->border_color);
			continue;
		}
		const uint8_t *p = base + (size_t)wi[k] * 4;
		for (int ch = 0; ch < 4; ch++)
			row[k][ch] = tb_ref_unorm8[p[ch]];
	}
}

/* Quads (or texels) a strip of columns visits at a time. */
#define STRIP 32

/* Adds the results of quads (texels) x.a..x.b by y.a..y.b with the weights
 * of x and y at their ends, a strip of columns at a time. */
static void quads_range(const source *c, int level, const tb_ref_image *img, bool linear, axis x, axis y,
			float lo[4], float hi[4])
{
	int wi[STRIP + 1], extra = linear ? 1 : 0;
	float rows[2][STRIP + 1][4], r[4];
	for (int sa = x.a; sa <= x.b; sa += STRIP) {
		int sb = x.b - sa < STRIP ? x.b : sa + STRIP - 1, n = sb - sa + 1 + extra;
		if (!c->seamless)
			for (int k = 0; k < n; k++)
				wi[k] = tb_ref_wrap(c->s->wrap_s, sa + k, img->width);
		float(*r0)[4] = rows[0], (*r1)[4] = rows[1], (*tmp)[4];
		load_row(c, img, level, wi, sa, n, y.a, r0);
		for (int j = y.a; j <= y.b; j++) {
			if (!linear) {
				if (j > y.a)
					load_row(c, img, level, wi, sa, n, j, r0);
				for (int k = 0; k < n; k++)
					range_add(lo, hi, r0[k]);
				continue;
			}
			load_row(c, img, level, wi, sa, n, j + 1, r1);
			float b0 = j == y.a ? y.w_lo : 0.0f, b1 = j == y.b ? y.w_hi : 1.0f;
			for (int i = sa; i <= sb; i++) {
				const float *t00 = r0[i - sa], *t10 = r0[i - sa + 1];
				const float *t01 = r1[i - sa], *t11 = r1[i - sa + 1];
				float a0 = i == x.a ? x.w_lo : 0.0f, a1 = i == x.b ? x.w_hi : 1.0f;
				if (a0 == 0.0f && a1 == 1.0f && b0 == 0.0f && b1 == 1.0f) {
					/* all weights: the corners are the texels */
					range_add(lo, hi, t00);
					range_add(lo, hi, t10);
					range_add(lo, hi, t01);
					range_add(lo, hi, t11);
					continue;
				}
				/* bilinear in (alpha, beta): extremes at the weight corners */
				tb__bilerp(t00, t10, t01, t11, a0, b0, r);
				range_add(lo, hi, r);
				if (a1 != a0) {
					tb__bilerp(t00, t10, t01, t11, a1, b0, r);
					range_add(lo, hi, r);
				}
				if (b1 != b0) {
					tb__bilerp(t00, t10, t01, t11, a0, b1, r);
					range_add(lo, hi, r);
					if (a1 != a0) {
						tb__bilerp(t00, t10, t01, t11, a1, b1, r);
						range_add(lo, hi, r);
					}
				}
			}
			tmp = r0;
			r0 = r1;
			r1 = tmp;
		}
	}
}

static void level_range(const source *c, int level, const tb_ref_image *img, tb_filter filter, float u0, float u1,
			float v0, float v1, float lo[4], float hi[4])
{
	bool linear = filter != TB_FILTER_NEAREST;
	axis x = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_s, img->width, linear, u0, u1);
	axis y = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_t, img->height, linear, v0, v1);
	range_empty(lo, hi);
	if ((long)(x.b - x.a + 1) * (long)(y.b - y.a + 1) > RANGE_DIRECT_CAP)
		large_range(c, level, img, linear, x, y, lo, hi);
	else
		quads_range(c, level, img, linear, x, y, lo, hi);
}

void tb_ref_level_range(const tb_ref_image *img, const tb_sampler_desc *s, tb_filter filter, float u0, float u1,
			float v0, float v1, float lo[4], float hi[4])
{
	source c = { NULL, s, 0, false };
	level_range(&c, 0, img, filter, u0, u1, v0, v1, lo, hi);
}

static void lookup_level_range(const source *c, int level, tb_filter filter, const float st[4], float lo[4],
			       float hi[4])
{
	const tb_ref_image *img = &c->tex->image[c->face][level];
	float w = (float)img->width, h = (float)img->height;
	level_range(c, level, img, filter, st[0] * w, st[1] * w, st[2] * h, st[3] * h, lo, hi);
}

/* Level 0's range under the mag filter, kept for the minifying branch. */
typedef struct memo {
	bool valid;
	tb_filter filter;
	float lo[4], hi[4];
} memo;

static void memo_level_range(const source *c, int level, tb_filter filter, const float st[4], const memo *m,
			     float lo[4], float hi[4])
{
	if (m->valid && level == 0 && filter == m->filter) {
		tb__copy4(lo, m->lo);
		tb__copy4(hi, m->hi);
	} else {
		lookup_level_range(c, level, filter, st, lo, hi);
	}
}

/* st = {s0, s1, t0, t1}; the result is added to lo/hi. */
static void lookup_range(const source *c, const float st[4], float l0, float l1, float lo[4], float hi[4])
{
	const tb_sampler_desc *s = c->s;
	int q = tb__top_level(c->tex);
	float rlo[4], rhi[4];
	memo m = { .valid = false };
	if (!(l0 <= l1)) {
		if (l1 < l0) {
			float t = l0;
			l0 = l1;
			l1 = t;
		} else { /* NaN: every lambda */
			l0 = -INFINITY;
			l1 = INFINITY;
		}
	}
	if (l0 <= 0.0f) {
		lookup_level_range(c, 0, s->mag_filter, st, m.lo, m.hi);
		m.valid = true;
		m.filter = s->mag_filter;
		range_union(lo, hi, m.lo, m.hi);
	}
	if (!(l1 > 0.0f))
		return;
	float a = fmaxf(l0, 0.0f); /* minification: lambda in (max(l0, 0), l1] */
	switch (s->mip_filter) {
	case TB_MIP_NEAREST: {
		int first, last;
		nearest_levels(a, l1, q + 1, &first, &last);
		for (int d = first; d <= last; d++) {
			memo_level_range(c, d, s->min_filter, st, &m, rlo, rhi);
			range_union(lo, hi, rlo, rhi);
		}
		return;
	}
	case TB_MIP_LINEAR: {
		if (a >= (float)q) {
			memo_level_range(c, q, s->min_filter, st, &m, rlo, rhi);
			range_union(lo, hi, rlo, rhi);
			return;
		}
		/* segments [k, k+1]: blend of level ranges, linear in the
		 * fraction, so its extremes lie at the fraction's ends */
		float plo[4], phi[4];
		int k = (int)floorf(a);
		memo_level_range(c, k, s->min_filter, st, &m, plo, phi);
		for (; k < q; k++) {
			float f0 = fmaxf(a, (float)k) - (float)k, f1 = fminf(l1, (float)(k + 1)) - (float)k;
			memo_level_range(c, k + 1, s->min_filter, st, &m, rlo, rhi);
			for (int ch = 0; ch < 4; ch++) {
				lo[ch] = minf(lo[ch], minf(tb__lerpf(plo[ch], rlo[ch], f0), tb__lerpf(plo[ch], rlo[ch], f1)));
				hi[ch] = maxf(hi[ch], maxf(tb__lerpf(phi[ch], rhi[ch], f0), tb__lerpf(phi[ch], rhi[ch], f1)));
			}
			tb__copy4(plo, rlo);
			tb__copy4(phi, rhi);
			if (l1 <= (float)(k + 1))
				break;
		}
		if (l1 >= (float)q) /* lambda >= q samples level q alone */
			range_union(lo, hi, plo, phi);
		return;
	}
	default:
		memo_level_range(c, 0, s->min_filter, st, &m, rlo, rhi);
		range_union(lo, hi, rlo, rhi);
		return;
	}
}

void tb_ref_lookup_range(const tb_ref_texture *tex, const tb_sampler_desc *s, float s0, float s1, float t0,
			 float t1, float lambda0, float lambda1, float lo[4], float hi[4])
{
	source c = { tex, s, 0, false };
	float st[4] = { s0, s1, t0, t1 };
	range_empty(lo, hi);
	lookup_range(&c, st, lambda0, lambda1, lo, hi);
}

/* Every face the box r +- dir_tol reaches, with a superset of its (s,t):
 * face f is reachable iff some point of the box has its major coordinate
 * at least as large as both others' magnitudes, and x/y over a box with
 * y > 0 takes its extremes at the corners. Returns a bit per face. */
static int cube_face_boxes(const float r[3], float dir_tol, float boxes[6][4])
{
	float tol = fabsf(dir_tol), bl[3], bh[3], minabs[3];
	for (int k = 0; k < 3; k++) {
		bl[k] = r[k] - tol;
		bh[k] = r[k] + tol;
		minabs[k] = bl[k] <= 0.0f && bh[k] >= 0.0f ? 0.0f : fminf(fabsf(bl[k]), fabsf(bh[k]));
	}
	int reach = 0;
	for (int face = 0; face < 6; face++) {
		int ax = face / 2, o1 = (ax + 1) % 3, o2 = (ax + 2) % 3;
		float mmax = face % 2 ? -bl[ax] : bh[ax], mmin = face % 2 ? -bh[ax] : bl[ax];
		if (!(mmax > 0.0f) || mmax < minabs[o1] || mmax < minabs[o2])
			continue;
		reach |= 1 << face;
		float *st = boxes[face];
		st[0] = 0.0f, st[1] = 1.0f, st[2] = 0.0f, st[3] = 1.0f;
		if (mmin > 0.0f) {
			float smin = INFINITY, smax = -INFINITY, tmin = INFINITY, tmax = -INFINITY;
			for (int n = 0; n < 8; n++) {
				float p[3] = { n & 1 ? bh[0] : bl[0], n & 2 ? bh[1] : bl[1], n & 4 ? bh[2] : bl[2] };
				float sc, tc, ma;
				tb_ref_cube_face_coords(face, p, &sc, &tc, &ma);
				float ps = (sc / ma + 1.0f) * 0.5f, pt = (tc / ma + 1.0f) * 0.5f;
				smin = minf(smin, ps);
				smax = maxf(smax, ps);
				tmin = minf(tmin, pt);
				tmax = maxf(tmax, pt);
			}
			st[0] = fminf(fmaxf(smin, 0.0f), 1.0f);
			st[1] = fminf(fmaxf(smax, 0.0f), 1.0f);
			st[2] = fminf(fmaxf(tmin, 0.0f), 1.0f);
			st[3] = fminf(fmaxf(tmax, 0.0f), 1.0f);
		}
	}
	return reach;
}

void tb_ref_lookup_range_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float dir_tol,
			      float lambda0, float lambda1, float lo[4], float hi[4])
{
	float boxes[6][4];
	int reach = cube_face_boxes(r, dir_tol, boxes);
	tb_sampler_desc cs = tb__cube_clamped(s);
	range_empty(lo, hi);
	for (int face = 0; face < 6; face++)
		if (reach & (1 << face)) {
			source c = { tex, &cs, face, s->seamless_cube };
			lookup_range(&c, boxes[face], lambda0, lambda1, lo, hi);
		}
}

/* --- weight-consistent membership ------------------------------------------- */

/* One candidate of a level: a quad (LINEAR) with its weight box, or a texel
 * (NEAREST: all four corners the same, weights 0). */
typedef struct patch {
	float t[4][4]; /* t00, t10, t01, t11 */
	float a0, a1, b0, b1;
} patch;

#define MAX_PATCHES 64
/* Most segment tests one lookup may cost before it gives up (-1). */
#define SEARCH_BUDGET 200000

typedef struct search {
	const tb_ref_accept *acc;
	float slack[4]; /* sum_j |m_ij|: how far a colour error of 1 moves output i */
	long budget;
	/* boxes: each level's range once per source and coordinate box, by filter */
	unsigned have[2];
	float blo[2][TB_MAX_LEVELS][4], bhi[2][TB_MAX_LEVELS][4];
} search;

/* Is some f in [f0, f1] with c0 + f (c1 - c0) accepted, every output
 * channel widened by err times its slack? The segment against the box. */
static bool seg_ok(search *q, const float c0[4], const float c1[4], float f0, float f1, float err)
{
	const tb_ref_accept *a = q->acc;
	q->budget--;
	for (int i = 0; i < 4; i++) {
		float o = a->a[i], d = 0;
		for (int j = 0; j < 4; j++) {
			o += a->m[i][j] * c0[j];
			d += a->m[i][j] * (c1[j] - c0[j]);
		}
		float lo = a->lo[i] - err * q->slack[i], hi = a->hi[i] + err * q->slack[i];
		/* o + f d in [lo, hi] */
		if (fabsf(d) < 1e-12f) {
			if (o < lo || o > hi)
				return false;
			continue;
		}
		float fa = (lo - o) / d, fb = (hi - o) / d;
		if (fa > fb) {
			float t = fa;
			fa = fb;
			fb = t;
		}
		f0 = tb__maxf(f0, fa);
		f1 = tb__minf(f1, fb);
		if (f0 > f1)
			return false;
	}
	return true;
}

static float absmax_diff(const float a[4], const float b[4])
{
	float m = 0;
	for (int k = 0; k < 4; k++)
		m = fmaxf(m, fabsf(a[k] - b[k]));
	return m;
}

/* Grid points over [w0, w1] fine enough that a colour changing by at most
 * `rate` per unit weight is within err of its value at some point. */
static int grid_count(float w0, float w1, float rate, float err)
{
	float n = (w1 - w0) * rate / err;
	if (!(n < 4096.0f))
		return 4097;
	return (int)ceilf(n) + 1;
}

static float grid_at(float w0, float w1, int n, int k)
{
	return n <= 1 ? w0 : w0 + (w1 - w0) * (float)k / (float)(n - 1);
}

/* The level's candidates for a coordinate box: -1 when there are more than
 * MAX_PATCHES. */
static int level_patches(const source *c, int level, tb_filter filter, const float st[4], patch *out)
{
	const tb_ref_image *img = &c->tex->image[c->face][level];
	float w = (float)img->width, h = (float)img->height;
	bool linear = filter != TB_FILTER_NEAREST;
	axis x = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_s, img->width, linear, st[0] * w, st[1] * w);
	axis y = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_t, img->height, linear, st[2] * h,
			    st[3] * h);
	if ((long)(x.b - x.a + 1) * (long)(y.b - y.a + 1) > MAX_PATCHES)
		return -1;
	int n = 0;
	for (int j = y.a; j <= y.b; j++)
		for (int i = x.a; i <= x.b; i++) {
			patch *p = &out[n++];
			src_texel(c, img, level, i, j, p->t[0]);
			if (!linear) {
				tb__copy4(p->t[1], p->t[0]);
				tb__copy4(p->t[2], p->t[0]);
				tb__copy4(p->t[3], p->t[0]);
				p->a0 = p->a1 = p->b0 = p->b1 = 0;
				continue;
			}
			src_texel(c, img, level, i + 1, j, p->t[1]);
			src_texel(c, img, level, i, j + 1, p->t[2]);
			src_texel(c, img, level, i + 1, j + 1, p->t[3]);
			p->a0 = i == x.a ? x.w_lo : 0.0f;
			p->a1 = i == x.b ? x.w_hi : 1.0f;
			p->b0 = j == y.a ? y.w_lo : 0.0f;
			p->b1 = j == y.b ? y.w_hi : 1.0f;
		}
	return n;
}

/* Grid of results over a patch's weights, within err of every result it
 * can give; false when it would exceed max points. */
static bool patch_points(const patch *p, float err, float (*pts)[4], int max, int *count)
{
	float ra = fmaxf(absmax_diff(p->t[1], p->t[0]), absmax_diff(p->t[3], p->t[2]));
	float rb = fmaxf(absmax_diff(p->t[2], p->t[0]), absmax_diff(p->t[3], p->t[1]));
	int na = grid_count(p->a0, p->a1, ra, err), nb = grid_count(p->b0, p->b1, rb, err);
	if ((long)na * nb + *count > max)
		return false;
	for (int ka = 0; ka < na; ka++)
		for (int kb = 0; kb < nb; kb++)
			tb__bilerp(p->t[0], p->t[1], p->t[2], p->t[3], grid_at(p->a0, p->a1, na, ka),
			       grid_at(p->b0, p->b1, nb, kb), pts[(*count)++]);
	return true;
}

/* Is some f in [f0, f1] with (1 - f) A + f B accepted, A and B anywhere in
 * their per-channel boxes? Each output channel's range is linear in f at
 * both ends (interval arithmetic through m), so each gives an interval of f. */
static bool box_ok(search *q, const float loA[4], const float hiA[4], const float loB[4], const float hiB[4],
		   float f0, float f1)
{
	const tb_ref_accept *a = q->acc;
	q->budget--;
	for (int i = 0; i < 4; i++) {
		float la = a->a[i], ha = a->a[i], lb = a->a[i], hb = a->a[i];
		for (int j = 0; j < 4; j++) {
			float m = a->m[i][j];
			la += fminf(m * loA[j], m * hiA[j]);
			ha += fmaxf(m * loA[j], m * hiA[j]);
			lb += fminf(m * loB[j], m * hiB[j]);
			hb += fmaxf(m * loB[j], m * hiB[j]);
		}
		float lo = a->lo[i] - a->tol * q->slack[i], hi = a->hi[i] + a->tol * q->slack[i];
		/* la + f (lb - la) <= hi and ha + f (hb - ha) >= lo */
		const float base[2] = { la - hi, lo - ha }, slope[2] = { lb - la, ha - hb };
		for (int n = 0; n < 2; n++) { /* base + f slope <= 0 */
			if (fabsf(slope[n]) < 1e-12f) {
				if (base[n] > 0)
					return false;
				continue;
			}
			float r = -base[n] / slope[n];
			if (slope[n] > 0)
				f1 = fminf(f1, r);
			else
				f0 = fmaxf(f0, r);
		}
		if (f0 > f1)
			return false;
	}
	return true;
}

/* A level's range for an anisotropic lookup, computed once per search:
 * its taps are the implementation's, each a weighted sum of texels the
 * footprint reads, so the range is that of those texels (the ones the
 * filter's quads, or NEAREST's texels, over the coordinate box touch). */
static void level_box(search *q, const source *c, int level, tb_filter filter, const float st[4], const float **lo,
		      const float **hi)
{
	int f = filter == TB_FILTER_NEAREST ? 0 : 1;
	if (!(q->have[f] & (1u << level))) {
		const tb_ref_image *img = &c->tex->image[c->face][level];
		float w = (float)img->width, h = (float)img->height;
		axis x = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_s, img->width, f, st[0] * w,
				    st[1] * w);
		axis y = axis_range(c->seamless ? TB_WRAP_CLAMP_TO_EDGE : c->s->wrap_t, img->height, f, st[2] * h,
				    st[3] * h);
		range_empty(q->blo[f][level], q->bhi[f][level]);
		texel_rect_range(c, img, level, x.a, x.b + f, y.a, y.b + f, q->blo[f][level], q->bhi[f][level]);
		q->have[f] |= 1u << level;
	}
	*lo = q->blo[f][level];
	*hi = q->bhi[f][level];
}

/* One level: alpha on a grid, beta exact (the segment between the rows). */
static int single_allows(search *q, const source *c, int level, tb_filter filter, const float st[4])
{
	if (q->acc->boxes) {
		const float *lo, *hi;
		level_box(q, c, level, filter, st, &lo, &hi);
		return box_ok(q, lo, hi, lo, hi, 0, 0);
	}
	patch p[MAX_PATCHES];
	int n = level_patches(c, level, filter, st, p);
	if (n < 0)
		return -1;
	float err = q->acc->tol;
	for (int k = 0; k < n; k++) {
		float ra = fmaxf(absmax_diff(p[k].t[1], p[k].t[0]), absmax_diff(p[k].t[3], p[k].t[2]));
		int na = grid_count(p[k].a0, p[k].a1, ra, err);
		for (int ka = 0; ka < na; ka++) {
			float a = grid_at(p[k].a0, p[k].a1, na, ka), r0[4], r1[4];
			for (int ch = 0; ch < 4; ch++) {
				r0[ch] = tb__lerpf(p[k].t[0][ch], p[k].t[1][ch], a);
				r1[ch] = tb__lerpf(p[k].t[2][ch], p[k].t[3][ch], a);
			}
			if (seg_ok(q, r0, r1, p[k].b0, p[k].b1, err))
				return 1;
			if (q->budget < 0)
				return -1;
		}
	}
	return 0;
}

#define MAX_POINTS 1024

/* The output channels of the acceptance, a + m c, of n colours. */
static void accept_outputs(const tb_ref_accept *a, const float (*c)[4], int n, float (*out)[4])
{
	for (int k = 0; k < n; k++)
		for (int i = 0; i < 4; i++) {
			float o = a->a[i];
			for (int j = 0; j < 4; j++)
				o += a->m[i][j] * c[k][j];
			out[k][i] = o;
		}
}

/* Can (1 - f) x + f y, f in [f0, f1], with one end fixed (x, or y when
 * fixed_end is 1) and the other anywhere in [olo, ohi], reach [lo, hi] in
 * every channel? Bilinear in f and the free end, so its extremes are at the
 * four corners. A necessary condition of seg_ok for every pair that
 * shares the fixed end: false lets pair_allows skip them all. The margin
 * (1e-4, a hundred times float rounding of these sums) keeps it from
 * skipping a pair seg_ok's own arithmetic would accept. */
static bool end_can_reach(const float fixed[4], int fixed_end, const float olo[4], const float ohi[4], float f0,
			  float f1, const float lo[4], const float hi[4])
{
	for (int i = 0; i < 4; i++) {
		float mn = INFINITY, mx = -INFINITY;
		for (int k = 0; k < 4; k++) {
			float f = k & 1 ? f1 : f0, other = k & 2 ? ohi[i] : olo[i];
			float v = fixed_end ? (1 - f) * other + f * fixed[i] : (1 - f) * fixed[i] + f * other;
			mn = tb__minf(mn, v);
			mx = tb__maxf(mx, v);
		}
		float margin = 1e-4f * (1 + fabsf(mn) + fabsf(mx));
		if (mx < lo[i] - margin || mn > hi[i] + margin)
			return false;
	}
	return true;
}

static void outputs_box(const float (*o)[4], const int *which, int n, float lo[4], float hi[4])
{
	range_empty(lo, hi);
	for (int k = 0; k < n; k++)
		for (int i = 0; i < 4; i++) {
			lo[i] = tb__minf(lo[i], o[which[k]][i]);
			hi[i] = tb__maxf(hi[i], o[which[k]][i]);
		}
}

/* Two levels blended by f in [f0, f1]: each level's results on a grid
 * within err, the blend exact (the segment between them). */
static int pair_allows(search *q, const source *c, int k, tb_filter filter, const float st[4], float f0, float f1)
{
	if (q->acc->boxes) {
		const float *loA, *hiA, *loB, *hiB;
		level_box(q, c, k, filter, st, &loA, &hiA);
		level_box(q, c, k + 1, filter, st, &loB, &hiB);
		return box_ok(q, loA, hiA, loB, hiB, f0, f1);
	}
	patch pa[MAX_PATCHES], pb[MAX_PATCHES];
	int na = level_patches(c, k, filter, st, pa), nb = level_patches(c, k + 1, filter, st, pb);
	if (na < 0 || nb < 0)
		return -1;
	static _Thread_local float A[MAX_POINTS][4], B[MAX_POINTS][4];
	int ca = 0, cb = 0;
	float err = q->acc->tol;
	for (int i = 0; i < na; i++)
		if (!patch_points(&pa[i], err, A, MAX_POINTS, &ca))
			return -1;
	for (int i = 0; i < nb; i++)
		if (!patch_points(&pb[i], err, B, MAX_POINTS, &cb))
			return -1;
	if ((long)ca * cb > q->budget)
		return -1;
	/* Every pair (i, j) is a segment between the levels' colours; a point
	 * whose segments to all of the other level's (their box) cannot reach
	 * the accepted box in some channel is left out, then the other level's
	 * points against the kept ones' box. seg_ok judges the pairs left, in
	 * the same order, and the budget is charged as if every pair before the
	 * first accepted one (all, when none is) had been judged. */
	static _Thread_local float OA[MAX_POINTS][4], OB[MAX_POINTS][4];
	static _Thread_local int keepA[MAX_POINTS], keepB[MAX_POINTS];
	const tb_ref_accept *acc = q->acc;
	float lo[4], hi[4], blo[4], bhi[4];
	for (int i = 0; i < 4; i++) {
		lo[i] = acc->lo[i] - err * q->slack[i];
		hi[i] = acc->hi[i] + err * q->slack[i];
	}
	accept_outputs(acc, (const float(*)[4])A, ca, OA);
	accept_outputs(acc, (const float(*)[4])B, cb, OB);
	int ka = 0, kb = 0;
	for (int j = 0; j < cb; j++)
		keepB[j] = j;
	outputs_box((const float(*)[4])OB, keepB, cb, blo, bhi);
	for (int i = 0; i < ca; i++)
		if (end_can_reach(OA[i], 0, blo, bhi, f0, f1, lo, hi))
			keepA[ka++] = i;
	if (ka > 0) {
		outputs_box((const float(*)[4])OA, keepA, ka, blo, bhi);
		for (int j = 0; j < cb; j++)
			if (end_can_reach(OB[j], 1, blo, bhi, f0, f1, lo, hi))
				keepB[kb++] = j;
	}
	long budget = q->budget;
	for (int x = 0; x < ka; x++)
		for (int y = 0; y < kb; y++)
			if (seg_ok(q, A[keepA[x]], B[keepB[y]], f0, f1, err)) {
				q->budget = budget - ((long)keepA[x] * cb + keepB[y] + 1);
				return 1;
			}
	q->budget = budget - (long)ca * cb;
	return 0;
}

/* The candidates of lookup_range, each searched with one set of weights. */
static int lookup_allows(search *q, const source *c, const float st[4], float l0, float l1)
{
	const tb_sampler_desc *s = c->s;
	q->have[0] = q->have[1] = 0;
	int top = tb__top_level(c->tex), r, unknown = 0;
	if (!(l0 <= l1)) {
		if (l1 < l0) {
			float t = l0;
			l0 = l1;
			l1 = t;
		} else {
			l0 = -INFINITY;
			l1 = INFINITY;
		}
	}
#define TRY(call)                     \
	do {                          \
		r = (call);           \
		if (r > 0)            \
			return 1;     \
		unknown |= r < 0;     \
	} while (0)
	/* Coarse levels first: their footprints are the smallest, and a
	 * result that passes usually passes there; level 0 last. */
	float a = fmaxf(l0, 0.0f);
	if (l1 > 0.0f) {
		switch (s->mip_filter) {
		case TB_MIP_NEAREST: {
			int first, last;
			nearest_levels(a, l1, top + 1, &first, &last);
			for (int d = last; d >= first; d--)
				TRY(single_allows(q, c, d, s->min_filter, st));
			break;
		}
		case TB_MIP_LINEAR: {
			if (l1 >= (float)top) /* lambda >= q samples level q alone */
				TRY(single_allows(q, c, top, s->min_filter, st));
			if (a >= (float)top)
				break;
			int k0 = (int)floorf(a), k1 = (int)ceilf(l1) - 1;
			k1 = k1 > top - 1 ? top - 1 : k1 < k0 ? k0 : k1;
			for (int k = k1; k >= k0; k--) { /* segments [k, k+1] */
				float f0 = fmaxf(a, (float)k) - (float)k, f1 = fminf(l1, (float)(k + 1)) - (float)k;
				TRY(pair_allows(q, c, k, s->min_filter, st, f0, f1));
			}
			break;
		}
		default:
			TRY(single_allows(q, c, 0, s->min_filter, st));
			break;
		}
	}
	if (l0 <= 0.0f)
		TRY(single_allows(q, c, 0, s->mag_filter, st));
#undef TRY
	return unknown ? -1 : 0;
}

static search search_init(const tb_ref_accept *acc)
{
	search q = { .acc = acc, .budget = SEARCH_BUDGET };
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			q.slack[i] += fabsf(acc->m[i][j]);
	return q;
}

int tb_ref_lookup_allows(const tb_ref_texture *tex, const tb_sampler_desc *s, float s0, float s1, float t0,
			 float t1, float lambda0, float lambda1, const tb_ref_accept *acc)
{
	source c = { tex, s, 0, false };
	search q = search_init(acc);
	const float st[4] = { s0, s1, t0, t1 };
	return lookup_allows(&q, &c, st, lambda0, lambda1);
}

int tb_ref_lookup_allows_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float dir_tol,
			      float lambda0, float lambda1, const tb_ref_accept *acc)
{
	float boxes[6][4];
	int reach = cube_face_boxes(r, dir_tol, boxes), unknown = 0;
	tb_sampler_desc cs = tb__cube_clamped(s);
	search q = search_init(acc);
	for (int face = 0; face < 6; face++)
		if (reach & (1 << face)) {
			source c = { tex, &cs, face, s->seamless_cube };
			int res = lookup_allows(&q, &c, boxes[face], lambda0, lambda1);
			if (res > 0)
				return 1;
			unknown |= res < 0;
		}
	return unknown ? -1 : 0;
}

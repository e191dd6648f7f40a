/* raster.c - the reference rasterizer (see raster.h).
 *
 * Plain, exact and slow-enough-to-read: double-precision edge functions at
 * pixel centres with a top-left rule, near/far clipping in clip space,
 * perspective-correct varyings, shading per 2x2 quad so derivatives are
 * taken as GPUs take them.
 *
 * A draw's rows are cut into bands, one thread each (bench/ref/parallel.h):
 * every pixel is one band's, which meets the draw's triangles in their
 * order, so each pixel's result is the one a single thread computes. A
 * band appends its lookups and alternatives to arrays of its own, indexed
 * from a range of indices no other band uses, and the draw ends by
 * appending them to the target's in band order and renumbering (merge).
 */
#include "bench/ref/raster.h"
#include "bench/ref/parallel.h"

#include <float.h>
#include <malloc.h>
#include <pthread.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MODE_CAPTURE, MODE_SHADE, MODE_OVERRIDE };

/* The maximum LOD bias the reference assumes (llvmpipe, lavapipe and most
 * GPUs report 16; the verifier clamps with the device's own value). */
#define REF_MAX_LOD_BIAS 16.0f

void tb_ref_memory_tune(void)
{
	mallopt(M_MMAP_THRESHOLD, 256 << 20);
	mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

/* The last large target destroyed, kept for the next of its size: a
 * 1920x1080 target's pixel records alone are 315 MB, above the 256 MB
 * from which glibc maps a block from the kernel afresh for each case
 * (tb_ref_memory_tune), and the first touch of such a mapping costs some
 * 10 us a page (0.8 s a case here). Only targets of at least
 * KEEP_MIN_PIXELS are kept (a dynamic cube's small faces do not push a
 * frame's target out). */
#define KEEP_MIN_PIXELS (512 * 512)
static pthread_mutex_t kept_lock = PTHREAD_MUTEX_INITIALIZER;
static tb_ref_target *kept;

static void free_target(tb_ref_target *t)
{
	if (!t)
		return;
	free(t->color);
	free(t->depth);
	free(t->pixels);
	free(t->uncertain);
	free(t->cover_tmp);
	free(t->pool);
	free(t->alts);
	free(t->alt_head);
	free(t->certain);
	free(t->zslope);
	free(t);
}

tb_ref_target *tb_ref_target_create(int width, int height)
{
	if (width <= 0 || height <= 0)
		return NULL;
	pthread_mutex_lock(&kept_lock);
	tb_ref_target *t = kept && kept->width == width && kept->height == height ? kept : NULL;
	if (t)
		kept = NULL;
	pthread_mutex_unlock(&kept_lock);
	if (t) { /* as new: cleared, no draws, its masks zero (a failed draw may leave some) */
		memset(t->cover_tmp, 0, (size_t)width * (size_t)height * TB_REF_COVER_LEVELS * sizeof *t->cover_tmp);
		tb_ref_clear(t, (float[4]){ 0, 0, 0, 0 });
		return t;
	}
	t = calloc(1, sizeof *t);
	if (!t)
		return NULL;
	size_t n = (size_t)width * (size_t)height;
	t->width = width;
	t->height = height;
	/* tb_ref_clear below writes these: no zeroing twice (hundreds of MB at 1080p) */
	t->color = malloc(n * 4 * sizeof *t->color);
	t->depth = malloc(n * sizeof *t->depth);
	t->pixels = malloc(n * sizeof *t->pixels);
	t->uncertain = malloc(n);
	t->cover_tmp = calloc(n * TB_REF_COVER_LEVELS, sizeof *t->cover_tmp);
	/* room for one lookup per pixel and some overdraw: grown when needed */
	t->pool_cap = n + n / 4 + TB_REF_MAX_LOOKUPS;
	t->pool = malloc(t->pool_cap * sizeof *t->pool);
	t->alt_head = malloc(n * sizeof *t->alt_head);
	t->certain = malloc(n);
	t->zslope = malloc(n * sizeof *t->zslope);
	if (!t->color || !t->depth || !t->pixels || !t->uncertain || !t->cover_tmp || !t->pool || !t->alt_head ||
	    !t->certain || !t->zslope) {
		tb_ref_target_destroy(t);
		return NULL;
	}
	tb_ref_clear(t, (float[4]){ 0, 0, 0, 0 });
	return t;
}

void tb_ref_target_destroy(tb_ref_target *t)
{
	if (!t)
		return;
	if ((size_t)t->width * (size_t)t->height < KEEP_MIN_PIXELS) {
		free_target(t);
		return;
	}
	pthread_mutex_lock(&kept_lock);
	tb_ref_target *old = kept;
	kept = t;
	pthread_mutex_unlock(&kept_lock);
	free_target(old);
}

void tb_ref_clear(tb_ref_target *t, const float rgba[4])
{
	size_t n = (size_t)t->width * (size_t)t->height;
	memcpy(t->clear, rgba, sizeof t->clear);
	for (size_t i = 0; i < n; i++) {
		memcpy(&t->color[i * 4], rgba, 4 * sizeof(float));
		t->depth[i] = 1.0f;
	}
	memset(t->pixels, 0, n * sizeof *t->pixels);
	memset(t->uncertain, 0, n);
	t->pool_len = 0;
	t->alt_len = 0;
	memset(t->alt_head, 0, n * sizeof *t->alt_head);
	memset(t->certain, 0, n);
	memset(t->zslope, 0, n * sizeof *t->zslope);
	t->error[0] = 0;
	t->draws = 0;
}

void tb_ref_target_rgba8(const tb_ref_target *t, uint8_t *out)
{
	size_t n = (size_t)t->width * (size_t)t->height * 4;
	for (size_t i = 0; i < n; i++) {
		float c = t->color[i];
		c = c < 0 ? 0 : c > 1 ? 1 : c;
		out[i] = (uint8_t)lrintf(c * 255.0f);
	}
}

/* --- lookups ----------------------------------------------------------------- */

static tb_ref_lookup *next_lookup(tb_ref_frag *f)
{
	if (f->next >= TB_REF_MAX_LOOKUPS) {
		f->overflow = true;
		return NULL;
	}
	return &f->lookups[f->next++];
}

/* Face coordinates of r on a given face (Table 8.19), for derivatives that
 * stay on the face the centre selected. */
static void face_st(int face, const float r[3], float st[2])
{
	float sc, tc, ma;
	switch (face) {
	case 0: sc = -r[2]; tc = -r[1]; ma = r[0]; break;
	case 1: sc = r[2]; tc = -r[1]; ma = r[0]; break;
	case 2: sc = r[0]; tc = r[2]; ma = r[1]; break;
	case 3: sc = r[0]; tc = -r[2]; ma = r[1]; break;
	case 4: sc = r[0]; tc = -r[1]; ma = r[2]; break;
	default: sc = -r[0]; tc = -r[1]; ma = r[2]; break;
	}
	ma = fabsf(ma);
	if (ma == 0)
		ma = 1e-30f;
	st[0] = (sc / ma + 1) * 0.5f;
	st[1] = (tc / ma + 1) * 0.5f;
}

/* Texel-space derivatives of a lookup: 2D directly, cube on the centre's face. */
void tb_ref_lookup_texel_derivs(const tb_ref_lookup *l, int w, int h, float d[4])
{
	if (!l->cube) {
		d[0] = l->ddx[0] * w;
		d[1] = l->ddx[1] * h;
		d[2] = l->ddy[0] * w;
		d[3] = l->ddy[1] * h;
		return;
	}
	float s0, t0, st[2], sx[2], sy[2];
	int face = tb_ref_cube_face(l->coord, &s0, &t0);
	float rx[3], ry[3];
	for (int i = 0; i < 3; i++) {
		rx[i] = l->coord[i] + l->ddx[i];
		ry[i] = l->coord[i] + l->ddy[i];
	}
	face_st(face, l->coord, st);
	face_st(face, rx, sx);
	face_st(face, ry, sy);
	d[0] = (sx[0] - st[0]) * w;
	d[1] = (sx[1] - st[1]) * h;
	d[2] = (sy[0] - st[0]) * w;
	d[3] = (sy[1] - st[1]) * h;
}

static void shade_lookup(const tb_ref_draw_desc *draw, const tb_ref_lookup *l, float out[4])
{
	const tb_ref_texture *tex = draw->textures[l->unit];
	const tb_sampler_desc *s = &draw->samplers[l->unit];
	int w = tex->image[0][0].width, h = tex->image[0][0].height;
	float d[4];
	tb_ref_lookup_texel_derivs(l, w, h, d);
	float px = sqrtf(d[0] * d[0] + d[1] * d[1]), py = sqrtf(d[2] * d[2] + d[3] * d[3]);
	float pmax = fmaxf(px, py), pmin = fminf(px, py);
	/* Anisotropy after the specification's example: N taps along the major
	 * axis at lambda = log2(Pmax / N). */
	int taps = 1;
	if (s->max_anisotropy > 1 && pmin > 0) {
		float n = ceilf(pmax / pmin);
		taps = (int)fminf(n, floorf(s->max_anisotropy));
		if (taps < 1)
			taps = 1;
	}
	float rho = taps > 1 ? pmax / (float)taps : tb_ref_rho(d[0], d[1], d[2], d[3]);
	float lambda = tb_ref_lambda(log2f(rho), s->lod_bias, l->bias, REF_MAX_LOD_BIAS, s->min_lod, s->max_lod);
	if (l->cube) {
		tb_ref_sample_cube(tex, s, l->coord, lambda, draw->rounding, out);
		return;
	}
	if (taps == 1) {
		tb_ref_sample_2d(tex, s, l->coord, lambda, draw->rounding, out);
		return;
	}
	const float *axis = px >= py ? l->ddx : l->ddy;
	float acc[4] = { 0, 0, 0, 0 };
	for (int k = 0; k < taps; k++) {
		float off = ((float)k + 0.5f) / (float)taps - 0.5f, c[4];
		float st[2] = { l->coord[0] + axis[0] * off, l->coord[1] + axis[1] * off };
		tb_ref_sample_2d(tex, s, st, lambda, draw->rounding, c);
		for (int i = 0; i < 4; i++)
			acc[i] += c[i] / (float)taps;
	}
	memcpy(out, acc, sizeof acc);
}

/* Capture: lookups before f->resolved sample with their derivatives (so a
 * dependent lookup sees the colour it depends on), lookup f->resolved
 * records its coordinate, later ones return zeros. Shade: every lookup
 * samples at the coordinate it is asked for with the quad's derivatives. */
static void lookup(tb_ref_frag *f, int unit, bool cube, const float *coord, float bias, float out[4])
{
	out[0] = out[1] = out[2] = out[3] = 0;
	if (f->mode == MODE_OVERRIDE) {
		if (f->next < TB_REF_MAX_LOOKUPS) {
			memcpy(out, f->override[f->next], 4 * sizeof(float));
			/* the coordinate asked for (tb_ref_probe_coords) */
			memset(f->lookups[f->next].coord, 0, sizeof f->lookups[f->next].coord);
			memcpy(f->lookups[f->next].coord, coord, (cube ? 3 : 2) * sizeof(float));
		}
		f->next++;
		return;
	}
	int k = f->next;
	tb_ref_lookup *l = next_lookup(f);
	if (!l || unit < 0 || unit >= TB_MAX_TEXTURES || !f->draw->textures[unit])
		return;
	l->unit = unit;
	l->cube = cube;
	l->bias = bias;
	memset(l->coord, 0, sizeof l->coord);
	memcpy(l->coord, coord, (cube ? 3 : 2) * sizeof(float));
	if (f->mode == MODE_CAPTURE && k >= f->resolved)
		return;
	shade_lookup(f->draw, l, out);
}

void tb_ref_texture_2d(tb_ref_frag *f, int unit, const float st[2], float bias, float out[4])
{
	lookup(f, unit, false, st, bias, out);
}

void tb_ref_texture_cube(tb_ref_frag *f, int unit, const float r[3], float bias, float out[4])
{
	lookup(f, unit, true, r, bias, out);
}

void tb_ref_shade_record(const tb_ref_target *t, const tb_ref_pixel *rec, int x, int y,
			 const float (*lookup_colors)[4], float out[4])
{
	tb_ref_pixel px = *rec;
	tb_ref_lookup scratch[TB_REF_MAX_LOOKUPS];
	tb_ref_frag f = { .x = x, .y = y, .mode = MODE_OVERRIDE, .lookups = scratch, .draw = &t->draw[px.draw],
			  .override = lookup_colors };
	memcpy(f.var, px.var, sizeof f.var);
	f.draw->fs(f.draw->uniforms, &f, out);
}

void tb_ref_probe(const tb_ref_target *t, const tb_ref_pixel *rec, int x, int y, const float (*lookup_colors)[4],
		  float (*coords)[3], float out[4])
{
	tb_ref_pixel px = *rec;
	tb_ref_lookup scratch[TB_REF_MAX_LOOKUPS];
	memset(scratch, 0, sizeof scratch);
	tb_ref_frag f = { .x = x, .y = y, .mode = MODE_OVERRIDE, .lookups = scratch, .draw = &t->draw[px.draw],
			  .override = lookup_colors };
	memcpy(f.var, px.var, sizeof f.var);
	f.draw->fs(f.draw->uniforms, &f, out);
	for (int k = 0; k < px.lookups; k++)
		memcpy(coords[k], scratch[k].coord, sizeof coords[k]);
}

void tb_ref_probe_coords(const tb_ref_target *t, const tb_ref_pixel *rec, int x, int y,
			 const float (*lookup_colors)[4], float (*coords)[3])
{
	float out[4];
	tb_ref_probe(t, rec, x, y, lookup_colors, coords, out);
}

void tb_ref_shade_override(const tb_ref_target *t, int x, int y, const float (*lookup_colors)[4], float out[4])
{
	tb_ref_shade_record(t, &t->pixels[(size_t)y * (size_t)t->width + (size_t)x], x, y, lookup_colors, out);
}

void tb_ref_lookup_size(const tb_ref_target *t, const tb_ref_pixel *px, int k, int *w, int *h)
{
	const tb_ref_texture *tex = t->draw[px->draw].textures[tb_ref_pixel_lookups(t, px)[k].unit];
	*w = tex ? tex->image[0][0].width : 1;
	*h = tex ? tex->image[0][0].height : 1;
}

/* --- triangles ------------------------------------------------------------------ */

typedef struct {
	double x, y;  /* window coordinates */
	float z;      /* NDC depth */
	float iw;     /* 1 / w */
	float var[TB_REF_MAX_VARYINGS];
} screen_vertex;

/* Clips a polygon against one plane a*z + b*w >= 0 in clip space. */
static int clip_plane(const tb_ref_vertex_out *in, int n, tb_ref_vertex_out *out, float a, float b, int varyings)
{
	int m = 0;
	for (int i = 0; i < n; i++) {
		const tb_ref_vertex_out *p = &in[i], *q = &in[(i + 1) % n];
		float dp = a * p->clip[2] + b * p->clip[3], dq = a * q->clip[2] + b * q->clip[3];
		if (dp >= 0)
			out[m++] = *p;
		if ((dp >= 0) != (dq >= 0)) {
			float s = dp / (dp - dq);
			tb_ref_vertex_out *o = &out[m++];
			for (int k = 0; k < 4; k++)
				o->clip[k] = p->clip[k] + s * (q->clip[k] - p->clip[k]);
			for (int k = 0; k < varyings; k++)
				o->var[k] = p->var[k] + s * (q->var[k] - p->var[k]);
		}
	}
	return m;
}

static screen_vertex to_screen(const tb_ref_target *t, const tb_ref_vertex_out *v, int varyings)
{
	screen_vertex s;
	float iw = 1.0f / v->clip[3];
	s.x = ((double)v->clip[0] * iw + 1.0) * 0.5 * t->width;
	s.y = ((double)v->clip[1] * iw + 1.0) * 0.5 * t->height;
	s.z = v->clip[2] * iw;
	s.iw = iw;
	for (int k = 0; k < varyings; k++)
		s.var[k] = v->var[k] * iw;
	return s;
}

/* Top-left rule in a y-up window, for a counter-clockwise triangle: an edge
 * owns the centres on it when it is a left edge (going down) or a top edge
 * (horizontal, going left). */
static bool owns_edge(const screen_vertex *a, const screen_vertex *b)
{
	double dx = b->x - a->x, dy = b->y - a->y;
	return dy < 0 || (dy == 0 && dx < 0);
}

static double edge(const screen_vertex *a, const screen_vertex *b, double px, double py)
{
	return (b->x - a->x) * (py - a->y) - (b->y - a->y) * (px - a->x);
}

/* One thread's rows of a draw: [y_lo, y_hi), y_lo even (2x2 quads stay
 * whole). Its lookups and alternatives go to pool and alts; their indices
 * are virtual, pool_virt + i and alt_virt + i, above every index the
 * target holds and apart from every other band's, so that a pixel's
 * index says whose array it points into until merge renumbers them. */
typedef struct band {
	tb_ref_target *t;
	int di, y_lo, y_hi;
	const screen_vertex (*tris)[3]; /* the draw's triangles on screen, in order */
	size_t ntris;
	tb_ref_lookup *pool;
	size_t len, cap;
	uint32_t pool_virt, pool_span;
	bool adopted;                   /* pool is the target's own (empty when the draw began) */
	tb_ref_alt *alts;
	size_t alt_len, alt_cap;
	uint32_t alt_virt, alt_span;
	char error[160];
} band;

/* A pixel's lookups, in the band's array or the target's. */
static const tb_ref_lookup *band_lookups(const band *b, const tb_ref_pixel *px)
{
	if (px->lookup_at >= b->pool_virt)
		return b->pool + (px->lookup_at - b->pool_virt);
	return b->t->pool + px->lookup_at;
}

/* Alternative n (index + 1, as alt_head and next hold them). */
static tb_ref_alt *band_alt(band *b, uint32_t n)
{
	if (n - 1 >= b->alt_virt)
		return &b->alts[n - 1 - b->alt_virt];
	return &b->t->alts[n - 1];
}

/* Appends a pixel's lookups to the band's pool; false when out of memory. */
static bool pool_add(band *b, tb_ref_pixel *px, const tb_ref_lookup *l)
{
	if (b->len + px->lookups > b->cap) {
		size_t cap = b->cap ? b->cap * 2 : 4096;
		while (cap < b->len + px->lookups)
			cap *= 2;
		tb_ref_lookup *p = realloc(b->pool, cap * sizeof *p);
		if (!p || cap > b->pool_span)
			return (b->pool = p ? p : b->pool), false;
		b->pool = p;
		b->cap = cap;
	}
	px->lookup_at = b->pool_virt + (uint32_t)b->len;
	if (px->lookups)
		memcpy(b->pool + b->len, l, px->lookups * sizeof *l);
	b->len += px->lookups;
	return true;
}

/* Adds an alternative fragment to pixel idx (its lookups into the pool);
 * false when out of memory. */
static bool alt_add(band *b, size_t idx, const tb_ref_pixel *rec, const tb_ref_lookup *l, float z, int level)
{
	if (b->alt_len == b->alt_cap) {
		size_t cap = b->alt_cap ? b->alt_cap * 2 : 1024;
		tb_ref_alt *a = realloc(b->alts, cap * sizeof *a);
		if (!a || cap > b->alt_span)
			return (b->alts = a ? a : b->alts), false;
		b->alts = a;
		b->alt_cap = cap;
	}
	tb_ref_alt *a = &b->alts[b->alt_len];
	tb_ref_lookup copy[TB_REF_MAX_LOOKUPS]; /* l may lie in the pool, which may move */
	memcpy(copy, l, rec->lookups * sizeof *l);
	a->rec = *rec;
	a->rec.covered = 1;
	if (!pool_add(b, &a->rec, copy))
		return false;
	a->z = z;
	a->level = (uint8_t)level;
	a->next = b->t->alt_head[idx];
	b->t->alt_head[idx] = b->alt_virt + (uint32_t)++b->alt_len;
	return true;
}

/* How far a vertex may move along x or y at coverage level k: 2^-bits. */
static double snap_step(int level)
{
	return ldexp(1.0, -(TB_REF_SUBPIXEL_MAX - level));
}

/* The finest coverage level at which two fragments' depths, dz apart, may
 * swap: snapping moves each by up to 2^-bits pixel along x and y, so its
 * depth by 2^-bits times its slope (the sum of both slopes, plus a few
 * float ulps of D32F); -1 when not even at the coarsest. */
static int depth_level(float dz, float slopes, float z)
{
	for (int k = 0; k < TB_REF_COVER_LEVELS; k++)
		if (fabsf(dz) <= (float)snap_step(k) * slopes + 4 * FLT_EPSILON * fabsf(z))
			return k;
	return -1;
}

/* A winner that covers the whole tolerance disc at depth z hides the
 * alternatives more than `margin` behind it. */
static void alt_drop_behind(band *b, size_t idx, float z, float margin)
{
	uint32_t *link = &b->t->alt_head[idx];
	while (*link) {
		tb_ref_alt *a = band_alt(b, *link);
		if (a->z > z + margin)
			*link = a->next;
		else
			link = &a->next;
	}
}

static void blend_write(const tb_ref_draw_desc *d, float *dst, const float src[4])
{
	if (d->blend == TB_BLEND_ALPHA) {
		float a = src[3];
		for (int i = 0; i < 3; i++)
			dst[i] = src[i] * a + dst[i] * (1 - a);
		dst[3] = a + dst[3] * (1 - a);
	} else {
		memcpy(dst, src, 4 * sizeof(float));
	}
}

int tb_ref_cover_level(int subpixel_bits)
{
	int b = subpixel_bits > TB_REF_SUBPIXEL_MAX ? TB_REF_SUBPIXEL_MAX
		: subpixel_bits < TB_REF_SUBPIXEL_MIN ? TB_REF_SUBPIXEL_MIN : subpixel_bits;
	return TB_REF_SUBPIXEL_MAX - b;
}

double tb_ref_cover_radius(int level)
{
	return 1.4142135623730951 * snap_step(level);
}

/* Marks, for every coverage level, which of 9 points (the centre and 8
 * around it, at radius r / cos(22.5 deg) so that any edge within r of the
 * centre separates one of them from it) the triangle covers; ORed over the
 * draw's triangles in t->cover_tmp. inv_len: 1 / |edge| per edge. */
static void tri_masks(const screen_vertex *const vv[3], const double inv_len[3], int fragile, int from, double px,
		      double py, uint16_t mask[TB_REF_COVER_LEVELS]);

static void cover_points(tb_ref_target *t, size_t idx, const screen_vertex *const vv[3], const double inv_len[3],
			 int fragile, int from, double px, double py)
{
	uint16_t m[TB_REF_COVER_LEVELS];
	tri_masks(vv, inv_len, fragile, from, px, py, m);
	for (int k = 0; k < TB_REF_COVER_LEVELS; k++)
		t->cover_tmp[idx * TB_REF_COVER_LEVELS + (size_t)k] |= m[k];
}

/* The triangle's 9-point masks of the disc around (px, py), one per
 * coverage level (0x1FF: all inside). From level `fragile` on, the
 * triangle may vanish or turn its back when its vertices snap
 * (fragile_level): what it covers there is partial at best. Below level
 * `from` it covers nothing (a culled triangle that snapping may turn to
 * face the eye exists only from its fragile level on). */
static void tri_masks(const screen_vertex *const vv[3], const double inv_len[3], int fragile, int from, double px,
		      double py, uint16_t mask[TB_REF_COVER_LEVELS])
{
	static const double dir[8][2] = { { 1, 0 }, { 0.70710678, 0.70710678 }, { 0, 1 }, { -0.70710678, 0.70710678 },
					  { -1, 0 }, { -0.70710678, -0.70710678 }, { 0, -1 }, { 0.70710678, -0.70710678 } };
	double d[3];
	for (int i = 0; i < 3; i++)
		d[i] = edge(vv[(i + 1) % 3], vv[(i + 2) % 3], px, py) * inv_len[i]; /* signed distance, inside > 0 */
	for (int k = 0; k < TB_REF_COVER_LEVELS; k++) {
		double r = tb_ref_cover_radius(k) / 0.92387953;
		uint16_t m = 0;
		if (d[0] > r && d[1] > r && d[2] > r) {
			m = 0x1FF;
		} else if (d[0] > -r && d[1] > -r && d[2] > -r) {
			for (int p = 0; p < 9; p++) {
				double qx = px + (p ? dir[p - 1][0] * r : 0), qy = py + (p ? dir[p - 1][1] * r : 0);
				bool in = true;
				for (int i = 0; i < 3 && in; i++)
					in = edge(vv[(i + 1) % 3], vv[(i + 2) % 3], qx, qy) >= 0;
				m |= (uint16_t)(in << p);
			}
		}
		mask[k] = k < from ? 0 : k >= fragile && m == 0x1FF ? 0x1FE : m;
	}
}

/* Snapping moves each vertex by up to e along x and y, and twice the
 * area by up to e times the sum of the edges' |dx| + |dy| (first order):
 * a triangle no larger than that may collapse, or flip and be culled, on
 * a device of that precision. The finest level at which it may;
 * TB_REF_COVER_LEVELS when at none. */
static int fragile_level(const screen_vertex *const vv[3], double area2)
{
	double l1 = 0;
	for (int i = 0; i < 3; i++)
		l1 += fabs(vv[(i + 1) % 3]->x - vv[i]->x) + fabs(vv[(i + 1) % 3]->y - vv[i]->y);
	for (int k = 0; k < TB_REF_COVER_LEVELS; k++)
		if (fabs(area2) <= snap_step(k) * l1)
			return k;
	return TB_REF_COVER_LEVELS;
}

static void raster_triangle(band *b, const screen_vertex *v0, const screen_vertex *v1, const screen_vertex *v2)
{
	tb_ref_target *t = b->t;
	int draw_index = b->di;
	const tb_ref_draw_desc *d = &t->draw[draw_index];
	double area = edge(v0, v1, v2->x, v2->y);
	if (fabs(area) < 1e-12)
		return;
	/* window y is NDC y: a positive area is counter-clockwise, front */
	bool culled = (d->cull == TB_CULL_BACK && area < 0) || (d->cull == TB_CULL_FRONT && area > 0);
	if (area < 0) { /* make it counter-clockwise */
		const screen_vertex *tmp = v1;
		v1 = v2;
		v2 = tmp;
		area = -area;
	}
	const screen_vertex *vv[3] = { v0, v1, v2 };
	int fragile = fragile_level(vv, area);
	/* A culled triangle that snapping may flip to face the eye: its
	 * fragments are alternatives from its fragile level on, never drawn. */
	if (culled && fragile == TB_REF_COVER_LEVELS)
		return;
	int from = culled ? fragile : 0;
	double bary_dx = 0, bary_dy = 0;
	for (int i = 0; i < 3; i++) {
		bary_dx += fabs(vv[(i + 2) % 3]->y - vv[(i + 1) % 3]->y) / area;
		bary_dy += fabs(vv[(i + 2) % 3]->x - vv[(i + 1) % 3]->x) / area;
	}
	bool owns[3] = { owns_edge(v1, v2), owns_edge(v2, v0), owns_edge(v0, v1) };
	double minx = fmin(v0->x, fmin(v1->x, v2->x)), maxx = fmax(v0->x, fmax(v1->x, v2->x));
	double miny = fmin(v0->y, fmin(v1->y, v2->y)), maxy = fmax(v0->y, fmax(v1->y, v2->y));
	int x0 = (int)fmax(0, floor(minx)) & ~1, x1 = (int)fmin(t->width - 1, ceil(maxx));
	int y0 = (int)fmax(0, floor(miny)) & ~1, y1 = (int)fmin(t->height - 1, ceil(maxy));
	if (y0 < b->y_lo) /* the band's rows alone (y_lo even: quads stay whole) */
		y0 = b->y_lo;
	if (y1 > b->y_hi - 1)
		y1 = b->y_hi - 1;
	double inv_len[3];
	for (int i = 0; i < 3; i++) {
		const screen_vertex *a = vv[(i + 1) % 3], *b = vv[(i + 2) % 3];
		inv_len[i] = 1.0 / hypot(b->x - a->x, b->y - a->y);
	}
	for (int y = y0; y <= y1; y++)
		for (int x = x0; x <= x1; x++)
			cover_points(t, (size_t)y * (size_t)t->width + (size_t)x, vv, inv_len, fragile, from, x + 0.5, y + 0.5);
	for (int qy = y0; qy <= y1; qy += 2)
		for (int qx = x0; qx <= x1; qx += 2) {
			bool cov[4], any = false;
			float var[4][TB_REF_MAX_VARYINGS] = { { 0 } }, z[4]; /* unused varyings 0: records are whole */
			tb_ref_pixel rec[4];
			memset(rec, 0, sizeof rec);
			for (int k = 0; k < 4; k++) {
				double px = qx + (k & 1) + 0.5, py = qy + (k >> 1) + 0.5;
				double e[3] = { edge(v1, v2, px, py), edge(v2, v0, px, py), edge(v0, v1, px, py) };
				cov[k] = true;
				for (int i = 0; i < 3; i++)
					if (e[i] < 0 || (e[i] == 0 && !owns[i]))
						cov[k] = false;
				any |= cov[k];
				double l[3] = { e[0] / area, e[1] / area, e[2] / area };
				double pw = l[0] * vv[0]->iw + l[1] * vv[1]->iw + l[2] * vv[2]->iw;
				if (pw == 0)
					pw = 1e-30;
				for (int i = 0; i < d->varyings; i++) {
					var[k][i] = (float)((l[0] * vv[0]->var[i] + l[1] * vv[1]->var[i] +
							     l[2] * vv[2]->var[i]) / pw);
					double range = 0;
					for (int j = 0; j < 3; j++)
						range = fmax(range, fabs(vv[j]->var[i] / vv[j]->iw - var[k][i]));
					rec[k].var_range[i] = (float)range;
				}
				rec[k].w_ratio = (float)(fmax(vv[0]->iw, fmax(vv[1]->iw, vv[2]->iw)) / pw);
				rec[k].bary_dx = (float)bary_dx;
				rec[k].extrap = (float)(fabs(l[0]) + fabs(l[1]) + fabs(l[2]));
				rec[k].bary_dy = (float)bary_dy;
				z[k] = (float)(l[0] * vv[0]->z + l[1] * vv[1]->z + l[2] * vv[2]->z);
			}
			/* this triangle's coverage of each pixel's tolerance discs: a
			 * quad it covers no centre of still gives alternatives where
			 * its edge passes within a tolerance of one */
			uint16_t masks[4][TB_REF_COVER_LEVELS];
			bool near_edge = false;
			for (int k = 0; k < 4; k++) {
				tri_masks(vv, inv_len, fragile, from, qx + (k & 1) + 0.5, qy + (k >> 1) + 0.5, masks[k]);
				near_edge |= masks[k][TB_REF_COVER_LEVELS - 1] != 0;
			}
			if (!any && !near_edge)
				continue;
			/* Capture every quad pixel's coordinates (helpers included), one
			 * lookup at a time: pass r records lookup r of all four, whose
			 * quad differences are then its derivatives, while lookups
			 * before r sample for real (a dependent coordinate sees them). */
			tb_ref_lookup recl[4][TB_REF_MAX_LOOKUPS];
			int most = 0;
			/* pass r fixes lookup r's coordinate (later ones are provisional
			 * until their own pass); a shader without lookups takes one */
			for (int r = 0; r == 0 || (r < most && r < TB_REF_MAX_LOOKUPS); r++) {
				for (int k = 0; k < 4; k++) /* a pixel that skips lookup r reads as zeros */
					memset(&recl[k][r], 0, sizeof recl[k][r]);
				for (int k = 0; k < 4; k++) {
					tb_ref_frag f = { .x = qx + (k & 1), .y = qy + (k >> 1), .mode = MODE_CAPTURE,
							  .resolved = r, .lookups = recl[k], .draw = d };
					memcpy(f.var, var[k], sizeof f.var);
					float ignored[4];
					d->fs(d->uniforms, &f, ignored);
					if (f.overflow && !b->error[0])
						snprintf(b->error, sizeof b->error,
							 "draw %d: a fragment made more than %d texture lookups (the reference's "
							 "limit, TB_REF_MAX_LOOKUPS)", draw_index, TB_REF_MAX_LOOKUPS);
					rec[k].lookups = (uint8_t)(f.next < TB_REF_MAX_LOOKUPS ? f.next : TB_REF_MAX_LOOKUPS);
					most = rec[k].lookups > most ? rec[k].lookups : most;
				}
				/* Derivatives of lookup r within the quad (fine: the pixel's
				 * own row / column). */
				for (int k = 0; k < 4 && r < TB_REF_MAX_LOOKUPS; k++) {
					int row = k & 2, col = k & 1;
					for (int c = 0; c < 3; c++) {
						recl[k][r].ddx[c] = recl[row | 1][r].coord[c] - recl[row][r].coord[c];
						recl[k][r].ddy[c] = recl[2 | col][r].coord[c] - recl[col][r].coord[c];
					}
				}
			}
			for (int k = 0; k < 4; k++) {
				int x = qx + (k & 1), y = qy + (k >> 1);
				if (x >= t->width || y >= t->height)
					continue;
				size_t idx = (size_t)y * (size_t)t->width + (size_t)x;
				tb_ref_pixel *px = &t->pixels[idx];
				rec[k].recorded = 1;
				rec[k].draw = (uint8_t)draw_index;
				memcpy(rec[k].var, var[k], sizeof rec[k].var);
				/* partial: its edge passes within the widest tolerance;
				 * level: the finest at which it does */
				const uint16_t *m = masks[k];
				int level = 0;
				while (level < TB_REF_COVER_LEVELS - 1 && (m[level] == 0 || m[level] == 0x1FF))
					level++;
				bool partial = m[TB_REF_COVER_LEVELS - 1] != 0 && m[TB_REF_COVER_LEVELS - 1] != 0x1FF;
				float zw = d->depth_test ? z[k] * 0.5f + 0.5f : -INFINITY;
				/* window depth slope within the quad */
				float zs = 0.5f * (fabsf(z[k ^ 1] - z[k]) + fabsf(z[k ^ 2] - z[k]));
				int tie = d->depth_test && px->covered ? depth_level(zw - t->depth[idx], zs + t->zslope[idx], zw)
								       : -1;
				bool ok = true;
				if (culled) {
					if (partial && !alt_add(b, idx, &rec[k], recl[k], zw, level))
						snprintf(b->error, sizeof b->error, "out of memory for the pixels' alternatives");
					continue;
				}
				if (!cov[k] || (d->depth_test && !(z[k] < t->depth[idx] * 2 - 1))) {
					/* could it win where its edge passes? in front, or
					 * behind a winner that may not cover; or covering, by
					 * a depth test that snapping may reverse */
					if (partial && (!px->covered || zw < t->depth[idx] || !t->certain[idx]))
						ok = alt_add(b, idx, &rec[k], recl[k], zw, level);
					else if (cov[k] && tie >= 0)
						ok = alt_add(b, idx, &rec[k], recl[k], zw, tie);
					/* behind a winner that may not be drawn (a fragile
					 * triangle's): at the widest tolerance */
					else if (cov[k] && !t->certain[idx])
						ok = alt_add(b, idx, &rec[k], recl[k], zw, TB_REF_COVER_LEVELS - 1);
					/* keep helpers for the verifier's edge pixels */
					if (!px->recorded && pool_add(b, &rec[k], recl[k]))
						*px = rec[k];
					if (!ok)
						snprintf(b->error, sizeof b->error, "out of memory for the pixels' alternatives");
					continue;
				}
				/* the winner so far shows where this one's edge misses */
				if (px->covered && partial)
					ok = alt_add(b, idx, px, band_lookups(b, px),
						     d->depth_test ? t->depth[idx] : -INFINITY, level);
				else if (tie >= 0)
					ok = alt_add(b, idx, px, band_lookups(b, px), t->depth[idx], tie);
				if (!partial)
					alt_drop_behind(b, idx, zw,
							(float)snap_step(TB_REF_COVER_LEVELS - 1) *
								(zs + zs) + 4 * FLT_EPSILON * fabsf(zw));
				t->certain[idx] = !partial;
				if (!ok)
					snprintf(b->error, sizeof b->error, "out of memory for the pixels' alternatives");
				tb_ref_frag f = { .x = x, .y = y, .mode = MODE_SHADE, .lookups = recl[k], .draw = d };
				memcpy(f.var, var[k], sizeof f.var);
				float c[4];
				d->fs(d->uniforms, &f, c);
				blend_write(d, &t->color[idx * 4], c);
				if (d->depth_test) {
					t->depth[idx] = z[k] * 0.5f + 0.5f;
					t->zslope[idx] = zs;
				}
				rec[k].covered = 1;
				if (!pool_add(b, &rec[k], recl[k])) {
					snprintf(b->error, sizeof b->error, "out of memory for the pixels' lookups");
					continue;
				}
				*px = rec[k];
			}
		}
}

static int forced_bands; /* tb_ref_set_bands; 0: automatic */

void tb_ref_set_bands(int bands)
{
	forced_bands = bands;
}

/* One band's part of a draw (tb_parallel_bands): every triangle in order
 * on its rows, then its rows' coverage uncertainty. */
static void raster_band(void *ctx, int k, int n)
{
	(void)n;
	band *b = &((band *)ctx)[k];
	tb_ref_target *t = b->t;
	for (size_t i = 0; i < b->ntris; i++)
		raster_triangle(b, &b->tris[i][0], &b->tris[i][1], &b->tris[i][2]);
	/* The draw's coverage is uncertain where its triangles cover part of a
	 * pixel's tolerance disc. */
	for (size_t i = (size_t)b->y_lo * (size_t)t->width; i < (size_t)b->y_hi * (size_t)t->width; i++) {
		for (int k = 0; k < TB_REF_COVER_LEVELS; k++) {
			uint16_t *m = &t->cover_tmp[i * TB_REF_COVER_LEVELS + (size_t)k];
			if (*m != 0 && *m != 0x1FF)
				t->uncertain[i] |= (uint8_t)(1u << k);
			*m = 0;
		}
	}
}

/* The bands' lookups and alternatives appended to the target's, in band
 * order, and every virtual index of them (a pixel's lookup_at, an
 * alternative's, alt_head, next) renumbered to where they now lie; the
 * first band's error becomes the target's. */
static void merge(tb_ref_target *t, band *bands, int nb)
{
	if (bands[0].adopted) { /* band 0's lookups lie where they belong: virtual 0.. is real 0.. */
		t->pool = bands[0].pool;
		t->pool_cap = bands[0].cap;
	}
	size_t pool_len = t->pool_len, alt_len = t->alt_len;
	for (int k = 0; k < nb; k++) {
		pool_len += bands[k].len;
		alt_len += bands[k].alt_len;
		if (bands[k].error[0] && !t->error[0])
			memcpy(t->error, bands[k].error, sizeof t->error);
	}
	if (pool_len > t->pool_cap) {
		tb_ref_lookup *p = realloc(t->pool, pool_len * sizeof *p);
		if (p) {
			t->pool = p;
			t->pool_cap = pool_len;
		}
	}
	if (alt_len > t->alt_cap) {
		tb_ref_alt *a = realloc(t->alts, alt_len * sizeof *a);
		if (a) {
			t->alts = a;
			t->alt_cap = alt_len;
		}
	}
	bool room = pool_len <= t->pool_cap && alt_len <= t->alt_cap && pool_len < UINT32_MAX && alt_len < UINT32_MAX;
	if (!room && !t->error[0])
		snprintf(t->error, sizeof t->error, "out of memory for the pixels' lookups");
	for (int k = 0; k < nb; k++) {
		band *b = &bands[k];
		/* band k's virtual [virt, virt + len) now lies at [at, at + len) */
		uint32_t pool_at = (uint32_t)t->pool_len, alt_at = (uint32_t)t->alt_len;
		if (room) {
			if (!b->adopted && b->len) /* (an empty band's arrays may be NULL) */
				memcpy(t->pool + pool_at, b->pool, b->len * sizeof *b->pool);
			if (b->alt_len)
				memcpy(t->alts + alt_at, b->alts, b->alt_len * sizeof *b->alts);
			t->pool_len += b->len;
			t->alt_len += b->alt_len;
		}
		/* without room, what the band made is dropped: its pixels keep no lookups */
#define RENUMBER_LOOKUP(v) ((v) >= b->pool_virt ? (room ? (v) - b->pool_virt + pool_at : 0) : (v))
#define RENUMBER_ALT(n) ((n) && (n) - 1 >= b->alt_virt ? (room ? (n) - b->alt_virt + alt_at : 0) : (n))
		for (size_t i = (size_t)b->y_lo * (size_t)t->width; i < (size_t)b->y_hi * (size_t)t->width; i++) {
			tb_ref_pixel *px = &t->pixels[i];
			if (!room && px->lookup_at >= b->pool_virt)
				px->lookups = 0;
			px->lookup_at = RENUMBER_LOOKUP(px->lookup_at);
			t->alt_head[i] = RENUMBER_ALT(t->alt_head[i]);
		}
		for (size_t i = 0; room && i < b->alt_len; i++) {
			tb_ref_alt *a = &t->alts[alt_at + i];
			a->rec.lookup_at = RENUMBER_LOOKUP(a->rec.lookup_at);
			a->next = RENUMBER_ALT(a->next);
		}
#undef RENUMBER_LOOKUP
#undef RENUMBER_ALT
		if (!b->adopted)
			free(b->pool);
		free(b->alts);
	}
}

bool tb_ref_draw(tb_ref_target *t, const tb_ref_draw_desc *desc)
{
	if (t->draws >= TB_REF_MAX_DRAWS) {
		snprintf(t->error, sizeof t->error, "more than %d draws in one reference target", TB_REF_MAX_DRAWS);
		return false;
	}
	if (!desc->vs || !desc->fs || !desc->vertices || desc->count % 3 != 0 ||
	    desc->varyings > TB_REF_MAX_VARYINGS) {
		snprintf(t->error, sizeof t->error,
			 "draw %d: invalid description (shaders and vertices required, count %d a multiple of 3, "
			 "varyings %d at most %d)", t->draws, desc->count, desc->varyings, TB_REF_MAX_VARYINGS);
		return false;
	}
	int di = t->draws++;
	tb_ref_draw_desc *d = &t->draw[di];
	*d = *desc;
	for (int i = 0; i < TB_MAX_TEXTURES; i++)
		d->samplers[i] = tb_sampler_desc_defaults(&desc->samplers[i]);
	/* the triangles on screen, in order, once for every band */
	size_t ntris = 0, cap = (size_t)d->count / 3 + 8;
	screen_vertex (*tris)[3] = malloc(cap * sizeof *tris);
	for (int tri = 0; tris && tri < d->count; tri += 3) {
		tb_ref_vertex_out in[3], a[8], c[8];
		for (int k = 0; k < 3; k++) {
			uint32_t vi = d->indices ? d->indices[tri + k] : (uint32_t)(tri + k);
			memset(&in[k], 0, sizeof in[k]);
			d->vs(d->uniforms, d->vertices + (size_t)vi * (size_t)d->floats_per_vertex, &in[k]);
		}
		int n = clip_plane(in, 3, a, 1, 1, d->varyings);   /* near: z + w >= 0 */
		n = clip_plane(a, n, c, -1, 1, d->varyings);       /* far: w - z >= 0 */
		if (n < 3)
			continue;
		screen_vertex sv[8];
		for (int k = 0; k < n; k++)
			sv[k] = to_screen(t, &c[k], d->varyings);
		for (int k = 1; k + 1 < n && tris; k++) {
			if (ntris == cap) {
				screen_vertex (*more)[3] = realloc(tris, 2 * cap * sizeof *tris);
				if (!more) {
					free(tris);
					tris = NULL;
					break;
				}
				tris = more;
				cap *= 2;
			}
			tris[ntris][0] = sv[0];
			tris[ntris][1] = sv[k];
			tris[ntris][2] = sv[k + 1];
			ntris++;
		}
	}
	if (!tris) {
		snprintf(t->error, sizeof t->error, "draw %d: out of memory for its triangles", di);
		return false;
	}
	/* bands of whole quads; at least 64 rows each (fewer threads do the
	 * small targets, where starting one costs more than it saves) */
	int most = (t->height + 63) / 64;
	int nb = most < TB_PARALLEL_MAX_BANDS ? most : TB_PARALLEL_MAX_BANDS;
	int cores = tb_parallel_cores();
	if (nb > cores)
		nb = cores;
	if (forced_bands > 0)
		nb = forced_bands < TB_PARALLEL_MAX_BANDS ? forced_bands : TB_PARALLEL_MAX_BANDS;
	if (nb < 1)
		nb = 1;
	band bands[TB_PARALLEL_MAX_BANDS];
	uint32_t pool_span = (uint32_t)((UINT32_MAX - t->pool_len) / (uint32_t)nb);
	uint32_t alt_span = (uint32_t)((UINT32_MAX - 1 - t->alt_len) / (uint32_t)nb);
	int rows = ((t->height + nb - 1) / nb + 1) & ~1;
	for (int k = 0; k < nb; k++) {
		int lo = k * rows, hi = (k + 1) * rows;
		bands[k] = (band){ .t = t, .di = di, .y_lo = lo < t->height ? lo : t->height,
				   .y_hi = hi < t->height ? hi : t->height, .tris = (const screen_vertex(*)[3])tris,
				   .ntris = ntris, .pool_virt = (uint32_t)t->pool_len + (uint32_t)k * pool_span,
				   .pool_span = pool_span, .alt_virt = (uint32_t)t->alt_len + (uint32_t)k * alt_span,
				   .alt_span = alt_span };
		/* room for a lookup per pixel of its rows and some overdraw, as the
		 * target's own pool starts: few reallocations, none of them copying much */
		size_t px = (size_t)(bands[k].y_hi - bands[k].y_lo) * (size_t)t->width;
		bands[k].cap = px + px / 4 + TB_REF_MAX_LOOKUPS;
		if (k == 0 && t->pool_len == 0) { /* the target's empty pool is band 0's: no copy at the end */
			bands[0].pool = t->pool;
			bands[0].cap = t->pool_cap;
			bands[0].adopted = true;
			t->pool = NULL;
			t->pool_cap = 0;
		} else if (!(bands[k].pool = malloc(bands[k].cap * sizeof *bands[k].pool))) {
			bands[k].cap = 0;
		}
	}
	for (int k = tb_parallel_bands(nb, raster_band, bands); k < nb; k++) /* bands no thread took */
		raster_band(bands, k, nb);
	merge(t, bands, nb);
	free(tris);
	return !t->error[0];
}

/* ideal.c - the ideal image: each lookup integrated over its pixel's
 * footprint on level 0 (bench/ref/ideal.h). */
#include "bench/ref/parallel.h"
#include "bench/ref/ideal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char tb_ref_ideal_method[] =
	"level 0 integrated over each pixel's footprint: 2x the footprint's texel extent cells per axis "
	"(2..16), each a jittered bilinear sample, or its exact box mean (summed-area table) where a cell "
	"spans more than a texel; through the same shader; coverage at pixel centres";

/* A small deterministic hash (the same jitter for every backend and run). */
static uint32_t mix(uint32_t h)
{
	h ^= h >> 16;
	h *= 0x7feb352dU;
	h ^= h >> 15;
	h *= 0x846ca68bU;
	h ^= h >> 16;
	return h;
}

static float unit(uint32_t h)
{
	return (float)(mix(h) >> 8) * (1.0f / 16777216.0f);
}

static int axis_samples(float du, float dv)
{
	float len = sqrtf(du * du + dv * dv);
	float n = ceilf(2 * len);
	if (!(n >= TB_IDEAL_MIN_AXIS)) /* NaN too */
		return TB_IDEAL_MIN_AXIS;
	return n > TB_IDEAL_MAX_AXIS ? TB_IDEAL_MAX_AXIS : (int)n;
}

/* --- box integrals over level 0 ---------------------------------------------
 * A summed-area table of level 0 (texel i covering [i, i + 1)) gives the
 * exact integral of the texture over any texel-space rectangle: the
 * integral from the origin, C(u, v), is the bilinear interpolation of the
 * table. Wrap modes split a rectangle into pieces inside [0, n) per axis,
 * with whole periods counted once and multiplied. */

struct tb_ideal_sat {
	const tb_ref_image *img;
	double *s; /* (w + 1) x (h + 1) x 4 */
};

static bool sat_build(tb_ideal_sat *t, const tb_ref_image *img)
{
	int w = img->width, h = img->height;
	t->img = img;
	t->s = calloc((size_t)(w + 1) * (size_t)(h + 1) * 4, sizeof *t->s);
	if (!t->s)
		return false;
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			double *o = &t->s[(((size_t)j + 1) * (size_t)(w + 1) + (size_t)i + 1) * 4];
			const double *l = o - 4, *u = o - (size_t)(w + 1) * 4, *ul = u - 4;
			const uint8_t *px = &img->rgba[((size_t)j * (size_t)w + (size_t)i) * 4];
			for (int c = 0; c < 4; c++)
				o[c] = px[c] / 255.0 + l[c] + u[c] - ul[c];
		}
	return true;
}

/* C(u, v) for u in [0, w], v in [0, h], added times k into acc. */
static void sat_at(const tb_ideal_sat *t, double u, double v, double k, double acc[4])
{
	int w = t->img->width, h = t->img->height;
	int i = (int)floor(u), j = (int)floor(v);
	i = i < 0 ? 0 : i > w - 1 ? w - 1 : i;
	j = j < 0 ? 0 : j > h - 1 ? h - 1 : j;
	double fu = u - i, fv = v - j;
	const double *a = &t->s[((size_t)j * (size_t)(w + 1) + (size_t)i) * 4];
	const double *b = a + (size_t)(w + 1) * 4;
	for (int c = 0; c < 4; c++)
		acc[c] += k * ((a[c] * (1 - fu) + a[c + 4] * fu) * (1 - fv) + (b[c] * (1 - fu) + b[c + 4] * fu) * fv);
}

typedef struct piece {
	double lo, hi; /* inside [0, n] */
	double mult;   /* times the integral over [lo, hi) */
} piece;

#define MAX_PIECES 8

/* [a, b) on an axis of n texels under a wrap mode, as pieces; *outside is
 * the length that reads the border colour. */
static int axis_pieces(tb_wrap mode, double a, double b, int n, piece *p, double *outside)
{
	int k = 0;
	double nn = n;
	*outside = 0;
	if (mode == TB_WRAP_CLAMP_TO_EDGE || mode == TB_WRAP_CLAMP_TO_BORDER) {
		double lo = fmax(a, 0), hi = fmin(b, nn);
		if (hi > lo)
			p[k++] = (piece){ lo, hi, 1 };
		double below = fmin(b, 0) - a, above = b - fmax(a, nn);
		below = below > 0 ? below : 0;
		above = above > 0 ? above : 0;
		if (mode == TB_WRAP_CLAMP_TO_BORDER) {
			*outside = below + above;
		} else { /* the edge texels stretched */
			if (below > 0)
				p[k++] = (piece){ 0, 1, below };
			if (above > 0)
				p[k++] = (piece){ nn - 1, nn, above };
		}
		return k;
	}
	bool mirror = mode == TB_WRAP_MIRRORED_REPEAT;
	/* segments of length n between multiples of n: m even direct, m odd
	 * reflected when mirroring; whole segments all cover [0, n) once */
	double m0 = floor(a / nn), m1 = floor(b / nn);
	if (m0 == m1) {
		double lo = a - m0 * nn, hi = b - m0 * nn;
		bool refl = mirror && fmod(fabs(m0), 2) == 1;
		p[k++] = refl ? (piece){ nn - hi, nn - lo, 1 } : (piece){ lo, hi, 1 };
		return k;
	}
	double lo = a - m0 * nn;
	bool refl = mirror && fmod(fabs(m0), 2) == 1;
	if (nn - lo > 0)
		p[k++] = refl ? (piece){ 0, nn - lo, 1 } : (piece){ lo, nn, 1 };
	if (m1 - m0 - 1 > 0)
		p[k++] = (piece){ 0, nn, m1 - m0 - 1 };
	double hi = b - m1 * nn;
	refl = mirror && fmod(fabs(m1), 2) == 1;
	if (hi > 0)
		p[k++] = refl ? (piece){ nn - hi, nn, 1 } : (piece){ 0, hi, 1 };
	return k;
}

/* The mean of the texture over [u0, u1) x [v0, v1) (texel space). */
static void box_mean(const tb_ideal_sat *t, const tb_sampler_desc *s, double u0, double u1, double v0, double v1,
		     float out[4])
{
	piece pu[MAX_PIECES], pv[MAX_PIECES];
	double ou, ov, acc[4] = { 0 };
	int nu = axis_pieces(s->wrap_s, u0, u1, t->img->width, pu, &ou);
	int nv = axis_pieces(s->wrap_t, v0, v1, t->img->height, pv, &ov);
	double in_u = 0, in_v = 0;
	for (int a = 0; a < nu; a++)
		in_u += pu[a].mult * (pu[a].hi - pu[a].lo);
	for (int b = 0; b < nv; b++)
		in_v += pv[b].mult * (pv[b].hi - pv[b].lo);
	for (int a = 0; a < nu; a++)
		for (int b = 0; b < nv; b++) {
			double k = pu[a].mult * pv[b].mult;
			sat_at(t, pu[a].hi, pv[b].hi, k, acc);
			sat_at(t, pu[a].lo, pv[b].hi, -k, acc);
			sat_at(t, pu[a].hi, pv[b].lo, -k, acc);
			sat_at(t, pu[a].lo, pv[b].lo, k, acc);
		}
	double area = (u1 - u0) * (v1 - v0), border = area - in_u * in_v;
	for (int c = 0; c < 4; c++)
		out[c] = (float)((acc[c] + (border > 0 ? border * s->border_color[c] : 0)) / area);
}

bool tb_ref_ideal_box_mean(const tb_ref_image *img, const tb_sampler_desc *s, double u0, double u1, double v0,
			   double v1, float out[4])
{
	tb_ideal_sat t;
	if (!sat_build(&t, img))
		return false;
	box_mean(&t, s, u0, u1, v0, v1, out);
	free(t.s);
	return true;
}

void tb_ref_ideal_lookup(const tb_ref_draw_desc *draw, const tb_ref_lookup *l, const tb_ideal_sat *sat,
			 uint32_t seed, float out[4])
{
	const tb_ref_texture *tex = l->unit >= 0 && l->unit < TB_MAX_TEXTURES ? draw->textures[l->unit] : NULL;
	memset(out, 0, 4 * sizeof out[0]);
	if (!tex || tex->levels < 1)
		return;
	/* the scene's wrap and border; level 0, bilinear, seamless cube edges */
	tb_sampler_desc s = draw->samplers[l->unit];
	s.mag_filter = s.min_filter = TB_FILTER_LINEAR;
	s.mip_filter = TB_MIP_NONE;
	s.lod_bias = 0;
	s.min_lod = 0;
	s.max_lod = 0.125f;
	s.max_anisotropy = 1;
	s.seamless_cube = true;
	const tb_ref_image *img = &tex->image[0][0];
	float d[4];
	tb_ref_lookup_texel_derivs(l, img->width, img->height, d);
	int nx = axis_samples(d[0], d[1]), ny = axis_samples(d[2], d[3]);
	/* a cell's texel-space bounding box: half extents */
	double hu = 0.5 * (fabs(d[0]) / nx + fabs(d[2]) / ny), hv = 0.5 * (fabs(d[1]) / nx + fabs(d[3]) / ny);
	bool boxes = sat && !l->cube && (hu > 0.5 || hv > 0.5);
	float sum[4] = { 0 };
	for (int j = 0; j < ny; j++)
		for (int i = 0; i < nx; i++) {
			uint32_t h = seed * 0x9e3779b9U + (uint32_t)(j * TB_IDEAL_MAX_AXIS + i) * 2;
			float ox = ((float)i + (boxes ? 0.5f : unit(h))) / (float)nx - 0.5f;
			float oy = ((float)j + (boxes ? 0.5f : unit(h + 1))) / (float)ny - 0.5f;
			float c[4];
			if (l->cube) {
				float r[3];
				for (int k = 0; k < 3; k++)
					r[k] = l->coord[k] + ox * l->ddx[k] + oy * l->ddy[k];
				tb_ref_sample_cube(tex, &s, r, 0, TB_REF_ROUND_GL, c);
			} else {
				double u = (l->coord[0] + ox * l->ddx[0] + oy * l->ddy[0]) * (double)img->width;
				double v = (l->coord[1] + ox * l->ddx[1] + oy * l->ddy[1]) * (double)img->height;
				if (boxes) /* a cell wider than a texel: its exact mean */
					box_mean(sat, &s, u - fmax(hu, 0.5), u + fmax(hu, 0.5), v - fmax(hv, 0.5),
						 v + fmax(hv, 0.5), c);
				else
					tb_ref_filter_level(img, &s, TB_FILTER_LINEAR, (float)u, (float)v, c);
			}
			for (int k = 0; k < 4; k++)
				sum[k] += c[k];
		}
	for (int k = 0; k < 4; k++)
		out[k] = sum[k] / (float)(nx * ny);
}

static uint8_t to8(float v)
{
	v = v < 0 ? 0 : v > 1 ? 1 : v;
	return (uint8_t)lrintf(v * 255.0f);
}

/* What the rows of the ideal read (tb_parallel_bands): pixels are
 * independent, the tables read only. */
typedef struct ideal_job {
	const tb_ref_target *t;
	uint8_t *out;
	const tb_ideal_sat *sats;
	int nsat;
} ideal_job;

static void ideal_rows(void *arg, int band, int bands)
{
	const ideal_job *jb = arg;
	const tb_ref_target *t = jb->t;
	uint8_t *out = jb->out;
	const tb_ideal_sat *sats = jb->sats;
	int nsat = jb->nsat;
	for (int y = band; y < t->height; y += bands)
		for (int x = 0; x < t->width; x++) {
			size_t idx = (size_t)y * (size_t)t->width + (size_t)x;
			const tb_ref_pixel *px = &t->pixels[idx];
			if (!px->covered || !px->recorded || px->lookups == 0)
				continue;
			const tb_ref_draw_desc *draw = &t->draw[px->draw];
			const tb_ref_lookup *l = tb_ref_pixel_lookups(t, px);
			float ideal[TB_REF_MAX_LOOKUPS][4], c[4];
			for (int k = 0; k < px->lookups; k++) {
				const tb_ref_texture *tex = l[k].unit >= 0 && l[k].unit < TB_MAX_TEXTURES
								    ? draw->textures[l[k].unit] : NULL;
				const tb_ideal_sat *sat = NULL;
				for (int m = 0; tex && m < nsat && !sat; m++)
					sat = sats[m].img == &tex->image[0][0] ? &sats[m] : NULL;
				tb_ref_ideal_lookup(draw, &l[k], sat, (uint32_t)idx * TB_REF_MAX_LOOKUPS + (uint32_t)k,
						    ideal[k]);
			}
			tb_ref_shade_record(t, px, x, y, (const float(*)[4])ideal, c);
			uint8_t *o = &out[idx * 4];
			for (int k = 0; k < 4; k++)
				o[k] = to8(c[k]);
		}
}

bool tb_ref_ideal(const tb_ref_target *t, uint8_t *out, char *err, size_t errlen)
{
	for (int i = 0; i < t->draws; i++)
		if (t->draw[i].blend == TB_BLEND_ALPHA) {
			/* what lay under a blended fragment is not recorded */
			snprintf(err, errlen, "the lookup ideal does not handle blended draws (draw %d blends)", i);
			return false;
		}
	/* one table per distinct 2D texture the draws sample */
	tb_ideal_sat sats[TB_REF_MAX_DRAWS * TB_MAX_TEXTURES];
	int nsat = 0;
	for (int i = 0; i < t->draws; i++)
		for (int u = 0; u < TB_MAX_TEXTURES; u++) {
			const tb_ref_texture *tex = t->draw[i].textures[u];
			if (!tex || tex->type != TB_TEXTURE_2D || tex->levels < 1 ||
			    (double)tex->image[0][0].width * tex->image[0][0].height > TB_IDEAL_SAT_MAX_TEXELS)
				continue;
			bool have = false;
			for (int k = 0; k < nsat && !have; k++)
				have = sats[k].img == &tex->image[0][0];
			if (!have && sat_build(&sats[nsat], &tex->image[0][0]))
				nsat++;
		}
	tb_ref_target_rgba8(t, out); /* uncovered pixels: what the reference has there */
	ideal_job jb = { t, out, sats, nsat };
	tb_parallel_bands(t->height, ideal_rows, &jb);
	for (int k = 0; k < nsat; k++)
		free(sats[k].s);
	return true;
}

/* ref_plain.c - the plain second implementation of the sampling rules
 * (ref_plain.h), written from ../shared/SPEC.md for tests only.
 *
 * Everything in double precision, everything recomputed on every call, one
 * texel read at a time. The section of SPEC.md each function follows is named
 * above it; where this file says a rule differently from SPEC.md (mirrored
 * repeat as alternating periods, the seamless edge as a fold of the face
 * plane), tests/test_sample_diff.c checks the two sayings agree.
 */
#include "ref_plain.h"

#include <math.h>

/* Table 8.19 as data: per face (+X,-X,+Y,-Y,+Z,-Z) the axis of ma, and the
 * axis and sign of the component that gives sc and tc. */
static const struct {
	int ma;
	int sc, sc_sign;
	int tc, tc_sign;
} table_8_19[6] = {
	{ 0, 2, -1, 1, -1 }, /* +rx: sc = -rz, tc = -ry */
	{ 0, 2, +1, 1, -1 }, /* -rx: sc = +rz, tc = -ry */
	{ 1, 0, +1, 2, +1 }, /* +ry: sc = +rx, tc = +rz */
	{ 1, 0, +1, 2, -1 }, /* -ry: sc = +rx, tc = -rz */
	{ 2, 0, +1, 1, -1 }, /* +rz: sc = +rx, tc = -ry */
	{ 2, 0, -1, 1, -1 }, /* -rz: sc = -rx, tc = -ry */
};

/* Where the texels of a lookup come from. */
typedef enum { FROM_2D, FROM_FACE_CLAMPED, FROM_FACE_SEAMLESS } texel_source;

typedef struct lookup_src {
	const tb_ref_texture *tex;
	const tb_sampler_desc *s;
	int face;
	texel_source from;
} lookup_src;

/* --- level sizes (8.14.3) ---------------------------------------------------- */

int tb_plain_level_size(int size0, int level)
{
	int n = size0;
	for (int k = 0; k < level; k++)
		n = n / 2;
	return n < 1 ? 1 : n;
}

bool tb_plain_check_texture(const tb_ref_texture *tex)
{
	int faces = tex->type == TB_TEXTURE_CUBE ? 6 : 1;
	int w = tex->image[0][0].width, h = tex->image[0][0].height;
	if (w < 1 || h < 1 || tex->levels < 1 || tex->levels > TB_MAX_LEVELS)
		return false;
	if (faces == 6 && w != h)
		return false;
	/* q = floor(log2(max(w, h))): at most that many levels above the base */
	int q = 0;
	for (int n = w > h ? w : h; n > 1; n = n / 2)
		q++;
	if (tex->levels > q + 1)
		return false;
	for (int f = 0; f < faces; f++)
		for (int k = 0; k < tex->levels; k++) {
			const tb_ref_image *img = &tex->image[f][k];
			if (!img->rgba || img->width != tb_plain_level_size(w, k) ||
			    img->height != tb_plain_level_size(h, k))
				return false;
		}
	return true;
}

/* --- wrapping (8.14.2) ----------------------------------------------------- */

int tb_plain_wrap(tb_wrap mode, long i, int n)
{
	switch (mode) {
	case TB_WRAP_REPEAT: /* i mod n, a true modulo: i - n floor(i / n) */
		return (int)(i - (long)n * (long)floor((double)i / (double)n));
	case TB_WRAP_CLAMP_TO_EDGE:
		return i < 0 ? 0 : i > n - 1 ? n - 1 : (int)i;
	case TB_WRAP_CLAMP_TO_BORDER: /* clamp(i, -1, n): -1 and n are the border */
		return i < 0 || i > n - 1 ? -1 : (int)i;
	case TB_WRAP_MIRRORED_REPEAT: {
		/* the image, then its mirror image: period 2n, the second half reversed */
		long m = i - 2L * n * (long)floor((double)i / (2.0 * n));
		return (int)(m < n ? m : 2L * n - 1 - m);
	}
	default:
		return -1;
	}
}

/* --- texels ------------------------------------------------------------------ */

static void read_texel(const tb_ref_image *img, int w, int i, int j, double out[4])
{
	const uint8_t *p = img->rgba + 4 * ((size_t)j * (size_t)w + (size_t)i);
	for (int k = 0; k < 4; k++)
		out[k] = p[k] / 255.0;
}

static int clamp_index(long i, int lo, int hi)
{
	return i < lo ? lo : i > hi ? hi : (int)i;
}

/* Seamless cube maps (8.13.1): texel (i,j) of `face` lies one texel past an
 * edge (one index is -1 or n). Its centre, on the plane of the face, is
 * folded over that edge onto the neighbouring face, the same distance from
 * the edge on the other side, and the texel there is read. */
static void folded_texel(const tb_ref_texture *tex, int face, int level, long i, long j, double out[4])
{
	int n = tb_plain_level_size(tex->image[0][0].width, level);
	double sc = (2.0 * (double)i + 1.0) / n - 1.0, tc = (2.0 * (double)j + 1.0) / n - 1.0;
	double p[3];
	p[table_8_19[face].ma] = face % 2 ? -1.0 : 1.0;
	p[table_8_19[face].sc] = table_8_19[face].sc_sign * sc;
	p[table_8_19[face].tc] = table_8_19[face].tc_sign * tc;
	int axis = fabs(sc) > 1.0 ? table_8_19[face].sc : table_8_19[face].tc;
	double over = fabs(p[axis]) - 1.0, sign = p[axis] > 0 ? 1.0 : -1.0;
	p[axis] = sign;
	p[table_8_19[face].ma] *= 1.0 - over;
	int g = 2 * axis + (sign < 0 ? 1 : 0);
	double s = (table_8_19[g].sc_sign * p[table_8_19[g].sc] + 1.0) / 2.0;
	double t = (table_8_19[g].tc_sign * p[table_8_19[g].tc] + 1.0) / 2.0;
	read_texel(&tex->image[g][level], n, clamp_index((long)floor(s * n), 0, n - 1),
		   clamp_index((long)floor(t * n), 0, n - 1), out);
}

/* Texel (i,j) of a level as the lookup sees it: wrapped (2D), clamped to
 * the face, or across the edge (seamless; at a corner the average of the
 * three texels that share it). */
static void texel(const lookup_src *src, int level, long i, long j, double out[4])
{
	const tb_ref_image *img = &src->tex->image[src->face][level];
	int w = tb_plain_level_size(src->tex->image[0][0].width, level);
	int h = tb_plain_level_size(src->tex->image[0][0].height, level);
	if (src->from == FROM_2D) {
		int wi = tb_plain_wrap(src->s->wrap_s, i, w), wj = tb_plain_wrap(src->s->wrap_t, j, h);
		if (wi < 0 || wj < 0) {
			for (int k = 0; k < 4; k++)
				out[k] = src->s->border_color[k];
			return;
		}
		read_texel(img, w, wi, wj, out);
		return;
	}
	if (src->from == FROM_FACE_CLAMPED) {
		read_texel(img, w, clamp_index(i, 0, w - 1), clamp_index(j, 0, h - 1), out);
		return;
	}
	bool i_in = i >= 0 && i <= w - 1, j_in = j >= 0 && j <= h - 1;
	if (i_in && j_in) {
		read_texel(img, w, (int)i, (int)j, out);
	} else if (i_in || j_in) {
		folded_texel(src->tex, src->face, level, i, j, out);
	} else {
		double a[4], b[4], c[4];
		int ci = clamp_index(i, 0, w - 1), cj = clamp_index(j, 0, h - 1);
		read_texel(img, w, ci, cj, a);
		folded_texel(src->tex, src->face, level, i, cj, b);
		folded_texel(src->tex, src->face, level, ci, j, c);
		for (int k = 0; k < 4; k++)
			out[k] = (a[k] + b[k] + c[k]) / 3.0;
	}
}

/* --- filtering in one level (8.14.2) -------------------------------------- */

static void note_texel_margin(tb_plain_result *r, double u, int size)
{
	double scale = fmax(1.0, fmax(fabs(u), (double)size));
	double m = fabs(u - floor(u + 0.5)) / scale;
	if (m > 0 && m < r->texel_margin)
		r->texel_margin = m;
}

/* u = s * width, v = t * height of the level; NEAREST takes texel
 * (floor(u), floor(v)); LINEAR the four around (u - 1/2, v - 1/2), weighted
 * by alpha = frac(u - 1/2) and beta = frac(v - 1/2). */
static void filter_level(const lookup_src *src, int level, tb_filter filter, double s, double t, tb_plain_result *r,
			 double out[4])
{
	int w = tb_plain_level_size(src->tex->image[0][0].width, level);
	int h = tb_plain_level_size(src->tex->image[0][0].height, level);
	double u = s * w, v = t * h;
	if (filter == TB_FILTER_NEAREST) {
		note_texel_margin(r, u, w);
		note_texel_margin(r, v, h);
		long i = (long)floor(u), j = (long)floor(v);
		if (src->from == FROM_FACE_SEAMLESS) { /* NEAREST behaves as CLAMP_TO_EDGE */
			i = clamp_index(i, 0, w - 1);
			j = clamp_index(j, 0, h - 1);
		}
		texel(src, level, i, j, out);
		return;
	}
	double x = u - 0.5, y = v - 0.5;
	long i0 = (long)floor(x), j0 = (long)floor(y);
	double alpha = x - (double)i0, beta = y - (double)j0;
	if (src->from == FROM_FACE_SEAMLESS) { /* at most one texel past each edge */
		i0 = clamp_index(i0, -1, w - 1);
		j0 = clamp_index(j0, -1, h - 1);
	}
	double t00[4], t10[4], t01[4], t11[4];
	texel(src, level, i0, j0, t00);
	texel(src, level, i0 + 1, j0, t10);
	texel(src, level, i0, j0 + 1, t01);
	texel(src, level, i0 + 1, j0 + 1, t11);
	for (int k = 0; k < 4; k++)
		out[k] = (1 - alpha) * (1 - beta) * t00[k] + alpha * (1 - beta) * t10[k] +
			 (1 - alpha) * beta * t01[k] + alpha * beta * t11[k];
}

/* --- level of detail (8.14.1) and level selection (8.14.3) ------------------ */

void tb_plain_rho_bounds(double ux, double vx, double uy, double vy, bool vulkan, double *lo, double *hi)
{
	*lo = fmax(fmax(fabs(ux), fabs(vx)), fmax(fabs(uy), fabs(vy)));
	*hi = fmax(fabs(ux) + fabs(vx), fabs(uy) + fabs(vy));
	if (vulkan)
		*hi *= sqrt(2.0);
}

double tb_plain_lambda_prime(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in)
{
	double w = tex->image[0][0].width, h = tex->image[0][0].height;
	double ux = in->dsdx * w, vx = in->dtdx * h, uy = in->dsdy * w, vy = in->dtdy * h;
	double rho = fmax(sqrt(ux * ux + vx * vx), sqrt(uy * uy + vy * vy));
	double bias = (double)s->lod_bias + in->bias_shader;
	if (bias > in->max_lod_bias)
		bias = in->max_lod_bias;
	if (bias < -in->max_lod_bias)
		bias = -in->max_lod_bias;
	return log2(rho) + bias; /* rho = 0: -infinity */
}

double tb_plain_lambda(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in)
{
	double lambda = tb_plain_lambda_prime(tex, s, in);
	if (lambda < s->min_lod)
		lambda = s->min_lod;
	if (lambda > s->max_lod)
		lambda = s->max_lod;
	return lambda;
}

int tb_plain_nearest_level(double lambda, int q, tb_ref_rounding rounding)
{
	int d;
	if (rounding == TB_REF_ROUND_FLOOR)
		d = (int)floor(lambda + 0.5);
	else if (lambda <= 0.5)
		d = 0;
	else if (lambda <= q + 0.5)
		d = (int)ceil(lambda + 0.5) - 1;
	else
		d = q;
	return d < 0 ? 0 : d > q ? q : d;
}

/* Magnification (level 0, mag filter) when lambda <= 0, else the min filter
 * in the level(s) its mip mode selects. */
static void sample_at(const lookup_src *src, double s, double t, double lambda, tb_ref_rounding rounding,
		      tb_plain_result *r)
{
	const tb_sampler_desc *smp = src->s;
	int q = src->tex->levels - 1;
	double a[4], b[4];
	r->lambda = r->lambda_prime = lambda;
	r->lod_margin = fabs(lambda);
	r->texel_margin = 1.0;
	r->weight_b = 0.0;
	r->level_a = r->level_b = 0;
	if (lambda <= 0) {
		filter_level(src, 0, smp->mag_filter, s, t, r, a);
	} else if (smp->mip_filter == TB_MIP_NEAREST) {
		for (int k = 0; k < q; k++)
			r->lod_margin = fmin(r->lod_margin, fabs(lambda - (k + 0.5)));
		r->level_a = r->level_b = tb_plain_nearest_level(lambda, q, rounding);
		filter_level(src, r->level_a, smp->min_filter, s, t, r, a);
	} else if (smp->mip_filter == TB_MIP_LINEAR) {
		int d1 = (int)floor(lambda), d2 = d1 + 1;
		r->level_a = d1 > q ? q : d1;
		r->level_b = d2 > q ? q : d2;
		r->weight_b = lambda - floor(lambda);
		filter_level(src, r->level_a, smp->min_filter, s, t, r, a);
		filter_level(src, r->level_b, smp->min_filter, s, t, r, b);
		for (int k = 0; k < 4; k++)
			a[k] = (1 - r->weight_b) * a[k] + r->weight_b * b[k];
	} else {
		filter_level(src, 0, smp->min_filter, s, t, r, a);
	}
	for (int k = 0; k < 4; k++)
		r->rgba[k] = a[k];
}

/* --- 2D lookups ---------------------------------------------------------------- */

void tb_plain_sample_2d_at(const tb_ref_texture *tex, const tb_sampler_desc *s, double st_s, double st_t,
			   double lambda, tb_ref_rounding rounding, tb_plain_result *out)
{
	lookup_src src = { tex, s, 0, FROM_2D };
	sample_at(&src, st_s, st_t, lambda, rounding, out);
	out->face = 0;
}

void tb_plain_sample_2d(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in,
			tb_ref_rounding rounding, tb_plain_result *out)
{
	tb_plain_sample_2d_at(tex, s, in->s, in->t, tb_plain_lambda(tex, s, in), rounding, out);
	out->lambda_prime = tb_plain_lambda_prime(tex, s, in);
}

/* --- cube maps (8.13) ------------------------------------------------------------ */

int tb_plain_cube_face(const double r[3], double *s, double *t)
{
	/* the major axis: the largest |r|; on a tie z, then y, then x */
	int axis = 2;
	if (fabs(r[1]) > fabs(r[axis]))
		axis = 1;
	if (fabs(r[0]) > fabs(r[axis]))
		axis = 0;
	int face = 2 * axis + (r[axis] < 0 ? 1 : 0);
	double ma = fabs(r[axis]);
	double sc = table_8_19[face].sc_sign * r[table_8_19[face].sc];
	double tc = table_8_19[face].tc_sign * r[table_8_19[face].tc];
	*s = (sc / ma + 1.0) / 2.0;
	*t = (tc / ma + 1.0) / 2.0;
	return face;
}

void tb_plain_sample_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const double r[3], double lambda,
			  tb_ref_rounding rounding, tb_plain_result *out)
{
	double fs, ft;
	int face = tb_plain_cube_face(r, &fs, &ft);
	lookup_src src = { tex, s, face, s->seamless_cube ? FROM_FACE_SEAMLESS : FROM_FACE_CLAMPED };
	sample_at(&src, fs, ft, lambda, rounding, out);
	out->face = face;
}

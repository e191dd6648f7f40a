/* sample.c - spec-exact texture sampling on the CPU (../shared/SPEC.md).
 *
 * One small pure function per rule (wrap, texel, filter, rho, lambda, level
 * selection, cube face, seamless edge texel), composed into the exact lookups
 * of the reference renderer. The ranges of results the lookup verifier
 * accepts are the judge's (bench/judge/lookup_range.c), built from these
 * rules. Nothing allocates; the only state is the test-only
 * tb__ref_defect_wrap switch. Linear blends use the lerp form a + f (b - a),
 * which returns equal inputs exactly (three equal corner texels give that
 * value); lookup_range.c blends in the same form, so an exact sample is
 * bit-identical to the corner of its own degenerate range.
 */
#include "bench/ref/sample.h"
#include "bench/ref/scalar.h"

#include <math.h>

int tb__ref_defect_wrap;

/* RGBA8 to float, c / 255 (folded at compile time, correctly rounded). */
#define U1(i) (float)(i) / 255.0f
#define U4(i) U1(i), U1(i + 1), U1(i + 2), U1(i + 3)
#define U16(i) U4(i), U4(i + 4), U4(i + 8), U4(i + 12)
#define U64(i) U16(i), U16(i + 16), U16(i + 32), U16(i + 48)
const float tb_ref_unorm8[256] = { U64(0), U64(64), U64(128), U64(192) };

static int modi(int a, int n)
{
	int m = a % n;
	return m < 0 ? m + n : m;
}

/* --- single rules ------------------------------------------------------ */

int tb_ref_wrap(tb_wrap mode, int i, int size)
{
	if (size <= 0)
		return -1;
	switch (mode) {
	case TB_WRAP_CLAMP_TO_EDGE:
		return tb__clampi(i, 0, size - 1);
	case TB_WRAP_CLAMP_TO_BORDER: /* clamp(i, -1, N); -1 and N are the border */
		return i < 0 || i >= size ? -1 : i;
	case TB_WRAP_MIRRORED_REPEAT: {
		int a = modi(i, 2 * size) - size;
		int m = a >= 0 ? a : tb__ref_defect_wrap ? -a : -(1 + a);
		return (size - 1) - m;
	}
	case TB_WRAP_REPEAT:
	default:
		return modi(i, size);
	}
}

static void read_texel(const tb_ref_image *img, int i, int j, float out[4])
{
	const uint8_t *p = img->rgba + ((size_t)j * (size_t)img->width + (size_t)i) * 4;
	for (int k = 0; k < 4; k++)
		out[k] = tb_ref_unorm8[p[k]];
}

void tb_ref_texel(const tb_ref_image *img, const tb_sampler_desc *s, int i, int j, float out[4])
{
	int wi = tb_ref_wrap(s->wrap_s, i, img->width);
	int wj = tb_ref_wrap(s->wrap_t, j, img->height);
	if (wi < 0 || wj < 0 || !img->rgba)
		tb__copy4(out, s->border_color);
	else
		read_texel(img, wi, wj, out);
}

void tb_ref_filter_level(const tb_ref_image *img, const tb_sampler_desc *s, tb_filter filter, float u, float v,
			 float out[4])
{
	if (filter == TB_FILTER_NEAREST) {
		tb_ref_texel(img, s, tb__ifloor(u), tb__ifloor(v), out);
		return;
	}
	float x = u - 0.5f, y = v - 0.5f;
	int i0 = tb__ifloor(x), j0 = tb__ifloor(y);
	float t00[4], t10[4], t01[4], t11[4];
	tb_ref_texel(img, s, i0, j0, t00);
	tb_ref_texel(img, s, i0 + 1, j0, t10);
	tb_ref_texel(img, s, i0, j0 + 1, t01);
	tb_ref_texel(img, s, i0 + 1, j0 + 1, t11);
	tb__bilerp(t00, t10, t01, t11, tb__fracf(x), tb__fracf(y), out);
}

float tb_ref_rho(float dudx, float dvdx, float dudy, float dvdy)
{
	return fmaxf(sqrtf(dudx * dudx + dvdx * dvdx), sqrtf(dudy * dudy + dvdy * dvdy));
}

float tb_ref_lambda(float log2_rho, float bias_texobj, float bias_shader, float max_lod_bias, float min_lod,
		    float max_lod)
{
	float m = fabsf(max_lod_bias);
	float bias = fminf(fmaxf(bias_texobj + bias_shader, -m), m);
	/* rho = 0 gives log2 = -inf, hence min_lod; fmaxf also maps NaN there. */
	return fminf(fmaxf(log2_rho + bias, min_lod), max_lod);
}

int tb_ref_nearest_level(float lambda, int levels, tb_ref_rounding rounding)
{
	int q = levels > 1 ? levels - 1 : 0;
	float x = lambda + 0.5f;
	if (rounding == TB_REF_ROUND_FLOOR) {
		/* lambda >= 1/2, not x >= 1: 0.49999997f + 0.5f rounds to 1 */
		if (!(lambda >= 0.5f))
			return 0;
		return x >= (float)q ? q : (int)floorf(x);
	}
	if (!(lambda > 0.5f))
		return 0;
	return x > (float)q ? q : (int)ceilf(x) - 1;
}

/* --- lookups through one source: a 2D level or a cube face's level ------- */

typedef tb__texel_source source; /* bench/ref/scalar.h */

/* Seamless filtering of a cube face: NEAREST clamps to the edge, LINEAR
 * takes the texels one past the edge from the neighbouring faces. */
static void seamless_filter(const tb_ref_texture *tex, int face, int level, tb_filter filter, float u, float v,
			    float out[4])
{
	const tb_ref_image *img = &tex->image[face][level];
	int w = img->width, h = img->height;
	if (filter == TB_FILTER_NEAREST) {
		tb_ref_cube_texel_seamless(tex, face, level, tb__clampi(tb__ifloor(u), 0, w - 1), tb__clampi(tb__ifloor(v), 0, h - 1),
					   out);
		return;
	}
	float x = u - 0.5f, y = v - 0.5f;
	int i0 = tb__clampi(tb__ifloor(x), -1, w - 1), j0 = tb__clampi(tb__ifloor(y), -1, h - 1);
	float t00[4], t10[4], t01[4], t11[4];
	tb_ref_cube_texel_seamless(tex, face, level, i0, j0, t00);
	tb_ref_cube_texel_seamless(tex, face, level, i0 + 1, j0, t10);
	tb_ref_cube_texel_seamless(tex, face, level, i0, j0 + 1, t01);
	tb_ref_cube_texel_seamless(tex, face, level, i0 + 1, j0 + 1, t11);
	tb__bilerp(t00, t10, t01, t11, tb__fracf(x), tb__fracf(y), out);
}

static void level_sample(const source *c, int level, tb_filter filter, const float st[2], float out[4])
{
	const tb_ref_image *img = &c->tex->image[c->face][level];
	float u = st[0] * (float)img->width, v = st[1] * (float)img->height;
	if (c->seamless)
		seamless_filter(c->tex, c->face, level, filter, u, v, out);
	else
		tb_ref_filter_level(img, c->s, filter, u, v, out);
}

/* Magnification when lambda <= 0, else the min filter and its mip mode. */
static void mip_sample(const source *c, const float st[2], float lambda, tb_ref_rounding rounding, float out[4])
{
	const tb_sampler_desc *s = c->s;
	int q = tb__top_level(c->tex);
	if (!(lambda > 0.0f)) {
		level_sample(c, 0, s->mag_filter, st, out);
		return;
	}
	switch (s->mip_filter) {
	case TB_MIP_NEAREST:
		level_sample(c, tb_ref_nearest_level(lambda, q + 1, rounding), s->min_filter, st, out);
		return;
	case TB_MIP_LINEAR: {
		if (lambda >= (float)q) {
			level_sample(c, q, s->min_filter, st, out);
			return;
		}
		int d1 = (int)floorf(lambda);
		float f = lambda - (float)d1, t2[4];
		level_sample(c, d1, s->min_filter, st, out);
		if (f > 0.0f) {
			level_sample(c, d1 + 1, s->min_filter, st, t2);
			for (int k = 0; k < 4; k++)
				out[k] = tb__lerpf(out[k], t2[k], f);
		}
		return;
	}
	default:
		level_sample(c, 0, s->min_filter, st, out);
		return;
	}
}

void tb_ref_sample_2d(const tb_ref_texture *tex, const tb_sampler_desc *s, const float st[2], float lambda,
		      tb_ref_rounding rounding, float out[4])
{
	source c = { tex, s, 0, false };
	mip_sample(&c, st, lambda, rounding, out);
}

/* --- cube maps ----------------------------------------------------------- */

void tb_ref_cube_face_coords(int face, const float r[3], float *sc, float *tc, float *ma)
{
	switch (face) {
	case 0: *sc = -r[2]; *tc = -r[1]; *ma = r[0]; break;
	case 1: *sc = r[2]; *tc = -r[1]; *ma = -r[0]; break;
	case 2: *sc = r[0]; *tc = r[2]; *ma = r[1]; break;
	case 3: *sc = r[0]; *tc = -r[2]; *ma = -r[1]; break;
	case 4: *sc = r[0]; *tc = -r[1]; *ma = r[2]; break;
	default: *sc = -r[0]; *tc = -r[1]; *ma = -r[2]; break;
	}
}

/* The inverse: the direction through (sc, tc) of a face, |ma| = 1. */
static void face_dir(int face, float sc, float tc, float r[3])
{
	switch (face) {
	case 0: r[0] = 1; r[1] = -tc; r[2] = -sc; break;
	case 1: r[0] = -1; r[1] = -tc; r[2] = sc; break;
	case 2: r[0] = sc; r[1] = 1; r[2] = tc; break;
	case 3: r[0] = sc; r[1] = -1; r[2] = -tc; break;
	case 4: r[0] = sc; r[1] = -tc; r[2] = 1; break;
	default: r[0] = -sc; r[1] = -tc; r[2] = -1; break;
	}
}

const char *const tb_cube_face_names[6] = { "posx", "negx", "posy", "negy", "posz", "negz" };

void tb_ref_cube_face_dir(int face, float s, float t, float dir[3])
{
	if (face < 0 || face > 5) {
		dir[0] = dir[1] = dir[2] = 0;
		return;
	}
	face_dir(face, 2 * s - 1, 2 * t - 1, dir);
}

int tb_ref_cube_face(const float r[3], float *s, float *t)
{
	float ax = fabsf(r[0]), ay = fabsf(r[1]), az = fabsf(r[2]);
	int face;
	if (az >= ay && az >= ax)
		face = r[2] >= 0 ? 4 : 5;
	else if (ay >= ax)
		face = r[1] >= 0 ? 2 : 3;
	else
		face = r[0] >= 0 ? 0 : 1;
	float sc, tc, ma;
	tb_ref_cube_face_coords(face, r, &sc, &tc, &ma);
	if (!(ma > 0)) { /* the zero vector (or NaN): the face centre */
		*s = *t = 0.5f;
		return face;
	}
	*s = (sc / ma + 1.0f) * 0.5f;
	*t = (tc / ma + 1.0f) * 0.5f;
	return face;
}

/* A texel one past an edge of a face (one axis out of range): project the
 * direction of its centre onto the face it falls on. The texel centre lies
 * less than half a texel from the neighbour's texel centre along the edge,
 * so the index found is robust to rounding. */
static void cube_edge_texel(const tb_ref_texture *tex, int face, int level, int i, int j, float out[4])
{
	const tb_ref_image *img = &tex->image[face][level];
	float r[3], s, t;
	face_dir(face, (float)(2 * i + 1) / (float)img->width - 1.0f, (float)(2 * j + 1) / (float)img->height - 1.0f,
		 r);
	int f2 = tb_ref_cube_face(r, &s, &t);
	const tb_ref_image *n = &tex->image[f2][level];
	read_texel(n, tb__clampi(tb__ifloor(s * (float)n->width), 0, n->width - 1),
		   tb__clampi(tb__ifloor(t * (float)n->height), 0, n->height - 1), out);
}

void tb_ref_cube_texel_seamless(const tb_ref_texture *tex, int face, int level, int i, int j, float out[4])
{
	const tb_ref_image *img = &tex->image[face][level];
	int w = img->width, h = img->height;
	i = tb__clampi(i, -1, w);
	j = tb__clampi(j, -1, h);
	bool iout = i < 0 || i >= w, jout = j < 0 || j >= h;
	if (!iout && !jout) {
		read_texel(img, i, j, out);
	} else if (!iout || !jout) {
		cube_edge_texel(tex, face, level, i, j, out);
	} else { /* corner: the average of the three texels sharing it */
		int ci = tb__clampi(i, 0, w - 1), cj = tb__clampi(j, 0, h - 1);
		float a[4], b[4], c[4];
		read_texel(img, ci, cj, a);
		cube_edge_texel(tex, face, level, i, cj, b);
		cube_edge_texel(tex, face, level, ci, j, c);
		for (int k = 0; k < 4; k++)
			out[k] = a[k] + ((b[k] - a[k]) + (c[k] - a[k])) / 3.0f;
	}
}

void tb_ref_sample_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float lambda,
			tb_ref_rounding rounding, float out[4])
{
	float st[2];
	tb_sampler_desc cs = tb__cube_clamped(s);
	source c = { tex, &cs, tb_ref_cube_face(r, &st[0], &st[1]), s->seamless_cube };
	mip_sample(&c, st, lambda, rounding, out);
}

/* test_sample_diff.c - the reference's sampling (bench/ref/sample.c) against
 * the plain second implementation (tests/ref_plain.c) on random inputs.
 *
 *   test_sample_diff [N] [SEED]    N 2D lookups (default 800000, 2-4 s here; cube lookups N/4),
 *                                  SEED (default 1); scripts/bench_sample_diff.sh runs it at length
 *
 * The reference renderer and the lookup verifier's ranges
 * (bench/judge/lookup_range.c) share sample.c's rules, so a rule it gets
 * wrong is wrong in both; here an implementation written separately from
 * SPEC.md must agree with it. Random inputs: 2D textures of 1..300 texels a
 * side (1, 2, 3, powers of two and others), full or cut mip chains of random
 * texels, every wrap mode, mag, min and mip filter, a random border colour,
 * coordinates over [-4, 4], derivatives giving log2(rho) from -3 to q + 2,
 * sampler and shader biases, MAX_LOD_BIAS, MIN_LOD / MAX_LOD; cube maps of
 * 1..64 texels with and without seamless filtering. Per input:
 *  1. exact: tb_ref_rho, tb_ref_lambda and tb_ref_sample_2d (tb_ref_sample_cube)
 *     give the plain colour within 1e-5, under both NEAREST_MIPMAP roundings;
 *  2. sound: for a small box of coordinates (directions; one in 16 spans up to
 *     two periods) and an interval of lambda, tb_ref_lookup_range (_cube)
 *     contains the plain colour at random points and lambdas inside them,
 *     under both roundings;
 *  3. tb_ref_rho_bounds gives SPEC.md's bounds (GL and Vulkan), rho inside.
 * Before the random inputs, tb_ref_wrap against the plain wraps for every
 * size 1..300 and every index over eight periods either side, and the plain
 * implementation against SPEC.md's own wording and examples.
 * sample.c computes in float, ref_plain.c in double. Where the float rounding
 * of a coordinate or of lambda can move a lookup across a decision point (a
 * texel edge under NEAREST, the magnification switch, a NEAREST_MIPMAP rounding
 * point) either answer is legal: such lookups are counted as ambiguous, not
 * compared. Inputs built from exactly representable values (coordinates on a
 * 2^-12 grid; power-of-two sizes with power-of-two derivatives and lambda on
 * quarters) are compared even exactly on a decision point. A coordinate's
 * float rounding also moves LINEAR weights, so the colour tolerance grows by
 * |texel coordinate| * 2^-22 for the others.
 *
 * Last, the test plants a defect in sample.c (tb__ref_defect_wrap: a wrong
 * MIRRORED_REPEAT) and expects mismatches, so it is seen to fail when a rule
 * is wrong. A mismatch prints every input; a run stops after a few. Exit
 * status 0 when everything agrees.
 */
#include "check.h"
#include "bench/ref/ref.h"
#include "bench/judge/lookup_range.h"
#include "ref_plain.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define DEFAULT_N 800000L
#define MAX_SIZE_2D 300
#define MAX_SIZE_CUBE 64
#define LOOKUPS_PER_TEXTURE 200
#define STOP_AFTER 5    /* mismatches a run reports before it stops */
#define COLOR_TOL 1e-5  /* float against double, exact inputs */
#define LOD_AMBIGUOUS 1e-4       /* |lambda - decision point| within float rounding of log2(rho) */
#define TEXEL_AMBIGUOUS 0x1p-20  /* relative distance of a NEAREST coordinate from a texel edge */
#define LAMBDA_AMBIGUOUS 1e-6    /* given lambda: only lambda + 1/2 rounds in float */
#define TWO_PI 6.283185307179586

/* --- random numbers (splitmix64) -------------------------------------------- */

static uint64_t rng_state;

static uint64_t rnd64(void)
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	return z ^ (z >> 31);
}

static double rnd01(void)
{
	return (double)(rnd64() >> 11) * 0x1p-53;
}

/* Uniform integer in [lo, hi]. */
static int rndi(int lo, int hi)
{
	return lo + (int)(rnd64() % (uint64_t)(hi - lo + 1));
}

static double rnd_range(double a, double b)
{
	return a + (b - a) * rnd01();
}

static bool coin(int one_in)
{
	return rndi(1, one_in) == 1;
}

/* A side: 1..3, a power of two, or anything up to max. */
static int rnd_size(int max)
{
	int log2max = 0;
	while ((2 << log2max) <= max)
		log2max++;
	switch (rndi(0, 3)) {
	case 0:
		return rndi(1, 3);
	case 1:
		return 1 << rndi(0, log2max);
	default:
		return rndi(1, max);
	}
}

static bool is_pot(int n)
{
	return (n & (n - 1)) == 0;
}

/* A LOD value in [a, b]: on quarters when exact. */
static float rnd_lod(bool exact, double a, double b)
{
	if (!exact)
		return (float)rnd_range(a, b);
	int qa = (int)ceil(a * 4), qb = (int)floor(b * 4);
	return qb < qa ? (float)a : (float)rndi(qa, qb) / 4.0f;
}

/* --- textures ------------------------------------------------------------------- */

/* Levels of max(1, floor(size / 2^k)) random RGBA8 texels, in one arena. */
typedef struct texture {
	tb_ref_texture tex;
	uint8_t *arena;
	size_t cap;
} texture;

static void make_texture(texture *tx, tb_texture_type type, int w, int h)
{
	int faces = type == TB_TEXTURE_CUBE ? 6 : 1, full = 1;
	for (int n = w > h ? w : h; n > 1; n /= 2)
		full++;
	tx->tex = (tb_ref_texture){ .type = type, .levels = coin(2) ? full : rndi(1, full) };
	size_t need = 0;
	for (int k = 0; k < tx->tex.levels; k++)
		need += (size_t)faces * 4 * (size_t)tb_plain_level_size(w, k) * (size_t)tb_plain_level_size(h, k);
	if (need > tx->cap) {
		free(tx->arena);
		tx->arena = malloc(need);
		tx->cap = need;
		if (!tx->arena) {
			fprintf(stderr, "test_sample_diff: out of memory\n");
			exit(1);
		}
	}
	uint8_t *p = tx->arena;
	for (int f = 0; f < faces; f++)
		for (int k = 0; k < tx->tex.levels; k++) {
			int lw = tb_plain_level_size(w, k), lh = tb_plain_level_size(h, k);
			tx->tex.image[f][k] = (tb_ref_image){ lw, lh, p };
			for (int n = 0; n < lw * lh; n++, p += 4) {
				uint64_t r = rnd64();
				for (int c = 0; c < 4; c++)
					p[c] = (uint8_t)(r >> (8 * c));
			}
		}
}

/* --- random lookups ---------------------------------------------------------- */

static tb_sampler_desc rnd_sampler(bool exact, int q)
{
	static const tb_wrap wraps[] = { TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE, TB_WRAP_CLAMP_TO_BORDER,
					 TB_WRAP_MIRRORED_REPEAT };
	static const tb_mip_filter mips[] = { TB_MIP_NONE, TB_MIP_NEAREST, TB_MIP_LINEAR };
	tb_sampler_desc d = {
		.mag_filter = coin(2) ? TB_FILTER_NEAREST : TB_FILTER_LINEAR,
		.min_filter = coin(2) ? TB_FILTER_NEAREST : TB_FILTER_LINEAR,
		.mip_filter = mips[rndi(0, 2)],
		.wrap_s = wraps[rndi(0, 3)],
		.wrap_t = wraps[rndi(0, 3)],
		.seamless_cube = coin(2),
	};
	for (int k = 0; k < 4; k++)
		d.border_color[k] = coin(2) ? (float)rndi(0, 255) / 255.0f : (float)rnd01();
	if (!coin(2))
		d.lod_bias = rnd_lod(exact, -4, 4);
	if (!coin(3)) {
		d.min_lod = rnd_lod(exact, -2, q + 1);
		d.max_lod = rnd_lod(exact, d.min_lod, q + 2);
	}
	return tb_sampler_desc_defaults(&d);
}

/* One 2D lookup as the renderer has it: floats. */
typedef struct input {
	float s, t, dsdx, dtdx, dsdy, dtdy, bias, max_bias;
	bool exact_coord; /* s, t on a 2^-12 grid: every texel coordinate exact in float */
	bool exact_lod;   /* lambda exact in float: power-of-two sizes and derivatives, quarters */
} input;

static float rnd_coord(bool exact)
{
	double x = coin(4) ? rnd_range(-0.1, 1.1) : rnd_range(-4, 4);
	return exact ? (float)(floor(x * 4096.0) / 4096.0) : (float)x;
}

/* Derivatives with log2(rho) in [-3, q + 2] (sometimes rho = 0). Exact:
 * one texel-space axis per screen axis, powers of two, so rho = 2^L. */
static void rnd_derivatives(input *in, int w, int h, int q)
{
	double d[4] = { 0, 0, 0, 0 }; /* dudx, dvdx, dudy, dvdy in texels */
	if (coin(50)) {
		/* rho = 0: lambda = MIN_LOD */
	} else if (in->exact_lod) {
		int major = rndi(-3, q + 2), ax = rndi(0, 1);
		d[2 * ax + rndi(0, 1)] = ldexp(coin(2) ? 1 : -1, major);
		if (!coin(4))
			d[2 * (1 - ax) + rndi(0, 1)] = ldexp(coin(2) ? 1 : -1, major - rndi(0, 3));
	} else {
		double rho = exp2(rnd_range(-3, q + 2)), a = rnd_range(0, TWO_PI), b = rnd_range(0, TWO_PI);
		double minor = rho * rnd01();
		int ax = rndi(0, 1);
		d[2 * ax] = rho * cos(a);
		d[2 * ax + 1] = rho * sin(a);
		d[2 * (1 - ax)] = minor * cos(b);
		d[2 * (1 - ax) + 1] = minor * sin(b);
	}
	in->dsdx = (float)(d[0] / w);
	in->dtdx = (float)(d[1] / h);
	in->dsdy = (float)(d[2] / w);
	in->dtdy = (float)(d[3] / h);
}

static input rnd_input(int w, int h, int q, bool exact_lod)
{
	static const float max_biases[] = { 16, 16, 4, 1, 0.5f, 0 };
	input in = { .exact_coord = coin(2), .exact_lod = exact_lod };
	in.s = rnd_coord(in.exact_coord);
	in.t = rnd_coord(in.exact_coord);
	rnd_derivatives(&in, w, h, q);
	in.bias = coin(2) ? 0.0f : rnd_lod(exact_lod, -4, 4);
	in.max_bias = max_biases[rndi(0, 5)];
	return in;
}

static tb_plain_lookup plain_lookup(const input *in)
{
	return (tb_plain_lookup){ in->s, in->t, in->dsdx, in->dtdx, in->dsdy, in->dtdy, in->bias, in->max_bias };
}

/* The reference's path for the same lookup, as bench/ref/raster.c takes it. */
static float ref_lambda(const tb_ref_texture *tex, const tb_sampler_desc *s, const input *in)
{
	float w = (float)tex->image[0][0].width, h = (float)tex->image[0][0].height;
	float rho = tb_ref_rho(in->dsdx * w, in->dtdx * h, in->dsdy * w, in->dtdy * h);
	return tb_ref_lambda(log2f(rho), s->lod_bias, in->bias, in->max_bias, s->min_lod, s->max_lod);
}

/* --- comparing and reporting ---------------------------------------------------- */

typedef struct tally {
	long lookups, compared, exact, ambiguous, mismatches;
	long range_checked, range_ambiguous, range_outside;
	int reports; /* how many mismatches to print in full */
} tally;

static const char *filter_name(tb_filter f)
{
	return f == TB_FILTER_NEAREST ? "NEAREST" : "LINEAR";
}

static const char *mip_name(tb_mip_filter m)
{
	return m == TB_MIP_NEAREST ? "MIPMAP_NEAREST" : m == TB_MIP_LINEAR ? "MIPMAP_LINEAR" : "none";
}

static const char *rounding_name(tb_ref_rounding r)
{
	return r == TB_REF_ROUND_FLOOR ? "floor(lambda+1/2)" : "ceil(lambda+1/2)-1";
}

static void print_sampler(const tb_ref_texture *tex, const tb_sampler_desc *s)
{
	printf("  texture %s %dx%d, %d levels; mag %s, min %s, mip %s, wrap %s/%s, border (%.9g %.9g %.9g %.9g)\n",
	       tex->type == TB_TEXTURE_CUBE ? "cube" : "2D", tex->image[0][0].width, tex->image[0][0].height,
	       tex->levels, filter_name(s->mag_filter), filter_name(s->min_filter), mip_name(s->mip_filter),
	       tb_wrap_name(s->wrap_s), tb_wrap_name(s->wrap_t), s->border_color[0], s->border_color[1], s->border_color[2],
	       s->border_color[3]);
	printf("  sampler lod_bias %.9g, min_lod %.9g, max_lod %.9g%s\n", s->lod_bias, s->min_lod, s->max_lod,
	       tex->type == TB_TEXTURE_CUBE ? (s->seamless_cube ? ", seamless" : ", not seamless") : "");
}

static void print_colors(const float ref[4], const double plain[4])
{
	printf("  sample.c  (%.7f %.7f %.7f %.7f)\n  ref_plain (%.7f %.7f %.7f %.7f)\n", ref[0], ref[1], ref[2],
	       ref[3], plain[0], plain[1], plain[2], plain[3]);
}

static bool within(const float a[4], const double b[4], double tol)
{
	for (int k = 0; k < 4; k++)
		if (!(fabs(a[k] - b[k]) <= tol))
			return false;
	return true;
}

/* Float rounding of a texel coordinate of this size moves LINEAR weights by
 * up to half an ulp: the extra colour tolerance for inexact coordinates. */
static double coord_tol(double u, double v)
{
	return (fabs(u) + fabs(v) + 2.0) * 0x1p-22;
}

/* --- 2D ------------------------------------------------------------------------- */

/* The box and lambda interval of check 2 around an input, and random points
 * in them: all on the 2^-12 grid (and quarters) when the input is exact. The
 * box is up to 3 texels a side, or one time in 16 up to 2 periods (the large
 * footprints of a surface seen edge-on). */
static void range_2d(const texture *tx, const tb_sampler_desc *s, const input *in, double lambda, tally *ty)
{
	const tb_ref_texture *tex = &tx->tex;
	int w = tex->image[0][0].width, h = tex->image[0][0].height;
	double du = coin(4) ? 0 : rnd_range(0, 3) / w, dv = coin(4) ? 0 : rnd_range(0, 3) / h;
	if (coin(16)) {
		du = rnd_range(0, 2);
		dv = rnd_range(0, 2);
	}
	double l0 = lambda - (coin(4) ? 0 : rnd_range(0, 1.5)), dl = coin(4) ? 0 : rnd_range(0, 2);
	if (in->exact_coord) {
		du = floor(du * 4096) / 4096;
		dv = floor(dv * 4096) / 4096;
	}
	if (in->exact_lod) {
		l0 = floor(l0 * 4) / 4;
		dl = floor(dl * 4) / 4;
	}
	float s0 = in->s, s1 = (float)(in->s + du), t0 = in->t, t1 = (float)(in->t + dv);
	float lam0 = (float)l0, lam1 = (float)(l0 + dl), lo[4], hi[4];
	tb_ref_lookup_range(tex, s, s0, s1, t0, t1, lam0, lam1, lo, hi);
	double slack = COLOR_TOL + (in->exact_coord ? 0 : coord_tol(fmax(fabs(s0), fabs(s1)) * w,
								   fmax(fabs(t0), fabs(t1)) * h));
	for (int p = 0; p < 4; p++) {
		/* the first two points are corners of the box and interval */
		double a = p == 0 ? 0 : p == 1 ? 1 : rnd01(), b = p < 2 ? a : rnd01(), c = p < 2 ? a : rnd01();
		double ps = s0 + a * ((double)s1 - s0), pt = t0 + b * ((double)t1 - t0);
		double pl = lam0 + c * ((double)lam1 - lam0);
		if (in->exact_coord) {
			ps = floor(ps * 4096) / 4096;
			pt = floor(pt * 4096) / 4096;
		}
		for (int rnd = 0; rnd < 2; rnd++) {
			tb_plain_result r;
			tb_plain_sample_2d_at(tex, s, ps, pt, pl, (tb_ref_rounding)rnd, &r);
			if (!in->exact_coord && r.texel_margin < TEXEL_AMBIGUOUS) {
				ty->range_ambiguous++;
				continue;
			}
			ty->range_checked++;
			bool ok = true;
			for (int k = 0; k < 4; k++)
				ok = ok && r.rgba[k] >= lo[k] - slack && r.rgba[k] <= hi[k] + slack;
			if (ok)
				continue;
			if (ty->range_outside++ < ty->reports) {
				printf("RANGE MISMATCH: plain sample outside tb_ref_lookup_range\n");
				print_sampler(tex, s);
				printf("  box s [%.9g, %.9g] t [%.9g, %.9g], lambda [%.9g, %.9g]\n", s0, s1, t0, t1,
				       lam0, lam1);
				printf("  point s %.17g t %.17g lambda %.17g, %s: levels %d/%d weight %.9g\n", ps, pt,
				       pl, rounding_name((tb_ref_rounding)rnd), r.level_a, r.level_b, r.weight_b);
				printf("  range lo (%.7f %.7f %.7f %.7f) hi (%.7f %.7f %.7f %.7f), slack %.3g\n",
				       lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3], slack);
				printf("  ref_plain (%.7f %.7f %.7f %.7f)\n", r.rgba[0], r.rgba[1], r.rgba[2],
				       r.rgba[3]);
			}
		}
	}
}

/* lambda computed in float may fall on the other side of a decision point
 * when lambda is near one, unless MIN_LOD or MAX_LOD clamped it there from
 * afar (then both have the bound exactly). */
static bool lod_ambiguous(const tb_plain_result *r)
{
	if (r->lambda != r->lambda_prime)
		return fabs(r->lambda_prime - r->lambda) < LOD_AMBIGUOUS && r->lod_margin < LOD_AMBIGUOUS;
	return r->lod_margin < LOD_AMBIGUOUS;
}

/* tb_ref_rho_bounds against the plain bounds, and the exact rho inside them. */
static void rho_bounds_2d(const tb_ref_texture *tex, const input *in, tally *ty)
{
	float w = (float)tex->image[0][0].width, h = (float)tex->image[0][0].height;
	float ux = in->dsdx * w, vx = in->dtdx * h, uy = in->dsdy * w, vy = in->dtdy * h;
	for (int vk = 0; vk < 2; vk++) {
		float lo, hi;
		double plo, phi, rho = fmax(hypot(ux, vx), hypot(uy, vy));
		tb_ref_rho_bounds(ux, vx, uy, vy, vk, &lo, &hi);
		tb_plain_rho_bounds(ux, vx, uy, vy, vk, &plo, &phi);
		ty->compared++;
		double rel = 1e-6 * phi;
		if (fabs(lo - plo) <= rel && fabs(hi - phi) <= rel && rho >= plo - rel && rho <= phi + rel)
			continue;
		if (ty->mismatches++ < ty->reports)
			printf("MISMATCH (rho bounds%s): derivatives in texels (%.9g, %.9g) (%.9g, %.9g): sample.c "
			       "[%.9g, %.9g], ref_plain [%.9g, %.9g], rho %.9g\n",
			       vk ? ", Vulkan" : "", ux, vx, uy, vy, lo, hi, plo, phi, rho);
	}
}

static void one_2d(const texture *tx, long index, tally *ty)
{
	const tb_ref_texture *tex = &tx->tex;
	int w = tex->image[0][0].width, h = tex->image[0][0].height, q = tex->levels - 1;
	bool exact_lod = is_pot(w) && is_pot(h) && coin(2);
	tb_sampler_desc s = rnd_sampler(exact_lod, q);
	input in = rnd_input(w, h, q, exact_lod);
	tb_plain_lookup pl = plain_lookup(&in);
	float lambda = ref_lambda(tex, &s, &in);
	double tol = COLOR_TOL + (in.exact_coord ? 0 : coord_tol(in.s * w, in.t * h));
	ty->lookups++;
	for (int rnd = 0; rnd < 2; rnd++) {
		tb_plain_result r;
		float got[4];
		tb_plain_sample_2d(tex, &s, &pl, (tb_ref_rounding)rnd, &r);
		if ((!in.exact_lod && lod_ambiguous(&r)) || (!in.exact_coord && r.texel_margin < TEXEL_AMBIGUOUS)) {
			ty->ambiguous++;
			continue;
		}
		tb_ref_sample_2d(tex, &s, (const float[2]){ in.s, in.t }, lambda, (tb_ref_rounding)rnd, got);
		ty->compared++;
		ty->exact += in.exact_coord && in.exact_lod;
		if (within(got, r.rgba, tol))
			continue;
		if (ty->mismatches++ < ty->reports) {
			printf("MISMATCH (2D lookup %ld, %s)\n", index, rounding_name((tb_ref_rounding)rnd));
			print_sampler(tex, &s);
			printf("  s %.9g t %.9g%s; d(s,t)/dx (%.9g, %.9g) d(s,t)/dy (%.9g, %.9g)%s\n", in.s, in.t,
			       in.exact_coord ? " (exact)" : "", in.dsdx, in.dtdx, in.dsdy, in.dtdy,
			       in.exact_lod ? " (exact)" : "");
			printf("  shader bias %.9g, max_lod_bias %.9g; lambda sample.c %.9g, ref_plain %.9g\n", in.bias,
			       in.max_bias, lambda, r.lambda);
			printf("  ref_plain levels %d/%d weight %.9g; tolerance %.3g\n", r.level_a, r.level_b,
			       r.weight_b, tol);
			print_colors(got, r.rgba);
		}
	}
	if (coin(2))
		range_2d(tx, &s, &in, lambda, ty);
	if (coin(4))
		rho_bounds_2d(tex, &in, ty);
}

static void run_2d(long n, tally *ty)
{
	texture tx = { 0 };
	long done = 0;
	while (done < n && ty->mismatches + ty->range_outside < STOP_AFTER) {
		make_texture(&tx, TB_TEXTURE_2D, rnd_size(MAX_SIZE_2D), rnd_size(MAX_SIZE_2D));
		if (!CHECK(tb_plain_check_texture(&tx.tex), "test texture has the level sizes of the rule"))
			break;
		for (int k = 0; k < LOOKUPS_PER_TEXTURE && done < n; k++, done++)
			one_2d(&tx, done, ty);
	}
	free(tx.arena);
}

/* --- cube maps ------------------------------------------------------------------ */

/* A direction: random; or two components of equal magnitude (a tie between
 * faces, on an edge when they are the largest); or one zero (a face's centre
 * line); or all three of one magnitude (a corner). */
static void rnd_direction(float r[3])
{
	do {
		for (int k = 0; k < 3; k++)
			r[k] = (float)rnd_range(-1, 1);
		if (coin(8)) {
			int a = rndi(0, 2), b = (a + rndi(1, 2)) % 3;
			r[b] = coin(2) ? r[a] : -r[a];
		} else if (coin(8)) {
			r[rndi(0, 2)] = 0;
		} else if (coin(16)) {
			float m = (float)rndi(1, 4) / 4.0f;
			for (int k = 0; k < 3; k++)
				r[k] = coin(2) ? m : -m;
		}
	} while (fabsf(r[0]) + fabsf(r[1]) + fabsf(r[2]) < 1e-3f);
}

static void range_cube(const texture *tx, const tb_sampler_desc *s, const float r[3], float lambda, tally *ty)
{
	const tb_ref_texture *tex = &tx->tex;
	int n = tex->image[0][0].width;
	float tol = coin(4) ? 0.0f : (float)rnd_range(0, 2.0 / n), lam0 = lambda - (float)rnd_range(0, 1);
	float lam1 = lam0 + (float)rnd_range(0, 2), lo[4], hi[4];
	tb_ref_lookup_range_cube(tex, s, r, tol, lam0, lam1, lo, hi);
	double slack = COLOR_TOL + coord_tol(n, n);
	for (int p = 0; p < 4; p++) {
		double d[3], pl = lam0 + (p == 0 ? 0 : rnd01()) * ((double)lam1 - lam0);
		for (int k = 0; k < 3; k++)
			d[k] = r[k] + (p == 0 ? 0 : rnd_range(-1, 1)) * tol;
		if (fabs(d[0]) + fabs(d[1]) + fabs(d[2]) < 1e-3)
			continue;
		for (int rnd = 0; rnd < 2; rnd++) {
			tb_plain_result res;
			tb_plain_sample_cube(tex, s, d, pl, (tb_ref_rounding)rnd, &res);
			if (res.texel_margin < TEXEL_AMBIGUOUS) {
				ty->range_ambiguous++;
				continue;
			}
			ty->range_checked++;
			bool ok = true;
			for (int k = 0; k < 4; k++)
				ok = ok && res.rgba[k] >= lo[k] - slack && res.rgba[k] <= hi[k] + slack;
			if (ok)
				continue;
			if (ty->range_outside++ < ty->reports) {
				printf("RANGE MISMATCH: plain cube sample outside tb_ref_lookup_range_cube\n");
				print_sampler(tex, s);
				printf("  r (%.9g, %.9g, %.9g) +- %.9g, lambda [%.9g, %.9g]\n", r[0], r[1], r[2], tol,
				       lam0, lam1);
				printf("  point (%.17g, %.17g, %.17g) lambda %.17g, %s: face %d levels %d/%d\n", d[0],
				       d[1], d[2], pl, rounding_name((tb_ref_rounding)rnd), res.face, res.level_a,
				       res.level_b);
				printf("  range lo (%.7f %.7f %.7f %.7f) hi (%.7f %.7f %.7f %.7f)\n", lo[0], lo[1],
				       lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]);
				printf("  ref_plain (%.7f %.7f %.7f %.7f)\n", res.rgba[0], res.rgba[1], res.rgba[2],
				       res.rgba[3]);
			}
		}
	}
}

static void one_cube(const texture *tx, long index, tally *ty)
{
	const tb_ref_texture *tex = &tx->tex;
	int n = tex->image[0][0].width, q = tex->levels - 1;
	tb_sampler_desc s = rnd_sampler(true, q);
	float r[3], lambda = coin(2) ? rnd_lod(true, -3, q + 2) : (float)rnd_range(-3, q + 2);
	rnd_direction(r);
	const double rd[3] = { r[0], r[1], r[2] };
	double tol = COLOR_TOL + coord_tol(n, n);
	ty->lookups++;
	for (int rnd = 0; rnd < 2; rnd++) {
		tb_plain_result res;
		float got[4];
		tb_plain_sample_cube(tex, &s, rd, lambda, (tb_ref_rounding)rnd, &res);
		if (res.texel_margin < TEXEL_AMBIGUOUS || (res.lod_margin > 0 && res.lod_margin < LAMBDA_AMBIGUOUS)) {
			ty->ambiguous++;
			continue;
		}
		tb_ref_sample_cube(tex, &s, r, lambda, (tb_ref_rounding)rnd, got);
		ty->compared++;
		if (within(got, res.rgba, tol))
			continue;
		if (ty->mismatches++ < ty->reports) {
			float fs, ft;
			int face = tb_ref_cube_face(r, &fs, &ft);
			printf("MISMATCH (cube lookup %ld, %s)\n", index, rounding_name((tb_ref_rounding)rnd));
			print_sampler(tex, &s);
			printf("  r (%.9g, %.9g, %.9g), lambda %.9g; face sample.c %d (s %.9g t %.9g), ref_plain %d\n",
			       r[0], r[1], r[2], lambda, face, fs, ft, res.face);
			printf("  ref_plain levels %d/%d weight %.9g; tolerance %.3g\n", res.level_a, res.level_b,
			       res.weight_b, tol);
			print_colors(got, res.rgba);
		}
	}
	if (coin(2))
		range_cube(tx, &s, r, lambda, ty);
}

static void run_cube(long n, tally *ty)
{
	texture tx = { 0 };
	long done = 0;
	while (done < n && ty->mismatches + ty->range_outside < STOP_AFTER) {
		int size = rnd_size(MAX_SIZE_CUBE);
		make_texture(&tx, TB_TEXTURE_CUBE, size, size);
		if (!CHECK(tb_plain_check_texture(&tx.tex), "test cube has the level sizes of the rule"))
			break;
		for (int k = 0; k < LOOKUPS_PER_TEXTURE && done < n; k++, done++)
			one_cube(&tx, done, ty);
	}
	free(tx.arena);
}

/* --- the plain implementation against SPEC.md's own wording ------------------- */

static long spec_mod(long a, long n)
{
	long m = a % n;
	return m < 0 ? m + n : m;
}

/* SPEC.md's sayings of the wrap rules, literally, against ref_plain.c's. */
static void test_plain_wrap(void)
{
	int bad = 0;
	check_section = "ref_plain";
	for (int n = 1; n <= 9; n++)
		for (long i = -40; i <= 40; i++) {
			long a = spec_mod(i, 2L * n) - n, mirror = a >= 0 ? a : -(1 + a);
			long want[4] = { spec_mod(i, n), i < 0 ? 0 : i > n - 1 ? n - 1 : i, i < 0 || i > n - 1 ? -1 : i,
					 (n - 1) - mirror };
			const tb_wrap modes[4] = { TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE, TB_WRAP_CLAMP_TO_BORDER,
						   TB_WRAP_MIRRORED_REPEAT };
			for (int m = 0; m < 4; m++) {
				int got = tb_plain_wrap(modes[m], i, n);
				if (got != want[m] && bad++ < 5)
					CHECK(false, "%s of %ld in %d texels: %d, SPEC.md gives %ld",
					      tb_wrap_name(modes[m]), i, n, got, want[m]);
			}
		}
	CHECK(bad == 0, "ref_plain wraps: %d differ from SPEC.md's formulas", bad);
}

/* How many indices tb_ref_wrap maps differently from the plain wraps, for
 * every size up to the largest the random lookups use and indices over
 * eight periods either side; the first few are reported when `report`. */
static long wrap_differences(bool report, long *compared)
{
	const tb_wrap modes[4] = { TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE, TB_WRAP_CLAMP_TO_BORDER,
				   TB_WRAP_MIRRORED_REPEAT };
	long bad = 0;
	*compared = 0;
	for (int n = 1; n <= MAX_SIZE_2D; n++)
		for (int i = -8 * n - 2; i <= 8 * n + 2; i++)
			for (int m = 0; m < 4; m++, (*compared)++) {
				int want = tb_plain_wrap(modes[m], i, n), got = tb_ref_wrap(modes[m], i, n);
				if (got != want && bad++ < STOP_AFTER && report)
					CHECK(false, "tb_ref_wrap(%s, %d, %d) = %d, ref_plain %d", tb_wrap_name(modes[m]), i,
					      n, got, want);
			}
	return bad;
}

static void test_plain_rules(void)
{
	check_section = "ref_plain";
	/* GL: d = 0 while lambda <= 1/2, ceil(lambda + 1/2) - 1 up to q + 1/2; floor(lambda + 1/2) the other */
	static const struct {
		double lambda;
		int q, gl, floor;
	} lv[] = {
		{ 0.25, 4, 0, 0 }, { 0.5, 4, 0, 1 }, { 0.75, 4, 1, 1 }, { 1.5, 4, 1, 2 }, { 2.4999, 4, 2, 2 },
		{ 3.5, 4, 3, 4 },  { 4.5, 4, 4, 4 }, { 9.0, 4, 4, 4 },  { 0.5, 0, 0, 0 }, { 1.0, 1, 1, 1 },
	};
	for (size_t k = 0; k < sizeof lv / sizeof lv[0]; k++) {
		CHECK(tb_plain_nearest_level(lv[k].lambda, lv[k].q, TB_REF_ROUND_GL) == lv[k].gl,
		      "GL rounding of lambda %g (q %d): expected level %d", lv[k].lambda, lv[k].q, lv[k].gl);
		CHECK(tb_plain_nearest_level(lv[k].lambda, lv[k].q, TB_REF_ROUND_FLOOR) == lv[k].floor,
		      "floor rounding of lambda %g (q %d): expected level %d", lv[k].lambda, lv[k].q, lv[k].floor);
	}
	/* SPEC.md's cube example */
	double s, t;
	int face = tb_plain_cube_face((const double[3]){ 0.287, -0.944, 0.164 }, &s, &t);
	CHECK_INT("ref_plain SPEC cube example: face -Y", 3, face);
	CHECK_NEAR("ref_plain SPEC cube example: s", 0.6520, s, 5e-5);
	CHECK_NEAR("ref_plain SPEC cube example: t", 0.4131, t, 5e-5);
	/* ties z over y over x */
	CHECK_INT("ref_plain tie (1,1,1): +Z", 4, tb_plain_cube_face((const double[3]){ 1, 1, 1 }, &s, &t));
	CHECK_INT("ref_plain tie (-1,-1,0.5): -Y", 3, tb_plain_cube_face((const double[3]){ -1, -1, 0.5 }, &s, &t));
	CHECK_INT("ref_plain tie (1,0,-1): -Z", 5, tb_plain_cube_face((const double[3]){ 1, 0, -1 }, &s, &t));
	/* lambda: rho = 8 texels, bias 1 + 2 clamped to 1.5: 3 + 1.5; clamped to max_lod 4 */
	uint8_t px[16 * 16 * 4] = { 0 };
	tb_ref_texture tex = { .type = TB_TEXTURE_2D, .levels = 1, .image[0][0] = { 16, 16, px } };
	tb_sampler_desc d = tb_sampler_desc_defaults(&(tb_sampler_desc){ .lod_bias = 1 });
	tb_plain_lookup in = { .dsdx = 0.5, .dtdy = 0.25, .bias_shader = 2, .max_lod_bias = 1.5 };
	CHECK_NEAR("ref_plain lambda: log2(8) + clamp(1 + 2, +-1.5)", 4.5, tb_plain_lambda(&tex, &d, &in), 1e-12);
	d.max_lod = 4;
	CHECK_NEAR("ref_plain lambda: clamped to MAX_LOD 4", 4.0, tb_plain_lambda(&tex, &d, &in), 1e-12);
	in = (tb_plain_lookup){ .max_lod_bias = 16 };
	d.min_lod = -1;
	CHECK_NEAR("ref_plain lambda: rho = 0 gives MIN_LOD", -1.0, tb_plain_lambda(&tex, &d, &in), 0);
}

/* The seamless fold against hand-derived neighbours on an identity cube
 * (texel (i,j) of face f holds (40 f + 5, 50 i + 10, 50 j + 10, 255)), N = 4.
 * +X has sc = -rz, tc = -ry: its s = 0 edge (rz = rx) meets the s = 1 column
 * of +Z, its t = 0 edge (ry = rx) the t = 1 row of +Y (tc = rz there). */
static void test_plain_seamless(void)
{
	enum { N = 4 };
	static uint8_t px[6][N * N * 4];
	tb_ref_texture tex = { .type = TB_TEXTURE_CUBE, .levels = 1 };
	for (int f = 0; f < 6; f++) {
		for (int j = 0; j < N; j++)
			for (int i = 0; i < N; i++) {
				uint8_t *p = px[f] + 4 * (j * N + i);
				p[0] = (uint8_t)(40 * f + 5);
				p[1] = (uint8_t)(50 * i + 10);
				p[2] = (uint8_t)(50 * j + 10);
				p[3] = 255;
			}
		tex.image[f][0] = (tb_ref_image){ N, N, px[f] };
	}
	check_section = "ref_plain";
	tb_sampler_desc s = tb_sampler_desc_defaults(&(tb_sampler_desc){ .seamless_cube = true });
	tb_plain_result r;
	/* +X just inside its s = 0 edge, on the centre of row 1 (t = 1.5/4, ry = 0.25): LINEAR takes half
	 * of +X texel (0,1) = (5, 10, 60) and half of the texel past the edge, +Z (3,1) = (165, 160, 60) */
	const double e = 1e-9;
	tb_plain_sample_cube(&tex, &s, (const double[3]){ 1, 0.25, 1 - e }, 0, TB_REF_ROUND_GL, &r);
	CHECK_INT("seamless edge probe: face +X", 0, r.face);
	CHECK_NEAR("seamless +X/+Z edge: face channel", 85 / 255.0, r.rgba[0], 1e-6);
	CHECK_NEAR("seamless +X/+Z edge: i channel", 85 / 255.0, r.rgba[1], 1e-6);
	CHECK_NEAR("seamless +X/+Z edge: j channel", 60 / 255.0, r.rgba[2], 1e-6);
	/* the corner s = t = 0 of +X: a quarter each of +X (0,0), +Z (3,0), +Y (3,3) and the missing
	 * corner texel, their average: so the average of the three */
	const double c[3][3] = { { 5, 10, 10 }, { 165, 160, 10 }, { 85, 160, 160 } };
	tb_plain_sample_cube(&tex, &s, (const double[3]){ 1, 1 - e, 1 - e }, 0, TB_REF_ROUND_GL, &r);
	CHECK_INT("seamless corner probe: face +X", 0, r.face);
	for (int k = 0; k < 3; k++)
		CHECK_NEAR("seamless +X/+Y/+Z corner: the mean of the three corner texels",
			   (c[0][k] + c[1][k] + c[2][k]) / 3.0 / 255.0, r.rgba[k], 1e-6);
	/* not seamless: +X clamps to its own edge, texel (0,1) alone */
	s.seamless_cube = false;
	tb_plain_sample_cube(&tex, &s, (const double[3]){ 1, 0.25, 1 - e }, 0, TB_REF_ROUND_GL, &r);
	CHECK_NEAR("clamped +X edge: its own texel (0,1)", 5 / 255.0, r.rgba[0], 1e-6);
	CHECK_NEAR("clamped +X edge: its own texel (0,1), i", 10 / 255.0, r.rgba[1], 1e-6);
}

/* --- main --------------------------------------------------------------------------- */

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void print_tally(const char *what, const tally *ty, double seconds)
{
	char exact[48] = "";
	if (ty->exact)
		snprintf(exact, sizeof exact, " (%ld from exact inputs)", ty->exact);
	printf("%s: %ld lookups, %ld samples compared%s, %ld ambiguous; %ld range points checked, %ld ambiguous; "
	       "%ld mismatches, %ld outside the range; %.2f s, %.0f samples/s\n",
	       what, ty->lookups, ty->compared, exact, ty->ambiguous, ty->range_checked, ty->range_ambiguous,
	       ty->mismatches, ty->range_outside, seconds, (ty->compared + ty->range_checked) / fmax(seconds, 1e-9));
}

int main(int argc, char **argv)
{
	long n = argc > 1 ? atol(argv[1]) : DEFAULT_N;
	unsigned long long seed = argc > 2 ? strtoull(argv[2], NULL, 0) : 1;
	if (n < 1 || argc > 3) {
		fprintf(stderr, "usage: test_sample_diff [N] [SEED]\n");
		return 2;
	}
	printf("test_sample_diff: N %ld, seed %llu\n", n, seed);
	test_plain_wrap();
	test_plain_rules();
	test_plain_seamless();
	long n_wrap, bad_wrap = wrap_differences(true, &n_wrap);
	check_section = "wrap";
	CHECK(bad_wrap == 0, "tb_ref_wrap differs from ref_plain in %ld of %ld indices", bad_wrap, n_wrap);

	rng_state = seed;
	tally t2 = { .reports = STOP_AFTER }, tc = { .reports = STOP_AFTER };
	double t0 = now();
	run_2d(n, &t2);
	double t1 = now();
	print_tally("2D", &t2, t1 - t0);
	run_cube(n / 4 > 0 ? n / 4 : 1, &tc);
	double t2s = now();
	print_tally("cube", &tc, t2s - t1);
	printf("total: %ld samples compared in %.2f s, %.0f samples/s\n",
	       t2.compared + t2.range_checked + tc.compared + tc.range_checked, t2s - t0,
	       (t2.compared + t2.range_checked + tc.compared + tc.range_checked) / fmax(t2s - t0, 1e-9));
	check_section = "differential";
	CHECK(t2.mismatches == 0 && t2.range_outside == 0,
	      "2D: sample.c and ref_plain disagree (%ld exact, %ld range; seed %llu)", t2.mismatches,
	      t2.range_outside, seed);
	CHECK(tc.mismatches == 0 && tc.range_outside == 0,
	      "cube: sample.c and ref_plain disagree (%ld exact, %ld range; seed %llu)", tc.mismatches,
	      tc.range_outside, seed);
	CHECK(t2.compared > n && t2.range_checked > n, "2D: too few samples compared (%ld of %ld lookups)",
	      t2.compared, n);
	CHECK(tc.compared > n / 4, "cube: too few samples compared (%ld)", tc.compared);

	/* the planted defect must show: MIRRORED_REPEAT with mirror(a) = -a */
	check_section = "planted defect";
	tally td = { .reports = 0 };
	tb__ref_defect_wrap = 1;
	rng_state = seed ^ 0x5eedull;
	run_2d(20000, &td);
	bad_wrap = wrap_differences(false, &n_wrap);
	tb__ref_defect_wrap = 0;
	printf("planted defect (tb__ref_defect_wrap, MIRRORED_REPEAT off by one texel): %ld mismatches, %ld outside "
	       "the range in %ld lookups; %ld of %ld wrapped indices differ\n",
	       td.mismatches, td.range_outside, td.lookups, bad_wrap, n_wrap);
	CHECK(bad_wrap > 0, "the planted MIRRORED_REPEAT defect went unnoticed by the wrap comparison");
	CHECK(td.mismatches > 0, "the planted MIRRORED_REPEAT defect went unnoticed by the exact comparison");
	CHECK(td.range_outside > 0, "the planted MIRRORED_REPEAT defect went unnoticed by the range check");
	return check_summary();
}

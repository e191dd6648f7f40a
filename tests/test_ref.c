/* test_ref.c - unit tests of the CPU reference sampler (bench/ref/sample.c)
 * and of the verifier's ranges over it (bench/judge/lookup_range.c).
 *
 * Every rule of ../shared/SPEC.md against the specification's own examples
 * and hand-computed cases: wrap modes, texel fetch, NEAREST/LINEAR filtering
 * at edges, rho and its bounds, lambda, mip level selection, cube faces and
 * seamless edges, and the verifier's ranges (soundness and tightness); the
 * reference's threads follow the process's CPU affinity (bench/ref/parallel.c).
 * Standalone: exits 0 when every check passes, 1 otherwise; a failed check
 * prints what was expected and what came out, and the run goes on.
 */
#define _GNU_SOURCE /* sched_setaffinity */
#include "check.h"
#include "bench/ref/ref.h"
#include "bench/ref/kept.h"
#include "bench/ref/parallel.h"
#include <sched.h>
#include "bench/judge/lookup_range.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static bool near4(const float a[4], const float b[4], float tol)
{
	for (int k = 0; k < 4; k++)
		if (!(fabsf(a[k] - b[k]) <= tol))
			return false;
	return true;
}

/* CHECK_RGBA(what, got, want, tol): all four channels within tol. */
static bool check_rgba_at(const char *file, int line, const char *what, const float got[4], const float want[4],
			  float tol)
{
	return check_at(near4(got, want, tol), file, line,
			"%s: expected (%.5f %.5f %.5f %.5f), got (%.5f %.5f %.5f %.5f)", what, want[0], want[1],
			want[2], want[3], got[0], got[1], got[2], got[3]);
}
#define CHECK_RGBA(what, got, want, tol) check_rgba_at(__FILE__, __LINE__, (what), (got), (want), (tol))

static bool inside(const float c[4], const float lo[4], const float hi[4], float tol)
{
	for (int k = 0; k < 4; k++)
		if (!(c[k] >= lo[k] - tol && c[k] <= hi[k] + tol))
			return false;
	return true;
}

static void rgba8(uint8_t *p, int r, int g, int b, int a)
{
	p[0] = (uint8_t)r;
	p[1] = (uint8_t)g;
	p[2] = (uint8_t)b;
	p[3] = (uint8_t)a;
}

static void color8(float out[4], int r, int g, int b, int a)
{
	out[0] = r / 255.0f;
	out[1] = g / 255.0f;
	out[2] = b / 255.0f;
	out[3] = a / 255.0f;
}

static void mix4(float out[4], const float a[4], const float b[4], float f)
{
	for (int k = 0; k < 4; k++)
		out[k] = (1 - f) * a[k] + f * b[k];
}

static tb_sampler_desc sampler(tb_filter mag, tb_filter min, tb_mip_filter mip, tb_wrap ws, tb_wrap wt)
{
	return tb_sampler_desc_defaults(&(tb_sampler_desc){
		.mag_filter = mag, .min_filter = min, .mip_filter = mip, .wrap_s = ws, .wrap_t = wt });
}

/* Deterministic pseudo-random numbers (xorshift32). */
static uint32_t rng_state = 2463534242u;
static uint32_t rng(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 17;
	rng_state ^= rng_state << 5;
	return rng_state;
}
static float frand(float a, float b)
{
	return a + (b - a) * (float)(rng() & 0xffffff) / (float)0xffffff;
}

static const tb_wrap wraps[4] = { TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE, TB_WRAP_CLAMP_TO_BORDER,
				  TB_WRAP_MIRRORED_REPEAT };
static const char *wrap_names[5] = { "default", "REPEAT", "CLAMP_TO_EDGE", "CLAMP_TO_BORDER", "MIRRORED_REPEAT" };

/* --- wrap ---------------------------------------------------------------- */

static void test_wrap(void)
{
	char what[128];
	/* hand values, N = 4 */
	static const struct {
		tb_wrap mode;
		int i, n, want;
	} cases[] = {
		{ TB_WRAP_REPEAT, -1, 4, 3 },	      { TB_WRAP_REPEAT, -4, 4, 0 },
		{ TB_WRAP_REPEAT, -5, 4, 3 },	      { TB_WRAP_REPEAT, 0, 4, 0 },
		{ TB_WRAP_REPEAT, 3, 4, 3 },	      { TB_WRAP_REPEAT, 4, 4, 0 },
		{ TB_WRAP_REPEAT, 9, 4, 1 },	      { TB_WRAP_REPEAT, -1, 3, 2 },
		{ TB_WRAP_REPEAT, -4, 3, 2 },	      { TB_WRAP_REPEAT, 7, 1, 0 },
		{ TB_WRAP_CLAMP_TO_EDGE, -3, 4, 0 },  { TB_WRAP_CLAMP_TO_EDGE, -1, 4, 0 },
		{ TB_WRAP_CLAMP_TO_EDGE, 0, 4, 0 },   { TB_WRAP_CLAMP_TO_EDGE, 2, 4, 2 },
		{ TB_WRAP_CLAMP_TO_EDGE, 3, 4, 3 },   { TB_WRAP_CLAMP_TO_EDGE, 4, 4, 3 },
		{ TB_WRAP_CLAMP_TO_EDGE, 100, 4, 3 }, { TB_WRAP_CLAMP_TO_BORDER, -2, 4, -1 },
		{ TB_WRAP_CLAMP_TO_BORDER, -1, 4, -1 }, { TB_WRAP_CLAMP_TO_BORDER, 0, 4, 0 },
		{ TB_WRAP_CLAMP_TO_BORDER, 3, 4, 3 }, { TB_WRAP_CLAMP_TO_BORDER, 4, 4, -1 },
		{ TB_WRAP_CLAMP_TO_BORDER, 9, 4, -1 },
		/* MIRRORED_REPEAT, N = 3: (N-1) - mirror((i mod 6) - 3) */
		{ TB_WRAP_MIRRORED_REPEAT, -1, 3, 0 }, { TB_WRAP_MIRRORED_REPEAT, 0, 3, 0 },
		{ TB_WRAP_MIRRORED_REPEAT, 2, 3, 2 }, { TB_WRAP_MIRRORED_REPEAT, 3, 3, 2 },
		{ TB_WRAP_MIRRORED_REPEAT, 5, 3, 0 }, { TB_WRAP_MIRRORED_REPEAT, 6, 3, 0 },
		{ TB_WRAP_MIRRORED_REPEAT, -4, 3, 2 }, { TB_WRAP_MIRRORED_REPEAT, 4, 1, 0 },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		snprintf(what, sizeof what, "wrap %s(%d, N=%d)", wrap_names[cases[k].mode], cases[k].i, cases[k].n);
		CHECK_INT(what, cases[k].want, tb_ref_wrap(cases[k].mode, cases[k].i, cases[k].n));
	}
	/* MIRRORED_REPEAT, N = 4, i = -8..9, by hand from the formula:
	 * i=-1: 7-4=3 -> 3 -> 0; i=0: -4 -> 3 -> 0; i=1: -3 -> 2 -> 1; ... */
	static const int mirror4[18] = { 0, 1, 2, 3, 3, 2, 1, 0, /* -8..-1 */
					 0, 1, 2, 3, 3, 2, 1, 0, /* 0..7 */
					 0, 1 };		  /* 8, 9 */
	for (int i = -8; i <= 9; i++) {
		snprintf(what, sizeof what, "wrap MIRRORED_REPEAT(%d, N=4)", i);
		CHECK_INT(what, mirror4[i + 8], tb_ref_wrap(TB_WRAP_MIRRORED_REPEAT, i, 4));
	}
	/* -1 (border) only for CLAMP_TO_BORDER, and there exactly outside */
	for (int m = 0; m < 4; m++) {
		int bad = 0, first = 0, firstn = 0;
		for (int n = 1; n <= 5; n++)
			for (int i = -20; i <= 20; i++) {
				int w = tb_ref_wrap(wraps[m], i, n);
				bool want_border = wraps[m] == TB_WRAP_CLAMP_TO_BORDER && (i < 0 || i >= n);
				bool ok = want_border ? w == -1 : w >= 0 && w < n;
				if (!ok && bad++ == 0) {
					first = i;
					firstn = n;
				}
			}
		CHECK(bad == 0, "wrap %s: results in [0,N) (and -1 only outside for border) for i in -20..20, "
				"N 1..5: %d wrong, first i=%d N=%d", wrap_names[wraps[m]], bad, first, firstn);
	}
	/* the planted defect really changes MIRRORED_REPEAT, and nothing else */
	tb__ref_defect_wrap = 1;
	int differ = 0, other = 0;
	for (int i = -8; i < 8; i++) {
		differ += tb_ref_wrap(TB_WRAP_MIRRORED_REPEAT, i, 4) != mirror4[(i + 8) % 16];
		other += tb_ref_wrap(TB_WRAP_REPEAT, i, 4) != ((i % 4) + 4) % 4;
	}
	int d1 = tb_ref_wrap(TB_WRAP_MIRRORED_REPEAT, 1, 4);
	tb__ref_defect_wrap = 0;
	CHECK(differ >= 8, "defect wrap: MIRRORED_REPEAT differs on at least 8 of 16 indices, got %d", differ);
	CHECK_INT("defect wrap: MIRRORED_REPEAT(1, N=4) = (N-1) - 3", 0, d1);
	CHECK_INT("defect wrap: REPEAT unchanged (indices differing)", 0, other);
	CHECK_INT("defect wrap off again: MIRRORED_REPEAT(1, N=4)", 1, tb_ref_wrap(TB_WRAP_MIRRORED_REPEAT, 1, 4));
}

/* --- texel and filtering ------------------------------------------------- */

/* 2x2: (0,0) red, (1,0) green, (0,1) blue, (1,1) white with alpha 51 */
static uint8_t px2[16];
static tb_ref_image img2 = { 2, 2, px2 };
static float T00[4], T10[4], T01[4], T11[4];

static void make_2x2(void)
{
	rgba8(px2 + 0, 255, 0, 0, 255);
	rgba8(px2 + 4, 0, 255, 0, 255);
	rgba8(px2 + 8, 0, 0, 255, 255);
	rgba8(px2 + 12, 255, 255, 255, 51);
	color8(T00, 255, 0, 0, 255);
	color8(T10, 0, 255, 0, 255);
	color8(T01, 0, 0, 255, 255);
	color8(T11, 255, 255, 255, 51);
}

static void test_texel(void)
{
	float c[4], border[4] = { 0.25f, 0.5f, 0.75f, 1.0f };
	tb_sampler_desc s = sampler(0, 0, 0, TB_WRAP_CLAMP_TO_BORDER, TB_WRAP_CLAMP_TO_BORDER);
	memcpy(s.border_color, border, sizeof border);
	tb_ref_texel(&img2, &s, 1, 1, c);
	CHECK_RGBA("texel (1,1) RGBA8/255 (alpha 51 -> 0.2)", c, T11, 0);
	CHECK_NEAR("texel alpha 51/255", 0.2f, c[3], 1e-7f);
	tb_ref_texel(&img2, &s, -1, 0, c);
	CHECK_RGBA("texel (-1,0) CLAMP_TO_BORDER -> border colour", c, border, 0);
	tb_ref_texel(&img2, &s, 0, 2, c);
	CHECK_RGBA("texel (0,2) CLAMP_TO_BORDER -> border colour", c, border, 0);
	s.wrap_t = TB_WRAP_REPEAT;
	tb_ref_texel(&img2, &s, 0, 2, c);
	CHECK_RGBA("texel (0,2) wrap_t REPEAT -> (0,0)", c, T00, 0);
	tb_ref_texel(&img2, &s, 2, 2, c);
	CHECK_RGBA("texel (2,2) wrap_s BORDER, wrap_t REPEAT -> border", c, border, 0);
	s.wrap_s = TB_WRAP_REPEAT;
	tb_ref_texel(&img2, &s, -1, -1, c);
	CHECK_RGBA("texel (-1,-1) REPEAT -> (1,1)", c, T11, 0);
}

static void test_filter_2x2(void)
{
	tb_sampler_desc s = sampler(0, 0, 0, TB_WRAP_REPEAT, TB_WRAP_REPEAT);
	float c[4], want[4], a[4], b[4];
	const float *centre[4] = { T00, T10, T01, T11 };
	for (int k = 0; k < 4; k++) {
		float u = (float)(k % 2) + 0.5f, v = (float)(k / 2) + 0.5f;
		char what[96];
		tb_ref_filter_level(&img2, &s, TB_FILTER_NEAREST, u, v, c);
		snprintf(what, sizeof what, "NEAREST 2x2 at texel centre (%.1f,%.1f)", u, v);
		CHECK_RGBA(what, c, centre[k], 0);
		tb_ref_filter_level(&img2, &s, TB_FILTER_LINEAR, u, v, c);
		snprintf(what, sizeof what, "LINEAR 2x2 at texel centre (%.1f,%.1f)", u, v);
		CHECK_RGBA(what, c, centre[k], 0);
	}
	tb_ref_filter_level(&img2, &s, TB_FILTER_NEAREST, 0.999f, 0.5f, c);
	CHECK_RGBA("NEAREST 2x2 at u=0.999 -> texel 0", c, T00, 0);
	tb_ref_filter_level(&img2, &s, TB_FILTER_NEAREST, 1.0f, 0.5f, c);
	CHECK_RGBA("NEAREST 2x2 at u=1.0 (midpoint) -> texel 1", c, T10, 0);
	tb_ref_filter_level(&img2, &s, TB_FILTER_LINEAR, 1.0f, 0.5f, c);
	mix4(want, T00, T10, 0.5f);
	CHECK_RGBA("LINEAR 2x2 at (1.0,0.5): half (0,0) half (1,0)", c, want, 1e-6f);
	tb_ref_filter_level(&img2, &s, TB_FILTER_LINEAR, 0.5f, 1.0f, c);
	mix4(want, T00, T01, 0.5f);
	CHECK_RGBA("LINEAR 2x2 at (0.5,1.0): half (0,0) half (0,1)", c, want, 1e-6f);
	tb_ref_filter_level(&img2, &s, TB_FILTER_LINEAR, 1.0f, 1.0f, c);
	mix4(a, T00, T10, 0.5f);
	mix4(b, T01, T11, 0.5f);
	mix4(want, a, b, 0.5f);
	CHECK_RGBA("LINEAR 2x2 at the centre (1,1): average of the four", c, want, 1e-6f);
	tb_ref_filter_level(&img2, &s, TB_FILTER_LINEAR, 0.75f, 0.5f, c);
	mix4(want, T00, T10, 0.25f);
	CHECK_RGBA("LINEAR 2x2 at (0.75,0.5): 3/4 (0,0) + 1/4 (1,0)", c, want, 1e-6f);
	/* through sample_2d: magnification uses mag_filter */
	tb_ref_texture tex = { .type = TB_TEXTURE_2D, .levels = 1 };
	tex.image[0][0] = img2;
	s = sampler(TB_FILTER_NEAREST, TB_FILTER_LINEAR, TB_MIP_NONE, TB_WRAP_REPEAT, TB_WRAP_REPEAT);
	float st[2] = { 0.5f, 0.25f };
	tb_ref_sample_2d(&tex, &s, st, 0.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("sample_2d lambda=0 magnifies (mag NEAREST) at s=0.5 -> texel 1", c, T10, 0);
	tb_ref_sample_2d(&tex, &s, st, -2.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("sample_2d lambda=-2 magnifies (mag NEAREST)", c, T10, 0);
	tb_ref_sample_2d(&tex, &s, st, 0.01f, TB_REF_ROUND_GL, c);
	mix4(want, T00, T10, 0.5f);
	CHECK_RGBA("sample_2d lambda=0.01 minifies (min LINEAR) at s=0.5", c, want, 1e-6f);
}

/* LINEAR at the edges of a 4x1 texture, R = 0, 85, 170, 255, with each wrap */
static void test_filter_edges(void)
{
	uint8_t px[16];
	for (int i = 0; i < 4; i++)
		rgba8(px + 4 * i, 85 * i, 10, 20, 255);
	tb_ref_image img = { 4, 1, px };
	float tx[4][4], border[4] = { 1.0f, 0.5f, 0.25f, 0.0f };
	for (int i = 0; i < 4; i++)
		color8(tx[i], 85 * i, 10, 20, 255);
	float half30[4], half0b[4], half3b[4];
	mix4(half30, tx[3], tx[0], 0.5f);
	mix4(half0b, border, tx[0], 0.5f);
	mix4(half3b, tx[3], border, 0.5f);
	/* u = s * 4: s = 0 -> u - 0.5 = -0.5: quad (-1, 0), alpha 1/2 */
	static const struct {
		float u;
		int which[4]; /* per wrap: index into the expected list below */
	} cases[] = {
		{ 0.0f, { 0, 1, 2, 1 } },  /* s = 0 */
		{ 4.0f, { 0, 3, 4, 3 } },  /* s = 1 */
		{ -0.5f, { 5, 1, 6, 1 } }, /* s = -1/8: texel -1 itself */
		{ 0.5f, { 1, 1, 1, 1 } },  /* s = 1/8: centre of texel 0 */
		{ 4.5f, { 1, 3, 6, 3 } },  /* s = 9/8: texel 4 itself */
	};
	const float *expect[7] = { half30, tx[0], half0b, tx[3], half3b, tx[3], border };
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
		for (int m = 0; m < 4; m++) {
			tb_sampler_desc s = sampler(0, 0, 0, wraps[m], TB_WRAP_CLAMP_TO_EDGE);
			memcpy(s.border_color, border, sizeof border);
			float c[4];
			char what[128];
			tb_ref_filter_level(&img, &s, TB_FILTER_LINEAR, cases[k].u, 0.5f, c);
			snprintf(what, sizeof what, "LINEAR 4x1 %s at u=%.2f (s=%.3f)", wrap_names[wraps[m]], cases[k].u,
				 cases[k].u / 4);
			CHECK_RGBA(what, c, expect[cases[k].which[m]], 1e-6f);
		}
	/* MIRRORED_REPEAT at s = -1/8 is texel 0 (mirror), REPEAT is texel 3 (checked above);
	 * at s = 5/4 (u = 5.5: texel 5): REPEAT texel 1, MIRRORED texel 2 */
	tb_sampler_desc s = sampler(0, 0, 0, TB_WRAP_MIRRORED_REPEAT, TB_WRAP_CLAMP_TO_EDGE);
	float c[4];
	tb_ref_filter_level(&img, &s, TB_FILTER_LINEAR, 5.5f, 0.5f, c);
	CHECK_RGBA("LINEAR 4x1 MIRRORED_REPEAT at u=5.5 -> texel 2", c, tx[2], 1e-6f);
	s.wrap_s = TB_WRAP_REPEAT;
	tb_ref_filter_level(&img, &s, TB_FILTER_LINEAR, 5.5f, 0.5f, c);
	CHECK_RGBA("LINEAR 4x1 REPEAT at u=5.5 -> texel 1", c, tx[1], 1e-6f);
	/* with the planted defect the mirrored lookup goes wrong (texel 1 reads texel 0) */
	s.wrap_s = TB_WRAP_MIRRORED_REPEAT;
	tb_ref_filter_level(&img, &s, TB_FILTER_LINEAR, 1.5f, 0.5f, c);
	CHECK_RGBA("LINEAR 4x1 MIRRORED_REPEAT at u=1.5 -> texel 1", c, tx[1], 1e-6f);
	tb__ref_defect_wrap = 1;
	tb_ref_filter_level(&img, &s, TB_FILTER_LINEAR, 1.5f, 0.5f, c);
	tb__ref_defect_wrap = 0;
	CHECK_RGBA("defect wrap: LINEAR MIRRORED_REPEAT at u=1.5 reads texel 0 instead of 1", c, tx[0], 1e-6f);
}

/* --- rho and lambda ------------------------------------------------------ */

static void test_lod(void)
{
	float lo, hi;
	CHECK_NEAR("rho(2,0,0,2)", 2.0f, tb_ref_rho(2, 0, 0, 2), 0);
	CHECK_NEAR("lambda for rho 2", 1.0f, tb_ref_lambda(log2f(tb_ref_rho(2, 0, 0, 2)), 0, 0, 16, 0, 1000), 0);
	CHECK_NEAR("rho(3,4,0,1) = max(5, 1)", 5.0f, tb_ref_rho(3, 4, 0, 1), 1e-6f);
	CHECK_NEAR("rho(0,1,-3,-4) = max(1, 5)", 5.0f, tb_ref_rho(0, 1, -3, -4), 1e-6f);
	tb_ref_rho_bounds(2, 0, 0, 2, false, &lo, &hi);
	CHECK_NEAR("rho bounds (2,0,0,2) lo", 2.0f, lo, 0);
	CHECK_NEAR("rho bounds (2,0,0,2) hi", 2.0f, hi, 0);
	tb_ref_rho_bounds(3, 4, 0, 1, false, &lo, &hi);
	CHECK_NEAR("rho bounds (3,4,0,1) lo = max(|ux|,|vx|,|uy|,|vy|)", 4.0f, lo, 0);
	CHECK_NEAR("rho bounds (3,4,0,1) hi = max(|ux|+|vx|, |uy|+|vy|)", 7.0f, hi, 0);
	tb_ref_rho_bounds(-3, 4, 0, -1, true, &lo, &hi);
	CHECK_NEAR("rho bounds (-3,4,0,-1) vulkan hi = sqrt(2) * 7", 7.0f * sqrtf(2.0f), hi, 1e-5f);
	CHECK(lo <= tb_ref_rho(-3, 4, 0, -1) && tb_ref_rho(-3, 4, 0, -1) <= hi, "rho in its bounds: %g in [%g, %g]",
	      tb_ref_rho(-3, 4, 0, -1), lo, hi);
	/* bias: sum clamped to +-max_lod_bias, then MIN/MAX_LOD */
	CHECK_NEAR("lambda 1 + bias(3+2 -> 4)", 5.0f, tb_ref_lambda(1, 3, 2, 4, -1000, 1000), 0);
	CHECK_NEAR("lambda 1 + bias(-3-2 -> -4)", -3.0f, tb_ref_lambda(1, -3, -2, 4, -1000, 1000), 0);
	CHECK_NEAR("lambda 1 + bias 0.5 (within max)", 1.5f, tb_ref_lambda(1, 0.25f, 0.25f, 4, -1000, 1000), 0);
	CHECK_NEAR("lambda clamped to max_lod 2", 2.0f, tb_ref_lambda(5, 0, 0, 16, 0, 2), 0);
	CHECK_NEAR("lambda clamped to min_lod 1.5", 1.5f, tb_ref_lambda(0.25f, 0, 0, 16, 1.5f, 1000), 0);
	CHECK_NEAR("lambda bias then min_lod: -2 + 4 clamped ->", 3.0f, tb_ref_lambda(-2, 6, 0, 4, 3, 1000), 0);
	CHECK_NEAR("rho 0: log2 = -inf -> min_lod 0", 0.0f, tb_ref_lambda(log2f(0.0f), 0, 0, 16, 0, 1000), 0);
	CHECK_NEAR("rho 0 with min_lod 0.75", 0.75f, tb_ref_lambda(log2f(0.0f), 2, 0, 16, 0.75f, 1000), 0);
	CHECK_NEAR("rho 0 with min_lod -1000 (magnify)", -1000.0f, tb_ref_lambda(log2f(0.0f), 0, 0, 16, -1000, 1000),
	           0);
}

static void test_nearest_level(void)
{
	static const struct {
		float lambda;
		int gl, fl;
	} cases[] = {
		{ -1.0f, 0, 0 }, { 0.0f, 0, 0 }, { 0.4f, 0, 0 },  { 0.5f, 0, 1 },  { 0.6f, 1, 1 },
		{ 1.49f, 1, 1 }, { 1.5f, 1, 2 }, { 1.51f, 2, 2 }, { 2.5f, 2, 3 },  { 3.4f, 3, 3 },
		{ 3.6f, 4, 4 },	 { 4.5f, 4, 4 }, { 4.6f, 4, 4 },  { 100.0f, 4, 4 }, { 1e30f, 4, 4 },
		/* the float just below 1/2: lambda + 0.5f rounds to 1 (found by
		 * the differential test, tests/test_sample_diff.c) */
		{ 0.49999997f, 0, 0 },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		char what[96];
		snprintf(what, sizeof what, "nearest level GL lambda=%g (q=4)", cases[k].lambda);
		CHECK_INT(what, cases[k].gl, tb_ref_nearest_level(cases[k].lambda, 5, TB_REF_ROUND_GL));
		snprintf(what, sizeof what, "nearest level FLOOR lambda=%g (q=4)", cases[k].lambda);
		CHECK_INT(what, cases[k].fl, tb_ref_nearest_level(cases[k].lambda, 5, TB_REF_ROUND_FLOOR));
	}
	CHECK_INT("nearest level GL one level", 0, tb_ref_nearest_level(3.0f, 1, TB_REF_ROUND_GL));
	CHECK_INT("nearest level FLOOR one level", 0, tb_ref_nearest_level(3.0f, 1, TB_REF_ROUND_FLOOR));
}

/* --- mip selection in sample_2d ------------------------------------------ */

/* One solid colour per level of a size0 x size0 texture; level k has R = 40k,
 * G = 255 - 40k. */
typedef struct mipped {
	tb_ref_texture tex;
	uint8_t *px[TB_MAX_LEVELS];
	float col[TB_MAX_LEVELS][4];
} mipped;

static void make_solid_levels(mipped *m, int size0, int levels)
{
	memset(m, 0, sizeof *m);
	m->tex.type = TB_TEXTURE_2D;
	m->tex.levels = levels;
	for (int k = 0; k < levels; k++) {
		int n = tb_level_size(size0, k);
		m->px[k] = malloc((size_t)n * n * 4);
		for (int i = 0; i < n * n; i++)
			rgba8(m->px[k] + 4 * i, 40 * k, 255 - 40 * k, 7 * k, 255);
		color8(m->col[k], 40 * k, 255 - 40 * k, 7 * k, 255);
		m->tex.image[0][k] = (tb_ref_image){ n, n, m->px[k] };
	}
}

static void free_levels(mipped *m)
{
	for (int k = 0; k < TB_MAX_LEVELS; k++)
		free(m->px[k]);
}

static void test_sample_2d(void)
{
	mipped m;
	make_solid_levels(&m, 16, 5);
	float c[4], want[4], st[2] = { 0.3f, 0.7f };
	tb_sampler_desc s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_NEAREST, 0, 0);
	tb_ref_sample_2d(&m.tex, &s, st, 1.2f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_NEAREST lambda 1.2 -> level 1", c, m.col[1], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 1.5f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_NEAREST lambda 1.5 GL -> level 1", c, m.col[1], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 1.5f, TB_REF_ROUND_FLOOR, c);
	CHECK_RGBA("MIP_NEAREST lambda 1.5 FLOOR -> level 2", c, m.col[2], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 9.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_NEAREST lambda 9 -> level q=4", c, m.col[4], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 0.0f, TB_REF_ROUND_FLOOR, c);
	CHECK_RGBA("MIP_NEAREST lambda 0 magnifies -> level 0", c, m.col[0], 1e-6f);
	s.mip_filter = TB_MIP_LINEAR;
	tb_ref_sample_2d(&m.tex, &s, st, 2.25f, TB_REF_ROUND_GL, c);
	mix4(want, m.col[2], m.col[3], 0.25f);
	CHECK_RGBA("MIP_LINEAR lambda 2.25 -> 3/4 level 2 + 1/4 level 3", c, want, 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 3.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_LINEAR lambda 3 -> level 3", c, m.col[3], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 3.5f, TB_REF_ROUND_GL, c);
	mix4(want, m.col[3], m.col[4], 0.5f);
	CHECK_RGBA("MIP_LINEAR lambda 3.5 -> half level 3 half level 4", c, want, 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 4.7f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_LINEAR lambda 4.7 (beyond q) -> level 4", c, m.col[4], 1e-6f);
	tb_ref_sample_2d(&m.tex, &s, st, 0.5f, TB_REF_ROUND_GL, c);
	mix4(want, m.col[0], m.col[1], 0.5f);
	CHECK_RGBA("MIP_LINEAR lambda 0.5 -> half level 0 half level 1", c, want, 1e-6f);
	s.mip_filter = TB_MIP_NONE;
	tb_ref_sample_2d(&m.tex, &s, st, 3.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_NONE lambda 3 -> level 0", c, m.col[0], 1e-6f);
	/* lambda from rho with MIN_LOD: rho 1 (log2 0) and min_lod 2 minifies at level 2 */
	s.mip_filter = TB_MIP_NEAREST;
	tb_ref_sample_2d(&m.tex, &s, st, tb_ref_lambda(0, 0, 0, 16, 2, 1000), TB_REF_ROUND_GL, c);
	CHECK_RGBA("MIP_NEAREST with min_lod 2 at rho 1 -> level 2", c, m.col[2], 1e-6f);
	/* texel coordinates use each level's own size: level 1 (8x8) texel (0,0)
	 * marked; s = t = 0.1 is u = 0.8 there (texel 0), 1.6 at level 0 scale */
	uint8_t *p1 = m.px[1];
	rgba8(p1, 1, 2, 3, 4);
	float mark[4];
	color8(mark, 1, 2, 3, 4);
	s = sampler(TB_FILTER_NEAREST, TB_FILTER_NEAREST, TB_MIP_NEAREST, 0, 0);
	float st1[2] = { 0.1f, 0.1f }, st2[2] = { 0.13f, 0.1f };
	tb_ref_sample_2d(&m.tex, &s, st1, 1.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("level 1 uses its own size: s=t=0.1 -> level-1 texel (0,0)", c, mark, 0);
	tb_ref_sample_2d(&m.tex, &s, st2, 1.0f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("level 1 uses its own size: s=0.13 -> level-1 texel (1,0)", c, m.col[1], 0);
	free_levels(&m);

	/* DIGEST: an object seen at 40x40 pixels uses levels 64x64 and 32x32
	 * (a 256x256 texture: rho = 256/40, lambda = log2 6.4 = 2.678) */
	make_solid_levels(&m, 256, 9);
	float rho = tb_ref_rho(256.0f / 40.0f, 0, 0, 256.0f / 40.0f);
	float lambda = tb_ref_lambda(log2f(rho), 0, 0, 16, 0, 1000);
	CHECK(lambda > 2.0f && lambda < 3.0f, "DIGEST 40x40: lambda in (2,3), got %g", lambda);
	CHECK_INT("DIGEST 40x40: level d1 size", 64, m.tex.image[0][(int)floorf(lambda)].width);
	CHECK_INT("DIGEST 40x40: level d2 size", 32, m.tex.image[0][(int)floorf(lambda) + 1].width);
	s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_LINEAR, 0, 0);
	tb_ref_sample_2d(&m.tex, &s, st, lambda, TB_REF_ROUND_GL, c);
	mix4(want, m.col[2], m.col[3], lambda - 2.0f);
	CHECK_RGBA("DIGEST 40x40: LINEAR_MIPMAP_LINEAR blends levels 2 (64) and 3 (32)", c, want, 1e-5f);
	free_levels(&m);
}

/* --- cube maps ----------------------------------------------------------- */

static void test_cube_face(void)
{
	float s, t;
	const float r[3] = { 0.287f, -0.944f, 0.164f };
	int f = tb_ref_cube_face(r, &s, &t);
	CHECK_INT("SPEC cube example (0.287,-0.944,0.164): face -Y", 3, f);
	CHECK_NEAR("SPEC cube example s", 0.6520f, s, 1e-3f);
	CHECK_NEAR("SPEC cube example t", 0.4131f, t, 1e-3f);
	static const struct {
		float r[3];
		int face;
		float s, t;
	} cases[] = {
		{ { 1, 0, 0 }, 0, 0.5f, 0.5f },	     { { -1, 0, 0 }, 1, 0.5f, 0.5f },
		{ { 0, 1, 0 }, 2, 0.5f, 0.5f },	     { { 0, -1, 0 }, 3, 0.5f, 0.5f },
		{ { 0, 0, 1 }, 4, 0.5f, 0.5f },	     { { 0, 0, -1 }, 5, 0.5f, 0.5f },
		/* Table 8.19 by hand: +X sc=-rz tc=-ry: (1,0.5,0.25) -> s=(1-0.25)/2, t=(1-0.5)/2 */
		{ { 1, 0.5f, 0.25f }, 0, 0.375f, 0.25f },
		{ { -2, 0.5f, 1 }, 1, 0.75f, 0.375f },  /* -X sc=rz tc=-ry, |ma|=2 */
		{ { 0.5f, 2, -1 }, 2, 0.625f, 0.25f },  /* +Y sc=rx tc=rz */
		{ { 0.5f, -2, -1 }, 3, 0.625f, 0.75f }, /* -Y sc=rx tc=-rz */
		{ { -1, 1, 4 }, 4, 0.375f, 0.375f },    /* +Z sc=rx tc=-ry */
		{ { -1, 1, -4 }, 5, 0.625f, 0.375f },   /* -Z sc=-rx tc=-ry */
		/* ties: z over y over x */
		{ { 1, 1, 1 }, 4, 1.0f, 0.0f },	     { { -1, -1, -1 }, 5, 1.0f, 1.0f },
		{ { 1, 0, -1 }, 5, 0.0f, 0.5f },     { { 0, -1, 1 }, 4, 0.5f, 1.0f },
		{ { 1, 1, 0 }, 2, 1.0f, 0.5f },	     { { -1, -1, 0.5f }, 3, 0.0f, 0.25f },
		{ { -2, 2, 1 }, 2, 0.0f, 0.75f },
	};
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		char what[128];
		f = tb_ref_cube_face(cases[k].r, &s, &t);
		snprintf(what, sizeof what, "cube face of (%g,%g,%g)", cases[k].r[0], cases[k].r[1], cases[k].r[2]);
		if (CHECK_INT(what, cases[k].face, f)) {
			snprintf(what, sizeof what, "cube s of (%g,%g,%g)", cases[k].r[0], cases[k].r[1], cases[k].r[2]);
			CHECK_NEAR(what, cases[k].s, s, 1e-6f);
			snprintf(what, sizeof what, "cube t of (%g,%g,%g)", cases[k].r[0], cases[k].r[1], cases[k].r[2]);
			CHECK_NEAR(what, cases[k].t, t, 1e-6f);
		}
	}
}

/* A cube whose texels encode face and position: (40 f + 5, 50 i + 10, 50 j + 10, 255). */
#define CUBE_N 4
static uint8_t cube_px[6][CUBE_N * CUBE_N * 4];

static tb_ref_texture make_id_cube(int n)
{
	tb_ref_texture tex = { .type = TB_TEXTURE_CUBE, .levels = 1 };
	for (int f = 0; f < 6; f++) {
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++)
				rgba8(cube_px[f] + 4 * (j * n + i), 40 * f + 5, 50 * i + 10, 50 * j + 10, 255);
		tex.image[f][0] = (tb_ref_image){ n, n, cube_px[f] };
	}
	return tex;
}

/* Hand-derived neighbours of the texel one past each edge (Table 8.19
 * inverted: the centre direction of texel (i,j) of face f, re-projected).
 * With c(i) = (i + 1/2)/N*2 - 1 and c(N-1-i) = -c(i); for face +X
 * r = (1, -tc, -sc): i = -1 gives rz > 1, face +Z, sc = rx/rz -> 1 (i' = N-1),
 * tc = -ry = c(j) (j' = j); and so on for the 24 edges. Each entry gives the
 * neighbour face and its (i', j') as functions of the running index k along
 * the edge: 0 -> 0, 1 -> N-1, 2 -> k, 3 -> N-1-k. */
static const struct {
	int face, edge; /* edge: 0 i=-1, 1 i=N, 2 j=-1, 3 j=N */
	int nface, ni, nj;
} cube_edges[24] = {
	{ 0, 0, 4, 1, 2 }, { 0, 1, 5, 0, 2 }, { 0, 2, 2, 1, 3 }, { 0, 3, 3, 1, 2 },
	{ 1, 0, 5, 1, 2 }, { 1, 1, 4, 0, 2 }, { 1, 2, 2, 0, 2 }, { 1, 3, 3, 0, 3 },
	{ 2, 0, 1, 2, 0 }, { 2, 1, 0, 3, 0 }, { 2, 2, 5, 3, 0 }, { 2, 3, 4, 2, 0 },
	{ 3, 0, 1, 3, 1 }, { 3, 1, 0, 2, 1 }, { 3, 2, 4, 2, 1 }, { 3, 3, 5, 3, 1 },
	{ 4, 0, 1, 1, 2 }, { 4, 1, 0, 0, 2 }, { 4, 2, 2, 2, 1 }, { 4, 3, 3, 2, 0 },
	{ 5, 0, 0, 1, 2 }, { 5, 1, 1, 0, 2 }, { 5, 2, 2, 3, 0 }, { 5, 3, 3, 3, 1 },
};

static int edge_index(int code, int k, int n)
{
	return code == 0 ? 0 : code == 1 ? n - 1 : code == 2 ? k : n - 1 - k;
}

static void test_cube_seamless(void)
{
	for (int n = 3; n <= CUBE_N; n++) {
		tb_ref_texture tex = make_id_cube(n);
		for (int e = 0; e < 24; e++) {
			int bad = 0;
			char detail[160] = "";
			for (int k = 0; k < n; k++) {
				int ed = cube_edges[e].edge;
				int i = ed == 0 ? -1 : ed == 1 ? n : k, j = ed == 2 ? -1 : ed == 3 ? n : k;
				int ni = edge_index(cube_edges[e].ni, k, n), nj = edge_index(cube_edges[e].nj, k, n);
				float c[4], want[4];
				color8(want, 40 * cube_edges[e].nface + 5, 50 * ni + 10, 50 * nj + 10, 255);
				tb_ref_cube_texel_seamless(&tex, cube_edges[e].face, 0, i, j, c);
				if (!near4(c, want, 0) && bad++ == 0)
					snprintf(detail, sizeof detail,
						 "texel (%d,%d): expected face %d (%d,%d), got face %.0f (%.0f,%.0f)", i, j,
						 cube_edges[e].nface, ni, nj, (c[0] * 255 - 5) / 40, (c[1] * 255 - 10) / 50,
						 (c[2] * 255 - 10) / 50);
			}
			static const char *edge_names[4] = { "i=-1", "i=N", "j=-1", "j=N" };
			CHECK(bad == 0, "seamless N=%d face %d edge %s: %d of %d texels wrong; %s", n, cube_edges[e].face,
			      edge_names[cube_edges[e].edge], bad, n, detail);
		}
		/* in-range texels read the face itself */
		float c[4], want[4];
		tb_ref_cube_texel_seamless(&tex, 3, 0, 1, 2, c);
		color8(want, 40 * 3 + 5, 60, 110, 255);
		CHECK_RGBA("seamless in-range texel (-Y, 1, 2)", c, want, 0);
		/* corner (-1,-1) of +Z: the average of +Z (0,0), -X (N-1,0), +Y (0,N-1) */
		float a[4], b[4], d[4];
		color8(a, 40 * 4 + 5, 10, 10, 255);
		color8(b, 40 * 1 + 5, 50 * (n - 1) + 10, 10, 255);
		color8(d, 40 * 2 + 5, 10, 50 * (n - 1) + 10, 255);
		for (int k = 0; k < 4; k++)
			want[k] = (a[k] + b[k] + d[k]) / 3;
		tb_ref_cube_texel_seamless(&tex, 4, 0, -1, -1, c);
		CHECK_RGBA("seamless corner (-1,-1) of +Z: average of its three texels", c, want, 1e-6f);
	}

	/* three equal neighbours at a corner give that value, exactly */
	tb_ref_texture tex = make_id_cube(CUBE_N);
	const int n = CUBE_N;
	rgba8(cube_px[4] + 0, 77, 133, 201, 99);				/* +Z (0,0) */
	rgba8(cube_px[1] + 4 * (n - 1), 77, 133, 201, 99);			/* -X (N-1,0) */
	rgba8(cube_px[2] + 4 * ((n - 1) * n), 77, 133, 201, 99);		/* +Y (0,N-1) */
	float eq[4], c[4];
	color8(eq, 77, 133, 201, 99);
	tb_ref_cube_texel_seamless(&tex, 4, 0, -1, -1, c);
	CHECK_RGBA("seamless corner of +Z with three equal texels", c, eq, 0);
	tb_ref_cube_texel_seamless(&tex, 1, 0, n, -1, c);
	CHECK_RGBA("seamless corner (N,-1) of -X, same corner", c, eq, 0);
	tb_ref_cube_texel_seamless(&tex, 2, 0, -1, n, c);
	CHECK_RGBA("seamless corner (-1,N) of +Y, same corner", c, eq, 0);
	/* sampling at the corner direction (-1,1,1): face +Z, u = v = 0 */
	tb_sampler_desc s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_NONE, 0, 0);
	s.seamless_cube = true;
	const float corner[3] = { -1, 1, 1 };
	tb_ref_sample_cube(&tex, &s, corner, 0, TB_REF_ROUND_GL, c);
	CHECK_RGBA("seamless LINEAR at the corner (-1,1,1) of three equal texels", c, eq, 0);
}

/* Solid faces: LINEAR near an edge blends across it only when seamless. */
static void test_cube_sample(void)
{
	static uint8_t px[6][2][4 * 4 * 4];
	tb_ref_texture tex = { .type = TB_TEXTURE_CUBE, .levels = 2 };
	float col[6][2][4];
	for (int f = 0; f < 6; f++)
		for (int l = 0; l < 2; l++) {
			int n = 4 >> l;
			for (int i = 0; i < n * n; i++)
				rgba8(px[f][l] + 4 * i, 40 * f, 100 * l, 255 - 40 * f, 255);
			color8(col[f][l], 40 * f, 100 * l, 255 - 40 * f, 255);
			tex.image[f][l] = (tb_ref_image){ n, n, px[f][l] };
		}
	tb_sampler_desc s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_NONE, TB_WRAP_REPEAT, TB_WRAP_REPEAT);
	float c[4], want[4];
	/* +Z at its left edge, s = 0, t = 0.5: u = 0 -> half +Z, half -X */
	const float r[3] = { -1, 0, 1.0001f };
	tb_ref_sample_cube(&tex, &s, r, 0, TB_REF_ROUND_GL, c);
	CHECK_RGBA("cube LINEAR at +Z edge, not seamless: own face (clamp to edge, not REPEAT)", c, col[4][0], 1e-6f);
	s.seamless_cube = true;
	tb_ref_sample_cube(&tex, &s, r, 0, TB_REF_ROUND_GL, c);
	mix4(want, col[1][0], col[4][0], 0.5f);
	CHECK_RGBA("cube LINEAR at +Z edge, seamless: half -X half +Z", c, want, 1e-3f);
	s.mag_filter = TB_FILTER_NEAREST;
	tb_ref_sample_cube(&tex, &s, r, 0, TB_REF_ROUND_GL, c);
	CHECK_RGBA("cube NEAREST at +Z edge, seamless: clamp to edge (own face)", c, col[4][0], 0);
	s.mag_filter = TB_FILTER_LINEAR;
	s.mip_filter = TB_MIP_LINEAR;
	const float rc[3] = { 0.1f, 0.2f, -1 };
	tb_ref_sample_cube(&tex, &s, rc, 0.25f, TB_REF_ROUND_GL, c);
	mix4(want, col[5][0], col[5][1], 0.25f);
	CHECK_RGBA("cube MIP_LINEAR lambda 0.25 on -Z: 3/4 level 0 + 1/4 level 1", c, want, 1e-6f);
	s.mip_filter = TB_MIP_NEAREST;
	tb_ref_sample_cube(&tex, &s, rc, 0.7f, TB_REF_ROUND_GL, c);
	CHECK_RGBA("cube MIP_NEAREST lambda 0.7 on -Z: level 1", c, col[5][1], 1e-6f);
}

/* --- ranges -------------------------------------------------------------- */

static void test_level_range(void)
{
	uint8_t px[16];
	int r8[4] = { 10, 200, 60, 255 };
	for (int i = 0; i < 4; i++)
		rgba8(px + 4 * i, r8[i], 0, 0, 255);
	tb_ref_image img = { 4, 1, px };
	tb_sampler_desc s = sampler(0, 0, 0, TB_WRAP_REPEAT, TB_WRAP_REPEAT);
	float lo[4], hi[4];
	/* NEAREST straddling the boundary of texels 0 and 1: exactly those two */
	tb_ref_level_range(&img, &s, TB_FILTER_NEAREST, 0.9f, 1.1f, 0.5f, 0.5f, lo, hi);
	CHECK_NEAR("NEAREST range u in [0.9,1.1]: lo = texel 0", 10 / 255.0f, lo[0], 0);
	CHECK_NEAR("NEAREST range u in [0.9,1.1]: hi = texel 1 (not texel 3)", 200 / 255.0f, hi[0], 0);
	tb_ref_level_range(&img, &s, TB_FILTER_NEAREST, 2.5f, 2.5f, 0.5f, 0.5f, lo, hi);
	CHECK(lo[0] == hi[0] && lo[0] == 60 / 255.0f, "NEAREST range of a point: exactly texel 2, got [%g,%g]",
	      lo[0], hi[0]);
	/* REPEAT across the edge: u in [-0.2, 0.2] -> texels 3 and 0 */
	tb_ref_level_range(&img, &s, TB_FILTER_NEAREST, -0.2f, 0.2f, 0.5f, 0.5f, lo, hi);
	CHECK(lo[0] == 10 / 255.0f && hi[0] == 1.0f, "NEAREST REPEAT range u in [-0.2,0.2]: texels 0 and 3, got [%g,%g]",
	      lo[0], hi[0]);
	/* LINEAR, R = 0,255,0,255: u in [1, 1.5] -> quad 0 alpha [0.5, 1], quad 1 alpha 0: [0.5, 1] */
	uint8_t px2b[16];
	for (int i = 0; i < 4; i++)
		rgba8(px2b + 4 * i, i % 2 ? 255 : 0, 0, 0, 255);
	tb_ref_image alt = { 4, 1, px2b };
	tb_ref_level_range(&alt, &s, TB_FILTER_LINEAR, 1.0f, 1.5f, 0.5f, 0.5f, lo, hi);
	CHECK_NEAR("LINEAR range u in [1,1.5] lo", 0.5f, lo[0], 1e-6f);
	CHECK_NEAR("LINEAR range u in [1,1.5] hi", 1.0f, hi[0], 1e-6f);
	tb_ref_level_range(&alt, &s, TB_FILTER_LINEAR, 0.75f, 0.75f, 0.5f, 0.5f, lo, hi);
	CHECK(lo[0] == hi[0] && fabsf(lo[0] - 0.25f) < 1e-6f, "LINEAR range of a point u=0.75: 0.25, got [%g,%g]",
	      lo[0], hi[0]);
	/* CLAMP_TO_BORDER (border R = 0) at the edge: u in [0, 0.5] -> quad -1
	 * alpha [0.5, 1] (border..texel 0) and quad 0 alpha 0: [5, 10]/255 */
	s.wrap_s = TB_WRAP_CLAMP_TO_BORDER;
	tb_ref_level_range(&img, &s, TB_FILTER_LINEAR, 0.0f, 0.5f, 0.5f, 0.5f, lo, hi);
	CHECK_NEAR("LINEAR BORDER range u in [0,0.5] lo", 5 / 255.0f, lo[0], 1e-6f);
	CHECK_NEAR("LINEAR BORDER range u in [0,0.5] hi", 10 / 255.0f, hi[0], 1e-6f);
	CHECK_NEAR("LINEAR BORDER range alpha lo (border alpha 0, half)", 0.5f, lo[3], 1e-6f);
	/* huge intervals stay sound and cheap */
	s.wrap_s = TB_WRAP_CLAMP_TO_EDGE;
	tb_ref_level_range(&img, &s, TB_FILTER_LINEAR, -1e9f, 0.5f, 0.5f, 0.5f, lo, hi);
	CHECK(lo[0] == 10 / 255.0f && hi[0] == 10 / 255.0f,
	      "LINEAR CLAMP_TO_EDGE range u in [-1e9, 0.5]: only texel 0, got [%g,%g]", lo[0], hi[0]);
	/* wide intervals (more than one strip of 32 columns): R = 4 i on 64x2,
	 * G marks texel 40 only */
	static uint8_t wide[64 * 2 * 4];
	for (int j = 0; j < 2; j++)
		for (int i = 0; i < 64; i++)
			rgba8(wide + 4 * (j * 64 + i), 4 * i, i == 40 && j == 1 ? 255 : 0, 0, 255);
	tb_ref_image wimg = { 64, 2, wide };
	s.wrap_t = TB_WRAP_CLAMP_TO_EDGE;
	tb_ref_level_range(&wimg, &s, TB_FILTER_LINEAR, 3.2f, 50.7f, 0.5f, 0.5f, lo, hi);
	CHECK_NEAR("LINEAR range u in [3.2,50.7] lo = lerp(T2,T3,0.7)", 10.8f / 255, lo[0], 1e-5f);
	CHECK_NEAR("LINEAR range u in [3.2,50.7] hi = lerp(T50,T51,0.2)", 200.8f / 255, hi[0], 1e-5f);
	tb_ref_level_range(&wimg, &s, TB_FILTER_NEAREST, 3.2f, 50.7f, 0.5f, 1.5f, lo, hi);
	CHECK(lo[0] == 12 / 255.0f && hi[0] == 200 / 255.0f && hi[1] == 1.0f && lo[1] == 0.0f,
	      "NEAREST range u in [3.2,50.7] x rows 0..1: R [12,200]/255 and the marked texel 40, got R [%g,%g] G "
	      "[%g,%g]", lo[0] * 255, hi[0] * 255, lo[1], hi[1]);
	/* NEAREST over 58 columns of random texels equals the brute-force min/max */
	for (int i = 0; i < 64 * 2 * 4; i++)
		wide[i] = (uint8_t)(rng() & 255);
	s.wrap_s = TB_WRAP_REPEAT;
	tb_ref_level_range(&wimg, &s, TB_FILTER_NEAREST, -20.3f, 37.9f, 0.2f, 1.9f, lo, hi);
	float blo[4] = { 1, 1, 1, 1 }, bhi[4] = { 0, 0, 0, 0 };
	for (int j = 0; j < 2; j++)
		for (int i = -21; i <= 37; i++)
			for (int k = 0; k < 4; k++) {
				float v = wide[4 * (j * 64 + ((i + 64) % 64)) + k] / 255.0f;
				blo[k] = v < blo[k] ? v : blo[k];
				bhi[k] = v > bhi[k] ? v : bhi[k];
			}
	CHECK(near4(lo, blo, 0) && near4(hi, bhi, 0),
	      "NEAREST REPEAT range u in [-20.3,37.9] (two strips) equals brute force: lo (%g %g %g %g) want (%g %g "
	      "%g %g), hi (%g %g %g %g) want (%g %g %g %g)",
	      lo[0], lo[1], lo[2], lo[3], blo[0], blo[1], blo[2], blo[3], hi[0], hi[1], hi[2], hi[3], bhi[0], bhi[1],
	      bhi[2], bhi[3]);
	/* every column of a wide interval is visited: mark one at a time */
	int missed = 0, first_missed = 0;
	for (int mk = -21; mk <= 37; mk++) {
		memset(wide, 100, sizeof wide);
		wide[4 * (64 + (mk + 64) % 64)] = 200;
		tb_ref_level_range(&wimg, &s, TB_FILTER_NEAREST, -20.3f, 37.9f, 0.2f, 1.9f, lo, hi);
		if (hi[0] != 200 / 255.0f && missed++ == 0)
			first_missed = mk;
		/* LINEAR: quads -21..37, the first with alpha in [0.7, 1]: texel
		 * -21 gets at most 0.3 of the weight (0.3 * 200 + 0.7 * 100) */
		tb_ref_level_range(&wimg, &s, TB_FILTER_LINEAR, -20.3f + 0.5f, 37.9f + 0.5f, 0.7f, 1.9f, lo, hi);
		if (fabsf(hi[0] - (mk == -21 ? 130 : 200) / 255.0f) > 1e-5f && missed++ == 0)
			first_missed = mk;
	}
	CHECK(missed == 0, "wide NEAREST/LINEAR ranges visit every column: %d misses, first column %d", missed,
	      first_missed);
	/* beyond the direct-visit cap on a large level: still exact */
	static uint8_t big[128 * 64 * 4];
	memset(big, 100, sizeof big);
	tb_ref_image bimg = { 128, 64, big };
	tb_ref_level_range(&bimg, &s, TB_FILTER_LINEAR, 0.0f, 100.0f, 0.0f, 60.0f, lo, hi);
	CHECK(lo[0] == 100 / 255.0f && hi[0] == 100 / 255.0f, "LINEAR range of 100x60 texels on a flat 128x64 level "
								"is that level's colour, got [%g,%g]", lo[0], hi[0]);
	s.wrap_s = TB_WRAP_MIRRORED_REPEAT;
	tb_ref_level_range(&img, &s, TB_FILTER_LINEAR, -1e9f, 1e9f, -1e9f, 1e9f, lo, hi);
	CHECK(lo[0] <= 10 / 255.0f && hi[0] >= 1.0f, "LINEAR MIRRORED range of a huge interval covers all, got [%g,%g]",
	      lo[0], hi[0]);
}

/* The range of every result over a footprint, by the definition: every quad
 * (or texel) the unwrapped interval meets, each at its weight corners. */
static void brute_range(const tb_ref_image *img, const tb_sampler_desc *s, tb_filter f, float u0, float u1, float v0,
			float v1, float lo[4], float hi[4])
{
	for (int k = 0; k < 4; k++) {
		lo[k] = INFINITY;
		hi[k] = -INFINITY;
	}
	bool lin = f == TB_FILTER_LINEAR;
	float x0 = lin ? u0 - 0.5f : u0, x1 = lin ? u1 - 0.5f : u1, y0 = lin ? v0 - 0.5f : v0, y1 = lin ? v1 - 0.5f : v1;
	int ia = (int)floorf(x0), ib = (int)floorf(x1), ja = (int)floorf(y0), jb = (int)floorf(y1);
	for (int j = ja; j <= jb; j++)
		for (int i = ia; i <= ib; i++) {
			float t[4][4], r[4];
			tb_ref_texel(img, s, i, j, t[0]);
			if (!lin) {
				for (int k = 0; k < 4; k++) {
					lo[k] = fminf(lo[k], t[0][k]);
					hi[k] = fmaxf(hi[k], t[0][k]);
				}
				continue;
			}
			tb_ref_texel(img, s, i + 1, j, t[1]);
			tb_ref_texel(img, s, i, j + 1, t[2]);
			tb_ref_texel(img, s, i + 1, j + 1, t[3]);
			float a[2] = { i == ia ? x0 - floorf(x0) : 0, i == ib ? x1 - floorf(x1) : 1 };
			float b[2] = { j == ja ? y0 - floorf(y0) : 0, j == jb ? y1 - floorf(y1) : 1 };
			for (int n = 0; n < 4; n++) {
				float wa = a[n & 1], wb = b[n >> 1];
				for (int k = 0; k < 4; k++) {
					float top = t[0][k] + wa * (t[1][k] - t[0][k]), bot = t[2][k] + wa * (t[3][k] - t[2][k]);
					r[k] = top + wb * (bot - top);
					lo[k] = fminf(lo[k], r[k]);
					hi[k] = fmaxf(hi[k], r[k]);
				}
			}
		}
}

/* Footprints too large to visit quad by quad are exact too (the range was
 * once the whole level's there): a lone bright texel outside a 110x85-quad
 * footprint of a 256x128 level stays out, and random large footprints on
 * every wrap give the brute-force range, with and without the pyramid. */
static void test_large_range(void)
{
	check_section = "large footprints";
	enum { BW = 256, BH = 128 };
	static uint8_t px[BW * BH * 4];
	memset(px, 100, sizeof px);
	memset(&px[(100 * BW + 200) * 4], 255, 4);
	tb_ref_texture tex = { .type = TB_TEXTURE_2D, .levels = 1 };
	tex.image[0][0] = (tb_ref_image){ BW, BH, px };
	tb_sampler_desc s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_NONE, TB_WRAP_REPEAT, TB_WRAP_REPEAT);
	float lo[4], hi[4], blo[4], bhi[4];
	tb_ref_lookup_range(&tex, &s, 10.5f / BW, 120.5f / BW, 5.5f / BH, 90.5f / BH, -1, -1, lo, hi);
	CHECK(hi[0] == 100 / 255.0f, "a texel outside a large footprint is not in its range: max red %g", hi[0] * 255);
	tb_ref_lookup_range(&tex, &s, 150.5f / BW, 220.5f / BW, 50.5f / BH, 110.5f / BH, -1, -1, lo, hi);
	CHECK(hi[0] == 1.0f && lo[0] == 100 / 255.0f, "a texel inside it is: [%g, %g]", lo[0] * 255, hi[0] * 255);
	tb_ref_minmax *mm = tb_ref_minmax_build(&tex.image[0][0]);
	tex.minmax[0][0] = mm;
	tb_ref_lookup_range(&tex, &s, 10.5f / BW, 120.5f / BW, 5.5f / BH, 90.5f / BH, -1, -1, lo, hi);
	CHECK(mm && hi[0] == 100 / 255.0f, "the same through the pyramid: max red %g", hi[0] * 255);
	tb_ref_minmax_free(mm);

	static const int sizes[][2] = { { 37, 23 }, { 64, 64 }, { 100, 60 }, { 1, 50 }, { 45, 2 } };
	int mismatches = 0;
	for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
		int w = sizes[z][0], h = sizes[z][1];
		uint8_t *img = malloc((size_t)w * h * 4);
		for (int i = 0; i < w * h * 4; i++)
			img[i] = (uint8_t)(rng() & 255);
		tb_ref_texture t = { .type = TB_TEXTURE_2D, .levels = 1 };
		t.image[0][0] = (tb_ref_image){ w, h, img };
		tb_ref_minmax *m = tb_ref_minmax_build(&t.image[0][0]);
		for (int trial = 0; trial < 240; trial++) {
			tb_wrap ws = wraps[trial % 4], wt = wraps[(trial / 4) % 4];
			tb_filter f = (trial / 16) % 2 ? TB_FILTER_LINEAR : TB_FILTER_NEAREST;
			tb_sampler_desc sd = sampler(f, f, TB_MIP_NONE, ws, wt);
			sd.border_color[0] = 0.5f;
			sd.border_color[3] = 1.0f;
			float u0 = (float)(rng() % 4000) / 20.0f - 100.0f, v0 = (float)(rng() % 4000) / 20.0f - 100.0f;
			float u1 = u0 + 33.0f + (float)(rng() % 3000) / 20.0f, v1 = v0 + 33.0f + (float)(rng() % 3000) / 20.0f;
			t.minmax[0][0] = trial % 2 ? m : NULL;
			tb_ref_lookup_range(&t, &sd, u0 / (float)w, u1 / (float)w, v0 / (float)h, v1 / (float)h, -1, -1, lo, hi);
			brute_range(&t.image[0][0], &sd, f, u0 / (float)w * (float)w, u1 / (float)w * (float)w,
				    v0 / (float)h * (float)h, v1 / (float)h * (float)h, blo, bhi);
			bool same = true;
			for (int k = 0; k < 4; k++)
				same &= fabsf(lo[k] - blo[k]) < 1e-6f && fabsf(hi[k] - bhi[k]) < 1e-6f;
			if (!same && mismatches++ < 3)
				CHECK(false, "%dx%d wraps %d/%d %s u [%g,%g] v [%g,%g]%s: red [%g,%g], brute force [%g,%g]", w,
				      h, ws, wt, f ? "LINEAR" : "NEAREST", u0, u1, v0, v1, trial % 2 ? " (pyramid)" : "",
				      lo[0] * 255, hi[0] * 255, blo[0] * 255, bhi[0] * 255);
		}
		tb_ref_minmax_free(m);
		free(img);
	}
	CHECK(mismatches == 0, "large footprints equal the brute-force range: %d mismatches in %d", mismatches,
	      (int)(sizeof sizes / sizeof sizes[0]) * 240);
	check_section = NULL;
}

/* Soundness: every sample at a point of the interval lies in the range, and
 * the degenerate interval's range is the sample itself. */
static void test_range_contains_samples(void)
{
	enum { W = 5, H = 3 };
	uint8_t px[W * H * 4];
	for (int i = 0; i < W * H * 4; i++)
		px[i] = (uint8_t)(rng() & 255);
	tb_ref_image img = { W, H, px };
	for (int f = 0; f < 2; f++)
		for (int m = 0; m < 4; m++) {
			tb_filter filter = f ? TB_FILTER_LINEAR : TB_FILTER_NEAREST;
			tb_sampler_desc s = sampler(filter, filter, TB_MIP_NONE, wraps[m], wraps[(m + 1) % 4]);
			s.border_color[0] = 0.3f;
			s.border_color[3] = 1.0f;
			int bad_point = 0, bad_box = 0, not_exact = 0;
			for (int n = 0; n < 4000; n++) {
				float u0 = frand(-12, 17), v0 = frand(-8, 11);
				float u1 = u0 + frand(0, n % 4 == 0 ? 6.0f : 0.8f), v1 = v0 + frand(0, 0.8f);
				float lo[4], hi[4], c[4];
				tb_ref_filter_level(&img, &s, filter, u0, v0, c);
				tb_ref_level_range(&img, &s, filter, u0, u0, v0, v0, lo, hi);
				bad_point += !inside(c, lo, hi, 0);
				not_exact += !near4(lo, hi, 0);
				tb_ref_level_range(&img, &s, filter, u0, u1, v0, v1, lo, hi);
				for (int p = 0; p < 8; p++) {
					tb_ref_filter_level(&img, &s, filter, frand(u0, u1), frand(v0, v1), c);
					bad_box += !inside(c, lo, hi, 1e-6f);
				}
			}
			const char *fn = f ? "LINEAR" : "NEAREST";
			CHECK(bad_point == 0, "level range %s %s: exact sample in its degenerate range, %d misses", fn,
			      wrap_names[wraps[m]], bad_point);
			CHECK(not_exact == 0, "level range %s %s: degenerate range is one value, %d wider", fn,
			      wrap_names[wraps[m]], not_exact);
			CHECK(bad_box == 0, "level range %s %s: 32000 samples inside intervals in the range, %d misses", fn,
			      wrap_names[wraps[m]], bad_box);
		}
}

static void test_lookup_range(void)
{
	mipped m;
	make_solid_levels(&m, 16, 5);
	float lo[4], hi[4];
	/* MIP_NEAREST, lambda in [1.3, 1.7]: GL rounding picks 1 then 2 */
	tb_sampler_desc s = sampler(TB_FILTER_NEAREST, TB_FILTER_NEAREST, TB_MIP_NEAREST, 0, 0);
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, 1.3f, 1.7f, lo, hi);
	CHECK(inside(m.col[1], lo, hi, 0) && inside(m.col[2], lo, hi, 0) && !inside(m.col[0], lo, hi, 0) &&
		      !inside(m.col[3], lo, hi, 0),
	      "lookup range MIP_NEAREST lambda [1.3,1.7]: levels 1 and 2 only, R [%g,%g]", lo[0], hi[0]);
	/* lambda [0.45, 0.55]: GL gives 0, FLOOR gives 1 at 0.5: both allowed */
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, 0.45f, 0.55f, lo, hi);
	CHECK(inside(m.col[0], lo, hi, 0) && inside(m.col[1], lo, hi, 0) && !inside(m.col[2], lo, hi, 0),
	      "lookup range MIP_NEAREST lambda [0.45,0.55]: levels 0 and 1 (both roundings), R [%g,%g]", lo[0], hi[0]);
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, 0.55f, 0.55f, lo, hi);
	CHECK(inside(m.col[1], lo, hi, 0) && !inside(m.col[0], lo, hi, 0),
	      "lookup range MIP_NEAREST lambda 0.55: level 1 only, R [%g,%g]", lo[0], hi[0]);
	/* MIP_LINEAR, lambda [0.8, 1.2]: R 0..40..80 -> blends 32..40 and 40..48 */
	s.mip_filter = TB_MIP_LINEAR;
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, 0.8f, 1.2f, lo, hi);
	CHECK_NEAR("lookup range MIP_LINEAR lambda [0.8,1.2]: R lo = 0.2 L0 + 0.8 L1", 32 / 255.0f, lo[0], 1e-5f);
	CHECK_NEAR("lookup range MIP_LINEAR lambda [0.8,1.2]: R hi = 0.8 L1 + 0.2 L2", 48 / 255.0f, hi[0], 1e-5f);
	CHECK(inside(m.col[1], lo, hi, 0), "lookup range MIP_LINEAR lambda [0.8,1.2] contains level 1");
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, 3.5f, 50.0f, lo, hi);
	CHECK_NEAR("lookup range MIP_LINEAR lambda [3.5,50]: R lo (half L3 half L4)", 140 / 255.0f, lo[0], 1e-5f);
	CHECK_NEAR("lookup range MIP_LINEAR lambda [3.5,50]: R hi (L4)", 160 / 255.0f, hi[0], 1e-6f);
	/* magnification and minification together: mag NEAREST level 0,
	 * min MIP_NEAREST up to level 1 */
	s = sampler(TB_FILTER_NEAREST, TB_FILTER_LINEAR, TB_MIP_NEAREST, 0, 0);
	tb_ref_lookup_range(&m.tex, &s, 0.3f, 0.3f, 0.6f, 0.6f, -0.5f, 0.6f, lo, hi);
	CHECK(inside(m.col[0], lo, hi, 0) && inside(m.col[1], lo, hi, 0) && !inside(m.col[2], lo, hi, 0),
	      "lookup range lambda [-0.5,0.6]: magnified level 0 and minified levels 0..1, R [%g,%g]", lo[0], hi[0]);
	free_levels(&m);

	/* soundness over random textures: samples at points of the box and
	 * lambda range lie in the range, with both roundings */
	static uint8_t px[5][13 * 11 * 4];
	tb_ref_texture tex = { .type = TB_TEXTURE_2D, .levels = 4 };
	for (int l = 0; l < 4; l++) {
		int w = tb_level_size(13, l), h = tb_level_size(11, l);
		for (int i = 0; i < w * h * 4; i++)
			px[l][i] = (uint8_t)(rng() & 255);
		tex.image[0][l] = (tb_ref_image){ w, h, px[l] };
	}
	static const tb_mip_filter mips[3] = { TB_MIP_NONE, TB_MIP_NEAREST, TB_MIP_LINEAR };
	for (int mi = 0; mi < 3; mi++)
		for (int mag = 1; mag <= 2; mag++)
			for (int min = 1; min <= 2; min++) {
				tb_sampler_desc sd = sampler((tb_filter)mag, (tb_filter)min, mips[mi],
							     wraps[(mag + min) % 4], wraps[(mi + min) % 4]);
				sd.border_color[1] = 0.6f;
				int bad_point = 0, bad_box = 0;
				for (int n = 0; n < 1500; n++) {
					float s0 = frand(-0.5f, 1.5f), t0 = frand(-0.5f, 1.5f), l0 = frand(-1.5f, 4.5f);
					float s1 = s0 + frand(0, 0.05f), t1 = t0 + frand(0, 0.05f), l1 = l0 + frand(0, 1.5f);
					float st[2] = { s0, t0 }, c[4];
					tb_ref_rounding rnd = n % 2 ? TB_REF_ROUND_GL : TB_REF_ROUND_FLOOR;
					tb_ref_sample_2d(&tex, &sd, st, l0, rnd, c);
					tb_ref_lookup_range(&tex, &sd, s0, s0, t0, t0, l0, l0, lo, hi);
					bad_point += !inside(c, lo, hi, 0);
					tb_ref_lookup_range(&tex, &sd, s0, s1, t0, t1, l0, l1, lo, hi);
					for (int p = 0; p < 6; p++) {
						float sp[2] = { frand(s0, s1), frand(t0, t1) };
						tb_ref_sample_2d(&tex, &sd, sp, frand(l0, l1), (tb_ref_rounding)(p % 2), c);
						bad_box += !inside(c, lo, hi, 1e-5f);
					}
				}
				CHECK(bad_point == 0, "lookup range mip %d mag %d min %d: exact sample in its degenerate "
						      "range, %d misses", mips[mi], mag, min, bad_point);
				CHECK(bad_box == 0, "lookup range mip %d mag %d min %d: 9000 samples inside the box in "
						    "the range, %d misses", mips[mi], mag, min, bad_box);
			}
}

static void test_cube_range(void)
{
	static uint8_t px[6][3][8 * 8 * 4];
	tb_ref_texture tex = { .type = TB_TEXTURE_CUBE, .levels = 3 };
	for (int f = 0; f < 6; f++)
		for (int l = 0; l < 3; l++) {
			int n = 8 >> l;
			for (int i = 0; i < n * n * 4; i++)
				px[f][l][i] = (uint8_t)(rng() & 255);
			tex.image[f][l] = (tb_ref_image){ n, n, px[f][l] };
		}
	for (int seamless = 0; seamless < 2; seamless++)
		for (int fi = 1; fi <= 2; fi++) {
			tb_sampler_desc s = sampler((tb_filter)fi, (tb_filter)fi, TB_MIP_LINEAR, 0, 0);
			s.seamless_cube = seamless;
			int bad_point = 0, bad_box = 0;
			for (int n = 0; n < 3000; n++) {
				float r[3], lo[4], hi[4], c[4];
				for (int k = 0; k < 3; k++) /* many near edges and corners */
					r[k] = n % 3 == 0 ? (rng() % 2 ? 1.0f : -1.0f) * frand(0.95f, 1.0f)
							  : frand(-1.0f, 1.0f);
				float tol = n % 5 == 0 ? 0.0f : frand(0.0f, 0.08f), l0 = frand(-1.0f, 2.5f);
				float l1 = l0 + frand(0.0f, 0.7f);
				tb_ref_sample_cube(&tex, &s, r, l0, TB_REF_ROUND_GL, c);
				tb_ref_lookup_range_cube(&tex, &s, r, 0.0f, l0, l0, lo, hi);
				bad_point += !inside(c, lo, hi, 0);
				tb_ref_lookup_range_cube(&tex, &s, r, tol, l0, l1, lo, hi);
				for (int p = 0; p < 6; p++) {
					float d[3] = { r[0] + frand(-tol, tol), r[1] + frand(-tol, tol),
						       r[2] + frand(-tol, tol) };
					if (p == 0) /* a corner of the box */
						for (int k = 0; k < 3; k++)
							d[k] = r[k] + (rng() % 2 ? tol : -tol);
					tb_ref_sample_cube(&tex, &s, d, frand(l0, l1), (tb_ref_rounding)(p % 2), c);
					bad_box += !inside(c, lo, hi, 1e-5f);
				}
			}
			CHECK(bad_point == 0, "cube range %s %s: exact sample in its degenerate range, %d misses",
			      seamless ? "seamless" : "not seamless", fi == 1 ? "NEAREST" : "LINEAR", bad_point);
			CHECK(bad_box == 0, "cube range %s %s: 18000 samples in the direction box in the range, %d misses",
			      seamless ? "seamless" : "not seamless", fi == 1 ? "NEAREST" : "LINEAR", bad_box);
		}
	/* a direction cone across the +X/+Z edge reaches both faces */
	static uint8_t solid[6][4];
	tb_ref_texture st = { .type = TB_TEXTURE_CUBE, .levels = 1 };
	for (int f = 0; f < 6; f++) {
		rgba8(solid[f], 40 * f, 0, 0, 255);
		st.image[f][0] = (tb_ref_image){ 1, 1, solid[f] };
	}
	tb_sampler_desc s = sampler(TB_FILTER_NEAREST, TB_FILTER_NEAREST, TB_MIP_NONE, 0, 0);
	float lo[4], hi[4];
	const float r[3] = { 1.0f, 0.2f, 0.99f };
	tb_ref_lookup_range_cube(&st, &s, r, 0.02f, 0, 0, lo, hi);
	CHECK(lo[0] == 0.0f && hi[0] == 160 / 255.0f, "cube range across the +X/+Z edge: faces 0 and 4, R [%g,%g]",
	      lo[0] * 255 / 40, hi[0] * 255 / 40);
	tb_ref_lookup_range_cube(&st, &s, r, 0.0f, 0, 0, lo, hi);
	CHECK(lo[0] == 0.0f && hi[0] == 0.0f, "cube range of (1,0.2,0.99) with no tolerance: face +X only, R [%g,%g]",
	      lo[0] * 255 / 40, hi[0] * 255 / 40);
}

/* The verifier calls the range functions for up to 65536 pixels a case. */
static void time_ranges(void)
{
	static uint8_t px[9][256 * 256 * 4];
	tb_ref_texture tex = { .type = TB_TEXTURE_2D, .levels = 9 };
	for (int l = 0; l < 9; l++) {
		int n = 256 >> l;
		for (int i = 0; i < n * n * 4; i++)
			px[l][i] = (uint8_t)(rng() & 255);
		tex.image[0][l] = (tb_ref_image){ n, n, px[l] };
	}
	tb_sampler_desc s = sampler(TB_FILTER_LINEAR, TB_FILTER_LINEAR, TB_MIP_LINEAR, 0, 0);
	struct timespec a, b;
	float lo[4], hi[4], sink = 0;
	clock_gettime(CLOCK_MONOTONIC, &a);
	for (int n = 0; n < 65536; n++) {
		float s0 = (float)(n % 256) / 256.0f, t0 = (float)(n / 256) / 256.0f, l0 = (float)(n % 7) * 0.5f;
		tb_ref_lookup_range(&tex, &s, s0 - 0.002f, s0 + 0.002f, t0 - 0.002f, t0 + 0.002f, l0 - 0.3f, l0 + 0.3f,
				    lo, hi);
		sink += lo[0] + hi[3];
	}
	clock_gettime(CLOCK_MONOTONIC, &b);
	double ms = (double)(b.tv_sec - a.tv_sec) * 1e3 + (double)(b.tv_nsec - a.tv_nsec) / 1e6;
	printf("info: 65536 LINEAR_MIPMAP_LINEAR lookup ranges (lambda spans 0.6) in %.1f ms (%g)\n", ms,
	       (double)sink * 0);
}

static void count_band(void *ctx, int band, int bands)
{
	(void)band;
	*(int *)ctx = bands;
}

/* `taskset -c 1` on a machine of more cores: one band, not one per core. */
static void test_affinity(void)
{
	cpu_set_t all, one;
	CHECK(sched_getaffinity(0, sizeof all, &all) == 0, "the process's affinity reads");
	CHECK(tb_parallel_cores() == CPU_COUNT(&all), "cores: %d, the affinity holds %d", tb_parallel_cores(),
	      CPU_COUNT(&all));
	int first = 0;
	while (first < CPU_SETSIZE && !CPU_ISSET(first, &all))
		first++;
	CPU_ZERO(&one);
	CPU_SET(first, &one);
	if (sched_setaffinity(0, sizeof one, &one) != 0) {
		printf("skip: the affinity cannot be narrowed here\n");
		return;
	}
	int bands = 0;
	int n = tb_parallel_bands(8, count_band, &bands);
	CHECK(tb_parallel_cores() == 1 && n == 1 && bands == 1,
	      "pinned to one core: %d cores, %d bands (want 1 and 1)", tb_parallel_cores(), n);
	sched_setaffinity(0, sizeof all, &all);
}

/* The store of results made once: a kept result comes back whole, another
 * key misses, and the oldest of TB_KEPT + 1 is gone. */
static void test_kept(void)
{
	static tb_kept k = TB_KEPT_INIT;
	uint8_t a[2][16], b[2][16];
	uint8_t *in[2] = { a[0], a[1] }, *out[2] = { b[0], b[1] };
	for (int i = 0; i < 16; i++)
		a[0][i] = (uint8_t)i, a[1][i] = (uint8_t)(100 + i);
	int key = 7, other = 8;
	CHECK(!tb_kept_get(&k, &key, sizeof key, out, 2, 16), "kept: nothing before the first put");
	tb_kept_put(&k, &key, sizeof key, in, 2, 16);
	memset(b, 0, sizeof b);
	CHECK(tb_kept_get(&k, &key, sizeof key, out, 2, 16) && memcmp(a, b, sizeof a) == 0,
	      "kept: both pieces come back as put");
	CHECK(!tb_kept_get(&k, &other, sizeof other, out, 2, 16), "kept: another key misses");
	for (int n = 100; n < 100 + TB_KEPT; n++)
		tb_kept_put(&k, &n, sizeof n, in, 2, 16);
	CHECK(!tb_kept_get(&k, &key, sizeof key, out, 2, 16), "kept: the oldest of %d is gone", TB_KEPT + 1);
	int last = 100 + TB_KEPT - 1;
	CHECK(tb_kept_get(&k, &last, sizeof last, out, 2, 16), "kept: the newest stays");
}

int main(void)
{
	test_affinity();
	test_kept();
	make_2x2();
	test_wrap();
	test_texel();
	test_filter_2x2();
	test_filter_edges();
	test_lod();
	test_nearest_level();
	test_sample_2d();
	test_cube_face();
	test_cube_seamless();
	test_cube_sample();
	test_level_range();
	test_range_contains_samples();
	test_large_range();
	test_lookup_range();
	test_cube_range();
	time_ranges();
	return check_summary();
}

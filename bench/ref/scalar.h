/* scalar.h - the small index and colour helpers the reference's sampling
 * (sample.c) and the judge's lookup ranges (bench/judge/lookup_range.c)
 * both use in their inner loops: inline, so that neither pays a call.
 * Private to those two (tb__). */
#ifndef TB_REF_SCALAR_H
#define TB_REF_SCALAR_H

#include "bench/ref/sample.h"

#include <math.h>

/* Texel indices saturate here so index arithmetic cannot overflow. */
#define TB__IDX_LIMIT (1 << 29)

static inline int tb__clampi(int x, int lo, int hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/* floor(x) as an index, saturated; NaN gives 0. */
static inline int tb__ifloor(float x)
{
	if (isnan(x))
		return 0;
	if (x <= -(float)TB__IDX_LIMIT)
		return -TB__IDX_LIMIT;
	if (x >= (float)TB__IDX_LIMIT)
		return TB__IDX_LIMIT;
	return (int)floorf(x);
}

/* frac(x) in [0,1]; non-finite x gives 0. */
static inline float tb__fracf(float x)
{
	float f = x - floorf(x);
	return f >= 0.0f && f <= 1.0f ? f : 0.0f;
}

/* min and max of two finite floats as one instruction each: fminf and
 * fmaxf are library calls at -O2 (their NaN rules), too slow for the
 * verifier's inner loops. Not for values that may be NaN. */
static inline float tb__minf(float a, float b)
{
	return b < a ? b : a;
}

static inline float tb__maxf(float a, float b)
{
	return b > a ? b : a;
}

static inline float tb__lerpf(float a, float b, float f)
{
	return a + f * (b - a);
}

static inline void tb__copy4(float out[4], const float in[4])
{
	for (int k = 0; k < 4; k++)
		out[k] = in[k];
}

static inline void tb__bilerp(const float t00[4], const float t10[4], const float t01[4], const float t11[4], float a,
			      float b, float out[4])
{
	for (int k = 0; k < 4; k++)
		out[k] = tb__lerpf(tb__lerpf(t00[k], t10[k], a), tb__lerpf(t01[k], t11[k], a), b);
}

static inline int tb__top_level(const tb_ref_texture *tex)
{
	int n = tex->levels < TB_MAX_LEVELS ? tex->levels : TB_MAX_LEVELS;
	return n > 1 ? n - 1 : 0;
}

/* Where texels come from: a plain image with the sampler's wraps, or a cube
 * face with seamless edges. Cube faces without seamless filtering come
 * as plain images with a CLAMP_TO_EDGE sampler (tb__cube_clamped). */
typedef struct tb__texel_source {
	const tb_ref_texture *tex;
	const tb_sampler_desc *s;
	int face;
	bool seamless;
} tb__texel_source;

/* Faces without seamless filtering clamp to their own edges. */
static inline tb_sampler_desc tb__cube_clamped(const tb_sampler_desc *s)
{
	tb_sampler_desc c = *s;
	c.wrap_s = c.wrap_t = c.wrap_r = TB_WRAP_CLAMP_TO_EDGE;
	return c;
}

#endif

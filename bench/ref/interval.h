/* interval.h - interval arithmetic for the verifier's shading bounds.
 *
 * A shader that is not monotonic in its texture colours (normalize, dot
 * products, max, pow, reflect) cannot be judged at the corners of each
 * lookup's colour box: its extremes may lie inside. A technique gives such
 * a shader an interval twin (tb_ref_draw_desc.fs_interval) written with
 * these operations; every result encloses the real function's values over
 * its arguments' intervals (rounding aside, which the verifier's colour
 * threshold dwarfs), so the verifier never fails a correct device because
 * of the shading. Header-only, no state.
 *
 *   tb_ival n[3] = { tb_iv_sub(tb_iv_scale(c[0], 2), tb_iv(1)), ... };
 *   tb_iv_normalize3(n, n);
 *   tb_ival d = tb_iv_max(tb_iv_dot3(n, light), tb_iv(0));
 */
#ifndef TB_REF_INTERVAL_H
#define TB_REF_INTERVAL_H

#include <math.h>
#include <stdbool.h>

typedef struct tb_ival {
	float lo, hi;
} tb_ival;

static inline tb_ival tb_iv(float v)
{
	return (tb_ival){ v, v };
}

static inline tb_ival tb_iv2(float a, float b)
{
	return a <= b ? (tb_ival){ a, b } : (tb_ival){ b, a };
}

static inline tb_ival tb_iv_add(tb_ival a, tb_ival b)
{
	return (tb_ival){ a.lo + b.lo, a.hi + b.hi };
}

static inline tb_ival tb_iv_sub(tb_ival a, tb_ival b)
{
	return (tb_ival){ a.lo - b.hi, a.hi - b.lo };
}

static inline tb_ival tb_iv_scale(tb_ival a, float k)
{
	return tb_iv2(a.lo * k, a.hi * k);
}

static inline tb_ival tb_iv_mul(tb_ival a, tb_ival b)
{
	float p[4] = { a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi };
	tb_ival r = { p[0], p[0] };
	for (int i = 1; i < 4; i++) {
		r.lo = fminf(r.lo, p[i]);
		r.hi = fmaxf(r.hi, p[i]);
	}
	return r;
}

/* x^2: never negative, unlike x * x of a span around zero. */
static inline tb_ival tb_iv_sq(tb_ival a)
{
	float l = a.lo * a.lo, h = a.hi * a.hi;
	if (a.lo <= 0 && a.hi >= 0)
		return (tb_ival){ 0, fmaxf(l, h) };
	return tb_iv2(l, h);
}

static inline tb_ival tb_iv_min(tb_ival a, tb_ival b)
{
	return (tb_ival){ fminf(a.lo, b.lo), fminf(a.hi, b.hi) };
}

static inline tb_ival tb_iv_max(tb_ival a, tb_ival b)
{
	return (tb_ival){ fmaxf(a.lo, b.lo), fmaxf(a.hi, b.hi) };
}

static inline tb_ival tb_iv_clamp01(tb_ival a)
{
	return tb_iv_min(tb_iv_max(a, tb_iv(0)), tb_iv(1));
}

static inline tb_ival tb_iv_sqrt(tb_ival a)
{
	return (tb_ival){ sqrtf(fmaxf(a.lo, 0)), sqrtf(fmaxf(a.hi, 0)) };
}

/* 1 / a; a span containing zero gives everything. */
static inline tb_ival tb_iv_recip(tb_ival a)
{
	if (a.lo <= 0 && a.hi >= 0)
		return (tb_ival){ -INFINITY, INFINITY };
	return tb_iv2(1 / a.lo, 1 / a.hi);
}

/* a^e for a >= 0 (negative parts clamp to 0, as pow's domain), e > 0:
 * monotonic increasing. */
static inline tb_ival tb_iv_pow(tb_ival a, float e)
{
	return (tb_ival){ powf(fmaxf(a.lo, 0), e), powf(fmaxf(a.hi, 0), e) };
}

static inline tb_ival tb_iv_dot3(const tb_ival a[3], const tb_ival b[3])
{
	return tb_iv_add(tb_iv_add(tb_iv_mul(a[0], b[0]), tb_iv_mul(a[1], b[1])), tb_iv_mul(a[2], b[2]));
}

/* x / sqrt(x^2 + k), k >= 0; 0/0 (a zero vector) is any unit value. */
static inline float tb__iv_unit(float x, float k, float if_zero)
{
	float d = sqrtf(x * x + k);
	return d > 0 ? x / d : if_zero;
}

/* a / |a| per component: component i is x / sqrt(x^2 + k), x = a_i and k
 * the others' squares, increasing in x, and for x > 0 decreasing in k (for
 * x < 0 increasing): each end at the right end of x and of k. Tighter than
 * the product of intervals, and never outside [-1, 1]. */
static inline void tb_iv_normalize3(const tb_ival a[3], tb_ival out[3])
{
	tb_ival sq[3] = { tb_iv_sq(a[0]), tb_iv_sq(a[1]), tb_iv_sq(a[2]) };
	tb_ival r[3];
	for (int i = 0; i < 3; i++) {
		float kmin = sq[(i + 1) % 3].lo + sq[(i + 2) % 3].lo, kmax = sq[(i + 1) % 3].hi + sq[(i + 2) % 3].hi;
		float lo = tb__iv_unit(a[i].lo, a[i].lo <= 0 ? kmin : kmax, -1.0f);
		float hi = tb__iv_unit(a[i].hi, a[i].hi >= 0 ? kmin : kmax, 1.0f);
		r[i] = (tb_ival){ fmaxf(lo, -1.0f), fminf(hi, 1.0f) };
	}
	for (int i = 0; i < 3; i++)
		out[i] = r[i];
}

static inline bool tb_iv_contains(tb_ival a, float v, float slack)
{
	return v >= a.lo - slack && v <= a.hi + slack;
}

#endif

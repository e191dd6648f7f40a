/* test_significance.c - bench/run/significance.c against known values:
 * the Mann-Whitney U test on scipy's documented example and on a
 * hand-ranked sample with ties, Holm-Bonferroni on Wikipedia's example,
 * the median by selection against sorting, and the bootstrap interval's
 * exact cases, determinism, coverage on simulated data, its widening by
 * groups and its equality with a plain resample-and-take-the-median
 * bootstrap; the verdict's rules one by one.
 */
#include "check.h"
#include "bench/run/significance.h"
#include "bench/run/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* scipy.stats.mannwhitneyu's documentation (the ages of the Conover
 * example): U = 17, method="asymptotic" p = 0.11134688653314041. By hand:
 * mean 10, variance 5*4*10/12, z = (17 - 10 - 0.5) / sqrt(16.667) = 1.59217. */
static void test_mann_whitney_scipy(void)
{
	check_section = "mann-whitney scipy";
	double males[] = { 19, 22, 16, 29, 24 }, females[] = { 20, 11, 17, 12 };
	tb_mann_whitney mw;
	if (!CHECK(tb_mann_whitney_u(males, 5, females, 4, &mw), "computes"))
		return;
	CHECK_NEAR("U", 17.0, mw.u, 1e-12);
	CHECK_NEAR("z", 1.5921683328090657, mw.z, 1e-12);
	CHECK_NEAR("p", 0.11134688653314041, mw.p, 1e-12);
	/* the other way round: U' = n1 n2 - U, the same p */
	CHECK(tb_mann_whitney_u(females, 4, males, 5, &mw), "computes reversed");
	CHECK_NEAR("U reversed", 3.0, mw.u, 1e-12);
	CHECK_NEAR("z reversed", -1.5921683328090657, mw.z, 1e-12);
	CHECK_NEAR("p reversed", 0.11134688653314041, mw.p, 1e-12);
}

/* Ranked by hand: a = 1 2 2 3, b = 2 3 4 4 5. Pooled ranks: 1 -> 1; the
 * three 2s -> 3; the two 3s -> 5.5; the two 4s -> 7.5; 5 -> 9. R_a = 1 + 3
 * + 3 + 5.5 = 12.5, U_a = 12.5 - 4*5/2 = 2.5 (pairs a > b: 2 ties at 2,
 * one win and one tie for 3). Ties: 3^3-3 + 2*(2^3-2) = 36, variance
 * 4*5/12 * (10 - 36/(9*8)) = 15.8333, z = -(7.5 - 0.5)/3.97911 = -1.75919,
 * p = erfc(1.75919/sqrt 2) = 0.0785459. */
static void test_mann_whitney_ties(void)
{
	check_section = "mann-whitney ties";
	double a[] = { 1, 2, 2, 3 }, b[] = { 2, 3, 4, 4, 5 };
	tb_mann_whitney mw;
	if (!CHECK(tb_mann_whitney_u(a, 4, b, 5, &mw), "computes"))
		return;
	CHECK_NEAR("U", 2.5, mw.u, 1e-12);
	CHECK_NEAR("z", -1.759186414825121, mw.z, 1e-9);
	CHECK_NEAR("p", 0.0785458509511907, mw.p, 1e-9);
	/* every value tied: no evidence */
	double c[] = { 3, 3, 3 }, d[] = { 3, 3 };
	CHECK(tb_mann_whitney_u(c, 3, d, 2, &mw), "all tied computes");
	CHECK_NEAR("all tied U", 3.0, mw.u, 1e-12);
	CHECK_NEAR("all tied p", 1.0, mw.p, 1e-12);
	/* far apart: p tiny; identical sets: p = 1 (|U - mean| within the continuity 0.5) */
	double lo[50], hi[50];
	for (int i = 0; i < 50; i++) {
		lo[i] = 1 + i * 0.001;
		hi[i] = 2 + i * 0.001;
	}
	CHECK(tb_mann_whitney_u(lo, 50, hi, 50, &mw) && mw.u == 0 && mw.p < 1e-15, "separated: U 0, p %g", mw.p);
	CHECK(tb_mann_whitney_u(lo, 50, lo, 50, &mw) && fabs(mw.u - 1250) < 1e-9 && mw.p == 1.0,
	      "identical: U n1 n2 / 2, p 1 (%g, %g)", mw.u, mw.p);
	CHECK(!tb_mann_whitney_u(lo, 0, hi, 50, &mw), "an empty set is refused");
}

/* Wikipedia, "Holm-Bonferroni method", example: p = 0.01, 0.04, 0.03,
 * 0.005 (m = 4). Sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02,
 * 0.03, 0.06, 0.04 held non-decreasing: 0.02, 0.03, 0.06, 0.06; at 0.05
 * the first two hypotheses are rejected. */
static void test_holm(void)
{
	check_section = "holm";
	double p[] = { 0.01, 0.04, 0.03, 0.005 }, adj[4];
	if (!CHECK(tb_holm(p, 4, adj), "computes"))
		return;
	CHECK_NEAR("p 0.01", 0.03, adj[0], 1e-12);
	CHECK_NEAR("p 0.04", 0.06, adj[1], 1e-12);
	CHECK_NEAR("p 0.03", 0.06, adj[2], 1e-12);
	CHECK_NEAR("p 0.005", 0.02, adj[3], 1e-12);
	/* in place, capped at 1, one test unchanged */
	double q[] = { 0.5, 0.4, 0.9 };
	CHECK(tb_holm(q, 3, q), "in place");
	CHECK_NEAR("capped 0.4*3", 1.0, q[1], 1e-12);
	CHECK_NEAR("capped 0.5", 1.0, q[0], 1e-12);
	CHECK_NEAR("capped 0.9", 1.0, q[2], 1e-12);
	double one[] = { 0.03 };
	CHECK(tb_holm(one, 1, one) && one[0] == 0.03, "one test: its own p");
}

static void test_median(void)
{
	check_section = "median";
	tb_rng r = { 7 };
	for (int n = 1; n <= 60; n++) {
		double x[60], sorted[60];
		for (int i = 0; i < n; i++)
			x[i] = sorted[i] = (double)tb_rng_below(&r, 10); /* many ties */
		qsort(sorted, (size_t)n, sizeof *sorted, cmp_double);
		double want = n % 2 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
		double got = tb_median_inplace(x, n);
		CHECK(got == want, "n %d: median %g, sorting gives %g", n, got, want);
	}
	int hist[5] = { 0 };
	for (int i = 0; i < 50000; i++)
		hist[tb_rng_below(&r, 5)]++;
	for (int i = 0; i < 5; i++)
		CHECK(hist[i] > 9600 && hist[i] < 10400, "rng_below(5): %d draws of %d (expected 10000 +- 400)", hist[i], i);
}

/* An approximately log-normal frame time (the shape llvmpipe gives):
 * exp(sigma * (a sum of 12 uniforms - 6)), median exactly scale. */
static double frame_time(tb_rng *r, double scale, double sigma)
{
	double s = 0;
	for (int i = 0; i < 12; i++)
		s += (double)(tb_rng_next(r) >> 11) / 9007199254740992.0;
	return scale * exp(sigma * (s - 6));
}

static void test_bootstrap(void)
{
	check_section = "bootstrap";
	double a[200], b[200];
	tb_rng r = { 42 };
	for (int i = 0; i < 200; i++) {
		a[i] = frame_time(&r, 0.5, 0.05);
		b[i] = 1.2 * a[i];
	}
	tb_sample_set sa = { a, 200, NULL, 0 }, sb = { b, 200, NULL, 0 };
	tb_ratio_ci ci, again, other;
	if (!CHECK(tb_bootstrap_median_ratio(&sa, &sb, 2000, 0.95, 1, &ci), "computes"))
		return;
	CHECK_NEAR("scaled by 1.2: ratio", 1.2, ci.ratio, 1e-12);
	CHECK(ci.lo < 1.2 && ci.hi > 1.2 && ci.lo > 1.15 && ci.hi < 1.25, "interval [%g, %g] holds 1.2, narrowly",
	      ci.lo, ci.hi);
	CHECK(tb_bootstrap_median_ratio(&sa, &sb, 2000, 0.95, 1, &again) && again.lo == ci.lo && again.hi == ci.hi,
	      "the same seed, the same interval");
	CHECK(tb_bootstrap_median_ratio(&sa, &sb, 2000, 0.95, 2, &other) && (other.lo != ci.lo || other.hi != ci.hi) &&
		      fabs(other.lo - ci.lo) < 0.01 && fabs(other.hi - ci.hi) < 0.01,
	      "another seed: another interval, close (%g %g against %g %g)", other.lo, other.hi, ci.lo, ci.hi);
	/* constant sets: the interval is the ratio */
	double ones[20], twos[30];
	for (int i = 0; i < 20; i++)
		ones[i] = 1;
	for (int i = 0; i < 30; i++)
		twos[i] = 2;
	tb_sample_set so = { ones, 20, NULL, 0 }, st = { twos, 30, NULL, 0 };
	CHECK(tb_bootstrap_median_ratio(&so, &st, 500, 0.95, 3, &ci) && ci.ratio == 2 && ci.lo == 2 && ci.hi == 2,
	      "constant: [%g, %g] at %g", ci.lo, ci.hi, ci.ratio);
	CHECK(!tb_bootstrap_median_ratio(&so, &(tb_sample_set){ ones, 0, NULL, 0 }, 500, 0.95, 3, &ci), "empty refused");
	int bad_groups[] = { 10, 5 };
	CHECK(!tb_bootstrap_median_ratio(&so, &(tb_sample_set){ ones, 20, bad_groups, 2 }, 500, 0.95, 3, &ci),
	      "groups that do not sum to n refused");
}

/* Coverage: two sets drawn from one distribution, the interval of their
 * ratio holds 1 about 95% of the time (the percentile bootstrap of a
 * median is a little conservative or liberal with n = 60; 300 trials give
 * a binomial sd of 1.3%). */
static void test_coverage(void)
{
	check_section = "bootstrap coverage";
	tb_rng r = { 2026 };
	int held = 0, trials = 300;
	double a[60], b[60];
	for (int t = 0; t < trials; t++) {
		for (int i = 0; i < 60; i++) {
			a[i] = frame_time(&r, 0.5, 0.1);
			b[i] = frame_time(&r, 0.5, 0.1);
		}
		tb_ratio_ci ci;
		tb_sample_set sa = { a, 60, NULL, 0 }, sb = { b, 60, NULL, 0 };
		if (!CHECK(tb_bootstrap_median_ratio(&sa, &sb, 1000, 0.95, (uint64_t)t, &ci), "trial %d computes", t))
			return;
		held += ci.lo <= 1 && ci.hi >= 1;
	}
	CHECK(held >= trials * 0.90 && held <= trials * 0.99, "the 95%% interval held the true ratio in %d of %d trials",
	      held, trials);
}

/* Groups: five rounds whose medians differ by a few percent (processes
 * that landed differently). Ignoring them the interval speaks only of
 * frames; resampling rounds first widens it to hold the rounds' spread. */
static void test_groups(void)
{
	check_section = "bootstrap groups";
	static const double offsets[5] = { 1.00, 1.03, 0.98, 1.02, 0.97 };
	double a[500], b[500];
	int sizes[5] = { 100, 100, 100, 100, 100 };
	tb_rng r = { 5 };
	for (int g = 0; g < 5; g++)
		for (int i = 0; i < 100; i++) {
			a[g * 100 + i] = frame_time(&r, 0.5 * offsets[g], 0.01);
			b[g * 100 + i] = frame_time(&r, 0.5 * offsets[4 - g], 0.01);
		}
	tb_ratio_ci flat, grouped;
	tb_sample_set fa = { a, 500, NULL, 0 }, fb = { b, 500, NULL, 0 };
	tb_sample_set ga = { a, 500, sizes, 5 }, gb = { b, 500, sizes, 5 };
	if (!CHECK(tb_bootstrap_median_ratio(&fa, &fb, 2000, 0.95, 9, &flat), "flat computes") ||
	    !CHECK(tb_bootstrap_median_ratio(&ga, &gb, 2000, 0.95, 9, &grouped), "grouped computes"))
		return;
	CHECK(flat.ratio == grouped.ratio, "the same point estimate (%g, %g)", flat.ratio, grouped.ratio);
	CHECK(grouped.hi - grouped.lo > 2 * (flat.hi - flat.lo), "rounds resampled: [%.4f, %.4f] wider than [%.4f, %.4f]",
	      grouped.lo, grouped.hi, flat.lo, flat.hi);
	CHECK(grouped.lo < 1 && grouped.hi > 1, "the grouped interval holds 1: [%.4f, %.4f]", grouped.lo, grouped.hi);
}

/* The bootstrap done plainly: each resample copied out and its median
 * taken by tb_median_inplace, drawing from the same generator in the same
 * order (per set: a group, then its samples). It must give the very same
 * interval as the counting the module does. */
static double plain_resample_median(const tb_sample_set *s, tb_rng *r, double *buf)
{
	int len = 0;
	if (s->group_count <= 1) {
		for (int i = 0; i < s->n; i++)
			buf[len++] = s->x[tb_rng_below(r, s->n)];
	} else {
		for (int g = 0; g < s->group_count; g++) {
			int pick = tb_rng_below(r, s->group_count), start = 0;
			for (int i = 0; i < pick; i++)
				start += s->group_sizes[i];
			for (int i = 0; i < s->group_sizes[pick]; i++)
				buf[len++] = s->x[start + tb_rng_below(r, s->group_sizes[pick])];
		}
	}
	return tb_median_inplace(buf, len);
}

static void test_plain_bootstrap(void)
{
	check_section = "bootstrap against a plain one";
	double a[90], b[70], buf[400], ratios[500];
	int ga[] = { 30, 20, 40 }, gb[] = { 10, 25, 35 };
	tb_rng r = { 77 };
	for (int i = 0; i < 90; i++)
		a[i] = (double)(1 + tb_rng_below(&r, 40)) / 64; /* ties, as batched frame times have */
	for (int i = 0; i < 70; i++)
		b[i] = (double)(3 + tb_rng_below(&r, 40)) / 64;
	for (int grouped = 0; grouped < 2; grouped++) {
		tb_sample_set sa = { a, 90, grouped ? ga : NULL, grouped ? 3 : 0 };
		tb_sample_set sb = { b, 70, grouped ? gb : NULL, grouped ? 3 : 0 };
		tb_ratio_ci ci;
		if (!CHECK(tb_bootstrap_median_ratio(&sa, &sb, 500, 0.9, 31, &ci), "computes (grouped %d)", grouped))
			continue;
		tb_rng p = { 31 };
		for (int i = 0; i < 500; i++) {
			double ra = plain_resample_median(&sa, &p, buf);
			ratios[i] = plain_resample_median(&sb, &p, buf) / ra;
		}
		qsort(ratios, 500, sizeof *ratios, cmp_double);
		double lo = tb_quantile_sorted(ratios, 500, 0.05), hi = tb_quantile_sorted(ratios, 500, 0.95);
		CHECK(ci.lo == lo && ci.hi == hi, "grouped %d: [%.17g, %.17g], the plain way [%.17g, %.17g]", grouped, ci.lo,
		      ci.hi, lo, hi);
	}
}

static void test_verdict(void)
{
	check_section = "verdict";
	const double t = 0.03, alpha = 0.05;
	struct {
		double lo, hi, p;
		tb_time_verdict want;
		const char *what;
	} rows[] = {
		{ 1.10, 1.30, 1e-9, TB_TIME_SLOWER, "above the band, rejected" },
		{ 1.10, 1.30, 0.20, TB_TIME_UNKNOWN, "above the band, not rejected" },
		{ 0.80, 0.90, 1e-9, TB_TIME_FASTER, "below the band, rejected" },
		{ 0.995, 1.005, 1e-9, TB_TIME_SAME, "within the band, rejected: a real change under the threshold" },
		{ 0.995, 1.005, 0.9, TB_TIME_SAME, "within the band, not rejected" },
		{ 1.01, 1.05, 1e-9, TB_TIME_UNKNOWN, "straddles 1.03" },
		{ 0.95, 0.99, 1e-9, TB_TIME_UNKNOWN, "straddles 1/1.03" },
		{ 1 / 1.03, 1.03, 0.5, TB_TIME_SAME, "on the band's edges" },
		{ 0.9, 1.1, 0.5, TB_TIME_UNKNOWN, "wider than the band" },
	};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		tb_ratio_ci ci = { (rows[i].lo + rows[i].hi) / 2, rows[i].lo, rows[i].hi, 1000 };
		tb_time_verdict v = tb_time_verdict_of(&ci, rows[i].p, alpha, t);
		CHECK(v == rows[i].want, "%s: %s, expected %s", rows[i].what, tb_time_verdict_name(v),
		      tb_time_verdict_name(rows[i].want));
	}
}

int main(void)
{
	test_mann_whitney_scipy();
	test_mann_whitney_ties();
	test_holm();
	test_median();
	test_bootstrap();
	test_coverage();
	test_groups();
	test_plain_bootstrap();
	test_verdict();
	return check_summary();
}

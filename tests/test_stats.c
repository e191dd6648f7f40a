/* test_stats.c - bench/run/stats.c against hand-computed examples.
 *
 * Standalone: prints every failed check with expected and actual values,
 * keeps going after a failure, ends with "N checks, M failed" and exits 1 if
 * any failed. Covers n = 1 and 2, 1..10, robustness of median/MAD to an
 * outlier, interpolated percentiles, the ranks of the median's CI, cv,
 * convergence, and that the input is left alone.
 */
#include "check.h"
#include "bench/run/run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define EPS 1e-9

static void test_n1(void)
{
	double x[] = { 5.0 };
	tb_stats s;

	CHECK(tb_stats_compute(x, 1, &s), "n=1 compute");
	CHECK(s.n == 1, "n=1 n");
	CHECK_NEAR("n=1 median", 5.0, s.median, EPS);
	CHECK_NEAR("n=1 p5", 5.0, s.p5, EPS);
	CHECK_NEAR("n=1 p99", 5.0, s.p99, EPS);
	CHECK_NEAR("n=1 mean", 5.0, s.mean, EPS);
	CHECK_NEAR("n=1 sd", 0.0, s.sd, EPS);
	CHECK_NEAR("n=1 mad", 0.0, s.mad, EPS);
	CHECK_NEAR("n=1 cv", 0.0, s.cv, EPS);
	CHECK_NEAR("n=1 ci lo", 5.0, s.ci95[0], EPS);
	CHECK_NEAR("n=1 ci hi", 5.0, s.ci95[1], EPS);
	CHECK(!tb_stats_converged(&s, 0.02), "n=1 not converged");
}

static void test_n2(void)
{
	double x[] = { 3.0, 1.0 };
	tb_stats s;

	CHECK(tb_stats_compute(x, 2, &s), "n=2 compute");
	CHECK_NEAR("n=2 median", 2.0, s.median, EPS);
	CHECK_NEAR("n=2 p5", 1.1, s.p5, EPS);
	CHECK_NEAR("n=2 p95", 2.9, s.p95, EPS);
	CHECK_NEAR("n=2 p99", 2.98, s.p99, EPS);
	CHECK_NEAR("n=2 mean", 2.0, s.mean, EPS);
	CHECK_NEAR("n=2 sd", sqrt(2.0), s.sd, EPS);
	CHECK_NEAR("n=2 mad", 1.0, s.mad, EPS);
	CHECK_NEAR("n=2 cv", sqrt(2.0) / 2.0, s.cv, EPS);
	/* too small for a CI: min..max */
	CHECK_NEAR("n=2 ci lo", 1.0, s.ci95[0], EPS);
	CHECK_NEAR("n=2 ci hi", 3.0, s.ci95[1], EPS);
}

static void test_1_to_10(void)
{
	double x[10];
	tb_stats s;
	int i;

	for (i = 0; i < 10; i++)
		x[i] = 10 - i; /* descending: compute must sort */
	CHECK(tb_stats_compute(x, 10, &s), "1..10 compute");
	CHECK_NEAR("1..10 median", 5.5, s.median, EPS);
	CHECK_NEAR("1..10 mean", 5.5, s.mean, EPS);
	/* sum of squared deviations 82.5, over n - 1 = 9 */
	CHECK_NEAR("1..10 sd", sqrt(82.5 / 9.0), s.sd, EPS);
	/* |x - 5.5| = 0.5 0.5 1.5 1.5 2.5 2.5 3.5 3.5 4.5 4.5 */
	CHECK_NEAR("1..10 mad", 2.5, s.mad, EPS);
	CHECK_NEAR("1..10 cv", sqrt(82.5 / 9.0) / 5.5, s.cv, EPS);
	/* positions 0.45, 8.55, 8.91 */
	CHECK_NEAR("1..10 p5", 1.45, s.p5, EPS);
	CHECK_NEAR("1..10 p95", 9.55, s.p95, EPS);
	CHECK_NEAR("1..10 p99", 9.91, s.p99, EPS);
	/* r = round(5 - 1.96 * sqrt(10) / 2) = round(1.90) = 2: ranks 2 and 9 */
	CHECK_NEAR("1..10 ci lo", 2.0, s.ci95[0], EPS);
	CHECK_NEAR("1..10 ci hi", 9.0, s.ci95[1], EPS);
	/* half-width 3.5 over median 5.5 = 0.636 */
	CHECK(!tb_stats_converged(&s, 0.02), "1..10 not converged at 2%%");
	CHECK(tb_stats_converged(&s, 0.7), "1..10 converged at 70%%");
}

static void test_outlier(void)
{
	double clean[] = { 10, 11, 12, 13, 14 };
	double dirty[] = { 10, 11, 12, 13, 1000 };
	tb_stats a, b;

	CHECK(tb_stats_compute(clean, 5, &a), "outlier compute clean");
	CHECK(tb_stats_compute(dirty, 5, &b), "outlier compute dirty");
	CHECK_NEAR("clean median", 12.0, a.median, EPS);
	CHECK_NEAR("dirty median", 12.0, b.median, EPS);
	/* |x - 12| = 2 1 0 1 2 and 2 1 0 1 988: both have median 1 */
	CHECK_NEAR("clean mad", 1.0, a.mad, EPS);
	CHECK_NEAR("dirty mad", 1.0, b.mad, EPS);
	CHECK_NEAR("clean mean", 12.0, a.mean, EPS);
	CHECK_NEAR("dirty mean", 209.2, b.mean, EPS);
	CHECK_NEAR("clean sd", sqrt(10.0 / 4.0), a.sd, EPS);
	/* deviations -199.2 -198.2 -197.2 -196.2 790.8 */
	CHECK_NEAR("dirty sd",
		   sqrt((199.2 * 199.2 + 198.2 * 198.2 + 197.2 * 197.2 + 196.2 * 196.2 + 790.8 * 790.8) / 4.0), b.sd,
		   1e-6);
	CHECK(b.sd > 100.0 * a.sd, "dirty sd moved far");
}

static void test_percentiles_1_to_101(void)
{
	double x[101];
	tb_stats s;
	int i;

	for (i = 0; i < 101; i++)
		x[i] = i + 1;
	CHECK(tb_stats_compute(x, 101, &s), "1..101 compute");
	/* position p * 100 lands exactly on an order statistic */
	CHECK_NEAR("1..101 median", 51.0, s.median, EPS);
	CHECK_NEAR("1..101 p5", 6.0, s.p5, EPS);
	CHECK_NEAR("1..101 p95", 96.0, s.p95, EPS);
	CHECK_NEAR("1..101 p99", 100.0, s.p99, EPS);
}

static void test_ci_n100(void)
{
	double x[100], copy[100];
	tb_stats s;
	int i;

	/* 1..100 in a scrambled order (37 is coprime with 100): value = rank */
	for (i = 0; i < 100; i++)
		x[i] = (double)((i * 37) % 100 + 1);
	memcpy(copy, x, sizeof x);
	CHECK(tb_stats_compute(x, 100, &s), "n=100 compute");
	CHECK(memcmp(copy, x, sizeof x) == 0, "n=100 input not modified");
	CHECK_NEAR("n=100 median", 50.5, s.median, EPS);
	/* r = round(50 - 1.96 * 10 / 2) = round(40.2) = 40; hi rank 101 - 40 */
	CHECK_NEAR("n=100 ci lo (rank 40)", 40.0, s.ci95[0], EPS);
	CHECK_NEAR("n=100 ci hi (rank 61)", 61.0, s.ci95[1], EPS);
	CHECK(s.ci95[0] <= s.median && s.median <= s.ci95[1], "n=100 ci brackets the median");
	/* half-width 10.5 over 50.5 = 0.208 */
	CHECK(!tb_stats_converged(&s, 0.02), "n=100 wide sample not converged at 2%%");
	CHECK(tb_stats_converged(&s, 0.25), "n=100 wide sample converged at 25%%");
}

static void test_cv(void)
{
	double x[] = { 2, 4, 4, 4, 5, 5, 7, 9 };
	tb_stats s;

	CHECK(tb_stats_compute(x, 8, &s), "cv compute");
	CHECK_NEAR("cv mean", 5.0, s.mean, EPS);
	/* squared deviations sum to 32, over 7 */
	CHECK_NEAR("cv sd", sqrt(32.0 / 7.0), s.sd, EPS);
	CHECK_NEAR("cv", sqrt(32.0 / 7.0) / 5.0, s.cv, EPS);
}

static void test_converged(void)
{
	double tight[100], few[9];
	tb_stats s;
	int i;

	/* 10 ms with +-0.2% jitter */
	for (i = 0; i < 100; i++)
		tight[i] = 10.0 + 0.01 * ((i * 7) % 5 - 2);
	CHECK(tb_stats_compute(tight, 100, &s), "tight compute");
	CHECK(tb_stats_converged(&s, 0.02), "tight converged at 2%%");
	CHECK(tb_stats_converged(&s, 0.002), "tight converged at 0.2%%");

	for (i = 0; i < 9; i++)
		few[i] = 10.0;
	CHECK(tb_stats_compute(few, 9, &s), "n=9 compute");
	CHECK(!tb_stats_converged(&s, 0.02), "n=9 identical not converged");
	CHECK(tb_stats_compute(tight, 10, &s) && tb_stats_converged(&s, 0.02), "n=10 tight converged");
	CHECK(!tb_stats_converged(NULL, 0.02), "NULL stats not converged");
}

static void test_invalid(void)
{
	double x[] = { 1.0 };
	tb_stats s;

	CHECK(!tb_stats_compute(x, 0, &s), "n=0 fails");
	CHECK(s.n == 0, "n=0 leaves n 0");
	CHECK(!tb_stats_compute(x, -1, &s), "n=-1 fails");
	CHECK(!tb_stats_compute(NULL, 1, &s), "NULL samples fail");
	CHECK(!tb_stats_compute(x, 1, NULL), "NULL out fails");
}

int main(void)
{
	test_n1();
	test_n2();
	test_1_to_10();
	test_outlier();
	test_percentiles_1_to_101();
	test_ci_n100();
	test_cv();
	test_converged();
	test_invalid();
	return check_summary();
}

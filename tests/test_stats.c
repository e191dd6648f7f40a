/* test_stats.c - bench/stats.c against hand-computed examples.
 *
 * Standalone: prints every failed check with expected and actual values,
 * keeps going after a failure, ends with "N checks, M failed" and exits 1 if
 * any failed. Covers n = 1 and 2, 1..10, robustness of median/MAD to an
 * outlier, interpolated percentiles, the ranks of the median's CI, cv,
 * convergence, and that the input is left alone.
 */
#include "stats.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int checks, failed;

static bool check_near(const char *what, double expected, double actual, double tol)
{
	checks++;
	if (fabs(expected - actual) <= tol || (expected == actual))
		return true;
	failed++;
	printf("FAIL %s: expected %.9g, got %.9g\n", what, expected, actual);
	return false;
}

static bool check_true(const char *what, bool cond)
{
	checks++;
	if (cond)
		return true;
	failed++;
	printf("FAIL %s\n", what);
	return false;
}

#define EPS 1e-9

static void test_n1(void)
{
	double x[] = { 5.0 };
	tb_stats s;

	check_true("n=1 compute", tb_stats_compute(x, 1, &s));
	check_true("n=1 n", s.n == 1);
	check_near("n=1 median", 5.0, s.median, EPS);
	check_near("n=1 p5", 5.0, s.p5, EPS);
	check_near("n=1 p99", 5.0, s.p99, EPS);
	check_near("n=1 mean", 5.0, s.mean, EPS);
	check_near("n=1 sd", 0.0, s.sd, EPS);
	check_near("n=1 mad", 0.0, s.mad, EPS);
	check_near("n=1 cv", 0.0, s.cv, EPS);
	check_near("n=1 ci lo", 5.0, s.ci95[0], EPS);
	check_near("n=1 ci hi", 5.0, s.ci95[1], EPS);
	check_true("n=1 not converged", !tb_stats_converged(&s, 0.02));
}

static void test_n2(void)
{
	double x[] = { 3.0, 1.0 };
	tb_stats s;

	check_true("n=2 compute", tb_stats_compute(x, 2, &s));
	check_near("n=2 median", 2.0, s.median, EPS);
	check_near("n=2 p5", 1.1, s.p5, EPS);
	check_near("n=2 p95", 2.9, s.p95, EPS);
	check_near("n=2 p99", 2.98, s.p99, EPS);
	check_near("n=2 mean", 2.0, s.mean, EPS);
	check_near("n=2 sd", sqrt(2.0), s.sd, EPS);
	check_near("n=2 mad", 1.0, s.mad, EPS);
	check_near("n=2 cv", sqrt(2.0) / 2.0, s.cv, EPS);
	/* too small for a CI: min..max */
	check_near("n=2 ci lo", 1.0, s.ci95[0], EPS);
	check_near("n=2 ci hi", 3.0, s.ci95[1], EPS);
}

static void test_1_to_10(void)
{
	double x[10];
	tb_stats s;
	int i;

	for (i = 0; i < 10; i++)
		x[i] = 10 - i; /* descending: compute must sort */
	check_true("1..10 compute", tb_stats_compute(x, 10, &s));
	check_near("1..10 median", 5.5, s.median, EPS);
	check_near("1..10 mean", 5.5, s.mean, EPS);
	/* sum of squared deviations 82.5, over n - 1 = 9 */
	check_near("1..10 sd", sqrt(82.5 / 9.0), s.sd, EPS);
	/* |x - 5.5| = 0.5 0.5 1.5 1.5 2.5 2.5 3.5 3.5 4.5 4.5 */
	check_near("1..10 mad", 2.5, s.mad, EPS);
	check_near("1..10 cv", sqrt(82.5 / 9.0) / 5.5, s.cv, EPS);
	/* positions 0.45, 8.55, 8.91 */
	check_near("1..10 p5", 1.45, s.p5, EPS);
	check_near("1..10 p95", 9.55, s.p95, EPS);
	check_near("1..10 p99", 9.91, s.p99, EPS);
	/* r = round(5 - 1.96 * sqrt(10) / 2) = round(1.90) = 2: ranks 2 and 9 */
	check_near("1..10 ci lo", 2.0, s.ci95[0], EPS);
	check_near("1..10 ci hi", 9.0, s.ci95[1], EPS);
	/* half-width 3.5 over median 5.5 = 0.636 */
	check_true("1..10 not converged at 2%", !tb_stats_converged(&s, 0.02));
	check_true("1..10 converged at 70%", tb_stats_converged(&s, 0.7));
}

static void test_outlier(void)
{
	double clean[] = { 10, 11, 12, 13, 14 };
	double dirty[] = { 10, 11, 12, 13, 1000 };
	tb_stats a, b;

	check_true("outlier compute clean", tb_stats_compute(clean, 5, &a));
	check_true("outlier compute dirty", tb_stats_compute(dirty, 5, &b));
	check_near("clean median", 12.0, a.median, EPS);
	check_near("dirty median", 12.0, b.median, EPS);
	/* |x - 12| = 2 1 0 1 2 and 2 1 0 1 988: both have median 1 */
	check_near("clean mad", 1.0, a.mad, EPS);
	check_near("dirty mad", 1.0, b.mad, EPS);
	check_near("clean mean", 12.0, a.mean, EPS);
	check_near("dirty mean", 209.2, b.mean, EPS);
	check_near("clean sd", sqrt(10.0 / 4.0), a.sd, EPS);
	/* deviations -199.2 -198.2 -197.2 -196.2 790.8 */
	check_near("dirty sd",
		   sqrt((199.2 * 199.2 + 198.2 * 198.2 + 197.2 * 197.2 + 196.2 * 196.2 + 790.8 * 790.8) / 4.0), b.sd,
		   1e-6);
	check_true("dirty sd moved far", b.sd > 100.0 * a.sd);
}

static void test_percentiles_1_to_101(void)
{
	double x[101];
	tb_stats s;
	int i;

	for (i = 0; i < 101; i++)
		x[i] = i + 1;
	check_true("1..101 compute", tb_stats_compute(x, 101, &s));
	/* position p * 100 lands exactly on an order statistic */
	check_near("1..101 median", 51.0, s.median, EPS);
	check_near("1..101 p5", 6.0, s.p5, EPS);
	check_near("1..101 p95", 96.0, s.p95, EPS);
	check_near("1..101 p99", 100.0, s.p99, EPS);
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
	check_true("n=100 compute", tb_stats_compute(x, 100, &s));
	check_true("n=100 input not modified", memcmp(copy, x, sizeof x) == 0);
	check_near("n=100 median", 50.5, s.median, EPS);
	/* r = round(50 - 1.96 * 10 / 2) = round(40.2) = 40; hi rank 101 - 40 */
	check_near("n=100 ci lo (rank 40)", 40.0, s.ci95[0], EPS);
	check_near("n=100 ci hi (rank 61)", 61.0, s.ci95[1], EPS);
	check_true("n=100 ci brackets the median", s.ci95[0] <= s.median && s.median <= s.ci95[1]);
	/* half-width 10.5 over 50.5 = 0.208 */
	check_true("n=100 wide sample not converged at 2%", !tb_stats_converged(&s, 0.02));
	check_true("n=100 wide sample converged at 25%", tb_stats_converged(&s, 0.25));
}

static void test_cv(void)
{
	double x[] = { 2, 4, 4, 4, 5, 5, 7, 9 };
	tb_stats s;

	check_true("cv compute", tb_stats_compute(x, 8, &s));
	check_near("cv mean", 5.0, s.mean, EPS);
	/* squared deviations sum to 32, over 7 */
	check_near("cv sd", sqrt(32.0 / 7.0), s.sd, EPS);
	check_near("cv", sqrt(32.0 / 7.0) / 5.0, s.cv, EPS);
}

static void test_converged(void)
{
	double tight[100], few[9];
	tb_stats s;
	int i;

	/* 10 ms with +-0.2% jitter */
	for (i = 0; i < 100; i++)
		tight[i] = 10.0 + 0.01 * ((i * 7) % 5 - 2);
	check_true("tight compute", tb_stats_compute(tight, 100, &s));
	check_true("tight converged at 2%", tb_stats_converged(&s, 0.02));
	check_true("tight converged at 0.2%", tb_stats_converged(&s, 0.002));

	for (i = 0; i < 9; i++)
		few[i] = 10.0;
	check_true("n=9 compute", tb_stats_compute(few, 9, &s));
	check_true("n=9 identical not converged", !tb_stats_converged(&s, 0.02));
	check_true("n=10 tight converged", tb_stats_compute(tight, 10, &s) && tb_stats_converged(&s, 0.02));
	check_true("NULL stats not converged", !tb_stats_converged(NULL, 0.02));
}

static void test_invalid(void)
{
	double x[] = { 1.0 };
	tb_stats s;

	check_true("n=0 fails", !tb_stats_compute(x, 0, &s));
	check_true("n=0 leaves n 0", s.n == 0);
	check_true("n=-1 fails", !tb_stats_compute(x, -1, &s));
	check_true("NULL samples fail", !tb_stats_compute(NULL, 1, &s));
	check_true("NULL out fails", !tb_stats_compute(x, 1, NULL));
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
	printf("%d checks, %d failed\n", checks, failed);
	return failed ? 1 : 0;
}

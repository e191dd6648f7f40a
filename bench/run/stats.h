/* stats.h - per-case frame-time statistics.
 *
 *   tb_stats st;
 *   tb_stats_compute(samples_ms, n, &st);          // samples are not modified
 *   if (tb_stats_converged(&st, 0.02)) stop();     // CI half-width within 2%
 *
 * The 95% confidence interval of the median is distribution-free: the order
 * statistics at ranks n/2 -+ 1.96 sqrt(n)/2 (binomial normal approximation),
 * the method hyperfine and ezbench-style tools rely on for skewed timings.
 */
#ifndef TB_STATS_H
#define TB_STATS_H

#include <stdbool.h>

typedef struct tb_stats {
	int n;
	double median, p5, p95, p99, mean, sd, mad, cv;
	double ci95[2]; /* lo, hi of the median */
} tb_stats;

/* Fills *out from n >= 1 samples; false when n < 1. Percentiles use linear
 * interpolation between order statistics; sd is the sample standard
 * deviation (n - 1); mad the median absolute deviation (unscaled); cv =
 * sd / mean. With n too small for a CI, ci95 spans min..max. */
bool tb_stats_compute(const double *samples, int n, tb_stats *out);

/* Sorts v[0..n-1] ascending. */
void tb_sort_doubles(double *v, int n);
/* The p-quantile (0..1) of sorted[0..n-1], n >= 1, by linear interpolation
 * between order statistics at position p * (n - 1) (R's and numpy's
 * default, "type 7"). */
double tb_quantile_sorted(const double *sorted, int n, double p);

/* True when there are at least 10 samples and the CI half-width
 * (hi - lo) / 2 is within rel * median. */
bool tb_stats_converged(const tb_stats *s, double rel);

#endif

/* significance.h - is one set of frame times different from another:
 * the statistics of `texbench compare` and `texbench ab`.
 *
 *   tb_ratio_ci ci;
 *   tb_bootstrap_median_ratio(&base, &new_, 2000, 0.95, TB_COMPARE_SEED, &ci);
 *   tb_mann_whitney mw;
 *   tb_mann_whitney_u(base.x, base.n, new_.x, new_.n, &mw);
 *   tb_holm(p, m, p_adjusted);                       // over every case compared
 *   tb_time_verdict v = tb_time_verdict_of(&ci, p_adjusted[i], 0.05, 0.03);
 *
 * A sample set may be made of groups (the rounds of `texbench ab`, one
 * process each): the bootstrap then resamples the groups first and the
 * samples within each chosen group second, so that the interval holds the
 * differences between processes, not only those between frames.
 *
 * Nothing here allocates what it returns; the caller owns every array.
 */
#ifndef TB_SIGNIFICANCE_H
#define TB_SIGNIFICANCE_H

#include <stdbool.h>
#include <stdint.h>

/* The seed every comparison uses: the same files give the same interval. */
#define TB_COMPARE_SEED UINT64_C(0x74657862656e6368) /* "texbench" */

/* A seeded generator (splitmix64): deterministic across machines. */
typedef struct tb_rng {
	uint64_t state;
} tb_rng;
uint64_t tb_rng_next(tb_rng *r);
/* Uniform in 0..n-1 (n >= 1), without modulo bias. */
int tb_rng_below(tb_rng *r, int n);

/* Samples in order x[0..n-1], cut into group_count groups of group_sizes[i]
 * consecutive samples (group_count 0 or 1: one group, no sizes needed;
 * the sizes must sum to n). */
typedef struct tb_sample_set {
	const double *x;
	int n;
	const int *group_sizes;
	int group_count;
} tb_sample_set;

/* The median (the mean of the two middle values when n is even, as
 * bench/run/stats.c) of x[0..n-1], reordering x; n >= 1. */
double tb_median_inplace(double *x, int n);

/* The ratio of medians median(b) / median(a) and its percentile bootstrap
 * interval at the given level (0.95): `resamples` times each set is
 * resampled with replacement (group by group when it has groups) and the
 * ratio of the resamples' medians taken. */
typedef struct tb_ratio_ci {
	double ratio;  /* of the medians of the sets as given */
	double lo, hi; /* the interval's bounds */
	int resamples;
} tb_ratio_ci;
/* False when a set is empty, a median is not positive, resamples < 1 or
 * memory runs out (*out untouched). */
bool tb_bootstrap_median_ratio(const tb_sample_set *a, const tb_sample_set *b, int resamples, double level,
			       uint64_t seed, tb_ratio_ci *out);

/* The Mann-Whitney U test of a against b, two-sided, by the normal
 * approximation with the tie correction of the variance and a continuity
 * correction of 0.5 (scipy.stats.mannwhitneyu's "asymptotic" method):
 * u is U of a (the count of pairs with a > b, ties a half), z its standard
 * score, p the two-sided p-value (1 when every value is tied). */
typedef struct tb_mann_whitney {
	double u, z, p;
} tb_mann_whitney;
/* False when either set is empty or memory runs out. */
bool tb_mann_whitney_u(const double *a, int na, const double *b, int nb, tb_mann_whitney *out);

/* Holm-Bonferroni: the adjusted p-values of m tests (adjusted[i] for p[i];
 * reject test i at level alpha when adjusted[i] <= alpha). p and adjusted
 * may be the same array. False when memory runs out. */
bool tb_holm(const double *p, int m, double *adjusted);

/* A case's time verdict from its interval and corrected p-value, with a
 * threshold t (0.03: 3%): the band of "no real change" is [1/(1+t), 1+t]
 * (symmetric on a log scale, so A slower than B is B faster than A). */
typedef enum {
	TB_TIME_SAME = 0, /* the interval lies within the band */
	TB_TIME_SLOWER,   /* the corrected test rejects and the interval lies above 1+t */
	TB_TIME_FASTER,   /* the corrected test rejects and the interval lies below 1/(1+t) */
	TB_TIME_UNKNOWN,  /* anything else: run more */
} tb_time_verdict;
tb_time_verdict tb_time_verdict_of(const tb_ratio_ci *ci, double p_adjusted, double alpha, double threshold);
const char *tb_time_verdict_name(tb_time_verdict v);

#endif

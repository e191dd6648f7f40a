/* significance.c - bootstrap interval of a ratio of medians, the
 * Mann-Whitney U test, Holm-Bonferroni and the verdict they give
 * (bench/run/significance.h).
 *
 * The bootstrap is the percentile method (Efron and Tibshirani 1993, ch.
 * 13): cheap, and for a ratio of medians of a few hundred frame times as
 * good as the refinements. A resample is kept as a count per rank of the
 * sorted set and its median read off the counts, O(n) without comparisons,
 * so 2000 resamples of a full suite's hundreds of cases take seconds.
 */
#include "bench/run/significance.h"

#include "bench/run/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

uint64_t tb_rng_next(tb_rng *r)
{
	uint64_t z = (r->state += UINT64_C(0x9e3779b97f4a7c15));
	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	return z ^ (z >> 31);
}

int tb_rng_below(tb_rng *r, int n)
{
	/* Lemire's multiply-and-shift (2019) on 32 random bits, rejecting the
	 * few products that would make some values likelier: unbiased, and no
	 * division in the common case (the bootstrap draws millions). */
	uint32_t range = (uint32_t)n;
	uint64_t m = (tb_rng_next(r) >> 32) * (uint64_t)range;
	if ((uint32_t)m < range) {
		uint32_t floor = (uint32_t)-range % range;
		while ((uint32_t)m < floor)
			m = (tb_rng_next(r) >> 32) * (uint64_t)range;
	}
	return (int)(m >> 32);
}

/* Moves the k-th smallest of x[0..n-1] to x[k], smaller ones before it. */
static double select_kth(double *x, int n, int k)
{
	int lo = 0, hi = n - 1;
	while (lo < hi) {
		double pivot = x[lo + (hi - lo) / 2];
		int i = lo, j = hi;
		while (i <= j) {
			while (x[i] < pivot)
				i++;
			while (x[j] > pivot)
				j--;
			if (i <= j) {
				double t = x[i];
				x[i++] = x[j];
				x[j--] = t;
			}
		}
		if (k <= j)
			hi = j;
		else if (k >= i)
			lo = i;
		else
			break;
	}
	return x[k];
}

double tb_median_inplace(double *x, int n)
{
	int k = n / 2;
	double upper = select_kth(x, n, k);
	if (n % 2)
		return upper;
	/* even: the largest of the lower half, which selection left before k */
	double lower = x[0];
	for (int i = 1; i < k; i++)
		if (x[i] > lower)
			lower = x[i];
	return (lower + upper) / 2;
}

/* A value with an integer beside it (its set, its index), sorted by value,
 * then by the integer. */
typedef struct keyed {
	double v;
	int tag;
} keyed;

static int cmp_keyed(const void *pa, const void *pb)
{
	const keyed *a = pa, *b = pb;
	if (a->v != b->v)
		return a->v < b->v ? -1 : 1;
	return (a->tag > b->tag) - (a->tag < b->tag);
}

static bool groups_valid(const tb_sample_set *s)
{
	if (s->group_count <= 1)
		return true;
	int sum = 0;
	for (int g = 0; g < s->group_count; g++) {
		if (s->group_sizes[g] < 1)
			return false;
		sum += s->group_sizes[g];
	}
	return sum == s->n;
}

/* A set ready to resample: its values sorted, each sample's rank among
 * them and where each group starts. A resample is a count per rank, so its
 * median is read off the counts in one pass: no copy, no selection. */
typedef struct prepared {
	const tb_sample_set *s;
	double *sorted;
	int *rank;   /* rank[i]: sample i's place in sorted */
	int *starts; /* group g's first sample */
	int *counts; /* per rank: how often a resample drew it */
} prepared;

static void prepared_free(prepared *p)
{
	free(p->sorted);
	free(p->rank);
	free(p->starts);
	free(p->counts);
}

static bool prepare(prepared *p, const tb_sample_set *s)
{
	int n = s->n, groups = s->group_count > 1 ? s->group_count : 1;
	*p = (prepared){ .s = s,
			 .sorted = malloc(sizeof *p->sorted * (size_t)n),
			 .rank = malloc(sizeof *p->rank * (size_t)n),
			 .starts = malloc(sizeof *p->starts * (size_t)groups),
			 .counts = malloc(sizeof *p->counts * (size_t)n) };
	keyed *order = malloc(sizeof *order * (size_t)n);
	if (!p->sorted || !p->rank || !p->starts || !p->counts || !order) {
		free(order);
		prepared_free(p);
		return false;
	}
	for (int i = 0; i < n; i++)
		order[i] = (keyed){ s->x[i], i };
	qsort(order, (size_t)n, sizeof *order, cmp_keyed);
	for (int i = 0; i < n; i++) {
		p->sorted[i] = order[i].v;
		p->rank[order[i].tag] = i;
	}
	free(order);
	p->starts[0] = 0;
	for (int g = 1; g < groups; g++)
		p->starts[g] = p->starts[g - 1] + s->group_sizes[g - 1];
	return true;
}

/* The median of one resample of p: n draws with replacement, or as many
 * groups drawn with replacement and each drawn group's size of its
 * samples. */
static double resample_median(prepared *p, tb_rng *r)
{
	const tb_sample_set *s = p->s;
	memset(p->counts, 0, sizeof *p->counts * (size_t)s->n);
	int len = 0;
	if (s->group_count <= 1) {
		for (int i = 0; i < s->n; i++)
			p->counts[p->rank[tb_rng_below(r, s->n)]]++;
		len = s->n;
	} else {
		for (int g = 0; g < s->group_count; g++) {
			int pick = tb_rng_below(r, s->group_count), size = s->group_sizes[pick];
			for (int i = 0; i < size; i++)
				p->counts[p->rank[p->starts[pick] + tb_rng_below(r, size)]]++;
			len += size;
		}
	}
	/* the values at places (len - 1) / 2 and len / 2 of the sorted resample */
	int lower = (len - 1) / 2, upper = len / 2, seen = 0;
	double lo = 0;
	for (int i = 0; i < s->n; i++) {
		int before = seen;
		seen += p->counts[i];
		if (before <= lower && lower < seen)
			lo = p->sorted[i];
		if (upper < seen)
			return (lo + p->sorted[i]) / 2;
	}
	return lo; /* not reached: upper < len */
}

bool tb_bootstrap_median_ratio(const tb_sample_set *a, const tb_sample_set *b, int resamples, double level,
			       uint64_t seed, tb_ratio_ci *out)
{
	if (a->n < 1 || b->n < 1 || resamples < 1 || !groups_valid(a) || !groups_valid(b) || !(level > 0 && level < 1))
		return false;
	prepared pa, pb;
	if (!prepare(&pa, a))
		return false;
	if (!prepare(&pb, b)) {
		prepared_free(&pa);
		return false;
	}
	double *ratios = malloc(sizeof *ratios * (size_t)resamples);
	/* the medians of the sets as given (the mean of the middle two when even) */
	double ma = (pa.sorted[(a->n - 1) / 2] + pa.sorted[a->n / 2]) / 2;
	double mb = (pb.sorted[(b->n - 1) / 2] + pb.sorted[b->n / 2]) / 2;
	bool ok = ratios && ma > 0 && mb > 0;
	if (!ok)
		goto out_free;
	tb_rng r = { seed };
	for (int i = 0; i < resamples; i++) {
		double ra = resample_median(&pa, &r);
		double rb = resample_median(&pb, &r);
		ratios[i] = ra > 0 ? rb / ra : INFINITY;
	}
	tb_sort_doubles(ratios, resamples);
	*out = (tb_ratio_ci){ .ratio = mb / ma,
			      .lo = tb_quantile_sorted(ratios, resamples, (1 - level) / 2),
			      .hi = tb_quantile_sorted(ratios, resamples, 1 - (1 - level) / 2),
			      .resamples = resamples };
out_free:
	free(ratios);
	prepared_free(&pa);
	prepared_free(&pb);
	return ok;
}

bool tb_mann_whitney_u(const double *a, int na, const double *b, int nb, tb_mann_whitney *out)
{
	if (na < 1 || nb < 1)
		return false;
	int n = na + nb;
	keyed *all = malloc(sizeof *all * (size_t)n);
	if (!all)
		return false;
	for (int i = 0; i < na; i++)
		all[i] = (keyed){ a[i], 1 };
	for (int i = 0; i < nb; i++)
		all[na + i] = (keyed){ b[i], 0 };
	qsort(all, (size_t)n, sizeof *all, cmp_keyed);
	/* midranks; ties add t^3 - t to the correction of the variance */
	double rank_sum_a = 0, ties = 0;
	for (int i = 0; i < n;) {
		int j = i;
		while (j + 1 < n && all[j + 1].v == all[i].v)
			j++;
		double midrank = (i + j) / 2.0 + 1, t = j - i + 1;
		for (int k = i; k <= j; k++)
			rank_sum_a += all[k].tag ? midrank : 0; /* tag 1: from a */
		ties += t * t * t - t;
		i = j + 1;
	}
	free(all);
	double u = rank_sum_a - na * (na + 1.0) / 2, mean = na * (double)nb / 2;
	double var = na * (double)nb / 12 * ((n + 1) - ties / ((double)n * (n - 1)));
	out->u = u;
	if (!(var > 0)) { /* every value tied: no evidence either way */
		out->z = 0;
		out->p = 1;
		return true;
	}
	double d = fabs(u - mean) - 0.5;
	out->z = (d > 0 ? d : 0) / sqrt(var) * (u < mean ? -1 : 1);
	out->p = erfc(fabs(out->z) / sqrt(2.0));
	if (out->p > 1)
		out->p = 1;
	return true;
}

bool tb_holm(const double *p, int m, double *adjusted)
{
	if (m < 1)
		return true;
	keyed *order = malloc(sizeof *order * (size_t)m);
	if (!order)
		return false;
	for (int i = 0; i < m; i++)
		order[i] = (keyed){ p[i], i };
	qsort(order, (size_t)m, sizeof *order, cmp_keyed);
	/* the k-th smallest times m - k, held non-decreasing and at most 1 */
	double running = 0;
	for (int k = 0; k < m; k++) {
		double v = order[k].v * (m - k);
		if (v > 1)
			v = 1;
		if (v > running)
			running = v;
		adjusted[order[k].tag] = running;
	}
	free(order);
	return true;
}

tb_time_verdict tb_time_verdict_of(const tb_ratio_ci *ci, double p_adjusted, double alpha, double threshold)
{
	double up = 1 + threshold, down = 1 / (1 + threshold);
	if (ci->lo >= down && ci->hi <= up)
		return TB_TIME_SAME;
	if (p_adjusted <= alpha && ci->lo > up)
		return TB_TIME_SLOWER;
	if (p_adjusted <= alpha && ci->hi < down)
		return TB_TIME_FASTER;
	return TB_TIME_UNKNOWN;
}

const char *tb_time_verdict_name(tb_time_verdict v)
{
	static const char *const names[] = { "same", "slower", "faster", "unknown" };
	return (unsigned)v < sizeof names / sizeof names[0] ? names[v] : "unknown";
}

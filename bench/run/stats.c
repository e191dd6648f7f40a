/* stats.c - per-case frame-time statistics (bench/run/stats.h).
 *
 * Everything is computed from one sorted copy of the samples, so the caller's
 * array is never touched. Percentiles interpolate linearly between order
 * statistics at position p * (n - 1) (the "type 7" rule of R and numpy).
 * The median's 95% CI takes the order statistics at 1-based ranks
 * r = round(n/2 - 1.96 sqrt(n)/2) and n + 1 - r (Conover's symmetric form of
 * n/2 -+ 1.96 sqrt(n)/2); when r < 1 the sample is too small and the CI is
 * min..max.
 */
#include "bench/run/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;

	return (a > b) - (a < b);
}

void tb_sort_doubles(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp_double);
}

double tb_quantile_sorted(const double *sorted, int n, double p)
{
	double pos = p * (double)(n - 1);
	int i = (int)floor(pos);
	double frac = pos - (double)i;

	if (i >= n - 1)
		return sorted[n - 1];
	return sorted[i] + frac * (sorted[i + 1] - sorted[i]);
}

bool tb_stats_compute(const double *samples, int n, tb_stats *out)
{
	double *v, sum = 0.0, ss = 0.0;
	int i, r;

	if (!out)
		return false;
	memset(out, 0, sizeof *out);
	if (!samples || n < 1)
		return false;
	v = malloc((size_t)n * sizeof *v);
	if (!v)
		return false;
	memcpy(v, samples, (size_t)n * sizeof *v);
	tb_sort_doubles(v, n);

	out->n = n;
	out->median = tb_quantile_sorted(v, n, 0.5);
	out->p5 = tb_quantile_sorted(v, n, 0.05);
	out->p95 = tb_quantile_sorted(v, n, 0.95);
	out->p99 = tb_quantile_sorted(v, n, 0.99);

	for (i = 0; i < n; i++)
		sum += v[i];
	out->mean = sum / n;
	for (i = 0; i < n; i++)
		ss += (v[i] - out->mean) * (v[i] - out->mean);
	out->sd = n > 1 ? sqrt(ss / (n - 1)) : 0.0;
	out->cv = out->mean != 0.0 ? out->sd / out->mean : 0.0;

	r = (int)lround(n / 2.0 - 1.96 * sqrt((double)n) / 2.0);
	if (r < 1) {
		out->ci95[0] = v[0];
		out->ci95[1] = v[n - 1];
	} else {
		out->ci95[0] = v[r - 1];
		out->ci95[1] = v[n - r];
	}

	/* MAD last: v is reused for the absolute deviations. */
	for (i = 0; i < n; i++)
		v[i] = fabs(v[i] - out->median);
	tb_sort_doubles(v, n);
	out->mad = tb_quantile_sorted(v, n, 0.5);

	free(v);
	return true;
}

bool tb_stats_converged(const tb_stats *s, double rel)
{
	if (!s || s->n < 10)
		return false;
	return (s->ci95[1] - s->ci95[0]) / 2.0 <= rel * fabs(s->median);
}

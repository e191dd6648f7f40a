/* compare.c - `texbench compare BASE NEW`: what changed between two runs
 * (reports/compare.h), the comparison `texbench ab` ends with.
 *
 * Cases are matched by case name and backend. For each pair:
 * - conformance: a status that got worse is a regression (PASS to FAIL,
 *   anything to CRASH or TIMEOUT), one that got better a fix; the others
 *   (PASS to QUALITY_WARNING, to NOT_SUPPORTED) are changes; cases in one
 *   run only are listed;
 * - time: the ratio of the medians NEW/BASE of frame_ms.samples, its 95%
 *   percentile bootstrap interval (2000 resamples, one fixed seed: the
 *   same files give the same answer), the Mann-Whitney U test's p-value,
 *   Holm-Bonferroni over every case tested; slower or faster only when the
 *   corrected test rejects at 5% and the whole interval lies beyond the
 *   threshold, same when the interval lies within it, and otherwise
 *   "unknown: run more", as it is when either run is unstable or has fewer
 *   than 10 samples, or was timed on a busy machine (bench/run/busy.h: a
 *   round whose frames are "stable": false with timing.machine.busy;
 *   such rounds are left out of a side's pool while it has others, so that
 *   `ab --max-rounds` can replace them, and make the verdict unknown when
 *   a side has no other);
 * - quality: the mean FLIP against the ideal, a change beyond
 *   --flip-threshold reported (worse counts as a regression);
 * - warned pixels (verify.warned_pixels, those passing only the relaxed
 *   profile: what a QUALITY_WARNING counts, which no status change shows):
 *   NEW beyond max(10 x BASE, BASE + 16) is a regression (the rule and its
 *   reasons: tb_warned_limit, bench/run/expect.h), so that 146 -> 1500 is
 *   one and 0 -> 3 or 146 -> 160 is not; with several rounds a side's
 *   count is its largest.
 * The differences of environment (version, driver, LP_NUM_THREADS, size,
 * suite, command line) come first. A side may be several files, the
 * rounds of `texbench ab`: their samples pooled, one group per round
 * (bench/run/significance.h).
 * This file judges; compare_load.c reads the sides and their environments,
 * compare_write.c writes the table, JSON and JUnit (compare_impl.h).
 */
#include "compare_impl.h"

#include "report.h"
#include "writers.h"

#include "bench/run/busy.h"   /* tb_busy_case: a round timed on a busy machine */
#include "bench/run/expect.h" /* tb_warned_limit: the warned-pixels rule --expect shares */
#include "bench/run/significance.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

tb__compare_options tb__compare_defaults(const char *command)
{
	return (tb__compare_options){ .threshold = 0.03,
				      .flip_threshold = 0.01,
				      .alpha = 0.05,
				      .resamples = 2000,
				      .command = command,
				      .base_label = "BASE",
				      .new_label = "NEW" };
}

/* A fraction: "3%", "0.03"; within lo..hi. */
static bool parse_fraction(const char *s, double lo, double hi, double *out)
{
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	if (end == s || errno)
		return false;
	if (*end == '%') {
		v /= 100;
		end++;
	}
	if (*end || !(v >= lo && v <= hi))
		return false;
	*out = v;
	return true;
}

int tb__compare_option(tb__compare_options *o, int argc, char **argv, int *i)
{
	const char *a = argv[*i];
	bool threshold = strcmp(a, "--threshold") == 0, flip = strcmp(a, "--flip-threshold") == 0;
	bool json = strcmp(a, "--json") == 0, junit = strcmp(a, "--junit") == 0;
	if (!threshold && !flip && !json && !junit)
		return 0;
	if (*i + 1 >= argc) {
		fprintf(stderr, "texbench %s: option '%s' needs a value\n", o->command, a);
		return 2;
	}
	const char *v = argv[++*i];
	if (threshold && !parse_fraction(v, 0.001, 1, &o->threshold)) {
		fprintf(stderr, "texbench %s: --threshold: bad value '%s' (expected a fraction 0.001..1 or a "
				"percentage such as 3%%)\n", o->command, v);
		return 2;
	}
	if (flip && !parse_fraction(v, 0, 1, &o->flip_threshold)) {
		fprintf(stderr, "texbench %s: --flip-threshold: bad value '%s' (expected a FLIP difference 0..1, "
				"e.g. 0.01)\n", o->command, v);
		return 2;
	}
	if (json)
		o->json_path = v;
	if (junit)
		o->junit_path = v;
	return 1;
}

/* --- the comparison of one case --- */

const char *const tb__change_names[] = { "same", "regression", "changed", "fix", "only_base", "only_new" };



static change status_change(const side_case *b, const side_case *n)
{
	if (strcmp(b->status_name, n->status_name) == 0)
		return CH_NONE;
	bool bf = tb_status_fails_run(b->status), nf = tb_status_fails_run(n->status);
	if (n->status == TB_STATUS_CRASH || n->status == TB_STATUS_TIMEOUT)
		return CH_REGRESSION;
	if (nf)
		return !bf || tb_status_rank(n->status) > tb_status_rank(b->status) ? CH_REGRESSION : CH_CHANGED;
	return bf ? CH_FIX : CH_CHANGED;
}

/* The interval and the test of a pair both timed (the verdict waits for
 * Holm over every case); false when memory runs out. */
static bool time_test(row *r, const tb__compare_options *o)
{
	const side_case *b = r->b, *n = r->n;
	tb_sample_set sb = { b->x, b->n, b->groups, b->timed }, sn = { n->x, n->n, n->groups, n->timed };
	if (!tb_bootstrap_median_ratio(&sb, &sn, o->resamples, 0.95, TB_COMPARE_SEED, &r->ci) ||
	    !tb_mann_whitney_u(b->x, b->n, n->x, n->n, &r->mw))
		return false;
	r->tested = true;
	return true;
}

/* Unstable: more than half of a side's timed rounds (one round: that
 * one). With several rounds the bootstrap resamples them, so the spread
 * an unstable round adds is in the interval already; only a side most of
 * whose rounds disagreed within themselves has no number to give. */
bool tb__cmp_unstable(const side_case *c)
{
	return c->timed > 0 && 2 * c->unstable > c->timed;
}

static void unstable_why(const side_case *c, const char *label, char *out, size_t len)
{
	if (c->timed == 1)
		snprintf(out, len, "unstable in %s (%.200s)", label, c->unstable_why);
	else
		snprintf(out, len, "unstable in %s: %d of %d rounds (first: %.180s)", label, c->unstable, c->timed,
			 c->unstable_why);
}

/* Rounds timed, pooled or not. */
int tb__cmp_rounds_timed(const side_case *c)
{
	return c->timed + (c->all_busy ? 0 : c->busy);
}

static void busy_why(const side_case *c, const char *label, char *out, size_t len)
{
	if (c->busy == 1)
		snprintf(out, len, "%.8s was timed on a busy machine (%.200s)", label, c->busy_why);
	else
		snprintf(out, len, "every round of %.8s (%d) was timed on a busy machine (first: %.180s)", label, c->busy,
			 c->busy_why);
}

/* The verdict of a tested pair after Holm, with what to run more of. */
static void time_verdict(row *r, const tb__compare_options *o, const char *lb, const char *ln)
{
	char w[260];
	double t = o->threshold;
	r->verdict = TB_TIME_UNKNOWN;
	if (r->b->all_busy || r->n->all_busy) {
		busy_why(r->b->all_busy ? r->b : r->n, r->b->all_busy ? lb : ln, w, sizeof w);
		snprintf(r->why, sizeof r->why, "run more, on an idle machine: %s", w);
		return;
	}
	if (tb__cmp_unstable(r->b) || tb__cmp_unstable(r->n)) {
		unstable_why(tb__cmp_unstable(r->b) ? r->b : r->n, tb__cmp_unstable(r->b) ? lb : ln, w, sizeof w);
		snprintf(r->why, sizeof r->why, "run more: %s", w);
		return;
	}
	if (r->b->n < MIN_SAMPLES || r->n->n < MIN_SAMPLES) {
		snprintf(r->why, sizeof r->why, "run more: too few samples (%s %d, %s %d; at least %d each)", lb,
			 r->b->n, ln, r->n->n, MIN_SAMPLES);
		return;
	}
	r->verdict = tb_time_verdict_of(&r->ci, r->p_holm, o->alpha, t);
	if (r->verdict != TB_TIME_UNKNOWN)
		return;
	if ((r->ci.lo > 1 + t || r->ci.hi < 1 / (1 + t)))
		snprintf(r->why, sizeof r->why,
			 "run more: the interval lies beyond the threshold but the corrected test does not reject "
			 "(p %.3g after Holm over the cases, above %.3g)", r->p_holm, o->alpha);
	else
		snprintf(r->why, sizeof r->why, "run more: the interval [%.3f, %.3f] straddles the threshold (%.3f or %.3f)",
			 r->ci.lo, r->ci.hi, 1 / (1 + t), 1 + t);
}

bool tb__cmp_regressed(const row *r)
{
	return r->status == CH_REGRESSION || (r->tested && r->verdict == TB_TIME_SLOWER) || r->quality > 0 ||
	       r->warned_grew;
}

/* Conformance order: regressions worst first (NEW's rank, then BASE's
 * best), changes, fixes, then the cases in one run only. */
int tb__cmp_cmp_conformance(const void *pa, const void *pb)
{
	const row *a = *(const row *const *)pa, *b = *(const row *const *)pb;
	static const int order[] = { [CH_REGRESSION] = 0, [CH_CHANGED] = 1, [CH_FIX] = 2, [CH_ONLY_BASE] = 3,
				     [CH_ONLY_NEW] = 4, [CH_NONE] = 5 };
	if (order[a->status] != order[b->status])
		return order[a->status] - order[b->status];
	if (a->b && a->n && b->b && b->n) {
		int ra = tb_status_rank(a->n->status), rb = tb_status_rank(b->n->status);
		if (ra != rb)
			return rb - ra;
		ra = tb_status_rank(a->b->status);
		rb = tb_status_rank(b->b->status);
		if (ra != rb)
			return ra - rb;
	}
	return 0;
}

/* Time order: slower (largest first), faster (largest change first),
 * unknown, same. */
int tb__cmp_cmp_time(const void *pa, const void *pb)
{
	const row *a = *(const row *const *)pa, *b = *(const row *const *)pb;
	static const int order[] = { [TB_TIME_SLOWER] = 0, [TB_TIME_FASTER] = 1, [TB_TIME_UNKNOWN] = 2,
				     [TB_TIME_SAME] = 3 };
	if (order[a->verdict] != order[b->verdict])
		return order[a->verdict] - order[b->verdict];
	double ka = fabs(log(a->ci.ratio)), kb = fabs(log(b->ci.ratio));
	return (kb > ka) - (kb < ka);
}


int tb__compare_files(const tb__compare_options *o, char **base, int nbase, char **new_, int nnew, int *unknown)
{
	side sb = { 0 }, sn = { 0 };
	int rc = 2;
	row *rows = NULL;
	row **order = NULL;
	double *p = NULL;
	diffs d = { 0 };
	if (!tb__cmp_side_load(&sb, o, o->base_label, base, nbase) || !tb__cmp_side_load(&sn, o, o->new_label, new_, nnew)) {
		tb__cmp_side_free(&sb);
		tb__cmp_side_free(&sn);
		return 2;
	}
	int cap = sb.count + sn.count;
	rows = calloc((size_t)cap + 1, sizeof *rows);
	order = calloc((size_t)cap + 1, sizeof *order);
	p = calloc((size_t)cap + 1, sizeof *p);
	if (!rows || !order || !p)
		goto out_of_memory;
	int count = 0, tested = 0;
	counts k = { 0 };
	for (int i = 0; i < sb.count; i++) {
		row *r = &rows[count++];
		r->b = &sb.cases[i];
		r->n = tb__cmp_find_case(&sn, r->b->name, r->b->backend);
		if (!r->n) {
			r->status = CH_ONLY_BASE;
			k.only_base++;
			continue;
		}
		r->n->matched = true;
		k.compared++;
		r->status = status_change(r->b, r->n);
		if (r->b->timed && r->n->timed) {
			if (!time_test(r, o))
				goto out_of_memory;
			p[tested++] = r->mw.p;
		}
		if (r->b->flip >= 0 && r->n->flip >= 0) {
			r->has_flip = true;
			r->flip_delta = r->n->flip - r->b->flip;
			r->quality = r->flip_delta > o->flip_threshold ? 1 : r->flip_delta < -o->flip_threshold ? -1 : 0;
		}
		r->warned_grew = r->b->warned >= 0 && r->n->warned > tb_warned_limit(r->b->warned);
	}
	for (int i = 0; i < sn.count; i++)
		if (!sn.cases[i].matched) {
			rows[count] = (row){ .n = &sn.cases[i], .status = CH_ONLY_NEW };
			count++;
			k.only_new++;
		}
	if (!tb_holm(p, tested, p))
		goto out_of_memory;
	for (int i = 0, t = 0; i < count; i++) {
		row *r = &rows[i];
		order[i] = r;
		if (r->tested) {
			r->p_holm = p[t++];
			time_verdict(r, o, o->base_label, o->new_label);
			k.slower += r->verdict == TB_TIME_SLOWER;
			k.faster += r->verdict == TB_TIME_FASTER;
			k.same += r->verdict == TB_TIME_SAME;
			k.unknown += r->verdict == TB_TIME_UNKNOWN;
		}
		k.status_regressions += r->status == CH_REGRESSION;
		k.fixes += r->status == CH_FIX;
		k.changed += r->status == CH_CHANGED;
		k.worse_quality += r->quality > 0;
		k.warned_regressions += r->warned_grew;
		k.better_quality += r->quality < 0;
	}
	tb__cmp_environment_diffs(&d, &sb, &sn);
	if (unknown)
		*unknown = k.unknown;
	rc = tb__cmp_regressions(&k) ? 1 : 0;
	if (o->quiet)
		goto out_free;
	tb__cmp_print_table(stdout, o, &sb, &sn, &d, order, count, tested, &k);
	/* the files in case order, as the runs listed them */
	for (int i = 0; i < count; i++)
		order[i] = &rows[i];
	if (o->json_path && !tb__cmp_write_json(o->json_path, o, &sb, &sn, &d, order, count, &k))
		rc = 2;
	if (o->junit_path && !tb__cmp_write_junit(o->junit_path, o, order, count, &k))
		rc = 2;
	goto out_free;
out_of_memory:
	fprintf(stderr, "texbench %s: out of memory comparing %d and %d cases\n", o->command, sb.count, sn.count);
	rc = 2;
out_free:
	free(d.items);
	free(rows);
	free(order);
	free(p);
	tb__cmp_side_free(&sb);
	tb__cmp_side_free(&sn);
	return rc;
}

int tb_compare_main(int argc, char **argv)
{
	tb__compare_options o = tb__compare_defaults("compare");
	char *paths[2];
	int count = 0;
	for (int i = 2; i < argc; i++) {
		int taken = tb__compare_option(&o, argc, argv, &i);
		if (taken == 2)
			return 2;
		if (taken)
			continue;
		if (argv[i][0] == '-' || count == 2) {
			fprintf(stderr, "texbench compare: %s '%s' (usage: texbench compare BASE NEW [--threshold 3%%] "
					"[--flip-threshold 0.01] [--json F] [--junit F])\n",
				argv[i][0] == '-' ? "unknown option" : "a third results file", argv[i]);
			return 2;
		}
		paths[count++] = argv[i];
	}
	if (count != 2) {
		fprintf(stderr, "texbench compare: expected two results (BASE NEW: each a results.json or the folder "
				"holding it), got %d\n", count);
		return 2;
	}
	return tb__compare_files(&o, &paths[0], 1, &paths[1], 1, NULL);
}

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
 */
#include "compare.h"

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

enum { MIN_SAMPLES = 10 };

/* One case on one backend, over a side's files (rounds). */
typedef struct side_case {
	const char *name, *backend;
	tb_status status;          /* the worst over the rounds */
	const char *status_name;   /* its name ("unknown" when texbench does not know it) */
	const char *reason;
	int rounds, unstable, timed; /* rounds with this case, unstable ones, timed ones */
	const char *unstable_why;  /* the first unstable round's stable_reason */
	double *x;                 /* every pooled round's samples, in order */
	int n, cap;
	int *groups;               /* samples per pooled round */
	int busy;                  /* rounds timed on a busy machine: not pooled, unless every round was */
	const char *busy_why;      /* the first busy round's stable_reason */
	double *bx;                /* the busy rounds' samples, groups, rounds (pooled when there is no other) */
	int bn, bcap, *bgroups, btimed;
	bool all_busy;             /* the pool is the busy rounds': no verdict */
	double flip;               /* the first round's mean FLIP; < 0 none */
	long warned;               /* the largest verify.warned_pixels over the rounds; < 0 none recorded */
	bool matched;
} side_case;

typedef struct side {
	const char *label; /* "BASE", "NEW", "A", "B" */
	char **paths;      /* the results files read (folders resolved) */
	cJSON **docs;
	int file_count;
	side_case *cases;
	int count, cap;
} side;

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

/* --- reading a side --- */

static side_case *find_case(side *s, const char *name, const char *backend)
{
	for (int i = 0; i < s->count; i++)
		if (strcmp(s->cases[i].name, name) == 0 && strcmp(s->cases[i].backend, backend) == 0)
			return &s->cases[i];
	return NULL;
}

static side_case *add_case(side *s, const char *name, const char *backend)
{
	if (s->count == s->cap) {
		int cap = s->cap ? s->cap * 2 : 64;
		side_case *more = realloc(s->cases, sizeof *more * (size_t)cap);
		if (!more)
			return NULL;
		s->cases = more;
		s->cap = cap;
	}
	side_case *c = &s->cases[s->count++];
	*c = (side_case){ .name = name, .backend = backend, .flip = -1, .warned = -1 };
	return c;
}

/* Adds one round's record of a case to the side; false with the reason
 * (naming the file and the case) when its times cannot be used. */
static bool add_record(side *s, const char *path, const cJSON *rec, char *err, size_t errlen)
{
	const char *name = tb__str(rec, "case"), *backend = tb__str(rec, "backend");
	if (!name[0] || !backend[0]) {
		snprintf(err, errlen, "'%.300s': a case without \"case\" or \"backend\" (expected both names, as texbench "
				      "run writes them)", path);
		return false;
	}
	side_case *c = find_case(s, name, backend);
	if (!c && !(c = add_case(s, name, backend)))
		goto out_of_memory;
	tb_status st = tb__status(rec);
	if (c->rounds == 0 || tb_status_rank(st) > tb_status_rank(c->status)) {
		c->status = st;
		c->status_name = st < TB_STATUS_COUNT ? tb_status_name(st) : "unknown";
		c->reason = tb__str(rec, "reason");
	}
	c->rounds++;
	if (c->flip < 0)
		c->flip = tb__quality(rec, "flip_mean");
	const cJSON *warned = cJSON_GetObjectItemCaseSensitive(tb__obj(rec, "verify"), "warned_pixels");
	if (cJSON_IsNumber(warned) && warned->valuedouble >= 0 && (long)warned->valuedouble > c->warned)
		c->warned = (long)warned->valuedouble;
	const cJSON *frame = tb__obj(rec, "frame_ms");
	if (!frame)
		return true; /* not timed: NOT_SUPPORTED, a crash... */
	const cJSON *samples = cJSON_GetObjectItemCaseSensitive(frame, "samples");
	int n = cJSON_GetArraySize(samples);
	if (!cJSON_IsArray(samples) || n < 1) {
		snprintf(err, errlen, "'%.300s': case '%.120s' on %.20s has frame_ms but no frame_ms.samples (expected "
				      "the timed samples, as texbench run writes them, to compare times)", path, name, backend);
		return false;
	}
	bool busy = tb_busy_case(rec, NULL);
	double **x = busy ? &c->bx : &c->x;
	int *have = busy ? &c->bn : &c->n, *cap = busy ? &c->bcap : &c->cap, **groups = busy ? &c->bgroups : &c->groups;
	int *timed = busy ? &c->btimed : &c->timed;
	if (*have + n > *cap) {
		int more_cap = *cap ? *cap : 256;
		while (more_cap < *have + n)
			more_cap *= 2;
		double *more = realloc(*x, sizeof *more * (size_t)more_cap);
		if (!more)
			goto out_of_memory;
		*x = more;
		*cap = more_cap;
	}
	int *more_groups = realloc(*groups, sizeof *more_groups * (size_t)(*timed + 1));
	if (!more_groups)
		goto out_of_memory;
	*groups = more_groups;
	const cJSON *v;
	int k = 0;
	cJSON_ArrayForEach(v, samples)
	{
		if (!cJSON_IsNumber(v) || !(v->valuedouble > 0) || !isfinite(v->valuedouble)) {
			snprintf(err, errlen, "'%.300s': case '%.120s' on %.20s: frame_ms.samples[%d] is not a positive "
					      "number of milliseconds", path, name, backend, k);
			return false;
		}
		(*x)[*have + k++] = v->valuedouble;
	}
	*have += n;
	(*groups)[(*timed)++] = n;
	if (busy && c->busy++ == 0)
		c->busy_why = tb__str(rec, "stable_reason");
	else if (!busy && cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(rec, "stable")) && c->unstable++ == 0)
		c->unstable_why = tb__str(rec, "stable_reason");
	return true;
out_of_memory:
	snprintf(err, errlen, "'%.300s': out of memory", path);
	return false;
}

/* A case every round of which was timed on a busy machine: its busy
 * rounds become its pool (their times are shown, no verdict is given). */
static void pool_busy_rounds(side_case *c)
{
	if (c->timed > 0 || c->btimed == 0)
		return;
	double *x = c->x;
	int *groups = c->groups, cap = c->cap;
	c->x = c->bx;
	c->n = c->bn;
	c->cap = c->bcap;
	c->groups = c->bgroups;
	c->timed = c->btimed;
	c->bx = x;
	c->bn = 0;
	c->bcap = cap;
	c->bgroups = groups;
	c->btimed = 0;
	c->all_busy = true;
}

/* A results.json, or the folder holding one. */
static char *resolve(const char *path)
{
	struct stat st;
	char *out = malloc(strlen(path) + sizeof "/results.json");
	if (out)
		sprintf(out, stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? "%s/results.json" : "%s", path);
	return out;
}

static void side_free(side *s)
{
	for (int i = 0; i < s->count; i++) {
		free(s->cases[i].x);
		free(s->cases[i].groups);
		free(s->cases[i].bx);
		free(s->cases[i].bgroups);
	}
	for (int i = 0; i < s->file_count; i++) {
		free(s->paths[i]);
		cJSON_Delete(s->docs[i]);
	}
	free(s->cases);
	free(s->paths);
	free(s->docs);
	*s = (side){ 0 };
}

/* Reads a side's files; false with the reason printed. */
static bool side_load(side *s, const tb__compare_options *o, const char *label, char **paths, int count)
{
	*s = (side){ .label = label };
	s->paths = calloc((size_t)count, sizeof *s->paths);
	s->docs = calloc((size_t)count, sizeof *s->docs);
	char err[768];
	if (!s->paths || !s->docs) {
		fprintf(stderr, "texbench %s: out of memory for %d files\n", o->command, count);
		return false;
	}
	for (int i = 0; i < count; i++) {
		char *path = resolve(paths[i]);
		cJSON *doc = path ? tb_json_load_results(path, err, sizeof err) : NULL;
		if (!path)
			snprintf(err, sizeof err, "'%.300s': out of memory", paths[i]);
		if (!doc) {
			fprintf(stderr, "texbench %s: %s: %s\n", o->command, label, err);
			free(path);
			return false;
		}
		s->paths[s->file_count] = path;
		s->docs[s->file_count++] = doc;
		const cJSON *rec;
		cJSON_ArrayForEach(rec, cJSON_GetObjectItemCaseSensitive(doc, "cases"))
		{
			if (!add_record(s, path, rec, err, sizeof err)) {
				fprintf(stderr, "texbench %s: %s: %s\n", o->command, label, err);
				return false;
			}
		}
	}
	for (int i = 0; i < s->count; i++)
		pool_busy_rounds(&s->cases[i]);
	return true;
}

/* --- the differences of environment --- */

typedef struct env_diff {
	char field[96], base[160], new_[160];
} env_diff;

typedef struct diffs {
	env_diff *items;
	int count, cap;
} diffs;

static void add_diff(diffs *d, const char *field, const char *base, const char *new_)
{
	if (strcmp(base, new_) == 0)
		return;
	if (d->count == d->cap) {
		int cap = d->cap ? d->cap * 2 : 16;
		env_diff *more = realloc(d->items, sizeof *more * (size_t)cap);
		if (!more)
			return; /* the list is shorter, nothing is wrong */
		d->items = more;
		d->cap = cap;
	}
	env_diff *e = &d->items[d->count++];
	snprintf(e->field, sizeof e->field, "%s", field);
	snprintf(e->base, sizeof e->base, "%s", base[0] ? base : "(none)");
	snprintf(e->new_, sizeof e->new_, "%s", new_[0] ? new_ : "(none)");
}

/* A member as text: strings as they are, numbers and booleans printed. */
static void member_text(const cJSON *o, const char *key, char *out, size_t len)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
	if (cJSON_IsString(v))
		snprintf(out, len, "%s", v->valuestring);
	else if (cJSON_IsNumber(v))
		snprintf(out, len, "%g", v->valuedouble);
	else if (cJSON_IsBool(v))
		snprintf(out, len, "%s", cJSON_IsTrue(v) ? "true" : "false");
	else
		out[0] = 0;
}

static void diff_member(diffs *d, const char *field, const cJSON *a, const cJSON *b, const char *key)
{
	char va[160], vb[160];
	member_text(a, key, va, sizeof va);
	member_text(b, key, vb, sizeof vb);
	add_diff(d, field, va, vb);
}

enum { MAX_WORDS = 256 };

/* A run's command line without the binary and the --out folder (the words
 * that can differ between two runs of one set of cases, at most
 * MAX_WORDS), and the suite it named ("default" when none). */
static int command_words(const cJSON *env, const char **w, char *suite, size_t slen)
{
	snprintf(suite, slen, "default");
	const cJSON *cmd = cJSON_GetObjectItemCaseSensitive(env, "command");
	int n = cJSON_GetArraySize(cmd), count = 0;
	for (int i = 1; i < n && count < MAX_WORDS; i++) {
		const cJSON *a = cJSON_GetArrayItem(cmd, i), *v = cJSON_GetArrayItem(cmd, i + 1);
		const char *s = cJSON_IsString(a) ? a->valuestring : "";
		if (strcmp(s, "--out") == 0) {
			i++;
			continue;
		}
		if (strcmp(s, "--suite") == 0 && cJSON_IsString(v))
			snprintf(suite, slen, "%s", v->valuestring);
		w[count++] = s;
	}
	return count;
}

/* words[from..to) joined, "..." marking words left out on either side;
 * "" when there are none. */
static void join_words(const char **w, int count, int from, int to, char *out, size_t len)
{
	out[0] = 0;
	if (from >= to)
		return;
	size_t used = (size_t)snprintf(out, len, "%s", from > 0 ? "... " : "");
	for (int i = from; i < to && used < len; i++)
		used += (size_t)snprintf(out + used, len - used, "%s%s", i > from ? " " : "", w[i]);
	if (to < count && used < len)
		snprintf(out + used, len - used, " ...");
}

/* The suite a results file records ("default of 24 cases, hash ..."),
 * else the one its command line named. */
static void suite_text(const cJSON *doc, const char *named, char *out, size_t len)
{
	const cJSON *s = tb__obj(doc, "suite");
	if (s)
		snprintf(out, len, "%.20s of %d cases (hash %.20s)", tb__str(s, "name"), (int)tb__num(s, "case_count", -1),
			 tb__str(s, "hash"));
	else
		snprintf(out, len, "%.60s", named);
}

static void shard_text(const cJSON *doc, char *out, size_t len)
{
	const cJSON *s = tb__obj(doc, "shard");
	if (s)
		snprintf(out, len, "%d/%d", (int)tb__num(s, "index", 0), (int)tb__num(s, "count", 0));
	else
		snprintf(out, len, "none (every case)");
}

/* The suites, the shards and the two runs' command lines where they
 * differ: the words between their common beginning and their common end. */
static void command_diff(diffs *d, const cJSON *da, const cJSON *db)
{
	const cJSON *ea = tb__obj(da, "environment"), *eb = tb__obj(db, "environment");
	const char *wa[MAX_WORDS], *wb[MAX_WORDS];
	char sa[64], sb[64], ta[160], tb[160];
	int na = command_words(ea, wa, sa, sizeof sa), nb = command_words(eb, wb, sb, sizeof sb);
	suite_text(da, sa, ta, sizeof ta);
	suite_text(db, sb, tb, sizeof tb);
	add_diff(d, "suite (runs of different suites)", ta, tb);
	shard_text(da, ta, sizeof ta);
	shard_text(db, tb, sizeof tb);
	add_diff(d, "shard", ta, tb);
	int head = 0, tail = 0;
	while (head < na && head < nb && strcmp(wa[head], wb[head]) == 0)
		head++;
	while (tail < na - head && tail < nb - head && strcmp(wa[na - 1 - tail], wb[nb - 1 - tail]) == 0)
		tail++;
	if (head == na && head == nb)
		return;
	join_words(wa, na, head, na - tail, ta, sizeof ta);
	join_words(wb, nb, head, nb - tail, tb, sizeof tb);
	add_diff(d, "command line (without --out)", ta, tb);
}

static void environment_diffs(diffs *d, const side *base, const side *new_)
{
	const cJSON *da = base->docs[0], *db = new_->docs[0];
	const cJSON *ta = tb__obj(da, "texbench"), *tb = tb__obj(db, "texbench");
	diff_member(d, "texbench version", ta, tb, "version");
	diff_member(d, "texbench commit", ta, tb, "commit");
	const cJSON *ea = tb__obj(da, "environment"), *eb = tb__obj(db, "environment");
	char va[160], vb[160];
	snprintf(va, sizeof va, "%gx%g", tb__num(tb__obj(ea, "size"), "width", 0),
		 tb__num(tb__obj(ea, "size"), "height", 0));
	snprintf(vb, sizeof vb, "%gx%g", tb__num(tb__obj(eb, "size"), "width", 0),
		 tb__num(tb__obj(eb, "size"), "height", 0));
	add_diff(d, "size (runs of different sizes)", va, vb);
	command_diff(d, da, db);
	diff_member(d, "LP_NUM_THREADS", ea, eb, "LP_NUM_THREADS");
	/* every driver variable either run set */
	const cJSON *va_vars = tb__obj(ea, "driver_variables"), *vb_vars = tb__obj(eb, "driver_variables");
	const cJSON *v;
	for (int pass = 0; pass < 2; pass++)
		cJSON_ArrayForEach(v, (pass ? vb_vars : va_vars))
		{
			if (pass && cJSON_GetObjectItemCaseSensitive(va_vars, v->string))
				continue; /* said in the first pass */
			char field[96];
			snprintf(field, sizeof field, "%.80s", v->string);
			diff_member(d, field, va_vars, vb_vars, v->string);
		}
	diff_member(d, "cpu", ea, eb, "cpu");
	diff_member(d, "cores", ea, eb, "cores");
	diff_member(d, "cpus_allowed", ea, eb, "cpus_allowed"); /* pinned (taskset) against free-running */
	diff_member(d, "kernel", ea, eb, "kernel");
	/* per backend either run lists: whether it started, its driver */
	static const char *const caps[] = { "api_version", "renderer", "driver" };
	for (int pass = 0; pass < 2; pass++)
		cJSON_ArrayForEach(v, cJSON_GetObjectItemCaseSensitive(pass ? db : da, "backends"))
		{
			const char *name = tb__str(v, "name");
			const cJSON *other = NULL, *w;
			cJSON_ArrayForEach(w, cJSON_GetObjectItemCaseSensitive(pass ? da : db, "backends"))
				if (strcmp(tb__str(w, "name"), name) == 0)
					other = w;
			if (pass && other)
				continue; /* said in the first pass */
			const cJSON *a = pass ? other : v, *b = pass ? v : other;
			char field[96];
			snprintf(field, sizeof field, "%.20s started", name);
			diff_member(d, field, a, b, "started");
			for (size_t k = 0; k < sizeof caps / sizeof caps[0]; k++) {
				snprintf(field, sizeof field, "%.20s %s", name, caps[k]);
				diff_member(d, field, tb__obj(a, "caps"), tb__obj(b, "caps"), caps[k]);
			}
		}
	int only_a = 0, only_b = 0;
	for (int i = 0; i < base->count; i++)
		only_a += !find_case((side *)new_, base->cases[i].name, base->cases[i].backend);
	for (int i = 0; i < new_->count; i++)
		only_b += !find_case((side *)base, new_->cases[i].name, new_->cases[i].backend);
	if (only_a || only_b) {
		snprintf(va, sizeof va, "%d cases, %d of them not in %s", base->count, only_a, new_->label);
		snprintf(vb, sizeof vb, "%d cases, %d of them not in %s", new_->count, only_b, base->label);
		add_diff(d, "case set (different sets of cases)", va, vb);
	}
}

/* --- the comparison of one case --- */

typedef enum { CH_NONE, CH_REGRESSION, CH_CHANGED, CH_FIX, CH_ONLY_BASE, CH_ONLY_NEW } change;
static const char *const change_names[] = { "same", "regression", "changed", "fix", "only_base", "only_new" };

typedef struct row {
	side_case *b, *n;        /* BASE's and NEW's; one is NULL for a case in one run only */
	change status;
	bool tested;             /* both timed: an interval and a test */
	tb_ratio_ci ci;
	tb_mann_whitney mw;
	double p_holm;
	tb_time_verdict verdict;
	char why[320];           /* for unknown: what to run more of; else empty */
	bool has_flip;
	double flip_delta;
	int quality;             /* 1 worse, -1 better, 0 within the threshold or not measured */
	bool warned_grew;        /* NEW's warned pixels beyond tb_warned_limit(BASE's) */
} row;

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
static bool unstable(const side_case *c)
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
static int rounds_timed(const side_case *c)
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
	if (unstable(r->b) || unstable(r->n)) {
		unstable_why(unstable(r->b) ? r->b : r->n, unstable(r->b) ? lb : ln, w, sizeof w);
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

static bool regressed(const row *r)
{
	return r->status == CH_REGRESSION || (r->tested && r->verdict == TB_TIME_SLOWER) || r->quality > 0 ||
	       r->warned_grew;
}

/* Conformance order: regressions worst first (NEW's rank, then BASE's
 * best), changes, fixes, then the cases in one run only. */
static int cmp_conformance(const void *pa, const void *pb)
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
static int cmp_time(const void *pa, const void *pb)
{
	const row *a = *(const row *const *)pa, *b = *(const row *const *)pb;
	static const int order[] = { [TB_TIME_SLOWER] = 0, [TB_TIME_FASTER] = 1, [TB_TIME_UNKNOWN] = 2,
				     [TB_TIME_SAME] = 3 };
	if (order[a->verdict] != order[b->verdict])
		return order[a->verdict] - order[b->verdict];
	double ka = fabs(log(a->ci.ratio)), kb = fabs(log(b->ci.ratio));
	return (kb > ka) - (kb < ka);
}

/* --- output --- */

static const char *row_name(const row *r)
{
	return r->b ? r->b->name : r->n->name;
}

static const char *row_backend(const row *r)
{
	return r->b ? r->b->backend : r->n->backend;
}

static void format_p(double p, char *out, size_t len)
{
	if (p < 1e-6)
		snprintf(out, len, "<1e-6");
	else
		snprintf(out, len, "%.2g", p);
}

static double side_median(const side_case *c)
{
	double *copy = malloc(sizeof *copy * (size_t)c->n);
	if (!copy)
		return NAN;
	memcpy(copy, c->x, sizeof *copy * (size_t)c->n);
	double m = tb_median_inplace(copy, c->n);
	free(copy);
	return m;
}

typedef struct counts {
	int compared, status_regressions, slower, worse_quality, fixes, changed, faster, same, unknown, only_base,
		only_new, better_quality, warned_regressions;
} counts;

static int regressions(const counts *k)
{
	return k->status_regressions + k->slower + k->worse_quality + k->warned_regressions;
}

static void print_table(FILE *f, const tb__compare_options *o, const side *sb, const side *sn, const diffs *d,
			row **rows, int count, int tested, const counts *k)
{
	const char *lb = o->base_label, *ln = o->new_label;
	fprintf(f, "%s: %s", lb, sb->paths[0]);
	if (sb->file_count > 1)
		fprintf(f, " and %d more (rounds pooled)", sb->file_count - 1);
	fprintf(f, "\n%s: %s", ln, sn->paths[0]);
	if (sn->file_count > 1)
		fprintf(f, " and %d more (rounds pooled)", sn->file_count - 1);
	fputs("\n\n", f);
	if (d->count) {
		fprintf(f, "environment differences (%s -> %s):\n", lb, ln);
		for (int i = 0; i < d->count; i++)
			fprintf(f, "  %-34s %s -> %s\n", d->items[i].field, d->items[i].base, d->items[i].new_);
	} else {
		fputs("environment: no differences\n", f);
	}
	int width = 20;
	for (int i = 0; i < count; i++)
		if ((int)strlen(row_name(rows[i])) > width)
			width = (int)strlen(row_name(rows[i]));
	if (width > 90)
		width = 90;

	qsort(rows, (size_t)count, sizeof *rows, cmp_conformance);
	fputs("\nconformance changes (worst first):\n", f);
	int shown = 0;
	for (int i = 0; i < count; i++) {
		const row *r = rows[i];
		if (r->status == CH_NONE)
			continue;
		shown++;
		if (r->status == CH_ONLY_BASE || r->status == CH_ONLY_NEW) {
			const side_case *c = r->b ? r->b : r->n;
			fprintf(f, "  only %-5s %-9s %-*.*s %s\n", r->status == CH_ONLY_BASE ? lb : ln, c->backend, width,
				width, c->name, c->status_name);
			continue;
		}
		fprintf(f, "  %-10s %-9s %-*.*s %s -> %s%s%.200s\n", change_names[r->status], row_backend(r), width,
			width, row_name(r), r->b->status_name, r->n->status_name, r->n->reason[0] ? ": " : "",
			r->n->reason);
	}
	if (!shown)
		fputs("  none: every case has the same status\n", f);

	qsort(rows, (size_t)count, sizeof *rows, cmp_time);
	fprintf(f, "\ntime: ratio of medians %s/%s, 95%% bootstrap interval, Mann-Whitney p after Holm over %d "
		   "cases; threshold %.3g%%:\n",
		ln, lb, tested, o->threshold * 100);
	if (tested)
		fprintf(f, "  %-8s %-9s %-*s %9s %9s %7s  %-16s %6s\n", "verdict", "backend", width, "case", "base_ms",
			"new_ms", "ratio", "[95% interval]", "p_holm");
	for (int i = 0; i < count; i++) {
		const row *r = rows[i];
		if (!r->tested)
			continue;
		char p[16], interval[40];
		format_p(r->p_holm, p, sizeof p);
		snprintf(interval, sizeof interval, "[%.3f, %.3f]", r->ci.lo, r->ci.hi);
		fprintf(f, "  %-8s %-9s %-*.*s %9.4f %9.4f %7.3f  %-16s %6s%s%s\n", tb_time_verdict_name(r->verdict),
			row_backend(r), width, width, row_name(r), side_median(r->b), side_median(r->n), r->ci.ratio,
			interval, p, r->why[0] ? "  " : "", r->why);
	}
	if (!tested)
		fputs("  no case was timed in both runs\n", f);

	fprintf(f, "\nquality: mean FLIP against the ideal, changes beyond %.3g:\n", o->flip_threshold);
	shown = 0;
	for (int i = 0; i < count; i++) {
		const row *r = rows[i];
		if (!r->quality)
			continue;
		shown++;
		fprintf(f, "  %-8s %-9s %-*.*s %.4f -> %.4f (%+.4f)\n", r->quality > 0 ? "worse" : "better", row_backend(r),
			width, width, row_name(r), r->b->flip, r->n->flip, r->flip_delta);
	}
	if (!shown)
		fputs("  none\n", f);

	fprintf(f, "\nwarned pixels (pass only the relaxed profile): %s beyond max(%d x %s, %s + %d):\n", ln,
		TB_WARNED_GROWTH, lb, lb, TB_WARNED_FLOOR);
	shown = 0;
	for (int i = 0; i < count; i++) {
		const row *r = rows[i];
		if (!r->warned_grew)
			continue;
		shown++;
		fprintf(f, "  %-10s %-9s %-*.*s %ld -> %ld (more than %ld) %s -> %s\n", "regression", row_backend(r),
			width, width, row_name(r), r->b->warned, r->n->warned, tb_warned_limit(r->b->warned),
			r->b->status_name, r->n->status_name);
	}
	if (!shown)
		fputs("  none\n", f);
	fprintf(f, "\n%d case%s compared: %s; %d status regressions, %d slower, %d worse quality, %d warned-pixel "
		   "regressions; %d fixes, %d other status changes, %d faster, %d better quality, %d same time, %d unknown "
		   "(run more); only in %s %d, only in %s %d\n",
		k->compared, k->compared == 1 ? "" : "s", regressions(k) ? "REGRESSED" : "nothing regressed",
		k->status_regressions, k->slower, k->worse_quality, k->warned_regressions, k->fixes, k->changed, k->faster,
		k->better_quality, k->same, k->unknown, lb, k->only_base, ln, k->only_new);
}

static cJSON *case_json(const row *r)
{
	cJSON *e = cJSON_CreateObject();
	cJSON_AddStringToObject(e, "case", row_name(r));
	cJSON_AddStringToObject(e, "backend", row_backend(r));
	if (r->b)
		cJSON_AddStringToObject(e, "base_status", r->b->status_name);
	else
		cJSON_AddNullToObject(e, "base_status");
	if (r->n) {
		cJSON_AddStringToObject(e, "new_status", r->n->status_name);
		cJSON_AddStringToObject(e, "new_reason", r->n->reason);
	} else {
		cJSON_AddNullToObject(e, "new_status");
	}
	cJSON_AddStringToObject(e, "status_change", change_names[r->status]);
	cJSON_AddBoolToObject(e, "regressed", regressed(r));
	if (r->tested) {
		cJSON *t = cJSON_AddObjectToObject(e, "time");
		cJSON_AddStringToObject(t, "verdict", tb_time_verdict_name(r->verdict));
		cJSON_AddStringToObject(t, "why", r->why);
		cJSON_AddNumberToObject(t, "base_median_ms", side_median(r->b));
		cJSON_AddNumberToObject(t, "new_median_ms", side_median(r->n));
		cJSON_AddNumberToObject(t, "ratio", r->ci.ratio);
		cJSON *ci = cJSON_AddArrayToObject(t, "ci95");
		cJSON_AddItemToArray(ci, cJSON_CreateNumber(r->ci.lo));
		cJSON_AddItemToArray(ci, cJSON_CreateNumber(r->ci.hi));
		cJSON_AddNumberToObject(t, "mann_whitney_u", r->mw.u);
		cJSON_AddNumberToObject(t, "p", r->mw.p);
		cJSON_AddNumberToObject(t, "p_holm", r->p_holm);
		cJSON_AddNumberToObject(t, "base_samples", r->b->n);
		cJSON_AddNumberToObject(t, "new_samples", r->n->n);
		cJSON_AddNumberToObject(t, "base_rounds", rounds_timed(r->b));
		cJSON_AddNumberToObject(t, "new_rounds", rounds_timed(r->n));
		/* timed on a busy machine: left out of base_samples unless every round was */
		cJSON_AddNumberToObject(t, "base_busy_rounds", r->b->busy);
		cJSON_AddNumberToObject(t, "new_busy_rounds", r->n->busy);
		cJSON_AddBoolToObject(t, "base_stable", !unstable(r->b));
		cJSON_AddBoolToObject(t, "new_stable", !unstable(r->n));
	} else {
		cJSON_AddNullToObject(e, "time");
	}
	if (r->has_flip) {
		cJSON *q = cJSON_AddObjectToObject(e, "quality");
		cJSON_AddNumberToObject(q, "base_flip_mean", r->b->flip);
		cJSON_AddNumberToObject(q, "new_flip_mean", r->n->flip);
		cJSON_AddNumberToObject(q, "delta", r->flip_delta);
		cJSON_AddStringToObject(q, "verdict", r->quality > 0 ? "worse" : r->quality < 0 ? "better" : "same");
	} else {
		cJSON_AddNullToObject(e, "quality");
	}
	if (r->b && r->n && r->b->warned >= 0 && r->n->warned >= 0) {
		cJSON *w = cJSON_AddObjectToObject(e, "warned_pixels");
		cJSON_AddNumberToObject(w, "base", (double)r->b->warned);
		cJSON_AddNumberToObject(w, "new", (double)r->n->warned);
		cJSON_AddNumberToObject(w, "limit", (double)tb_warned_limit(r->b->warned));
		cJSON_AddStringToObject(w, "verdict", r->warned_grew ? "regression" : "within");
	} else {
		cJSON_AddNullToObject(e, "warned_pixels");
	}
	return e;
}

static bool write_json(const char *path, const tb__compare_options *o, const side *sb, const side *sn,
		       const diffs *d, row **rows, int count, const counts *k)
{
	cJSON *doc = cJSON_CreateObject();
	cJSON_AddStringToObject(doc, "schema", "texbench-compare/1");
	cJSON_AddStringToObject(doc, "command", o->command);
	for (int s = 0; s < 2; s++) {
		const side *sd = s ? sn : sb;
		cJSON *files = cJSON_AddArrayToObject(doc, s ? "new" : "base");
		for (int i = 0; i < sd->file_count; i++)
			cJSON_AddItemToArray(files, cJSON_CreateString(sd->paths[i]));
	}
	cJSON_AddNumberToObject(doc, "threshold", o->threshold);
	cJSON_AddNumberToObject(doc, "flip_threshold", o->flip_threshold);
	cJSON_AddNumberToObject(doc, "alpha", o->alpha);
	cJSON_AddNumberToObject(doc, "bootstrap_resamples", o->resamples);
	cJSON *env = cJSON_AddArrayToObject(doc, "environment_differences");
	for (int i = 0; i < d->count; i++) {
		cJSON *e = cJSON_CreateObject();
		cJSON_AddStringToObject(e, "field", d->items[i].field);
		cJSON_AddStringToObject(e, "base", d->items[i].base);
		cJSON_AddStringToObject(e, "new", d->items[i].new_);
		cJSON_AddItemToArray(env, e);
	}
	cJSON *cases = cJSON_AddArrayToObject(doc, "cases");
	for (int i = 0; i < count; i++)
		cJSON_AddItemToArray(cases, case_json(rows[i]));
	cJSON *sum = cJSON_AddObjectToObject(doc, "summary");
	cJSON_AddNumberToObject(sum, "compared", k->compared);
	cJSON_AddNumberToObject(sum, "status_regressions", k->status_regressions);
	cJSON_AddNumberToObject(sum, "slower", k->slower);
	cJSON_AddNumberToObject(sum, "worse_quality", k->worse_quality);
	cJSON_AddNumberToObject(sum, "warned_regressions", k->warned_regressions);
	cJSON_AddNumberToObject(sum, "fixes", k->fixes);
	cJSON_AddNumberToObject(sum, "other_status_changes", k->changed);
	cJSON_AddNumberToObject(sum, "faster", k->faster);
	cJSON_AddNumberToObject(sum, "better_quality", k->better_quality);
	cJSON_AddNumberToObject(sum, "same", k->same);
	cJSON_AddNumberToObject(sum, "unknown", k->unknown);
	cJSON_AddNumberToObject(sum, "only_base", k->only_base);
	cJSON_AddNumberToObject(sum, "only_new", k->only_new);
	cJSON_AddBoolToObject(doc, "regressed", regressions(k) > 0);
	char err[600];
	bool ok = tb_json_write_doc(path, doc, err, sizeof err);
	cJSON_Delete(doc);
	if (!ok)
		fprintf(stderr, "texbench %s: %s\n", o->command, err);
	return ok;
}

/* JUnit XML: a testcase per case matched, a <failure> for each regression
 * (status, time, quality), the unknown verdicts in <system-out>. */
static bool write_junit(const char *path, const tb__compare_options *o, row **rows, int count, const counts *k)
{
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "texbench %s: cannot write '%s': %s\n", o->command, path, strerror(errno));
		return false;
	}
	int failures = 0;
	for (int i = 0; i < count; i++)
		failures += rows[i]->b && rows[i]->n && regressed(rows[i]);
	fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"texbench %s\">\n"
		   "  <testsuite name=\"texbench %s\" tests=\"%d\" failures=\"%d\" errors=\"0\" skipped=\"0\">\n",
		o->command, o->command, k->compared, failures);
	for (int i = 0; i < count; i++) {
		const row *r = rows[i];
		if (!r->b || !r->n)
			continue;
		fputs("    <testcase classname=\"", f);
		tb__markup_text(f, row_backend(r));
		fputs("\" name=\"", f);
		tb__markup_text(f, row_name(r));
		fputs("\">", f);
		char msg[512];
		int used = 0;
		msg[0] = 0;
		if (r->status == CH_REGRESSION)
			used += snprintf(msg + used, sizeof msg - (size_t)used, "status %s -> %s. ", r->b->status_name,
					 r->n->status_name);
		if (r->tested && r->verdict == TB_TIME_SLOWER && used < (int)sizeof msg)
			used += snprintf(msg + used, sizeof msg - (size_t)used, "slower: median ratio %.3f [%.3f, %.3f]. ",
					 r->ci.ratio, r->ci.lo, r->ci.hi);
		if (r->quality > 0 && used < (int)sizeof msg)
			used += snprintf(msg + used, sizeof msg - (size_t)used, "FLIP %.4f -> %.4f. ", r->b->flip,
					 r->n->flip);
		if (r->warned_grew && used < (int)sizeof msg)
			snprintf(msg + used, sizeof msg - (size_t)used, "warned pixels %ld -> %ld (more than %ld). ",
				 r->b->warned, r->n->warned, tb_warned_limit(r->b->warned));
		if (regressed(r)) {
			fputs("\n      <failure type=\"regression\" message=\"", f);
			tb__markup_text(f, msg);
			fputs("\">", f);
			tb__markup_text(f, msg);
			if (r->status == CH_REGRESSION && r->n->reason[0]) {
				fputs(" Reason: ", f);
				tb__markup_text(f, r->n->reason);
			}
			fputs("</failure>\n    ", f);
		} else if (r->tested && r->verdict == TB_TIME_UNKNOWN) {
			fputs("\n      <system-out>time unknown: ", f);
			tb__markup_text(f, r->why);
			fputs("</system-out>\n    ", f);
		}
		fputs("</testcase>\n", f);
	}
	fputs("  </testsuite>\n</testsuites>\n", f);
	bool ok = !ferror(f);
	if (fclose(f) != 0)
		ok = false;
	if (!ok)
		fprintf(stderr, "texbench %s: cannot write '%s': %s\n", o->command, path, strerror(errno));
	return ok;
}

int tb__compare_files(const tb__compare_options *o, char **base, int nbase, char **new_, int nnew, int *unknown)
{
	side sb = { 0 }, sn = { 0 };
	int rc = 2;
	row *rows = NULL;
	row **order = NULL;
	double *p = NULL;
	diffs d = { 0 };
	if (!side_load(&sb, o, o->base_label, base, nbase) || !side_load(&sn, o, o->new_label, new_, nnew)) {
		side_free(&sb);
		side_free(&sn);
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
		r->n = find_case(&sn, r->b->name, r->b->backend);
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
	environment_diffs(&d, &sb, &sn);
	if (unknown)
		*unknown = k.unknown;
	rc = regressions(&k) ? 1 : 0;
	if (o->quiet)
		goto out_free;
	print_table(stdout, o, &sb, &sn, &d, order, count, tested, &k);
	/* the files in case order, as the runs listed them */
	for (int i = 0; i < count; i++)
		order[i] = &rows[i];
	if (o->json_path && !write_json(o->json_path, o, &sb, &sn, &d, order, count, &k))
		rc = 2;
	if (o->junit_path && !write_junit(o->junit_path, o, order, count, &k))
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
	side_free(&sb);
	side_free(&sn);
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

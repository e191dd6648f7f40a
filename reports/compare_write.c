/* compare_write.c - what `texbench compare` writes: the table on stdout,
 * --json and --junit (compare.c decides, this file only says it). */
#include "compare_impl.h"

#include "writers.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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



int tb__cmp_regressions(const counts *k)
{
	return k->status_regressions + k->slower + k->worse_quality + k->warned_regressions;
}

void tb__cmp_print_table(FILE *f, const tb__compare_options *o, const side *sb, const side *sn, const diffs *d,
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

	qsort(rows, (size_t)count, sizeof *rows, tb__cmp_cmp_conformance);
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
		fprintf(f, "  %-10s %-9s %-*.*s %s -> %s%s%.200s\n", tb__change_names[r->status], row_backend(r), width,
			width, row_name(r), r->b->status_name, r->n->status_name, r->n->reason[0] ? ": " : "",
			r->n->reason);
	}
	if (!shown)
		fputs("  none: every case has the same status\n", f);

	qsort(rows, (size_t)count, sizeof *rows, tb__cmp_cmp_time);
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
		k->compared, k->compared == 1 ? "" : "s", tb__cmp_regressions(k) ? "REGRESSED" : "nothing regressed",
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
	cJSON_AddStringToObject(e, "status_change", tb__change_names[r->status]);
	cJSON_AddBoolToObject(e, "regressed", tb__cmp_regressed(r));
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
		cJSON_AddNumberToObject(t, "base_rounds", tb__cmp_rounds_timed(r->b));
		cJSON_AddNumberToObject(t, "new_rounds", tb__cmp_rounds_timed(r->n));
		/* timed on a busy machine: left out of base_samples unless every round was */
		cJSON_AddNumberToObject(t, "base_busy_rounds", r->b->busy);
		cJSON_AddNumberToObject(t, "new_busy_rounds", r->n->busy);
		cJSON_AddBoolToObject(t, "base_stable", !tb__cmp_unstable(r->b));
		cJSON_AddBoolToObject(t, "new_stable", !tb__cmp_unstable(r->n));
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

bool tb__cmp_write_json(const char *path, const tb__compare_options *o, const side *sb, const side *sn,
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
	cJSON_AddBoolToObject(doc, "regressed", tb__cmp_regressions(k) > 0);
	char err[600];
	bool ok = tb_json_write_doc(path, doc, err, sizeof err);
	cJSON_Delete(doc);
	if (!ok)
		fprintf(stderr, "texbench %s: %s\n", o->command, err);
	return ok;
}

/* JUnit XML: a testcase per case matched, a <failure> for each regression
 * (status, time, quality), the unknown verdicts in <system-out>. */
bool tb__cmp_write_junit(const char *path, const tb__compare_options *o, row **rows, int count, const counts *k)
{
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "texbench %s: cannot write '%s': %s\n", o->command, path, strerror(errno));
		return false;
	}
	int failures = 0;
	for (int i = 0; i < count; i++)
		failures += rows[i]->b && rows[i]->n && tb__cmp_regressed(rows[i]);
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
		if (tb__cmp_regressed(r)) {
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

/* html.c - the HTML report: one self-contained file (inline CSS and SVG,
 * images as data: URIs in CSS rules, each distinct one once; no script,
 * nothing loaded from anywhere) that opens offline. Sections: summary (devices, drivers, counts per status, the
 * slowest and the lowest-quality cases), cost against quality per technique
 * family (svg.c; FLIP or PSNR chosen by a CSS-only toggle), the status
 * matrix (cases x columns, the reason on hover), the images of every FAIL
 * and QUALITY_WARNING, frame-time distributions with the stability flag,
 * the images across APIs (images.c), the environment and capabilities.
 * Cases timed on a busy machine (bench/run/busy.h) are said in a banner
 * at the top (p.busy) and each beside its frame times (span.busy).
 * Elements the browser test counts: g.pt in svg.q-flip, tr.mrow in
 * table.matrix, div.failcase, svg.box, tr.apirow. */
#include "html_impl.h"
#include "writers.h"

#include "bench/run/busy.h" /* tb_busy_case: frames timed on a busy machine */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The effect families of the plots and the techniques in each. */
static const struct {
	const char *id, *title;
	const char *techniques[4];
} families[] = {
	{ "filtering", "Filtering", { "filters" } },
	{ "mipmaps", "Mipmaps", { "mipmap_auto", "mipmap_manual" } },
	{ "texenv", "Texture environment", { "texenv" } },
	{ "reflections", "Reflections", { "sem", "cem_static", "cem_dynamic" } },
	{ "relief", "Relief", { "bump" } },
};
enum { FAMILIES = sizeof families / sizeof families[0], TOP_N = 5 };

static const char css[] =
	"body{font:14px/1.4 system-ui,sans-serif;margin:0 24px 40px;color:#222}"
	"h1{margin:16px 0 4px}h2{border-bottom:2px solid #ccc;margin-top:32px}"
	"table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ddd;padding:2px 6px;text-align:left;"
	"vertical-align:top}th{background:#f4f4f4}td.n{text-align:right}"
	".muted{color:#777}.ci{color:#555;font-style:italic}.skip{color:#a40;font-weight:600}.mono{font-family:ui-monospace,monospace;font-size:12px}"
	".s-PASS{background:#c8ebc8}.s-QUALITY_WARNING{background:#f7e69a}.s-FAIL{background:#f4a5a5}"
	".s-NOT_SUPPORTED{background:#e2e2e2;color:#666}.s-INTERNAL_ERROR{background:#d7b8f0}"
	".s-CRASH{background:#b22;color:#fff}.s-TIMEOUT{background:#f5b66b}"
	"table.matrix td.st{font-size:12px;white-space:nowrap}table.matrix td.case{font-size:12px}"
	".plots{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}"
	"svg.plot{background:#fff;border:1px solid #ddd}svg .frame{fill:none;stroke:#999}"
	"svg .grid{stroke:#eee}svg .tick{font-size:10px;fill:#555}svg .axis{font-size:12px;fill:#333}"
	"svg .lbl{font-size:10px;fill:#222}svg .range{stroke-width:2;opacity:.5}"
	"svg .front{fill:none;stroke-width:1.5;stroke-dasharray:5 3;opacity:.8}svg circle{stroke-width:2}svg .ring{stroke-width:1.2}"
	"svg .pick{fill:none;stroke-width:1.4}table.choice td{vertical-align:top}table.choice .mono{word-break:break-all}p.scene{margin:0 0 4px;color:#555;font-size:12px}"
	"svg.box .whisker{stroke:#555}svg.box .iqr{fill:#9cc3e6;stroke:#357}svg.box .med{stroke:#c00;stroke-width:2}"
	"input.metric{display:none}label.tog{border:1px solid #888;border-radius:4px;padding:1px 8px;"
	"margin-right:4px;cursor:pointer}"
	"#m-flip:checked~main .q-psnr,#m-psnr:checked~main .q-flip{display:none}"
	"#m-flip:checked~main label[for=m-flip],#m-psnr:checked~main label[for=m-psnr]{background:#357;color:#fff}"
	".im{display:block;background-size:100% 100%;image-rendering:pixelated;border:1px solid #ccc}"
	".imgs{display:flex;gap:8px;flex-wrap:wrap}.imgs figure{margin:0;position:relative}.imgs .im{width:192px}"
	"svg.marks{position:absolute;left:1px;top:1px;width:192px;pointer-events:none;fill:none;stroke:#0cf}"
	"svg.marks circle{stroke-width:1.5;vector-effect:non-scaling-stroke}"
	"figcaption{font-size:12px;color:#555}td .im{width:160px}.unstable{color:#b50}table.env td{word-break:break-all}"
	"span.busy{color:#a00;font-weight:600}p.busy{background:#fde2c8;border:1px solid #d80;padding:6px 10px}";

/* <tag class="cls">text</tag> with the text escaped. */
void tb__html_tag(FILE *f, const char *t, const char *cls, const char *text)
{
	fprintf(f, "<%s%s%s%s>", t, cls ? " class=\"" : "", cls ? cls : "", cls ? "\"" : "");
	tb__markup_text(f, text);
	fprintf(f, "</%s>", t);
}

/* One word for what the run's --expect and --flakes made of a case that
 * has a tb__ci_note. */
static const char *ci_word(const cJSON *c)
{
	if (tb__expected_failure(c))
		return "expected";
	if (cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "flaky")))
		return "flaky";
	return strncmp(tb_json_str(c, "outcome"), "unexpected", 10) == 0 ? "unexpected" : "retried";
}

/* Why the case's anisotropy verdict was not reached ("" when it was, or
 * the case has none): bench/run/figures.h. */
static const char *aniso_skipped(const cJSON *c)
{
	return tb_json_str(tb_json_obj(tb_json_obj(c, "metrics"), "anisotropy_quality"), "skipped");
}

static void status_cell(FILE *f, const cJSON *c, bool figures)
{
	if (!c) {
		fputs("<td class=\"st\"></td>", f);
		return;
	}
	const char *status = tb__status_name(c);
	char note[512];
	tb__ci_note(c, note, sizeof note);
	fprintf(f, "<td class=\"st s-%s\" data-status=\"%s\" title=\"%s", status, status, status);
	const char *reason = tb_json_str(c, "reason");
	if (reason[0]) {
		fputs(": ", f);
		tb__markup_text(f, reason);
	}
	if (note[0]) {
		fputs(" (", f);
		tb__markup_text(f, note);
		fputs(")", f);
	}
	fputs("\">", f);
	tb__markup_text(f, status);
	if (note[0]) /* the CI rules' word: the whole note is in the title */
		fprintf(f, " <span class=\"ci\">%s</span>", ci_word(c));
	if (aniso_skipped(c)[0]) /* a check that did not run, in the cell itself; why in the title */
		fputs("<br><span class=\"skip\">anisotropy verdict not reached</span>", f);
	double ms = tb__frame(c, "median"), flip = tb__quality(c, "flip_mean");
	if (figures && ms >= 0)
		fprintf(f, "<br>%.3f ms", ms);
	if (figures && flip >= 0)
		fprintf(f, " &middot; FLIP %.4f", flip);
	fputs("</td>", f);
}

/* --- summary -------------------------------------------------------------------- */

typedef struct ranked {
	int row, col;
	double v;
} ranked;

static int by_v_desc(const void *a, const void *b)
{
	double x = ((const ranked *)a)->v, y = ((const ranked *)b)->v;
	return (x < y) - (x > y);
}

/* The TOP_N cells with the largest median frame time, or (margins) the
 * most pixels of a conformant case that pass only the relaxed profile:
 * where this device is nearest to failing, which says more about it than
 * a variant poor by design (a NEAREST close-up) far from its ideal. */
static void top_table(FILE *f, const tb__report *r, bool margins, const char *title)
{
	ranked *v = calloc((size_t)r->row_count * (size_t)r->col_count + 1, sizeof *v);
	int n = 0;
	if (!v)
		return;
	for (int row = 0; row < r->row_count; row++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			tb_status s = c ? tb_json_status(c) : TB_STATUS_COUNT;
			double x = !c ? -1 : !margins ? tb__frame(c, "median")
				   : s == TB_STATUS_PASS || s == TB_STATUS_QUALITY_WARNING
				     ? tb_json_num(tb_json_obj(c, "verify"), "warned_pixels", -1) : -1;
			if (x > 0 || (!margins && x >= 0))
				v[n++] = (ranked){ row, col, x };
		}
	qsort(v, (size_t)n, sizeof *v, by_v_desc);
	fprintf(f, "<div><h3>%s</h3><table><tr><th>case</th><th>backend</th><th>%s</th><th>status</th></tr>\n",
		title, margins ? "pixels" : "median ms");
	for (int i = 0; i < n && i < TOP_N; i++) {
		const cJSON *c = tb__cell(r, v[i].row, v[i].col);
		fputs("<tr>", f);
		tb__html_tag(f, "td", "mono", r->rows[v[i].row]);
		tb__html_tag(f, "td", NULL, r->cols[v[i].col].label);
		fprintf(f, "<td class=\"n\">%.*f</td>", margins ? 0 : 3, v[i].v);
		status_cell(f, c, false);
		fputs("</tr>\n", f);
	}
	if (!n)
		fprintf(f, "<tr><td colspan=\"4\" class=\"muted\">%s</td></tr>\n",
			margins ? "none: every conformant case passed the strict profile everywhere" : "none measured");
	fputs("</table></div>\n", f);
	free(v);
}

static void summary(FILE *f, const tb__report *r)
{
	fputs("<section id=\"summary\"><h2>Summary</h2>\n<table class=\"devices\"><tr><th>column</th><th>verdict</th>"
	      "<th>API</th><th>device</th><th>driver</th><th>type</th>",
	      f);
	bool unknown = false; /* a status texbench does not know: its own column */
	for (int col = 0; col < r->col_count; col++) {
		int counts[TB_STATUS_COUNT + 1];
		tb__count(r, col, counts);
		unknown |= counts[TB_STATUS_COUNT] > 0;
	}
	for (int s = 0; s < TB_STATUS_COUNT; s++)
		fprintf(f, "<th class=\"s-%s\">%s</th>", tb_status_name((tb_status)s), tb_status_name((tb_status)s));
	fputs(unknown ? "<th>unknown</th></tr>\n" : "</tr>\n", f);
	for (int col = 0; col < r->col_count; col++) {
		const tb__column *c = &r->cols[col];
		int counts[TB_STATUS_COUNT + 1];
		tb__count(r, col, counts);
		fprintf(f, "<tr><td><span style=\"color:%s\">&#9679;</span> ", tb__col_colour(col));
		tb__markup_text(f, c->label);
		fputs("</td>", f);
		/* the run's own rule (bench/run/summary.c): a status that fails the run makes the device not
		 * conformant; a column where every case said NOT_SUPPORTED ran nothing */
		int failing = 0, ran = 0;
		for (int s = 0; s < TB_STATUS_COUNT; s++) {
			failing += tb_status_fails_run((tb_status)s) ? counts[s] : 0;
			ran += s != TB_STATUS_NOT_SUPPORTED ? counts[s] : 0;
		}
		fprintf(f, "<td class=\"verdict %s\">%s</td>", failing ? "s-FAIL" : ran ? "s-PASS" : "",
			failing ? "NOT conformant" : ran ? "conformant" : "nothing ran");
		tb__html_tag(f, "td", NULL, tb_json_str(c->caps, "api_version")[0] ? tb_json_str(c->caps, "api_version") : "-");
		tb__html_tag(f, "td", NULL, tb_json_str(c->caps, "renderer"));
		tb__html_tag(f, "td", NULL, tb_json_str(c->caps, "driver"));
		tb__html_tag(f, "td", NULL, tb_json_str(c->caps, "device_type"));
		for (int s = 0; s < TB_STATUS_COUNT + unknown; s++)
			fprintf(f, "<td class=\"n\">%d</td>", counts[s]);
		fputs("</tr>\n", f);
	}
	fputs("</table>\n", f);
	for (int i = 0; i < r->file_count; i++) { /* the run's CI rules, when it had any */
		char line[1024];
		if (!tb__ci_summary(r->files[i].doc, line, sizeof line))
			continue;
		fputs("<p class=\"mono\">", f);
		if (r->file_count > 1) {
			tb__markup_text(f, r->files[i].label);
			fputs(": ", f);
		}
		tb__markup_text(f, line);
		fputs("</p>\n", f);
	}
	int skipped = 0; /* checks that did not run: said here, not only on hover */
	for (int row = 0; row < r->row_count; row++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			if (!c || !aniso_skipped(c)[0])
				continue;
			if (skipped++ == 0)
				fputs("<p class=\"skip\">The anisotropy verdict was not reached in:</p>\n<ul>\n", f);
			fputs("<li>", f);
			tb__markup_text(f, r->rows[row]);
			fputs(" on ", f);
			tb__markup_text(f, r->cols[col].label);
			fputs(": ", f);
			tb__markup_text(f, aniso_skipped(c));
			fputs("</li>\n", f);
		}
	if (skipped)
		fputs("</ul>\n", f);
	fputs("<div class=\"plots\">\n", f);
	top_table(f, r, false, "Slowest cases");
	top_table(f, r, true, "Nearest to failing (pixels that pass only the relaxed profile)");
	fputs("</div></section>\n", f);
}

/* --- cost against quality --------------------------------------------------------- */

static bool in_family(int fam, const char *technique)
{
	for (size_t k = 0; k < sizeof families[fam].techniques / sizeof families[fam].techniques[0] &&
			   families[fam].techniques[k];
	     k++)
		if (strcmp(families[fam].techniques[k], technique) == 0)
			return true;
	return false;
}

static void plots(FILE *f, const tb__report *r, const bool *picked)
{
	int *rows = calloc((size_t)r->row_count + 1, sizeof *rows), *keys = calloc((size_t)r->row_count + 1, sizeof *keys);
	if (!rows || !keys) {
		free(rows);
		free(keys);
		return;
	}
	fputs("<section id=\"plots\"><h2>Cost against quality</h2>\n<p>One point per variant and backend: x the median "
	      "frame time (log scale) with its p5&ndash;p95 range, y the quality against the ideal image. Filled: conformant "
	      "(PASS or QUALITY_WARNING); hollow: not. Dashed, through ringed points: a backend's Pareto "
	      "front among the conformant variants of one scene (no other is both cheaper and better; quality "
	      "figures compare only against one ideal, so each scene has its own front: hover a line to see which). "
	      "Starred: the pick on that device (What to use, above). Numbers are the keys below each plot, "
	      "placed where they do not overlap (a point without one: hover it). Quality axis: "
	      "<label class=\"tog\" for=\"m-flip\">FLIP</label><label class=\"tog\" for=\"m-psnr\">PSNR</label></p>\n",
	      f);
	for (int fam = 0; fam < FAMILIES; fam++) {
		int n = 0;
		for (int row = 0; row < r->row_count; row++)
			if (in_family(fam, r->row_tech[row])) {
				rows[n] = row;
				keys[n] = n + 1;
				n++;
			}
		fprintf(f, "<div class=\"family\" data-family=\"%s\"><h3>%s</h3>\n", families[fam].id,
			families[fam].title);
		if (!n) {
			fputs("<p class=\"muted\">no cases of this family in these results</p></div>\n", f);
			continue;
		}
		fputs("<div class=\"plots\"><div>", f);
		tb__svg_plot(f, r, rows, keys, n, picked, false);
		tb__svg_plot(f, r, rows, keys, n, picked, true);
		fputs("</div><table class=\"key\"><tr><th>#</th><th>case</th>", f);
		for (int col = 0; col < r->col_count; col++) {
			fprintf(f, "<th style=\"color:%s\">", tb__col_colour(col));
			tb__markup_text(f, r->cols[col].label);
			fputs("</th>", f);
		}
		fputs("</tr>\n", f);
		for (int i = 0; i < n; i++) {
			fprintf(f, "<tr><td class=\"n\">%d</td>", keys[i]);
			tb__html_tag(f, "td", "mono", r->rows[rows[i]]);
			for (int col = 0; col < r->col_count; col++)
				status_cell(f, tb__cell(r, rows[i], col), true);
			fputs("</tr>\n", f);
		}
		fputs("</table></div></div>\n", f);
	}
	fputs("</section>\n", f);
	free(rows);
	free(keys);
}

/* --- the status matrix --------------------------------------------------------------- */

void tb__html_column_heads(FILE *f, const tb__report *r, const char *first)
{
	fprintf(f, "<tr><th>%s</th>", first);
	for (int col = 0; col < r->col_count; col++) {
		fputs("<th>", f);
		tb__markup_text(f, r->cols[col].label);
		fputs("</th>", f);
	}
	fputs("</tr>\n", f);
}

static void matrix(FILE *f, const tb__report *r)
{
	fputs("<section id=\"matrix\"><h2>Status matrix</h2>\n<p>Every case on every backend with its median frame "
	      "time and mean FLIP; hover a cell for the reason.</p>\n<table class=\"matrix\">\n",
	      f);
	tb__html_column_heads(f, r, "case");
	for (int row = 0; row < r->row_count; row++) {
		fputs("<tr class=\"mrow\">", f);
		tb__html_tag(f, "td", "case mono", r->rows[row]);
		for (int col = 0; col < r->col_count; col++)
			status_cell(f, tb__cell(r, row, col), true);
		fputs("</tr>\n", f);
	}
	fputs("</table></section>\n", f);
}

bool tb__write_html(FILE *f, const tb__report *r, const char *html_path)
{
	fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>texbench report</title>"
		   "<style>%s</style></head>\n<body>\n"
		   "<input type=\"radio\" name=\"metric\" id=\"m-flip\" class=\"metric\" checked>"
		   "<input type=\"radio\" name=\"metric\" id=\"m-psnr\" class=\"metric\">\n<main>\n"
		   "<h1>texbench report</h1>\n<p>",
		css);
	for (int i = 0; i < r->file_count; i++) {
		fputs(i ? ", " : "Results: ", f);
		tb__markup_text(f, r->files[i].path);
		const char *time = tb_json_str(tb_json_obj(r->files[i].doc, "environment"), "time");
		if (time[0]) {
			fputs(" (", f);
			tb__markup_text(f, time);
			fputc(')', f);
		}
	}
	fputs(". <a href=\"#choice\">What to use</a> &middot; <a href=\"#summary\">Summary</a> &middot; "
	      "<a href=\"#plots\">Cost against quality</a> &middot; "
	      "<a href=\"#matrix\">Status matrix</a> &middot; <a href=\"#failures\">Failures</a> &middot; "
	      "<a href=\"#timing\">Frame times</a> &middot; <a href=\"#apis\">Across APIs</a> &middot; "
	      "<a href=\"#environment\">Environment</a></p>\n",
	      f);
	tb__html_busy_banner(f, r);
	bool *picked = tb__html_choice(f, r);
	summary(f, r);
	plots(f, r, picked);
	free(picked);
	matrix(f, r);
	tb__embedded embedded = { 0 };
	tb__html_failures(f, r, html_path, &embedded);
	tb__html_timing(f, r);
	tb__html_across_apis(f, r, html_path, &embedded);
	tb__embedded_free(&embedded);
	tb__html_environment(f, r);
	fputs("</main></body></html>\n", f);
	return !ferror(f);
}

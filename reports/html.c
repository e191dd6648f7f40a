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
enum { FAMILIES = sizeof families / sizeof families[0], MAX_IMAGE_CASES = 40, TOP_N = 5 };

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
	"svg.box .whisker{stroke:#555}svg.box .iqr{fill:#9cc3e6;stroke:#357}svg.box .med{stroke:#c00;stroke-width:2}"
	"input.metric{display:none}label.tog{border:1px solid #888;border-radius:4px;padding:1px 8px;"
	"margin-right:4px;cursor:pointer}"
	"#m-flip:checked~main .q-psnr,#m-psnr:checked~main .q-flip{display:none}"
	"#m-flip:checked~main label[for=m-flip],#m-psnr:checked~main label[for=m-psnr]{background:#357;color:#fff}"
	".im{display:block;background-size:100% 100%;image-rendering:pixelated;border:1px solid #ccc}"
	".imgs{display:flex;gap:8px;flex-wrap:wrap}.imgs figure{margin:0}.imgs .im{width:192px}"
	"figcaption{font-size:12px;color:#555}td .im{width:160px}.unstable{color:#b50}table.env td{word-break:break-all}"
	"span.busy{color:#a00;font-weight:600}p.busy{background:#fde2c8;border:1px solid #d80;padding:6px 10px}";

void tb__markup_text(FILE *f, const char *s)
{
	for (; *s; s++) {
		unsigned char ch = (unsigned char)*s;
		switch (ch) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		case '\'': fputs("&#39;", f); break;
		default:
			if (ch >= 0x20 || ch == '\t' || ch == '\n' || ch == '\r')
				fputc(ch, f);
		}
	}
}

/* <tag class="cls">text</tag> with the text escaped. */
static void tag(FILE *f, const char *t, const char *cls, const char *text)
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
	return strncmp(tb__str(c, "outcome"), "unexpected", 10) == 0 ? "unexpected" : "retried";
}

/* Why the case's anisotropy verdict was not reached ("" when it was, or
 * the case has none): bench/run/figures.h. */
static const char *aniso_skipped(const cJSON *c)
{
	return tb__str(tb__obj(tb__obj(c, "metrics"), "anisotropy_quality"), "skipped");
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
	const char *reason = tb__str(c, "reason");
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

/* The TOP_N cells with the largest median frame time, or mean FLIP (quality). */
static void top_table(FILE *f, const tb__report *r, bool quality, const char *title)
{
	ranked *v = calloc((size_t)r->row_count * (size_t)r->col_count + 1, sizeof *v);
	int n = 0;
	if (!v)
		return;
	for (int row = 0; row < r->row_count; row++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			double x = c ? (quality ? tb__quality(c, "flip_mean") : tb__frame(c, "median")) : -1;
			if (x >= 0)
				v[n++] = (ranked){ row, col, x };
		}
	qsort(v, (size_t)n, sizeof *v, by_v_desc);
	fprintf(f, "<div><h3>%s</h3><table><tr><th>case</th><th>backend</th><th>%s</th><th>status</th></tr>\n",
		title, quality ? "mean FLIP" : "median ms");
	for (int i = 0; i < n && i < TOP_N; i++) {
		const cJSON *c = tb__cell(r, v[i].row, v[i].col);
		fputs("<tr>", f);
		tag(f, "td", "mono", r->rows[v[i].row]);
		tag(f, "td", NULL, r->cols[v[i].col].label);
		fprintf(f, "<td class=\"n\">%.*f</td>", quality ? 4 : 3, v[i].v);
		status_cell(f, c, false);
		fputs("</tr>\n", f);
	}
	if (!n)
		fputs("<tr><td colspan=\"4\" class=\"muted\">none measured</td></tr>\n", f);
	fputs("</table></div>\n", f);
	free(v);
}

static void summary(FILE *f, const tb__report *r)
{
	fputs("<section id=\"summary\"><h2>Summary</h2>\n<table class=\"devices\"><tr><th>column</th><th>API</th>"
	      "<th>device</th><th>driver</th><th>type</th>",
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
		tag(f, "td", NULL, tb__str(c->caps, "api_version")[0] ? tb__str(c->caps, "api_version") : "-");
		tag(f, "td", NULL, tb__str(c->caps, "renderer"));
		tag(f, "td", NULL, tb__str(c->caps, "driver"));
		tag(f, "td", NULL, tb__str(c->caps, "device_type"));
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
	top_table(f, r, true, "Lowest quality (highest mean FLIP against the ideal)");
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

static void plots(FILE *f, const tb__report *r)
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
	      "figures compare only against one ideal, so each scene has its own front: hover a line to see which). Numbers are the keys below each plot. Quality axis: "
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
		tb__svg_plot(f, r, rows, keys, n, false);
		tb__svg_plot(f, r, rows, keys, n, true);
		fputs("</div><table class=\"key\"><tr><th>#</th><th>case</th>", f);
		for (int col = 0; col < r->col_count; col++) {
			fprintf(f, "<th style=\"color:%s\">", tb__col_colour(col));
			tb__markup_text(f, r->cols[col].label);
			fputs("</th>", f);
		}
		fputs("</tr>\n", f);
		for (int i = 0; i < n; i++) {
			fprintf(f, "<tr><td class=\"n\">%d</td>", keys[i]);
			tag(f, "td", "mono", r->rows[rows[i]]);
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

static void column_heads(FILE *f, const tb__report *r, const char *first)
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
	column_heads(f, r, "case");
	for (int row = 0; row < r->row_count; row++) {
		fputs("<tr class=\"mrow\">", f);
		tag(f, "td", "case mono", r->rows[row]);
		for (int col = 0; col < r->col_count; col++)
			status_cell(f, tb__cell(r, row, col), true);
		fputs("</tr>\n", f);
	}
	fputs("</table></section>\n", f);
}

/* --- the images of cases that did not pass ---------------------------------------- */

/* A failures-section block's start: the status, case and column, the CI
 * rules' note, the reason (the caller closes the block's div). */
static void case_head(FILE *f, const tb__report *r, int row, int col, const cJSON *c)
{
	const char *name = tb__status_name(c);
	fprintf(f, "<div class=\"failcase\"><h3><span class=\"s-%s\">%s</span> ", name, name);
	tb__markup_text(f, r->rows[row]);
	fputs(" on ", f);
	tb__markup_text(f, r->cols[col].label);
	fputs("</h3>", f);
	char note[512];
	if (tb__ci_note(c, note, sizeof note)[0])
		tag(f, "p", "ci", note);
	tag(f, "p", NULL, tb__str(c, "reason"));
}

/* The cases that did not finish with a verdict (CRASH, TIMEOUT,
 * INTERNAL_ERROR, a status texbench does not know): the reason, and a
 * crash's or a hang's backtrace (crashlog.c) folded. No images: there are
 * none. */
static void unfinished(FILE *f, const tb__report *r, int *listed)
{
	for (int col = 0; col < r->col_count; col++)
		for (int row = 0; row < r->row_count; row++) {
			const cJSON *c = tb__cell(r, row, col);
			tb_status s = c ? tb__status(c) : TB_STATUS_PASS;
			if (!c || s == TB_STATUS_PASS || s == TB_STATUS_QUALITY_WARNING || s == TB_STATUS_FAIL ||
			    s == TB_STATUS_NOT_SUPPORTED)
				continue;
			++*listed;
			case_head(f, r, row, col, c);
			const cJSON *report = tb__obj(c, "crash") ? tb__obj(c, "crash") : tb__obj(c, "hang");
			const cJSON *frames = cJSON_GetObjectItemCaseSensitive(report, "backtrace"), *fr;
			if (cJSON_GetArraySize(frames) > 0) {
				fprintf(f, "<details><summary>backtrace %s (signal %g, %d frames, innermost first)</summary><pre "
					   "class=\"mono\">",
					report == tb__obj(c, "hang") ? "when stopped" : "where it died",
					tb__num(report, "signal", 0), cJSON_GetArraySize(frames));
				cJSON_ArrayForEach(fr, frames)
				{
					tb__markup_text(f, cJSON_IsString(fr) ? fr->valuestring : "?");
					fputc('\n', f);
				}
				fputs("</pre></details>", f);
			}
			fputs("</div>\n", f);
		}
}

static void failures(FILE *f, const tb__report *r, tb__embedded *e)
{
	static const char *const kinds[] = { "rendered", "reference", "mask", "flip" };
	static const char *const captions[] = { "rendered", "reference", "error mask (red: fails, yellow: relaxed only)",
						"FLIP heat map against the ideal" };
	fputs("<section id=\"failures\"><h2>Cases that failed, warned or did not finish</h2>\n", f);
	int shown = 0, listed = 0;
	for (int col = 0; col < r->col_count; col++)
		for (int row = 0; row < r->row_count; row++) {
			const cJSON *c = tb__cell(r, row, col);
			tb_status s = c ? tb__status(c) : TB_STATUS_PASS;
			if (s != TB_STATUS_FAIL && s != TB_STATUS_QUALITY_WARNING)
				continue;
			listed++;
			case_head(f, r, row, col, c);
			if (shown == MAX_IMAGE_CASES) {
				fprintf(f, "<p class=\"muted\">images not embedded (the first %d cases have theirs)</p></div>\n",
					MAX_IMAGE_CASES);
				continue;
			}
			shown++;
			fputs("<div class=\"imgs\">", f);
			for (int k = 0; k < 4; k++) {
				char buf[1100];
				const char *path = tb__image_path(r, col, c, kinds[k], buf, sizeof buf);
				fputs("<figure>", f);
				if (!path || !tb__embed_png(f, e, path, kinds[k]))
					fputs("<p class=\"muted\">not kept</p>", f);
				tag(f, "figcaption", NULL, captions[k]);
				fputs("</figure>", f);
			}
			fputs("</div></div>\n", f);
		}
	unfinished(f, r, &listed);
	if (!listed)
		fputs("<p>None: every case passed or was not supported.</p>\n", f);
	fputs("</section>\n", f);
}

/* --- frame-time distributions -------------------------------------------------------- */

/* The banner: how many cases' frames were timed on a busy machine, the
 * largest share others used; nothing when none was. */
static void busy_banner(FILE *f, const tb__report *r)
{
	int busy = 0, timed = 0;
	double most = 0, share;
	for (int row = 0; row < r->row_count; row++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			timed += c && tb__obj(c, "frame_ms") != NULL;
			if (c && tb_busy_case(c, &share)) {
				busy++;
				most = fmax(most, share);
			}
		}
	if (busy)
		fprintf(f, "<p class=\"busy\"><b>A busy machine:</b> %d of %d timed cases were timed while other "
			   "processes used more than the threshold of the cores (up to %.0f%%; <a href=\"#timing\">Frame "
			   "times</a> marks each). Their times are not comparable: compare and ab call them unknown. Run "
			   "them again on an idle machine.</p>\n",
			busy, timed, 100 * most);
}

static void timing(FILE *f, const tb__report *r)
{
	fputs("<section id=\"timing\"><h2>Frame times</h2>\n<p>Each case's samples (ms per frame) as a box plot on one "
	      "scale per row: whiskers min to max, ticks p5 and p95, box the quartiles, red the median. "
	      "\"unstable\": the timed trials disagree (the reason on hover); \"busy machine\": other processes "
	      "used more than the threshold of the cores while it was timed (how much on hover), so its time is "
	      "not comparable.</p>\n<table class=\"timing\">\n",
	      f);
	column_heads(f, r, "case");
	for (int row = 0; row < r->row_count; row++) {
		double lo = INFINITY, hi = 0;
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col), *s;
			cJSON_ArrayForEach(s, cJSON_GetObjectItemCaseSensitive(tb__obj(c, "frame_ms"), "samples"))
				if (cJSON_IsNumber(s)) {
					lo = fmin(lo, s->valuedouble);
					hi = fmax(hi, s->valuedouble);
				}
		}
		if (!(hi > 0))
			continue;
		fputs("<tr>", f);
		tag(f, "td", "mono", r->rows[row]);
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			fputs("<td>", f);
			if (c && tb__svg_box(f, c, lo, hi)) {
				const cJSON *stable = cJSON_GetObjectItemCaseSensitive(c, "stable");
				fprintf(f, "<br>%.3f ms, n %d, ", tb__frame(c, "median"), (int)tb__frame(c, "n"));
				double share;
				if (tb_busy_case(c, &share)) {
					fputs("<span class=\"busy\" title=\"", f);
					tb__markup_text(f, tb__str(c, "stable_reason"));
					fprintf(f, "\">busy machine: others used %.0f%% of the cores</span>", 100 * share);
				} else if (cJSON_IsFalse(stable)) {
					fputs("<span class=\"unstable\" title=\"", f);
					tb__markup_text(f, tb__str(c, "stable_reason"));
					fputs("\">unstable</span>", f);
				} else {
					fputs(cJSON_IsTrue(stable) ? "stable" : "stability not recorded", f);
				}
			}
			fputs("</td>", f);
		}
		fputs("</tr>\n", f);
	}
	fputs("</table></section>\n", f);
}

/* --- across APIs -------------------------------------------------------------------- */

static void across_apis(FILE *f, const tb__report *r, const char *html_path, tb__embedded *e)
{
	char tmp[1100];
	snprintf(tmp, sizeof tmp, "%.1000s.diff-%d.png", html_path, (int)getpid());
	fputs("<section id=\"apis\"><h2>Across APIs</h2>\n<p>Where a case's rendered image was kept on several "
	      "backends, each is compared with the first: the largest channel difference (of 255), the share of "
	      "pixels that differ at all, PSNR between them, and the difference (black: equal; red from 1/255, "
	      "yellow at 48/255 and more). A run keeps every rendered image with <code>--report</code> or "
	      "<code>--keep-rendered</code>, otherwise only those of cases that did not pass.</p>\n"
	      "<table class=\"apis\"><tr><th>case</th><th>backends</th><th>max diff</th><th>pixels differing</th>"
	      "<th>PSNR dB</th><th>difference</th></tr>\n",
	      f);
	int compared = 0;
	for (int row = 0; row < r->row_count; row++) {
		char base_buf[1100], buf[1100];
		const char *base = NULL;
		int base_col = -1;
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			const char *path = c ? tb__image_path(r, col, c, "rendered", buf, sizeof buf) : NULL;
			if (!path)
				continue;
			if (!base) {
				snprintf(base_buf, sizeof base_buf, "%s", path);
				base = base_buf;
				base_col = col;
				continue;
			}
			tb__image_diff d;
			char err[512];
			fputs("<tr class=\"apirow\">", f);
			tag(f, "td", "mono", r->rows[row]);
			fputs("<td>", f);
			tb__markup_text(f, r->cols[col].label);
			fputs(" against ", f);
			tb__markup_text(f, r->cols[base_col].label);
			fputs("</td>", f);
			compared++;
			if (!tb__compare_images(path, base, tmp, &d, err, sizeof err)) {
				fputs("<td colspan=\"4\" class=\"muted\">cannot compare: ", f);
				tb__markup_text(f, err);
				fputs("</td></tr>\n", f);
				continue;
			}
			fprintf(f, "<td class=\"n\">%d</td><td class=\"n\">%.2f%%</td><td class=\"n\">", d.max_diff,
				d.share * 100);
			if (isinf(d.psnr_db))
				fputs("equal", f);
			else
				fprintf(f, "%.1f", d.psnr_db);
			fputs("</td><td>", f);
			if (d.image) {
				tb__embed_png(f, e, tmp, "difference");
				unlink(tmp);
			} else {
				fputs("identical", f);
			}
			fputs("</td></tr>\n", f);
		}
	}
	if (!compared)
		fputs("<tr><td colspan=\"6\" class=\"muted\">no case has rendered images kept on two backends</td></tr>\n",
		      f);
	fputs("</table></section>\n", f);
}

/* --- environment and capabilities ------------------------------------------------------ */

/* A JSON value as text: strings as they are, the rest as compact JSON. */
static void value(FILE *f, const cJSON *v)
{
	if (cJSON_IsString(v)) {
		tb__markup_text(f, v->valuestring);
		return;
	}
	char *text = v ? cJSON_PrintUnformatted(v) : NULL;
	tb__markup_text(f, text ? text : "");
	free(text);
}

static void environment(FILE *f, const tb__report *r)
{
	fputs("<section id=\"environment\"><h2>Environment and capabilities</h2>\n", f);
	for (int i = 0; i < r->file_count; i++) {
		const tb__results_file *file = &r->files[i];
		const cJSON *tb = tb__obj(file->doc, "texbench"), *e;
		fputs("<h3>", f);
		tb__markup_text(f, file->label);
		fputs(": ", f);
		tb__markup_text(f, file->path);
		fputs("</h3><p>texbench ", f);
		tb__markup_text(f, tb__str(tb, "version"));
		fputs(", commit ", f);
		tb__markup_text(f, tb__str(tb, "commit"));
		fputs("</p>\n<table class=\"env\">", f);
		cJSON_ArrayForEach(e, tb__obj(file->doc, "environment"))
		{
			fputs("<tr>", f);
			tag(f, "th", NULL, e->string);
			fputs("<td class=\"mono\">", f);
			value(f, e);
			fputs("</td></tr>\n", f);
		}
		fputs("</table>\n", f);
	}
	/* capabilities: a row per key any column has, a column per backend */
	fputs("<h3>Capabilities</h3><table class=\"caps\">\n", f);
	column_heads(f, r, "");
	fputs("<tr><th>started</th>", f);
	for (int col = 0; col < r->col_count; col++) {
		const cJSON *entry = r->cols[col].entry;
		fputs("<td>", f);
		fputs(!entry ? "not listed" : cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(entry, "started")) ? "yes" : "no: ", f);
		if (entry && !cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(entry, "started")))
			tb__markup_text(f, tb__str(entry, "reason"));
		fputs("</td>", f);
	}
	fputs("</tr>\n<tr><th>empty frame, median ms</th>", f);
	for (int col = 0; col < r->col_count; col++) {
		double ms = tb__num(tb__obj(r->cols[col].entry, "empty_frame_ms"), "median", -1);
		if (ms >= 0)
			fprintf(f, "<td class=\"n\">%.4f</td>", ms);
		else
			fputs("<td></td>", f);
	}
	fputs("</tr>\n", f);
	for (int col = 0; col < r->col_count; col++) {
		const cJSON *k;
		cJSON_ArrayForEach(k, r->cols[col].caps)
		{
			bool seen = false;
			for (int prev = 0; prev < col && !seen; prev++)
				seen = cJSON_GetObjectItemCaseSensitive(r->cols[prev].caps, k->string) != NULL;
			if (seen)
				continue;
			fputs("<tr>", f);
			tag(f, "th", NULL, k->string);
			for (int other = 0; other < r->col_count; other++) {
				fputs("<td>", f);
				value(f, cJSON_GetObjectItemCaseSensitive(r->cols[other].caps, k->string));
				fputs("</td>", f);
			}
			fputs("</tr>\n", f);
		}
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
		const char *time = tb__str(tb__obj(r->files[i].doc, "environment"), "time");
		if (time[0]) {
			fputs(" (", f);
			tb__markup_text(f, time);
			fputc(')', f);
		}
	}
	fputs(". <a href=\"#summary\">Summary</a> &middot; <a href=\"#plots\">Cost against quality</a> &middot; "
	      "<a href=\"#matrix\">Status matrix</a> &middot; <a href=\"#failures\">Failures</a> &middot; "
	      "<a href=\"#timing\">Frame times</a> &middot; <a href=\"#apis\">Across APIs</a> &middot; "
	      "<a href=\"#environment\">Environment</a></p>\n",
	      f);
	busy_banner(f, r);
	summary(f, r);
	plots(f, r);
	matrix(f, r);
	tb__embedded embedded = { 0 };
	failures(f, r, &embedded);
	timing(f, r);
	across_apis(f, r, html_path, &embedded);
	tb__embedded_free(&embedded);
	environment(f, r);
	fputs("</main></body></html>\n", f);
	return !ferror(f);
}

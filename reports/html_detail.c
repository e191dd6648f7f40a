/* html_detail.c - the HTML report's detail sections: the images of the
 * cases that did not pass, the frame-time distributions (the busy-machine
 * banner), the same cases across APIs, and the environment and
 * capabilities (html.c writes the page around them). */
#include "html_impl.h"
#include "writers.h"

#include "bench/run/busy.h" /* tb_busy_case: frames timed on a busy machine */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { MAX_IMAGE_CASES = 40 }; /* the cases whose images the report shows, at most */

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
		tb__html_tag(f, "p", "ci", note);
	tb__html_tag(f, "p", NULL, tb_json_str(c, "reason"));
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
			tb_status s = c ? tb_json_status(c) : TB_STATUS_PASS;
			if (!c || s == TB_STATUS_PASS || s == TB_STATUS_QUALITY_WARNING || s == TB_STATUS_FAIL ||
			    s == TB_STATUS_NOT_SUPPORTED)
				continue;
			++*listed;
			case_head(f, r, row, col, c);
			const cJSON *report = tb_json_obj(c, "crash") ? tb_json_obj(c, "crash") : tb_json_obj(c, "hang");
			const cJSON *frames = cJSON_GetObjectItemCaseSensitive(report, "backtrace"), *fr;
			if (cJSON_GetArraySize(frames) > 0) {
				fprintf(f, "<details><summary>backtrace %s (signal %g, %d frames, innermost first)</summary><pre "
					   "class=\"mono\">",
					report == tb_json_obj(c, "hang") ? "when stopped" : "where it died",
					tb_json_num(report, "signal", 0), cJSON_GetArraySize(frames));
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

void tb__html_failures(FILE *f, const tb__report *r, const char *html_path, tb__embedded *e)
{
	static const char *const kinds[] = { "rendered", "reference", "mask", "flip" };
	static const char *const captions[] = { "rendered", "reference", "error mask (red: fails, yellow: relaxed only)",
						"FLIP heat map against the ideal" };
	fputs("<section id=\"failures\"><h2>Cases that failed, warned or did not finish</h2>\n", f);
	int shown = 0, listed = 0;
	char tmp[1100]; /* a reduced copy of a large picture, beside the report while it is embedded */
	snprintf(tmp, sizeof tmp, "%.1000s.small-%d.png", html_path, (int)getpid());
	for (int col = 0; col < r->col_count; col++)
		for (int row = 0; row < r->row_count; row++) {
			const cJSON *c = tb__cell(r, row, col);
			tb_status s = c ? tb_json_status(c) : TB_STATUS_PASS;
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
				int marked = -1;
				/* the mask full size: a single flagged pixel must stay one */
				if (!path || !(k == 2 ? tb__embed_png(f, e, path, kinds[k])
						      : tb__embed_png_reduced(f, e, path, kinds[k], tmp)))
					fputs("<p class=\"muted\">not kept</p>", f);
				else if (k == 2) /* the mask: a few flagged pixels ringed so that they can be found */
					marked = tb__mark_flagged(f, path);
				tb__html_tag(f, "figcaption", NULL, captions[k]);
				if (marked > 0 && marked <= TB__MARK_MAX)
					fprintf(f, "<figcaption class=\"marked\">%d flagged pixel%s ringed</figcaption>", marked,
						marked == 1 ? "" : "s");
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
void tb__html_busy_banner(FILE *f, const tb__report *r)
{
	int busy = 0, timed = 0;
	double most = 0, share;
	for (int row = 0; row < r->row_count; row++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			timed += c && tb_json_obj(c, "frame_ms") != NULL;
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

void tb__html_timing(FILE *f, const tb__report *r)
{
	fputs("<section id=\"timing\"><h2>Frame times</h2>\n<p>Each case's samples (ms per frame) as a box plot on one "
	      "scale per row (its ends and middle in ms below each box): whiskers min to max, ticks p5 and p95, box "
	      "the quartiles, red the median. "
	      "\"unstable\": the timed trials disagree (the reason on hover); \"busy machine\": other processes "
	      "used more than the threshold of the cores while it was timed (how much on hover), so its time is "
	      "not comparable.</p>\n<table class=\"timing\">\n",
	      f);
	tb__html_column_heads(f, r, "case");
	for (int row = 0; row < r->row_count; row++) {
		double lo = INFINITY, hi = 0;
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col), *s;
			cJSON_ArrayForEach(s, cJSON_GetObjectItemCaseSensitive(tb_json_obj(c, "frame_ms"), "samples"))
				if (cJSON_IsNumber(s)) {
					lo = fmin(lo, s->valuedouble);
					hi = fmax(hi, s->valuedouble);
				}
		}
		if (!(hi > 0))
			continue;
		fputs("<tr>", f);
		tb__html_tag(f, "td", "mono", r->rows[row]);
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, row, col);
			fputs("<td>", f);
			if (c && tb__svg_box(f, c, lo, hi)) {
				const cJSON *stable = cJSON_GetObjectItemCaseSensitive(c, "stable");
				fprintf(f, "<br>%.3f ms, n %d, ", tb__frame(c, "median"), (int)tb__frame(c, "n"));
				double share;
				if (tb_busy_case(c, &share)) {
					fputs("<span class=\"busy\" title=\"", f);
					tb__markup_text(f, tb_json_str(c, "stable_reason"));
					fprintf(f, "\">busy machine: others used %.0f%% of the cores</span>", 100 * share);
				} else if (cJSON_IsFalse(stable)) {
					fputs("<span class=\"unstable\" title=\"", f);
					tb__markup_text(f, tb_json_str(c, "stable_reason"));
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

void tb__html_across_apis(FILE *f, const tb__report *r, const char *html_path, tb__embedded *e)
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
			tb__html_tag(f, "td", "mono", r->rows[row]);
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
			/* the count beside the share: 3 pixels of 65536 are 0.005%, not "0.00%" */
			long px = (long)d.width * d.height, differ = lround(d.share * (double)px);
			fprintf(f, "<td class=\"n\">%d</td><td class=\"n\">%ld of %ld (%.*f%%)</td><td class=\"n\">",
				d.max_diff, differ, px, d.share > 0 && d.share < 0.001 ? 4 : 2, d.share * 100);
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

void tb__html_environment(FILE *f, const tb__report *r)
{
	fputs("<section id=\"environment\"><h2>Environment and capabilities</h2>\n", f);
	for (int i = 0; i < r->file_count; i++) {
		const tb__results_file *file = &r->files[i];
		const cJSON *tb = tb_json_obj(file->doc, "texbench"), *e;
		fputs("<h3>", f);
		tb__markup_text(f, file->label);
		fputs(": ", f);
		tb__markup_text(f, file->path);
		fputs("</h3><p>texbench ", f);
		tb__markup_text(f, tb_json_str(tb, "version"));
		fputs(", commit ", f);
		tb__markup_text(f, tb_json_str(tb, "commit"));
		fputs("</p>\n<table class=\"env\">", f);
		cJSON_ArrayForEach(e, tb_json_obj(file->doc, "environment"))
		{
			fputs("<tr>", f);
			tb__html_tag(f, "th", NULL, e->string);
			fputs("<td class=\"mono\">", f);
			value(f, e);
			fputs("</td></tr>\n", f);
		}
		fputs("</table>\n", f);
	}
	/* capabilities: a row per key any column has, a column per backend */
	fputs("<h3>Capabilities</h3><table class=\"caps\">\n", f);
	tb__html_column_heads(f, r, "");
	fputs("<tr><th>started</th>", f);
	for (int col = 0; col < r->col_count; col++) {
		const cJSON *entry = r->cols[col].entry;
		fputs("<td>", f);
		fputs(!entry ? "not listed" : cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(entry, "started")) ? "yes" : "no: ", f);
		if (entry && !cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(entry, "started")))
			tb__markup_text(f, tb_json_str(entry, "reason"));
		fputs("</td>", f);
	}
	fputs("</tr>\n<tr><th>empty frame, median ms</th>", f);
	for (int col = 0; col < r->col_count; col++) {
		double ms = tb_json_num(tb_json_obj(r->cols[col].entry, "empty_frame_ms"), "median", -1);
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
			tb__html_tag(f, "th", NULL, k->string);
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

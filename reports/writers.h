/* writers.h - the report writers: HTML, JUnit XML, CSV and Markdown made
 * from one or more results.json files (schema in bench/run/results.h), so that they
 * work on results from other machines as well as at the end of a run.
 *
 *   texbench report A.json B.json --html report.html --junit junit.xml
 *   int rc = tb_report_command(argc, argv);        // the subcommand
 *   int rc = tb_report_after_run("out/report", "out/results.json"); // run --report
 *
 * Several files give one report with a column per device: each backend of
 * each file is a column ("gl", or "<file label> gl" with several files).
 *
 * Ownership: the tb__report owns the parsed files (tb__report_free); the
 * columns, rows and cells point into them.
 */
#ifndef TB_WRITERS_H
#define TB_WRITERS_H

#include <cjson/cJSON.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "bench/judge/verify.h"
#include "bench/run/results.h"

/* `texbench report RESULTS.json... [--html F] [--junit F] [--csv F]
 * [--markdown F]`: 0 written, 2 for bad usage or a file that could not be
 * read (the other files are still reported), 1 when an output cannot be
 * written. */
int tb_report_command(int argc, char **argv);

/* `texbench run --report DIR`: DIR/report.html, junit.xml, results.csv and
 * summary.md from the run's results; prints where report.html is. 0 written,
 * otherwise 1 with the reason on stderr. */
int tb_report_after_run(const char *dir, const char *results_json);

/* --- shared by the writers in reports/ --- */

typedef struct tb__results_file {
	char *path;         /* as given */
	char *dir;          /* its folder: kept images are looked up there too */
	char label[64];     /* its folder's name ("<parent>/results" for one named results), or
			     * "file N" when two files' folders have the same name */
	cJSON *doc;
} tb__results_file;

/* One backend of one results file. */
typedef struct tb__column {
	const tb__results_file *file;
	const char *backend;   /* "gl", "vk", ... */
	const cJSON *entry;    /* its "backends" entry (NULL when the file lists it not) */
	const cJSON *caps;     /* entry's caps, or NULL */
	char label[128];       /* "gl", or "<file label> gl" when there are several files */
} tb__column;

typedef struct tb__report {
	tb__results_file *files;
	int file_count;
	tb__column *cols;
	int col_count;
	const char **rows;      /* distinct case names, in the order first met */
	const char **row_tech;  /* each row's technique */
	int row_count;
	const cJSON **cells;    /* row_count x col_count: the case's result there, or NULL */
} tb__report;

/* Reads and checks each file (missing, not JSON, not texbench results:
 * a message naming the file on stderr) and builds the table from those
 * that are good. Returns how many files were bad; r holds the good ones
 * (r->file_count may be 0). */
int tb__report_load(tb__report *r, char **paths, int count);
void tb__report_free(tb__report *r);

static inline const cJSON *tb__cell(const tb__report *r, int row, int col)
{
	return r->cells[(size_t)row * (size_t)r->col_count + (size_t)col];
}

/* A case result's median frame ms, p5, p95 (< 0 when not timed), quality
 * figures (< 0 when none; psnr INFINITY when equal to the ideal). Its
 * members and status: bench/io/json.h, bench/run/results.h. */
/* The status's name, "unknown" for a value texbench does not know (safe to
 * print unescaped). */
const char *tb__status_name(const cJSON *c);
double tb__frame(const cJSON *c, const char *stat);
double tb__quality(const cJSON *c, const char *figure);
/* What the run's CI rules (--expect, --flakes) made of a case, for the
 * writers: "expected FAIL by base.txt:3" for a failure its baseline named,
 * "flaky: FAIL PASS" for a case that passed on a retry, "failed every
 * attempt: FAIL FAIL" for one that did not, "unexpected pass: expected
 * FAIL by base.txt:3", "unexpected: expected FAIL by base.txt:3" (another
 * failure), "unexpected: no rule expects it"; "" when no rule applies.
 * tb__expected_failure: a failing case its baseline expected (it does not
 * fail the run). */
const char *tb__ci_note(const cJSON *c, char *buf, size_t len);
bool tb__expected_failure(const cJSON *c);
/* One line on a results file's CI rules ("expectations base.txt (3 rules):
 * 2 expected failures, 0 unexpected failures, 1 unexpected pass; flakes
 * flakes.txt (2 retries): 1 flaky, 0 failed every attempt") in buf, or
 * NULL when the run had neither. */
const char *tb__ci_summary(const cJSON *doc, char *buf, size_t len);
/* The cases of column col per status; counts[TB_STATUS_COUNT]: unknown
 * statuses. */
void tb__count(const tb__report *r, int col, int counts[TB_STATUS_COUNT + 1]);
/* The path of one of a case's kept images ("rendered", "mask"...) that
 * exists here: as recorded, else in the results file's own images/
 * folder (results copied from another machine); NULL when none. */
const char *tb__image_path(const tb__report *r, int col, const cJSON *c, const char *kind, char *buf, size_t len);
/* The same for a recorded path rec and a results file's folder dir (buf
 * holds the path when it is not rec). */
const char *tb__image_found(const char *rec, const char *dir, char *buf, size_t len);

/* --- the HTML report's parts (reports/html.c, svg.c, images.c) --- */

/* Text escaped for HTML or XML character data and attribute values (the
 * control characters XML 1.0 forbids dropped). */
void tb__markup_text(FILE *f, const char *s);
/* The colour of column col in plots and keys. */
const char *tb__col_colour(int col);
/* A cost-against-quality plot of the given rows (median frame ms with its
 * p5-p95 range on x, FLIP or PSNR on y), a point per row and column, each
 * column's Pareto front among its conformant points (PASS,
 * QUALITY_WARNING); a point is labelled with its row's key number
 * (keys[i] for rows[i]) where the label overlaps no other; picked (row x
 * col, or NULL) stars a family scene's pick. Returns the points drawn. */
int tb__svg_plot(FILE *f, const tb__report *r, const int *rows, const int *keys, int count, const bool *picked,
		 bool psnr);
/* A box plot of a case's frame_ms.samples on the scale lo..hi ms (min and
 * max whiskers, p5 and p95 ticks, quartile box, median); false when the
 * case has no samples. */
bool tb__svg_box(FILE *f, const cJSON *c, double lo, double hi);
/* The images one HTML file has embedded so far, by content: the same
 * picture (a case's reference on each backend) is embedded once. Zero is
 * empty; tb__embedded_free releases it. */
typedef struct tb__embedded {
	uint64_t *hashes;
	int count, capacity;
} tb__embedded;
void tb__embedded_free(tb__embedded *e);
/* The PNG file at path as a <span class="im imN" role="img"> drawn from a
 * CSS rule holding it as a data: URI, the rule written with its first use
 * (alt: what it shows); false (and nothing written) when it cannot be read,
 * is not a PNG or is over 4 MB. */
bool tb__embed_png(FILE *f, tb__embedded *e, const char *path, const char *alt);
/* The same, a picture larger than 640 pixels a side as a box-filtered copy
 * of 640 (made at tmp, then removed) inside a link to the full-size file;
 * the full size where no copy can be made. */
bool tb__embed_png_reduced(FILE *f, tb__embedded *e, const char *path, const char *alt, const char *tmp);
/* Over an embedded error mask (path) with at most TB__MARK_MAX flagged
 * pixels: a ring around each, so that one to a few pixels can be found
 * (an SVG laid over the image of the same figure); the count of flagged
 * pixels, or -1 when the mask cannot be read. */
#define TB__MARK_MAX 64
int tb__mark_flagged(FILE *f, const char *path);
/* Two same-sized images compared: the largest channel difference, the
 * share of pixels that differ at all, PSNR (INFINITY when equal); when
 * they differ, the difference image written to the PNG file tmp (image:
 * true; the caller embeds and removes it). False with the reason when
 * either cannot be loaded or their sizes differ. */
typedef struct tb__image_diff {
	int max_diff;
	double share;
	double psnr_db;
	int width, height;
	bool image;
} tb__image_diff;
bool tb__compare_images(const char *a, const char *b, const char *tmp, tb__image_diff *d, char *err, size_t errlen);

/* The writers; false when the file could not be written. */
bool tb__write_junit(FILE *f, const tb__report *r);
bool tb__write_csv(FILE *f, const tb__report *r);
bool tb__write_markdown(FILE *f, const tb__report *r);
bool tb__write_html(FILE *f, const tb__report *r, const char *html_path);

#endif

/* command.c - `texbench report` and `texbench run --report DIR`: results
 * files in, the four report files out (writers.h). */
#include "writers.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "bench/run/harness.h"

enum { OUT_HTML, OUT_JUNIT, OUT_CSV, OUT_MARKDOWN, OUT_COUNT };
static const char *const out_options[OUT_COUNT] = { "--html", "--junit", "--csv", "--markdown" };

/* Writes one output through its writer; false with the reason on stderr. */
static bool write_one(int kind, const char *path, const tb__report *r)
{
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "texbench report: cannot write '%s': %s\n", path, strerror(errno));
		return false;
	}
	bool ok = kind == OUT_HTML    ? tb__write_html(f, r, path)
		  : kind == OUT_JUNIT ? tb__write_junit(f, r)
		  : kind == OUT_CSV   ? tb__write_csv(f, r)
				      : tb__write_markdown(f, r);
	int saved = errno;
	if (fclose(f) != 0 || !ok) {
		fprintf(stderr, "texbench report: cannot write '%s': %s\n", path, strerror(ok ? errno : saved));
		return false;
	}
	return true;
}

/* Loads the files and writes the outputs named (NULL: not asked); the
 * exit status of tb_report_command. */
static int report(char **paths, int count, const char *const out[OUT_COUNT])
{
	tb__report r;
	int bad = tb__report_load(&r, paths, count);
	if (r.file_count == 0) {
		fprintf(stderr, "texbench report: no results to report (%d file%s could not be used)\n", bad,
			bad == 1 ? "" : "s");
		tb__report_free(&r);
		return 2;
	}
	bool written = true;
	for (int k = 0; k < OUT_COUNT; k++)
		if (out[k])
			written = write_one(k, out[k], &r) && written;
	tb__report_free(&r);
	return bad ? 2 : written ? 0 : 1;
}

int tb_report_command(int argc, char **argv)
{
	const char *out[OUT_COUNT] = { 0 };
	char **paths = calloc((size_t)argc, sizeof *paths);
	int count = 0, rc = 0;
	if (!paths) {
		fprintf(stderr, "texbench report: out of memory for %d arguments\n", argc);
		return 1;
	}
	for (int i = 2; i < argc && !rc; i++) {
		int kind = -1;
		for (int k = 0; k < OUT_COUNT; k++)
			if (strcmp(argv[i], out_options[k]) == 0)
				kind = k;
		if (kind >= 0 && i + 1 < argc) {
			out[kind] = argv[++i];
		} else if (kind >= 0 || argv[i][0] == '-') {
			fprintf(stderr, "texbench report: %s '%s' (allowed: --html F, --junit F, --csv F, --markdown F)\n",
				kind >= 0 ? "option needs a file name:" : "unknown option", argv[i]);
			rc = 2;
		} else {
			paths[count++] = argv[i];
		}
	}
	if (!rc && (!count || !(out[OUT_HTML] || out[OUT_JUNIT] || out[OUT_CSV] || out[OUT_MARKDOWN]))) {
		fprintf(stderr, "texbench report: %s\n(usage: texbench report RESULTS.json... [--html F] [--junit F] "
				"[--csv F] [--markdown F])\n",
			count ? "nothing to write: name at least one output" : "no results files given");
		rc = 2;
	}
	if (!rc)
		rc = report(paths, count, out);
	free(paths);
	return rc;
}

int tb_report_after_run(const char *dir, const char *results_json)
{
	static const char *const names[OUT_COUNT] = { "report.html", "junit.xml", "results.csv", "summary.md" };
	char paths[OUT_COUNT][1100];
	const char *out[OUT_COUNT];
	if (!tb_make_dirs(dir)) {
		fprintf(stderr, "texbench: cannot create the report folder '%s': %s\n", dir, strerror(errno));
		return 1;
	}
	for (int k = 0; k < OUT_COUNT; k++) {
		snprintf(paths[k], sizeof paths[k], "%.1000s/%s", dir, names[k]);
		out[k] = paths[k];
	}
	char *files[1] = { (char *)results_json };
	int rc = report(files, 1, out);
	if (rc == 0)
		printf("report: %s (with %s, %s, %s)\n", paths[OUT_HTML], names[OUT_JUNIT], names[OUT_CSV],
		       names[OUT_MARKDOWN]);
	return rc ? 1 : 0;
}

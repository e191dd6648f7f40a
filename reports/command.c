/* command.c - `texbench report` and `texbench run --report DIR`: results
 * files in, the four report files out (writers.h). `texbench report
 * RESULTS.json...` with no output named writes report.html beside the
 * first results file and says where. */
#include "writers.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "bench/run/harness.h"
#include "bench/run/suggest.h"

enum { OUT_HTML, OUT_JUNIT, OUT_CSV, OUT_MARKDOWN, OUT_COUNT };
static const char *const out_options[OUT_COUNT] = { "--html", "--junit", "--csv", "--markdown" };
static const char see_help[] = "(see texbench report --help)";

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
 * exit status of tb_report_command; wrote[k]: output k was written. */
static int report(char **paths, int count, const char *const out[OUT_COUNT], bool wrote[OUT_COUNT])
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
		if (out[k]) {
			wrote[k] = write_one(k, out[k], &r);
			written = wrote[k] && written;
		}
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
			tb_suggest s = tb_suggest_start(argv[i]);
			for (int k = 0; k < OUT_COUNT && kind < 0; k++)
				tb_suggest_try(&s, out_options[k], strlen(out_options[k]));
			char near[320];
			fprintf(stderr, "texbench report: %s '%s' (allowed: --html F, --junit F, --csv F, --markdown F)%s\n%s\n",
				kind >= 0 ? "option needs a file name:" : "unknown option", argv[i],
				tb_suggest_text(&s, near, sizeof near), see_help);
			rc = 2;
		} else {
			paths[count++] = argv[i];
		}
	}
	if (!rc && !count) {
		fprintf(stderr, "texbench report: no results files given (usage: texbench report RESULTS.json... "
				"[--html F] [--junit F] [--csv F] [--markdown F])\n%s\n", see_help);
		rc = 2;
	}
	/* no output named: report.html beside the first results file */
	char beside[TB_PATH_LEN + 16];
	bool chosen = !rc && !(out[OUT_HTML] || out[OUT_JUNIT] || out[OUT_CSV] || out[OUT_MARKDOWN]);
	if (chosen) {
		const char *slash = strrchr(paths[0], '/');
		int dir = slash ? (int)(slash - paths[0]) + 1 : 0; /* with its '/' */
		if (dir > TB_PATH_LEN) {
			fprintf(stderr, "texbench report: the folder of '%.60s...' is too long to write report.html in; "
					"name the output (--html F)\n", paths[0]);
			rc = 2;
		}
		snprintf(beside, sizeof beside, "%.*sreport.html", dir < TB_PATH_LEN ? dir : 0, paths[0]);
		out[OUT_HTML] = beside;
	}
	bool wrote[OUT_COUNT] = { false };
	if (!rc)
		rc = report(paths, count, out, wrote);
	if (chosen && wrote[OUT_HTML])
		printf("report: %s (beside %s; --html F, --junit F, --csv F or --markdown F write elsewhere)\n", beside,
		       paths[0]);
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
	bool wrote[OUT_COUNT] = { false };
	int rc = report(files, 1, out, wrote);
	if (rc == 0)
		printf("report: %s (with %s, %s, %s)\n", paths[OUT_HTML], names[OUT_JUNIT], names[OUT_CSV],
		       names[OUT_MARKDOWN]);
	return rc ? 1 : 0;
}

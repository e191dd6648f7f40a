/* cli.c - what the command line's parts share: usage errors that say
 * where the help is, values checked (numbers, seconds, sizes, suites), and
 * `texbench list` (cli.h). */
#include "bench/run/cli.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/render/render.h"
#include "bench/run/harness.h"
#include "bench/run/suggest.h"

/* --- usage ---------------------------------------------------------------- */

/* Whether the words after the command ask for its help: --help or -h, not
 * as the value of ab's --a, --b or --prefix (a command line of their own). */
bool tb__wants_help(int argc, char **argv)
{
	for (int i = 2; i < argc; i++)
		if ((strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) &&
		    !(strcmp(argv[1], "ab") == 0 && (strcmp(argv[i - 1], "--a") == 0 || strcmp(argv[i - 1], "--b") == 0 ||
						    strcmp(argv[i - 1], "--prefix") == 0)))
			return true;
	return false;
}

/* The command whose --help a usage error points to ("" for texbench's). */
const char *tb__help_command = "";

int tb__usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "texbench: ");
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "\n(see texbench %s%s--help)\n", tb__help_command, tb__help_command[0] ? " " : "");
	return 2;
}

/* --- values ---------------------------------------------------------------- */

bool tb__parse_int(const char *s, int lo, int hi, int *out)
{
	char *end;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || end == s || *end || v < lo || v > hi)
		return false;
	*out = (int)v;
	return true;
}

bool tb__parse_seconds(const char *s, double *out)
{
	char *end;
	double v = strtod(s, &end);
	if (end == s || *end || !(v > 0 && v <= 86400))
		return false;
	*out = v;
	return true;
}

bool tb__parse_size(const char *s, int *w, int *h)
{
	char buf[64];
	if (strlen(s) >= sizeof buf) /* refused rather than cut: a cut value is another size */
		return false;
	snprintf(buf, sizeof buf, "%s", s);
	char *x = strchr(buf, 'x');
	if (!x)
		return false;
	*x = 0;
	/* 4096 at most: the reference keeps a ~160-byte record per pixel. */
	return tb__parse_int(buf, 8, 4096, w) && tb__parse_int(x + 1, 8, 4096, h);
}

int tb__parse_suite(const char *v, tb_suite *out)
{
	if (!v)
		return tb__usage_error("option '--suite' needs a value (allowed: %s)", TB_SUITE_NAMES);
	if (!tb_suite_parse(v, out)) {
		char near[320];
		tb_suggest s = tb_suggest_start(v);
		tb_suggest_names(&s, TB_SUITE_NAMES, ", ");
		return tb__usage_error("--suite: unknown suite '%s' (allowed: %s)%s", v, TB_SUITE_NAMES,
				   tb_suggest_text(&s, near, sizeof near));
	}
	return 0;
}

/* --- list ----------------------------------------------------------------- */

int tb__cmd_list(int argc, char **argv)
{
	bool all = false;
	tb_suite suite = TB_SUITE_DEFAULT;
	for (int i = 2; i < argc; i++) {
		int rc = 0;
		if (strcmp(argv[i], "--all") == 0)
			all = true;
		else if (strcmp(argv[i], "--suite") == 0)
			rc = tb__parse_suite(i + 1 < argc ? argv[++i] : NULL, &suite);
		else {
			char near[320];
			tb_suggest s = tb_suggest_start(argv[i]);
			tb_suggest_names(&s, "--all --suite", " ");
			return tb__usage_error("list: unknown argument '%s' (allowed: --all, --suite NAME)%s", argv[i],
					   tb_suggest_text(&s, near, sizeof near));
		}
		if (rc)
			return rc;
	}
	int n;
	const tb_technique *const *techs = tb_techniques(&n);
	for (int i = 0; i < n; i++) {
		const tb_technique *t = techs[i];
		if (t->hidden && !all)
			continue;
		printf("%s%s - %s\n", t->name, t->hidden ? " (hidden: not in the default suite)" : "", t->summary);
		if (t->family) /* docs/choosing.md: variants of one family and scene are compared */
			printf("  family: %s (each option is part of the scene, chooses the variant, or a control)\n",
			       t->family);
		printf("  options:\n");
		static const char *const roles[] = { "scene", "variant", "control" };
		for (int k = 0; k < t->option_count; k++) {
			const tb_option *o = &t->options[k];
			printf("    %-11s default %-22s %s\n", o->name, o->def, o->help ? o->help : "");
			printf("    %-11s values  %s%s%s%s\n", "", o->allowed ? o->allowed : "(any)", t->family ? "  [" : "",
			       t->family ? roles[o->role] : "", t->family ? "]" : "");
		}
		tb_case_list list;
		char err[TB_ERR_LEN];
		char *spec = (char *)t->name;
		if (!tb_cases_build_suite(&list, suite, &spec, 1, NULL, 0, err, sizeof err)) {
			printf("  cases:\n");
			printf("    (cannot list: %s)\n", err);
			continue;
		}
		printf("  cases (%s suite, %d):\n", tb_suite_name(suite), list.count);
		for (int c = 0; c < list.count; c++)
			printf("    %s\n", list.items[c].name);
		tb_cases_free(&list);
	}
	printf("\nbackends: %s (texbench run --backend LIST)\n", tb_backend_names());
	tb_caps_print_vk_devices();
	return 0;
}


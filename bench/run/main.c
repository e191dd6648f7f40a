/* main.c - the texbench command line: list, run, golden; caps, recommend,
 * compare and ab (bench/run/caps.c, reports/recommend.c, reports/compare.c,
 * reports/ab.c). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/io/inputs.h" /* tb_inputs_check */
#include "bench/run/harness.h"
#include "reports/compare.h"
#include "reports/writers.h"

static const char usage[] =
	"usage: texbench list [--all] [--suite default|full]\n"
	"       texbench run [options] [TECHNIQUE[:OPTION=VALUE...]]...\n"
	"       texbench golden [--update] [--dir DIR] [--case GLOB]... [--size WxH]\n"
	"       texbench caps [--backend LIST] [--device N] [--json] [--results RESULTS.json]\n"
	"       texbench caps --compare A.json B.json [--json]\n"
	"       texbench recommend RESULTS.json [--budget-ms X] [--resolution WxH] [--min-quality FLIP]\n"
	"                [--backend NAME] [--json]\n"
	"       texbench report RESULTS.json... [--html F] [--junit F] [--csv F] [--markdown F]\n"
	"       texbench compare BASE NEW [--threshold 3%] [--flip-threshold 0.01] [--json F] [--junit F]\n"
	"       texbench ab [--a 'ENV=VALUE... [run options]'] [--b '...'] [--a-bin PATH] [--b-bin PATH]\n"
	"                [--rounds N] [--prefix 'CMD'] [--out DIR] [compare options] [run options] CASES...\n"
	"       texbench merge RESULTS.json... --out DIR [--quiet]\n"
	"       texbench explain RESULTS.json CASE --pixel X,Y [--backend B] [--image NAME]\n"
	"       texbench --help | --version\n"
	"\n"
	"run options:\n"
	"  --suite NAME      default (the short set `make run` uses) or full (every\n"
	"                    combination of each technique's options it declares)\n"
	"  --backend LIST    comma-separated backends: gl, gl:egl, gl:compat, vk, vk:DEVICE, null\n"
	"                    (default gl,vk,gl:compat); vk:DEVICE is Vulkan on the device an index\n"
	"                    or part of its name picks, a backend of its own (vk:swiftshader;\n"
	"                    `texbench list` shows the devices); NAME=GLOB[|GLOB...] runs only\n"
	"                    the cases that match on that backend, e.g. gl:compat=*.fixed\n"
	"  --case GLOB       run the cases whose dotted name matches (repeatable),\n"
	"                    e.g. 'filters.min_linear_mipmap_linear.*'\n"
	"  --size WxH        render target size (default 256x256)\n"
	"  --frames N        exactly N samples per trial (default: until the 95% CI of\n"
	"                    the median is within 1.5% of it, or the time cap)\n"
	"  --warmup N|auto   untimed frames before timing (default auto: until steady)\n"
	"  --batch N|auto    frames per sample (default auto: a sample of at least 1 ms;\n"
	"                    1 with --frames)\n"
	"  --trials N        timed windows per case, 1..16 (default 3): a case whose\n"
	"                    windows disagree is marked \"stable\": false\n"
	"  --time-cap S      seconds of timed trials per case (default 0.5)\n"
	"  --pipelined N     also measure throughput: N frames submitted before one\n"
	"                    finish (2..64), beside the latency of frames waited for\n"
	"  --timeout S       seconds before a case is a TIMEOUT (default 60 + time cap)\n"
	"  --out DIR         results folder (default results)\n"
	"  --device N        plain vk's device: index or part of its name (default: a GPU,\n"
	"                    else the system's own driver: `texbench list`)\n"
	"  --shader-dir DIR  folder searched for shaders before the built-in ones\n"
	"  --define NAME     #define NAME in every shader (repeatable; planted defects)\n"
	"  --texture PATH    your own image for filters and texenv (BMP, TGA, PNG)\n"
	"  --mip-base PATH   base image of a manual mip chain (PATH1.ext, PATH2.ext... are the levels)\n"
	"  --cube-faces PAT  six cube faces for cem_static: {face} in PAT becomes posx, negx,\n"
	"                    posy, negy, posz, negz (e.g. sky_{face}.png)\n"
	"  --normal-map PATH your own tangent-space normal map for bump\n"
	"  --height-map PATH your own height map for bump (height in the red channel)\n"
	"  --base-map PATH   your own base (albedo) map for bump\n"
	"  --report DIR      write DIR/report.html, junit.xml, results.csv and summary.md\n"
	"                    at the end (implies --keep-rendered)\n"
	"  --keep-rendered   keep every case's rendered image, not only those that did not\n"
	"                    pass (the report compares them across APIs)\n"
	"  --debug           the API's own checks: Vulkan's validation layer, GL's KHR_debug; an\n"
	"                    error they report makes the case INTERNAL_ERROR, warnings are recorded\n"
	"  --no-quality      skip the quality figures against the ideal, except where a verdict\n"
	"                    needs them (anisotropy): for conformance-only runs\n"
	"  --explain X,Y[:IMAGE]  print what the verifier knew at pixel X,Y (row 0 at the bottom)\n"
	"                    of each case's frame, or of its image IMAGE (e.g. face_posx)\n"
	"  --expect FILE     a baseline of expected results, lines backend,case-glob,STATUS[,reason]:\n"
	"                    the exit status counts only unexpected failures\n"
	"  --flakes FILE     case globs ([backend,]case-glob a line) run again when they fail\n"
	"  --retries N       more attempts of a failing flaky case, 1..10 (default 2)\n"
	"  --write-expectations FILE  write the run's failures as a baseline for --expect\n"
	"  --shard K/N       run the K-th of N shards of the cases (round-robin over the sorted\n"
	"                    names); `texbench merge` joins the shards' results\n"
	"  --no-fork         run in-process (no crash isolation; for debuggers)\n"
	"  --quiet           no summary table\n"
	"\n"
	"A TECHNIQUE alone runs its cases in the suite; with options it runs that one case,\n"
	"e.g. filters:min=linear_mipmap_linear:wrap=repeat. `texbench list` shows them.\n"
	"Exit status: 0 nothing failed, 1 a case FAILed, crashed or timed out (with --expect: one the\n"
	"baseline does not expect), 2 usage error.\n";

static int usage_error(const char *fmt, const char *a, const char *b)
{
	fprintf(stderr, "texbench: ");
	fprintf(stderr, fmt, a, b);
	fprintf(stderr, "\n(see texbench --help)\n");
	return 2;
}

static bool parse_int(const char *s, int lo, int hi, int *out)
{
	char *end;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || end == s || *end || v < lo || v > hi)
		return false;
	*out = (int)v;
	return true;
}

static bool parse_seconds(const char *s, double *out)
{
	char *end;
	double v = strtod(s, &end);
	if (end == s || *end || !(v > 0 && v <= 86400))
		return false;
	*out = v;
	return true;
}

static bool parse_size(const char *s, int *w, int *h)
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
	return parse_int(buf, 8, 4096, w) && parse_int(x + 1, 8, 4096, h);
}

static int parse_suite(const char *v, tb_suite *out)
{
	if (!v)
		return usage_error("option '--suite' needs a value (allowed: %s)%s", TB_SUITE_NAMES, "");
	if (!tb_suite_parse(v, out))
		return usage_error("--suite: unknown suite '%s' (allowed: %s)", v, TB_SUITE_NAMES);
	return 0;
}

static int cmd_list(int argc, char **argv)
{
	bool all = false;
	tb_suite suite = TB_SUITE_DEFAULT;
	for (int i = 2; i < argc; i++) {
		int rc = 0;
		if (strcmp(argv[i], "--all") == 0)
			all = true;
		else if (strcmp(argv[i], "--suite") == 0)
			rc = parse_suite(i + 1 < argc ? argv[++i] : NULL, &suite);
		else
			return usage_error("list: unknown argument '%s' (allowed: --all, --suite NAME)%s", argv[i], "");
		if (rc)
			return rc;
	}
	int n;
	const tb_technique *const *techs = tb_techniques(&n);
	for (int i = 0; i < n; i++) {
		const tb_technique *t = techs[i];
		if (t->hidden && !all)
			continue;
		printf("%s%s - %s\n  options:\n", t->name, t->hidden ? " (hidden: not in the default suite)" : "",
		       t->summary);
		for (int k = 0; k < t->option_count; k++) {
			const tb_option *o = &t->options[k];
			printf("    %-11s default %-22s %s\n", o->name, o->def, o->help ? o->help : "");
			printf("    %-11s values  %s\n", "", o->allowed ? o->allowed : "(any)");
		}
		tb_case_list list;
		char err[TB_ERR_LEN];
		char *spec = (char *)t->name;
		if (!tb_cases_build_suite(&list, suite, &spec, 1, NULL, 0, err, sizeof err)) {
			printf("  cases:\n");
			printf("    (cannot list: %s)\n", err);
			continue;
		}
		printf("  cases (%s suite, %d):\n", suite == TB_SUITE_FULL ? "full" : "default", list.count);
		for (int c = 0; c < list.count; c++)
			printf("    %s\n", list.items[c].name);
		tb_cases_free(&list);
	}
	printf("\nbackends: %s (texbench run --backend LIST)\n", tb_backend_names());
	tb_caps_print_vk_devices();
	return 0;
}

/* Options shared by run and golden; returns 0 to continue, or an exit code.
 * globs and specs point into argv; they have room for every argument. */
typedef struct cli {
	tb_run_config cfg;
	tb_suite suite;
	char **globs;
	int nglobs;
	char **specs;
	int nspecs;
	bool update;
	const char *golden_dir;
	const char *report_dir; /* --report DIR */
	const char *expect_path, *flakes_path; /* --expect, --flakes: loaded into expect, flakes */
	tb_case_rules expect, flakes;
	char backend_list[256];
	char defines[1024];
} cli;

static int parse_backends(cli *c, const char *arg)
{
	if (strlen(arg) >= sizeof c->backend_list) /* refused rather than cut: a cut list runs other cases */
		return usage_error("--backend: the list '%.60s...' is longer than %s characters", arg, "255");
	snprintf(c->backend_list, sizeof c->backend_list, "%s", arg);
	c->cfg.backend_count = 0;
	for (char *save = NULL, *tok = strtok_r(c->backend_list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		/* NAME=GLOB[|GLOB...]: that backend runs only the cases that match */
		char *globs = strchr(tok, '=');
		if (globs)
			*globs++ = 0;
		if (!tb_backend_find(tok))
			return usage_error("--backend: unknown backend '%s' (allowed: %s)", tok, tb_backend_names());
		if (globs && !globs[0])
			return usage_error("--backend: '%s=' needs case globs after '=' (e.g. %s=*.fixed)", tok, tok);
		if (c->cfg.backend_count == TB_MAX_BACKENDS)
			return usage_error("--backend: more than 8 backends in '%s'%s", arg, "");
		c->cfg.backend_cases[c->cfg.backend_count] = globs;
		c->cfg.backends[c->cfg.backend_count++] = tok;
	}
	if (c->cfg.backend_count == 0)
		return usage_error("--backend: empty list '%s' (allowed: %s)", arg, tb_backend_names());
	return 0;
}

/* --expect and --flakes read and checked before any case runs: a bad line
 * is a usage error naming the file and line. */
static int load_ci_files(cli *c)
{
	char err[TB_ERR_LEN];
	if (c->cfg.ci.retries && !c->flakes_path)
		return usage_error("--retries: needs --flakes FILE (only the cases it names are run again)%s%s", "", "");
	if (c->expect_path) {
		if (!tb_case_rules_load(c->expect_path, TB_RULES_EXPECT, &c->expect, err, sizeof err))
			return usage_error("--expect: %s%s", err, "");
		c->cfg.ci.expect = &c->expect;
	}
	if (c->flakes_path) {
		if (!tb_case_rules_load(c->flakes_path, TB_RULES_FLAKES, &c->flakes, err, sizeof err))
			return usage_error("--flakes: %s%s", err, "");
		c->cfg.ci.flakes = &c->flakes;
	}
	return 0;
}

static int parse_cli(cli *c, int argc, char **argv, bool golden)
{
	c->cfg = tb_run_config_defaults();
	c->cfg.argc = argc;
	c->cfg.argv = argv;
	c->globs = calloc((size_t)argc, sizeof *c->globs);
	c->specs = calloc((size_t)argc, sizeof *c->specs);
	if (!c->globs || !c->specs) {
		fprintf(stderr, "texbench: out of memory for %d arguments\n", argc);
		return 1;
	}
	for (int i = 2; i < argc; i++) {
		const char *a = argv[i];
		const char *v = i + 1 < argc ? argv[i + 1] : NULL;
		static const char *const with_value[] = { "--case", "--size", "--backend", "--frames", "--warmup", "--batch", "--trials", "--pipelined",
							  "--time-cap", "--timeout", "--out", "--device", "--define",
							  "--shader-dir", "--dir", "--texture", "--mip-base", "--cube-faces",
							  "--normal-map", "--height-map", "--base-map", "--report",
							  "--expect", "--flakes", "--retries", "--write-expectations",
							  "--shard", "--explain" };
		bool takes = false;
		for (size_t k = 0; k < sizeof with_value / sizeof with_value[0]; k++)
			takes |= strcmp(a, with_value[k]) == 0;
		if (takes && !v)
			return usage_error("option '%s' needs a value%s", a, "");
		int rc = 0;
		if (strcmp(a, "--case") == 0) {
			c->globs[c->nglobs++] = argv[++i];
		} else if (!golden && strcmp(a, "--suite") == 0) {
			rc = parse_suite(v, &c->suite);
			i++;
		} else if (strcmp(a, "--size") == 0) {
			if (!parse_size(v, &c->cfg.width, &c->cfg.height))
				return usage_error("--size: bad value '%s' (expected WxH, each 8..4096, e.g. 256x256)%s",
						   v, "");
			i++;
		} else if (golden && strcmp(a, "--update") == 0) {
			c->update = true;
		} else if (golden && strcmp(a, "--dir") == 0) {
			c->golden_dir = argv[++i];
		} else if (golden) {
			return usage_error("golden: unknown argument '%s' (allowed: --update, --dir DIR, --case GLOB, "
					   "--size WxH)%s", a, "");
		} else if (strcmp(a, "--backend") == 0) {
			rc = parse_backends(c, argv[++i]);
		} else if (strcmp(a, "--frames") == 0) {
			if (!parse_int(v, 1, 1000000, &c->cfg.frames))
				return usage_error("--frames: bad value '%s' (expected an integer 1..1000000)%s", v, "");
			i++;
		} else if (strcmp(a, "--warmup") == 0) {
			if (strcmp(v, "auto") == 0)
				c->cfg.warmup = -1;
			else if (!parse_int(v, 0, 100000, &c->cfg.warmup))
				return usage_error("--warmup: bad value '%s' (expected auto or an integer 0..100000)%s", v, "");
			i++;
		} else if (strcmp(a, "--batch") == 0) {
			if (strcmp(v, "auto") == 0)
				c->cfg.batch = 0;
			else if (!parse_int(v, 1, 10000, &c->cfg.batch))
				return usage_error("--batch: bad value '%s' (expected auto or an integer 1..10000)%s", v, "");
			i++;
		} else if (strcmp(a, "--trials") == 0) {
			if (!parse_int(v, 1, TB_MAX_TRIALS, &c->cfg.trials))
				return usage_error("--trials: bad value '%s' (expected an integer 1..16)%s", v, "");
			i++;
		} else if (strcmp(a, "--pipelined") == 0) {
			if (!parse_int(v, 2, 64, &c->cfg.pipelined))
				return usage_error("--pipelined: bad value '%s' (expected frames in flight, 2..64)%s", v, "");
			i++;
		} else if (strcmp(a, "--time-cap") == 0) {
			if (!parse_seconds(v, &c->cfg.time_cap))
				return usage_error("--time-cap: bad value '%s' (expected seconds > 0)%s", v, "");
			i++;
		} else if (strcmp(a, "--timeout") == 0) {
			if (!parse_seconds(v, &c->cfg.timeout))
				return usage_error("--timeout: bad value '%s' (expected seconds > 0)%s", v, "");
			i++;
		} else if (strcmp(a, "--out") == 0) {
			c->cfg.out_dir = argv[++i];
		} else if (strcmp(a, "--device") == 0) {
			c->cfg.device = argv[++i];
		} else if (strcmp(a, "--define") == 0) {
			size_t used = strlen(c->defines);
			if (strspn(v, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") != strlen(v) || !v[0])
				return usage_error("--define: bad name '%s' (expected letters, digits and _)%s", v, "");
			if (used + strlen(v) + 16 > sizeof c->defines)
				return usage_error("--define: too many defines (at '%s')%s", v, "");
			snprintf(c->defines + used, sizeof c->defines - used, "#define %s 1\n", v);
			c->cfg.defines = c->defines;
			i++;
		} else if (strcmp(a, "--texture") == 0) {
			c->cfg.texture_path = argv[++i];
		} else if (strcmp(a, "--mip-base") == 0) {
			c->cfg.mip_base_path = argv[++i];
		} else if (strcmp(a, "--cube-faces") == 0) {
			c->cfg.cube_faces_pattern = argv[++i];
		} else if (strcmp(a, "--normal-map") == 0) {
			c->cfg.normal_map_path = argv[++i];
		} else if (strcmp(a, "--height-map") == 0) {
			c->cfg.height_map_path = argv[++i];
		} else if (strcmp(a, "--base-map") == 0) {
			c->cfg.base_map_path = argv[++i];
		} else if (strcmp(a, "--shader-dir") == 0) {
			c->cfg.shader_dir = argv[++i];
		} else if (strcmp(a, "--report") == 0) {
			c->report_dir = argv[++i];
			c->cfg.keep_rendered = true;
		} else if (strcmp(a, "--expect") == 0) {
			c->expect_path = argv[++i];
		} else if (strcmp(a, "--flakes") == 0) {
			c->flakes_path = argv[++i];
		} else if (strcmp(a, "--retries") == 0) {
			if (!parse_int(v, 1, TB_MAX_RETRIES, &c->cfg.ci.retries))
				return usage_error("--retries: bad value '%s' (expected an integer 1..10)%s", v, "");
			i++;
		} else if (strcmp(a, "--write-expectations") == 0) {
			c->cfg.ci.write_expectations = argv[++i];
		} else if (strcmp(a, "--shard") == 0) {
			if (!tb_shard_parse(v, &c->cfg.ci.shard.index, &c->cfg.ci.shard.count))
				return usage_error("--shard: bad value '%s' (expected K/N with 1 <= K <= N, e.g. 2/4)%s", v, "");
			i++;
		} else if (strcmp(a, "--explain") == 0) {
			char *end = NULL;
			long px = strtol(v, &end, 10), py = -1;
			if (end != v && *end == ',') {
				const char *ys = end + 1;
				py = strtol(ys, &end, 10);
				if (end == ys)
					py = -1;
			}
			if (px < 0 || py < 0 || px > 65535 || py > 65535 || (*end && *end != ':') || (*end == ':' && !end[1]))
				return usage_error("--explain: bad value '%s' (expected X,Y or X,Y:IMAGE, e.g. 120,37 or "
						   "10,4:face_posy)%s", v, "");
			c->cfg.explain = true;
			c->cfg.explain_x = (int)px;
			c->cfg.explain_y = (int)py;
			c->cfg.explain_image = *end == ':' ? end + 1 : NULL;
			i++;
		} else if (strcmp(a, "--keep-rendered") == 0) {
			c->cfg.keep_rendered = true;
		} else if (strcmp(a, "--debug") == 0) {
			c->cfg.debug = true;
		} else if (strcmp(a, "--no-quality") == 0) {
			c->cfg.no_quality = true;
		} else if (strcmp(a, "--no-fork") == 0) {
			c->cfg.no_fork = true;
		} else if (strcmp(a, "--quiet") == 0) {
			c->cfg.quiet = true;
		} else if (a[0] == '-') {
			return usage_error("run: unknown option '%s'%s", a, "");
		} else {
			c->specs[c->nspecs++] = argv[i];
		}
		if (rc)
			return rc;
	}
	if (c->cfg.timeout == 0)
		c->cfg.timeout = 60 + c->cfg.time_cap;
	return golden ? 0 : load_ci_files(c);
}

int main(int argc, char **argv)
{
	tb_ref_memory_tune();
	if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
		fputs(usage, argc < 2 ? stderr : stdout);
		return argc < 2 ? 2 : 0;
	}
	if (strcmp(argv[1], "--version") == 0) {
		printf("texbench %s (commit %s)\n", TB_VERSION, TB_GIT_COMMIT);
		return 0;
	}
	/* The commands that open devices add SwiftShader's ICD, if any, to the
	 * Vulkan loader's list first: before any Vulkan call, thread or child
	 * (render.h, tb_vk_icds_add). */
	static const char *const opens[] = { "list", "run", "golden", "caps" };
	for (size_t k = 0; k < sizeof opens / sizeof opens[0]; k++)
		if (strcmp(argv[1], opens[k]) == 0)
			tb_vk_icds_add();
	if (strcmp(argv[1], "list") == 0)
		return cmd_list(argc, argv);
	if (strcmp(argv[1], "report") == 0)
		return tb_report_command(argc, argv);
	if (strcmp(argv[1], "caps") == 0)
		return tb_caps_main(argc, argv);
	if (strcmp(argv[1], "recommend") == 0)
		return tb_recommend_main(argc, argv);
	if (strcmp(argv[1], "compare") == 0)
		return tb_compare_main(argc, argv);
	if (strcmp(argv[1], "ab") == 0)
		return tb_ab_main(argc, argv);
	if (strcmp(argv[1], "merge") == 0)
		return tb_merge_main(argc, argv);
	if (strcmp(argv[1], "explain") == 0)
		return tb_explain_main(argc, argv);
	bool golden = strcmp(argv[1], "golden") == 0;
	if (!golden && strcmp(argv[1], "run") != 0)
		return usage_error("unknown command '%s' (allowed: list, run, golden, caps, recommend, report, merge, "
				   "explain, compare, ab, "
				   "--help, --version)%s", argv[1], "");
	static cli c;
	int rc = parse_cli(&c, argc, argv, golden);
	if (rc)
		return rc;
	tb_case_list list;
	char err[TB_ERR_LEN];
	c.cfg.ci.shard.suite = c.suite == TB_SUITE_FULL ? "full" : "default";
	if (!tb_cases_build_suite(&list, c.suite, c.specs, c.nspecs, c.globs, c.nglobs, err, sizeof err))
		rc = usage_error("%s%s", err, "");
	else if (golden)
		rc = tb_golden(&list, c.golden_dir ? c.golden_dir : TB_GOLDEN_DIR, c.update, c.cfg.width, c.cfg.height);
	else {
		tb_cases_shard(&list, &c.cfg.ci.shard); /* all of it without --shard; the count and hash recorded */
		static char why[8 * TB_ERR_LEN]; /* the user's files checked first: a line per problem */
		rc = tb_inputs_check(&c.cfg, &list, why, sizeof why) ? tb_run(&c.cfg, &list) : usage_error("%s%s", why, "");
	}
	if (!golden && c.report_dir && rc != 2) { /* the report of what ran, failures included */
		char results[TB_PATH_LEN];
		snprintf(results, sizeof results, "%s/results.json", c.cfg.out_dir);
		int report_rc = tb_report_after_run(c.report_dir, results);
		rc = rc ? rc : report_rc;
	}
	tb_cases_free(&list);
	tb_case_rules_free(&c.expect);
	tb_case_rules_free(&c.flakes);
	free(c.globs);
	free(c.specs);
	return rc;
}

/* test_options.c - options are parsed once into typed values, and a
 * technique that asks for what its options do not have is caught.
 *
 * - Every technique's option table keeps the rules (tb_option): its
 *   defaults parse; every allowed value parses to its own index and map
 *   entry and reads back through the accessors; numbers are kept in range;
 *   a value outside the table is refused with a message naming it; tables
 *   that break the rules are refused.
 * - Every case of both suites, and every allowed value of every option,
 *   goes through the technique's prepare: an accessor asked for a misspelt
 *   option would abort this test.
 * - A misspelt option name, a list read as a number and a number read as a
 *   list each abort with a message naming them (run in a child process);
 *   the lookups for code that handles every technique give "" instead.
 * - Case names are those before options were typed: the default suite
 *   name by name, the full suite by count and hash (from `texbench list
 *   --all` and `texbench list --all --suite full` at ef8f751).
 */
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench/run/results.h"
#include "bench/run/run.h"
#include "reports/report.h"
#include "check.h"
#include "techniques/registry.h"

static const char *const default_names[] = {
	"filters.min_nearest.mag_nearest.repeat.pot",
	"filters.min_linear.mag_linear.repeat.pot",
	"filters.min_nearest_mipmap_nearest.mag_nearest.repeat.pot",
	"filters.min_linear_mipmap_nearest.mag_linear.repeat.npot",
	"filters.min_nearest_mipmap_linear.mag_linear.repeat.pot",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.npot",
	"filters.min_linear_mipmap_linear.mag_linear.clamp_to_edge.pot",
	"filters.min_linear_mipmap_linear.mag_linear.clamp_to_border.npot",
	"filters.min_linear_mipmap_linear.mag_linear.mirrored_repeat.pot",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot.aniso16",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.npot.aniso16",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot.bias_1p5",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot.bias_m1p5.in_shader",
	"filters.closeup.min_linear.mag_nearest.repeat.pot",
	"filters.closeup.min_linear.mag_linear.repeat.npot",
	"filters.closeup.min_linear.mag_linear.clamp_to_edge.pot",
	"filters.closeup.min_linear.mag_linear.clamp_to_border.pot",
	"filters.closeup.min_linear.mag_nearest.mirrored_repeat.npot",
	"filters.closeup.min_linear.mag_linear.mirrored_repeat.pot",
	"filters.min_linear.mag_linear.repeat.pot.levels_box",
	"filters.min_linear_mipmap_nearest.mag_linear.repeat.pot.levels_box",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot.levels_box",
	"filters.min_linear_mipmap_linear.mag_linear.repeat.pot.aniso16.levels_box",
	"texenv.replace.rgb.shader",
	"texenv.replace.rgba.shader",
	"texenv.modulate.rgb.shader",
	"texenv.modulate.rgba.shader",
	"texenv.decal.rgb.shader",
	"texenv.decal.rgba.shader",
	"texenv.blend.rgb.shader",
	"texenv.blend.rgba.shader",
	"texenv.replace.rgb.fixed",
	"texenv.replace.rgba.fixed",
	"texenv.modulate.rgb.fixed",
	"texenv.modulate.rgba.fixed",
	"texenv.decal.rgb.fixed",
	"texenv.decal.rgba.fixed",
	"texenv.blend.rgb.fixed",
	"texenv.blend.rgba.fixed",
	"mipmap_auto.256.stripes.cost_on",
	"mipmap_auto.200x120.stripes",
	"mipmap_auto.256.photo",
	"mipmap_auto.61x37.photo",
	"mipmap_manual",
	"mipmap_manual.levels4",
	"sem.sphere.per_pixel.size256.linear",
	"sem.sphere.per_vertex.size256.linear",
	"sem.sphere.view_side.per_pixel.size256.linear",
	"sem.torus.per_pixel.size256.trilinear",
	"sem.sphere.view_above.per_vertex.size256.trilinear.bias_1",
	"sem.sphere.per_vertex.size256.linear.mix1.fixed",
	"cem_static.sphere.size128.linear",
	"cem_static.sphere.size128.trilinear",
	"cem_static.sphere.size16.nearest",
	"cem_static.sphere.view_side.size128.trilinear.bias_1p5",
	"cem_static.torus.view_above.size128.linear",
	"cem_static.sphere.size16.linear.seamless_off",
	"cem_static.sphere.size128.linear.mix1.fixed",
	"cem_dynamic.sphere.face256.linear.cost_on",
	"cem_dynamic.torus.view_above.face128.trilinear",
	"cem_dynamic.sphere.view_side.face128.one_face_per_frame.linear",
	"cem_dynamic.sphere.face64.every_n.n3.linear",
	"selftest.pass",
	"selftest.fail",
	"lit_torus.none",
	"bump.torus.none_per_vertex",
	"bump.torus.none_per_pixel",
	"bump.torus.normal_map",
	"bump.plane.normal_map.space_world",
	"bump.torus.height_map.tapssobel",
	"bump.plane.parallax.cam_grazing",
	"bump.plane.parallax_occlusion.cam_grazing",
};
#define FULL_COUNT 588
#define FULL_HASH 0xf0a33e9f3cd58e49u /* FNV-1a 64 of the names in order, each followed by '\n' */

static uint64_t fnv1a(uint64_t h, const char *s)
{
	for (; *s; s++)
		h = (h ^ (uint8_t)*s) * 0x100000001b3u;
	return (h ^ '\n') * 0x100000001b3u;
}

/* prepare and release on the CPU, as `texbench golden` does; TB_BAD_INPUT
 * is an outcome the technique explains (a level count the image lacks). */
static bool prepares(const tb_technique *t, const tb_params *p, const char *what)
{
	cJSON *metrics = cJSON_CreateObject();
	tb_case_env env = { .width = 64, .height = 64, .metrics = metrics };
	void *state = NULL;
	tb_result res = t->prepare(&state, p, &env);
	if (res == TB_OK)
		t->release(state);
	cJSON_Delete(metrics);
	return CHECK(res == TB_OK || (res == TB_BAD_INPUT && env.reason[0]), "%s: prepare gives %d (%s)", what,
		     (int)res, env.reason);
}

/* "name=value" parsed, checked and, where the technique's check takes it,
 * prepared. */
static bool parse_one(const tb_technique *t, const char *name, const char *value, tb_params *p)
{
	char spec[256], err[TB_ERR_LEN], what[300];
	snprintf(spec, sizeof spec, "%s=%s", name, value);
	snprintf(what, sizeof what, "%s:%s", t->name, spec);
	if (!CHECK(tb_params_parse(t, spec, p, err, sizeof err), "%s: %s", what, err))
		return false;
	if (!t->check || t->check(p, err, sizeof err))
		prepares(t, p, what);
	return true;
}

static void check_option(const tb_technique *t, int i)
{
	const tb_option *o = &t->options[i];
	char err[TB_ERR_LEN];
	tb_params p;
	if (!o->allowed) {
		float nums[3] = { o->min, o->max, (o->min + o->max) / 2 };
		for (int k = 0; k < 3; k++) {
			char v[32];
			snprintf(v, sizeof v, "%g", (double)nums[k]);
			if (parse_one(t, o->name, v, &p))
				CHECK(p.index[i] == -1 && tb_param_num(&p, o->name) == strtod(v, NULL),
				      "%s: %s=%s reads %g (index %d)", t->name, o->name, v, tb_param_num(&p, o->name),
				      p.index[i]);
		}
		char spec[96];
		snprintf(spec, sizeof spec, "%s=%g", o->name, (double)o->max + 1);
		CHECK(!tb_params_parse(t, spec, &p, err, sizeof err) && strstr(err, "expected a number in"),
		      "%s: %s is accepted or refused without the range (%s)", t->name, spec, err);
		return;
	}
	int k = 0;
	for (const char *a = o->allowed; a; k++) {
		const char *bar = strchr(a, '|');
		char v[TB_VALUE_LEN];
		snprintf(v, sizeof v, "%.*s", (int)(bar ? (size_t)(bar - a) : strlen(a)), a);
		a = bar ? bar + 1 : NULL;
		if (!parse_one(t, o->name, v, &p))
			continue;
		int expected = o->map ? o->map[k] : k;
		CHECK(p.index[i] == k && tb_param_enum(&p, o->name) == expected && tb_param_is(&p, o->name, v) &&
			      strcmp(tb_param_text(&p, o->name), v) == 0,
		      "%s: %s=%s: index %d (expected %d), enum %d (expected %d), text '%s'", t->name, o->name, v,
		      p.index[i], k, tb_param_enum(&p, o->name), expected, tb_param_text(&p, o->name));
		char *end;
		double num = strtod(v, &end);
		if (end != v && !*end)
			CHECK(tb_param_num(&p, o->name) == num, "%s: %s=%s reads %g", t->name, o->name, v,
			      tb_param_num(&p, o->name));
	}
	char spec[96];
	snprintf(spec, sizeof spec, "%s=not_a_value", o->name);
	CHECK(!tb_params_parse(t, spec, &p, err, sizeof err) && strstr(err, "has no value 'not_a_value' (allowed: ") &&
		      strstr(err, o->allowed),
	      "%s: %s is accepted or refused without the allowed values (%s)", t->name, spec, err);
}

static void check_tables(void)
{
	int n;
	const tb_technique *const *all = tb_techniques(&n);
	for (int ti = 0; ti < n; ti++) {
		const tb_technique *t = all[ti];
		char err[TB_ERR_LEN];
		tb_params p;
		check_section = t->name;
		if (!CHECK(tb_params_parse(t, "", &p, err, sizeof err), "%s: the defaults: %s", t->name, err))
			continue;
		for (int i = 0; i < t->option_count; i++) {
			CHECK(strcmp(p.value[i], t->options[i].def) == 0, "%s: %s defaults to '%s', declared '%s'",
			      t->name, t->options[i].name, p.value[i], t->options[i].def);
			check_option(t, i);
		}
	}
	check_section = NULL;
}

/* Every case of both suites prepares; the names are the ones before. */
static void check_suites(void)
{
	int n, ndefault = 0, nfull = 0;
	uint64_t hash = 0xcbf29ce484222325u;
	const tb_technique *const *all = tb_techniques(&n);
	for (int ti = 0; ti < n; ti++)
		for (int suite = TB_SUITE_DEFAULT; suite <= TB_SUITE_FULL; suite++) {
			tb_case_list list;
			char err[TB_ERR_LEN], *spec = (char *)all[ti]->name;
			if (!CHECK(tb_cases_build_suite(&list, (tb_suite)suite, &spec, 1, NULL, 0, err, sizeof err),
				   "%s: %s", spec, err))
				continue;
			for (int i = 0; i < list.count; i++) {
				const char *name = list.items[i].name;
				prepares(list.items[i].tech, &list.items[i].params, name);
				if (suite == TB_SUITE_FULL) {
					hash = fnv1a(hash, name);
					nfull++;
					continue;
				}
				int k = ndefault++;
				int known = (int)(sizeof default_names / sizeof default_names[0]);
				CHECK(k < known && strcmp(name, default_names[k]) == 0,
				      "default suite case %d is '%s', was '%s'", k, name,
				      k < known ? default_names[k] : "none");
			}
			tb_cases_free(&list);
		}
	CHECK_INT("default suite cases", (long)(sizeof default_names / sizeof default_names[0]), ndefault);
	CHECK(nfull == FULL_COUNT && hash == FULL_HASH,
	      "full suite: %d cases, hash 0x%016llx; expected %d, 0x%016llx (`texbench list --all --suite full` "
	      "shows the names)", nfull, (unsigned long long)hash, FULL_COUNT, (unsigned long long)FULL_HASH);
}

/* --- misuse ------------------------------------------------------------------- */

static const tb_params *misused;

static void enum_misspelt(void)
{
	tb_param_enum(misused, "wrapp");
}

static void num_misspelt(void)
{
	tb_param_num(misused, "biass");
}

static void text_misspelt(void)
{
	tb_param_text(misused, "vew");
}

static void number_as_enum(void)
{
	tb_param_enum(misused, "bias");
}

static void enum_as_number(void)
{
	tb_param_num(misused, "wrap");
}

static void value_not_in_table(void)
{
	tb_param_is(misused, "wrap", "tile");
}

static void is_misspelt(void)
{
	tb_param_is(misused, "mode", "decal");
}

static void proper_use(void)
{
	if (tb_param_enum(misused, "wrap") != TB_WRAP_REPEAT || tb_param_num(misused, "bias") != 0)
		exit(1);
}

/* Runs use() in a child; true when it aborted with `message` on stderr
 * (NULL: when it exited 0 instead). */
static bool outcome(void (*use)(void), const char *message, char *out, size_t outlen)
{
	int fds[2];
	if (pipe(fds) != 0)
		return false;
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		close(fds[0]);
		dup2(fds[1], 2);
		use();
		_exit(0);
	}
	close(fds[1]);
	size_t have = 0;
	ssize_t k;
	while (have + 1 < outlen && (k = read(fds[0], out + have, outlen - 1 - have)) > 0)
		have += (size_t)k;
	out[have] = 0;
	close(fds[0]);
	int status = 0;
	waitpid(pid, &status, 0);
	if (!message)
		return WIFEXITED(status) && WEXITSTATUS(status) == 0;
	return WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT && strstr(out, message);
}

static void check_misuse(void)
{
	static const struct {
		const char *what;
		void (*use)(void);
		const char *message;
	} uses[] = {
		{ "a misspelt name (tb_param_enum)", enum_misspelt,
		  "programming error in technique 'filters': tb_param_enum: no option 'wrapp' (options: view, min, "
		  "mag, wrap" },
		{ "a misspelt name (tb_param_num)", num_misspelt, "tb_param_num: no option 'biass'" },
		{ "a misspelt name (tb_param_text)", text_misspelt, "tb_param_text: no option 'vew'" },
		{ "a number read as a list", number_as_enum,
		  "option 'bias' is a number in [-4, 4], not one of a list" },
		{ "a list read as a number", enum_as_number, "option 'wrap' is 'repeat', not a number" },
		{ "a value the table lacks", value_not_in_table,
		  "tb_param_is: option 'wrap' has no value 'tile' (allowed: " },
		{ "a name the technique lacks (tb_param_is)", is_misspelt, "tb_param_is: no option 'mode'" },
		{ "proper use (the control)", proper_use, NULL },
	};
	char err[TB_ERR_LEN];
	tb_params p;
	if (!CHECK(tb_params_parse(tb_technique_find("filters"), "", &p, err, sizeof err), "filters: %s", err))
		return;
	misused = &p;
	for (size_t i = 0; i < sizeof uses / sizeof uses[0]; i++) {
		char out[2048];
		CHECK(outcome(uses[i].use, uses[i].message, out, sizeof out), "%s: expected %s%s%s, stderr: %s",
		      uses[i].what, uses[i].message ? "an abort with '" : "a normal exit",
		      uses[i].message ? uses[i].message : "", uses[i].message ? "'" : "", out);
	}
	/* The lookups for code that handles every technique. */
	CHECK(!tb_param_has(&p, "mode") && tb_param_has(&p, "wrap"), "filters has 'wrap' and no option 'mode'");
}

/* Option tables that break the rules (at file scope: TB_MAP needs static storage). */
static const tb_option bad_default[] = { { .name = "wrap", .def = "repet", .allowed = "repeat|clamp" } };
static const tb_option bad_map[] = { { .name = "wrap", .def = "repeat", .allowed = "repeat|clamp",
				       .map = TB_MAP(TB_WRAP_REPEAT) } };
static const tb_option repeated[] = { { .name = "wrap", .def = "repeat", .allowed = "repeat|clamp|repeat" } };
static const tb_option empty[] = { { .name = "wrap", .def = "repeat", .allowed = "repeat||clamp" } };
static const tb_option out_of_range[] = { { .name = "bias", .def = "9", .min = -4, .max = 4 } };
static const tb_option no_range[] = { { .name = "bias", .def = "0", .min = 4, .max = -4 } };
static const tb_option twice[] = { { .name = "bias", .def = "0", .min = -4, .max = 4 },
				   { .name = "bias", .def = "0", .min = -4, .max = 4 } };

/* ... are refused, naming the option. */
static void check_bad_tables(void)
{
	static const struct {
		const tb_option *options;
		int count;
		const char *message;
	} bad[] = {
		{ bad_default, 1,
		  "bad: option 'wrap' has no value 'repet' (allowed: repeat|clamp) (the option's default)" },
		{ bad_map, 1, "bad: option 'wrap' allows 2 values (repeat|clamp) but maps 1" },
		{ repeated, 1,
		  "bad: option 'wrap' allows 'repeat|clamp|repeat': value 3 is empty, too long or repeated" },
		{ empty, 1, "bad: option 'wrap' allows 'repeat||clamp': value 2 is empty" },
		{ out_of_range, 1,
		  "bad: option 'bias' has value '9', expected a number in [-4, 4] (the option's default)" },
		{ no_range, 1, "bad: option 'bias' takes numbers in [4, -4], an empty range" },
		{ twice, 2, "bad: two options are called 'bias'" },
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		tb_technique t = { .name = "bad", .options = bad[i].options, .option_count = bad[i].count };
		char err[TB_ERR_LEN] = "";
		tb_params p;
		bool parsed = tb_params_parse(&t, "", &p, err, sizeof err);
		CHECK(!parsed && strstr(err, bad[i].message), "bad table %zu: %s '%s', expected '%s'", i,
		      parsed ? "accepted" : "refused with", err, bad[i].message);
	}
}

/* The decision suite (--suite choose): every case is comparable on quality
 * (its technique's family and its scene options, as recommend groups them
 * from the results), and every family scene holds at least 4 variants. */
static void check_choose_suite(void)
{
	tb_case_list list;
	char err[TB_ERR_LEN];
	if (!CHECK(tb_cases_build_suite(&list, TB_SUITE_CHOOSE, NULL, 0, NULL, 0, err, sizeof err), "choose: %s", err))
		return;
	enum { MAX_SCENES = 32 };
	char scenes[MAX_SCENES][600];
	int count[MAX_SCENES] = { 0 }, nscenes = 0;
	for (int i = 0; i < list.count; i++) {
		tb_case_result r = { .c = &list.items[i], .backend = "gl", .status = TB_STATUS_PASS };
		cJSON *j = tb_json_case(&r);
		char scene[600];
		if (CHECK(j && tb_case_family_scene(j, scene, sizeof scene), "choose: %s has a family and a scene whose "
		      "quality figures compare", list.items[i].name)) {
			int k = 0;
			while (k < nscenes && strcmp(scenes[k], scene) != 0)
				k++;
			if (k == nscenes && nscenes < MAX_SCENES)
				snprintf(scenes[nscenes++], sizeof scenes[0], "%s", scene);
			if (k < MAX_SCENES)
				count[k]++;
		}
		cJSON_Delete(j);
	}
	CHECK(nscenes >= 6, "choose: %d family scenes (filtering, mipmaps, the still and the moving reflections, "
	      "shallow and deep relief)", nscenes);
	for (int k = 0; k < nscenes; k++)
		CHECK(count[k] >= 4, "choose: %d variants in '%s' (at least 4)", count[k], scenes[k]);
	tb_cases_free(&list);
}

int main(void)
{
	tb_registry_use();
	check_tables();
	check_suites();
	check_choose_suite();
	check_misuse();
	check_bad_tables();
	return check_summary();
}

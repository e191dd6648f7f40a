/* recommend.c - `texbench recommend`: for each effect family, the variant
 * to use on a device: the cheapest of those not visibly worse than the best
 * quality that fits the budgets (TB_PICK_RULE).
 *
 *   texbench recommend RESULTS.json [--budget-ms X] [--budget-mb X] [--resolution WxH]
 *                      [--min-quality FLIP] [--same-flip F] [--backend NAME] [--json]
 *
 * Per backend (device) of the results, per family (filtering, mipmaps,
 * texture environment, reflections, relief; techniques listed in
 * `families` below) and per scene (the options that choose no variant:
 * quality figures compare only against one ideal), the candidates are the
 * conformant cases (PASS or QUALITY_WARNING) with a frame time and a
 * quality figure. Their cost is
 * the median frame time scaled from the measured render size to
 * --resolution by pixel count (said in the output: fixed costs such as a
 * dynamic cube map's face passes do not grow with the resolution, so the
 * scaled figure is an upper bound for them), with its 95% interval; their
 * memory is the case's memory_bytes. The pick follows TB_PICK_RULE: of the
 * candidates within --budget-ms (default 16.7, one 60 Hz frame),
 * --budget-mb (default: none) and --min-quality (default: any), the
 * cheapest of those within --same-flip of the best FLIP; overlapping cost
 * intervals are a tie (less memory, then the lower FLIP). Also the
 * runner-up with why it lost, the best quality within the budgets when it
 * is not the pick, and the next budget step (the cheapest variant that does
 * not fit and is visibly better).
 * A planted defect or a failing case is never a candidate (not conformant):
 * it is listed in left_out with its status and reason.
 * Exit status: 0, or 2 for a usage error or results that cannot be read.
 */
#include "bench/run/harness.h"
#include "pick.h"
#include "report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Option i's value in a case's params (its text), for tb_case_scene. */
typedef struct params_of {
	const tb_technique *t;
	const cJSON *params;
} params_of;

static const char *param_value(void *ctx, int i)
{
	const params_of *po = ctx;
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(po->params, po->t->options[i].name);
	return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* The case's family (its technique's, bench/run/technique.h) and scene
 * (its scene options, tb_case_scene); false for a technique of no family
 * or unknown to this binary, and for a case that cannot be compared on
 * quality (marked is set: filters with marked levels, whose figures
 * measure the markers, not the filter). */
static bool family_scene(const cJSON *c, const char **family, char *scene, size_t len, bool *marked)
{
	const cJSON *t = cJSON_GetObjectItemCaseSensitive(c, "technique");
	const tb_technique *tech = cJSON_IsString(t) ? tb_technique_find(t->valuestring) : NULL;
	const cJSON *params = cJSON_GetObjectItemCaseSensitive(c, "params");
	const cJSON *levels = cJSON_GetObjectItemCaseSensitive(params, "levels");
	*marked = tech && tech->family && strcmp(tech->name, "filters") == 0 && cJSON_IsString(levels) &&
		  strcmp(levels->valuestring, "marked") == 0;
	if (!tech || !tech->family || *marked)
		return false;
	*family = tech->family;
	tb_case_scene(tech, param_value, &(params_of){ tech, params }, scene, len);
	return true;
}

static const char *text_of(const cJSON *o, const char *key)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
	return cJSON_IsString(v) ? v->valuestring : "";
}

static double number_at(const cJSON *o, const char *a, const char *b)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, a), b);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* A case's load-time cost, apart from its frames (mipmap_auto's chain):
 * the median of the timed operation its metric "load_op" names plus its
 * metrics "load_*_ms" (the CPU's filtering, the uploads); NAN when it
 * records none of them. */
static double load_ms(const cJSON *c)
{
	const cJSON *m = cJSON_GetObjectItemCaseSensitive(c, "metrics"), *e;
	const cJSON *op = cJSON_GetObjectItemCaseSensitive(m, "load_op");
	const cJSON *ops = cJSON_GetObjectItemCaseSensitive(c, "ops");
	double ms = cJSON_IsString(op) ? number_at(cJSON_GetObjectItemCaseSensitive(ops, op->valuestring), "ms", "median")
				      : NAN;
	cJSON_ArrayForEach(e, m)
	{
		size_t n = strlen(e->string);
		if (cJSON_IsNumber(e) && n > 8 && strncmp(e->string, "load_", 5) == 0 && strcmp(e->string + n - 3, "_ms") == 0)
			ms = (isfinite(ms) ? ms : 0) + e->valuedouble;
	}
	return ms;
}

bool tb_case_family_scene(const cJSON *c, char *out, size_t outlen)
{
	const char *family;
	char scene[512];
	bool marked;
	if (!family_scene(c, &family, scene, sizeof scene, &marked))
		return false;
	snprintf(out, outlen, "%s: %s", family, scene);
	return true;
}

static int rec_usage(const char *what, const char *value)
{
	fprintf(stderr, "texbench recommend: %s%s%s\n(usage: texbench recommend RESULTS.json [--budget-ms X] "
		"[--budget-mb X] [--resolution WxH] [--min-quality FLIP] [--same-flip F] [--backend NAME] [--json])\n(see texbench recommend --help)\n",
		what, value ? value : "", value ? "'" : "");
	return 2;
}

static bool parse_positive(const char *s, double lo, double hi, double *out)
{
	char *end;
	double v = s ? strtod(s, &end) : NAN;
	if (!s || end == s || *end || !(v >= lo && v <= hi))
		return false;
	*out = v;
	return true;
}

static void print_candidate(const char *label, const cJSON *c)
{
	printf("    %-9s %s: %.3f ms (measured %.3f), FLIP %.4f", label, text_of(c, "case"),
	       cJSON_GetObjectItemCaseSensitive(c, "cost_ms")->valuedouble,
	       cJSON_GetObjectItemCaseSensitive(c, "measured_ms")->valuedouble,
	       cJSON_GetObjectItemCaseSensitive(c, "flip")->valuedouble);
	const cJSON *mem = cJSON_GetObjectItemCaseSensitive(c, "memory_bytes");
	if (cJSON_IsNumber(mem))
		printf(", %.2f MiB", mem->valuedouble / (1024.0 * 1024.0));
	const cJSON *load = cJSON_GetObjectItemCaseSensitive(c, "load_ms");
	if (cJSON_IsNumber(load))
		printf(", %.3f ms once at load", load->valuedouble);
	if (strcmp(text_of(c, "status"), "PASS") != 0)
		printf(" [%s]", text_of(c, "status"));
	if (text_of(c, "lost")[0])
		printf(" - lost: %s", text_of(c, "lost"));
	printf("\n");
}

static void print_text(const cJSON *doc)
{
	const cJSON *mb = cJSON_GetObjectItemCaseSensitive(doc, "budget_mb");
	printf("budget %.3f ms a frame at %s", cJSON_GetObjectItemCaseSensitive(doc, "budget_ms")->valuedouble,
	       text_of(doc, "resolution"));
	if (cJSON_IsNumber(mb))
		printf(", %.1f MiB of textures", mb->valuedouble);
	printf("; %s\nrule: %s (--same-flip %.4f)\n", text_of(doc, "scaling"), text_of(doc, "rule"),
	       cJSON_GetObjectItemCaseSensitive(doc, "same_flip")->valuedouble);
	const cJSON *dev;
	cJSON_ArrayForEach(dev, cJSON_GetObjectItemCaseSensitive(doc, "devices"))
	{
		printf("\n%s (%s):\n", text_of(dev, "backend"), text_of(dev, "renderer"));
		double marked = cJSON_GetObjectItemCaseSensitive(dev, "not_compared_marked_levels")->valuedouble;
		if (marked > 0)
			printf("  (%g filters cases with levels=marked not compared: their quality figures measure the "
			       "levels' markers, not the filter; the full suite has levels=box)\n", marked);
		const cJSON *f;
		cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(dev, "families"))
		{
			printf("  %s, %s (%g candidates)\n", text_of(f, "family"), text_of(f, "scene"),
			       cJSON_GetObjectItemCaseSensitive(f, "candidates")->valuedouble);
			const cJSON *pick = cJSON_GetObjectItemCaseSensitive(f, "pick");
			if (cJSON_IsObject(pick))
				print_candidate("pick", pick);
			else
				printf("    %s\n", text_of(f, "why"));
			const cJSON *r = cJSON_GetObjectItemCaseSensitive(f, "runner_up");
			if (r)
				print_candidate("runner-up", r);
			const cJSON *b = cJSON_GetObjectItemCaseSensitive(f, "best_quality");
			if (b)
				print_candidate("best", b);
			const cJSON *l = cJSON_GetObjectItemCaseSensitive(f, "with_larger_budget");
			if (l) {
				const cJSON *need_mb = cJSON_GetObjectItemCaseSensitive(l, "budget_mb_needed");
				printf("    with %.3f ms", cJSON_GetObjectItemCaseSensitive(l, "budget_ms_needed")->valuedouble);
				if (cJSON_IsNumber(need_mb))
					printf(" and %.1f MiB", need_mb->valuedouble);
				printf(": %s (FLIP %.4f)\n", text_of(l, "case"),
				       cJSON_GetObjectItemCaseSensitive(l, "flip")->valuedouble);
			}
			const cJSON *x;
			cJSON_ArrayForEach(x, cJSON_GetObjectItemCaseSensitive(f, "left_out"))
				printf("    left out %s: %s (%.100s)\n", text_of(x, "case"), text_of(x, "status"),
				       text_of(x, "reason"));
		}
	}
	const cJSON *d = cJSON_GetObjectItemCaseSensitive(doc, "disagreements"), *line;
	if (cJSON_GetArraySize(d) > 0)
		printf("\nwhere the devices disagree:\n");
	cJSON_ArrayForEach(line, d)
		printf("  %s\n", line->valuestring);
}

const cJSON *tb_recommend_answer(const cJSON *dev, const char *family, const char *scene)
{
	const cJSON *f;
	cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(dev, "families"))
		if (strcmp(text_of(f, "family"), family) == 0 && strcmp(text_of(f, "scene"), scene) == 0)
			return f;
	return NULL;
}

static const cJSON *pick_of(const cJSON *dev, const char *family, const char *scene)
{
	const cJSON *p = cJSON_GetObjectItemCaseSensitive(tb_recommend_answer(dev, family, scene), "pick");
	return cJSON_IsObject(p) ? p : NULL;
}

/* Where devices disagree: per family and scene picked on the first device
 * and another, a line naming both picks and what the first's pick costs on
 * the other ("on SwiftShader X costs 4.9 ms against 1.4 on llvmpipe"). */
static cJSON *disagreements(const cJSON *devices)
{
	cJSON *out = cJSON_CreateArray();
	const cJSON *a = cJSON_GetArrayItem(devices, 0), *b, *f;
	cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(a, "families"))
	{
		const char *fam = text_of(f, "family"), *scene = text_of(f, "scene");
		const cJSON *pa = pick_of(a, fam, scene);
		for (b = a ? a->next : NULL; pa && b; b = b->next) {
			const cJSON *pb = pick_of(b, fam, scene);
			if (!pb || strcmp(text_of(pa, "case"), text_of(pb, "case")) == 0)
				continue;
			/* what the first device's pick costs on the other, when it is a candidate there */
			const cJSON *there = cJSON_GetObjectItemCaseSensitive(
				cJSON_GetObjectItemCaseSensitive(tb_recommend_answer(b, fam, scene), "costs"), text_of(pa, "case"));
			char line[1024], cost[300];
			if (cJSON_IsNumber(there))
				snprintf(cost, sizeof cost, "on %s %s costs %.3f ms against %.3f on %s", text_of(b, "backend"),
					 text_of(pa, "case"), there->valuedouble, tb_json_num(pa, "cost_ms", -1),
					 text_of(a, "backend"));
			else
				snprintf(cost, sizeof cost, "on %s %s is no candidate (not conformant or not measured)",
					 text_of(b, "backend"), text_of(pa, "case"));
			snprintf(line, sizeof line, "%s, %s: %s: pick %s (%.3f ms) there, %s on %s", fam, scene, cost,
				 text_of(pb, "case"), tb_json_num(pb, "cost_ms", -1), text_of(pa, "case"),
				 text_of(a, "backend"));
			cJSON_AddItemToArray(out, cJSON_CreateString(line));
		}
	}
	return out;
}

cJSON *tb_recommend_doc(const cJSON *res, const char *path, const tb_recommend_ask *a)
{
	const cJSON *env = cJSON_GetObjectItemCaseSensitive(res, "environment");
	double mw = number_at(env, "size", "width"), mh = number_at(env, "size", "height");
	char scaling[200];
	if (!(mw > 0 && mh > 0)) { /* results from before the size was recorded: texbench's default */
		mw = mh = 256;
		snprintf(scaling, sizeof scaling, "measured size not recorded, taken as 256x256; ");
	} else {
		scaling[0] = 0;
	}
	int tw = a->width > 0 ? a->width : (int)mw, th = a->width > 0 ? a->height : (int)mh;
	double budget = a->budget_ms > 0 ? a->budget_ms : 1000.0 / 60, budget_mb = a->budget_mb;
	double min_quality = a->min_quality > 0 ? a->min_quality : 1;
	double same_flip = a->same_flip > 0 ? a->same_flip : TB_SAME_FLIP;
	const char *only = a->backend;
	tb__ask q = { .budget_ms = budget, .min_quality = min_quality, .budget_bytes = budget_mb * 1024 * 1024,
		      .same_flip = same_flip, .scale = (double)tw * th / (mw * mh) };
	size_t used = strlen(scaling);
	snprintf(scaling + used, sizeof scaling - used,
		 "costs are the medians measured at %.0fx%.0f times %.3f (pixel count): an upper bound for the work "
		 "that does not grow with the resolution", mw, mh, q.scale);

	cJSON *doc = cJSON_CreateObject();
	cJSON_AddStringToObject(doc, "schema", "texbench-recommend/1");
	cJSON_AddStringToObject(doc, "results", path);
	cJSON_AddNumberToObject(doc, "budget_ms", budget);
	char resol[32];
	snprintf(resol, sizeof resol, "%dx%d", tw, th);
	cJSON_AddStringToObject(doc, "resolution", resol);
	cJSON_AddNumberToObject(doc, "min_quality_flip", min_quality);
	if (budget_mb > 0)
		cJSON_AddNumberToObject(doc, "budget_mb", budget_mb);
	cJSON_AddNumberToObject(doc, "same_flip", same_flip);
	cJSON_AddStringToObject(doc, "rule", TB_PICK_RULE);
	cJSON_AddStringToObject(doc, "scaling", scaling);
	cJSON *devices = cJSON_AddArrayToObject(doc, "devices");
	const cJSON *cases = cJSON_GetObjectItemCaseSensitive(res, "cases");
	tb__candidate *cs = malloc(sizeof *cs * (size_t)(cJSON_GetArraySize(cases) + 1));
	const cJSON *b;
	cJSON_ArrayForEach(b, cJSON_GetObjectItemCaseSensitive(res, "backends"))
	{
		const char *be = text_of(b, "name");
		if (!cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(b, "started")) || (only && strcmp(only, be) != 0))
			continue;
		cJSON *dev = cJSON_CreateObject();
		cJSON_AddStringToObject(dev, "backend", be);
		cJSON_AddStringToObject(dev, "renderer", text_of(cJSON_GetObjectItemCaseSensitive(b, "caps"), "renderer"));
		cJSON *fams = cJSON_AddArrayToObject(dev, "families");
		int marked = 0; /* filters cases with marked levels: not compared */
		/* each family scene ("family\tscene") in the order first met */
		cJSON *scenes = cJSON_CreateArray();
		const cJSON *c;
		cJSON_ArrayForEach(c, cases)
		{
			const char *family;
			char scene[512], key[600];
			bool m;
			if (strcmp(text_of(c, "backend"), be) != 0)
				continue;
			if (!family_scene(c, &family, scene, sizeof scene, &m)) {
				marked += m;
				continue;
			}
			snprintf(key, sizeof key, "%s\t%s", family, scene);
			bool seen = false;
			const cJSON *sc;
			cJSON_ArrayForEach(sc, scenes)
				seen |= strcmp(sc->valuestring, key) == 0;
			if (!seen)
				cJSON_AddItemToArray(scenes, cJSON_CreateString(key));
		}
		const cJSON *sc;
		cJSON_ArrayForEach(sc, scenes)
		{
			int n = 0;
			cJSON *left = cJSON_CreateArray();
			cJSON_ArrayForEach(c, cases)
			{
				const char *family, *st = text_of(c, "status");
				char scene[512], key[600];
				bool m;
				double ms = number_at(c, "frame_ms", "median");
				double flip = number_at(c, "quality", "flip_mean");
				if (strcmp(text_of(c, "backend"), be) != 0 || !cs ||
				    !family_scene(c, &family, scene, sizeof scene, &m))
					continue;
				snprintf(key, sizeof key, "%s\t%s", family, scene);
				if (strcmp(key, sc->valuestring) != 0)
					continue;
				if (strcmp(st, "PASS") != 0 && strcmp(st, "QUALITY_WARNING") != 0) {
					/* not conformant on this device: never a candidate, said */
					cJSON *l = cJSON_CreateObject();
					cJSON_AddStringToObject(l, "case", text_of(c, "case"));
					cJSON_AddStringToObject(l, "status", st);
					cJSON_AddStringToObject(l, "reason", text_of(c, "reason"));
					cJSON_AddItemToArray(left, l);
					continue;
				}
				if (!isfinite(ms) || !isfinite(flip))
					continue;
				const cJSON *ci = cJSON_GetObjectItemCaseSensitive(
					cJSON_GetObjectItemCaseSensitive(c, "frame_ms"), "ci95");
				double lo = cJSON_IsNumber(cJSON_GetArrayItem(ci, 0)) ? cJSON_GetArrayItem(ci, 0)->valuedouble : ms;
				double hi = cJSON_IsNumber(cJSON_GetArrayItem(ci, 1)) ? cJSON_GetArrayItem(ci, 1)->valuedouble : ms;
				const cJSON *mem = cJSON_GetObjectItemCaseSensitive(c, "memory_bytes");
				cs[n++] = (tb__candidate){ .name = text_of(c, "case"), .status = st, .measured_ms = ms,
						       .cost_ms = ms * q.scale, .cost_lo = lo * q.scale,
						       .cost_hi = hi * q.scale, .flip = flip,
						       .psnr = number_at(c, "quality", "psnr_db"),
						       .memory_bytes = cJSON_IsNumber(mem) ? mem->valuedouble : -1,
						       .load_ms = load_ms(c) };
			}
			cJSON *o = tb__pick_decide(cs, n, &q);
			if (!o && cJSON_GetArraySize(left) > 0) {
				o = cJSON_CreateObject();
				cJSON_AddNumberToObject(o, "candidates", 0);
				cJSON_AddNullToObject(o, "pick");
				cJSON_AddStringToObject(o, "why", "no conformant variant on this device");
			}
			if (o && cJSON_GetArraySize(left) > 0)
				cJSON_AddItemToObject(o, "left_out", left);
			else
				cJSON_Delete(left);
			if (o) {
				char family[128];
				size_t flen = strcspn(sc->valuestring, "\t");
				snprintf(family, sizeof family, "%.*s", (int)flen, sc->valuestring);
				cJSON_AddItemToObjectCS(o, "family", cJSON_CreateString(family));
				cJSON_AddItemToObjectCS(o, "scene", cJSON_CreateString(sc->valuestring + flen + (sc->valuestring[flen] != 0)));
				cJSON_AddItemToArray(fams, o);
			}
		}
		cJSON_Delete(scenes);
		cJSON_AddNumberToObject(dev, "not_compared_marked_levels", marked);
		cJSON_AddItemToArray(devices, dev);
	}
	free(cs);
	cJSON_AddItemToObject(doc, "disagreements", disagreements(devices));
	return doc;
}

int tb_recommend_main(int argc, char **argv)
{
	const char *path = NULL, *only = NULL;
	double budget = 1000.0 / 60, min_quality = 1, budget_mb = 0, same_flip = TB_SAME_FLIP;
	int tw = 0, th = 0;
	bool json = false;
	for (int i = 2; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (strcmp(a, "--json") == 0) {
			json = true;
		} else if (strcmp(a, "--budget-ms") == 0) {
			if (!parse_positive(v, 1e-6, 1e6, &budget))
				return rec_usage("--budget-ms: expected milliseconds > 0, got '", v ? v : "");
			i++;
		} else if (strcmp(a, "--budget-mb") == 0) {
			if (!parse_positive(v, 1e-6, 1e9, &budget_mb))
				return rec_usage("--budget-mb: expected mebibytes > 0, got '", v ? v : "");
			i++;
		} else if (strcmp(a, "--same-flip") == 0) {
			if (!parse_positive(v, 0, 1, &same_flip))
				return rec_usage("--same-flip: expected a FLIP difference 0..1, got '", v ? v : "");
			if (same_flip == 0) /* no margin at all: zero in the ask is its default */
				same_flip = 1e-12;
			i++;
		} else if (strcmp(a, "--min-quality") == 0) {
			if (!parse_positive(v, 1e-9, 1, &min_quality))
				return rec_usage("--min-quality: expected the largest FLIP accepted, more than 0 and at most "
						 "1, got '", v ? v : "");
			i++;
		} else if (strcmp(a, "--resolution") == 0) {
			char tail;
			if (!v || sscanf(v, "%dx%d%c", &tw, &th, &tail) != 2 || tw < 1 || th < 1 || tw > 65536 || th > 65536)
				return rec_usage("--resolution: expected WxH (e.g. 1920x1080), got '", v ? v : "");
			i++;
		} else if (strcmp(a, "--backend") == 0) {
			if (!v)
				return rec_usage("option needs a value: '", a);
			only = argv[++i];
		} else if (a[0] == '-' || path) {
			return rec_usage(a[0] == '-' ? "unknown option '" : "one results file, got another: '", a);
		} else {
			path = a;
		}
	}
	if (!path)
		return rec_usage("no results file given", NULL);
	char err[TB_ERR_LEN];
	cJSON *res = tb_json_load_results(path, err, sizeof err);
	if (!res) {
		fprintf(stderr, "texbench recommend: %s\n", err);
		return 2;
	}
	tb_recommend_ask ask = { .budget_ms = budget, .budget_mb = budget_mb, .min_quality = min_quality,
				 .same_flip = same_flip, .width = tw, .height = th, .backend = only };
	cJSON *doc = tb_recommend_doc(res, path, &ask);
	int shown = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "devices"));
	if (json) {
		char *text = cJSON_Print(doc);
		puts(text ? text : "{}");
		free(text);
	} else {
		print_text(doc);
	}
	cJSON_Delete(doc);
	cJSON_Delete(res);
	if (only && shown == 0) {
		fprintf(stderr, "texbench recommend: no started backend '%s' in '%s'\n", only, path);
		return 2;
	}
	return 0;
}

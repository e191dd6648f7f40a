/* harness.c - case lists, the per-case run (timing, verification, images),
 * the crash-isolating runner, and goldens. See harness.h. */
#include "bench/run/harness.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench/io/io.h"
#include "bench/run/crashlog.h"
#include "bench/run/figures.h"
#include "reports/report.h"

tb_run_config tb_run_config_defaults(void)
{
	return (tb_run_config){
		.backends = { "gl", "vk", "gl:compat" },
		.backend_count = 3,
		.width = 256,
		.height = 256,
		.warmup = -1, /* until steady */
		.trials = 3,
		.time_cap = 0.5,
		.out_dir = "results",
	};
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* --- case lists ------------------------------------------------------------- */

static bool add_case(tb_case_list *list, const tb_technique *t, const char *opts, char *err, size_t errlen)
{
	if (list->count == list->capacity) {
		int cap = list->capacity ? list->capacity * 2 : 64;
		tb_case *items = realloc(list->items, (size_t)cap * sizeof *items);
		if (!items) {
			snprintf(err, errlen, "out of memory building the case list");
			return false;
		}
		list->items = items;
		list->capacity = cap;
	}
	tb_case *c = &list->items[list->count];
	c->tech = t;
	if (!tb_params_parse(t, opts, &c->params, err, errlen) || (t->check && !t->check(&c->params, err, errlen)))
		return false;
	tb_case_name(t, &c->params, c->name, sizeof c->name);
	for (int i = 0; i < list->count; i++)
		if (strcmp(list->items[i].name, c->name) == 0)
			return true; /* already listed */
	list->count++;
	return true;
}

/* One line of a full-suite matrix: the first option whose value lists
 * alternatives ("a|b") or is "*" (every allowed value) is replaced by each
 * of them in turn, and the rest expanded the same way; a line without
 * alternatives is one case. */
static bool add_matrix(tb_case_list *list, const tb_technique *t, const char *spec, char *err, size_t errlen)
{
	for (const char *item = spec; *item;) {
		const char *end = strchr(item, ':');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		const char *eq = memchr(item, '=', len);
		const char *value = eq ? eq + 1 : NULL;
		size_t vlen = eq ? len - (size_t)(value - item) : 0;
		bool all = vlen == 1 && value[0] == '*';
		if (value && (all || memchr(value, '|', vlen))) {
			const char *alts = value;
			if (all) {
				int k = 0;
				while (k < t->option_count && (strlen(t->options[k].name) != (size_t)(eq - item) ||
							       strncmp(t->options[k].name, item, (size_t)(eq - item))))
					k++;
				if (k == t->option_count || !t->options[k].allowed) {
					snprintf(err, errlen, "%s: full-suite line '%s': '%.*s=*' needs an option with a list "
						 "of values", t->name, spec, (int)len, item);
					return false;
				}
				alts = t->options[k].allowed;
				vlen = strlen(alts);
			}
			for (const char *a = alts; a < alts + vlen;) {
				const char *bar = memchr(a, '|', (size_t)(alts + vlen - a));
				size_t alen = bar ? (size_t)(bar - a) : (size_t)(alts + vlen - a);
				char one[1024];
				int n = snprintf(one, sizeof one, "%.*s%.*s%s", (int)(value - spec), spec, (int)alen, a,
						 end ? end : "");
				if (n < 0 || (size_t)n >= sizeof one) {
					snprintf(err, errlen, "%s: full-suite line '%s' is too long", t->name, spec);
					return false;
				}
				if (!add_matrix(list, t, one, err, errlen))
					return false;
				a += alen + 1;
			}
			return true;
		}
		item = end ? end + 1 : item + len;
	}
	return add_case(list, t, spec, err, errlen);
}

/* A technique's cases in a suite: the default ones, then for the full
 * suite its matrix (cases already listed are not repeated). */
static bool add_suite(tb_case_list *list, const tb_technique *t, tb_suite suite, char *err, size_t errlen)
{
	for (const char *const *s = t->cases; s && *s; s++)
		if (!add_case(list, t, *s, err, errlen))
			return false;
	for (const char *const *s = t->full_cases; suite == TB_SUITE_FULL && s && *s; s++)
		if (!add_matrix(list, t, *s, err, errlen))
			return false;
	return true;
}

bool tb_suite_parse(const char *name, tb_suite *out)
{
	if (strcmp(name, "default") == 0)
		*out = TB_SUITE_DEFAULT;
	else if (strcmp(name, "full") == 0)
		*out = TB_SUITE_FULL;
	else
		return false;
	return true;
}

static void technique_names(char *out, size_t outlen)
{
	int n;
	const tb_technique *const *all = tb_techniques(&n);
	size_t used = 0;
	out[0] = 0;
	for (int i = 0; i < n && used < outlen; i++)
		used += (size_t)snprintf(out + used, outlen - used, "%s%s", i ? ", " : "", all[i]->name);
}

bool tb_cases_build(tb_case_list *list, char **specs, int nspecs, char **globs, int nglobs, char *err,
		    size_t errlen)
{
	return tb_cases_build_suite(list, TB_SUITE_DEFAULT, specs, nspecs, globs, nglobs, err, errlen);
}

bool tb_cases_build_suite(tb_case_list *list, tb_suite suite, char **specs, int nspecs, char **globs, int nglobs,
			  char *err, size_t errlen)
{
	memset(list, 0, sizeof *list);
	tb_case_list all = { 0 };
	bool ok = true;
	if (nspecs == 0) {
		int n;
		const tb_technique *const *techs = tb_techniques(&n);
		for (int i = 0; i < n && ok; i++)
			if (!techs[i]->hidden)
				ok = add_suite(&all, techs[i], suite, err, errlen);
	}
	for (int i = 0; i < nspecs && ok; i++) {
		char name[64];
		const char *colon = strchr(specs[i], ':');
		size_t len = colon ? (size_t)(colon - specs[i]) : strlen(specs[i]);
		snprintf(name, sizeof name, "%.*s", (int)len, specs[i]);
		const tb_technique *t = tb_technique_find(name);
		if (!t) {
			char names[256];
			technique_names(names, sizeof names);
			snprintf(err, errlen, "unknown technique '%s' (techniques: %s)", name, names);
			ok = false;
		} else if (!colon) {
			ok = add_suite(&all, t, suite, err, errlen);
		} else {
			ok = add_case(&all, t, colon + 1, err, errlen);
		}
	}
	for (int g = 0; g < nglobs && ok; g++) {
		bool any = false;
		for (int i = 0; i < all.count; i++)
			any |= fnmatch(globs[g], all.items[i].name, 0) == 0;
		if (!any) {
			snprintf(err, errlen, "--case '%s' matches no case (see `texbench list`)", globs[g]);
			ok = false;
		}
	}
	if (!ok) {
		tb_cases_free(&all);
		return false;
	}
	if (nglobs == 0) {
		*list = all;
		return true;
	}
	for (int i = 0; i < all.count; i++) {
		bool keep = false;
		for (int g = 0; g < nglobs && !keep; g++)
			keep = fnmatch(globs[g], all.items[i].name, 0) == 0;
		if (keep)
			all.items[list->count++] = all.items[i];
	}
	list->items = all.items;
	list->capacity = all.capacity;
	return true;
}

void tb_cases_free(tb_case_list *list)
{
	free(list->items);
	memset(list, 0, sizeof *list);
}

/* --- one case ------------------------------------------------------------------ */

static void fail_case(tb_case_result *r, tb_status s, const char *reason)
{
	r->status = s;
	snprintf(r->reason, sizeof r->reason, "%s", reason[0] ? reason : "no reason given");
}

static tb_status status_of(tb_result res)
{
	return res == TB_NOT_SUPPORTED ? TB_STATUS_NOT_SUPPORTED
	       : res == TB_BAD_INPUT	 ? TB_STATUS_FAIL
					 : TB_STATUS_INTERNAL_ERROR;
}

void tb_case_result_free(tb_case_result *r)
{
	cJSON_Delete(r->metrics);
	r->metrics = NULL;
	free(r->frame_samples);
	r->frame_samples = NULL;
	r->frame_sample_count = 0;
}

static bool make_dirs(const char *path)
{
	char buf[TB_PATH_LEN];
	snprintf(buf, sizeof buf, "%s", path);
	for (char *p = buf + 1; *p; p++)
		if (*p == '/') {
			*p = 0;
			if (mkdir(buf, 0755) != 0 && errno != EEXIST)
				return false;
			*p = '/';
		}
	return mkdir(buf, 0755) == 0 || errno == EEXIST;
}

bool tb_make_dirs(const char *path)
{
	return make_dirs(path);
}

/* "gl:egl" -> "gl_egl": backend names in file paths. */
static void path_safe(const char *in, char *out, size_t outlen)
{
	snprintf(out, outlen, "%s", in);
	for (char *p = out; *p; p++)
		if (*p == ':' || *p == '/')
			*p = '_';
}

const char *const tb_case_image_kinds[TB_CASE_IMAGE_KINDS] = { "rendered", "reference", "mask", "ideal", "flip" };

/* Keeps the first n kinds of a case's images (tb_case_image_kinds; a NULL
 * one is skipped) under DIR/images/<backend>/: the frame's in r->images,
 * another image's (image = its name) in paths. */
static void save_images(const tb_run_config *cfg, tb_case_result *r, const char *image, cJSON *paths, int w, int h,
			const uint8_t *const *px, int n)
{
	char be[64], dir[512], err[TB_ERR_LEN];
	path_safe(r->backend, be, sizeof be);
	snprintf(dir, sizeof dir, "%s/images/%s", cfg->out_dir, be);
	if (!make_dirs(dir)) {
		snprintf(r->reason + strlen(r->reason), sizeof r->reason - strlen(r->reason),
			 "; images not kept: cannot create '%s': %s", dir, strerror(errno));
		return;
	}
	for (int i = 0; i < n; i++) {
		char extra[TB_PATH_LEN], *path = image ? extra : r->images[i];
		if (!px[i])
			continue;
		snprintf(path, TB_PATH_LEN, "%s/%s%s%s.%s.png", dir, r->c->name, image ? "." : "", image ? image : "",
			 tb_case_image_kinds[i]);
		if (!tb_image_write_png(path, w, h, px[i], true, err, sizeof err)) {
			snprintf(r->reason + strlen(r->reason), sizeof r->reason - strlen(r->reason), "; %s", err);
			path[0] = 0;
		} else if (image) {
			cJSON_AddStringToObject(paths, tb_case_image_kinds[i], path);
		}
	}
	if (!image)
		r->image_count = n;
}

/* metrics.precision: the values each profile judged the case with (from the
 * device's limits or the specifications' minimums, verify.c). */
static void record_precision(cJSON *metrics, const tb_verify_profile *strict, const tb_verify_profile *relaxed)
{
	cJSON *o = cJSON_AddObjectToObject(metrics, "precision");
	const tb_verify_profile *ps[2] = { strict, relaxed };
	for (int i = 0; o && i < 2; i++) {
		cJSON *p = cJSON_AddObjectToObject(o, ps[i]->name);
		cJSON_AddNumberToObject(p, "subpixel_bits", ps[i]->subpixel_bits);
		cJSON_AddNumberToObject(p, "subtexel_bits", ps[i]->subtexel_bits);
		cJSON_AddNumberToObject(p, "mipmap_bits", ps[i]->lod_bits);
		cJSON_AddNumberToObject(p, "coord_bits", ps[i]->coord_bits);
		cJSON_AddNumberToObject(p, "color_bits", ps[i]->color_bits);
		cJSON_AddNumberToObject(p, "interp_accuracy", ps[i]->interp_accuracy);
		cJSON_AddBoolToObject(p, "vulkan_rho", ps[i]->vulkan_rho);
		cJSON_AddBoolToObject(p, "aniso_minor_lod", ps[i]->aniso_minor_lod);
	}
}

/* --explain: the verifier's view of one pixel, on stdout (the case's child
 * shares it with the parent). */
static void explain(const tb_run_config *cfg, const tb_case *c, const tb_ref_target *ref, const uint8_t *refpx,
		    const uint8_t *rendered, const tb_verify_profile *strict, const tb_verify_profile *relaxed,
		    const char *image)
{
	printf("explain %s, %s:\n", c->name, image);
	tb_verify_explain(stdout, ref, refpx, rendered, strict, relaxed, cfg->explain_x, cfg->explain_y);
	fflush(stdout);
}

/* The case's other images (technique.image), each verified like the frame:
 * its pixels add to the case's, its verdict ranks into the case's, and
 * "metrics.images" lists each with its verdict (and files when kept).
 * False with the reason when the technique could not give one. */
static bool verify_images(const tb_run_config *cfg, const tb_case *c, void *state, tb_device *dev, tb_case_env *env,
			  const tb_verify_profile *strict, const tb_verify_profile *relaxed, tb_case_result *r,
			  uint8_t **twin, char *twin_name, size_t twin_len)
{
	cJSON *list = env->image_count > 0 ? cJSON_AddArrayToObject(r->metrics, "images") : NULL;
	for (int i = 0; i < env->image_count; i++) {
		tb_case_image im = { .name = "" };
		if (!c->tech->image || c->tech->image(state, dev, i, &im, env) != TB_OK || !im.rendered || !im.ref) {
			if (!env->reason[0])
				snprintf(env->reason, sizeof env->reason, "%s: image %d of %d: not given", c->name, i,
					 env->image_count);
			free(im.rendered);
			tb_ref_target_destroy(im.ref);
			return false;
		}
		size_t bytes = (size_t)im.ref->width * (size_t)im.ref->height * 4;
		uint8_t *refpx = malloc(bytes), *mask = malloc(bytes);
		bool ok = refpx && mask && im.width == im.ref->width && im.height == im.ref->height;
		if (ok) {
			tb_verify_result v;
			tb_ref_target_rgba8(im.ref, refpx);
			tb_verify(im.ref, refpx, im.rendered, strict, relaxed, mask, &v);
			if (cfg->explain && cfg->explain_image && strcmp(cfg->explain_image, im.name) == 0)
				explain(cfg, c, im.ref, refpx, im.rendered, strict, relaxed, im.name);
			r->verify.total_pixels += v.total_pixels;
			r->verify.failed_pixels += v.failed_pixels;
			r->verify.warned_pixels += v.warned_pixels;
			r->verify.fast_path_pixels += v.fast_path_pixels;
			r->verify.box_pixels += v.box_pixels;
			for (int a = 0; a <= TB_VERIFY_ALLOWANCES; a++)
				r->verify.allowance_pixels[a] += v.allowance_pixels[a];
			r->status = tb_status_worse(r->status, v.status);
			cJSON *o = cJSON_CreateObject();
			cJSON_AddStringToObject(o, "name", im.name);
			cJSON_AddStringToObject(o, "status", tb_status_name(v.status));
			cJSON_AddNumberToObject(o, "failed_pixels", v.failed_pixels);
			cJSON_AddNumberToObject(o, "warned_pixels", v.warned_pixels);
			cJSON_AddNumberToObject(o, "total_pixels", v.total_pixels);
			if (v.status != TB_STATUS_PASS) {
				size_t used = strlen(r->reason);
				snprintf(r->reason + used, sizeof r->reason - used, "%simage %s: %d of %d pixels fail, %d warn",
					 used ? "; " : "", im.name, v.failed_pixels, v.total_pixels, v.warned_pixels);
				save_images(cfg, r, im.name, cJSON_AddObjectToObject(o, "files"), im.width, im.height,
					    (const uint8_t *[]){ im.rendered, refpx, mask }, 3);
			}
			cJSON_AddItemToArray(list, o);
		} else {
			snprintf(env->reason, sizeof env->reason, "%s: image '%s': %dx%d rendered against a %dx%d reference%s",
				 c->name, im.name, im.width, im.height, im.ref->width, im.ref->height,
				 refpx && mask ? "" : " (out of memory)");
		}
		free(refpx);
		free(mask);
		if (ok && im.isotropic_twin && im.width == env->width && im.height == env->height && !*twin) {
			*twin = im.rendered; /* the anisotropy verdict's baseline (figures.h) */
			im.rendered = NULL;
			snprintf(twin_name, twin_len, "%s", im.name);
		}
		free(im.rendered);
		tb_ref_target_destroy(im.ref);
		if (!ok)
			return false;
	}
	return true;
}

uint8_t *tb_case_reference(const tb_case *c, int w, int h, char *err, size_t errlen)
{
	cJSON *metrics = cJSON_CreateObject(); /* collected and dropped: goldens keep images only */
	tb_case_env env = { .width = w, .height = h, .metrics = metrics };
	void *state = NULL;
	uint8_t *px = NULL;
	tb_ref_target *ref = NULL;
	if (c->tech->prepare(&state, &c->params, &env) != TB_OK)
		goto out;
	ref = tb_ref_target_create(w, h);
	px = ref ? malloc((size_t)w * (size_t)h * 4) : NULL;
	if (!px) {
		snprintf(env.reason, sizeof env.reason, "out of memory for a %dx%d reference", w, h);
		goto out;
	}
	if (c->tech->reference(state, ref, &env) != TB_OK) {
		free(px);
		px = NULL;
		goto out;
	}
	tb_ref_target_rgba8(ref, px);
out:
	if (!px)
		snprintf(err, errlen, "%s: %s", c->name, env.reason);
	tb_ref_target_destroy(ref);
	if (state)
		c->tech->release(state);
	cJSON_Delete(metrics);
	return px;
}

/* --- requirements --------------------------------------------------------------- */

static bool power_of_two(int n)
{
	return n > 0 && (n & (n - 1)) == 0;
}

/* Appends one clause to why ("; " after the first). */
static void unmet(char *why, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void unmet(char *why, size_t len, const char *fmt, ...)
{
	size_t used = strlen(why);
	if (used && used + 2 < len)
		used += (size_t)snprintf(why + used, len - used, "; ");
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(why + used, len - used, fmt, ap);
	va_end(ap);
}

bool tb_requirements_check(const tb_requirements *n, const tb_caps *c, char *why, size_t whylen)
{
	char name[TB_PATH_LEN + 4] = "";
	int w = n->texture_width, h = n->texture_height, max = c->max_texture_size, cube = n->cube_size;
	why[0] = 0;
	if (n->texture_name)
		snprintf(name, sizeof name, " '%s'", n->texture_name);
	if (w > max || h > max)
		unmet(why, whylen, "needs a %dx%d texture%s, the device's maximum is %dx%d", w, h, name, max, max);
	if (w > 0 && h > 0 && !(power_of_two(w) && power_of_two(h)) && !c->npot)
		unmet(why, whylen, "needs a non-power-of-two %dx%d texture%s, the device has no NPOT support", w, h,
		      name);
	if (cube > c->max_cube_size)
		unmet(why, whylen, "needs a %dx%d cube map, the device's maximum is %dx%d", cube, cube,
		      c->max_cube_size, c->max_cube_size);
	if (cube > 0 && !power_of_two(cube) && !c->npot)
		unmet(why, whylen, "needs a non-power-of-two %dx%d cube map, the device has no NPOT support", cube,
		      cube);
	if (n->anisotropy > c->max_anisotropy)
		unmet(why, whylen, "needs anisotropy %g, the device's maximum is %g", (double)n->anisotropy,
		      (double)c->max_anisotropy);
	if (fabsf(n->lod_bias) > c->max_lod_bias)
		unmet(why, whylen, "needs LOD bias %g, the device's maximum is %g", (double)n->lod_bias,
		      (double)c->max_lod_bias);
	if (n->seamless_cube && !c->seamless_cube)
		unmet(why, whylen, "needs seamless cube-map filtering, the device has none");
	if (n->fixed_function && !c->fixed_function)
		unmet(why, whylen, "needs the fixed-function stage, the device has none (gl:compat has it)");
	return why[0] == 0;
}

/* --- timing ----------------------------------------------------------------------- */

/* One timed repetition: a frame around the draw (op < 0) or around timed
 * operation op. */
static bool repetition(tb_device *dev, const tb_case *c, void *state, tb_target target, int op, tb_case_env *env,
		       double *gpu_ms)
{
	if (!tb_frame_begin(dev))
		return false;
	env->time_s = env->frame / TB_FRAME_HZ;
	tb_result res = op < 0 ? c->tech->draw(state, dev, target, env) : c->tech->timed_op(state, dev, op, env);
	return res == TB_OK && tb_frame_end(dev, gpu_ms);
}

/* Timing (README "How timing works"):
 * - warm-up: cfg->warmup repetitions, or (negative) until steady: at least
 *   WARMUP_MIN_S and WARMUP_MIN_FRAMES (llvmpipe runs its first 50-100
 *   frames steadily slow; frames so long that these take WARMUP_FRAMES_S
 *   need no more), then until the medians of two consecutive
 *   windows of WARMUP_WINDOW agree within 1%; at most WARMUP_CAP_S and the time cap (a timed
 *   operation: at most its own time cap);
 * - batches: a sample times `batch` repetitions together and is their mean,
 *   so that the clock and scheduler noise of one short frame do not make
 *   the sample: cfg->batch, else 1 with --frames, else enough that a sample
 *   lasts SAMPLE_MIN_MS by the warm-up's last window (at most BATCH_MAX);
 * - trials: cfg->trials timed windows, each after a re-warm (REWARM_S and
 *   2 frames, at most REWARM_FRAMES; cfg->warmup frames when given), each
 *   of cfg->frames samples or (0) at least TRIAL_MIN_SAMPLES and
 *   TRIAL_MIN_S, then until its median's 95% CI is within 1.5% of it, at
 *   most (cap_s - the warm-up's time) / trials (at least 0.3 cap_s in all):
 *   warm-up and trials together take about cap_s;
 * - stable: the warm-up settled and every two trials' 95% intervals of the
 *   median overlap, each widened to at least +-STABLE_SLACK of its median:
 *   windows a little over 1% apart are within what texbench claims to
 *   resolve (llvmpipe's windows drift by about 1.5% here even when the
 *   runs' medians agree within 2%), further apart they are a disagreement.
 * The statistics are over every sample of every trial, the median's
 * interval widened by the trials' disagreement (widen_by_trials: the
 * between-trial spread is part of the uncertainty); the GPU statistics
 * only when every repetition had a GPU time. */
#define WARMUP_MIN_FRAMES 100
#define WARMUP_MIN_S 0.1
#define WARMUP_FRAMES_S 0.3 /* long frames: WARMUP_MIN_FRAMES or this long, whichever comes first */
#define WARMUP_WINDOW 20
#define WARMUP_CAP_S 1.0
#define SAMPLE_MIN_MS 1.0
#define BATCH_MAX 64
#define REWARM_FRAMES 20 /* at most; at least 2 and REWARM_S */
#define REWARM_S 0.01
#define TRIAL_MIN_SAMPLES 10
#define TRIAL_MIN_S 0.05
#define TRIAL_CI 0.015
#define STABLE_SLACK 0.01

static int cmp_ms(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double window_median(const double *t)
{
	double w[WARMUP_WINDOW];
	memcpy(w, t, sizeof w);
	qsort(w, WARMUP_WINDOW, sizeof w[0], cmp_ms);
	return 0.5 * (w[WARMUP_WINDOW / 2 - 1] + w[WARMUP_WINDOW / 2]);
}

/* What the timed repetitions of one case (frames or one operation) run
 * on, and the frame counter they advance. */
typedef struct timer {
	tb_device *dev;
	const tb_case *c;
	void *state;
	tb_target target;
	int op;           /* -1: frames; else the timed operation */
	tb_case_env *env;
	int drawn, frame; /* frames are numbered as drawn; an operation keeps env->frame */
} timer;

static bool rep(timer *t, double *gpu_ms)
{
	t->env->frame = t->op < 0 ? t->drawn : t->frame;
	bool ok = repetition(t->dev, t->c, t->state, t->target, t->op, t->env, gpu_ms);
	t->drawn += ok;
	return ok;
}

/* The untimed warm-up, at most cap_s seconds; its times go into buf (cap
 * entries). Returns the median of its last window (ms; 0 when there was
 * none). */
static double warm_up(timer *t, const tb_run_config *cfg, double cap_s, double *buf, int cap, bool *ok, tb_warmup *w)
{
	double wstart = now_s(), last = 0, prev = -1, g;
	memset(w, 0, sizeof *w);
	if (cfg->warmup >= 0) {
		for (int i = 0; *ok && i < cfg->warmup; i++)
			w->frames += *ok = rep(t, &g);
		w->steady = true; /* as asked */
	}
	while (cfg->warmup < 0 && *ok && !w->steady && w->frames < cap) {
		double t0 = now_s();
		if (!(*ok = rep(t, &g)))
			break;
		buf[w->frames++] = (now_s() - t0) * 1e3;
		double spent = now_s() - wstart;
		if (spent >= cap_s)
			break;
		if ((w->frames < WARMUP_MIN_FRAMES && spent < WARMUP_FRAMES_S) || spent < WARMUP_MIN_S ||
		    w->frames % WARMUP_WINDOW)
			continue;
		last = window_median(&buf[w->frames - WARMUP_WINDOW]);
		w->steady = prev > 0 && fabs(last - prev) <= 0.01 * last;
		prev = last;
	}
	w->ms = (now_s() - wstart) * 1e3;
	return last;
}

/* One sample: `batch` repetitions timed together, per repetition: *ms
 * (CPU), *gpu (-1 unless every repetition had one) and each pass's GPU
 * time (*npass of them, 0 unless every repetition timed the same passes). */
static bool sample(timer *t, int batch, double *ms, double *gpu, double *pass, int *npass)
{
	double gsum = 0, psum[TB_MAX_PASSES] = { 0 };
	bool all_gpu = true;
	int np = -1;
	double t0 = now_s();
	for (int b = 0; b < batch; b++) {
		double g;
		if (!rep(t, &g))
			return false;
		all_gpu &= g >= 0;
		gsum += g;
		double p[TB_MAX_PASSES];
		int k = tb_frame_pass_ms(t->dev, p, TB_MAX_PASSES);
		np = np < 0 ? (k <= TB_MAX_PASSES ? k : 0) : (k == np ? np : 0);
		for (int i = 0; i < np; i++)
			psum[i] += p[i];
	}
	*ms = (now_s() - t0) * 1e3 / batch;
	*gpu = all_gpu ? gsum / batch : -1;
	*npass = np > 0 ? np : 0;
	for (int i = 0; i < *npass; i++)
		pass[i] = psum[i] / batch;
	return true;
}

/* Marks timing unstable when two trials' intervals do not overlap. */
static void judge_trials(tb_timing *tm, const tb_warmup *w)
{
	tm->stable = true;
	tm->why[0] = 0;
	if (!w->steady) {
		tm->stable = false;
		snprintf(tm->why, sizeof tm->why, "the warm-up did not settle in %.0f ms (%d frames)", w->ms, w->frames);
		return;
	}
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < tm->trial_count; i++) {
		lo = fmin(lo, tm->trials[i].median);
		hi = fmax(hi, tm->trials[i].median);
	}
	tm->spread = tm->trial_count > 0 && lo > 0 ? (hi - lo) / lo : 0;
	for (int i = 0; i < tm->trial_count; i++)
		for (int j = i + 1; j < tm->trial_count; j++) {
			const tb_trial *a = &tm->trials[i], *b = &tm->trials[j];
			double sa = STABLE_SLACK * a->median, sb = STABLE_SLACK * b->median;
			if (fmin(a->ci95[0], a->median - sa) <= fmax(b->ci95[1], b->median + sb) &&
			    fmin(b->ci95[0], b->median - sb) <= fmax(a->ci95[1], a->median + sa))
				continue;
			tm->stable = false;
			snprintf(tm->why, sizeof tm->why,
				 "trials %d and %d disagree: medians %.4g and %.4g ms, 95%% intervals %.4g..%.4g and "
				 "%.4g..%.4g ms", i + 1, j + 1, a->median, b->median, a->ci95[0], a->ci95[1], b->ci95[0],
				 b->ci95[1]);
			return;
		}
}

/* The pooled median's interval, widened by the trials' disagreement: to
 * hold every trial's median, and to the median -+ t(0.975, k - 1) times
 * the standard error of the k trials' medians (the trials as replicates
 * of the whole measurement, so that the interval speaks of what another
 * window would give, not only of this window's frames). */
static void widen_by_trials(tb_stats *ms, const tb_timing *tm)
{
	static const double t975[TB_MAX_TRIALS] = { 0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
						    2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131 };
	int k = tm->trial_count;
	double mean = 0, ss = 0;
	for (int i = 0; i < k; i++) {
		ms->ci95[0] = fmin(ms->ci95[0], tm->trials[i].median);
		ms->ci95[1] = fmax(ms->ci95[1], tm->trials[i].median);
		mean += tm->trials[i].median / k;
	}
	if (k < 2)
		return;
	for (int i = 0; i < k; i++)
		ss += (tm->trials[i].median - mean) * (tm->trials[i].median - mean);
	double half = t975[k - 1] * sqrt(ss / (k - 1) / k);
	ms->ci95[0] = fmin(ms->ci95[0], ms->median - half);
	ms->ci95[1] = fmax(ms->ci95[1], ms->median + half);
}

static bool time_repetitions(const tb_run_config *cfg, double cap_s, tb_device *dev, const tb_case *c, void *state,
			     tb_target target, int op, tb_case_env *env, bool *has_ms, tb_stats *ms, bool *has_gpu,
			     tb_stats *gpu_ms, int *pass_count, tb_stats *pass_ms, double **samples, int *nsamples,
			     tb_warmup *warmup, tb_timing *timing)
{
	int trials = cfg->trials > 0 ? cfg->trials : 1;
	if (trials > TB_MAX_TRIALS)
		trials = TB_MAX_TRIALS;
	int per_trial = cfg->frames > 0 ? cfg->frames : 100000;
	int cap = per_trial * trials;
	if (cap < WARMUP_CAP_S * 1e5)
		cap = (int)(WARMUP_CAP_S * 1e5); /* the warm-up's times share the buffer */
	double *cpu = malloc((size_t)cap * sizeof *cpu), *gpu = malloc((size_t)cap * sizeof *gpu);
	double *passes = NULL; /* per pass, when the device times passes: allocated at the first sample */
	int npass = -1;        /* passes timed in every sample so far; -1 before the first */
	bool ok = cpu && gpu;
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "out of memory for %d repetition times", cap);
	timer t = { dev, c, state, target, op, env, 0, env->frame };
	tb_warmup w = { 0 };
	tb_timing tm = { 0 };
	/* an operation's warm-up shares its time cap (several operations share one) */
	double est = ok ? warm_up(&t, cfg, fmin(WARMUP_CAP_S, cap_s), cpu, cap, &ok, &w) : 0;
	if (warmup)
		*warmup = w;
	tm.batch = cfg->batch > 0 ? cfg->batch
		   : cfg->frames > 0 || est <= 0 ? 1
		   : est >= SAMPLE_MIN_MS ? 1 : (int)ceil(SAMPLE_MIN_MS / est);
	if (tm.batch > BATCH_MAX && cfg->batch <= 0)
		tm.batch = BATCH_MAX;
	int n = 0, ngpu = 0;
	double start = now_s(), trial_cap = fmax(cap_s - w.ms / 1e3, 0.3 * cap_s) / trials;
	for (int k = 0; ok && k < trials; k++) {
		double g, r0 = now_s();
		/* re-warm: the next window starts from a running pipeline */
		for (int i = 0; ok && k > 0 && i < (cfg->warmup >= 0 ? cfg->warmup : REWARM_FRAMES); i++) {
			ok = rep(&t, &g);
			if (cfg->warmup < 0 && i >= 1 && now_s() - r0 >= REWARM_S)
				break;
		}
		int first = n;
		double t0 = now_s();
		while (ok && n - first < per_trial) {
			double p[TB_MAX_PASSES];
			int np;
			if (!(ok = sample(&t, tm.batch, &cpu[n], &g, p, &np)))
				break;
			if (pass_count) {
				if (npass < 0 && np > 0)
					passes = malloc((size_t)cap * TB_MAX_PASSES * sizeof *passes);
				npass = npass < 0 ? (passes ? np : 0) : (np == npass ? npass : 0);
				for (int i = 0; i < npass; i++)
					passes[(size_t)i * (size_t)cap + (size_t)n] = p[i];
			}
			if (g >= 0)
				gpu[ngpu++] = g;
			n++;
			int m = n - first;
			double spent = now_s() - t0;
			if (cfg->frames > 0)
				continue;
			if (spent >= trial_cap)
				break;
			if (m >= TRIAL_MIN_SAMPLES && spent >= TRIAL_MIN_S && (m & 7) == 0) {
				tb_stats s;
				tb_stats_compute(&cpu[first], m, &s);
				if (tb_stats_converged(&s, TRIAL_CI))
					break;
			}
		}
		tb_stats s;
		if (ok && tb_stats_compute(&cpu[first], n - first, &s)) {
			tb_trial *tr = &tm.trials[tm.trial_count++];
			*tr = (tb_trial){ .n = s.n, .median = s.median, .ci95 = { s.ci95[0], s.ci95[1] },
					  .ms = (now_s() - t0) * 1e3 };
		}
	}
	tm.ms = (now_s() - start) * 1e3;
	judge_trials(&tm, &w);
	if (timing)
		*timing = tm;
	if (!ok && !env->reason[0])
		snprintf(env->reason, sizeof env->reason, "%s", tb_device_error(dev));
	env->frame = op < 0 && t.drawn > 0 ? t.drawn - 1 : t.frame;
	env->time_s = env->frame / TB_FRAME_HZ;
	if (n > 0 && (*has_ms = tb_stats_compute(cpu, n, ms)))
		widen_by_trials(ms, &tm);
	if (ngpu > 0 && ngpu == n)
		*has_gpu = tb_stats_compute(gpu, ngpu, gpu_ms);
	if (pass_count) {
		*pass_count = 0;
		for (int i = 0; n > 0 && i < npass; i++)
			if (tb_stats_compute(&passes[(size_t)i * (size_t)cap], n, &pass_ms[i]))
				*pass_count = i + 1;
	}
	free(passes);
	if (samples && n > 0) { /* the caller keeps the times, in order */
		*samples = cpu;
		*nsamples = n;
		cpu = NULL;
	}
	free(cpu);
	free(gpu);
	return ok;
}

/* Throughput (--pipelined N): samples of N frames submitted back to back
 * and one finish, a sample's time per frame; one window with a trial's
 * stopping rules after a re-warm, where the device pipelines. */
static void time_throughput(const tb_run_config *cfg, double cap_s, tb_device *dev, const tb_case *c, void *state,
			    tb_target target, tb_case_env *env, tb_case_result *r)
{
	tb_throughput *tp = &r->throughput;
	tp->frames_in_flight = cfg->pipelined;
	if (!tb_device_set_pipelined(dev, true)) {
		snprintf(tp->note, sizeof tp->note, "not measured: the %s backend waits for every frame", r->backend);
		return;
	}
	enum { CAP = 100000 };
	double *ms = malloc(CAP * sizeof *ms);
	timer t = { dev, c, state, target, -1, env, env->frame + 1, env->frame };
	bool ok = ms != NULL;
	int n = 0;
	double g, t0 = now_s();
	for (int i = 0; ok && i < REWARM_FRAMES; i++)
		ok = rep(&t, &g);
	ok = ok && tb_device_finish(dev);
	while (ok && n < CAP) {
		double s0 = now_s();
		for (int i = 0; ok && i < cfg->pipelined; i++)
			ok = rep(&t, &g);
		if (!ok || !(ok = tb_device_finish(dev)))
			break;
		ms[n++] = (now_s() - s0) * 1e3 / cfg->pipelined;
		double spent = now_s() - t0;
		if (cfg->frames > 0 ? n >= cfg->frames : spent >= cap_s)
			break;
		if (cfg->frames <= 0 && n >= TRIAL_MIN_SAMPLES && spent >= TRIAL_MIN_S && (n & 7) == 0) {
			tb_stats st;
			tb_stats_compute(ms, n, &st);
			if (tb_stats_converged(&st, TRIAL_CI))
				break;
		}
	}
	ok = tb_device_set_pipelined(dev, false) && ok;
	env->frame = t.drawn - 1; /* the image read back is the last frame drawn */
	env->time_s = env->frame / TB_FRAME_HZ;
	if (ok && n > 0 && tb_stats_compute(ms, n, &tp->ms)) {
		tp->has = true;
		double ratio = r->has_frame && r->frame_ms.median > 0 ? tp->ms.median / r->frame_ms.median : 0;
		tp->ratio = ratio;
		if (ratio > 0 && fabs(ratio - 1) <= 0.03)
			snprintf(tp->note, sizeof tp->note, "throughput and latency agree within 3%% (%.3f): frames do "
				 "not overlap on this device", ratio);
		else if (ratio > 0)
			snprintf(tp->note, sizeof tp->note, "a pipelined frame costs %.3f of a waited-for one", ratio);
	} else {
		snprintf(tp->note, sizeof tp->note, "not measured: %s", ok ? "no sample" : tb_device_error(dev));
	}
	free(ms);
}

/* The declared operations, each timed like the frames; together they get
 * one --time-cap. False with the reason in env->reason. */
static bool time_ops(const tb_run_config *cfg, tb_device *dev, const tb_case *c, void *state, tb_case_env *env,
		     tb_case_result *r)
{
	if (env->op_count > 0 && !c->tech->timed_op) {
		snprintf(env->reason, sizeof env->reason, "%s declares %d timed operations but has no timed_op",
			 c->tech->name, env->op_count);
		return false;
	}
	for (int i = 0; i < env->op_count; i++) {
		tb_op_result *o = &r->ops[r->op_count++];
		snprintf(o->name, sizeof o->name, "%s", env->ops[i].name);
		o->bytes = env->ops[i].bytes;
		if (!time_repetitions(cfg, cfg->time_cap / env->op_count, dev, c, state, (tb_target){ 0 }, i, env,
				      &o->has_ms, &o->ms, &o->has_gpu, &o->gpu_ms, NULL, NULL, NULL, NULL, NULL, &o->timing)) {
			char why[TB_ERR_LEN];
			int used = snprintf(why, sizeof why, "timed operation '%s': ", o->name);
			snprintf(why + used, sizeof why - (size_t)used, "%s", env->reason);
			memcpy(env->reason, why, sizeof why);
			return false;
		}
	}
	return true;
}

void tb_run_case(const tb_run_config *cfg, tb_device *dev, const tb_case *c, tb_case_result *r)
{
	double case_start = now_s();
	memset(r, 0, sizeof *r);
	r->c = c;
	r->backend = tb_device_backend_name(dev);
	r->status = TB_STATUS_INTERNAL_ERROR;
	int w = cfg->width, h = cfg->height;
	size_t bytes = (size_t)w * (size_t)h * 4;
	r->metrics = cJSON_CreateObject();
	tb_debug_report debug;
	tb_device_debug_take(dev, &debug); /* what came before this case is not its own */
	tb_case_env env = { .width = w, .height = h, .caps = tb_device_caps(dev), .texture_path = cfg->texture_path,
			    .mip_base_path = cfg->mip_base_path, .cube_faces_pattern = cfg->cube_faces_pattern,
			    .normal_map_path = cfg->normal_map_path, .height_map_path = cfg->height_map_path,
			    .base_map_path = cfg->base_map_path, .metrics = r->metrics };
	void *state = NULL;
	bool created = false;
	tb_target target = { 0 };
	tb_ref_target *ref = NULL;
	uint8_t *rendered = malloc(bytes), *refpx = malloc(bytes), *mask = malloc(bytes);
	uint8_t *twin = NULL, *ideal = NULL, *heat = NULL;
	char twin_name[48] = "";
	if (!rendered || !refpx || !mask) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, "out of memory for the case's images");
		goto out;
	}
	tb_result res = c->tech->prepare(&state, &c->params, &env);
	if (res != TB_OK) {
		state = NULL;
		fail_case(r, status_of(res), env.reason);
		goto out;
	}
	if (!tb_requirements_check(&env.needs, env.caps, env.reason, sizeof env.reason)) {
		fail_case(r, TB_STATUS_NOT_SUPPORTED, env.reason);
		goto out;
	}
	tb_device_clear_error(dev);
	res = c->tech->create(state, dev, &env);
	created = true;
	if (res == TB_ERROR && tb_device_error_unsupported(dev))
		res = TB_NOT_SUPPORTED; /* the device lacks a feature the case needs */
	if (res != TB_OK) {
		fail_case(r, status_of(res), env.reason);
		goto out;
	}
	target = tb_make_target(dev, &(tb_target_desc){ .width = w, .height = h });
	if (!target.id) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, tb_device_error(dev));
		goto out;
	}
	if (!time_repetitions(cfg, cfg->time_cap, dev, c, state, target, -1, &env, &r->has_frame, &r->frame_ms,
			      &r->has_gpu, &r->gpu_ms, &r->pass_count, r->pass_gpu_ms, &r->frame_samples,
			      &r->frame_sample_count, &r->warmup, &r->timing)) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	if (cfg->pipelined > 0)
		time_throughput(cfg, cfg->time_cap / (cfg->trials > 0 ? cfg->trials : 1), dev, c, state, target, &env, r);
	/* An animated scene is verified at the same frame on every backend and
	 * in every case, whatever the timing drew: the sequence 0 ..
	 * TB_VERIFY_FRAMES - 1 drawn anew (the frame index going back starts
	 * the technique's history afresh), its last frame read. */
	for (int k = 0; c->tech->animated && k < TB_VERIFY_FRAMES; k++) {
		double gpu_ms;
		env.frame = k;
		if (!repetition(dev, c, state, target, -1, &env, &gpu_ms)) {
			fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason[0] ? env.reason : tb_device_error(dev));
			goto out;
		}
	}
	if (!tb_target_read(dev, target, rendered)) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, tb_device_error(dev));
		goto out;
	}
	if (c->tech->readback && (res = c->tech->readback(state, dev, &env)) != TB_OK) {
		fail_case(r, status_of(res), env.reason);
		goto out;
	}
	if (!time_ops(cfg, dev, c, state, &env, r)) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	double t0 = now_s();
	ref = tb_ref_target_create(w, h);
	if (!ref || c->tech->reference(state, ref, &env) != TB_OK) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, ref ? env.reason : "out of memory for the reference");
		goto out;
	}
	tb_ref_target_rgba8(ref, refpx);
	double t1 = now_s();
	tb_verify_profile strict = tb_verify_strict(env.caps), relaxed = tb_verify_relaxed(env.caps);
	tb_verify(ref, refpx, rendered, &strict, &relaxed, mask, &r->verify);
	if (cfg->explain && !cfg->explain_image)
		explain(cfg, c, ref, refpx, rendered, &strict, &relaxed, "the frame");
	record_precision(r->metrics, &strict, &relaxed);
	double t2 = now_s();
	r->ref_ms = (t1 - t0) * 1e3;
	r->verify_ms = (t2 - t1) * 1e3;
	r->verified = true;
	r->status = r->verify.status;
	if (r->status != TB_STATUS_PASS)
		snprintf(r->reason, sizeof r->reason, "%d of %d pixels fail the relaxed profile, %d pass only it",
			 r->verify.failed_pixels, r->verify.total_pixels, r->verify.warned_pixels);
	if (!verify_images(cfg, c, state, dev, &env, &strict, &relaxed, r, &twin, twin_name, sizeof twin_name)) {
		fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	tb__case_figures(cfg, ref, state, &env, rendered, twin, twin_name, w, h, r, &ideal, &heat);
	if (c->tech->validate) {
		env.reason[0] = 0;
		tb_status own = c->tech->validate(state, dev, &env);
		if (own != TB_STATUS_PASS) {
			size_t used = strlen(r->reason);
			snprintf(r->reason + used, sizeof r->reason - used, "%s%s", used ? "; " : "",
				 env.reason[0] ? env.reason : tb_status_name(own));
		}
		r->status = tb_status_worse(r->status, own);
	}
	if (r->status != TB_STATUS_PASS) {
		save_images(cfg, r, NULL, NULL, w, h, (const uint8_t *[]){ rendered, refpx, mask, ideal, heat },
			    TB_CASE_IMAGE_KINDS);
		cJSON *aq = cJSON_GetObjectItemCaseSensitive(r->metrics, "anisotropy_quality");
		if (twin && aq) /* the baseline the frame was judged against */
			save_images(cfg, r, twin_name, cJSON_AddObjectToObject(aq, "files"), w, h,
				    (const uint8_t *[]){ twin }, 1);
	} else if (cfg->keep_rendered) {
		save_images(cfg, r, NULL, NULL, w, h, (const uint8_t *[]){ rendered }, 1);
	}
out:
	free(twin);
	free(ideal);
	free(heat);
	tb_ref_target_destroy(ref);
	tb_destroy_target(dev, target);
	if (state) {
		if (created)
			c->tech->destroy(state, dev);
		c->tech->release(state);
	}
	free(rendered);
	free(refpx);
	free(mask);
	/* --debug: the API's own messages during the case, its objects' destruction included; an
	 * error makes the case INTERNAL_ERROR (texbench misused the API), the rest is recorded */
	tb_device_debug_take(dev, &debug);
	if (tb_device_debugging(dev)) {
		cJSON *o = cJSON_AddObjectToObject(r->metrics, "debug");
		cJSON_AddNumberToObject(o, "errors", debug.errors);
		cJSON_AddNumberToObject(o, "warnings", debug.warnings);
		cJSON_AddStringToObject(o, "messages", debug.text);
	}
	if (debug.errors > 0) {
		char first[300];
		snprintf(first, sizeof first, "%.*s", (int)strcspn(debug.text, "\n"), debug.text);
		char reason[TB_ERR_LEN];
		snprintf(reason, sizeof reason, "the API reported %d error%s (--debug): %.250s%s%.180s", debug.errors,
			 debug.errors == 1 ? "" : "s", first, r->reason[0] ? "; " : "", r->reason);
		snprintf(r->reason, sizeof r->reason, "%s", reason);
		r->status = tb_status_worse(r->status, TB_STATUS_INTERNAL_ERROR);
	}
	r->case_ms = (now_s() - case_start) * 1e3;
}

/* --- the runner --------------------------------------------------------------- */

typedef struct run_state {
	const tb_run_config *cfg;
	const tb_case_list *list;
	FILE *jsonl;
	char jsonl_path[TB_PATH_LEN];
	bool jsonl_failed;      /* a write failed (disk full): said once, the lines before it kept */
	cJSON *cases, *backends;
	int done, total;
	double start;
	bool tty;
	int attempt;            /* > 1: a flaky case run again ("attempt" in its results.jsonl line) */
} run_state;

static void progress(run_state *rs, const char *backend, const char *name)
{
	if (!rs->tty)
		return;
	fprintf(stderr, "\r\033[K[%d/%d] %s %s  %.1fs", rs->done + 1, rs->total, backend, name, now_s() - rs->start);
	fflush(stderr);
}

static void record(run_state *rs, cJSON *result)
{
	if (rs->attempt > 1)
		cJSON_AddNumberToObject(result, "attempt", rs->attempt);
	char *line = cJSON_PrintUnformatted(result);
	if (line && rs->jsonl && !rs->jsonl_failed) {
		long before = ftell(rs->jsonl);
		if (fprintf(rs->jsonl, "%s\n", line) < 0 || fflush(rs->jsonl) != 0) {
			int e = errno;
			/* no half line: the file ends with the last case written whole */
			clearerr(rs->jsonl);
			if (before >= 0 && ftruncate(fileno(rs->jsonl), before) == 0)
				fseek(rs->jsonl, before, SEEK_SET);
			fprintf(stderr, "texbench: cannot write '%s': %s (it keeps the %d cases finished before; the run "
				"goes on)\n", rs->jsonl_path, strerror(e), rs->done);
			rs->jsonl_failed = true;
		}
	}
	free(line);
	cJSON_AddItemToArray(rs->cases, result);
	rs->done++;
}

/* A result for a case that could not report itself (crash, timeout, no
 * backend). */
static void record_status(run_state *rs, const tb_case *c, const char *backend, tb_status s, const char *reason)
{
	tb_case_result r = { .c = c, .backend = backend };
	fail_case(&r, s, reason);
	record(rs, tb_json_case(&r));
}

static bool write_line(int fd, const char *tag, const char *text)
{
	size_t n = strlen(text);
	char *buf = malloc(n + 4);
	if (!buf)
		return false;
	int len = snprintf(buf, n + 4, "%s %s\n", tag, text);
	ssize_t off = 0;
	while (off < len) {
		ssize_t k = write(fd, buf + off, (size_t)(len - off));
		if (k <= 0 && errno != EINTR)
			break;
		if (k > 0)
			off += k;
	}
	free(buf);
	return off == len;
}

static void send_json(int fd, const char *tag, cJSON *obj)
{
	char *text = cJSON_PrintUnformatted(obj);
	if (text)
		write_line(fd, tag, text);
	free(text);
	cJSON_Delete(obj);
}

static cJSON *backend_entry(const char *name, const tb_caps *caps, const char *reason)
{
	cJSON *b = cJSON_CreateObject();
	cJSON_AddStringToObject(b, "name", name);
	cJSON_AddBoolToObject(b, "started", caps != NULL);
	if (reason)
		cJSON_AddStringToObject(b, "reason", reason);
	cJSON_AddItemToObject(b, "caps", caps ? tb_json_caps(caps) : cJSON_CreateNull());
	return b;
}

/* The harness's own cost on this backend: frames of one pass that only
 * clears a target of the run's size, after a warm-up, timed as cases' frames
 * are ("empty_frame_ms" in the backend's entry). Techniques' times are not
 * corrected by it; it says how much of a short frame is the harness's. */
#define EMPTY_WARMUP 20
#define EMPTY_FRAMES 100

static void empty_frame_cost(const tb_run_config *cfg, tb_device *dev, cJSON *entry)
{
	static const float clear[4] = { 0, 0, 0, 1 };
	tb_target t = tb_make_target(dev, &(tb_target_desc){ .width = cfg->width, .height = cfg->height });
	double ms[EMPTY_FRAMES], gpu;
	bool ok = t.id;
	for (int i = 0; ok && i < EMPTY_WARMUP + EMPTY_FRAMES; i++) {
		double t0 = now_s();
		ok = tb_frame_begin(dev) && tb_pass_begin(dev, t, clear) && tb_pass_end(dev) && tb_frame_end(dev, &gpu);
		if (i >= EMPTY_WARMUP)
			ms[i - EMPTY_WARMUP] = (now_s() - t0) * 1e3;
	}
	tb_stats st;
	if (ok && tb_stats_compute(ms, EMPTY_FRAMES, &st)) {
		cJSON *o = cJSON_AddObjectToObject(entry, "empty_frame_ms");
		cJSON_AddNumberToObject(o, "median", st.median);
		cJSON_AddNumberToObject(o, "p5", st.p5);
		cJSON_AddNumberToObject(o, "p95", st.p95);
		cJSON_AddNumberToObject(o, "n", st.n);
	} else {
		cJSON_AddNullToObject(entry, "empty_frame_ms");
	}
	tb_destroy_target(dev, t);
}

/* --device picks plain vk's device (vk:DEVICE names its own, tb_device_open);
 * the other backends take none. */
static tb_device *open_device(const tb_run_config *cfg, const char *backend, char *err, size_t errlen)
{
	tb_device_opts o = { .shader_dir = cfg->shader_dir, .defines = cfg->defines, .debug = cfg->debug };
	if (strcmp(backend, "vk") == 0)
		o.device = cfg->device;
	return tb_device_open(backend, &o, err, errlen);
}

/* The child: open the backend, run cases from `first`, report on fd. */
static void child_main(const tb_run_config *cfg, const tb_case_list *list, const char *backend, int first, int fd)
{
	char err[TB_ERR_LEN];
	tb_device *dev = open_device(cfg, backend, err, sizeof err);
	if (!dev) {
		send_json(fd, "B", backend_entry(backend, NULL, err));
		return;
	}
	cJSON *b = backend_entry(backend, tb_device_caps(dev), NULL);
	empty_frame_cost(cfg, dev, b);
	send_json(fd, "B", b);
	for (int i = first; i < list->count; i++) {
		char idx[16];
		snprintf(idx, sizeof idx, "%d", i);
		write_line(fd, "S", idx);
		tb_case_result r;
		tb_run_case(cfg, dev, &list->items[i], &r);
		send_json(fd, "R", tb_json_case(&r));
		tb_case_result_free(&r);
	}
	tb_device_close(dev);
}

/* Reads one line from fd into *buf (grown as needed); waits at most
 * timeout_s. Returns 1 on a line, 0 at end of file, -1 on timeout. */
/* SIGINT or SIGTERM during a run (tb_run installs on_signal): the signal's
 * number. The current case is abandoned (its child killed), no further
 * case starts, and results.json is written with the finished ones. */
static volatile sig_atomic_t interrupted_by;

static void on_signal(int sig)
{
	interrupted_by = sig;
}

/* A line from the child: 1, 0 at its end, -1 after timeout_s without one,
 * -2 when the run is interrupted. */
static int read_line(int fd, char **buf, size_t *cap, size_t *have, double timeout_s)
{
	for (;;) {
		char *nl = *have ? memchr(*buf, '\n', *have) : NULL;
		if (nl)
			return 1;
		struct pollfd p = { .fd = fd, .events = POLLIN };
		int pr = poll(&p, 1, (int)(timeout_s * 1000));
		if (interrupted_by)
			return -2;
		if (pr == 0)
			return -1;
		if (pr < 0 && errno == EINTR)
			continue;
		if (*have + 65536 > *cap) {
			size_t ncap = (*cap + 65536) * 2;
			char *nb = realloc(*buf, ncap);
			if (!nb)
				return 0;
			*buf = nb;
			*cap = ncap;
		}
		ssize_t k = read(fd, *buf + *have, *cap - *have);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			return 0;
		*have += (size_t)k;
	}
}

/* brief: the innermost frames of the child's backtrace ("" when none). */
static void describe_exit(int wstatus, const char *brief, char *out, size_t outlen)
{
	if (WIFSIGNALED(wstatus) && brief[0])
		snprintf(out, outlen, "the process died from signal %d (%s) in %s (crash.backtrace has every frame)",
			 WTERMSIG(wstatus), strsignal(WTERMSIG(wstatus)), brief);
	else if (WIFSIGNALED(wstatus))
		snprintf(out, outlen, "the process died from signal %d (%s)", WTERMSIG(wstatus),
			 strsignal(WTERMSIG(wstatus)));
	else
		snprintf(out, outlen, "the process exited with status %d before reporting", WEXITSTATUS(wstatus));
}

/* What a dead child wrote to its crash pipe (closed here), parsed; NULL
 * when nothing (it exited, or was killed). fd < 0: no pipe. */
static cJSON *read_crash(int fd, char *brief, size_t len)
{
	brief[0] = '\0';
	if (fd < 0)
		return NULL;
	char text[16384];
	size_t have = 0;
	for (;;) {
		ssize_t k = read(fd, text + have, sizeof text - 1 - have);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			break;
		have += (size_t)k;
		if (have == sizeof text - 1)
			break;
	}
	close(fd);
	text[have] = '\0';
	return tb__crashlog_parse(text, brief, len);
}

/* record_status with the child's crash report (copied): "hang" for a
 * TIMEOUT (where it was when stopped), "crash" otherwise. */
static void record_crash(run_state *rs, const tb_case *c, const char *backend, tb_status s, const char *reason,
			 const cJSON *crash)
{
	tb_case_result r = { .c = c, .backend = backend };
	fail_case(&r, s, reason);
	cJSON *res = tb_json_case(&r);
	if (crash)
		cJSON_AddItemToObject(res, s == TB_STATUS_TIMEOUT ? "hang" : "crash", cJSON_Duplicate(crash, true));
	record(rs, res);
}

/* Runs all cases of one backend, restarting the child after a crash or a
 * timeout. */
static void run_backend(run_state *rs, const char *backend)
{
	const tb_case_list *list = rs->list;
	bool have_backend = false;
	int first = 0;
	while (first < list->count && !interrupted_by) {
		int fds[2];
		if (pipe(fds) != 0) {
			for (int i = first; i < list->count; i++)
				record_status(rs, &list->items[i], backend, TB_STATUS_INTERNAL_ERROR, "pipe() failed");
			return;
		}
		int crash[2]; /* the child's signal and backtrace if it dies (crashlog.c) */
		if (pipe(crash) != 0)
			crash[0] = crash[1] = -1;
		else /* read once the child is dead: what it wrote is there, and a process it left cannot hold us */
			fcntl(crash[0], F_SETFL, O_NONBLOCK);
		fflush(NULL);
		pid_t pid = fork();
		if (pid == 0) {
			signal(SIGINT, SIG_DFL); /* the child dies of them; the parent records what finished */
			signal(SIGTERM, SIG_DFL);
			close(fds[0]);
			if (crash[1] >= 0) {
				close(crash[0]);
				tb__crashlog_install(crash[1]);
			}
			child_main(rs->cfg, list, backend, first, fds[1]);
			close(fds[1]);
			_exit(0);
		}
		close(fds[1]);
		if (crash[1] >= 0)
			close(crash[1]);
		char *buf = NULL;
		size_t cap = 0, have = 0;
		int current = -1;
		bool timed_out = false;
		for (;;) {
			double limit = current >= 0 ? rs->cfg->timeout : rs->cfg->timeout + 60;
			int got = read_line(fds[0], &buf, &cap, &have, limit);
			if (got < 0) {
				timed_out = got == -1;
				if (timed_out) /* where it is, in at most 2 s: its backtrace */
					tb__crashlog_ask(pid, crash[0], 2.0);
				kill(pid, SIGKILL);
				break;
			}
			if (got == 0)
				break;
			char *nl = memchr(buf, '\n', have);
			*nl = 0;
			if (buf[0] == 'S') {
				current = atoi(buf + 2);
				progress(rs, backend, list->items[current].name);
			} else if (buf[0] == 'R' && current >= 0) {
				cJSON *res = cJSON_Parse(buf + 2);
				if (res)
					record(rs, res);
				else
					record_status(rs, &list->items[current], backend, TB_STATUS_INTERNAL_ERROR,
						      "the child's result line is not valid JSON");
				first = current + 1;
				current = -1;
			} else if (buf[0] == 'B') {
				cJSON *b = cJSON_Parse(buf + 2);
				const cJSON *started = cJSON_GetObjectItemCaseSensitive(b, "started");
				if (b && !cJSON_IsTrue(started)) {
					/* The backend cannot start: every case is NOT_SUPPORTED, with its reason. */
					const cJSON *why = cJSON_GetObjectItemCaseSensitive(b, "reason");
					for (int i = first; i < list->count; i++)
						record_status(rs, &list->items[i], backend, TB_STATUS_NOT_SUPPORTED,
							      cJSON_IsString(why) ? why->valuestring : "backend cannot start");
					first = list->count;
				}
				if (b && !have_backend) {
					cJSON_AddItemToArray(rs->backends, b);
					have_backend = true;
				} else {
					cJSON_Delete(b);
				}
			}
			size_t used = (size_t)(nl - buf) + 1;
			memmove(buf, buf + used, have - used);
			have -= used;
		}
		free(buf);
		close(fds[0]);
		int wstatus = 0;
		while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
			;
		char brief[640];
		cJSON *crashed = read_crash(crash[0], brief, sizeof brief);
		if (interrupted_by) { /* the case under way is not finished: not recorded */
			cJSON_Delete(crashed);
			return;
		}
		if (current >= 0) {
			char why[1024];
			if (timed_out && brief[0])
				snprintf(why, sizeof why, "no result within %.0f s: killed; it was in %s (hang.backtrace has "
							  "every frame)", rs->cfg->timeout, brief);
			else if (timed_out)
				snprintf(why, sizeof why, "no result within %.0f s: killed", rs->cfg->timeout);
			else
				describe_exit(wstatus, brief, why, sizeof why);
			record_crash(rs, &list->items[current], backend, timed_out ? TB_STATUS_TIMEOUT : TB_STATUS_CRASH,
				     why, crashed);
			first = current + 1;
		} else if (first < list->count) {
			/* Died between cases (or while opening the device). */
			char why[1024];
			describe_exit(wstatus, brief, why, sizeof why);
			for (int i = first; i < list->count; i++)
				record_crash(rs, &list->items[i], backend, TB_STATUS_INTERNAL_ERROR, why,
					     i == first ? crashed : NULL);
			first = list->count;
		}
		cJSON_Delete(crashed);
	}
}

/* In-process run, for debugging with gdb (no crash isolation). */
static void run_backend_inline(run_state *rs, const char *backend)
{
	char err[TB_ERR_LEN];
	const tb_run_config *cfg = rs->cfg;
	tb_device *dev = open_device(cfg, backend, err, sizeof err);
	cJSON_AddItemToArray(rs->backends, backend_entry(backend, dev ? tb_device_caps(dev) : NULL, dev ? NULL : err));
	for (int i = 0; i < rs->list->count && !interrupted_by; i++) { /* in-process: the case under way finishes */
		const tb_case *c = &rs->list->items[i];
		progress(rs, backend, c->name);
		if (!dev) {
			record_status(rs, c, backend, TB_STATUS_NOT_SUPPORTED, err);
			continue;
		}
		tb_case_result r;
		tb_run_case(cfg, dev, c, &r);
		record(rs, tb_json_case(&r));
		tb_case_result_free(&r);
	}
	tb_device_close(dev);
}

/* --flakes: each of this backend's results from index `from` on that
 * fails and that the flake list names is run again, alone in a new child
 * (or in-process with --no-fork), until it no longer fails or has had
 * --retries more attempts; the attempts are joined into one result
 * (tb_ci_join_attempts) in its place, and each is a line of results.jsonl. */
static void retry_flaky(run_state *rs, const char *backend, int from)
{
	const tb_ci_options *ci = &rs->cfg->ci;
	int retries = ci->retries > 0 ? ci->retries : TB_DEFAULT_RETRIES;
	for (int i = from; i < cJSON_GetArraySize(rs->cases) && !interrupted_by; i++) {
		const cJSON *named = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(rs->cases, i), "case");
		const char *name = cJSON_IsString(named) ? named->valuestring : "";
		tb_case *c = NULL;
		for (int k = 0; k < rs->list->count && !c; k++)
			c = strcmp(rs->list->items[k].name, name) == 0 ? &rs->list->items[k] : NULL;
		for (int attempt = 2; c && attempt <= retries + 1 && !interrupted_by &&
				      tb_ci_should_retry(ci, cJSON_GetArrayItem(rs->cases, i));
		     attempt++) {
			tb_case_list one = { .count = 1, .capacity = 1, .items = c };
			run_state again = *rs;
			again.list = &one;
			again.cases = cJSON_CreateArray();
			again.backends = cJSON_CreateArray();
			again.attempt = attempt;
			(rs->cfg->no_fork ? run_backend_inline : run_backend)(&again, backend);
			rs->jsonl_failed = again.jsonl_failed;
			cJSON *result = cJSON_DetachItemFromArray(again.cases, 0);
			if (result) /* the earlier attempts' entry replaced (and freed) */
				cJSON_ReplaceItemInArray(rs->cases, i,
							 tb_ci_join_attempts(cJSON_GetArrayItem(rs->cases, i), result));
			cJSON_Delete(again.cases);
			cJSON_Delete(again.backends);
		}
	}
}

/* Removes the run's ideal cache: its files, then the folder. */
static void remove_cache(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d)
		return;
	char path[TB_PATH_LEN + 256];
	for (struct dirent *e; (e = readdir(d));)
		if (e->d_name[0] != '.') {
			snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
			unlink(path);
		}
	closedir(d);
	rmdir(dir);
}

/* Whether a case name matches one of "GLOB|GLOB...". */
static bool matches_any(const char *globs, const char *name)
{
	char buf[512];
	snprintf(buf, sizeof buf, "%s", globs);
	for (char *save = NULL, *g = strtok_r(buf, "|", &save); g; g = strtok_r(NULL, "|", &save))
		if (fnmatch(g, name, 0) == 0)
			return true;
	return false;
}

/* How many cases of the list match one of "GLOB|GLOB...". */
static int count_matching(const tb_case_list *list, const char *globs)
{
	int n = 0;
	for (int i = 0; i < list->count; i++)
		n += matches_any(globs, list->items[i].name);
	return n;
}

/* A backend given as NAME=GLOBS (--backend gl:compat=*.fixed) runs the
 * cases of the list that match: they are copied into own (which
 * backend_lists sized for the whole list) for that backend's turn. */
static const tb_case_list *backend_cases(const tb_case_list *list, const char *globs, tb_case_list *own)
{
	own->count = 0;
	for (int i = 0; i < list->count; i++)
		if (matches_any(globs, list->items[i].name))
			own->items[own->count++] = list->items[i];
	return own;
}

/* Room for a backend's own list, and the run's total of case runs. */
static bool backend_lists(const tb_run_config *cfg, const tb_case_list *list, tb_case_list *own, int *total)
{
	*total = 0;
	for (int b = 0; b < cfg->backend_count; b++) {
		int n = cfg->backend_cases[b] ? count_matching(list, cfg->backend_cases[b]) : list->count;
		*total += n;
		if (cfg->backend_cases[b] && n == 0)
			fprintf(stderr, "texbench: --backend %s=%s: no case of the run matches; %s runs none\n",
				cfg->backends[b], cfg->backend_cases[b], cfg->backends[b]);
	}
	own->capacity = list->count > 0 ? list->count : 1;
	own->items = malloc((size_t)own->capacity * sizeof *own->items);
	return own->items != NULL;
}

int tb_run(const tb_run_config *user_cfg, const tb_case_list *list)
{
	char path[TB_PATH_LEN], err[TB_ERR_LEN], cache[TB_PATH_LEN];
	tb_run_config run_cfg = *user_cfg;
	const tb_run_config *cfg = &run_cfg;
	/* an output folder that cannot take the results: said before any case runs */
	if (!make_dirs(cfg->out_dir)) {
		fprintf(stderr, "texbench: cannot create the output folder '%s': %s\n", cfg->out_dir, strerror(errno));
		return 2;
	}
	snprintf(path, sizeof path, "%s/results.jsonl", cfg->out_dir);
	FILE *jsonl = fopen(path, "w");
	if (!jsonl) {
		fprintf(stderr, "texbench: cannot write in the output folder: '%s': %s\n", path, strerror(errno));
		return 2;
	}
	/* the ideal images of this run, shared by its backends' children */
	snprintf(cache, sizeof cache, "%s/.ideal-%d", cfg->out_dir, (int)getpid());
	run_cfg.ideal_cache = make_dirs(cache) ? cache : NULL;
	run_state rs = { .cfg = cfg, .list = list, .cases = cJSON_CreateArray(), .backends = cJSON_CreateArray(),
			 .total = list->count * cfg->backend_count, .start = now_s(), .tty = isatty(2) };
	rs.jsonl = jsonl;
	snprintf(rs.jsonl_path, sizeof rs.jsonl_path, "%s", path);
	interrupted_by = 0;
	struct sigaction sa = { .sa_handler = on_signal }, old_int, old_term; /* no SA_RESTART: poll wakes */
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);
	/* a file over the size limit (ulimit -f) fails its write (EFBIG), said with the file's name,
	 * instead of killing the run */
	void (*old_xfsz)(int) = signal(SIGXFSZ, SIG_IGN);
	tb_case_list own = { 0 };
	if (!backend_lists(cfg, list, &own, &rs.total)) {
		fprintf(stderr, "texbench: out of memory for the backends' case lists\n");
		fclose(jsonl);
		return 2;
	}
	for (int b = 0; b < cfg->backend_count && !interrupted_by; b++) {
		int from = cJSON_GetArraySize(rs.cases);
		rs.list = cfg->backend_cases[b] ? backend_cases(list, cfg->backend_cases[b], &own) : list;
		(cfg->no_fork ? run_backend_inline : run_backend)(&rs, cfg->backends[b]);
		if (cfg->ci.flakes)
			retry_flaky(&rs, cfg->backends[b], from);
	}
	rs.list = list;
	free(own.items);
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
	int sig = interrupted_by;
	if (rs.tty)
		fprintf(stderr, "\r\033[K");
	if (rs.jsonl)
		fclose(rs.jsonl);
	cJSON *envj = tb_json_environment(cfg->argc, cfg->argv);
	cJSON *size = cJSON_AddObjectToObject(envj, "size"); /* the render size, for costs scaled to another */
	cJSON_AddNumberToObject(size, "width", cfg->width);
	cJSON_AddNumberToObject(size, "height", cfg->height);
	snprintf(path, sizeof path, "%s/results.json", cfg->out_dir);
	cJSON *ci = tb_ci_finish(&cfg->ci, rs.cases); /* expectations marked, suite and shard recorded */
	bool written = tb_json_write_results(path, envj, rs.backends, rs.cases, sig != 0, ci, err, sizeof err);
	if (!cfg->quiet)
		tb_summary_print(stdout, rs.cases);
	tb_ci_print(stdout, ci);
	if (written)
		printf("results: %s\n", path);
	else
		fprintf(stderr, "texbench: %s\n", err);
	bool baseline_ok = true;
	if (cfg->ci.write_expectations && sig) /* a baseline without the cases not run would expect too little */
		fprintf(stderr, "texbench: --write-expectations: '%s' not written: the run was interrupted\n",
			cfg->ci.write_expectations);
	else if (cfg->ci.write_expectations && (baseline_ok = tb_expect_write(cfg->ci.write_expectations, rs.cases,
									  err, sizeof err)))
		printf("expectations: %s\n", cfg->ci.write_expectations);
	else if (cfg->ci.write_expectations)
		fprintf(stderr, "texbench: --write-expectations: %s\n", err);
	bool bad = tb_ci_unexpected_failures(rs.cases) > 0;
	cJSON_Delete(ci);
	if (sig)
		fprintf(stderr, "texbench: interrupted by %s: %d of %d cases finished, the rest not run\n",
			sig == SIGINT ? "SIGINT" : "SIGTERM", cJSON_GetArraySize(rs.cases), rs.total);
	cJSON_Delete(envj);
	cJSON_Delete(rs.cases);
	cJSON_Delete(rs.backends);
	if (run_cfg.ideal_cache)
		remove_cache(run_cfg.ideal_cache);
	signal(SIGXFSZ, old_xfsz); /* after results.json: its write too fails rather than kills */
	if (sig) /* the shell's convention: 128 + the signal */
		return 128 + sig;
	return bad || !written || !baseline_ok || rs.jsonl_failed ? 1 : 0;
}

/* --- goldens ------------------------------------------------------------------- */

int tb_golden(const tb_case_list *list, const char *golden_dir, bool update, int w, int h)
{
	int bad = 0, written = 0, same = 0;
	char err[TB_ERR_LEN];
	for (int i = 0; i < list->count; i++) {
		const tb_case *c = &list->items[i];
		char dir[512], path[TB_PATH_LEN];
		snprintf(dir, sizeof dir, "%s/%s", golden_dir, c->tech->name);
		snprintf(path, sizeof path, "%s/%s.png", dir, c->name);
		uint8_t *px = tb_case_reference(c, w, h, err, sizeof err);
		if (!px) {
			fprintf(stderr, "golden: %s\n", err);
			bad++;
			continue;
		}
		if (update) {
			if (make_dirs(dir) && tb_image_write_png(path, w, h, px, true, err, sizeof err)) {
				written++;
			} else {
				fprintf(stderr, "golden: cannot write '%s': %s\n", path, err);
				bad++;
			}
			free(px);
			continue;
		}
		tb_image gold = { 0 };
		if (!tb_image_load(path, &gold, err, sizeof err)) {
			fprintf(stderr, "golden: %s (run `texbench golden --update` after checking the reference)\n", err);
			bad++;
		} else if (gold.width != w || gold.height != h) {
			fprintf(stderr, "golden: '%s' is %dx%d, the reference is %dx%d\n", path, gold.width, gold.height, w,
				h);
			bad++;
		} else {
			/* Goldens are stored upright (row 0 = top); the reference's row 0 is the bottom. */
			int diff = 0, maxd = 0;
			for (int y = 0; y < h; y++)
				for (int x = 0; x < w * 4; x++) {
					int a = px[(size_t)y * (size_t)w * 4 + (size_t)x];
					int b = gold.rgba[(size_t)(h - 1 - y) * (size_t)w * 4 + (size_t)x];
					int d = abs(a - b);
					maxd = d > maxd ? d : maxd;
					diff += d > 1;
				}
			if (diff) {
				fprintf(stderr, "golden: %s: %d channel values differ by more than 1 (max %d) from '%s'\n",
					c->name, diff, maxd, path);
				bad++;
			} else {
				same++;
			}
		}
		tb_image_free(&gold);
		free(px);
	}
	if (update)
		printf("golden: wrote %d reference images to %s, %d failed\n", written, golden_dir, bad);
	else
		printf("golden: %d of %d cases match their golden images\n", same, list->count);
	return bad ? 1 : 0;
}

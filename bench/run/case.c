/* case.c - one case on an open device: its needs checked, created, timed
 * (timing.c), read back, verified against the reference, its images and
 * quality figures, destroyed (harness.h). */
#include "bench/run/harness_impl.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/io/io.h"
#include "bench/run/figures.h"
#include "bench/run/results.h"

/* --- one case ------------------------------------------------------------------ */

void tb__reason_add(char *dst, size_t size, bool sep, const char *fmt, ...)
{
	size_t used = strnlen(dst, size - 1);
	char mark[64];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	size_t want = (size_t)(n > 0 ? n : 0) + (sep && used ? 2 : 0);
	if (n < 0 || used + want < size) {
		va_start(ap, fmt);
		snprintf(dst + used, size - used, "%s", sep && used ? "; " : "");
		used = strlen(dst);
		vsnprintf(dst + used, size - used, fmt, ap);
		va_end(ap);
		return;
	}
	char *text = malloc((size_t)n + 3);
	if (text) {
		va_start(ap, fmt);
		snprintf(text, 3, "%s", sep && used ? "; " : "");
		vsnprintf(text + strlen(text), (size_t)n + 1, fmt, ap);
		va_end(ap);
	}
	/* the mark, at the very end, says how many bytes were lost (its own
	 * length counted: its digits settle in two rounds); what fits before
	 * it is kept, the reason already there first */
	size_t total = used + want, kept = size - 1;
	int m = 0;
	for (int round = 0; round < 3; round++) {
		size_t lost = total - (kept > (size_t)m ? size - 1 - (size_t)m : 0);
		m = snprintf(mark, sizeof mark, TB_REASON_CUT "%zu bytes]", lost);
	}
	kept = size - 1 > (size_t)m ? size - 1 - (size_t)m : 0;
	if (used > kept)
		used = kept;
	dst[used] = 0;
	snprintf(dst + used, size - used, "%.*s%s", (int)(kept - used), text ? text : "", mark);
	free(text);
}

void tb__fail_case(tb_case_result *r, tb_status s, const char *reason)
{
	r->status = s;
	r->reason[0] = 0;
	tb__reason_add(r->reason, sizeof r->reason, false, "%s", reason[0] ? reason : "no reason given");
}

/* now - before - less, or 0 (objects freed meanwhile). */
static size_t grown(size_t now, size_t before, size_t less)
{
	return now > before + less ? now - before - less : 0;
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
	if (!tb_make_dirs(dir)) {
		tb__reason_add(r->reason, sizeof r->reason, true, "images not kept: cannot create '%s': %s", dir,
			       strerror(errno));
		return;
	}
	for (int i = 0; i < n; i++) {
		char extra[TB_PATH_LEN], *path = image ? extra : r->images[i];
		if (!px[i])
			continue;
		snprintf(path, TB_PATH_LEN, "%s/%s%s%s.%s.png", dir, r->c->name, image ? "." : "", image ? image : "",
			 tb_case_image_kinds[i]);
		if (!tb_image_write_png(path, w, h, px[i], true, err, sizeof err)) {
			tb__reason_add(r->reason, sizeof r->reason, true, "%s", err);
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
				tb__reason_add(r->reason, sizeof r->reason, true, "image %s: %d of %d pixels fail, %d warn",
					       im.name, v.failed_pixels, v.total_pixels, v.warned_pixels);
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

void tb_run_case(const tb_run_config *cfg, tb_device *dev, const tb_case *c, tb_case_result *r)
{
	double case_start = tb__now_s();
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
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, "out of memory for the case's images");
		goto out;
	}
	tb_result res = c->tech->prepare(&state, &c->params, &env);
	if (res != TB_OK) {
		state = NULL;
		tb__fail_case(r, status_of(res), env.reason);
		goto out;
	}
	if (!tb_requirements_check(&env.needs, env.caps, env.reason, sizeof env.reason)) {
		tb__fail_case(r, TB_STATUS_NOT_SUPPORTED, env.reason);
		goto out;
	}
	tb_device_clear_error(dev);
	tb_memory before = tb_device_memory(dev);
	res = c->tech->create(state, dev, &env);
	created = true;
	if (res == TB_ERROR && tb_device_error_unsupported(dev))
		res = TB_NOT_SUPPORTED; /* the device lacks a feature the case needs */
	if (res != TB_OK) {
		tb__fail_case(r, status_of(res), env.reason);
		goto out;
	}
	target = tb_make_target(dev, &(tb_target_desc){ .width = w, .height = h });
	if (!target.id) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, tb_device_error(dev));
		goto out;
	}
	if (!tb__time_repetitions(cfg, cfg->time_cap, dev, c, state, target, -1, &env, &r->has_frame, &r->frame_ms,
			      &r->has_gpu, &r->gpu_ms, &r->pass_count, r->pass_gpu_ms, &r->frame_samples,
			      &r->frame_sample_count, &r->warmup, &r->timing)) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	if (cfg->pipelined > 0)
		tb__time_throughput(cfg, cfg->time_cap / (cfg->trials > 0 ? cfg->trials : 1), dev, c, state, target, &env, r);
	/* An animated scene is verified at the same frame on every backend and
	 * in every case, whatever the timing drew: the sequence 0 ..
	 * TB_VERIFY_FRAMES - 1 drawn anew (the frame index going back starts
	 * the technique's history afresh), its last frame read. */
	for (int k = 0; (c->tech->animated || env.animated) && k < TB_VERIFY_FRAMES; k++) {
		double gpu_ms;
		env.frame = k;
		if (!tb__repetition(dev, c, state, target, -1, &env, &gpu_ms)) {
			tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason[0] ? env.reason : tb_device_error(dev));
			goto out;
		}
	}
	/* what the technique's objects take once it has drawn (a dynamic cube
	 * map's faces made on first use included): all but the harness's target */
	tb_memory now = tb_device_memory(dev);
	size_t own_target = (size_t)w * (size_t)h * 8; /* the harness's RGBA8 target and its depth */
	r->has_memory = true;
	r->memory = (tb_memory){ grown(now.textures, before.textures, 0), grown(now.targets, before.targets, own_target),
				 grown(now.buffers, before.buffers, 0) };
	if (!tb_target_read(dev, target, rendered)) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, tb_device_error(dev));
		goto out;
	}
	if (c->tech->readback && (res = c->tech->readback(state, dev, &env)) != TB_OK) {
		tb__fail_case(r, status_of(res), env.reason);
		goto out;
	}
	if (!tb__time_ops(cfg, dev, c, state, &env, r)) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	double t0 = tb__now_s();
	ref = tb_ref_target_create(w, h);
	if (!ref || c->tech->reference(state, ref, &env) != TB_OK) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, ref ? env.reason : "out of memory for the reference");
		goto out;
	}
	tb_ref_target_rgba8(ref, refpx);
	double t1 = tb__now_s();
	tb_verify_profile strict = tb_verify_strict(env.caps), relaxed = tb_verify_relaxed(env.caps);
	tb_verify(ref, refpx, rendered, &strict, &relaxed, mask, &r->verify);
	if (cfg->explain && !cfg->explain_image)
		explain(cfg, c, ref, refpx, rendered, &strict, &relaxed, "the frame");
	record_precision(r->metrics, &strict, &relaxed);
	double t2 = tb__now_s();
	r->ref_ms = (t1 - t0) * 1e3;
	r->verify_ms = (t2 - t1) * 1e3;
	r->verified = true;
	r->status = r->verify.status;
	if (r->status != TB_STATUS_PASS)
		snprintf(r->reason, sizeof r->reason, "%d of %d pixels fail the relaxed profile, %d pass only it",
			 r->verify.failed_pixels, r->verify.total_pixels, r->verify.warned_pixels);
	if (!verify_images(cfg, c, state, dev, &env, &strict, &relaxed, r, &twin, twin_name, sizeof twin_name)) {
		tb__fail_case(r, TB_STATUS_INTERNAL_ERROR, env.reason);
		goto out;
	}
	tb__case_figures(cfg, ref, state, &env, rendered, twin, twin_name, w, h, r, &ideal, &heat);
	if (c->tech->validate) {
		env.reason[0] = 0;
		tb_status own = c->tech->validate(state, dev, &env);
		if (own != TB_STATUS_PASS) {
			tb__reason_add(r->reason, sizeof r->reason, true, "%s",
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
		/* the first message's first line (debug.messages has them all), then the reason before */
		char reason[TB_REASON_LEN] = "";
		tb__reason_add(reason, sizeof reason, false, "the API reported %d error%s (--debug): %.*s", debug.errors,
			       debug.errors == 1 ? "" : "s", (int)strcspn(debug.text, "\n"), debug.text);
		if (r->reason[0])
			tb__reason_add(reason, sizeof reason, true, "%s", r->reason);
		memcpy(r->reason, reason, sizeof reason);
		r->status = tb_status_worse(r->status, TB_STATUS_INTERNAL_ERROR);
	}
	r->case_ms = (tb__now_s() - case_start) * 1e3;
}

/* figures.c - quality against the ideal, and the anisotropy verdict
 * (bench/run/figures.h). */
#include "bench/run/figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench/io/io.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The run's cache holds raw RGBA8 (row 0 at the bottom, as made): a
 * private file of this run, so neither PNG's encoding nor the image
 * module is needed to share an ideal between the backends' children. */
static bool cache_read(const char *path, uint8_t *out, size_t bytes)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return false;
	bool ok = fread(out, 1, bytes, f) == bytes && fgetc(f) == EOF;
	fclose(f);
	return ok;
}

static bool cache_write(const char *path, const uint8_t *px, size_t bytes)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return false;
	bool ok = fwrite(px, 1, bytes, f) == bytes;
	return fclose(f) == 0 && ok;
}

static const char *option_value(void *ctx, int i)
{
	return ((const tb_params *)ctx)->value[i];
}

/* The name of a case's ideal in the run's cache: one per family and scene
 * (tb_case_scene: every variant of a scene is judged against one ideal,
 * made once), with the files the technique reads; a case of no family has
 * its own. FNV-1a 64 of that text (names stay short and plain). */
static void scene_key(const tb_run_config *cfg, const tb_case *c, char *out, size_t outlen)
{
	char text[2048];
	if (!c->tech->family) {
		snprintf(out, outlen, "%s", c->name);
		return;
	}
	char scene[1200];
	tb_case_scene(c->tech, option_value, (void *)&c->params, scene, sizeof scene);
	const struct {
		unsigned bit;
		const char *path;
	} files[] = { { TB_INPUT_TEXTURE, cfg->texture_path },	       { TB_INPUT_MIP_BASE, cfg->mip_base_path },
		      { TB_INPUT_CUBE_FACES, cfg->cube_faces_pattern }, { TB_INPUT_NORMAL_MAP, cfg->normal_map_path },
		      { TB_INPUT_HEIGHT_MAP, cfg->height_map_path },    { TB_INPUT_BASE_MAP, cfg->base_map_path } };
	int n = snprintf(text, sizeof text, "%s\t%s", c->tech->family, scene);
	for (size_t k = 0; k < sizeof files / sizeof files[0] && n >= 0 && (size_t)n < sizeof text; k++)
		if (files[k].path && (c->tech->inputs & files[k].bit))
			n += snprintf(text + n, sizeof text - (size_t)n, "\t%s", files[k].path);
	uint64_t h = 1469598103934665603ull;
	for (const char *p = text; *p; p++)
		h = (h ^ (uint8_t)*p) * 1099511628211ull;
	snprintf(out, outlen, "scene-%016llx", (unsigned long long)h);
}

/* The ideal from the run's cache, or made and put there. TB_TEST_NO_IDEAL
 * set (to anything but "" or "0") withholds it, for the tests of what a
 * case says when its ideal cannot be made (tests/quality.sh). */
static bool ideal_image(const tb_run_config *cfg, const tb_ref_target *ref, const tb_case *c, void *state,
			tb_case_env *env, uint8_t *out, tb_quality *q)
{
	const char *withheld = getenv("TB_TEST_NO_IDEAL");
	int w = ref->width, h = ref->height;
	char path[TB_PATH_LEN] = "";
	if (withheld && withheld[0] && strcmp(withheld, "0") != 0) {
		snprintf(q->why, sizeof q->why, "the ideal: withheld (TB_TEST_NO_IDEAL=%.40s: a test switch)", withheld);
		return false;
	}
	if (cfg->ideal_cache) {
		char key[TB_CASE_NAME_LEN];
		scene_key(cfg, c, key, sizeof key);
		if (c->tech->animated || env->animated)
			snprintf(path, sizeof path, "%s/%s.%dx%d.frame%d.rgba", cfg->ideal_cache, key, w, h, env->frame);
		else
			snprintf(path, sizeof path, "%s/%s.%dx%d.rgba", cfg->ideal_cache, key, w, h);
		char mpath[TB_PATH_LEN + 8];
		snprintf(mpath, sizeof mpath, "%s.txt", path);
		FILE *mf = fopen(mpath, "r");
		bool method = mf && fgets(q->ideal_text, sizeof q->ideal_text, mf);
		if (mf)
			fclose(mf);
		q->ideal_text[strcspn(q->ideal_text, "\n")] = 0;
		if (method && cache_read(path, out, (size_t)w * (size_t)h * 4)) {
			q->ideal_cached = true;
			q->ideal = q->ideal_text;
			return true;
		}
	}
	if (c->tech->ideal) {
		env->reason[0] = 0;
		if (c->tech->ideal(state, out, &q->ideal, env) != TB_OK) {
			snprintf(q->why, sizeof q->why, "the ideal: %.140s", env->reason[0] ? env->reason : "not made");
			return false;
		}
	} else if (!tb_ref_ideal(ref, out, q->why, sizeof q->why)) {
		return false;
	}
	if (path[0]) { /* written aside and renamed: a reader never sees half a file; the method first */
		char tmp[TB_PATH_LEN + 32], mpath[TB_PATH_LEN + 8];
		snprintf(tmp, sizeof tmp, "%s.%d.tmp", path, (int)getpid());
		snprintf(mpath, sizeof mpath, "%s.txt", path);
		FILE *mf = fopen(tmp, "w");
		bool ok = mf && fprintf(mf, "%s\n", q->ideal) > 0;
		if (mf && fclose(mf) != 0)
			ok = false;
		if (!ok || rename(tmp, mpath) != 0)
			unlink(tmp);
		else if (cache_write(tmp, out, (size_t)w * (size_t)h * 4))
			rename(tmp, path);
		else
			unlink(tmp);
	}
	return true;
}

/* Per band (from the top), the mean ratio Pmax / Pmin of the covered
 * pixels' first lookup (0 for a band with none). */
static void band_ratios(const tb_ref_target *ref, double *ratio)
{
	int w = ref->width, h = ref->height;
	for (int b = 0; b < TB_ANISO_BANDS; b++) {
		int y0 = b * h / TB_ANISO_BANDS, y1 = (b + 1) * h / TB_ANISO_BANDS, n = 0;
		double sum = 0;
		for (int y = y0; y < y1; y++)
			for (int x = 0; x < w; x++) {
				const tb_ref_pixel *px = &ref->pixels[(size_t)(h - 1 - y) * (size_t)w + (size_t)x];
				if (!px->covered || px->lookups == 0)
					continue;
				const tb_ref_lookup *l = tb_ref_pixel_lookups(ref, px);
				const tb_ref_texture *tex = ref->draw[px->draw].textures[l->unit];
				float d[4];
				tb_ref_lookup_texel_derivs(l, tex ? tex->image[0][0].width : 1,
							   tex ? tex->image[0][0].height : 1, d);
				double p1 = hypot(d[0], d[1]), p2 = hypot(d[2], d[3]);
				double lo = fmin(p1, p2), hi = fmax(p1, p2);
				if (lo > 0 && isfinite(hi)) {
					sum += hi / lo;
					n++;
				}
			}
		ratio[b] = n ? sum / n : 0;
	}
}

int tb__aniso_bands(const float *frame_map, const float *twin_map, const double *ratio, int w, int h,
		    double *band_frame, double *band_twin)
{
	int first = -1;
	for (int b = 0; b < TB_ANISO_BANDS; b++) {
		int y0 = b * h / TB_ANISO_BANDS, y1 = (b + 1) * h / TB_ANISO_BANDS; /* from the top */
		double sf = 0, st = 0;
		for (int y = y0; y < y1; y++) {
			size_t row = (size_t)(h - 1 - y) * (size_t)w;
			for (int x = 0; x < w; x++) {
				sf += frame_map[row + (size_t)x];
				st += twin_map[row + (size_t)x];
			}
		}
		double n = (double)(y1 - y0) * (double)w;
		band_frame[b] = n > 0 ? sf / n : 0;
		band_twin[b] = n > 0 ? st / n : 0;
		if (first < 0 && ratio[b] >= TB_ANISO_MIN_RATIO &&
		    band_frame[b] > band_twin[b] * (1 + TB_ANISO_MARGIN_REL) + TB_ANISO_MARGIN_ABS)
			first = b;
	}
	return first;
}

/* The verdict could not be reached (no ideal, no figures): said in the
 * results (metrics.anisotropy_quality: "pass" null, "skipped" the reason)
 * and in the case's reason, which the reports show, so that a case whose
 * check did not run never reads as a plain PASS. The status stays what
 * the lookup rules made it: they did judge the frame. */
static void aniso_skipped(tb_case_result *r, const char *twin_name, const char *why)
{
	cJSON *o = cJSON_AddObjectToObject(r->metrics, "anisotropy_quality");
	cJSON_AddStringToObject(o, "baseline", twin_name);
	cJSON_AddNullToObject(o, "pass");
	cJSON_AddStringToObject(o, "skipped", why);
	tb__reason_add(r->reason, sizeof r->reason, true, "the anisotropy verdict was not reached: %s", why);
}

/* The verdict on the frame against its isotropic twin. */
static void aniso_verdict(const tb_ref_target *ref, const float *frame_map, const uint8_t *ideal, const uint8_t *twin,
			  const char *twin_name, int w, int h, tb_case_result *r)
{
	char err[TB_QUALITY_ERR_LEN];
	float *twin_map = malloc((size_t)w * (size_t)h * sizeof *twin_map);
	double twin_mean, bf[TB_ANISO_BANDS], bt[TB_ANISO_BANDS];
	if (!twin_map || !tb_quality_flip(ideal, twin, w, h, twin_map, &twin_mean, err, sizeof err)) {
		aniso_skipped(r, twin_name, twin_map ? err : "out of memory for the baseline's FLIP map");
		r->status = tb_status_worse(r->status, TB_STATUS_INTERNAL_ERROR);
		free(twin_map);
		return;
	}
	double ratio[TB_ANISO_BANDS];
	band_ratios(ref, ratio);
	int first = tb__aniso_bands(frame_map, twin_map, ratio, w, h, bf, bt);
	cJSON *o = cJSON_AddObjectToObject(r->metrics, "anisotropy_quality");
	cJSON_AddStringToObject(o, "baseline", twin_name);
	cJSON_AddNumberToObject(o, "baseline_flip_mean", twin_mean);
	cJSON_AddNumberToObject(o, "margin_abs", TB_ANISO_MARGIN_ABS);
	cJSON_AddNumberToObject(o, "margin_rel", TB_ANISO_MARGIN_REL);
	cJSON_AddItemToObject(o, "band_flip", cJSON_CreateDoubleArray(bf, TB_ANISO_BANDS));
	cJSON_AddItemToObject(o, "band_flip_baseline", cJSON_CreateDoubleArray(bt, TB_ANISO_BANDS));
	cJSON_AddItemToObject(o, "band_ratio", cJSON_CreateDoubleArray(ratio, TB_ANISO_BANDS));
	cJSON_AddNumberToObject(o, "min_ratio", TB_ANISO_MIN_RATIO);
	cJSON_AddBoolToObject(o, "pass", first < 0);
	if (first >= 0) {
		int last = first;
		while (last + 1 < TB_ANISO_BANDS && ratio[last + 1] >= TB_ANISO_MIN_RATIO &&
		       bf[last + 1] > bt[last + 1] * (1 + TB_ANISO_MARGIN_REL) + TB_ANISO_MARGIN_ABS)
			last++;
		int wb = first; /* the band furthest behind, for the message */
		for (int b = first; b <= last; b++)
			if (bf[b] - bt[b] > bf[wb] - bt[wb])
				wb = b;
		tb__reason_add(r->reason, sizeof r->reason, true,
			       "anisotropic filtering aliases: worse than %s in rows %d..%d (FLIP %.3f against %.3f)", twin_name, first * h / TB_ANISO_BANDS, (last + 1) * h / TB_ANISO_BANDS - 1,
			 bf[wb], bt[wb]);
		r->status = tb_status_worse(r->status, TB_STATUS_FAIL);
	}
	free(twin_map);
}

void tb__case_figures(const tb_run_config *cfg, const tb_ref_target *ref, void *state, tb_case_env *env,
		      const uint8_t *rendered, const uint8_t *twin, const char *twin_name, int w, int h,
		      tb_case_result *r, uint8_t **ideal, uint8_t **heat)
{
	tb_quality *q = &r->quality;
	memset(q, 0, sizeof *q);
	q->ideal = tb_ref_ideal_method;
	*ideal = *heat = NULL;
	if (cfg->no_quality && !twin) { /* asked for; kept where a verdict needs it (the anisotropy check) */
		snprintf(q->why, sizeof q->why, "not computed (--no-quality)");
		return;
	}
	size_t px = (size_t)w * (size_t)h;
	uint8_t *img = malloc(px * 4), *hm = malloc(px * 4);
	float *map = malloc(px * sizeof *map);
	char err[TB_QUALITY_ERR_LEN];
	double t0 = now_s();
	if (!img || !hm || !map) {
		snprintf(q->why, sizeof q->why, "out of memory for the ideal image");
		goto out;
	}
	if (!ideal_image(cfg, ref, r->c, state, env, img, q))
		goto out;
	double t1 = now_s();
	q->ideal_ms = (t1 - t0) * 1e3;
	if (!tb_quality_psnr(img, rendered, w, h, &q->psnr_db, err, sizeof err) ||
	    !tb_quality_ssim(img, rendered, w, h, &q->ssim, err, sizeof err) ||
	    !tb_quality_flip(img, rendered, w, h, map, &q->flip_mean, err, sizeof err)) {
		snprintf(q->why, sizeof q->why, "%s", err);
		goto out;
	}
	q->has = true;
	q->metrics_ms = (now_s() - t1) * 1e3;
	if (twin)
		aniso_verdict(ref, map, img, twin, twin_name, w, h, r);
	tb_quality_heatmap_rgba8(map, w, h, hm);
	*ideal = img;
	*heat = hm;
	img = hm = NULL;
out:
	if (twin && !q->has) /* the verdict needs the figures: say why it has none */
		aniso_skipped(r, twin_name, q->why);
	free(img);
	free(hm);
	free(map);
}

/* mipmap_manual.c - one user image per mip level, uploaded as given
 * (../shared/SPEC.md: "Manual mipmaps are exact").
 *
 * The source document's rule: level 0 is the named image (--mip-base, by
 * default the shipped TB_ASSET_DIR/mip/brick.tga), level k the same name
 * with k before the extension (brick1.tga, brick2.tga, ...), as many
 * levels as max(width, height) gives (64 -> 7). Each level must have the
 * size max(1, w >> k) x max(1, h >> k). levels=N uploads a partial chain
 * (the texture has N levels, the maximum level N-1).
 *
 * The shipped levels are distinct solid colours and patterns, unlike a box
 * filter of the level above: the floor (techniques/common/floor.c) shows which level is
 * sampled where (LINEAR_MIPMAP_NEAREST, the reference samples the user's
 * levels), and
 * validate reads every level back and compares it exactly with the file,
 * which proves the levels were neither regenerated nor overwritten.
 *
 * Errors, each naming the file: a base image that cannot be loaded is
 * TB_BAD_INPUT (the case FAILs with the loader's reason; no fallback is
 * possible); a level file that is missing, unreadable or of the wrong size
 * makes the case fall back to automatic mipmaps from the base, as the
 * source document asks: metrics "fallback": true and "fallback_reason",
 * status QUALITY_WARNING with that reason (worse if the generated levels
 * fail the mipmap_auto judge, bench/ref/mipgen.h).
 *
 * Negative control: replace_level=K uploads the box filter of level K-1
 * instead of the user's level K; the exact readback check then FAILs.
 * view=clear draws only a clear (the levels are still judged).
 */
#include "bench/scene/scene.h"
#include "techniques/common/floor.h"
#include "bench/io/io.h"
#include "bench/run/inputs.h"
#include "bench/judge/judge.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"

#include <errno.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { FLOOR, CLEAR };

static const tb_option options[] = {
	{ .name = "levels", .def = "0", .case_prefix = "levels", .omit_default = true, .min = 0, .max = TB_MAX_LEVELS,
	  .help = "levels uploaded: 0 = the full chain from max(width, height), else N (a partial chain, "
		  "maximum level N-1)" },
	{ .name = "replace_level", .role = TB_ROLE_CONTROL, .def = "0", .case_prefix = "replace", .omit_default = true, .min = 0,
	  .max = TB_MAX_LEVELS - 1,
	  .help = "negative control: K > 0 uploads the box filter of level K-1 instead of the user's level K, so the "
		  "exact readback check must FAIL (0: off)" },
	{ .name = "view", .def = "floor", .allowed = "floor|clear", .map = TB_MAP(FLOOR, CLEAR), .omit_default = true,
	  .help = "a floor showing which level is sampled where, or only a clear (the levels are still judged)" },
	TB_OPTION_POT,
};

static const char *const cases[] = {
	"levels=0",
	"levels=4",
	NULL,
};

typedef struct state {
	tb_floor floor; /* the floor, or view=clear (techniques/common/floor.h) */
	int width, height, levels, replace;
	char base_path[1024];
	char paths[TB_MAX_LEVELS][1024];
	uint8_t *user[TB_MAX_LEVELS];   /* the user's levels (texture rows) */
	uint8_t *upload[TB_MAX_LEVELS]; /* what is uploaded: user[], or the box of the level above at replace */
	bool fallback;
	char fallback_reason[TB_ERR_LEN];
	uint8_t *box[TB_MAX_LEVELS];  /* fallback: a box chain of the base (the reference without a device) */
	uint8_t *read[TB_MAX_LEVELS]; /* fallback: the generated levels, read back */
} state;

/* the floor first: the technique draws, references and destroys as the floor (tb_floor_state_*) */
_Static_assert(offsetof(state, floor) == 0, "state must begin with its tb_floor");

/* snprintf for messages that may be cut at the buffer's end (long paths). */
static void say(char *out, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void say(char *out, size_t len, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(out, len, fmt, ap);
	va_end(ap);
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	for (int k = 0; k < TB_MAX_LEVELS; k++) {
		if (s->upload[k] != s->user[k])
			free(s->upload[k]);
		free(s->user[k]);
		free(s->read[k]);
	}
	tb_mip_free_chain(s->box, TB_MAX_LEVELS);
	free(s);
}

/* "/a/b/brick.tga" -> "/a/b/brick3.tga"; no extension: "/a/b/brick3". */
static void level_path(const char *base, int k, char *out, size_t outlen)
{
	const char *slash = strrchr(base, '/');
	const char *name = slash ? slash + 1 : base;
	const char *dot = strrchr(name, '.');
	if (!dot || dot == name)
		say(out, outlen, "%s%d", base, k);
	else
		say(out, outlen, "%.*s%d%s", (int)(dot - base), base, k, dot);
}

/* Loads level k into s->user[k]; false with the reason in s->fallback_reason. */
static bool load_level(state *s, int k)
{
	const char *path = s->paths[k];
	int ew = tb_level_size(s->width, k), eh = tb_level_size(s->height, k);
	struct stat st;
	char err[TB_ERR_LEN];
	tb_image img;
	if (stat(path, &st) != 0 && (errno == ENOENT || errno == ENOTDIR)) {
		say(s->fallback_reason, sizeof s->fallback_reason, "level %d file '%s' not found", k, path);
		return false;
	}
	if (!tb_image_load(path, &img, err, sizeof err)) {
		say(s->fallback_reason, sizeof s->fallback_reason, "level %d file '%s' cannot be loaded: %s", k, path,
			 err);
		return false;
	}
	if (img.width != ew || img.height != eh) {
		say(s->fallback_reason, sizeof s->fallback_reason, "level %d '%s' is %dx%d, expected %dx%d", k, path,
			 img.width, img.height, ew, eh);
		tb_image_free(&img);
		return false;
	}
	tb_input_flip_rows(img.rgba, img.width, img.height);
	s->user[k] = img.rgba; /* ownership moves to the state */
	return true;
}

static void record_fallback(const state *s, cJSON *metrics)
{
	cJSON_AddBoolToObject(metrics, "fallback", s->fallback);
	if (s->fallback)
		cJSON_AddStringToObject(metrics, "fallback_reason", s->fallback_reason);
}

/* Options that must fit together whatever the base: a replaced level
 * inside a partial chain (the base's own level count is known in prepare,
 * which the run asks before its first case: tb_technique.inputs). */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	int levels = (int)tb_param_num(p, "levels"), replace = (int)tb_param_num(p, "replace_level");
	if (levels > 0 && replace >= levels) {
		snprintf(err, errlen, "mipmap_manual: replace_level=%d is not a level of levels=%d (expected "
			 "replace_level below levels, 1..%d, or levels=0 for the full chain)", replace, levels,
			 levels - 1);
		return false;
	}
	return true;
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		say(env->reason, sizeof env->reason, "mipmap_manual: out of memory");
		return TB_ERROR;
	}
	const char *base = env->mip_base_path && *env->mip_base_path ? env->mip_base_path : TB_ASSET_DIR "/mip/brick.tga";
	/* room for the level number too: a path cut short would name another file */
	if (strlen(base) + 3 > sizeof s->base_path) {
		say(env->reason, sizeof env->reason,
		    "mipmap_manual: --mip-base '%.200s...' is %zu characters long (expected at most %zu)", base,
		    strlen(base), sizeof s->base_path - 3);
		release(s);
		return TB_BAD_INPUT;
	}
	say(s->base_path, sizeof s->base_path, "%s", base);
	s->replace = (int)tb_param_num(p, "replace_level");
	tb_input in;
	/* pot is allow|require: 1 refuses a base whose sides are not powers of two */
	tb_result r = tb_input_load(s->base_path, tb_param_enum(p, "pot") == 1, &in, env->metrics, env->reason,
				    sizeof env->reason);
	if (r != TB_OK) {
		release(s);
		return r;
	}
	s->width = in.width;
	s->height = in.height;
	s->user[0] = in.rgba; /* ownership moves to the state */
	int full = tb_mip_level_count(s->width, s->height), asked = (int)tb_param_num(p, "levels");
	if (asked > full) {
		say(env->reason, sizeof env->reason, "levels=%d asked, but '%s' (%dx%d) has only %d levels", asked,
			 s->base_path, s->width, s->height, full);
		release(s);
		return TB_BAD_INPUT;
	}
	s->levels = asked > 0 ? asked : full;
	if (s->replace >= s->levels) {
		say(env->reason, sizeof env->reason,
		    "replace_level=%d needs a chain of more than %d levels (this one has %d)", s->replace, s->replace,
		    s->levels);
		release(s);
		return TB_BAD_INPUT;
	}
	for (int k = 0; k < s->levels; k++)
		if (k == 0)
			say(s->paths[0], sizeof s->paths[0], "%s", s->base_path);
		else
			level_path(s->base_path, k, s->paths[k], sizeof s->paths[k]);
	for (int k = 1; k < s->levels && !s->fallback; k++)
		s->fallback = !load_level(s, k);
	record_fallback(s, env->metrics);

	tb_floor_plane(&s->floor, "mipmap_manual", env->width, env->height, 40);
	bool ok = true;
	if (s->fallback) {
		ok = tb_mip_box_chain(s->user[0], s->width, s->height, s->levels, s->box) == s->levels;
		s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->box);
	} else {
		for (int k = 0; k < s->levels; k++)
			s->upload[k] = s->user[k];
		if (s->replace > 0) {
			int k = s->replace;
			size_t bytes = (size_t)tb_level_size(s->width, k) * (size_t)tb_level_size(s->height, k) * 4;
			s->upload[k] = malloc(bytes);
			ok = s->upload[k] != NULL;
			if (ok)
				tb_mip_box_level(&(tb_ref_image){ tb_level_size(s->width, k - 1),
								  tb_level_size(s->height, k - 1), s->user[k - 1] },
						 s->upload[k]);
		}
		s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->user);
	}
	if (!ok) {
		release(s);
		say(env->reason, sizeof env->reason, "mipmap_manual: out of memory");
		return TB_ERROR;
	}
	s->floor.sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = TB_FILTER_LINEAR,
								   .min_filter = TB_FILTER_LINEAR,
								   .mip_filter = TB_MIP_NEAREST });
	s->floor.clear_only = tb_param_enum(p, "view") == CLEAR;
	env->needs = (tb_requirements){ .texture_width = s->width, .texture_height = s->height,
					.texture_name = s->base_path };
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	s->floor.tex = tb_make_texture(dev, &(tb_texture_desc){ .width = s->width, .height = s->height, .levels = s->levels,
							  .label = "mipmap_manual" });
	if (!s->floor.tex.id || !tb_texture_upload(dev, s->floor.tex, 0, 0, s->user[0]))
		return tb_case_device_failure(env, dev, "mipmap_manual texture");
	if (s->fallback) {
		if (!tb_texture_generate_mipmaps(dev, s->floor.tex))
			return tb_case_device_failure(env, dev, "fallback to automatic mipmaps");
		if (!tb_texture_read_levels(dev, s->floor.tex, s->width, s->height, s->levels, s->read))
			return tb_case_device_failure(env, dev, "read back the generated levels");
		s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->read);
	} else {
		for (int k = 1; k < s->levels; k++)
			if (!tb_texture_upload(dev, s->floor.tex, 0, k, s->upload[k]))
				return tb_case_device_failure(env, dev, "upload a user level");
	}
	if (s->floor.clear_only)
		return TB_OK;
	if (!tb_floor_create(&s->floor, dev))
		return tb_case_device_failure(env, dev, "mipmap_manual");
	return TB_OK;
}

/* Fallback: the generated chain judged as mipmap_auto judges it; at best
 * a QUALITY_WARNING, since the user's levels were not used. */
static tb_status validate_fallback(state *s, tb_case_env *env)
{
	char why[TB_ERR_LEN] = "";
	tb_status st = tb_mip_check_generated(s->read, s->user[0], NULL, s->width, s->height, s->levels,
					      env->metrics, why, sizeof why);
	if (st == TB_STATUS_FAIL) {
		say(env->reason, sizeof env->reason, "fell back to automatic mipmaps (%s) and %s", s->fallback_reason,
		    why);
		return TB_STATUS_FAIL;
	}
	say(env->reason, sizeof env->reason, "fell back to automatic mipmaps: %s", s->fallback_reason);
	return TB_STATUS_QUALITY_WARNING;
}

static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	if (s->fallback)
		return validate_fallback(s, env);
	cJSON *levels = cJSON_AddArrayToObject(env->metrics, "levels");
	int bad_level = -1, bad_count = 0, bad_total = 0;
	uint8_t *px = malloc((size_t)s->width * (size_t)s->height * 4);
	if (!px) {
		say(env->reason, sizeof env->reason, "mipmap_manual: out of memory");
		return TB_STATUS_FAIL;
	}
	for (int k = 0; k < s->levels; k++) {
		int w = tb_level_size(s->width, k), h = tb_level_size(s->height, k), diff = 0;
		if (!tb_texture_read(dev, s->floor.tex, 0, k, px)) {
			say(env->reason, sizeof env->reason, "read back level %d: %s", k, tb_device_error(dev));
			free(px);
			return TB_STATUS_FAIL;
		}
		for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
			diff += memcmp(&px[i * 4], &s->user[k][i * 4], 4) != 0;
		cJSON *o = cJSON_CreateObject();
		cJSON_AddNumberToObject(o, "level", k);
		cJSON_AddNumberToObject(o, "width", w);
		cJSON_AddNumberToObject(o, "height", h);
		cJSON_AddStringToObject(o, "file", s->paths[k]);
		cJSON_AddNumberToObject(o, "differing_texels", diff);
		cJSON_AddItemToArray(levels, o);
		if (diff && bad_level < 0)
			bad_level = k, bad_count = diff, bad_total = w * h;
	}
	free(px);
	if (bad_level < 0)
		return TB_STATUS_PASS;
	char note[160] = "";
	if (bad_level == s->replace)
		snprintf(note, sizeof note,
			 " (replace_level=%d: the box filter of level %d was uploaded instead, the negative control)",
			 s->replace, s->replace - 1);
	say(env->reason, sizeof env->reason, "level %d (%dx%d) read back differs from '%s' in %d of %d texels%s",
	    bad_level, tb_level_size(s->width, bad_level), tb_level_size(s->height, bad_level), s->paths[bad_level],
	    bad_count, bad_total, note);
	return TB_STATUS_FAIL;
}

const tb_technique tb_technique_mipmap_manual = {
	.name = "mipmap_manual",
	.family = "manual mipmaps",
	.summary = "user images as mip levels (brick.tga, brick1.tga, ...), read back and compared exactly",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.check = check,
	.inputs = TB_INPUT_MIP_BASE | TB_INPUT_SHIPPED, /* brick.tga without --mip-base */
	.prepare = prepare,
	.create = create,
	.draw = tb_floor_state_draw,
	.reference = tb_floor_state_reference,
	.destroy = tb_floor_state_destroy,
	.release = release,
	.validate = validate,
};

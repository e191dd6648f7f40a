/* filters.c - texture filtering: magnification and minification filters
 * (the six GL min filters), wrap modes, anisotropy and LOD bias.
 *
 * Views:
 *   floor   - a plane receding to the horizon with one tile repeated 20x20:
 *             magnification at the bottom, strong minification and
 *             anisotropy toward the horizon (mip selection and aliasing show).
 *   closeup - a screen-filling quad magnifying a tiny texture whose texels
 *             all differ, with coordinates from -0.25 to 1.25 so every wrap
 *             mode shows on all four sides.
 * Texture content diagnoses one thing at a time: level 0 has a unique
 * colour per texel over a checker, every further level is its own tint (a
 * wrong level, or no mipmaps, changes the colour), uploaded level by level
 * so the GPU and the reference hold the same chain.
 * --texture PATH: level 0 is the user's image (any size; option pot=require
 * refuses non-power-of-two ones) and the other levels its box-filtered
 * chain (bench/ref/mipgen.c), the same on the GPU and in the reference; the
 * floor tiles it, the close-up shows it upright with its aspect ratio kept;
 * option tex is then ignored. The case's metrics name the input.
 * Scene, shaders and their C twins: bench/floor.c (shaders/floor/floor.*).
 * Requires: the render interface only; anisotropy and bias within the
 * device's limits (else NOT_SUPPORTED).
 */
#include "bench/floor.h"
#include "bench/inputs.h"
#include "bench/ref/mipgen.h"
#include "bench/technique.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const tb_option options[] = {
	{ .name = "view", .def = "floor", .allowed = "floor|closeup", .omit_default = true,
	  .help = "floor receding to the horizon, or a magnified close-up" },
	{ .name = "min", .def = "linear_mipmap_linear", .case_prefix = "min_",
	  .allowed = "nearest|linear|nearest_mipmap_nearest|linear_mipmap_nearest|nearest_mipmap_linear|linear_mipmap_linear",
	  .help = "minification filter" },
	{ .name = "mag", .def = "linear", .allowed = "nearest|linear", .case_prefix = "mag_",
	  .help = "magnification filter" },
	{ .name = "wrap", .def = "repeat", .allowed = "repeat|clamp_to_edge|clamp_to_border|mirrored_repeat",
	  .help = "wrap mode on s and t (the border is transparent black)" },
	{ .name = "tex", .def = "pot", .allowed = "pot|npot",
	  .help = "power-of-two (128x128, close-up 8x8) or non-power-of-two (100x60, close-up 7x5) texture; "
		  "ignored with --texture" },
	{ .name = "aniso", .def = "1", .allowed = "1|2|4|8|16", .case_prefix = "aniso", .omit_default = true,
	  .help = "maximum anisotropy" },
	{ .name = "bias", .def = "0", .case_prefix = "bias_", .omit_default = true, .numeric = true, .min = -4,
	  .max = 4, .help = "LOD bias, a number in [-4, 4]" },
	{ .name = "bias_stage", .def = "sampler", .allowed = "sampler|shader", .case_prefix = "in_",
	  .omit_default = true, .help = "where the bias is applied: sampler object or texture() argument" },
	TB_OPTION_POT,
};

static const char *const cases[] = {
	"min=nearest:mag=nearest",
	"min=linear",
	"min=nearest_mipmap_nearest:mag=nearest",
	"min=linear_mipmap_nearest:tex=npot",
	"min=nearest_mipmap_linear",
	"min=linear_mipmap_linear",
	"min=linear_mipmap_linear:tex=npot",
	"min=linear_mipmap_linear:wrap=clamp_to_edge",
	"min=linear_mipmap_linear:wrap=clamp_to_border:tex=npot",
	"min=linear_mipmap_linear:wrap=mirrored_repeat",
	"min=linear_mipmap_linear:aniso=16",
	"min=linear_mipmap_linear:aniso=16:tex=npot",
	"min=linear_mipmap_linear:bias=1.5",
	"min=linear_mipmap_linear:bias=-1.5:bias_stage=shader",
	"view=closeup:min=linear:mag=nearest",
	"view=closeup:min=linear:mag=linear:tex=npot",
	"view=closeup:min=linear:mag=linear:wrap=clamp_to_edge",
	"view=closeup:min=linear:mag=linear:wrap=clamp_to_border",
	"view=closeup:min=linear:mag=nearest:wrap=mirrored_repeat:tex=npot",
	"view=closeup:min=linear:mag=linear:wrap=mirrored_repeat",
	NULL,
};

typedef struct state {
	tb_floor floor; /* the scene: floor or close-up (bench/floor.h) */
	int width, height, levels;
	uint8_t *level_data[TB_MAX_LEVELS];
	tb_ref_texture ref_tex;
	tb_sampler_desc sampler;
	float aniso, bias;
	bool user; /* --texture */
	/* GPU side */
	tb_texture tex;
	tb_sampler smp;
} state;

static tb_filter filter_of(const char *v)
{
	return strcmp(v, "nearest") == 0 ? TB_FILTER_NEAREST : TB_FILTER_LINEAR;
}

static tb_wrap wrap_of(const char *v)
{
	if (strcmp(v, "clamp_to_edge") == 0)
		return TB_WRAP_CLAMP_TO_EDGE;
	if (strcmp(v, "clamp_to_border") == 0)
		return TB_WRAP_CLAMP_TO_BORDER;
	if (strcmp(v, "mirrored_repeat") == 0)
		return TB_WRAP_MIRRORED_REPEAT;
	return TB_WRAP_REPEAT;
}

/* The six GL min filters as (min, mip) pairs. */
static void min_of(const char *v, tb_filter *min, tb_mip_filter *mip)
{
	*min = strncmp(v, "linear", 6) == 0 ? TB_FILTER_LINEAR : TB_FILTER_NEAREST;
	const char *m = strstr(v, "_mipmap_");
	*mip = !m ? TB_MIP_NONE : strcmp(m, "_mipmap_linear") == 0 ? TB_MIP_LINEAR : TB_MIP_NEAREST;
}

/* Level 0: unique colour per texel over an 8-texel checker; level k > 0: its
 * own tint over a 2-texel checker, unlike any filtered version of level 0. */
static void fill_level(uint8_t *px, int w, int h, int level)
{
	static const uint8_t tint[][3] = { { 230, 40, 40 }, { 40, 200, 60 }, { 50, 80, 230 }, { 230, 210, 40 },
					   { 210, 50, 210 }, { 40, 210, 210 }, { 240, 240, 240 }, { 240, 140, 30 } };
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			uint8_t *p = &px[((size_t)j * (size_t)w + (size_t)i) * 4];
			if (level == 0) {
				bool on = ((i / 8) + (j / 8)) & 1;
				p[0] = (uint8_t)(30 + i * 200 / (w > 1 ? w - 1 : 1));
				p[1] = (uint8_t)(30 + j * 200 / (h > 1 ? h - 1 : 1));
				p[2] = on ? 230 : 25;
			} else {
				const uint8_t *c = tint[(level - 1) % 8];
				float k = (((i / 2) + (j / 2)) & 1) ? 1.0f : 0.55f;
				for (int ch = 0; ch < 3; ch++)
					p[ch] = (uint8_t)(c[ch] * k);
			}
			p[3] = 255;
		}
}

static void closeup_level(uint8_t *px, int w, int h, int level)
{
	if (level > 0) {
		fill_level(px, w, h, level);
		return;
	}
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			uint8_t *p = &px[((size_t)j * (size_t)w + (size_t)i) * 4];
			p[0] = (uint8_t)(i * 255 / (w > 1 ? w - 1 : 1));
			p[1] = (uint8_t)(j * 255 / (h > 1 ? h - 1 : 1));
			p[2] = ((i + j) & 1) ? 255 : 0;
			p[3] = 255;
		}
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	for (int i = 0; i < TB_MAX_LEVELS; i++)
		free(s->level_data[i]);
	free(s);
}

/* The built-in chain: sizes from the view and option tex. TB_ERROR: out
 * of memory. */
static tb_result built_texture(state *s, bool closeup, bool npot)
{
	s->width = closeup ? (npot ? 7 : 8) : (npot ? 100 : 128);
	s->height = closeup ? (npot ? 5 : 8) : (npot ? 60 : 128);
	s->levels = tb_texture_desc_defaults(&(tb_texture_desc){ .width = s->width, .height = s->height }).levels;
	for (int k = 0; k < s->levels; k++) {
		int w = tb_level_size(s->width, k), h = tb_level_size(s->height, k);
		s->level_data[k] = malloc((size_t)w * (size_t)h * 4);
		if (!s->level_data[k])
			return TB_ERROR;
		(closeup ? closeup_level : fill_level)(s->level_data[k], w, h, k);
	}
	return TB_OK;
}

/* --texture: the user's image as level 0, its box chain below. The reason
 * is set for TB_BAD_INPUT; TB_ERROR: out of memory. */
static tb_result user_texture(state *s, tb_case_env *env, bool require_pot)
{
	tb_input in;
	tb_result res = tb_input_load(env->texture_path, require_pot, &in, env->metrics, env->reason,
				      sizeof env->reason);
	if (res != TB_OK)
		return res;
	s->width = in.width;
	s->height = in.height;
	s->levels = tb_texture_desc_defaults(&(tb_texture_desc){ .width = s->width, .height = s->height }).levels;
	int n = tb_mip_box_chain(in.rgba, in.width, in.height, s->levels, s->level_data);
	tb_input_free(&in);
	if (n != s->levels) {
		tb_mip_free_chain(s->level_data, n);
		memset(s->level_data, 0, sizeof s->level_data);
		return TB_ERROR;
	}
	return TB_OK;
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	float bias = strtof(tb_param(p, "bias"), NULL); /* checked by the option parser */
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "filters: out of memory");
		return TB_ERROR;
	}
	bool closeup = tb_param_is(p, "view", "closeup"), npot = tb_param_is(p, "tex", "npot");
	s->user = env->texture_path && env->texture_path[0];
	tb_result res = s->user ? user_texture(s, env, tb_param_is(p, "pot", "require"))
				: built_texture(s, closeup, npot);
	if (res != TB_OK) {
		if (res == TB_ERROR)
			snprintf(env->reason, sizeof env->reason, "filters: out of memory");
		release(s);
		return res;
	}
	s->ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->level_data);
	tb_sampler_desc sd = { .mag_filter = filter_of(tb_param(p, "mag")) };
	min_of(tb_param(p, "min"), &sd.min_filter, &sd.mip_filter);
	sd.wrap_s = sd.wrap_t = sd.wrap_r = wrap_of(tb_param(p, "wrap"));
	s->aniso = strtof(tb_param(p, "aniso"), NULL);
	sd.max_anisotropy = s->aniso;
	if (closeup) {
		/* a user image keeps its aspect ratio in pixels on any target */
		float ax = 1, ay = 1;
		float r = ((float)s->width * (float)env->height) / ((float)s->height * (float)env->width);
		if (s->user && r > 1)
			ay = 1 / r;
		else if (s->user && r < 1)
			ax = r;
		tb_floor_closeup(&s->floor, "filters", ax, ay, -0.25f, 1.25f);
	} else {
		tb_floor_plane(&s->floor, "filters", env->width, env->height, 20);
	}
	s->bias = bias;
	if (tb_param_is(p, "bias_stage", "shader"))
		s->floor.u.shader_bias = bias;
	else
		sd.lod_bias = bias;
	s->sampler = tb_sampler_desc_defaults(&sd);
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	const tb_caps *caps = tb_device_caps(dev);
	if (s->aniso > caps->max_anisotropy) {
		snprintf(env->reason, sizeof env->reason, "anisotropy %g asked, the device's maximum is %g", s->aniso,
			 caps->max_anisotropy);
		return TB_NOT_SUPPORTED;
	}
	if (fabsf(s->bias) > caps->max_lod_bias) {
		snprintf(env->reason, sizeof env->reason, "LOD bias %g asked, the device's maximum is %g", s->bias,
			 caps->max_lod_bias);
		return TB_NOT_SUPPORTED;
	}
	bool npot = (s->width & (s->width - 1)) || (s->height & (s->height - 1));
	cJSON *input = cJSON_GetObjectItemCaseSensitive(env->metrics, "input");
	if (s->user && input) /* pot=allow: whether this device takes the user's size */
		cJSON_AddBoolToObject(input, "device_npot", caps->npot);
	if (s->user && (s->width > caps->max_texture_size || s->height > caps->max_texture_size)) {
		snprintf(env->reason, sizeof env->reason, "texture '%s' is %dx%d: the device's maximum is %dx%d",
			 env->texture_path, s->width, s->height, caps->max_texture_size, caps->max_texture_size);
		return TB_NOT_SUPPORTED;
	}
	if (!caps->npot && npot) {
		snprintf(env->reason, sizeof env->reason, "non-power-of-two texture %dx%d: the device has no NPOT support",
			 s->width, s->height);
		return TB_NOT_SUPPORTED;
	}
	s->tex = tb_make_texture(dev, &(tb_texture_desc){ .width = s->width, .height = s->height, .label = "filters" });
	if (!s->tex.id)
		goto fail;
	for (int k = 0; k < s->levels; k++)
		if (!tb_texture_upload(dev, s->tex, 0, k, s->level_data[k]))
			goto fail;
	s->smp = tb_make_sampler(dev, &s->sampler);
	if (!tb_floor_create(&s->floor, dev) || !s->smp.id)
		goto fail;
	return TB_OK;
fail:
	return tb_case_device_failure(env, dev, NULL);
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	return tb_floor_draw(&s->floor, dev, target, s->tex, s->smp, env);
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	return tb_floor_reference(&s->floor, ref, &s->ref_tex, &s->sampler, env);
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_floor_destroy(&s->floor, dev);
	tb_destroy_sampler(dev, s->smp);
	tb_destroy_texture(dev, s->tex);
	s->smp = (tb_sampler){ 0 };
	s->tex = (tb_texture){ 0 };
}

const tb_technique tb_technique_filters = {
	.name = "filters",
	.summary = "magnification/minification filters, wrap modes, anisotropy and LOD bias on a receding floor",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.destroy = destroy,
	.release = release,
};

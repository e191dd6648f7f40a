/* filters.c - texture filtering: magnification and minification filters
 * (the six GL min filters), wrap modes, anisotropy, LOD bias, LOD clamps
 * and base/max level.
 *
 * Views:
 *   floor   - a plane receding to the horizon: magnification at the bottom,
 *             strong minification and anisotropy toward the horizon (mip
 *             selection and aliasing show). Repeating wraps tile it 20x20
 *             with coordinates from -10 to 10 across and -1 to 19 in depth,
 *             so the seams at 0 and negative coordinates are in view (a
 *             texture with a side under 8 texels: 80x80 tiles). The
 *             clamp modes show the texture once, from the bottom of the
 *             picture to a third of the way to the horizon, with its four
 *             edges and coordinates out to -7.5 and 9.7 beyond them: texture
 *             and edge (or border) stay most of the floor.
 *   closeup - a screen-filling quad magnifying a tiny texture whose texels
 *             all differ, with coordinates from -2.25 to 2.25: four and a
 *             half periods of the repeating wraps, negative coordinates
 *             included. CLAMP_TO_EDGE spans -1.75 to 2.75 (the texture in
 *             the middle, its edge texels drawn out 1.75 periods on every
 *             side), CLAMP_TO_BORDER -0.125 to 1.125, so its four edges show
 *             without the border filling the picture.
 * Texture content diagnoses one thing at a time: level 0 has a unique
 * colour per texel over a checker, every further level is its own tint (a
 * wrong level, or no mipmaps, changes the colour), uploaded level by level
 * so the GPU and the reference hold the same chain.
 * --texture PATH: level 0 is the user's image (any size; option pot=require
 * refuses non-power-of-two ones) and the other levels its box-filtered
 * chain (bench/ref/mipgen.c), the same on the GPU and in the reference; the
 * floor tiles it, the close-up shows it upright with its aspect ratio kept;
 * option tex is then ignored. The case's metrics name the input.
 * Sizes (option tex): pot and npot as below, and tiny ones with a side of
 * 1, 2 or 3 texels (1x1, 2x3, 3x1, 1x64), where wrap arithmetic has its
 * edge cases (N = 1 and 2 under modulo and mirroring).
 * Levels: base_level and max_level sample only some levels (the draw's
 * tb_level_range; the reference samples the same levels as a texture of
 * their own); min_lod and max_lod clamp lambda in the sampler.
 * Suites: `cases` is the default suite; `full` the whole matrix (every
 * view, filter pair, wrap mode and size kind; anisotropy 2..16 with the
 * mipmapped filters; biases -4..4 in both stages; LOD clamps; base and
 * max levels; the tiny sizes).
 * Scene, shaders and their C twins: techniques/common/floor.c (shaders/floor/floor.*).
 * Requires: the render interface only; declares its texture's size,
 * anisotropy and bias (env->needs: NOT_SUPPORTED beyond the device's
 * limits).
 */
#include "bench/scene/scene.h"
#include "techniques/common/floor.h"
#include "bench/io/io.h"
#include "bench/run/inputs.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { FLOOR, CLOSEUP, IN_SAMPLER, IN_SHADER, TEX_POT, TEX_NPOT, LEVELS_MARKED, LEVELS_BOX };
#define MIN_FILTER(min, mip) ((min) << 8 | (mip)) /* the six GL min filters as (min, mip) pairs */
#define TEX_SIZE(w, h) ((w) << 16 | (h))          /* the tiny sizes */

static const tb_option options[] = {
	{ .name = "view", .def = "floor", .allowed = "floor|closeup", .map = TB_MAP(FLOOR, CLOSEUP),
	  .omit_default = true, .help = "floor receding to the horizon, or a magnified close-up" },
	{ .name = "min", .role = TB_ROLE_VARIANT, .def = "linear_mipmap_linear", .case_prefix = "min_",
	  .allowed = "nearest|linear|nearest_mipmap_nearest|linear_mipmap_nearest|nearest_mipmap_linear|linear_mipmap_linear",
	  .map = TB_MAP(MIN_FILTER(TB_FILTER_NEAREST, TB_MIP_NONE), MIN_FILTER(TB_FILTER_LINEAR, TB_MIP_NONE),
			MIN_FILTER(TB_FILTER_NEAREST, TB_MIP_NEAREST), MIN_FILTER(TB_FILTER_LINEAR, TB_MIP_NEAREST),
			MIN_FILTER(TB_FILTER_NEAREST, TB_MIP_LINEAR), MIN_FILTER(TB_FILTER_LINEAR, TB_MIP_LINEAR)),
	  .help = "minification filter" },
	{ .name = "mag", .role = TB_ROLE_VARIANT, .def = "linear", .allowed = "nearest|linear", .case_prefix = "mag_",
	  .map = TB_MAP(TB_FILTER_NEAREST, TB_FILTER_LINEAR), .help = "magnification filter" },
	{ .name = "wrap", .def = "repeat", .allowed = "repeat|clamp_to_edge|clamp_to_border|mirrored_repeat",
	  .map = TB_MAP(TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE, TB_WRAP_CLAMP_TO_BORDER, TB_WRAP_MIRRORED_REPEAT),
	  .help = "wrap mode on s and t (the border is transparent black)" },
	{ .name = "tex", .def = "pot", .allowed = "pot|npot|1x1|2x3|3x1|1x64",
	  .map = TB_MAP(TEX_POT, TEX_NPOT, TEX_SIZE(1, 1), TEX_SIZE(2, 3), TEX_SIZE(3, 1), TEX_SIZE(1, 64)),
	  .help = "power-of-two (128x128, close-up 8x8), non-power-of-two (100x60, close-up 7x5) or a tiny "
		  "texture of that size in both views; ignored with --texture" },
	{ .name = "aniso", .role = TB_ROLE_VARIANT, .def = "1", .allowed = "1|2|4|8|16", .case_prefix = "aniso", .omit_default = true,
	  .help = "maximum anisotropy" },
	{ .name = "bias", .role = TB_ROLE_VARIANT, .def = "0", .case_prefix = "bias_", .omit_default = true, .min = -4, .max = 4,
	  .help = "LOD bias, a number in [-4, 4]" },
	{ .name = "bias_stage", .role = TB_ROLE_VARIANT, .def = "sampler", .allowed = "sampler|shader", .map = TB_MAP(IN_SAMPLER, IN_SHADER),
	  .case_prefix = "in_", .omit_default = true,
	  .help = "where the bias is applied: sampler object or texture() argument" },
	{ .name = "min_lod", .role = TB_ROLE_VARIANT, .def = "0", .case_prefix = "minlod_", .omit_default = true, .min = 0, .max = 16,
	  .help = "the sampler's MIN_LOD: lambda's lower clamp, a number in [0, 16]" },
	{ .name = "max_lod", .role = TB_ROLE_VARIANT, .def = "1000", .case_prefix = "maxlod_", .omit_default = true, .min = 0.125f, .max = 1000,
	  .help = "the sampler's MAX_LOD: lambda's upper clamp, a number in [0.125, 1000]" },
	{ .name = "base_level", .role = TB_ROLE_VARIANT, .def = "0", .allowed = "0|1|2|3|4|5|6|7", .case_prefix = "base", .omit_default = true,
	  .help = "the first level sampled (TEXTURE_BASE_LEVEL); it must exist in the texture" },
	{ .name = "max_level", .role = TB_ROLE_VARIANT, .def = "1000", .allowed = "0|1|2|3|4|5|6|7|1000", .case_prefix = "maxlevel",
	  .omit_default = true, .help = "the last level sampled (TEXTURE_MAX_LEVEL), at least base_level; "
					 "1000: the last one" },
	{ .name = "levels", .def = "marked", .allowed = "marked|box", .map = TB_MAP(LEVELS_MARKED, LEVELS_BOX),
	  .case_prefix = "levels_", .omit_default = true,
	  .help = "the built-in chain's levels below 0: marked (each its own colours, so that the verifier tells "
		  "levels apart) or box (2x2 box averages of level 0, as real mipmaps; the quality figures and "
		  "the anisotropy verdict need them); ignored with --texture" },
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
	/* real mipmaps: the quality ladder (no mipmaps, nearest level, trilinear,
	 * anisotropic) and the anisotropy verdict */
	"min=linear:levels=box",
	"min=linear_mipmap_nearest:levels=box",
	"min=linear_mipmap_linear:levels=box",
	"min=linear_mipmap_linear:aniso=16:levels=box",
	NULL,
};

/* The full suite: every combination of each line (bench/run/technique.h). */
static const char *const full[] = {
	/* view x mag x min x wrap x size kind */
	"view=*:mag=*:min=*:wrap=*:tex=pot|npot",
	/* anisotropy with the mipmapped filters, and under the other wraps */
	"min=nearest_mipmap_nearest|linear_mipmap_nearest|nearest_mipmap_linear|linear_mipmap_linear:aniso=2|4|8|16:"
	"tex=pot|npot",
	"min=linear_mipmap_linear:aniso=16:wrap=clamp_to_edge|clamp_to_border|mirrored_repeat",
	/* LOD bias -4..4 in both stages; on the close-up it turns magnification into minification */
	"min=linear_mipmap_linear|nearest_mipmap_nearest:bias=-4|-3|-2|-1|-0.5|0.5|1|2|3|4:bias_stage=*",
	"view=closeup:min=linear_mipmap_linear|nearest_mipmap_linear:bias=3|3.5:bias_stage=*",
	/* MIN_LOD / MAX_LOD; min_lod > 0 also makes a non-mipmapped filter minify everywhere */
	"min=linear_mipmap_linear|nearest_mipmap_nearest|linear_mipmap_nearest:min_lod=0.5|1|2.5",
	"min=linear_mipmap_linear|nearest_mipmap_nearest|nearest_mipmap_linear:max_lod=0.5|1|2.5",
	"min=linear_mipmap_linear:min_lod=1:max_lod=2|1:tex=pot|npot",
	"min=linear_mipmap_linear:bias=2:max_lod=2.5",
	"min=linear|nearest:mag=nearest|linear:min_lod=1",
	/* base and max level */
	"min=linear_mipmap_linear|nearest_mipmap_nearest|linear:base_level=1|3:tex=pot|npot",
	"min=linear_mipmap_linear|nearest_mipmap_nearest|nearest_mipmap_linear:max_level=0|2|4",
	"min=linear_mipmap_linear|linear_mipmap_nearest:base_level=2:max_level=4|2",
	"min=linear_mipmap_linear:base_level=2:max_level=5:min_lod=1:bias=-1",
	"view=closeup:mag=*:min=linear:base_level=1:tex=pot|npot",
	/* sizes with a side of 1, 2 and 3 texels: the close-up magnifies, the floor also minifies */
	"view=closeup:mag=*:min=linear:wrap=*:tex=2x3|3x1|1x64",
	"mag=nearest:min=nearest_mipmap_nearest:wrap=*:tex=2x3|3x1|1x64",
	"mag=linear:min=linear_mipmap_linear:wrap=*:tex=2x3|3x1|1x64",
	/* 1x1: only the border tells one texel from a flat colour */
	"view=*:mag=linear:min=linear|linear_mipmap_linear:wrap=clamp_to_border:tex=1x1",
	NULL,
};

/* The decision suite (docs/choosing.md): the floor with real mipmaps. */
static const char *const choose[] = {
	"levels=box:min=nearest|linear|nearest_mipmap_nearest|linear_mipmap_nearest|nearest_mipmap_linear|"
	"linear_mipmap_linear",
	"levels=box:min=linear_mipmap_linear:aniso=2|4|8|16", "levels=box:min=linear_mipmap_linear:bias=-1|1", NULL,
};

typedef struct state {
	tb_floor floor; /* the scene: floor or close-up (techniques/common/floor.h); floor.levels from base/max_level */
	int width, height, levels;
	uint8_t *level_data[TB_MAX_LEVELS];
	bool user; /* --texture */
} state;

/* the floor first: the technique draws, references and destroys as the floor (tb_floor_state_*) */
_Static_assert(offsetof(state, floor) == 0, "state must begin with its tb_floor");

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

/* Close-up levels: every texel of a level differs (a red ramp across, a
 * green one up, a blue checker; a side of 1 takes a constant instead of the
 * ramp); level k > 0 is that pattern averaged with its own tint, so it
 * differs from level 0 and from any filtered version of it, and a level
 * sampled magnified (base_level, a bias) still shows every texel. */
static void closeup_level(uint8_t *px, int w, int h, int level)
{
	if (level > 0)
		fill_level(px, w, h, level);
	for (int j = 0; j < h; j++)
		for (int i = 0; i < w; i++) {
			uint8_t *p = &px[((size_t)j * (size_t)w + (size_t)i) * 4];
			int c[3] = { w > 1 ? i * 255 / (w - 1) : 200, h > 1 ? j * 255 / (h - 1) : 120,
				     ((i + j) & 1) ? 255 : 0 };
			for (int ch = 0; ch < 3; ch++)
				p[ch] = (uint8_t)(level > 0 ? (p[ch] + c[ch]) / 2 : c[ch]);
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

/* The built-in texture's size for the view and option tex. */
static void built_size(const tb_params *p, int *w, int *h)
{
	bool closeup = tb_param_enum(p, "view") == CLOSEUP;
	int tex = tb_param_enum(p, "tex");
	if (tex == TEX_POT)
		*w = *h = closeup ? 8 : 128;
	else if (tex == TEX_NPOT)
		*w = closeup ? 7 : 100, *h = closeup ? 5 : 60;
	else
		*w = tex >> 16, *h = tex & 0xffff;
}

/* The level range of options base_level and max_level for a chain of
 * `levels` (max_level past the last level means the last, as in GL). */
static tb_level_range level_range(const tb_params *p, int levels)
{
	int base = (int)tb_param_num(p, "base_level"), top = (int)tb_param_num(p, "max_level");
	if (top > levels - 1)
		top = levels - 1;
	return (tb_level_range){ .base = base, .count = base == 0 && top == levels - 1 ? 0 : top - base + 1 };
}

/* Options that must fit together: levels that the built-in texture has,
 * and LOD clamps in order. */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	int w, h, base = (int)tb_param_num(p, "base_level"), top = (int)tb_param_num(p, "max_level");
	built_size(p, &w, &h);
	int levels = tb_mip_level_count(w, h);
	double min_lod = tb_param_num(p, "min_lod"), max_lod = tb_param_num(p, "max_lod");
	if (base > levels - 1) {
		snprintf(err, errlen, "filters: base_level %d, the %s %dx%d texture has levels 0..%d", base,
			 tb_param_text(p, "view"), w, h, levels - 1);
		return false;
	}
	if (top < base) {
		snprintf(err, errlen, "filters: max_level %d is below base_level %d (expected max_level >= base_level)",
			 top, base);
		return false;
	}
	if (min_lod > max_lod) {
		snprintf(err, errlen, "filters: min_lod %g is above max_lod %g (expected min_lod <= max_lod)", min_lod,
			 max_lod);
		return false;
	}
	if (tb_param_given(p, "bias_stage") && tb_param_num(p, "bias") == 0) {
		snprintf(err, errlen, "filters: bias_stage=%s says where the LOD bias goes, and bias is 0 (expected "
			 "a bias as well, e.g. bias=1.5:bias_stage=%s, or no bias_stage)", tb_param_text(p, "bias_stage"),
			 tb_param_text(p, "bias_stage"));
		return false;
	}
	return true;
}

/* base as level 0 and its box chain below it, into s->level_data (s->width,
 * height and levels already set). TB_ERROR: out of memory, nothing kept. */
static tb_result box_levels(state *s, const uint8_t *base)
{
	int n = tb_mip_box_chain(base, s->width, s->height, s->levels, s->level_data);
	if (n == s->levels)
		return TB_OK;
	tb_mip_free_chain(s->level_data, n);
	memset(s->level_data, 0, sizeof s->level_data);
	return TB_ERROR;
}

/* The built-in chain for the view and option tex. TB_ERROR: out of
 * memory. */
static tb_result built_texture(state *s, const tb_params *p)
{
	bool closeup = tb_param_enum(p, "view") == CLOSEUP;
	built_size(p, &s->width, &s->height);
	s->levels = tb_mip_level_count(s->width, s->height);
	if (tb_param_enum(p, "levels") == LEVELS_BOX) {
		uint8_t *base = malloc((size_t)s->width * (size_t)s->height * 4);
		if (!base)
			return TB_ERROR;
		(closeup ? closeup_level : fill_level)(base, s->width, s->height, 0);
		tb_result res = box_levels(s, base);
		free(base);
		return res;
	}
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
	s->levels = tb_mip_level_count(s->width, s->height);
	res = box_levels(s, in.rgba);
	tb_input_free(&in);
	return res;
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	float bias = (float)tb_param_num(p, "bias");
	int base = (int)tb_param_num(p, "base_level");
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "filters: out of memory");
		return TB_ERROR;
	}
	bool closeup = tb_param_enum(p, "view") == CLOSEUP;
	s->user = env->texture_path && env->texture_path[0];
	/* pot is allow|require: 1 refuses a user image whose sides are not powers of two */
	tb_result res = s->user ? user_texture(s, env, tb_param_enum(p, "pot") == 1) : built_texture(s, p);
	if (res == TB_OK && s->user && base > s->levels - 1) {
		snprintf(env->reason, sizeof env->reason,
			 "filters: base_level %d, texture '%s' (%dx%d) has levels 0..%d", base, env->texture_path,
			 s->width, s->height, s->levels - 1);
		res = TB_BAD_INPUT;
	}
	if (res != TB_OK) {
		if (res == TB_ERROR)
			snprintf(env->reason, sizeof env->reason, "filters: out of memory");
		release(s);
		return res;
	}
	int min = tb_param_enum(p, "min");
	tb_wrap wrap = tb_param_enum(p, "wrap");
	/* max_lod is at least 0.125: never the "0 = default" */
	tb_sampler_desc sd = { .mag_filter = tb_param_enum(p, "mag"), .min_filter = min >> 8,
			       .mip_filter = min & 0xff, .wrap_s = wrap, .wrap_t = wrap, .wrap_r = wrap,
			       .max_anisotropy = (float)tb_param_num(p, "aniso"),
			       .min_lod = (float)tb_param_num(p, "min_lod"),
			       .max_lod = (float)tb_param_num(p, "max_lod") };
	bool clamp = wrap == TB_WRAP_CLAMP_TO_EDGE || wrap == TB_WRAP_CLAMP_TO_BORDER;
	if (closeup) {
		/* a user image keeps its aspect ratio in pixels on any target */
		float ax = 1, ay = 1;
		float r = ((float)s->width * (float)env->height) / ((float)s->height * (float)env->width);
		if (s->user && r > 1)
			ay = 1 / r;
		else if (s->user && r < 1)
			ax = r;
		if (sd.wrap_s == TB_WRAP_CLAMP_TO_BORDER)
			tb_floor_closeup(&s->floor, "filters", ax, ay, -0.125f, 1.125f);
		else if (clamp) /* the texture in the middle, 1.75 of edge on each side */
			tb_floor_closeup(&s->floor, "filters", ax, ay, -1.75f, 2.75f);
		else
			tb_floor_closeup(&s->floor, "filters", ax, ay, -2.25f, 2.25f);
	} else if (clamp) {
		/* s = 0.5 + 0.2 x, t = 0.125 (-z) - 0.27: t = 0 a little above the bottom of the picture */
		tb_floor_plane_window(&s->floor, "filters", env->width, env->height, (float[2]){ -7.5f, -0.27f },
				      (float[2]){ 8.5f, 9.73f });
	} else if (s->width < 8 || s->height < 8) {
		/* a tiny texture tiles once per unit, so the near floor shows several texels */
		tb_floor_plane_window(&s->floor, "filters", env->width, env->height, (float[2]){ -40, -1 },
				      (float[2]){ 40, 79 });
	} else {
		tb_floor_plane_window(&s->floor, "filters", env->width, env->height, (float[2]){ -10, -1 },
				      (float[2]){ 10, 19 });
	}
	s->floor.levels = level_range(p, s->levels);
	s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->level_data);
	if (tb_param_enum(p, "bias_stage") == IN_SHADER)
		s->floor.u.shader_bias = bias;
	else
		sd.lod_bias = bias;
	s->floor.sampler = tb_sampler_desc_defaults(&sd);
	env->needs = (tb_requirements){ .texture_width = s->width, .texture_height = s->height,
					.texture_name = s->user ? env->texture_path : NULL,
					.anisotropy = sd.max_anisotropy, .lod_bias = bias };
	/* anisotropy on the floor: the frame again with the isotropic twin of
	 * the sampler, the baseline of the anisotropy quality verdict; only
	 * where the levels are filtered versions of level 0 (a marked chain is
	 * meant to be unlike it) */
	if (sd.max_anisotropy > 1 && !closeup && (s->user || tb_param_enum(p, "levels") == LEVELS_BOX))
		env->image_count = 1;
	cJSON *input = cJSON_GetObjectItemCaseSensitive(env->metrics, "input");
	if (input && env->caps) /* pot=allow: whether this device takes the user's size */
		cJSON_AddBoolToObject(input, "device_npot", env->caps->npot);
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	s->floor.tex = tb_make_texture(dev, &(tb_texture_desc){ .width = s->width, .height = s->height, .label = "filters" });
	if (!s->floor.tex.id)
		goto fail;
	for (int k = 0; k < s->levels; k++)
		if (!tb_texture_upload(dev, s->floor.tex, 0, k, s->level_data[k]))
			goto fail;
	if (!tb_floor_create(&s->floor, dev))
		goto fail;
	return TB_OK;
fail:
	return tb_case_device_failure(env, dev, NULL);
}

static tb_result image(void *sp, tb_device *dev, int index, tb_case_image *out, tb_case_env *env)
{
	(void)index; /* one: the isotropic twin */
	return tb_floor_isotropic_image(sp, dev, out, env);
}

const tb_technique tb_technique_filters = {
	.name = "filters",
	.family = "filtering",
	.summary = "magnification/minification filters, wrap modes, anisotropy and LOD bias on a receding floor",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.choose_cases = choose,
	.check = check,
	.inputs = TB_INPUT_TEXTURE,
	.prepare = prepare,
	.create = create,
	.draw = tb_floor_state_draw,
	.reference = tb_floor_state_reference,
	.destroy = tb_floor_state_destroy,
	.release = release,
	.image = image,
};

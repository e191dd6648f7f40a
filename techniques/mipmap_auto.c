/* mipmap_auto.c - mipmaps built by the API (glGenerateMipmap on GL, a chain
 * of linear blits on Vulkan, a box filter on the null backend), judged
 * level by level (../shared/SPEC.md, "Automatic mipmaps").
 *
 * create uploads level 0 only, generates the chain (NOT_SUPPORTED where the
 * device cannot: Vulkan without linear blits for RGBA8) and reads every
 * level back; the harness times the generation (timed_op). The drawn image
 * is a trilinear floor
 * receding to the horizon (techniques/common/floor.c); its reference samples the levels
 * read back, so the image verdict judges sampling while validate judges
 * generation:
 * level 0 must be unchanged (exact), level n is judged against the level
 * n-1 read back with tb_mip_judge_chain (box or bilinear: PASS; inside the
 * bounds: QUALITY_WARNING; outside: FAIL; bench/ref/mipgen.h has the rule).
 * Without a device (`texbench golden`) the reference is a box chain.
 *
 * Content: stripes - red stripes of period 8 across s, green ones across t
 * (4 texels dark, 4 bright), blue a ramp: a generator that picks instead
 * of filtering keeps full-contrast stripes at level 3, where any filter
 * gives a flat colour. photo - smooth ramps, broad waves and noise, like a
 * photograph. Sizes include 200x120 and 61x37, whose levels have odd
 * dimensions (25x15, 61x37 -> 30x18 -> 15x9 -> 7x4 ...).
 *
 * Metrics: "level0_unchanged"; "levels": per generated level its size,
 * verdict, texel counts off box / bilinear / out of bounds, max_error
 * (0..255, against the better of box and bilinear) and PSNR (dB, RGB)
 * against a lanczos3 downsample of level 0 made with OpenImageIO
 * (psnr_vs_lanczos3), next to the PSNR a box chain gets
 * (psnr_box_vs_lanczos3).
 * Timed operations ("ops" in the results, each generation inside an
 * otherwise empty frame, MB/s from the bytes of the whole chain):
 * "generate", the case's own texture; with cost=on "sweep_NxN" for the
 * square sizes 256 to 4096 within the device's limit (metric
 * "sweep_skipped" lists those beyond it).
 * view=clear draws nothing but a clear (the image always passes: the case
 * judges generation alone, e.g. on the null backend, which draws nothing).
 */
#include "bench/scene/scene.h"
#include "techniques/common/floor.h"
#include "bench/judge/judge.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { STRIPES, PHOTO, FLOOR, CLEAR };
#define SIZE(w, h) ((w) << 16 | (h))

static const tb_option options[] = {
	{ .name = "size", .def = "256", .allowed = "64|256|1024|200x120|61x37",
	  .map = TB_MAP(SIZE(64, 64), SIZE(256, 256), SIZE(1024, 1024), SIZE(200, 120), SIZE(61, 37)),
	  .help = "level 0 size: square powers of two, or non-power-of-two sizes with odd dimensions at some level" },
	{ .name = "content", .def = "stripes", .allowed = "stripes|photo", .map = TB_MAP(STRIPES, PHOTO),
	  .help = "stripes of period 8 (exposes a generator that picks instead of filtering), or photo-like "
		  "ramps and noise" },
	{ .name = "cost", .role = TB_ROLE_CONTROL, .def = "off", .allowed = "off|on", .map = TB_MAP(false, true), .case_prefix = "cost_",
	  .omit_default = true,
	  .help = "also time the generation of square chains 256 to 4096 (the cost sweep; seconds on software "
		  "renderers)" },
	{ .name = "view", .def = "floor", .allowed = "floor|clear", .map = TB_MAP(FLOOR, CLEAR), .omit_default = true,
	  .help = "a trilinear floor sampling the generated chain, or only a clear (generation judged alone)" },
};

static const char *const cases[] = {
	"size=256:content=stripes:cost=on",
	"size=200x120:content=stripes",
	"size=256:content=photo",
	"size=61x37:content=photo",
	NULL,
};

#define SWEEP_MIN 256
#define SWEEP_MAX 4096
#define SWEEPS 5 /* 256, 512, 1024, 2048, 4096 */

typedef struct state {
	tb_floor floor; /* the trilinear floor, or view=clear (techniques/common/floor.h) */
	bool stripes, cost;
	int width, height, levels;
	uint8_t *box[TB_MAX_LEVELS];  /* a box chain of level 0 (box[0] is level 0 as uploaded) */
	uint8_t *read[TB_MAX_LEVELS]; /* the device's levels, read back */
	/* GPU side */
	tb_texture sweep[SWEEPS]; /* timed operation k > 0 generates sweep[k - 1] */
} state;

/* the floor first: the technique draws, references and destroys as the floor (tb_floor_state_*) */
_Static_assert(offsetof(state, floor) == 0, "state must begin with its tb_floor");

static uint8_t clamp8(int v)
{
	return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
}

/* A triangle wave in [-64, 64] of period p texels. */
static int tri(int x, int p)
{
	int k = ((x % p) + p) % p;
	return (k < p / 2 ? k : p - k) * 256 / p - 64;
}

static void fill(uint8_t *px, int w, int h, bool stripes)
{
	uint32_t seed = 12345u;
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			uint8_t *p = &px[((size_t)y * (size_t)w + (size_t)x) * 4];
			if (stripes) {
				p[0] = ((x / 4) & 1) ? 230 : 20;
				p[1] = ((y / 4) & 1) ? 220 : 30;
				p[2] = (uint8_t)(30 + (x + y) * 200 / (w + h > 2 ? w + h - 2 : 1));
			} else {
				int n[3];
				for (int c = 0; c < 3; c++) {
					seed = seed * 1664525u + 1013904223u;
					n[c] = (int)((seed >> 24) % 41) - 20;
				}
				p[0] = clamp8(40 + x * 170 / w + tri(x + 2 * y, w > 8 ? w / 3 : 3) / 3 + n[0]);
				p[1] = clamp8(210 - y * 150 / h + tri(3 * x - y, h > 8 ? h / 2 : 3) / 4 + n[1]);
				p[2] = clamp8(128 + tri(x, w > 4 ? w : 4) + tri(y, h > 4 ? h : 4) / 2 + n[2]);
			}
			p[3] = 255;
		}
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_mip_free_chain(s->box, TB_MAX_LEVELS);
	for (int k = 0; k < TB_MAX_LEVELS; k++)
		free(s->read[k]);
	free(s);
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "mipmap_auto: out of memory");
		return TB_ERROR;
	}
	int size = tb_param_enum(p, "size");
	s->width = size >> 16;
	s->height = size & 0xffff;
	s->stripes = tb_param_enum(p, "content") == STRIPES;
	s->cost = tb_param_enum(p, "cost");
	s->levels = tb_mip_level_count(s->width, s->height);
	uint8_t *base = malloc((size_t)s->width * (size_t)s->height * 4);
	bool ok = base != NULL;
	if (ok) {
		fill(base, s->width, s->height, s->stripes);
		ok = tb_mip_box_chain(base, s->width, s->height, 0, s->box) == s->levels;
	}
	free(base);
	if (!ok) {
		release(s);
		snprintf(env->reason, sizeof env->reason, "mipmap_auto: out of memory");
		return TB_ERROR;
	}
	tb_floor_plane(&s->floor, "mipmap_auto", env->width, env->height, 20);
	s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->box);
	s->floor.sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = TB_FILTER_LINEAR,
								   .min_filter = TB_FILTER_LINEAR,
								   .mip_filter = TB_MIP_LINEAR });
	s->floor.clear_only = tb_param_enum(p, "view") == CLEAR;
	env->needs = (tb_requirements){ .texture_width = s->width, .texture_height = s->height };
	*out = s;
	return TB_OK;
}

static size_t chain_bytes(int w, int h)
{
	size_t b = 0;
	for (int k = 0; k < tb_mip_level_count(w, h); k++)
		b += (size_t)tb_level_size(w, k) * (size_t)tb_level_size(h, k) * 4;
	return b;
}

/* The cost sweep: square textures 256 to 4096 within the device's limit,
 * level 0 uploaded, each a timed operation; the larger ones are listed in
 * the metric "sweep_skipped". */
static tb_result sweep(state *s, tb_device *dev, tb_case_env *env)
{
	int max = tb_device_caps(dev)->max_texture_size;
	cJSON *skipped = cJSON_AddArrayToObject(env->metrics, "sweep_skipped");
	for (int k = 0, n = SWEEP_MIN; n <= SWEEP_MAX; k++, n *= 2) {
		char name[32];
		snprintf(name, sizeof name, "%dx%d", n, n);
		if (n > max) {
			cJSON_AddItemToArray(skipped, cJSON_CreateString(name));
			continue;
		}
		uint8_t *px = malloc((size_t)n * (size_t)n * 4);
		if (!px) {
			snprintf(env->reason, sizeof env->reason, "mipmap_auto: out of memory for a %s level", name);
			return TB_ERROR;
		}
		fill(px, n, n, true);
		s->sweep[k] = tb_make_texture(dev,
					      &(tb_texture_desc){ .width = n, .height = n, .label = "mipmap_cost" });
		bool ok = s->sweep[k].id && tb_texture_upload(dev, s->sweep[k], 0, 0, px);
		free(px);
		if (!ok)
			return tb_case_device_failure(env, dev, "cost sweep");
		snprintf(name, sizeof name, "sweep_%dx%d", n, n);
		if (!tb_case_add_op(env, name, (double)chain_bytes(n, n)))
			return TB_ERROR;
	}
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	s->floor.tex = tb_make_texture(dev,
				 &(tb_texture_desc){ .width = s->width, .height = s->height, .label = "mipmap_auto" });
	if (!s->floor.tex.id || !tb_texture_upload(dev, s->floor.tex, 0, 0, s->box[0]))
		return tb_case_device_failure(env, dev, "mipmap_auto texture");
	if (!tb_texture_generate_mipmaps(dev, s->floor.tex))
		return tb_case_device_failure(env, dev, "generate mipmaps");
	if (!tb_texture_read_levels(dev, s->floor.tex, s->width, s->height, s->levels, s->read))
		return tb_case_device_failure(env, dev, "read back the generated levels");
	s->floor.ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->read);
	if (!tb_case_add_op(env, "generate", (double)chain_bytes(s->width, s->height)))
		return TB_ERROR;
	tb_result r;
	if (s->cost && (r = sweep(s, dev, env)) != TB_OK)
		return r;
	if (s->floor.clear_only)
		return TB_OK;
	if (!tb_floor_create(&s->floor, dev))
		return tb_case_device_failure(env, dev, "mipmap_auto");
	return TB_OK;
}

/* Timed operation 0 regenerates the case's chain, k > 0 sweep texture k - 1. */
static tb_result timed_op(void *sp, tb_device *dev, int index, tb_case_env *env)
{
	state *s = sp;
	if (!tb_texture_generate_mipmaps(dev, index == 0 ? s->floor.tex : s->sweep[index - 1]))
		return tb_case_device_failure(env, dev, "generate mipmaps");
	return TB_OK;
}

static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	(void)dev;
	/* validate runs only after create succeeded: every level was read back. */
	return tb_mip_check_generated(s->read, s->box[0], s->box, s->width, s->height, s->levels, env->metrics,
				      env->reason, sizeof env->reason);
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_floor_destroy(&s->floor, dev);
	for (int k = 0; k < SWEEPS; k++)
		tb_destroy_texture(dev, s->sweep[k]);
	memset(s->sweep, 0, sizeof s->sweep);
}

const tb_technique tb_technique_mipmap_auto = {
	.name = "mipmap_auto",
	.family = "automatic mipmaps",
	.summary = "mipmaps generated by the API, judged level by level, with generation cost and PSNR",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.prepare = prepare,
	.create = create,
	.draw = tb_floor_state_draw,
	.reference = tb_floor_state_reference,
	.timed_op = timed_op,
	.destroy = destroy,
	.release = release,
	.validate = validate,
};

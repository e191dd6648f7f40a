/* mipmap_auto.c - mipmaps built by the API (glGenerateMipmap on GL, a chain
 * of linear blits on Vulkan, a box filter on the null backend), judged
 * level by level (../shared/SPEC.md, "Automatic mipmaps").
 *
 * create uploads level 0 only, generates the chain (NOT_SUPPORTED where the
 * device cannot: Vulkan without linear blits for RGBA8), reads every level
 * back and times the generation. The drawn image is a trilinear floor
 * receding to the horizon (bench/floor.c); its reference samples the levels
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
 * (psnr_box_vs_lanczos3); "generation": per size the median CPU wall time
 * of generate inside an otherwise empty frame (frame_end finishes), the
 * GPU time where the device has a trusted timer, and the throughput (bytes
 * of the whole chain / time, MB = 10^6 bytes). cost=on adds square sizes
 * 256 to 4096 (those within the device's limit; "sweep": true) to the
 * case's own size.
 * view=clear draws nothing but a clear (the image always passes: the case
 * judges generation alone, e.g. on the null backend, which draws nothing).
 */
#include "bench/floor.h"
#include "bench/mipcheck.h"
#include "bench/ref/mipgen.h"
#include "bench/technique.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const tb_option options[] = {
	{ .name = "size", .def = "256", .allowed = "64|256|1024|200x120|61x37",
	  .help = "level 0 size: square powers of two, or non-power-of-two sizes with odd dimensions at some level" },
	{ .name = "content", .def = "stripes", .allowed = "stripes|photo",
	  .help = "stripes of period 8 (exposes a generator that picks instead of filtering), or photo-like "
		  "ramps and noise" },
	{ .name = "cost", .def = "off", .allowed = "off|on", .case_prefix = "cost_", .omit_default = true,
	  .help = "also time the generation of square chains 256 to 4096 (the cost sweep; seconds on software "
		  "renderers)" },
	{ .name = "view", .def = "floor", .allowed = "floor|clear", .omit_default = true,
	  .help = "a trilinear floor sampling the generated chain, or only a clear (generation judged alone)" },
};

static const char *const cases[] = {
	"size=256:content=stripes:cost=on",
	"size=200x120:content=stripes",
	"size=256:content=photo",
	"size=61x37:content=photo",
	NULL,
};

#define REPS_SMALL 5 /* generation timings per size up to 1024 */
#define REPS_LARGE 3 /* above */
#define SWEEP_MIN 256
#define SWEEP_MAX 4096

typedef struct state {
	tb_floor floor; /* the trilinear floor, or view=clear (bench/floor.h) */
	bool stripes, cost;
	int width, height, levels;
	uint8_t *box[TB_MAX_LEVELS];  /* a box chain of level 0 (box[0] is level 0 as uploaded) */
	uint8_t *read[TB_MAX_LEVELS]; /* the device's levels, read back */
	tb_ref_texture ref_tex;
	tb_sampler_desc sampler;
	cJSON *generation; /* timings, moved into the metrics by validate */
	/* GPU side */
	tb_texture tex;
	tb_sampler smp;
} state;

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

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
	cJSON_Delete(s->generation);
	free(s);
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "mipmap_auto: out of memory");
		return TB_ERROR;
	}
	const char *size = tb_param(p, "size");
	if (sscanf(size, "%dx%d", &s->width, &s->height) != 2)
		s->width = s->height = atoi(size);
	s->stripes = tb_param_is(p, "content", "stripes");
	s->cost = tb_param_is(p, "cost", "on");
	s->levels = tb_mip_level_count(s->width, s->height);
	uint8_t *base = malloc((size_t)s->width * (size_t)s->height * 4);
	s->generation = cJSON_CreateArray();
	bool ok = base && s->generation;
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
	s->ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->box);
	s->sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = TB_FILTER_LINEAR,
								   .min_filter = TB_FILTER_LINEAR,
								   .mip_filter = TB_MIP_LINEAR });
	tb_floor_plane(&s->floor, "mipmap_auto", env->width, env->height, 20);
	s->floor.clear_only = tb_param_is(p, "view", "clear");
	*out = s;
	return TB_OK;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp_double);
	return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

static size_t chain_bytes(int w, int h)
{
	size_t b = 0;
	for (int k = 0; k < tb_mip_level_count(w, h); k++)
		b += (size_t)tb_level_size(w, k) * (size_t)tb_level_size(h, k) * 4;
	return b;
}

/* Generates tex's chain reps times, each inside an otherwise empty frame
 * (frame_end waits for completion); appends {size, ...} to s->generation. */
static tb_result time_generation(state *s, tb_device *dev, tb_texture tex, int w, int h, int reps, bool in_sweep,
				 tb_case_env *env)
{
	double cpu[REPS_SMALL], gpu[REPS_SMALL];
	int ngpu = 0;
	for (int r = 0; r < reps; r++) {
		double g = -1, t0 = now_ms();
		if (!tb_frame_begin(dev) || !tb_texture_generate_mipmaps(dev, tex) || !tb_frame_end(dev, &g))
			return tb_case_device_failure(env, dev, "generate mipmaps");
		cpu[r] = now_ms() - t0;
		if (g >= 0)
			gpu[ngpu++] = g;
	}
	double ms = median(cpu, reps);
	size_t bytes = chain_bytes(w, h);
	char size[32];
	snprintf(size, sizeof size, "%dx%d", w, h);
	cJSON *o = cJSON_CreateObject();
	cJSON_AddStringToObject(o, "size", size);
	cJSON_AddBoolToObject(o, "sweep", in_sweep);
	cJSON_AddNumberToObject(o, "width", w);
	cJSON_AddNumberToObject(o, "height", h);
	cJSON_AddNumberToObject(o, "levels", tb_mip_level_count(w, h));
	cJSON_AddNumberToObject(o, "chain_bytes", (double)bytes);
	cJSON_AddNumberToObject(o, "repetitions", reps);
	cJSON_AddNumberToObject(o, "ms", ms);
	if (ngpu == reps)
		cJSON_AddNumberToObject(o, "gpu_ms", median(gpu, ngpu));
	else
		cJSON_AddNullToObject(o, "gpu_ms");
	cJSON_AddNumberToObject(o, "mb_per_s", ms > 0 ? (double)bytes / 1e6 / (ms / 1e3) : 0);
	cJSON_AddItemToArray(s->generation, o);
	return TB_OK;
}

/* The cost sweep: square chains 256 to 4096 within the device's limit. */
static tb_result sweep(state *s, tb_device *dev, tb_case_env *env)
{
	int max = tb_device_caps(dev)->max_texture_size;
	for (int n = SWEEP_MIN; n <= SWEEP_MAX; n *= 2) {
		if (n > max) {
			cJSON *o = cJSON_CreateObject();
			char size[32];
			snprintf(size, sizeof size, "%dx%d", n, n);
			cJSON_AddStringToObject(o, "size", size);
			cJSON_AddBoolToObject(o, "sweep", true);
			cJSON_AddStringToObject(o, "skipped", "larger than the device's maximum texture size");
			cJSON_AddItemToArray(s->generation, o);
			continue;
		}
		uint8_t *px = malloc((size_t)n * (size_t)n * 4);
		if (!px) {
			snprintf(env->reason, sizeof env->reason, "mipmap_auto: out of memory for a %dx%d level", n, n);
			return TB_ERROR;
		}
		fill(px, n, n, true);
		tb_texture t =
			tb_make_texture(dev, &(tb_texture_desc){ .width = n, .height = n, .label = "mipmap_cost" });
		tb_result r = TB_OK;
		if (!t.id || !tb_texture_upload(dev, t, 0, 0, px))
			r = tb_case_device_failure(env, dev, "cost sweep");
		else
			r = time_generation(s, dev, t, n, n, n <= 1024 ? REPS_SMALL : REPS_LARGE, true, env);
		tb_destroy_texture(dev, t);
		free(px);
		if (r != TB_OK)
			return r;
	}
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	const tb_caps *caps = tb_device_caps(dev);
	if (!caps->npot && ((s->width & (s->width - 1)) || (s->height & (s->height - 1)))) {
		snprintf(env->reason, sizeof env->reason,
			 "non-power-of-two texture %dx%d: the device has no NPOT support", s->width, s->height);
		return TB_NOT_SUPPORTED;
	}
	s->tex = tb_make_texture(dev,
				 &(tb_texture_desc){ .width = s->width, .height = s->height, .label = "mipmap_auto" });
	if (!s->tex.id || !tb_texture_upload(dev, s->tex, 0, 0, s->box[0]))
		return tb_case_device_failure(env, dev, "mipmap_auto texture");
	tb_result r = time_generation(s, dev, s->tex, s->width, s->height, REPS_SMALL, false, env);
	if (r != TB_OK)
		return r;
	if (!tb_texture_read_levels(dev, s->tex, s->width, s->height, s->levels, s->read))
		return tb_case_device_failure(env, dev, "read back the generated levels");
	s->ref_tex = tb_mip_ref_texture(s->width, s->height, s->levels, s->read);
	if (s->cost && (r = sweep(s, dev, env)) != TB_OK)
		return r;
	if (s->floor.clear_only)
		return TB_OK;
	s->smp = tb_make_sampler(dev, &s->sampler);
	if (!tb_floor_create(&s->floor, dev) || !s->smp.id)
		return tb_case_device_failure(env, dev, "mipmap_auto");
	return TB_OK;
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

static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	(void)dev;
	cJSON_AddItemToObject(env->metrics, "generation", s->generation);
	s->generation = NULL;
	/* validate runs only after create succeeded: every level was read back. */
	return tb_mip_check_generated(s->read, s->box[0], s->box, s->width, s->height, s->levels, env->metrics,
				      env->reason, sizeof env->reason);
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

const tb_technique tb_technique_mipmap_auto = {
	.name = "mipmap_auto",
	.summary = "mipmaps generated by the API, judged level by level, with generation cost and PSNR",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.destroy = destroy,
	.release = release,
	.validate = validate,
};

/* texenv.c - the GL 1.x texture environment: REPLACE, MODULATE, DECAL and
 * BLEND (with a constant colour) over an RGB or an RGBA texture.
 *
 * Scene: a screen-filling quad whose four corners have different colours
 * and alphas (so the fragment colour Cp, Ap varies), textured 0..1 with a
 * 16x16 texture whose colour and alpha vary per texel (so DECAL's mix and
 * the alpha products show), or the user's image (--texture). Blending is
 * off: the output alpha Av is checked too.
 * Variants: shader (the mode computed in GLSL, shaders/texenv/quad.*, on
 * every backend) and fixed (glTexEnv through the render interface's
 * fixed-function stage, gl:compat only; elsewhere NOT_SUPPORTED). Both are
 * judged against the same reference (the C twin of the shader), and the
 * fixed variant also renders the shader variant and requires the two images
 * within 2/255 of each other (metric "shader_fixed_max_diff", in 1/255).
 * Options: mode, format (an RGB8 texture samples alpha 1), variant, filter
 * (min and mag, level 0 only), pot (with --texture).
 * RGB: the texels uploaded carry an alpha far from opaque (rgb_alpha()); the
 * texture has no alpha, so the device must sample 1 whatever it was given,
 * and the reference's texels say 1. The RGB rows of the table are computed
 * from the sampled alpha (as the RGBA rows at As = 1), so a device that
 * returns the stored alpha of an RGB texture fails every RGB case.
 * Requires: the render interface; fixed: its fixed-function stage
 * (declared in env->needs, with the texture's size).
 */
#include "bench/io/io.h"
#include "bench/run/inputs.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { SHADER, FIXED };

static const tb_option options[] = {
	{ .name = "mode", .def = "modulate", .allowed = "replace|modulate|decal|blend",
	  .map = TB_MAP(TB_TEXENV_REPLACE, TB_TEXENV_MODULATE, TB_TEXENV_DECAL, TB_TEXENV_BLEND),
	  .help = "texture environment mode (BLEND's constant colour is 0.2, 0.6, 0.9, 0.5)" },
	{ .name = "format", .def = "rgba", .allowed = "rgb|rgba", .map = TB_MAP(TB_FORMAT_RGB8, TB_FORMAT_RGBA8),
	  .help = "texture format: RGB8 or RGBA8" },
	{ .name = "variant", .role = TB_ROLE_VARIANT, .def = "shader", .allowed = "shader|fixed", .map = TB_MAP(SHADER, FIXED),
	  .help = "the mode computed in GLSL, or glTexEnv on a compatibility context (gl:compat)" },
	{ .name = "filter", .def = "linear", .allowed = "nearest|linear", .omit_default = true,
	  .map = TB_MAP(TB_FILTER_NEAREST, TB_FILTER_LINEAR), .help = "min and mag filter (level 0 only)" },
	TB_OPTION_POT,
};

static const char *const cases[] = {
	"mode=replace:format=rgb",                "mode=replace:format=rgba",
	"mode=modulate:format=rgb",               "mode=modulate:format=rgba",
	"mode=decal:format=rgb",                  "mode=decal:format=rgba",
	"mode=blend:format=rgb",                  "mode=blend:format=rgba",
	"mode=replace:format=rgb:variant=fixed",  "mode=replace:format=rgba:variant=fixed",
	"mode=modulate:format=rgb:variant=fixed", "mode=modulate:format=rgba:variant=fixed",
	"mode=decal:format=rgb:variant=fixed",    "mode=decal:format=rgba:variant=fixed",
	"mode=blend:format=rgb:variant=fixed",    "mode=blend:format=rgba:variant=fixed",
	NULL,
};

/* std140 twin of the Params block in shaders/texenv/quad.*. */
typedef struct uniforms {
	float env_color[4];
	int32_t mode; /* tb_texenv_mode */
	int32_t rgba;
	int32_t pad[2];
} uniforms;

#define FLOATS_PER_VERTEX 9 /* position xyz, texture coordinate st, colour RGBA */
#define TEX_SIZE 16
#define MAX_DIFF 2 /* shader against fixed, in 1/255 */

typedef struct state {
	uniforms u;
	float vertices[4 * FLOATS_PER_VERTEX];
	uint32_t indices[6];
	bool fixed;
	int width, height;
	uint8_t *texels;  /* points into builtin or input.rgba; what the reference samples */
	uint8_t *builtin;
	uint8_t *upload;  /* RGB: texels with rgb_alpha() as alpha; NULL: texels are uploaded */
	tb_input input;
	tb_ref_texture ref_tex;
	tb_sampler_desc sampler;
	float clear[4];
	/* GPU side */
	tb_texture tex;
	tb_sampler smp;
	tb_buffer vbuf, ibuf;
	tb_program prog;
} state;

/* Colour ramps on both axes, a checker in blue, and an alpha pattern of its
 * own (a ramp plus a 4-step cycle) so alpha is not a function of colour. */
static void fill_texture(uint8_t *px)
{
	for (int j = 0; j < TEX_SIZE; j++)
		for (int i = 0; i < TEX_SIZE; i++) {
			uint8_t *p = &px[(j * TEX_SIZE + i) * 4];
			p[0] = (uint8_t)(i * 255 / (TEX_SIZE - 1));
			p[1] = (uint8_t)(j * 255 / (TEX_SIZE - 1));
			p[2] = ((i + j) & 1) ? 220 : 40;
			p[3] = (uint8_t)(((i + 2 * j) & 3) * 60 + i * 4);
		}
}

/* The alpha given to an RGB texture: 0..128, varying per texel, never
 * opaque. tests/defects/texenv_alpha/texenv/quad.frag recomputes it to play
 * a device that samples it. */
static uint8_t rgb_alpha(int i, int j)
{
	return (uint8_t)((i + 2 * j) % 5 * 32);
}

static void set_vertex(float *v, float x, float y, float s, float t, const float rgba[4])
{
	v[0] = x, v[1] = y, v[2] = 0, v[3] = s, v[4] = t;
	memcpy(&v[5], rgba, 4 * sizeof(float));
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_input_free(&s->input);
	free(s->builtin);
	free(s->upload);
	free(s);
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "texenv: out of memory");
		return TB_ERROR;
	}
	bool rgba = tb_param_enum(p, "format") == TB_FORMAT_RGBA8;
	s->fixed = tb_param_enum(p, "variant") == FIXED;
	s->u = (uniforms){ .env_color = { 0.2f, 0.6f, 0.9f, 0.5f }, .mode = tb_param_enum(p, "mode"), .rgba = rgba };
	if (env->texture_path && env->texture_path[0]) {
		/* pot is allow|require: 1 refuses an image whose sides are not powers of two */
		tb_result r = tb_input_load(env->texture_path, tb_param_enum(p, "pot") == 1, &s->input, env->metrics,
					    env->reason, sizeof env->reason);
		if (r != TB_OK) {
			release(s);
			return r;
		}
		s->width = s->input.width, s->height = s->input.height, s->texels = s->input.rgba;
	} else {
		s->builtin = malloc(TEX_SIZE * TEX_SIZE * 4);
		if (!s->builtin) {
			release(s);
			snprintf(env->reason, sizeof env->reason, "texenv: out of memory");
			return TB_ERROR;
		}
		fill_texture(s->builtin);
		s->width = s->height = TEX_SIZE, s->texels = s->builtin;
	}
	if (!rgba) { /* an RGB8 texture samples alpha 1 whatever it is given */
		size_t n = (size_t)s->width * (size_t)s->height;
		s->upload = malloc(n * 4);
		if (!s->upload) {
			release(s);
			snprintf(env->reason, sizeof env->reason, "texenv: out of memory");
			return TB_ERROR;
		}
		memcpy(s->upload, s->texels, n * 4);
		for (int j = 0; j < s->height; j++)
			for (int i = 0; i < s->width; i++) {
				size_t k = ((size_t)j * (size_t)s->width + (size_t)i) * 4 + 3;
				s->upload[k] = rgb_alpha(i, j);
				s->texels[k] = 255;
			}
	}
	s->ref_tex = (tb_ref_texture){ .type = TB_TEXTURE_2D, .levels = 1 };
	s->ref_tex.image[0][0] = (tb_ref_image){ s->width, s->height, s->texels };
	tb_filter f = tb_param_enum(p, "filter");
	s->sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = f, .min_filter = f,
								  .mip_filter = TB_MIP_NONE,
								  .wrap_s = TB_WRAP_CLAMP_TO_EDGE,
								  .wrap_t = TB_WRAP_CLAMP_TO_EDGE });
	/* Every corner its own colour and alpha. */
	set_vertex(&s->vertices[0], -1, -1, 0, 0, (float[4]){ 0.9f, 0.2f, 0.1f, 1.0f });
	set_vertex(&s->vertices[9], 1, -1, 1, 0, (float[4]){ 0.1f, 0.85f, 0.3f, 0.25f });
	set_vertex(&s->vertices[18], 1, 1, 1, 1, (float[4]){ 0.2f, 0.3f, 0.95f, 0.7f });
	set_vertex(&s->vertices[27], -1, 1, 0, 1, (float[4]){ 0.95f, 0.9f, 0.6f, 0.0f });
	memcpy(s->indices, (uint32_t[6]){ 0, 1, 2, 0, 2, 3 }, sizeof s->indices);
	memcpy(s->clear, (float[4]){ 0.1f, 0.1f, 0.1f, 1.0f }, sizeof s->clear);
	env->needs = (tb_requirements){ .texture_width = s->width, .texture_height = s->height,
					.texture_name = s->input.rgba ? env->texture_path : NULL,
					.fixed_function = s->fixed };
	*out = s;
	return TB_OK;
}

static tb_program make_program(tb_device *dev, const state *s, bool fixed)
{
	tb_program_desc d = {
		.technique = "texenv",
		.name = "quad",
		.attribs = { { .location = 0, .components = 3, .offset = 0 },
			     { .location = 1, .components = 2, .offset = 12 },
			     { .location = 2, .components = 4, .offset = 20 } },
		.stride = FLOATS_PER_VERTEX * sizeof(float),
	};
	if (fixed) {
		d.fixed = (tb_fixed_desc){ .enabled = true, .texenv = (tb_texenv_mode)s->u.mode };
		memcpy(d.fixed.texenv_color, s->u.env_color, sizeof d.fixed.texenv_color);
	}
	return tb_make_program(dev, &d);
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	s->prog = make_program(dev, s, s->fixed);
	if (!s->prog.id)
		goto fail;
	s->tex = tb_make_texture(dev, &(tb_texture_desc){ .width = s->width, .height = s->height, .levels = 1,
							   .format = s->u.rgba ? TB_FORMAT_RGBA8 : TB_FORMAT_RGB8,
							   .label = "texenv" });
	if (!s->tex.id || !tb_texture_upload(dev, s->tex, 0, 0, s->upload ? s->upload : s->texels))
		goto fail;
	s->smp = tb_make_sampler(dev, &s->sampler);
	s->vbuf = tb_make_buffer(dev, &(tb_buffer_desc){ .data = s->vertices, .size = sizeof s->vertices });
	s->ibuf = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = s->indices,
						      .size = sizeof s->indices });
	if (!s->smp.id || !s->vbuf.id || !s->ibuf.id)
		goto fail;
	return TB_OK;
fail:
	return tb_case_device_failure(env, dev, NULL);
}

static bool pass(state *s, tb_device *dev, tb_target target, tb_program prog)
{
	tb_draw_desc d = { .program = prog, .vertices = s->vbuf, .indices = s->ibuf, .count = 6,
			   .uniforms = &s->u, .uniforms_size = sizeof s->u, .textures = { { s->tex, s->smp } } };
	memcpy(d.ff_modelview, tb_mat4_identity().m, sizeof d.ff_modelview);
	memcpy(d.ff_projection, tb_mat4_identity().m, sizeof d.ff_projection);
	return tb_pass_begin(dev, target, s->clear) && tb_draw(dev, &d) && tb_pass_end(dev);
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	return pass(s, dev, target, s->prog) ? TB_OK : tb_case_device_failure(env, dev, NULL);
}

/* The fixed variant against the shader variant on the same device: both
 * rendered again, read back and compared channel by channel. */
static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	if (!s->fixed)
		return TB_STATUS_PASS;
	size_t bytes = (size_t)env->width * (size_t)env->height * 4;
	uint8_t *px[2] = { malloc(bytes), malloc(bytes) };
	tb_program shader = make_program(dev, s, false);
	tb_target target = tb_make_target(dev, &(tb_target_desc){ .width = env->width, .height = env->height });
	bool ok = px[0] && px[1] && shader.id && target.id;
	for (int k = 0; k < 2 && ok; k++) {
		double gpu_ms;
		ok = tb_frame_begin(dev) && pass(s, dev, target, k ? shader : s->prog) && tb_frame_end(dev, &gpu_ms) &&
		     tb_target_read(dev, target, px[k]);
	}
	int worst = 0;
	size_t at = 0;
	for (size_t i = 0; ok && i < bytes; i++) {
		int d = abs(px[0][i] - px[1][i]);
		if (d > worst)
			worst = d, at = i / 4;
	}
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "texenv: the shader variant for comparison: %s",
			 px[0] && px[1] ? tb_device_error(dev) : "out of memory");
	else if (worst > MAX_DIFF)
		snprintf(env->reason, sizeof env->reason,
			 "fixed function and shader differ by %d/255 (more than %d) at pixel (%d, %d)", worst, MAX_DIFF,
			 (int)(at % (size_t)env->width), (int)(at / (size_t)env->width));
	if (ok)
		cJSON_AddNumberToObject(env->metrics, "shader_fixed_max_diff", worst);
	tb_destroy_target(dev, target);
	tb_destroy_program(dev, shader);
	free(px[0]);
	free(px[1]);
	return !ok ? TB_STATUS_INTERNAL_ERROR : worst > MAX_DIFF ? TB_STATUS_FAIL : TB_STATUS_PASS;
}

/* C twins of shaders/texenv/quad.vert and quad.frag. */
static void quad_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	(void)up;
	memcpy(out->clip, (float[4]){ v[0], v[1], v[2], 1 }, sizeof out->clip);
	memcpy(out->var, &v[3], 6 * sizeof(float)); /* st, then RGBA */
}

static void quad_fs(const void *up, tb_ref_frag *f, float out[4])
{
	const uniforms *u = up;
	const float *p = &f->var[2];
	float s[4];
	tb_ref_texture_2d(f, 0, f->var, 0, s);
	/* RGB: the RGBA rows at As = 1 (the reference's texels have alpha 1). */
	for (int c = 0; c < 3; c++) {
		if (u->mode == TB_TEXENV_REPLACE)
			out[c] = s[c];
		else if (u->mode == TB_TEXENV_DECAL)
			out[c] = p[c] * (1 - s[3]) + s[c] * s[3];
		else if (u->mode == TB_TEXENV_BLEND)
			out[c] = p[c] * (1 - s[c]) + u->env_color[c] * s[c];
		else
			out[c] = p[c] * s[c];
	}
	if (u->mode == TB_TEXENV_REPLACE)
		out[3] = u->rgba ? s[3] : p[3] * s[3];
	else if (u->mode == TB_TEXENV_DECAL)
		out[3] = p[3];
	else
		out[3] = p[3] * s[3];
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	tb_ref_clear(ref, s->clear);
	bool ok = tb_ref_draw(ref, &(tb_ref_draw_desc){ .vs = quad_vs, .fs = quad_fs, .uniforms = &s->u,
							 .vertices = s->vertices, .floats_per_vertex = FLOATS_PER_VERTEX,
							 .indices = s->indices, .count = 6, .varyings = 6,
							 .textures = { &s->ref_tex }, .samplers = { s->sampler } });
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "texenv: the reference rejected the draw");
	return ok ? TB_OK : TB_ERROR;
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_destroy_program(dev, s->prog);
	tb_destroy_buffer(dev, s->ibuf);
	tb_destroy_buffer(dev, s->vbuf);
	tb_destroy_sampler(dev, s->smp);
	tb_destroy_texture(dev, s->tex);
	s->prog = (tb_program){ 0 };
	s->ibuf = s->vbuf = (tb_buffer){ 0 };
	s->smp = (tb_sampler){ 0 };
	s->tex = (tb_texture){ 0 };
}

const tb_technique tb_technique_texenv = {
	.name = "texenv",
	.family = "texture environment",
	.summary = "texture environment REPLACE/MODULATE/DECAL/BLEND over RGB and RGBA, in GLSL and fixed function",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.inputs = TB_INPUT_TEXTURE,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.destroy = destroy,
	.release = release,
	.validate = validate,
};

/* cem_static.c - static cube environment mapping (issue 9): a reflective
 * sphere or torus looking its reflection up in a cube map of six images.
 *
 * The six faces are the shipped environment (bench/scene/envscene.h: a
 * function of direction, the faces made from it at the case's size) or
 * the user's (--cube-faces PATTERN, `{face}` expanded to posx, negx, posy,
 * negy, posz, negz). The reflector is drawn with a base texture on unit 0
 * and the cube on unit 1, mixed by the reflection factor (`mix`), the
 * cube lookup along R = I - 2 (N.I) N in world space with the LOD bias
 * (`bias`, the source document's lodBias). The reference draws the same
 * with the C twins; the quality figures compare the image with a ray-traced
 * ideal (envscene.h: the true sphere or torus, the environment evaluated
 * along each reflected ray; on the torus's inner side the reflected ray
 * meets the torus again, which the ideal shows and a cube map cannot).
 * Options: object, view, size (the built-in faces' side), filter
 * (nearest, linear, trilinear: mipmaps built as 2x2 box averages), seamless
 * (GL; Vulkan always filters seamlessly: seamless=off is NOT_SUPPORTED
 * there), mix, bias, pot; defect plants a GPU-side fault for the negative
 * controls (never in the default suite): two faces swapped, one face upside
 * down, R left in eye space, seamless filtering off while it is asked for
 * (GL only: Vulkan cannot switch it off, the case is NOT_SUPPORTED there).
 * variant=fixed (gl:compat only) draws the cube alone through the
 * fixed-function stage: GL_REFLECTION_MAP generates R per vertex in eye
 * space and the texture matrix (the inverse view rotation) takes it to
 * world space; its eye_space_r fault leaves the texture matrix out.
 */
#include "bench/scene/scene.h"
#include "bench/ref/ref.h"
#include "bench/run/inputs.h"
#include "bench/run/run.h"
#include "techniques/common/lifecycle.h"
#include "techniques/common/reflect.h" /* the reflector's lifecycle */

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { SEAMLESS_OFF, SEAMLESS_ON };
enum { DEFECT_NONE, DEFECT_SWAP_FACES, DEFECT_FLIP_FACE, DEFECT_EYE_SPACE_R, DEFECT_NO_SEAMLESS };
enum { SHADER, FIXED };

static const tb_option options[] = {
	TB_OPTION_OBJECT,
	TB_OPTION_VIEW,
	TB_OPTION_BALLS("off"),
	{ .name = "size", .role = TB_ROLE_VARIANT, .def = "128", .allowed = "16|32|64|128|256|512|1024|2048", .case_prefix = "size",
	  .help = "the built-in faces' side in texels (the user's faces bring their own)" },
	{ .name = "filter", .role = TB_ROLE_VARIANT, .def = "linear", .allowed = "nearest|linear|trilinear",
	  .map = TB_MAP(TB_REFLECT_NEAREST, TB_REFLECT_LINEAR, TB_REFLECT_TRILINEAR),
	  .help = "the cube's filters: NEAREST, LINEAR, or LINEAR_MIPMAP_LINEAR over box-filtered mipmaps" },
	{ .name = "seamless", .role = TB_ROLE_VARIANT, .def = "on", .allowed = "off|on", .map = TB_MAP(SEAMLESS_OFF, SEAMLESS_ON),
	  .omit_default = true, .case_prefix = "seamless_",
	  .help = "seamless cube filtering (GL's switch; Vulkan is always seamless)" },
	TB_OPTION_MIX,
	TB_OPTION_BIAS,
	{ .name = "variant", .role = TB_ROLE_VARIANT, .def = "shader", .allowed = "shader|fixed", .map = TB_MAP(SHADER, FIXED),
	  .omit_default = true, .case_prefix = "",
	  .help = "GLSL, or fixed-function GL_REFLECTION_MAP texture generation with the inverse view rotation "
		  "as texture matrix (gl:compat only): the cube alone (texture environment REPLACE), so it needs "
		  "mix=1, bias=0 and defect=none (or eye_space_r: the texture matrix left out)" },
	{ .name = "defect", .role = TB_ROLE_CONTROL, .def = "none", .allowed = "none|swap_faces|flip_face|eye_space_r|no_seamless",
	  .map = TB_MAP(DEFECT_NONE, DEFECT_SWAP_FACES, DEFECT_FLIP_FACE, DEFECT_EYE_SPACE_R, DEFECT_NO_SEAMLESS),
	  .omit_default = true, .case_prefix = "defect_",
	  .help = "a fault planted on the device side only (negative controls): +X and -X swapped, +Y upside "
		  "down, R computed in eye space, seamless filtering off while it is asked for (GL)" },
	TB_OPTION_POT,
};

static const char *const cases[] = {
	"object=sphere",
	"object=sphere:filter=trilinear",
	"object=sphere:filter=nearest:size=16",
	"object=sphere:view=side:filter=trilinear:bias=1.5",
	"object=torus:view=above",
	"object=sphere:seamless=off:size=16",
	"object=sphere:mix=1:variant=fixed",
	NULL,
};

static const char *const full[] = {
	"object=*:view=*:filter=*",
	/* face sizes; 2048 (12 s to make the faces here) only when asked */
	"object=sphere:filter=*:size=16|32|64|256|512",
	"object=sphere:filter=trilinear:size=1024",
	"object=sphere:filter=trilinear:bias=-2|-1|1|2|3",
	"object=sphere|torus:filter=linear|trilinear:seamless=off:size=16|64",
	"object=*:view=*:filter=*:mix=1:variant=fixed",
	NULL,
};

/* The decision suite (docs/choosing.md): sem's scene, cubes 64 to 1024. */
static const char *const choose[] = { "size=64|128|256|512:filter=linear|trilinear", "size=1024",
				      "balls=on:size=64|256|1024", NULL };

#define MAX_FACE 2048

typedef struct state {
	tb_reflect r;              /* first: tb_reflect_state_destroy takes the state */
	tb_reflector_cube_uniforms u;
	int defect, n, levels;
	bool seamless, user;
	uint8_t *faces[6];         /* level 0 of each face, n x n */
	tb_mip_cube cube;          /* the chain the device gets and the reference samples */
} state;
_Static_assert(offsetof(state, r) == 0, "the reflector first");

/* The fixed-function stage draws one texture, REPLACE, no shader bias. */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	int defect = tb_param_enum(p, "defect");
	bool fits = tb_param_enum(p, "variant") != FIXED ||
		    (tb_param_num(p, "mix") == 1 && tb_param_num(p, "bias") == 0 &&
		     (defect == DEFECT_NONE || defect == DEFECT_EYE_SPACE_R));
	return tb_reflect_check_fixed(p, fits, "the cube alone", "mix=1, bias=0, defect=none or eye_space_r",
				      (const char *const[]){ "mix", "bias", "defect", NULL }, err, errlen);
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_reflect_free(&s->r);
	tb_mip_free_cube(&s->cube);
	for (int f = 0; f < 6; f++)
		free(s->faces[f]);
	free(s);
}

/* The user's six faces (bench/run/inputs.h: square, one size, at most
 * MAX_FACE). TB_BAD_INPUT with a reason naming the file and what was
 * expected. */
static tb_result user_faces(state *s, const char *pattern, bool require_pot, tb_case_env *env)
{
	tb_input faces[6];
	cJSON *list = cJSON_AddArrayToObject(env->metrics, "faces");
	char why[TB_ERR_LEN];
	tb_result r = tb_input_load_cube(pattern, require_pot, MAX_FACE, faces, list, why, sizeof why);
	if (r != TB_OK) {
		snprintf(env->reason, sizeof env->reason, "cem_static: %.480s", why);
		return r;
	}
	s->n = faces[0].width;
	for (int f = 0; f < 6; f++) {
		s->faces[f] = faces[f].rgba; /* texture rows: row 0 = t = 0; ownership moves to the state */
		faces[f].rgba = NULL;
		tb_input_free(&faces[f]);
	}
	return TB_OK;
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = tb_tech_alloc(sizeof *s, "cem_static", env);
	if (!s)
		return TB_ERROR;
	s->defect = tb_param_enum(p, "defect");
	s->seamless = tb_param_enum(p, "seamless") == SEAMLESS_ON;
	int filter = tb_param_enum(p, "filter");
	s->user = env->cube_faces_pattern && env->cube_faces_pattern[0];
	tb_result res = TB_OK;
	if (s->user)
		res = user_faces(s, env->cube_faces_pattern, tb_param_enum(p, "pot") == 1, env);
	else
		s->n = (int)tb_param_num(p, "size");
	s->levels = filter == TB_REFLECT_TRILINEAR ? tb_mip_level_count(s->n, s->n) : 1;
	float mix = (float)tb_param_num(p, "mix"), bias = (float)tb_param_num(p, "bias");
	if (res == TB_OK && !tb_reflect_init(&s->r, "cem_static", p, mix, env))
		res = TB_ERROR;
	if (res == TB_OK && s->r.balls && s->user) { /* the ideal's rays meet the balls or the built-in environment */
		snprintf(env->reason, sizeof env->reason,
			 "cem_static: balls=on reflects the built-in environment, and --cube-faces %.300s gives another "
			 "(expected one of the two)", env->cube_faces_pattern);
		res = TB_BAD_INPUT;
	}
	if (res == TB_OK && s->r.balls && !tb_reflect_dyn(&s->r, 1, env))
		res = TB_ERROR;
	if (res != TB_OK) {
		if (res == TB_ERROR && !env->reason[0])
			snprintf(env->reason, sizeof env->reason, "cem_static: out of memory for %dx%d faces", s->n, s->n);
		release(s);
		return res;
	}
	s->u = tb_reflector_cube_uniforms_make(&s->r.sc, bias);
	s->r.fixed = tb_param_enum(p, "variant") == FIXED;
	s->r.env_sampler = tb_reflect_sampler(filter, true, s->seamless);
	env->needs = (tb_requirements){ .texture_width = TB_REFLECTOR_BASE, .texture_height = TB_REFLECTOR_BASE,
					.cube_size = s->n,
					.texture_name = s->user ? env->cube_faces_pattern : NULL,
					.seamless_cube = s->seamless, .lod_bias = bias, .fixed_function = s->r.fixed };
	cJSON_AddNumberToObject(env->metrics, "face_size", s->n);
	cJSON_AddBoolToObject(env->metrics, "user_faces", s->user);
	*out = s;
	return TB_OK;
}

/* The cube's chain, made on first use (create, or the reference without a
 * device) rather than in prepare: the built-in faces cost seconds at
 * size=2048, and every case is prepared when case lists are checked. */
static bool ensure_cube(state *s, tb_case_env *env)
{
	if (s->cube.levels)
		return true;
	bool ok = true;
	for (int f = 0; f < 6 && !s->user && ok; f++)
		ok = (s->faces[f] = malloc((size_t)s->n * (size_t)s->n * 4)) != NULL;
	ok = ok && (s->user || tb_env_cube_faces(s->n, s->faces)) &&
	     tb_mip_cube_from_faces((const uint8_t *const *)s->faces, s->n, s->levels, NULL, &s->cube);
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "cem_static: out of memory for %dx%d faces", s->n, s->n);
	return ok;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	if (!ensure_cube(s, env))
		return TB_ERROR;
	if ((!s->seamless || s->defect == DEFECT_NO_SEAMLESS) && env->caps && env->caps->seamless_always) {
		snprintf(env->reason, sizeof env->reason, "%s", !s->seamless
			 ? "seamless=off: this API always filters cube maps seamlessly (Vulkan has no switch)"
			 : "defect=no_seamless cannot be planted: this API always filters cube maps seamlessly");
		return TB_NOT_SUPPORTED;
	}
	static const char *const defines[] = { NULL, NULL, NULL, "#define DEFECT_EYE_SPACE_R 1\n", NULL };
	tb_program_desc pd = tb_reflector_cube_program(defines[s->defect]);
	if (s->r.fixed) /* the cube on unit 0, GL_REFLECTION_MAP on s, t and r */
		pd.fixed = (tb_fixed_desc){ .enabled = true, .texenv = TB_TEXENV_REPLACE,
					    .texgen = TB_TEXGEN_REFLECTION_MAP };
	tb_sampler_desc device_cube = s->r.env_sampler; /* the planted fault: seamless asked, not given */
	device_cube.seamless_cube &= s->defect != DEFECT_NO_SEAMLESS;
	s->r.env_tex = tb_make_texture(dev, &(tb_texture_desc){ .type = TB_TEXTURE_CUBE, .width = s->n,
								 .height = s->n, .levels = s->levels,
								 .label = "cem_static cube" });
	if (!tb_reflect_create(&s->r, dev, &pd, &device_cube) || !s->r.env_tex.id)
		return tb_case_device_failure(env, dev, "cem_static");
	/* the planted faults, on the device only: +X and -X swapped, +Y upside down */
	uint8_t *flipped = s->defect == DEFECT_FLIP_FACE ? malloc((size_t)s->n * (size_t)s->n * 4) : NULL;
	if (s->defect == DEFECT_FLIP_FACE && !flipped) {
		snprintf(env->reason, sizeof env->reason, "cem_static: out of memory");
		return TB_ERROR;
	}
	bool ok = true;
	for (int f = 0; f < 6 && ok; f++)
		for (int k = 0; k < s->levels && ok; k++) {
			const uint8_t *px = s->cube.data[s->defect == DEFECT_SWAP_FACES && f < 2 ? 1 - f : f][k];
			int m = tb_level_size(s->n, k);
			if (flipped && f == 2) {
				memcpy(flipped, px, (size_t)m * (size_t)m * 4);
				tb_input_flip_rows(flipped, m, m);
				px = flipped;
			}
			ok = tb_texture_upload(dev, s->r.env_tex, f, k, px);
		}
	free(flipped);
	return ok ? TB_OK : tb_case_device_failure(env, dev, "cem_static");
}

/* One unit with variant=fixed: the cube alone, R generated in eye space,
 * the texture matrix taking it to world space. */
static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp; /* the planted fault: R left in eye space */
	const float *tm = s->defect != DEFECT_EYE_SPACE_R ? s->r.tex_matrix : NULL;
	return tb_reflect_draw(&s->r, dev, target, &s->u, sizeof s->u, tm, env);
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	if (!ensure_cube(s, env))
		return TB_ERROR;
	tb_ref_draw_desc d = tb_reflector_cube_ref_draw(&s->r.sc, &s->u, &s->cube.tex, s->r.env_sampler);
	if (s->r.fixed) /* GL_REFLECTION_MAP's twins (techniques/common/reflect.c) */
		tb_reflect_ref_reflection_map(&s->r, &d, &s->cube.tex);
	if (tb_tech_reference(ref, s->r.sc.clear, &d, "cem_static", env) != TB_OK)
		return TB_ERROR;
	return tb_reflect_ref_balls(&s->r, ref, env->frame) ? TB_OK : tb_tech_reference_failure(ref, "cem_static", env);
}

/* The ray-traced ideal (bench/scene/reflector.h); the user's faces are
 * the environment the ideal looks up (the best the six images hold). */
static tb_result ideal(void *sp, uint8_t *out, const char **method, tb_case_env *env)
{
	state *s = sp;
	*method = tb_reflector_ideal_method(s->user);
	if (s->user && !ensure_cube(s, env))
		return TB_ERROR;
	return tb_reflect_ideal(&s->r, s->user ? &s->cube.tex : NULL, out, method, env);
}

const tb_technique tb_technique_cem_static = {
	.name = "cem_static",
	.family = "reflections",
	.summary = "static cube environment mapping: a sphere or torus reflecting six images",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.choose_cases = choose,
	.check = check,
	.inputs = TB_INPUT_CUBE_FACES,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.ideal = ideal,
	.destroy = tb_reflect_state_destroy,
	.release = release,
};

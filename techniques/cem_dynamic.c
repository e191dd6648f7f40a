/* cem_dynamic.c - dynamic cube environment mapping (issue 9): every frame
 * the scene around the reflector (the environment and balls that move with
 * the frame index, bench/scene/dynscene.h) is rendered six times from the
 * reflector's centre, one pass per cube face (SPEC.md's cameras, 90
 * degrees), into a cube map, mipmapped when the filter needs it; then the
 * reflector is drawn with it (shaders/reflector/reflect.*, as cem_static),
 * the balls beside it.
 *
 * The cube, its update schedule (`update`, `n`), its timed passes and the
 * verification of its faces are techniques/common/dyncube.h's: each face
 * read back is an image of its own judged against the reference's
 * rendering of it for the frame the device rendered it at; the final image
 * against the reference sampling the faces the device produced (its own
 * chain of levels too); with filter=trilinear, each face's generated chain
 * as mipmap_auto judges one.
 *
 * Quality: against a ray-traced ideal (the true reflector, each reflected
 * ray meeting the balls or going to the environment function), which shows
 * what a dynamic cube map loses: the parallax of a map rendered from the
 * centre instead of each surface point, the blur of small faces, stale
 * faces when `update` is not every_frame.
 *
 * Cost (timed operations, "ops" in the results): "faces", the six face
 * passes (and the mipmaps) alone; "final", the reflector's pass alone;
 * with cost=on, "sweep_faceN" (the face-size sweep, N = 16 .. 1024). The
 * frame's pass GPU times (where the timer is trusted) list the six face
 * passes, then the final pass.
 *
 * Negative controls (defect, device side only, never in the default
 * suite): wrong_up renders face +Y with -Y's up vector (the face turned
 * 180 degrees); stale_face renders face +Y with the balls of the frame
 * before while update=every_frame asks for the current one.
 */
#include "bench/scene/scene.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"
#include "techniques/common/dyncube.h"   /* the cube the device renders, its schedule and checks */
#include "techniques/common/lifecycle.h"
#include "techniques/common/reflect.h"   /* the reflector's lifecycle */

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { DEFECT_NONE, DEFECT_WRONG_UP, DEFECT_STALE_FACE };

#define DEFECT_FACE 2 /* +Y: the ball above the reflector is always in it */

static const tb_option options[] = {
	TB_OPTION_OBJECT,
	TB_OPTION_VIEW,
	TB_OPTION_BALLS("on"),
	{ .name = "face", .role = TB_ROLE_VARIANT, .def = "256", .allowed = "16|32|64|128|256|512|1024", .case_prefix = "face",
	  .help = "the dynamic cube's face size in texels (256 is the source document's cap): the cost/quality "
		  "trade-off" },
	TB_OPTION_DCUBE_UPDATE,
	TB_OPTION_DCUBE_N,
	{ .name = "filter", .role = TB_ROLE_VARIANT, .def = "linear", .allowed = "nearest|linear|trilinear",
	  .map = TB_MAP(TB_REFLECT_NEAREST, TB_REFLECT_LINEAR, TB_REFLECT_TRILINEAR),
	  .help = "the cube's filters: NEAREST, LINEAR, or LINEAR_MIPMAP_LINEAR over mipmaps the API generates "
		  "after the face passes" },
	TB_OPTION_MIX,
	TB_OPTION_BIAS,
	TB_OPTION_DCUBE_COST,
	{ .name = "defect", .role = TB_ROLE_CONTROL, .def = "none", .allowed = "none|wrong_up|stale_face",
	  .map = TB_MAP(DEFECT_NONE, DEFECT_WRONG_UP, DEFECT_STALE_FACE), .omit_default = true,
	  .case_prefix = "defect_",
	  .help = "a fault planted on the device side only (negative controls): face +Y rendered with the wrong "
		  "up vector, or with the balls of the frame before (a stale face)" },
};

static const char *const cases[] = {
	"object=sphere:cost=on",
	"object=torus:view=above:filter=trilinear:face=128",
	"object=sphere:view=side:update=one_face_per_frame:face=128",
	"object=sphere:update=every_n:n=3:face=64",
	NULL,
};

static const char *const full[] = {
	"object=*:view=*:filter=nearest|trilinear:face=64",
	/* face sizes; 1024 (seconds of reference and ideal per case here) only when asked */
	"object=sphere:face=16|32|128|512:filter=linear|trilinear",
	"object=torus:update=*:face=64",
	NULL,
};

/* The decision suite (docs/choosing.md): faces and update policies in the
 * reflections' moving scene, and a few in the still one (balls=off), where
 * a static map does as well for less. */
static const char *const choose[] = { "face=64|128|256|512", "face=256:update=one_face_per_frame|every_n",
				      "face=256:filter=trilinear", "balls=off:face=64|256",
				      "balls=off:face=256:update=every_n", NULL };

typedef struct state {
	tb_dcube c;                   /* first: tb_dcube_state_readback, _image and _validate take the state */
	tb_reflect r;                 /* r.env_tex stays empty: the environment is c.tex; r.dyn the scene
					 its faces see (made on first use, ensure_scene) */
	tb_reflector_cube_uniforms u;
	int defect;
	/* what the reference's targets point to (they outlive reference and image) */
	tb_mip_cube ref_cube;         /* the final image's cube */
	tb_dyn_ref_uniforms keep[6];  /* faces 0..5 (images); the final image's balls: r.keep */
	/* GPU side (the scene's: r.dg) */
	tb_target scratch;            /* the final pass alone, timed (operation "final") */
} state;
_Static_assert(offsetof(state, c) == 0, "the cube first");

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_reflect_free(&s->r);
	tb_mip_free_cube(&s->ref_cube);
	tb_dcube_free(&s->c);
	free(s);
}

/* n counts frames for update=every_n alone: given with another schedule
 * it would be ignored under a case name that carries it. */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	if (tb_param_enum(p, "defect") == DEFECT_STALE_FACE && !tb_param_enum(p, "balls")) {
		snprintf(err, errlen, "cem_dynamic: defect=stale_face renders the balls of the frame before, and "
			 "balls=off has none (expected balls=on)");
		return false;
	}
	return tb_dcube_check(p, "cem_dynamic", err, errlen);
}

static bool render_face(void *sp, tb_device *dev, tb_target target, int f, int frame);
static tb_ref_target *ref_face(void *sp, int f, int frame);

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = tb_tech_alloc(sizeof *s, "cem_dynamic", env);
	if (!s)
		return TB_ERROR;
	int n = (int)tb_param_num(p, "face"), filter = tb_param_enum(p, "filter");
	s->defect = tb_param_enum(p, "defect");
	float mix = (float)tb_param_num(p, "mix"), bias = (float)tb_param_num(p, "bias");
	if (!tb_reflect_init(&s->r, "cem_dynamic", p, mix, env)) {
		release(s);
		return TB_ERROR;
	}
	s->u = tb_reflector_cube_uniforms_make(&s->r.sc, bias);
	s->r.env_sampler = tb_reflect_sampler(filter, true, true);
	s->c = (tb_dcube){ .face = render_face, .ref_face = ref_face, .ctx = s };
	bool cost = tb_param_enum(p, "cost");
	env->needs = (tb_requirements){ .texture_width = TB_REFLECTOR_BASE, .texture_height = TB_REFLECTOR_BASE,
					.cube_size = cost ? TB_DCUBE_SWEEP_MAX : n, .seamless_cube = true,
					.lod_bias = bias };
	if (!tb_dcube_prepare(&s->c, "cem_dynamic", p, n, filter == TB_REFLECT_TRILINEAR, "final", env)) {
		release(s);
		return TB_ERROR;
	}
	*out = s;
	return TB_OK;
}

/* The dynamic scene, made on first use (create, or the reference without
 * a device) rather than in prepare: its environment cube costs seconds at
 * face=1024, and every case is prepared when case lists are checked. */
static bool ensure_scene(state *s, tb_case_env *env)
{
	return tb_reflect_dyn(&s->r, s->c.n, env);
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	tb_program_desc pd = tb_reflector_cube_program(NULL);
	if (!ensure_scene(s, env))
		return TB_ERROR;
	if (!tb_reflect_create(&s->r, dev, &pd, NULL) ||
	    !(s->scratch = tb_make_target(dev, &(tb_target_desc){ .width = env->width, .height = env->height })).id)
		return tb_case_device_failure(env, dev, "cem_dynamic");
	return tb_dcube_create(&s->c, dev, env);
}

/* Face f of `frame` into target, with the planted faults. */
static bool render_face(void *sp, tb_device *dev, tb_target target, int f, int frame)
{
	state *s = sp;
	bool planted = f == DEFECT_FACE;
	tb_camera cam = tb_dyn_face_camera(f, planted && s->defect == DEFECT_WRONG_UP ? tb_cube_face_up[3] : NULL);
	tb_env_ball balls[TB_DYN_BALLS];
	return tb_dyn_gpu_face(&s->r.dg, dev, target, &cam,
			       tb_reflect_balls_of(&s->r, planted && s->defect == DEFECT_STALE_FACE ? frame - 1 : frame,
						   balls));
}

static bool final_pass(state *s, tb_device *dev, tb_target target, int frame)
{
	tb_draw_desc d = { .uniforms = &s->u, .uniforms_size = sizeof s->u,
			   .textures = { [1] = { s->c.tex, s->r.env_smp } } };
	return tb_pass_begin(dev, target, s->r.sc.clear) && tb_reflector_gpu_submit(&s->r.gpu, dev, &d) &&
	       tb_reflect_gpu_balls(&s->r, dev, frame) && tb_pass_end(dev);
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	tb_result r = tb_dcube_draw(&s->c, dev, env);
	if (r == TB_OK && !final_pass(s, dev, target, env->frame))
		return tb_case_device_failure(env, dev, "cem_dynamic: the final pass");
	return r;
}

/* Operation 1 is the final pass alone (into a target of the frame's size
 * of the technique's own); the others are the cube's (dyncube.h). */
static tb_result timed_op(void *sp, tb_device *dev, int index, tb_case_env *env)
{
	state *s = sp;
	bool ok = index == 1 ? final_pass(s, dev, s->scratch, env->frame)
			     : tb_dcube_timed_op(&s->c, dev, index, env->frame);
	return ok ? TB_OK : tb_case_device_failure(env, dev, "cem_dynamic: timed operation");
}

/* The reference's rendering of face f as of frame `frame` (n x n). */
static tb_ref_target *ref_face(void *sp, int f, int frame)
{
	state *s = sp;
	tb_ref_target *t = tb_ref_target_create(s->c.n, s->c.n);
	tb_camera cam = tb_dyn_face_camera(f, NULL);
	tb_env_ball balls[TB_DYN_BALLS];
	if (t && !tb_dyn_ref_face(&s->r.dyn, t, &cam, tb_reflect_balls_of(&s->r, frame, balls), &s->keep[f])) {
		tb_ref_target_destroy(t);
		return NULL;
	}
	return t;
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	tb_mip_free_cube(&s->ref_cube);
	if (!ensure_scene(s, env))
		return TB_ERROR;
	if (!tb_dcube_final_cube(&s->c, env->frame, &s->ref_cube)) {
		snprintf(env->reason, sizeof env->reason, "cem_dynamic: the reference cube could not be made");
		return TB_ERROR;
	}
	tb_ref_draw_desc d = tb_reflector_cube_ref_draw(&s->r.sc, &s->u, &s->ref_cube.tex, s->r.env_sampler);
	if (tb_tech_reference(ref, s->r.sc.clear, &d, "cem_dynamic", env) != TB_OK ||
	    !tb_reflect_ref_balls(&s->r, ref, env->frame))
		return tb_tech_reference_failure(ref, "cem_dynamic", env);
	return TB_OK;
}

/* The ray-traced ideal of the frame: the balls where they are now (balls=on). */
static tb_result ideal(void *sp, uint8_t *out, const char **method, tb_case_env *env)
{
	state *s = sp;
	return tb_reflect_ideal(&s->r, NULL, out, method, env);
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_dcube_destroy(&s->c, dev);
	tb_destroy_target(dev, s->scratch);
	tb_reflect_destroy(&s->r, dev);
}

const tb_technique tb_technique_cem_dynamic = {
	.name = "cem_dynamic",
	.family = "reflections",
	.summary = "dynamic cube environment mapping: six faces rendered every frame around a sphere or torus",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.choose_cases = choose,
	.animated = true,
	.check = check,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.timed_op = timed_op,
	.readback = tb_dcube_state_readback,
	.reference = reference,
	.validate = tb_dcube_state_validate,
	.image = tb_dcube_state_image,
	.ideal = ideal,
	.destroy = destroy,
	.release = release,
};

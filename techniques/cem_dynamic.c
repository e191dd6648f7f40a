/* cem_dynamic.c - dynamic cube environment mapping (issue 9): every frame
 * the scene around the reflector (the environment and balls that move with
 * the frame index, bench/scene/dynscene.h) is rendered six times from the
 * reflector's centre, one pass per cube face (SPEC.md's cameras, 90
 * degrees), into a cube map, mipmapped when the filter needs it; then the
 * reflector is drawn with it (shaders/reflector/reflect.*, as cem_static),
 * the balls beside it.
 *
 * Update schedule (`update`): every_frame renders the six faces every
 * frame; one_face_per_frame renders face (frame mod 6) only; every_n all
 * six on frames that are multiples of `n`. The first frame a case draws,
 * and a frame whose index is below a face's (the harness's verification
 * sequence starting again from 0), renders all six, so no face is ever
 * undefined or from another sequence.
 *
 * Verification, in three parts:
 * - each face read back (tb_texture_read, right after the frame, by
 *   `readback`) is an image of its own ("face_posx", ...) judged against
 *   the reference's rendering of that face for the frame the device
 *   rendered it at (so a face rendered from the wrong camera, or with old
 *   ball positions, fails there);
 * - the final image against the reference sampling the faces the device
 *   produced (its own chain of levels too): the lookups are judged on
 *   what the device really had;
 * - with filter=trilinear, each face's generated chain is judged as
 *   mipmap_auto judges one (bench/judge/mipcheck.h, `validate`).
 * Without a device (goldens) the reference renders the faces itself, for
 * the frame's schedule, with box mipmaps.
 *
 * Quality: against a ray-traced ideal (the true reflector, each reflected
 * ray meeting the balls or going to the environment function), which shows
 * what a dynamic cube map loses: the parallax of a map rendered from the
 * centre instead of each surface point, the blur of small faces, stale
 * faces when `update` is not every_frame.
 *
 * Cost (timed operations, "ops" in the results): "faces", the six face
 * passes (and the mipmaps) alone; "final", the reflector's pass alone;
 * with cost=on, "sweep_faceN": the six passes into an N x N cube, N = 16 ..
 * 1024 (the face-size sweep). The frame's pass GPU times (where the timer
 * is trusted) list the six face passes, then the final pass.
 *
 * Negative controls (defect, device side only, never in the default
 * suite): wrong_up renders face +Y with -Y's up vector (the face turned
 * 180 degrees); stale_face renders face +Y with the balls of the frame
 * before while update=every_frame asks for the current one.
 */
#include "bench/scene/scene.h"
#include "bench/judge/mipcheck.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { F_NEAREST, F_LINEAR, F_TRILINEAR };
enum { U_EVERY_FRAME, U_ONE_FACE, U_EVERY_N };
enum { DEFECT_NONE, DEFECT_WRONG_UP, DEFECT_STALE_FACE };

#define DEFECT_FACE 2 /* +Y: the ball above the reflector is always in it */
#define SWEEP_MIN 16
#define SWEEP_MAX 1024
#define SWEEPS 7 /* 16 .. 1024 */

static const tb_option options[] = {
	TB_OPTION_OBJECT,
	TB_OPTION_VIEW,
	{ .name = "face", .def = "256", .allowed = "16|32|64|128|256|512|1024", .case_prefix = "face",
	  .help = "the dynamic cube's face size in texels (256 is the source document's cap): the cost/quality "
		  "trade-off" },
	{ .name = "update", .def = "every_frame", .allowed = "every_frame|one_face_per_frame|every_n",
	  .map = TB_MAP(U_EVERY_FRAME, U_ONE_FACE, U_EVERY_N), .omit_default = true,
	  .help = "which faces a frame renders: all six, face (frame mod 6), or all six every n-th frame" },
	{ .name = "n", .def = "4", .min = 2, .max = 60, .omit_default = true, .case_prefix = "n",
	  .help = "with update=every_n: the faces are rendered on frames that are multiples of n (2..60)" },
	{ .name = "filter", .def = "linear", .allowed = "nearest|linear|trilinear",
	  .map = TB_MAP(F_NEAREST, F_LINEAR, F_TRILINEAR),
	  .help = "the cube's filters: NEAREST, LINEAR, or LINEAR_MIPMAP_LINEAR over mipmaps the API generates "
		  "after the face passes" },
	TB_OPTION_MIX,
	TB_OPTION_BIAS,
	{ .name = "cost", .def = "off", .allowed = "off|on", .map = TB_MAP(false, true), .omit_default = true,
	  .case_prefix = "cost_",
	  .help = "also time the six face passes at every face size 16 to 1024 (the face-size sweep)" },
	{ .name = "defect", .def = "none", .allowed = "none|wrong_up|stale_face",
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


typedef struct state {
	tb_reflector_scene sc;
	tb_reflector_cube_uniforms u;
	tb_dyn_scene dyn;             /* made on first use (ensure_scene) */
	bool dyn_ready;
	int n, levels, filter, update, every, defect;
	bool cost;
	tb_sampler_desc cube_sampler;
	int face_frame[6];            /* the frame each device face was last rendered for; -1: never */
	/* read back after the frame (readback) */
	bool have_device;
	int shown[6];                 /* face_frame then */
	uint8_t *dev_faces[6][TB_MAX_LEVELS];
	/* what the reference's targets point to (they outlive reference and image) */
	tb_mip_cube ref_cube;         /* the final image's cube */
	tb_dyn_ref_uniforms keep[7];  /* faces 0..5 (images), 6 the final image's balls */
	/* GPU side */
	tb_reflector_gpu gpu;
	tb_dyn_gpu dg;
	tb_texture cube;
	tb_sampler cube_smp;
	tb_target face_target[6];
	tb_target scratch;            /* the final pass alone, timed (operation "final") */
	int sweep_count;
	tb_texture sweep_cube[SWEEPS];
	tb_target sweep_target[SWEEPS][6];
} state;

static void free_device_faces(state *s)
{
	for (int f = 0; f < 6; f++)
		for (int k = 0; k < TB_MAX_LEVELS; k++) {
			free(s->dev_faces[f][k]);
			s->dev_faces[f][k] = NULL;
		}
	s->have_device = false;
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_reflector_scene_free(&s->sc);
	tb_dyn_scene_free(&s->dyn);
	tb_mip_free_cube(&s->ref_cube);
	free_device_faces(s);
	free(s);
}

/* n counts frames for update=every_n alone: given with another schedule
 * it would be ignored under a case name that carries it. */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	if (tb_param_given(p, "n") && tb_param_enum(p, "update") != U_EVERY_N) {
		snprintf(err, errlen, "cem_dynamic: n=%s is for update=every_n, and update=%s renders on its own "
			 "schedule (expected update=every_n:n=%s, or no n)", tb_param_text(p, "n"),
			 tb_param_text(p, "update"), tb_param_text(p, "n"));
		return false;
	}
	return true;
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "cem_dynamic: out of memory");
		return TB_ERROR;
	}
	s->n = (int)tb_param_num(p, "face");
	s->filter = tb_param_enum(p, "filter");
	s->update = tb_param_enum(p, "update");
	s->every = (int)tb_param_num(p, "n");
	s->defect = tb_param_enum(p, "defect");
	s->cost = tb_param_enum(p, "cost");
	s->levels = s->filter == F_TRILINEAR ? tb_mip_level_count(s->n, s->n) : 1;
	float mix = (float)tb_param_num(p, "mix"), bias = (float)tb_param_num(p, "bias");
	if (!tb_reflector_scene_init(&s->sc, tb_param_enum(p, "object"), tb_param_enum(p, "view"), env->width,
				     env->height, mix, env->reason, sizeof env->reason)) {
		release(s);
		return TB_ERROR;
	}
	s->u = tb_reflector_cube_uniforms_make(&s->sc, bias);
	tb_filter fl = s->filter == F_NEAREST ? TB_FILTER_NEAREST : TB_FILTER_LINEAR;
	s->cube_sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){
		.mag_filter = fl, .min_filter = fl, .mip_filter = s->filter == F_TRILINEAR ? TB_MIP_LINEAR : TB_MIP_NONE,
		.wrap_s = TB_WRAP_CLAMP_TO_EDGE, .wrap_t = TB_WRAP_CLAMP_TO_EDGE, .wrap_r = TB_WRAP_CLAMP_TO_EDGE,
		.seamless_cube = true });
	for (int f = 0; f < 6; f++)
		s->face_frame[f] = -1;
	env->needs = (tb_requirements){ .texture_width = TB_REFLECTOR_BASE, .texture_height = TB_REFLECTOR_BASE,
					.cube_size = s->cost ? SWEEP_MAX : s->n, .seamless_cube = true,
					.lod_bias = bias };
	env->image_count = 6;
	double face_bytes = 6.0 * s->n * s->n * 4;
	bool ok = tb_case_add_op(env, "faces", face_bytes) && tb_case_add_op(env, "final", 0);
	for (int m = SWEEP_MIN; ok && s->cost && m <= SWEEP_MAX; m *= 2) {
		char name[TB_OP_NAME_LEN];
		snprintf(name, sizeof name, "sweep_face%d", m);
		ok = tb_case_add_op(env, name, 6.0 * m * m * 4);
	}
	if (!ok) {
		release(s);
		return TB_ERROR;
	}
	cJSON_AddNumberToObject(env->metrics, "face_size", s->n);
	cJSON_AddNumberToObject(env->metrics, "face_levels", s->levels);
	*out = s;
	return TB_OK;
}

/* The dynamic scene, made on first use (create, or the reference without
 * a device) rather than in prepare: its environment cube costs seconds at
 * face=1024, and every case is prepared when case lists are checked. */
static bool ensure_scene(state *s, tb_case_env *env)
{
	if (!s->dyn_ready)
		s->dyn_ready = tb_dyn_scene_init(&s->dyn, s->n, env->reason, sizeof env->reason);
	return s->dyn_ready;
}

/* A cube of side m with a target per face (level 0). */
static bool make_cube(tb_device *dev, int m, int levels, tb_texture *cube, tb_target targets[6])
{
	*cube = tb_make_texture(dev, &(tb_texture_desc){ .type = TB_TEXTURE_CUBE, .width = m, .height = m,
							 .levels = levels, .label = "cem_dynamic cube" });
	if (!cube->id)
		return false;
	for (int f = 0; f < 6; f++)
		if (!(targets[f] = tb_make_target(dev, &(tb_target_desc){ .texture = *cube, .face = f })).id)
			return false;
	return true;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	tb_program_desc pd = tb_reflector_cube_program(NULL);
	if (!ensure_scene(s, env))
		return TB_ERROR;
	if (!tb_reflector_gpu_create(&s->gpu, &s->sc, dev, &pd) || !tb_dyn_gpu_create(&s->dg, &s->dyn, dev) ||
	    !make_cube(dev, s->n, s->levels, &s->cube, s->face_target) ||
	    !(s->cube_smp = tb_make_sampler(dev, &s->cube_sampler)).id ||
	    !(s->scratch = tb_make_target(dev, &(tb_target_desc){ .width = env->width, .height = env->height })).id)
		return tb_case_device_failure(env, dev, "cem_dynamic");
	for (int m = SWEEP_MIN; s->cost && m <= SWEEP_MAX; m *= 2, s->sweep_count++)
		if (!make_cube(dev, m, s->filter == F_TRILINEAR ? tb_mip_level_count(m, m) : 1,
			       &s->sweep_cube[s->sweep_count], s->sweep_target[s->sweep_count]))
			return tb_case_device_failure(env, dev, "cem_dynamic: the face-size sweep");
	for (int f = 0; f < 6; f++)
		s->face_frame[f] = -1;
	return TB_OK;
}

/* Whether the schedule renders face f at frame `frame`. */
static bool due(const state *s, int f, int frame)
{
	switch (s->update) {
	case U_ONE_FACE:
		return frame % 6 == f;
	case U_EVERY_N:
		return frame % s->every == 0;
	default:
		return true;
	}
}

/* The frame whose scene face f shows at frame `frame` by the schedule
 * alone (a case's first frame, 0, renders every face). */
static int scheduled(const state *s, int f, int frame)
{
	for (int k = frame; k > 0; k--)
		if (due(s, f, k))
			return k;
	return 0;
}

/* Face f of `frame` into targets[f], with the planted faults. */
static bool render_face(state *s, tb_device *dev, const tb_target targets[6], int f, int frame)
{
	bool planted = f == DEFECT_FACE;
	tb_camera cam = tb_dyn_face_camera(f, planted && s->defect == DEFECT_WRONG_UP ? tb_cube_face_up[3] : NULL);
	tb_env_ball balls[TB_DYN_BALLS];
	tb_dyn_balls(planted && s->defect == DEFECT_STALE_FACE ? frame - 1 : frame, balls);
	return tb_dyn_gpu_face(&s->dg, dev, targets[f], &cam, balls);
}

/* The passes that update the cube at `frame`: the faces due (all with
 * every_face), then the mipmaps where any face changed. */
static bool update_faces(state *s, tb_device *dev, tb_texture cube, const tb_target targets[6], int frame,
			 bool every_face, int *face_frame)
{
	bool changed = false;
	for (int f = 0; f < 6; f++) {
		if (!every_face && face_frame && face_frame[f] >= 0 && !due(s, f, frame))
			continue;
		if (!render_face(s, dev, targets, f, frame))
			return false;
		if (face_frame)
			face_frame[f] = frame;
		changed = true;
	}
	return !changed || s->filter != F_TRILINEAR || tb_texture_generate_mipmaps(dev, cube);
}

static bool final_pass(state *s, tb_device *dev, tb_target target, int frame)
{
	tb_env_ball balls[TB_DYN_BALLS];
	tb_dyn_balls(frame, balls);
	tb_draw_desc d = { .uniforms = &s->u, .uniforms_size = sizeof s->u,
			   .textures = { [1] = { s->cube, s->cube_smp } } };
	return tb_pass_begin(dev, target, s->sc.clear) && tb_reflector_gpu_submit(&s->gpu, dev, &d) &&
	       tb_dyn_gpu_balls(&s->dg, dev, &s->sc.cam, balls) && tb_pass_end(dev);
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	for (int f = 0; f < 6; f++) /* the frame index went back: a new sequence, every face anew */
		if (s->face_frame[f] > env->frame)
			memset(s->face_frame, 0xff, sizeof s->face_frame);
	if (!update_faces(s, dev, s->cube, s->face_target, env->frame, false, s->face_frame))
		return tb_case_device_failure(env, dev, "cem_dynamic: the face passes");
	if (!final_pass(s, dev, target, env->frame))
		return tb_case_device_failure(env, dev, "cem_dynamic: the final pass");
	return TB_OK;
}

/* Operation 0 renders the six faces (a full update, whatever the
 * schedule), 1 the final pass alone (into a target of the frame's size of
 * the technique's own), k >= 2 the six faces of the sweep's cube k - 2. */
static tb_result timed_op(void *sp, tb_device *dev, int index, tb_case_env *env)
{
	state *s = sp;
	bool ok;
	if (index == 0)
		ok = update_faces(s, dev, s->cube, s->face_target, env->frame, true, s->face_frame);
	else if (index == 1)
		ok = final_pass(s, dev, s->scratch, env->frame);
	else
		ok = update_faces(s, dev, s->sweep_cube[index - 2], s->sweep_target[index - 2], env->frame, true, NULL);
	return ok ? TB_OK : tb_case_device_failure(env, dev, "cem_dynamic: timed operation");
}

/* The faces (every level) the frame sampled, and the frame each shows. */
static tb_result readback(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	free_device_faces(s);
	for (int f = 0; f < 6; f++) {
		s->shown[f] = s->face_frame[f];
		for (int k = 0; k < s->levels; k++) {
			int m = tb_level_size(s->n, k);
			if (!(s->dev_faces[f][k] = malloc((size_t)m * (size_t)m * 4))) {
				snprintf(env->reason, sizeof env->reason, "cem_dynamic: out of memory for the faces");
				return TB_ERROR;
			}
			if (!tb_texture_read(dev, s->cube, f, k, s->dev_faces[f][k]))
				return tb_case_device_failure(env, dev, "cem_dynamic: reading the faces back");
		}
	}
	s->have_device = true;
	/* the frame verified, and the frame each face shows (the schedule's work) */
	cJSON_AddNumberToObject(env->metrics, "frame", env->frame);
	cJSON_AddItemToObject(env->metrics, "face_frames", cJSON_CreateIntArray(s->shown, 6));
	return TB_OK;
}

/* The reference's rendering of face f as of frame `frame` (n x n). */
static tb_ref_target *ref_face(state *s, int f, int frame)
{
	tb_ref_target *t = tb_ref_target_create(s->n, s->n);
	tb_camera cam = tb_dyn_face_camera(f, NULL);
	tb_env_ball balls[TB_DYN_BALLS];
	tb_dyn_balls(frame, balls);
	if (t && !tb_dyn_ref_face(&s->dyn, t, &cam, balls, &s->keep[f])) {
		tb_ref_target_destroy(t);
		return NULL;
	}
	return t;
}

/* The cube the final image samples: the device's faces and levels, or
 * (without a device) the reference's faces for the frame's schedule with
 * box mipmaps. */
static bool final_cube(state *s, int frame, tb_mip_cube *cube)
{
	if (s->have_device) {
		const uint8_t *faces[6], *chain[6][TB_MAX_LEVELS];
		for (int f = 0; f < 6; f++) {
			faces[f] = s->dev_faces[f][0];
			for (int k = 0; k < TB_MAX_LEVELS; k++)
				chain[f][k] = s->dev_faces[f][k];
		}
		return tb_mip_cube_from_faces(faces, s->n, s->levels, s->levels > 1 ? chain : NULL, cube);
	}
	uint8_t *faces[6] = { 0 };
	bool ok = true;
	for (int f = 0; f < 6 && ok; f++) {
		tb_ref_target *t = ref_face(s, f, scheduled(s, f, frame));
		ok = t && (faces[f] = malloc((size_t)s->n * (size_t)s->n * 4));
		if (ok)
			tb_ref_target_rgba8(t, faces[f]);
		tb_ref_target_destroy(t);
	}
	ok = ok && tb_mip_cube_from_faces((const uint8_t *const *)faces, s->n, s->levels, NULL, cube);
	for (int f = 0; f < 6; f++)
		free(faces[f]);
	return ok;
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	tb_mip_free_cube(&s->ref_cube);
	if (!ensure_scene(s, env))
		return TB_ERROR;
	if (!final_cube(s, env->frame, &s->ref_cube)) {
		snprintf(env->reason, sizeof env->reason, "cem_dynamic: the reference cube could not be made");
		return TB_ERROR;
	}
	tb_env_ball balls[TB_DYN_BALLS];
	tb_dyn_balls(env->frame, balls);
	tb_ref_clear(ref, s->sc.clear);
	tb_ref_draw_desc d = tb_reflector_cube_ref_draw(&s->sc, &s->u, &s->ref_cube.tex, s->cube_sampler);
	bool ok = tb_ref_draw(ref, &d) && tb_dyn_ref_balls(&s->dyn, ref, &s->sc.cam, balls, &s->keep[6]);
	if (!ok) {
		snprintf(env->reason, sizeof env->reason, "cem_dynamic: the reference rejected the draw: %s", ref->error);
		return TB_ERROR;
	}
	return TB_OK;
}

/* Image f: the device's face f against the reference's rendering of it
 * for the frame the device rendered it at. */
static tb_result image(void *sp, tb_device *dev, int index, tb_case_image *out, tb_case_env *env)
{
	state *s = sp;
	(void)dev;
	snprintf(out->name, sizeof out->name, "face_%s", tb_cube_face_names[index]);
	out->width = out->height = s->n;
	size_t bytes = (size_t)s->n * (size_t)s->n * 4;
	if (!s->have_device || !(out->rendered = malloc(bytes)) ||
	    !(out->ref = ref_face(s, index, s->shown[index]))) {
		snprintf(env->reason, sizeof env->reason, "cem_dynamic: face %s: %s", tb_cube_face_names[index],
			 s->have_device ? "out of memory, or the reference rejected it" : "not read back");
		return TB_ERROR;
	}
	memcpy(out->rendered, s->dev_faces[index][0], bytes);
	return TB_OK;
}

/* With mipmaps: each face's generated chain, judged as mipmap_auto judges
 * one (level 0 is the face the device rendered, judged as an image). */
static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	(void)dev;
	if (s->levels < 2)
		return TB_STATUS_PASS;
	cJSON *chains = cJSON_AddObjectToObject(env->metrics, "face_mipmaps");
	tb_status worst = TB_STATUS_PASS;
	for (int f = 0; f < 6; f++) {
		char why[TB_ERR_LEN] = "";
		tb_status st = tb_mip_check_generated(s->dev_faces[f], s->dev_faces[f][0], NULL, s->n, s->n, s->levels,
						      cJSON_AddObjectToObject(chains, tb_cube_face_names[f]), why, sizeof why);
		if (tb_status_rank(st) > tb_status_rank(worst)) {
			worst = st;
			snprintf(env->reason, sizeof env->reason, "face %s's mipmaps: %.400s", tb_cube_face_names[f], why);
		}
	}
	return worst;
}

/* The ray-traced ideal of the frame: the balls where they are now. */
static tb_result ideal(void *sp, uint8_t *out, const char **method, tb_case_env *env)
{
	state *s = sp;
	tb_env_ball balls[TB_DYN_BALLS];
	tb_dyn_balls(env->frame, balls);
	*method = "ray-traced: the true reflector, 4x4 rays a pixel, each ray meeting the balls where they are in "
		  "this frame or taking the environment function; a torus reflects itself once";
	return tb_reflector_ideal_balls(&s->sc, balls, TB_DYN_BALLS, out, env->width, env->height, env->reason,
					sizeof env->reason)
		       ? TB_OK
		       : TB_ERROR;
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	for (int k = 0; k < SWEEPS; k++) {
		for (int f = 0; f < 6; f++)
			tb_destroy_target(dev, s->sweep_target[k][f]);
		tb_destroy_texture(dev, s->sweep_cube[k]);
	}
	for (int f = 0; f < 6; f++)
		tb_destroy_target(dev, s->face_target[f]);
	tb_destroy_target(dev, s->scratch);
	tb_destroy_sampler(dev, s->cube_smp);
	tb_destroy_texture(dev, s->cube);
	tb_dyn_gpu_destroy(&s->dg, dev);
	tb_reflector_gpu_destroy(&s->gpu, dev);
}

const tb_technique tb_technique_cem_dynamic = {
	.name = "cem_dynamic",
	.summary = "dynamic cube environment mapping: six faces rendered every frame around a sphere or torus",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.animated = true,
	.check = check,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.timed_op = timed_op,
	.readback = readback,
	.reference = reference,
	.validate = validate,
	.image = image,
	.ideal = ideal,
	.destroy = destroy,
	.release = release,
};

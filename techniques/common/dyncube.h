/* dyncube.h - a cube map the device renders as the frames go (cem_dynamic's,
 * and any dynamic environment's): the cube and a target per face, the
 * update schedule, the timed face passes and the face-size sweep, the
 * faces read back after the verified frame, and their verification.
 *
 * Update schedule (option `update`): every_frame renders the six faces
 * every frame; one_face_per_frame renders face (frame mod 6) only; every_n
 * all six on frames that are multiples of `n`. The first frame a case
 * draws, and a frame whose index is below a face's (the harness's
 * verification sequence starting again from 0), renders all six, so no
 * face is ever undefined or from another sequence. With mipmaps the API
 * generates them after the face passes of a frame that changed a face.
 *
 * Verification, the cube's part:
 * - each face read back (tb_texture_read, right after the frame, by
 *   tb_dcube_readback) is an image of its own ("face_posx", ...) judged
 *   against the reference's rendering of that face for the frame the
 *   device rendered it at (so a face rendered from the wrong camera, or
 *   with an old scene, fails there);
 * - the final image's reference samples the faces the device produced
 *   (its own chain of levels too, tb_dcube_final_cube): the lookups are
 *   judged on what the device really had;
 * - with mipmaps, each face's generated chain is judged as mipmap_auto
 *   judges one (bench/judge/mipcheck.h, tb_dcube_validate).
 * Without a device (goldens) the reference renders the faces itself, for
 * the frame's schedule, with box mipmaps.
 *
 * Cost (timed operations): 0 "faces", the six face passes (and the
 * mipmaps) alone; 1 the technique's own (its final pass, say); with
 * cost=on, 2.. "sweep_faceN": the six passes into an N x N cube, N = 16 ..
 * 1024 (the face-size sweep).
 *
 *   prepare:  tb_dcube_prepare(&s->c, "cem_dynamic", p, n, trilinear, "final", env);
 *             s->c.face = my_face; s->c.ref_face = my_ref_face; s->c.ctx = s;
 *   create:   tb_dcube_create(&s->c, dev, env);
 *   draw:     tb_dcube_draw(&s->c, dev, env), then sample s->c.tex
 *   a state whose first member is its tb_dcube takes tb_dcube_state_readback,
 *   _image and _validate as its own
 *   destroy:  tb_dcube_destroy(&s->c, dev);   release: tb_dcube_free(&s->c);
 *
 * Ownership: a tb_dcube is plain data inside the technique's state; it
 * owns its GPU objects (tb_dcube_destroy) and the faces read back
 * (tb_dcube_free); both are safe on a zeroed or partly made one, and twice.
 */
#ifndef TB_TECH_DYNCUBE_H
#define TB_TECH_DYNCUBE_H

#include "bench/ref/ref.h"
#include "bench/run/run.h"

enum { TB_DCUBE_EVERY_FRAME, TB_DCUBE_ONE_FACE, TB_DCUBE_EVERY_N };

#define TB_DCUBE_SWEEP_MIN 16
#define TB_DCUBE_SWEEP_MAX 1024
#define TB_DCUBE_SWEEPS 7 /* 16 .. 1024 */

/* The options tb_dcube_prepare reads: update, n, cost. */
#define TB_OPTION_DCUBE_UPDATE                                                                                         \
	{ .name = "update", .role = TB_ROLE_VARIANT, .def = "every_frame", .allowed = "every_frame|one_face_per_frame|every_n",               \
	  .map = TB_MAP(TB_DCUBE_EVERY_FRAME, TB_DCUBE_ONE_FACE, TB_DCUBE_EVERY_N), .omit_default = true,            \
	  .help = "which faces a frame renders: all six, face (frame mod 6), or all six every n-th frame" }
#define TB_OPTION_DCUBE_N                                                                                              \
	{ .name = "n", .role = TB_ROLE_VARIANT, .def = "4", .min = 2, .max = 60, .omit_default = true, .case_prefix = "n",                    \
	  .help = "with update=every_n: the faces are rendered on frames that are multiples of n (2..60)" }
#define TB_OPTION_DCUBE_COST                                                                                           \
	{ .name = "cost", .role = TB_ROLE_CONTROL, .def = "off", .allowed = "off|on", .map = TB_MAP(false, true), .omit_default = true,       \
	  .case_prefix = "cost_",                                                                                      \
	  .help = "also time the six face passes at every face size 16 to 1024 (the face-size sweep)" }

/* The device renders face f of the scene as of frame `frame` into target
 * (its own pass); the reference's rendering of it (n x n,
 * tb_ref_target_create'd; NULL on failure). ctx: the technique's. */
typedef bool (*tb_dcube_face_fn)(void *ctx, tb_device *dev, tb_target target, int face, int frame);
typedef tb_ref_target *(*tb_dcube_ref_face_fn)(void *ctx, int face, int frame);

typedef struct tb_dcube {
	const char *name;            /* the technique, in reasons */
	int n, levels, update, every;
	bool cost;
	tb_dcube_face_fn face;
	tb_dcube_ref_face_fn ref_face;
	void *ctx;
	int face_frame[6];           /* the frame each device face was last rendered for; -1: never */
	/* read back after the frame (tb_dcube_readback) */
	bool have_device;
	int shown[6];                /* face_frame then */
	uint8_t *faces[6][TB_MAX_LEVELS];
	/* GPU side */
	tb_texture tex;
	tb_target target[6];
	int sweep_count;
	tb_texture sweep_tex[TB_DCUBE_SWEEPS];
	tb_target sweep_target[TB_DCUBE_SWEEPS][6];
} tb_dcube;

/* n is for update=every_n alone (the option check of a technique that
 * declares them). */
bool tb_dcube_check(const tb_params *p, const char *name, char *err, size_t errlen);
/* Reads update, n and cost; the cube's side n, mipmapped or not; declares
 * the six images and the timed operations (op 1 named own_op); metrics
 * face_size and face_levels. False when out of room for the operations. */
bool tb_dcube_prepare(tb_dcube *c, const char *name, const tb_params *p, int n, bool mipmaps, const char *own_op,
		      tb_case_env *env);
/* The cube, its targets and (cost=on) the sweep's cubes. */
tb_result tb_dcube_create(tb_dcube *c, tb_device *dev, tb_case_env *env);
/* The frame's face passes by the schedule, then the mipmaps. */
tb_result tb_dcube_draw(tb_dcube *c, tb_device *dev, tb_case_env *env);
/* Timed operation 0 or 2..: the six faces of the cube or of a sweep's. */
bool tb_dcube_timed_op(tb_dcube *c, tb_device *dev, int index, int frame);
/* The frame a face shows at frame `frame` by the schedule alone. */
int tb_dcube_scheduled(const tb_dcube *c, int face, int frame);
/* The cube the final image's reference samples (see above). */
bool tb_dcube_final_cube(tb_dcube *c, int frame, tb_mip_cube *cube);
tb_result tb_dcube_readback(tb_dcube *c, tb_device *dev, tb_case_env *env);
tb_result tb_dcube_image(tb_dcube *c, int index, tb_case_image *out, tb_case_env *env);
tb_status tb_dcube_validate(tb_dcube *c, tb_case_env *env);
void tb_dcube_destroy(tb_dcube *c, tb_device *dev);
void tb_dcube_free(tb_dcube *c);

/* A technique's readback, image and validate for a state whose first
 * member is its tb_dcube. */
tb_result tb_dcube_state_readback(void *state, tb_device *dev, tb_case_env *env);
tb_result tb_dcube_state_image(void *state, tb_device *dev, int index, tb_case_image *out, tb_case_env *env);
tb_status tb_dcube_state_validate(void *state, tb_device *dev, tb_case_env *env);

#endif

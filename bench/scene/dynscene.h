/* dynscene.h - what a dynamic cube map sees around the reflector
 * (cem_dynamic, issue 9): the environment at infinity and a few balls near
 * the reflector that move with the frame index, rendered into one cube face
 * from the reflector's centre, on the device and in the reference alike.
 *
 * What: the environment behind a face is a quad over the whole face whose
 * pixels look the environment function (bench/scene/envscene.h) up in a
 * static cube made from it at the dynamic cube's own size (the "sky"); the
 * balls (TB_DYN_BALLS, tb_env_ball) orbit the reflector, one of them
 * always above it (in face +Y), each lit by the sun. The face cameras are
 * SPEC.md's (tb_cube_face_look / tb_cube_face_up). The same balls, drawn
 * with the main camera, stand beside the reflector in the final image; the
 * ray-traced ideal meets them too (tb_env_ideal_desc.balls).
 * Why here: the scene is data and twins, like the floor and the reflector;
 * cem_dynamic keeps the cube, its update schedule and its verdicts.
 *
 *   tb_dyn_scene ds;
 *   if (!tb_dyn_scene_init(&ds, 256, err, sizeof err)) ...
 *   tb_env_ball balls[TB_DYN_BALLS];
 *   tb_dyn_balls(frame, balls);
 *   tb_camera cam = tb_dyn_face_camera(2, NULL);              // +Y
 *   tb_ref_target *face = tb_ref_target_create(256, 256);
 *   tb_dyn_ref_uniforms keep;                                 // outlives face
 *   tb_dyn_ref_face(&ds, face, &cam, balls, &keep);           // the reference's face
 *   tb_dyn_gpu g;
 *   tb_dyn_gpu_create(&g, &ds, dev);                          // false: tb_device_error(dev)
 *   tb_dyn_gpu_face(&g, dev, face_target, &cam, balls);       // one pass into the face
 *   ...
 *   tb_dyn_gpu_destroy(&g, dev);
 *   tb_dyn_scene_free(&ds);
 *
 * Ownership: the scene owns its environment cube and ball mesh
 * (tb_dyn_scene_free, safe on a zeroed or failed one); the GPU side owns
 * what tb_dyn_gpu_create made (tb_dyn_gpu_destroy copes with a partial one).
 */
#ifndef TB_DYNSCENE_H
#define TB_DYNSCENE_H

#include "bench/ref/ref.h"
#include "bench/render/render.h"
#include "bench/scene/envscene.h"
#include "bench/scene/mesh_gpu.h"

#define TB_DYN_BALLS 3

/* The balls at frame `frame` (any integer): each turns about the y axis
 * by a fixed angle per frame (a few degrees, different for each, one of
 * them the other way), so that consecutive frames differ by pixels in
 * every face a ball is in, and the ball above the reflector is in face +Y
 * at every frame. */
void tb_dyn_balls(int frame, tb_env_ball out[TB_DYN_BALLS]);

/* Face f's camera at the origin: look tb_cube_face_look[f], up up (NULL:
 * tb_cube_face_up[f]; another only for the planted wrong-up defect), 90
 * degrees, aspect 1, near 0.1, far 20. */
tb_camera tb_dyn_face_camera(int face, const float *up);

typedef struct tb_dyn_scene {
	int env_size;          /* the environment cube's side */
	tb_mip_cube env;       /* level 0 of the environment function's faces */
	tb_sampler_desc env_sampler; /* LINEAR, no mipmaps, clamped, seamless */
	tb_mesh ball;          /* the unit sphere every ball is drawn from */
	float quad[4 * 2];     /* the sky quad's corners in NDC */
	uint32_t quad_indices[6];
} tb_dyn_scene;

/* The scene with an env_size environment cube (1 .. TB_ENV_MAX_SIZE); false
 * with the reason in err (out of memory, a size out of range). */
bool tb_dyn_scene_init(tb_dyn_scene *s, int env_size, char *err, size_t errlen);
void tb_dyn_scene_free(tb_dyn_scene *s);

/* std140 twins of the Params blocks of shaders/cem_dynamic/sky.* and ball.*. */
typedef struct tb_dyn_sky_uniforms {
	float right[4], up[4], look[4]; /* the face camera's axes: a pixel looks along look + x right + y up */
} tb_dyn_sky_uniforms;

typedef struct tb_dyn_ball_uniforms {
	float view_proj[16];
	float center_radius[4];
	float color[4];
	float sun[4];
} tb_dyn_ball_uniforms;

/* The uniforms a reference draw of the scene points to: the caller's, and
 * they must outlive the target (the verifier reruns the shaders). */
typedef struct tb_dyn_ref_uniforms {
	tb_dyn_sky_uniforms sky;
	tb_dyn_ball_uniforms balls[TB_DYN_BALLS];
} tb_dyn_ref_uniforms;

/* The reference: one face (ref is the face's size) seen by cam: the sky,
 * then the balls, depth-tested (balls NULL: none, here and below); false
 * with ref->error set. */
bool tb_dyn_ref_face(const tb_dyn_scene *s, tb_ref_target *ref, const tb_camera *cam,
		     const tb_env_ball balls[TB_DYN_BALLS], tb_dyn_ref_uniforms *keep);
/* The balls alone, with cam, into what ref already holds (the final image). */
bool tb_dyn_ref_balls(const tb_dyn_scene *s, tb_ref_target *ref, const tb_camera *cam,
		      const tb_env_ball balls[TB_DYN_BALLS], tb_dyn_ref_uniforms *keep);

typedef struct tb_dyn_gpu {
	tb_texture env_tex;
	tb_sampler env_smp;
	tb_mesh_gpu ball;
	tb_buffer quad_vb, quad_ib;
	tb_program sky_prog, ball_prog;
} tb_dyn_gpu;

bool tb_dyn_gpu_create(tb_dyn_gpu *g, const tb_dyn_scene *s, tb_device *dev);
/* One pass into target (a cube face): the sky, then the balls. */
bool tb_dyn_gpu_face(const tb_dyn_gpu *g, tb_device *dev, tb_target target, const tb_camera *cam,
		     const tb_env_ball balls[TB_DYN_BALLS]);
/* The balls alone, with cam, inside a pass the caller opened. */
bool tb_dyn_gpu_balls(const tb_dyn_gpu *g, tb_device *dev, const tb_camera *cam,
		      const tb_env_ball balls[TB_DYN_BALLS]);
void tb_dyn_gpu_destroy(tb_dyn_gpu *g, tb_device *dev);

#endif

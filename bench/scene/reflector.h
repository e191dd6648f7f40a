/* reflector.h - the scene the environment-mapping techniques share (issue
 * 9): a reflective sphere or torus at the origin, a camera at one of three
 * views, a base texture, and the ray-traced ideal of it all.
 *
 * What: the mesh (tb_mesh_sphere / tb_mesh_torus) and its analytic twin
 * for the ray tracer (tb_env_reflector), the camera, the base texture
 * (64x64, smooth bands, periodic; unit 0 of the techniques, LINEAR, no
 * mipmaps), the clear colour, and tb_reflector_ideal: the true surface,
 * each reflected ray taking the environment (the function of
 * bench/scene/envscene.h, or given cube faces), mixed with the base
 * texture by the reflection factor; the torus reflects itself once.
 * Why here: sem, cem_static and cem_dynamic differ in how they find the
 * environment's colour, not in the scene.
 *
 *   tb_reflector_scene sc;
 *   if (!tb_reflector_scene_init(&sc, TB_ENV_TORUS, TB_VIEW_FRONT, w, h, 0.8f, err, sizeof err)) ...
 *   ... draw sc.mesh with sc.cam.view_proj, sc.eye, sc.base ...
 *   tb_reflector_ideal(&sc, NULL, out, w, h, err, sizeof err);
 *   tb_reflector_scene_free(&sc);
 *
 * Ownership: the scene owns its mesh (tb_reflector_scene_free; safe on a
 * zeroed or failed scene); everything else is plain data inside it.
 */
#ifndef TB_REFLECTOR_H
#define TB_REFLECTOR_H

#include "bench/ref/ref.h"
#include "bench/scene/envscene.h"
#include "bench/scene/mesh_gpu.h"

enum { TB_VIEW_FRONT, TB_VIEW_SIDE, TB_VIEW_ABOVE };

/* The options every reflector technique declares: object and view. */
#define TB_OPTION_OBJECT                                                                                               \
	{ .name = "object", .def = "sphere", .allowed = "sphere|torus", .map = TB_MAP(TB_ENV_SPHERE, TB_ENV_TORUS),    \
	  .help = "the reflector: a sphere, or a torus (whose inner side should see itself: a limit of "             \
		  "environment mapping the ideal shows)" }
#define TB_OPTION_VIEW                                                                                                 \
	{ .name = "view", .def = "front", .allowed = "front|side|above",                                             \
	  .map = TB_MAP(TB_VIEW_FRONT, TB_VIEW_SIDE, TB_VIEW_ABOVE), .omit_default = true, .case_prefix = "view_",     \
	  .help = "where the camera is: front (on +z, the view a sphere map is made for), side, above" }

/* The reflection factor and the environment lookup's LOD bias (the
 * source document's lodBias), declared alike by the cube-map techniques. */
#define TB_OPTION_MIX                                                                                                  \
	{ .name = "mix", .def = "0.8", .min = 0, .max = 1, .omit_default = true, .case_prefix = "mix",               \
	  .help = "the reflection factor: 0 the base texture only, 1 the reflection only" }
#define TB_OPTION_BIAS                                                                                                 \
	{ .name = "bias", .role = TB_ROLE_VARIANT, .def = "0", .min = -4, .max = 4, .omit_default = true, .case_prefix = "bias_",             \
	  .help = "LOD bias of the environment lookup, a number in [-4, 4]" }

#define TB_REFLECTOR_BASE 64 /* the base texture's side */

typedef struct tb_reflector_scene {
	tb_env_shape shape;
	tb_mesh mesh;
	tb_env_reflector reflector;
	tb_camera cam;
	float eye[3];
	float mix;                       /* the reflection factor */
	float clear[4];
	uint8_t base[TB_REFLECTOR_BASE * TB_REFLECTOR_BASE * 4];
	tb_ref_texture ref_base;         /* views base */
	tb_sampler_desc base_sampler;
} tb_reflector_scene;

/* The scene for a width x height target; false with the reason in err
 * (out of memory). */
bool tb_reflector_scene_init(tb_reflector_scene *s, tb_env_shape shape, int view, int width, int height, float mix,
			     char *err, size_t errlen);
void tb_reflector_scene_free(tb_reflector_scene *s);

/* The GPU side every reflector technique has: the base texture with its
 * sampler (unit 0), the mesh and the program; the technique adds its
 * environment (unit 1). */
typedef struct tb_reflector_gpu {
	tb_texture base_tex;
	tb_sampler base_smp;
	tb_mesh_gpu mesh;
	tb_program prog;
} tb_reflector_gpu;

/* Makes them, the program from pd with the mesh's position, texture
 * coordinate and normal attributes; false: tb_device_error(dev) says why
 * (tb_reflector_gpu_destroy frees what was made). */
bool tb_reflector_gpu_create(tb_reflector_gpu *g, const tb_reflector_scene *s, tb_device *dev, tb_program_desc *pd);
/* One pass on target: the scene's clear, then the mesh drawn with d, whose
 * program and geometry this fills in, and unit 0 (the base texture) when
 * the technique left it empty. */
bool tb_reflector_gpu_draw(const tb_reflector_gpu *g, const tb_reflector_scene *s, tb_device *dev, tb_target target,
			   tb_draw_desc *d);
/* The same draw inside a pass the caller opened (to add more draws). */
bool tb_reflector_gpu_submit(const tb_reflector_gpu *g, tb_device *dev, tb_draw_desc *d);
void tb_reflector_gpu_destroy(tb_reflector_gpu *g, tb_device *dev);

/* The cube-mapping reflector of cem_static and cem_dynamic: the program
 * shaders/reflector/reflect.* (the base texture on unit 0, the cube on
 * unit 1 along R = I - 2 (N.I) N in world space with the LOD bias, mixed by
 * the reflection factor) and its C twins. */
typedef struct tb_reflector_cube_uniforms { /* std140 twin of its Params block */
	float mvp[16];
	float view[16];
	float eye[4];
	float mix_bias[4];
} tb_reflector_cube_uniforms;

/* The uniforms for the scene's camera and reflection factor, with bias. */
tb_reflector_cube_uniforms tb_reflector_cube_uniforms_make(const tb_reflector_scene *s, float bias);
/* Its program (depth test, back faces culled); defines: the planted
 * DEFECT_EYE_SPACE_R or NULL. */
tb_program_desc tb_reflector_cube_program(const char *defines);
/* The reference's draw of the reflector with the C twins, sampling cube
 * with cube_sampler; u must outlive the draw. */
tb_ref_draw_desc tb_reflector_cube_ref_draw(const tb_reflector_scene *s, const tb_reflector_cube_uniforms *u,
					    const tb_ref_texture *cube, tb_sampler_desc cube_sampler);

/* The ray-traced ideal (RGBA8, row 0 = NDC y = -1): 4x4 rays a pixel; the
 * environment from env_cube (level 0, bilinear, seamless) when given, else
 * from tb_env_color. */
bool tb_reflector_ideal(const tb_reflector_scene *s, const tb_ref_texture *env_cube, uint8_t *out, int width,
			int height, char *err, size_t errlen);
/* The same with balls near the reflector (cem_dynamic), from the
 * environment function. */
bool tb_reflector_ideal_balls(const tb_reflector_scene *s, const tb_env_ball *balls, int ball_count, uint8_t *out,
			      int width, int height, char *err, size_t errlen);
/* One line on how that ideal is made, for the results. */
const char *tb_reflector_ideal_method(bool env_cube);

#endif

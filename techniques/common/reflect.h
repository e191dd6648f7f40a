/* reflect.h - the lifecycle the environment-mapping techniques share
 * (sem, cem_static, cem_dynamic): the reflector scene (bench/scene/
 * reflector.h: mesh, camera, base texture on unit 0), its GPU side, the
 * environment's texture and sampler on unit 1 (unit 0, alone, through the
 * fixed-function stage of variant=fixed), the pass that draws it, the
 * ray-traced ideal, and the teardown.
 * Why here: the three differ in how they make and look up the environment,
 * not in the scene around it.
 *
 *   prepare:   if (!tb_reflect_init(&s->r, "sem", p, mix, env)) ...release, TB_ERROR;
 *              s->r.env_sampler = tb_reflect_sampler(TB_REFLECT_TRILINEAR, false, false);
 *   create:    s->r.env_tex = tb_make_texture(...); upload;
 *              if (!tb_reflect_create(&s->r, dev, &pd, NULL)) ... tb_case_device_failure
 *   draw:      return tb_reflect_draw(&s->r, dev, target, &s->u, sizeof s->u, NULL, env);
 *   a state whose first member is its tb_reflect takes tb_reflect_state_destroy
 *   (and tb_reflect_state_ideal: the environment function) as its own
 *   release:   tb_reflect_free(&s->r);
 *
 * Ownership: a tb_reflect is plain data inside the technique's state; it
 * owns the scene's mesh (tb_reflect_free) and, once made, the GPU objects
 * and env_tex (tb_reflect_destroy: safe after a partial create and twice).
 */
#ifndef TB_TECH_REFLECT_H
#define TB_TECH_REFLECT_H

#include "bench/ref/ref.h"
#include "bench/run/run.h"
#include "bench/scene/scene.h"

/* balls=on: the dynamic scene's balls (bench/scene/dynscene.h), moving with
 * the frame, beside the reflector: drawn with the main camera and met by
 * the ideal's rays. A map of the still environment (sem, cem_static)
 * cannot show them, which its quality against that ideal says; a dynamic
 * cube map renders them into its faces. The option is a scene's: the
 * reflections' family has a still scene and a moving one (docs/choosing.md). */
#define TB_OPTION_BALLS(def_)                                                                                          \
	{ .name = "balls", .def = def_, .allowed = "off|on", .map = TB_MAP(false, true), .omit_default = true,        \
	  .case_prefix = "balls_",                                                                                    \
	  .help = "the dynamic scene's three moving balls beside the reflector (drawn, and seen by the ideal's "     \
		  "reflected rays), or the still environment alone" }

/* The environment's filters: NEAREST, LINEAR, LINEAR_MIPMAP_LINEAR. */
enum { TB_REFLECT_NEAREST, TB_REFLECT_LINEAR, TB_REFLECT_TRILINEAR };

typedef struct tb_reflect {
	tb_reflector_scene sc;       /* the reflector, camera, base texture */
	const char *name;            /* the technique, in reasons */
	bool fixed;                  /* variant=fixed: the environment alone, fixed-function (gl:compat) */
	tb_sampler_desc env_sampler; /* the environment's, as the reference samples it */
	float tex_matrix[16];        /* the inverse view rotation: eye-space R to world space */
	/* GPU side */
	tb_reflector_gpu gpu;        /* base texture, mesh, program */
	tb_texture env_tex;          /* made by the technique, freed here */
	tb_sampler env_smp;
	/* the dynamic scene (balls=on, and cem_dynamic's faces) */
	bool balls;                  /* balls=on */
	bool dyn_ready;              /* dyn made (tb_reflect_dyn) */
	tb_dyn_scene dyn;
	tb_dyn_gpu dg;               /* made by tb_reflect_create once dyn is */
	tb_dyn_ref_uniforms keep;    /* the reference's final-image balls point here */
} tb_reflect;

/* The option check of variant=fixed (the fixed-function stage draws the
 * environment alone): true where the case fits, else false with "NAME:
 * variant=fixed draws WHAT (expected EXPECTED; got O=V, ...)" for the
 * options named in got (NULL-terminated). */
bool tb_reflect_check_fixed(const tb_params *p, bool fits, const char *what, const char *expected,
			    const char *const *got, char *err, size_t errlen);
/* The scene of the case's object, view and balls (TB_OPTION_BALLS; the
 * case is then animated: env->animated), mixed by mix; false with the
 * reason in env->reason. With balls=on a technique that draws through
 * tb_reflect_draw gets the balls there, in tb_reflect_ref_balls and in
 * the ideal, once it has made the dynamic scene (tb_reflect_dyn). */
bool tb_reflect_init(tb_reflect *r, const char *name, const tb_params *p, float mix, tb_case_env *env);
/* The dynamic scene with an env_size environment cube (its sky, for a
 * dynamic cube's faces; 1 where only the balls are drawn), made once
 * (seconds at 1024: on first use, not in prepare); false with the reason. */
bool tb_reflect_dyn(tb_reflect *r, int env_size, tb_case_env *env);
/* The frame's balls (none with balls=off) with the main camera, inside a
 * pass the caller opened; and the same into the reference's target. */
bool tb_reflect_gpu_balls(const tb_reflect *r, tb_device *dev, int frame);
bool tb_reflect_ref_balls(tb_reflect *r, tb_ref_target *ref, int frame);
/* The frame's balls for dynscene's calls: out, or NULL with balls=off. */
const tb_env_ball *tb_reflect_balls_of(const tb_reflect *r, int frame, tb_env_ball out[TB_DYN_BALLS]);
/* The environment's sampler: clamped to its edges; cube adds r (and
 * seamless filtering when asked). */
tb_sampler_desc tb_reflect_sampler(int filter, bool cube, bool seamless);
/* The base texture, mesh and program (pd), and env_smp from device_sampler
 * (NULL: env_sampler); false: tb_device_error(dev) says why. */
bool tb_reflect_create(tb_reflect *r, tb_device *dev, tb_program_desc *pd, const tb_sampler_desc *device_sampler);
/* One pass: the reflector with uniforms u and the environment on unit 1
 * (and the balls with balls=on);
 * with r->fixed the environment alone on unit 0, the camera's matrices as
 * the fixed-function stage's and tex_matrix (NULL: none) as its texture
 * matrix. TB_ERROR with "NAME: <device error>" in env->reason. */
tb_result tb_reflect_draw(const tb_reflect *r, tb_device *dev, tb_target target, const void *u, size_t size,
			  const float *tex_matrix, tb_case_env *env);
/* The reference's draw d of the fixed-function stage: env alone on unit 0. */
void tb_reflect_ref_fixed(const tb_reflect *r, tb_ref_draw_desc *d, const tb_ref_texture *env);
/* The same with the C twins of GL_REFLECTION_MAP texture generation and
 * r->tex_matrix as the texture matrix: d's shaders, uniforms (r) and the
 * cube env on unit 0. */
void tb_reflect_ref_reflection_map(const tb_reflect *r, tb_ref_draw_desc *d, const tb_ref_texture *env);
/* The ray-traced ideal: the true reflector, each reflected ray looking up
 * env_cube (level 0) or, NULL, the environment function, and with
 * balls=on meeting the balls of env->frame first (env_cube must be NULL). */
tb_result tb_reflect_ideal(const tb_reflect *r, const tb_ref_texture *env_cube, uint8_t *out, const char **method,
			   tb_case_env *env);
void tb_reflect_destroy(tb_reflect *r, tb_device *dev);
void tb_reflect_free(tb_reflect *r);

/* A technique's destroy and ideal (the environment function) for a state
 * whose first member is its tb_reflect. */
void tb_reflect_state_destroy(void *state, tb_device *dev);
tb_result tb_reflect_state_ideal(void *state, uint8_t *out, const char **method, tb_case_env *env);

#endif

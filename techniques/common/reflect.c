/* reflect.c - the environment-mapping techniques' shared lifecycle
 * (techniques/common/reflect.h). */
#include "techniques/common/reflect.h"

#include <stdio.h>
#include <string.h>

bool tb_reflect_check_fixed(const tb_params *p, bool fits, const char *what, const char *expected,
			    const char *const *got, char *err, size_t errlen)
{
	if (fits)
		return true;
	int n = snprintf(err, errlen, "%s: variant=fixed draws %s (expected %s; got", p->technique, what, expected);
	for (int k = 0; got[k] && n >= 0 && (size_t)n < errlen; k++)
		n += snprintf(err + n, errlen - (size_t)n, "%s %s=%s", k ? "," : "", got[k], tb_param_text(p, got[k]));
	if (n >= 0 && (size_t)n < errlen)
		snprintf(err + n, errlen - (size_t)n, ")");
	return false;
}

bool tb_reflect_init(tb_reflect *r, const char *name, const tb_params *p, float mix, tb_case_env *env)
{
	r->name = name;
	r->balls = tb_param_enum(p, "balls");
	env->animated |= r->balls; /* the balls move with the frame */
	bool ok = tb_reflector_scene_init(&r->sc, tb_param_enum(p, "object"), tb_param_enum(p, "view"), env->width,
				       env->height, mix, env->reason, sizeof env->reason);
	memcpy(r->tex_matrix, r->sc.cam.inv_view.m, sizeof r->tex_matrix);
	r->tex_matrix[12] = r->tex_matrix[13] = r->tex_matrix[14] = 0; /* the rotation alone */
	return ok;
}

bool tb_reflect_dyn(tb_reflect *r, int env_size, tb_case_env *env)
{
	if (!r->dyn_ready)
		r->dyn_ready = tb_dyn_scene_init(&r->dyn, env_size, env->reason, sizeof env->reason);
	return r->dyn_ready;
}

const tb_env_ball *tb_reflect_balls_of(const tb_reflect *r, int frame, tb_env_ball out[TB_DYN_BALLS])
{
	if (!r->balls)
		return NULL;
	tb_dyn_balls(frame, out);
	return out;
}

bool tb_reflect_gpu_balls(const tb_reflect *r, tb_device *dev, int frame)
{
	tb_env_ball balls[TB_DYN_BALLS];
	return !r->balls || tb_dyn_gpu_balls(&r->dg, dev, &r->sc.cam, tb_reflect_balls_of(r, frame, balls));
}

bool tb_reflect_ref_balls(tb_reflect *r, tb_ref_target *ref, int frame)
{
	tb_env_ball balls[TB_DYN_BALLS];
	return !r->balls || tb_dyn_ref_balls(&r->dyn, ref, &r->sc.cam, tb_reflect_balls_of(r, frame, balls), &r->keep);
}

tb_sampler_desc tb_reflect_sampler(int filter, bool cube, bool seamless)
{
	tb_filter fl = filter == TB_REFLECT_NEAREST ? TB_FILTER_NEAREST : TB_FILTER_LINEAR;
	tb_sampler_desc d = { .mag_filter = fl, .min_filter = fl,
			      .mip_filter = filter == TB_REFLECT_TRILINEAR ? TB_MIP_LINEAR : TB_MIP_NONE,
			      .wrap_s = TB_WRAP_CLAMP_TO_EDGE, .wrap_t = TB_WRAP_CLAMP_TO_EDGE,
			      .seamless_cube = seamless };
	if (cube)
		d.wrap_r = TB_WRAP_CLAMP_TO_EDGE;
	return tb_sampler_desc_defaults(&d);
}

bool tb_reflect_create(tb_reflect *r, tb_device *dev, tb_program_desc *pd, const tb_sampler_desc *device_sampler)
{
	if (!tb_reflector_gpu_create(&r->gpu, &r->sc, dev, pd) || (r->dyn_ready && !tb_dyn_gpu_create(&r->dg, &r->dyn, dev)))
		return false;
	r->env_smp = tb_make_sampler(dev, device_sampler ? device_sampler : &r->env_sampler);
	return r->env_smp.id != 0;
}

tb_result tb_reflect_draw(const tb_reflect *r, tb_device *dev, tb_target target, const void *u, size_t size,
			  const float *tex_matrix, tb_case_env *env)
{
	tb_binding environment = { r->env_tex, r->env_smp };
	tb_draw_desc d = { .uniforms = u, .uniforms_size = size, .textures = { [1] = environment } };
	if (r->fixed) { /* one unit: the environment alone */
		d.textures[0] = environment;
		d.textures[1] = (tb_binding){ 0 };
		memcpy(d.ff_modelview, r->sc.cam.view.m, sizeof d.ff_modelview);
		memcpy(d.ff_projection, r->sc.cam.proj.m, sizeof d.ff_projection);
		if (tex_matrix)
			memcpy(d.ff_texture, tex_matrix, sizeof d.ff_texture);
	}
	if (!tb_pass_begin(dev, target, r->sc.clear) || !tb_reflector_gpu_submit(&r->gpu, dev, &d) ||
	    !tb_reflect_gpu_balls(r, dev, env->frame) || !tb_pass_end(dev))
		return tb_case_device_failure(env, dev, r->name);
	return TB_OK;
}

void tb_reflect_ref_fixed(const tb_reflect *r, tb_ref_draw_desc *d, const tb_ref_texture *env)
{
	d->textures[0] = env;
	d->textures[1] = NULL;
	d->samplers[0] = r->env_sampler;
}

/* C twins of the fixed-function stage's GL_REFLECTION_MAP (GL
 * compatibility 2.12.4): per vertex, u the unit eye-space position, n the
 * eye-space normal (the view is a rotation and a translation, the mesh's
 * normals unit: no GL_NORMALIZE needed), r = u - 2 n (n . u), then the
 * texture matrix takes r to world space; (s, t, r) interpolated; REPLACE
 * with the cube's texel. Hand twins: the stage has no source to share. */
static void reflection_map_vs(const void *rp, const float *v, tb_ref_vertex_out *out)
{
	const tb_reflect *r = rp;
	const tb_camera *cam = &r->sc.cam;
	tb_mat4_apply(cam->view_proj, &v[TB_MESH_POSITION], 1, out->clip);
	float pe[4], u[3], n[3], rv[3], rw[4];
	tb_mat4_apply(cam->view, &v[TB_MESH_POSITION], 1, pe);
	tb_vec3_store(tb_vec3_normalize(tb_vec3_load(pe)), u);
	tb_vec3_store(tb_mat3_apply(tb_mat3_from_mat4(cam->view), tb_vec3_load(&v[TB_MESH_NORMAL])), n);
	tb_ref_reflect(u, n, rv);
	tb_mat4 tm;
	memcpy(tm.m, r->tex_matrix, sizeof tm.m);
	tb_mat4_apply(tm, rv, 0, rw);
	memcpy(out->var, rw, 3 * sizeof(float));
}

static void reflection_map_fs(const void *rp, tb_ref_frag *f, float out[4])
{
	(void)rp;
	tb_ref_texture_cube(f, 0, f->var, 0, out);
}

void tb_reflect_ref_reflection_map(const tb_reflect *r, tb_ref_draw_desc *d, const tb_ref_texture *env)
{
	d->vs = reflection_map_vs;
	d->fs = reflection_map_fs;
	d->uniforms = r;
	d->varyings = 3;
	tb_reflect_ref_fixed(r, d, env);
}

tb_result tb_reflect_ideal(const tb_reflect *r, const tb_ref_texture *env_cube, uint8_t *out, const char **method,
			   tb_case_env *env)
{
	tb_env_ball balls[TB_DYN_BALLS];
	bool ok;
	if (r->balls) {
		*method = "ray-traced: the true reflector, 4x4 rays a pixel, each ray meeting the balls where they are "
			  "in this frame or taking the environment function; a torus reflects itself once";
		ok = tb_reflector_ideal_balls(&r->sc, tb_reflect_balls_of(r, env->frame, balls), TB_DYN_BALLS, out,
					      env->width, env->height, env->reason, sizeof env->reason);
	} else {
		*method = tb_reflector_ideal_method(env_cube != NULL);
		ok = tb_reflector_ideal(&r->sc, env_cube, out, env->width, env->height, env->reason, sizeof env->reason);
	}
	return ok ? TB_OK : TB_ERROR;
}

void tb_reflect_destroy(tb_reflect *r, tb_device *dev)
{
	tb_reflector_gpu_destroy(&r->gpu, dev);
	tb_dyn_gpu_destroy(&r->dg, dev);
	tb_destroy_sampler(dev, r->env_smp);
	tb_destroy_texture(dev, r->env_tex);
	r->env_smp = (tb_sampler){ 0 };
	r->env_tex = (tb_texture){ 0 };
}

void tb_reflect_free(tb_reflect *r)
{
	tb_reflector_scene_free(&r->sc);
	tb_dyn_scene_free(&r->dyn);
	r->dyn_ready = false;
}

void tb_reflect_state_destroy(void *state, tb_device *dev)
{
	tb_reflect_destroy(state, dev);
}

tb_result tb_reflect_state_ideal(void *state, uint8_t *out, const char **method, tb_case_env *env)
{
	return tb_reflect_ideal(state, NULL, out, method, env);
}

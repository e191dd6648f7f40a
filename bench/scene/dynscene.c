/* dynscene.c - the scene a dynamic cube map sees (bench/scene/dynscene.h):
 * the balls' motion, the face cameras, the sky and ball programs and their
 * C twins. */
#include "bench/scene/dynscene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Orbits about the y axis: radius, height, the ball's radius, degrees per
 * frame, the angle at frame 0 (from +x towards -z), colour. The third ball
 * circles close above the reflector: at elevation atan(2 / 0.6), 73
 * degrees, it never leaves face +Y (whose edge is at 45). */
static const struct {
	float orbit, height, radius, deg_per_frame, phase_deg, rgb[3];
} orbits[TB_DYN_BALLS] = {
	{ 1.8f, 0.25f, 0.32f, 2.3f, 60, { 0.9f, 0.25f, 0.2f } },
	{ 2.1f, -0.45f, 0.36f, -1.7f, 200, { 0.95f, 0.8f, 0.2f } },
	{ 0.6f, 2.0f, 0.3f, 5.0f, 90, { 0.85f, 0.4f, 0.8f } },
};

void tb_dyn_balls(int frame, tb_env_ball out[TB_DYN_BALLS])
{
	for (int b = 0; b < TB_DYN_BALLS; b++) {
		/* the angle modulo 360 in double first: exact for any frame count */
		double deg = fmod(orbits[b].phase_deg + (double)orbits[b].deg_per_frame * frame, 360.0);
		double a = deg * (3.14159265358979323846 / 180.0);
		out[b] = (tb_env_ball){ .center = { orbits[b].orbit * (float)cos(a), orbits[b].height,
						    -orbits[b].orbit * (float)sin(a) },
					.radius = orbits[b].radius };
		memcpy(out[b].rgb, orbits[b].rgb, sizeof out[b].rgb);
	}
}

tb_camera tb_dyn_face_camera(int face, const float *up)
{
	const float *look = tb_cube_face_look[face];
	up = up ? up : tb_cube_face_up[face];
	return tb_camera_make(&(tb_camera_desc){ .eye = tb_v3(0, 0, 0), .target = tb_v3(look[0], look[1], look[2]),
						  .up = tb_v3(up[0], up[1], up[2]), .fovy_deg = 90, .aspect = 1,
						  .znear = 0.1f, .zfar = 20 });
}

bool tb_dyn_scene_init(tb_dyn_scene *s, int env_size, char *err, size_t errlen)
{
	memset(s, 0, sizeof *s);
	if (env_size < 1 || env_size > TB_ENV_MAX_SIZE) {
		snprintf(err, errlen, "dynamic scene: environment size %d, expected 1..%d", env_size, TB_ENV_MAX_SIZE);
		return false;
	}
	s->env_size = env_size;
	uint8_t *faces[6] = { 0 };
	bool ok = true;
	for (int f = 0; f < 6; f++)
		ok = ok && (faces[f] = malloc((size_t)env_size * (size_t)env_size * 4)) != NULL;
	ok = ok && tb_env_cube_faces(env_size, faces) &&
	     tb_mip_cube_from_faces((const uint8_t *const *)faces, env_size, 1, NULL, &s->env);
	for (int f = 0; f < 6; f++)
		free(faces[f]);
	if (!ok) {
		snprintf(err, errlen, "dynamic scene: out of memory for a %dx%d environment cube", env_size, env_size);
		tb_dyn_scene_free(s);
		return false;
	}
	s->env_sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){
		.mag_filter = TB_FILTER_LINEAR, .min_filter = TB_FILTER_LINEAR, .mip_filter = TB_MIP_NONE,
		.wrap_s = TB_WRAP_CLAMP_TO_EDGE, .wrap_t = TB_WRAP_CLAMP_TO_EDGE, .wrap_r = TB_WRAP_CLAMP_TO_EDGE,
		.seamless_cube = true });
	if (!tb_mesh_sphere(&s->ball, &(tb_mesh_desc){ .segments = 32, .rings = 16, .radius = 1 })) {
		snprintf(err, errlen, "dynamic scene: %s", s->ball.error);
		tb_dyn_scene_free(s);
		return false;
	}
	memcpy(s->quad, (float[8]){ -1, -1, 1, -1, 1, 1, -1, 1 }, sizeof s->quad);
	memcpy(s->quad_indices, (uint32_t[6]){ 0, 1, 2, 0, 2, 3 }, sizeof s->quad_indices);
	return true;
}

void tb_dyn_scene_free(tb_dyn_scene *s)
{
	tb_mip_free_cube(&s->env);
	tb_mesh_free(&s->ball);
}

/* The eye's axes in world space are the columns of the inverse view. */
static tb_dyn_sky_uniforms sky_of(const tb_camera *cam)
{
	const float *m = cam->inv_view.m;
	return (tb_dyn_sky_uniforms){ .right = { m[0], m[1], m[2], 0 }, .up = { m[4], m[5], m[6], 0 },
			       .look = { -m[8], -m[9], -m[10], 0 } };
}

static tb_dyn_ball_uniforms ball_of(const tb_camera *cam, const tb_env_ball *b)
{
	tb_dyn_ball_uniforms u = { .center_radius = { b->center[0], b->center[1], b->center[2], b->radius },
			    .color = { b->rgb[0], b->rgb[1], b->rgb[2], 1 },
			    .sun = { tb_env_sun_dir[0], tb_env_sun_dir[1], tb_env_sun_dir[2], 0 } };
	memcpy(u.view_proj, cam->view_proj.m, sizeof u.view_proj);
	return u;
}

/* C twins of shaders/cem_dynamic/sky.vert|frag and ball.vert|frag. */
static void sky_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	const tb_dyn_sky_uniforms *u = up;
	for (int c = 0; c < 3; c++)
		out->var[c] = u->look[c] + v[0] * u->right[c] + v[1] * u->up[c];
	memcpy(out->clip, (float[4]){ v[0], v[1], 0, 1 }, sizeof out->clip);
}

static void sky_fs(const void *up, tb_ref_frag *f, float out[4])
{
	(void)up;
	tb_ref_texture_cube(f, 0, f->var, 0, out);
	out[3] = 1;
}

static void ball_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	const tb_dyn_ball_uniforms *u = up;
	tb_mat4 vp;
	memcpy(vp.m, u->view_proj, sizeof vp.m);
	const float *p = &v[TB_MESH_POSITION];
	float world[3];
	for (int c = 0; c < 3; c++)
		world[c] = u->center_radius[c] + u->center_radius[3] * p[c];
	tb_mat4_apply(vp, world, 1, out->clip);
	memcpy(out->var, &v[TB_MESH_NORMAL], 3 * sizeof(float));
}

static void ball_fs(const void *up, tb_ref_frag *f, float out[4])
{
	const tb_dyn_ball_uniforms *u = up;
	tb_vec3 n = tb_vec3_normalize(tb_vec3_load(f->var));
	float nn[3];
	tb_vec3_store(n, nn);
	tb_env_ball_shade(u->color, nn, out);
	out[3] = 1;
}

bool tb_dyn_ref_balls(const tb_dyn_scene *s, tb_ref_target *ref, const tb_camera *cam,
		      const tb_env_ball balls[TB_DYN_BALLS], tb_dyn_ref_uniforms *keep)
{
	if (!balls) /* none: the still environment alone */
		return true;
	for (int b = 0; b < TB_DYN_BALLS; b++) {
		keep->balls[b] = ball_of(cam, &balls[b]);
		tb_ref_draw_desc d = { .vs = ball_vs, .fs = ball_fs, .uniforms = &keep->balls[b], .varyings = 3,
				       .depth_test = true, .cull = TB_CULL_BACK };
		tb_mesh_ref_geometry(&s->ball, &d);
		if (!tb_ref_draw(ref, &d))
			return false;
	}
	return true;
}

bool tb_dyn_ref_face(const tb_dyn_scene *s, tb_ref_target *ref, const tb_camera *cam,
		     const tb_env_ball balls[TB_DYN_BALLS], tb_dyn_ref_uniforms *keep)
{
	tb_ref_clear(ref, (const float[4]){ 0, 0, 0, 1 });
	keep->sky = sky_of(cam);
	tb_ref_draw_desc d = { .vs = sky_vs, .fs = sky_fs, .uniforms = &keep->sky, .vertices = s->quad,
			       .floats_per_vertex = 2, .indices = s->quad_indices, .count = 6, .varyings = 3,
			       .textures = { &s->env.tex }, .samplers = { s->env_sampler } };
	return tb_ref_draw(ref, &d) && tb_dyn_ref_balls(s, ref, cam, balls, keep);
}

bool tb_dyn_gpu_create(tb_dyn_gpu *g, const tb_dyn_scene *s, tb_device *dev)
{
	int n = s->env_size;
	g->env_tex = tb_make_texture(dev, &(tb_texture_desc){ .type = TB_TEXTURE_CUBE, .width = n, .height = n,
							       .levels = 1, .label = "cem_dynamic environment" });
	if (!g->env_tex.id)
		return false;
	for (int f = 0; f < 6; f++)
		if (!tb_texture_upload(dev, g->env_tex, f, 0, s->env.data[f][0]))
			return false;
	g->env_smp = tb_make_sampler(dev, &s->env_sampler);
	g->ball = tb_mesh_gpu_create(dev, &s->ball);
	g->quad_vb = tb_make_buffer(dev, &(tb_buffer_desc){ .data = s->quad, .size = sizeof s->quad });
	g->quad_ib = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = s->quad_indices,
							    .size = sizeof s->quad_indices });
	g->sky_prog = tb_make_program(dev, &(tb_program_desc){
		.technique = "cem_dynamic", .name = "sky",
		.attribs = { { .location = 0, .components = 2, .offset = 0 } }, .stride = 2 * sizeof(float) });
	tb_program_desc bd = { .technique = "cem_dynamic", .name = "ball", .depth_test = true, .cull = TB_CULL_BACK };
	tb_mesh_layout(&bd, TB_MESH_ATTR_POSITION | TB_MESH_ATTR_NORMAL);
	g->ball_prog = tb_make_program(dev, &bd);
	return g->env_smp.id && g->ball.vertices.id && g->quad_vb.id && g->quad_ib.id && g->sky_prog.id &&
	       g->ball_prog.id;
}

bool tb_dyn_gpu_balls(const tb_dyn_gpu *g, tb_device *dev, const tb_camera *cam,
		      const tb_env_ball balls[TB_DYN_BALLS])
{
	if (!balls) /* none: the still environment alone */
		return true;
	for (int b = 0; b < TB_DYN_BALLS; b++) {
		tb_dyn_ball_uniforms u = ball_of(cam, &balls[b]);
		tb_draw_desc d = { .program = g->ball_prog, .uniforms = &u, .uniforms_size = sizeof u };
		tb_mesh_gpu_geometry(&g->ball, &d);
		if (!tb_draw(dev, &d))
			return false;
	}
	return true;
}

bool tb_dyn_gpu_face(const tb_dyn_gpu *g, tb_device *dev, tb_target target, const tb_camera *cam,
		     const tb_env_ball balls[TB_DYN_BALLS])
{
	tb_dyn_sky_uniforms u = sky_of(cam);
	tb_draw_desc d = { .program = g->sky_prog, .vertices = g->quad_vb, .indices = g->quad_ib, .count = 6,
			   .uniforms = &u, .uniforms_size = sizeof u, .textures = { { g->env_tex, g->env_smp } } };
	return tb_pass_begin(dev, target, (const float[4]){ 0, 0, 0, 1 }) && tb_draw(dev, &d) &&
	       tb_dyn_gpu_balls(g, dev, cam, balls) && tb_pass_end(dev);
}

void tb_dyn_gpu_destroy(tb_dyn_gpu *g, tb_device *dev)
{
	tb_destroy_program(dev, g->sky_prog);
	tb_destroy_program(dev, g->ball_prog);
	tb_destroy_buffer(dev, g->quad_vb);
	tb_destroy_buffer(dev, g->quad_ib);
	tb_mesh_gpu_destroy(dev, &g->ball);
	tb_destroy_sampler(dev, g->env_smp);
	tb_destroy_texture(dev, g->env_tex);
	*g = (tb_dyn_gpu){ 0 };
}

/* floor.c - the textured floor / close-up quad (bench/scene/floor.h): geometry,
 * GPU objects, the draw, and the reference draw with the C twins of
 * shaders/floor/floor.vert and floor.frag.
 */
#include "bench/scene/floor.h"

#include "bench/ref/ref.h"

#include <stdio.h>
#include <string.h>

static void set_vertex(float *v, float x, float y, float z, float s, float t)
{
	v[0] = x, v[1] = y, v[2] = z, v[3] = s, v[4] = t;
}

/* What both setups share: a fresh struct, two triangles, the sky-blue clear. */
static void reset(tb_floor *f, const char *name)
{
	memset(f, 0, sizeof *f);
	f->name = name;
	memcpy(f->indices, (uint32_t[6]){ 0, 1, 2, 0, 2, 3 }, sizeof f->indices);
	memcpy(f->clear, (float[4]){ 0.2f, 0.3f, 0.5f, 1.0f }, sizeof f->clear);
}

void tb_floor_plane_window(tb_floor *f, const char *name, int width, int height, const float st0[2],
			   const float st1[2])
{
	const float half = 40;
	reset(f, name);
	tb_mat4 proj = tb_mat4_perspective(60, (float)width / (float)height, 0.1f, 200);
	tb_mat4 view = tb_mat4_look_at((float[3]){ 0, 1.5f, 0 }, (float[3]){ 0, 0.5f, -6 }, (float[3]){ 0, 1, 0 });
	memcpy(f->u.mvp, tb_mat4_mul(proj, view).m, sizeof f->u.mvp);
	set_vertex(&f->vertices[0], -half, 0, 0, st0[0], st0[1]);
	set_vertex(&f->vertices[5], half, 0, 0, st1[0], st0[1]);
	set_vertex(&f->vertices[10], half, 0, -2 * half, st1[0], st1[1]);
	set_vertex(&f->vertices[15], -half, 0, -2 * half, st0[0], st1[1]);
}

void tb_floor_plane(tb_floor *f, const char *name, int width, int height, float tiles)
{
	tb_floor_plane_window(f, name, width, height, (float[2]){ 0, 0 }, (float[2]){ tiles, tiles });
}

void tb_floor_closeup(tb_floor *f, const char *name, float ax, float ay, float lo, float hi)
{
	reset(f, name);
	memcpy(f->u.mvp, tb_mat4_identity().m, sizeof f->u.mvp);
	set_vertex(&f->vertices[0], -ax, -ay, 0, lo, lo);
	set_vertex(&f->vertices[5], ax, -ay, 0, hi, lo);
	set_vertex(&f->vertices[10], ax, ay, 0, hi, hi);
	set_vertex(&f->vertices[15], -ax, ay, 0, lo, hi);
}

bool tb_floor_create(tb_floor *f, tb_device *dev)
{
	f->vbuf = tb_make_buffer(dev, &(tb_buffer_desc){ .data = f->vertices, .size = sizeof f->vertices });
	f->ibuf = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = f->indices,
						      .size = sizeof f->indices });
	f->prog = tb_make_program(dev, &(tb_program_desc){
					       .technique = "floor",
					       .name = "floor",
					       .attribs = { { .location = 0, .components = 3, .offset = 0 },
							    { .location = 1, .components = 2, .offset = 12 } },
					       .stride = TB_FLOOR_FLOATS_PER_VERTEX * sizeof(float),
				       });
	return f->vbuf.id && f->ibuf.id && f->prog.id;
}

tb_result tb_floor_draw(const tb_floor *f, tb_device *dev, tb_target target, tb_texture tex, tb_sampler smp,
			tb_case_env *env)
{
	if (!tb_pass_begin(dev, target, f->clear))
		return tb_case_device_failure(env, dev, NULL);
	bool ok = f->clear_only ||
		  tb_draw(dev, &(tb_draw_desc){ .program = f->prog, .vertices = f->vbuf, .indices = f->ibuf, .count = 6,
						.uniforms = &f->u, .uniforms_size = sizeof f->u,
						.textures = { { tex, smp } }, .levels = { f->levels } });
	if (!ok) /* the draw's reason, and the pass closed all the same */
		tb_case_device_failure(env, dev, NULL);
	if (!tb_pass_end(dev) && ok)
		return tb_case_device_failure(env, dev, NULL);
	return ok ? TB_OK : TB_ERROR;
}

/* C twins of shaders/floor/floor.vert and floor.frag. */
static void floor_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	const tb_floor_uniforms *u = up;
	tb_mat4 m;
	memcpy(m.m, u->mvp, sizeof m.m);
	tb_mat4_apply(m, v, 1, out->clip);
	out->var[0] = v[3];
	out->var[1] = v[4];
}

static void floor_fs(const void *up, tb_ref_frag *f, float out[4])
{
	const tb_floor_uniforms *u = up;
	tb_ref_texture_2d(f, 0, f->var, u->shader_bias, out);
}

/* The levels base..base+count-1 of tex as a texture of their own: what a
 * GPU samples with that level range (render.h, tb_level_range). */
static bool level_view(const tb_ref_texture *tex, tb_level_range r, tb_ref_texture *out)
{
	int count = r.count ? r.count : tex->levels - r.base;
	if (r.base < 0 || count < 1 || r.base + count > tex->levels)
		return false;
	*out = (tb_ref_texture){ .type = tex->type, .levels = count };
	for (int face = 0; face < 6; face++)
		for (int k = 0; k < count; k++)
			out->image[face][k] = tex->image[face][r.base + k];
	return true;
}

tb_result tb_floor_reference(tb_floor *f, tb_ref_target *ref, const tb_ref_texture *tex, const tb_sampler_desc *smp,
			     tb_case_env *env)
{
	tb_ref_clear(ref, f->clear);
	if (f->clear_only)
		return TB_OK;
	if (!level_view(tex, f->levels, &f->ref_view)) {
		snprintf(env->reason, sizeof env->reason, "%s: %d levels from base level %d, the texture has %d levels",
			 f->name, f->levels.count, f->levels.base, tex->levels);
		return TB_ERROR;
	}
	bool ok = tb_ref_draw(ref, &(tb_ref_draw_desc){ .vs = floor_vs, .fs = floor_fs, .uniforms = &f->u,
							 .vertices = f->vertices,
							 .floats_per_vertex = TB_FLOOR_FLOATS_PER_VERTEX,
							 .indices = f->indices, .count = 6, .varyings = 2,
							 .textures = { &f->ref_view }, .samplers = { *smp } });
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "%s: the reference rejected the draw", f->name);
	return ok ? TB_OK : TB_ERROR;
}

void tb_floor_destroy(tb_floor *f, tb_device *dev)
{
	tb_destroy_program(dev, f->prog);
	tb_destroy_buffer(dev, f->ibuf);
	tb_destroy_buffer(dev, f->vbuf);
	f->prog = (tb_program){ 0 };
	f->ibuf = f->vbuf = (tb_buffer){ 0 };
}

/* lit_torus.c - a test technique for the 3D pieces (issue 7): a lit,
 * textured torus whose normal comes from a texture and whose reflection is
 * a second, dependent lookup, over two passes, one into a cube face. Hidden
 * from the default suite; run it with `texbench run lit_torus`.
 *
 * Pass 1 renders a quad with coloured corners into face +X of a 16x16 cube
 * texture (the other faces uploaded flat, one colour each); the face is
 * handed to the harness as one more image ("face_px"). Pass 2 draws the
 * torus (depth test, back faces culled) with shaders/lit_torus/torus.*:
 * albedo (unit 0), a tangent-space normal (unit 1, stored at 0.6 of unit
 * length so that the normalize matters), Lambert and Phong with a fixed
 * light, and the cube (unit 2) looked up along the view reflected about
 * that normal. The shading is not monotonic in the texels: the reference
 * draw carries an interval twin (torus_fs_interval).
 * The reference builds its cube from its own rendering of pass 1 (the
 * quad's colours are smooth, so the device's face differs by rounding
 * only) and the same flat faces.
 * Option: defect (none, reflect_sign, no_normalize) plants a defect in the
 * GLSL only (a #define), never in the C twin: those cases must FAIL.
 * Requires: a 16x16 cube map with seamless filtering.
 */
#include "bench/scene/scene.h"
#include "bench/ref/ref.h"
#include "bench/run/run.h"
#include "techniques/common/lifecycle.h" /* allocation, passes, the reference's draw */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { DEFECT_NONE, DEFECT_REFLECT_SIGN, DEFECT_NO_NORMALIZE };

static const tb_option options[] = {
	{ .name = "defect", .role = TB_ROLE_CONTROL, .def = "none", .allowed = "none|reflect_sign|no_normalize",
	  .map = TB_MAP(DEFECT_NONE, DEFECT_REFLECT_SIGN, DEFECT_NO_NORMALIZE),
	  .help = "a defect planted in the GLSL only (the case must FAIL)" },
};

static const char *const cases[] = { "defect=none", NULL };

static const char *const defect_defines[] = { NULL, "#define DEFECT_REFLECT_SIGN 1\n",
					      "#define DEFECT_NO_NORMALIZE 1\n" };

/* std140 twin of the Params block in shaders/lit_torus/torus.*. */
typedef struct uniforms {
	float mvp[16];
	float eye[4];
	float light[4];
} uniforms;

#define TEX_SIZE 16
#define FACE_SIZE 16
#define FACE_FLOATS 5 /* position xy, colour RGB */
#define NORMAL_LENGTH 0.6f /* of the normals the normal map stores */
#define ENV_WEIGHT 0.35f
#define SPEC_POWER 16.0f

typedef struct state {
	uniforms u;
	int defect;
	tb_mesh mesh;
	float face_vertices[4 * FACE_FLOATS];
	uint32_t face_indices[6];
	uint8_t albedo[TEX_SIZE * TEX_SIZE * 4], normal[TEX_SIZE * TEX_SIZE * 4];
	uint8_t flat[6][FACE_SIZE * FACE_SIZE * 4]; /* faces 1..5 uploaded; 0 is pass 1's */
	tb_ref_texture ref_albedo, ref_normal;
	tb_mip_cube ref_cube;
	tb_sampler_desc tex_sampler, cube_sampler;
	float clear[4], face_clear[4];
	/* GPU side */
	tb_texture albedo_tex, normal_tex, cube;
	tb_sampler tex_smp, cube_smp;
	tb_mesh_gpu torus;
	tb_buffer face_vbuf, face_ibuf;
	tb_program face_prog, torus_prog;
	tb_target face_target;
} state;

/* Smooth, periodic textures (the torus wraps both ways): a colour that
 * waves around the ring and the tube, and normals tilted up to about 20
 * degrees, stored as c = (0.6 n + 1) / 2. */
static void fill_textures(state *s)
{
	const float k = 6.2831853f / TEX_SIZE;
	for (int j = 0; j < TEX_SIZE; j++)
		for (int i = 0; i < TEX_SIZE; i++) {
			uint8_t *a = &s->albedo[(j * TEX_SIZE + i) * 4], *n = &s->normal[(j * TEX_SIZE + i) * 4];
			a[0] = (uint8_t)lrintf(255 * (0.6f + 0.3f * cosf(k * (float)i)));
			a[1] = (uint8_t)lrintf(255 * (0.45f + 0.25f * sinf(k * (float)j)));
			a[2] = (uint8_t)lrintf(255 * (0.35f + 0.2f * cosf(k * (float)(i + j))));
			a[3] = 255;
			tb_vec3 v = tb_vec3_normalize(tb_v3(0.35f * sinf(k * (float)i), 0.35f * cosf(k * (float)j), 1));
			n[0] = (uint8_t)lrintf(255 * (NORMAL_LENGTH * v.x + 1) / 2);
			n[1] = (uint8_t)lrintf(255 * (NORMAL_LENGTH * v.y + 1) / 2);
			n[2] = (uint8_t)lrintf(255 * (NORMAL_LENGTH * v.z + 1) / 2);
			n[3] = 255;
		}
	static const uint8_t flat[6][3] = { { 0, 0, 0 },      { 40, 200, 220 }, { 230, 230, 240 },
					    { 90, 60, 30 },   { 220, 60, 160 }, { 60, 90, 230 } };
	for (int f = 1; f < 6; f++)
		for (int p = 0; p < FACE_SIZE * FACE_SIZE; p++) {
			memcpy(&s->flat[f][p * 4], flat[f], 3);
			s->flat[f][p * 4 + 3] = 255;
		}
}

/* C twins of shaders/lit_torus/face.vert and face.frag, torus.vert and
 * torus.frag, and the interval twin of torus.frag below. Hand twins, on
 * purpose: the reference needs the lookups and an interval enclosure of the
 * shading, which the GLSL does not give (why not one source:
 * techniques/common/lifecycle.h). Guarded by tests/test_twins.c (ctest
 * twins: torus_fs_interval against torus_fs) and the GLSL-only defects
 * reflect_sign and no_normalize, which must FAIL (ctest lit_torus). */
static void face_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	(void)up;
	memcpy(out->clip, (float[4]){ v[0], v[1], 0, 1 }, sizeof out->clip);
	memcpy(out->var, &v[2], 3 * sizeof(float));
}

static void face_fs(const void *up, tb_ref_frag *f, float out[4])
{
	(void)up;
	memcpy(out, f->var, 3 * sizeof(float));
	out[3] = 1;
}

/* C twins of shaders/lit_torus/torus.vert and torus.frag: varyings are the
 * position, normal, tangent (xyzw) and st. */
enum { VAR_POS = 0, VAR_NORMAL = 3, VAR_TANGENT = 6, VAR_ST = 10, VARYINGS = 12 };

static void torus_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	const uniforms *u = up;
	tb_mat4 mvp;
	memcpy(mvp.m, u->mvp, sizeof mvp.m);
	tb_mat4_apply(mvp, &v[TB_MESH_POSITION], 1, out->clip);
	memcpy(&out->var[VAR_POS], &v[TB_MESH_POSITION], 3 * sizeof(float));
	memcpy(&out->var[VAR_NORMAL], &v[TB_MESH_NORMAL], 3 * sizeof(float));
	memcpy(&out->var[VAR_TANGENT], &v[TB_MESH_TANGENT], 4 * sizeof(float));
	memcpy(&out->var[VAR_ST], &v[TB_MESH_TEXCOORD], 2 * sizeof(float));
}

/* What the shading needs from the varyings alone: the frame (t, b, n0) and
 * the view direction i. */
static void frame_of(const uniforms *u, const float *var, tb_vec3 *t, tb_vec3 *b, tb_vec3 *n0, tb_vec3 *i)
{
	*n0 = tb_vec3_normalize(tb_vec3_load(&var[VAR_NORMAL]));
	*t = tb_vec3_normalize(tb_vec3_load(&var[VAR_TANGENT]));
	*b = tb_vec3_scale(tb_vec3_cross(*n0, *t), var[VAR_TANGENT + 3]);
	*i = tb_vec3_normalize(tb_vec3_sub(tb_vec3_load(&var[VAR_POS]), tb_vec3_load(u->eye)));
}

static void torus_fs(const void *up, tb_ref_frag *f, float out[4])
{
	const uniforms *u = up;
	float albedo[4], nc[4], env[4];
	tb_ref_texture_2d(f, 0, &f->var[VAR_ST], 0, albedo);
	tb_ref_texture_2d(f, 1, &f->var[VAR_ST], 0, nc);
	tb_vec3 t, b, n0, i;
	frame_of(u, f->var, &t, &b, &n0, &i);
	tb_vec3 n = tb_vec3_add(tb_vec3_add(tb_vec3_scale(t, 2 * nc[0] - 1), tb_vec3_scale(b, 2 * nc[1] - 1)),
				tb_vec3_scale(n0, 2 * nc[2] - 1));
	n = tb_vec3_normalize(n);
	tb_vec3 r = tb_vec3_reflect(i, n), light = tb_vec3_load(u->light);
	float rc[3];
	tb_vec3_store(r, rc);
	tb_ref_texture_cube(f, 2, rc, 0, env);
	float diffuse = fmaxf(tb_vec3_dot(n, light), 0);
	float spec = powf(fmaxf(tb_vec3_dot(r, light), 0), SPEC_POWER);
	for (int c = 0; c < 3; c++)
		out[c] = albedo[c] * (0.2f + 0.8f * diffuse) * (1 - ENV_WEIGHT) + env[c] * ENV_WEIGHT + 0.25f * spec;
	out[3] = 1;
}

/* a . v for an interval vector a and a point v. */
static tb_ival dot_iv(const tb_ival a[3], tb_vec3 v)
{
	return tb_iv_add(tb_iv_add(tb_iv_scale(a[0], v.x), tb_iv_scale(a[1], v.y)), tb_iv_scale(a[2], v.z));
}

/* The interval twin of torus_fs: lookups 0 (albedo), 1 (normal map), 2 (cube). */
static void torus_fs_interval(const void *up, const float *var, const tb_ival (*l)[4], tb_ival out[4])
{
	const uniforms *u = up;
	tb_vec3 t, b, n0, i;
	frame_of(u, var, &t, &b, &n0, &i);
	tb_ival nt[3], n[3];
	for (int c = 0; c < 3; c++)
		nt[c] = tb_iv_sub(tb_iv_scale(l[1][c], 2), tb_iv(1));
	float tv[3], bv[3], nv[3], iv[3];
	tb_vec3_store(t, tv), tb_vec3_store(b, bv), tb_vec3_store(n0, nv), tb_vec3_store(i, iv);
	for (int c = 0; c < 3; c++)
		n[c] = tb_iv_add(tb_iv_add(tb_iv_scale(nt[0], tv[c]), tb_iv_scale(nt[1], bv[c])),
				 tb_iv_scale(nt[2], nv[c]));
	tb_iv_normalize3(n, n);
	tb_ival d = dot_iv(n, i), r[3];
	for (int c = 0; c < 3; c++)
		r[c] = tb_iv_sub(tb_iv(iv[c]), tb_iv_scale(tb_iv_mul(d, n[c]), 2));
	tb_vec3 light = tb_vec3_load(u->light);
	tb_ival diffuse = tb_iv_max(dot_iv(n, light), tb_iv(0));
	tb_ival spec = tb_iv_pow(tb_iv_max(dot_iv(r, light), tb_iv(0)), SPEC_POWER);
	tb_ival lit = tb_iv_add(tb_iv(0.2f), tb_iv_scale(diffuse, 0.8f));
	for (int c = 0; c < 3; c++)
		out[c] = tb_iv_add(tb_iv_add(tb_iv_scale(tb_iv_mul(l[0][c], lit), 1 - ENV_WEIGHT),
					     tb_iv_scale(l[2][c], ENV_WEIGHT)),
				   tb_iv_scale(spec, 0.25f));
	out[3] = tb_iv(1);
}

static tb_ref_draw_desc face_ref_draw(const state *s)
{
	return (tb_ref_draw_desc){ .vs = face_vs, .fs = face_fs, .vertices = s->face_vertices,
				   .floats_per_vertex = FACE_FLOATS, .indices = s->face_indices, .count = 6,
				   .varyings = 3 };
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_mesh_free(&s->mesh);
	tb_mip_free_cube(&s->ref_cube);
	free(s);
}

/* The scene, the textures and the reference cube (from the reference's own
 * rendering of pass 1). */
static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = tb_tech_alloc(sizeof *s, "lit_torus", env);
	if (!s)
		return TB_ERROR;
	s->defect = tb_param_enum(p, "defect");
	if (!tb_mesh_torus(&s->mesh, &(tb_mesh_desc){ .segments = 48, .rings = 24, .minor_radius = 0.4f,
						      .repeat = { 3, 1 } })) {
		snprintf(env->reason, sizeof env->reason, "lit_torus: %s", s->mesh.error);
		release(s);
		return TB_ERROR;
	}
	tb_camera cam = tb_camera_make(&(tb_camera_desc){ .eye = { 0.5f, 2.3f, 3.1f }, .fovy_deg = 45,
							  .aspect = (float)env->width / (float)env->height,
							  .znear = 0.5f, .zfar = 10 });
	memcpy(s->u.mvp, cam.view_proj.m, sizeof s->u.mvp);
	memcpy(s->u.eye, (float[4]){ cam.desc.eye.x, cam.desc.eye.y, cam.desc.eye.z, 1 }, sizeof s->u.eye);
	tb_vec3 light = tb_vec3_normalize(tb_v3(-0.5f, 1, 0.6f));
	memcpy(s->u.light, (float[4]){ light.x, light.y, light.z, 0 }, sizeof s->u.light);
	fill_textures(s);
	s->ref_albedo = (tb_ref_texture){ .type = TB_TEXTURE_2D, .levels = 1 };
	s->ref_albedo.image[0][0] = (tb_ref_image){ TEX_SIZE, TEX_SIZE, s->albedo };
	s->ref_normal = (tb_ref_texture){ .type = TB_TEXTURE_2D, .levels = 1 };
	s->ref_normal.image[0][0] = (tb_ref_image){ TEX_SIZE, TEX_SIZE, s->normal };
	s->tex_sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = TB_FILTER_LINEAR,
								      .min_filter = TB_FILTER_LINEAR,
								      .mip_filter = TB_MIP_NONE });
	s->cube_sampler = tb_sampler_desc_defaults(&(tb_sampler_desc){
		.mag_filter = TB_FILTER_LINEAR, .min_filter = TB_FILTER_LINEAR, .mip_filter = TB_MIP_NONE,
		.wrap_s = TB_WRAP_CLAMP_TO_EDGE, .wrap_t = TB_WRAP_CLAMP_TO_EDGE, .wrap_r = TB_WRAP_CLAMP_TO_EDGE,
		.seamless_cube = true });
	static const float corners[4][FACE_FLOATS] = { { -1, -1, 0.9f, 0.2f, 0.1f }, { 1, -1, 0.95f, 0.8f, 0.2f },
						       { 1, 1, 0.3f, 0.8f, 0.3f },   { -1, 1, 0.6f, 0.2f, 0.7f } };
	memcpy(s->face_vertices, corners, sizeof s->face_vertices);
	memcpy(s->face_indices, (uint32_t[6]){ 0, 1, 2, 0, 2, 3 }, sizeof s->face_indices);
	memcpy(s->clear, (float[4]){ 0.08f, 0.08f, 0.1f, 1 }, sizeof s->clear);
	memcpy(s->face_clear, (float[4]){ 0, 0, 0, 1 }, sizeof s->face_clear);
	tb_ref_target *face = tb_ref_target_create(FACE_SIZE, FACE_SIZE);
	bool ok = face != NULL;
	if (ok) {
		tb_ref_clear(face, s->face_clear);
		tb_ref_draw_desc fd = face_ref_draw(s);
		ok = tb_ref_draw(face, &fd);
	}
	if (ok) {
		tb_ref_target_rgba8(face, s->flat[0]);
		const uint8_t *faces[6] = { s->flat[0], s->flat[1], s->flat[2], s->flat[3], s->flat[4], s->flat[5] };
		ok = tb_mip_cube_from_faces(faces, FACE_SIZE, 1, NULL, &s->ref_cube);
	}
	tb_ref_target_destroy(face);
	if (!ok) {
		snprintf(env->reason, sizeof env->reason, "lit_torus: the reference cube could not be made");
		release(s);
		return TB_ERROR;
	}
	env->needs = (tb_requirements){ .texture_width = TEX_SIZE, .texture_height = TEX_SIZE,
					.cube_size = FACE_SIZE, .seamless_cube = true };
	env->image_count = 1;
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	tb_program_desc fd = { .technique = "lit_torus", .name = "face",
			       .attribs = { { .location = 0, .components = 2, .offset = 0 },
					    { .location = 2, .components = 3, .offset = 8 } },
			       .stride = FACE_FLOATS * sizeof(float) };
	s->face_prog = tb_make_program(dev, &fd);
	tb_program_desc td = { .technique = "lit_torus", .name = "torus", .depth_test = true, .cull = TB_CULL_BACK,
			       .defines = defect_defines[s->defect] };
	tb_mesh_layout(&td, TB_MESH_ATTR_ALL);
	s->torus_prog = tb_make_program(dev, &td);
	if (!s->face_prog.id || !s->torus_prog.id)
		goto fail;
	s->albedo_tex = tb_make_texture(dev, &(tb_texture_desc){ .width = TEX_SIZE, .height = TEX_SIZE, .levels = 1,
								  .label = "lit_torus albedo" });
	s->normal_tex = tb_make_texture(dev, &(tb_texture_desc){ .width = TEX_SIZE, .height = TEX_SIZE, .levels = 1,
								  .label = "lit_torus normal" });
	s->cube = tb_make_texture(dev, &(tb_texture_desc){ .type = TB_TEXTURE_CUBE, .width = FACE_SIZE,
							    .height = FACE_SIZE, .levels = 1,
							    .label = "lit_torus cube" });
	if (!s->albedo_tex.id || !s->normal_tex.id || !s->cube.id ||
	    !tb_texture_upload(dev, s->albedo_tex, 0, 0, s->albedo) ||
	    !tb_texture_upload(dev, s->normal_tex, 0, 0, s->normal))
		goto fail;
	for (int f = 1; f < 6; f++)
		if (!tb_texture_upload(dev, s->cube, f, 0, s->flat[f]))
			goto fail;
	s->face_target = tb_make_target(dev, &(tb_target_desc){ .texture = s->cube, .face = 0, .level = 0 });
	s->tex_smp = tb_make_sampler(dev, &s->tex_sampler);
	s->cube_smp = tb_make_sampler(dev, &s->cube_sampler);
	s->face_vbuf = tb_make_buffer(dev, &(tb_buffer_desc){ .data = s->face_vertices,
							      .size = sizeof s->face_vertices });
	s->face_ibuf = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = s->face_indices,
							      .size = sizeof s->face_indices });
	s->torus = tb_mesh_gpu_create(dev, &s->mesh);
	if (!s->face_target.id || !s->tex_smp.id || !s->cube_smp.id || !s->face_vbuf.id || !s->face_ibuf.id ||
	    !s->torus.vertices.id)
		goto fail;
	return TB_OK;
fail:
	return tb_case_device_failure(env, dev, "lit_torus");
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	tb_draw_desc fd = { .program = s->face_prog, .vertices = s->face_vbuf, .indices = s->face_ibuf, .count = 6 };
	if (tb_tech_pass(dev, s->face_target, s->face_clear, NULL, &fd, "lit_torus: pass 1 (cube face +X)", env) != TB_OK)
		return TB_ERROR;
	tb_draw_desc td = { .program = s->torus_prog, .uniforms = &s->u, .uniforms_size = sizeof s->u,
			    .textures = { { s->albedo_tex, s->tex_smp }, { s->normal_tex, s->tex_smp },
					  { s->cube, s->cube_smp } } };
	tb_mesh_gpu_geometry(&s->torus, &td);
	return tb_tech_pass(dev, target, s->clear, NULL, &td, "lit_torus: pass 2 (torus)", env);
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	tb_ref_draw_desc d = { .vs = torus_vs, .fs = torus_fs, .fs_interval = torus_fs_interval, .uniforms = &s->u,
			       .varyings = VARYINGS, .depth_test = true, .cull = TB_CULL_BACK,
			       .textures = { &s->ref_albedo, &s->ref_normal, &s->ref_cube.tex },
			       .samplers = { s->tex_sampler, s->tex_sampler, s->cube_sampler } };
	tb_mesh_ref_geometry(&s->mesh, &d);
	return tb_tech_reference(ref, s->clear, &d, "lit_torus", env);
}

/* Pass 1's face, read back, against the reference's rendering of it. */
static tb_result image(void *sp, tb_device *dev, int index, tb_case_image *out, tb_case_env *env)
{
	state *s = sp;
	(void)index;
	snprintf(out->name, sizeof out->name, "face_px");
	out->width = out->height = FACE_SIZE;
	out->rendered = malloc(FACE_SIZE * FACE_SIZE * 4);
	out->ref = tb_ref_target_create(FACE_SIZE, FACE_SIZE);
	if (!out->rendered || !out->ref || !tb_target_read(dev, s->face_target, out->rendered))
		return tb_case_device_failure(env, dev, "lit_torus: the cube face");
	tb_ref_clear(out->ref, s->face_clear);
	tb_ref_draw_desc fd = face_ref_draw(s);
	if (!tb_ref_draw(out->ref, &fd)) {
		snprintf(env->reason, sizeof env->reason, "lit_torus: the reference rejected the face: %s",
			 out->ref->error);
		return TB_ERROR;
	}
	return TB_OK;
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_destroy_target(dev, s->face_target);
	tb_destroy_program(dev, s->face_prog);
	tb_destroy_program(dev, s->torus_prog);
	tb_mesh_gpu_destroy(dev, &s->torus);
	tb_destroy_buffer(dev, s->face_vbuf);
	tb_destroy_buffer(dev, s->face_ibuf);
	tb_destroy_sampler(dev, s->tex_smp);
	tb_destroy_sampler(dev, s->cube_smp);
	tb_destroy_texture(dev, s->albedo_tex);
	tb_destroy_texture(dev, s->normal_tex);
	tb_destroy_texture(dev, s->cube);
}

const tb_technique tb_technique_lit_torus = {
	.name = "lit_torus",
	.summary = "test: a lit, normal-mapped torus reflecting a cube whose face +X is rendered in a first pass",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.hidden = true,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.image = image,
	.destroy = destroy,
	.release = release,
};

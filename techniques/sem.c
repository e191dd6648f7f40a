/* sem.c - sphere environment mapping (issue 9): a reflective sphere or
 * torus looking its reflection up in a sphere map.
 *
 * The sphere map is made from the shared environment (bench/scene/
 * envscene.h) for the front view: each texel holds the environment along
 * the reflection vector its coordinates encode, eye space being world
 * space for a camera on +z looking down -z. The reflector takes the base
 * texture on unit 0 and the sphere map on unit 1 at the sphere-map
 * coordinates of its eye-space reflection (SPEC.md, "Sphere map": the
 * factor 2 in m, not the source document's formula), mixed by `mix`, the
 * lookup biased by `bias`. coords=per_vertex computes the coordinates at
 * the vertices and interpolates them, as fixed function does;
 * coords=per_pixel computes them in the fragment shader. The map is made
 * for one view: from the side or above, the result is what SEM really
 * gives, and the quality figures against the ray-traced ideal (the true
 * world-space reflection, bench/scene/reflector.h) show its error.
 * Options: object, view, coords, size (the map's side), filter (linear, or
 * trilinear over box mipmaps), mix, bias; defect=no_factor_2 plants the
 * document's m (without its factor 2) in the GLSL only (negative control).
 * variant=fixed draws the sphere map alone through fixed-function
 * GL_SPHERE_MAP texture generation (gl:compat only; the texture
 * environment REPLACE, so mix=1, per-vertex coordinates, no bias).
 */
#include "bench/ref/ref.h"
#include "bench/run/run.h"
#include "techniques/common/lifecycle.h" /* the sphere map on both sides */
#include "techniques/common/reflect.h"   /* the reflector's lifecycle */

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PER_VERTEX, PER_PIXEL };
enum { DEFECT_NONE, DEFECT_NO_FACTOR_2 };
enum { SHADER, FIXED };

static const tb_option options[] = {
	TB_OPTION_OBJECT,
	TB_OPTION_VIEW,
	TB_OPTION_BALLS("off"),
	{ .name = "coords", .role = TB_ROLE_VARIANT, .def = "per_pixel", .allowed = "per_vertex|per_pixel", .map = TB_MAP(PER_VERTEX, PER_PIXEL),
	  .help = "where the sphere-map coordinates are computed: at the vertices (interpolated, as fixed "
		  "function) or per pixel" },
	{ .name = "size", .role = TB_ROLE_VARIANT, .def = "256", .allowed = "64|128|256|512|1024", .case_prefix = "size",
	  .help = "the sphere map's side in texels" },
	{ .name = "filter", .role = TB_ROLE_VARIANT, .def = "linear", .allowed = "linear|trilinear",
	  .map = TB_MAP(TB_REFLECT_LINEAR, TB_REFLECT_TRILINEAR),
	  .help = "the sphere map's filters: LINEAR, or LINEAR_MIPMAP_LINEAR over box-filtered mipmaps" },
	TB_OPTION_MIX,
	{ .name = "bias", .role = TB_ROLE_VARIANT, .def = "0", .min = -4, .max = 4, .omit_default = true, .case_prefix = "bias_",
	  .help = "LOD bias of the sphere-map lookup, a number in [-4, 4]" },
	{ .name = "variant", .role = TB_ROLE_VARIANT, .def = "shader", .allowed = "shader|fixed", .map = TB_MAP(SHADER, FIXED),
	  .omit_default = true, .case_prefix = "",
	  .help = "GLSL, or fixed-function GL_SPHERE_MAP texture generation (gl:compat only): the sphere map "
		  "alone (texture environment REPLACE), so it needs coords=per_vertex, mix=1 and bias=0" },
	{ .name = "defect", .role = TB_ROLE_CONTROL, .def = "none", .allowed = "none|no_factor_2", .map = TB_MAP(DEFECT_NONE, DEFECT_NO_FACTOR_2),
	  .omit_default = true, .case_prefix = "defect_",
	  .help = "a fault planted in the GLSL only (negative control): m without its factor 2" },
};

static const char *const cases[] = {
	"object=sphere:coords=per_pixel",
	"object=sphere:coords=per_vertex",
	"object=sphere:coords=per_pixel:view=side",
	"object=torus:coords=per_pixel:filter=trilinear",
	"object=sphere:coords=per_vertex:view=above:filter=trilinear:bias=1",
	"object=sphere:coords=per_vertex:mix=1:variant=fixed",
	NULL,
};

static const char *const full[] = {
	"object=*:view=*:coords=*:filter=*",
	"object=sphere:coords=per_pixel:size=*",
	"object=sphere:coords=per_pixel:filter=trilinear:bias=-2|-1|1|2|3",
	NULL,
};

/* The decision suite (docs/choosing.md): the reflections' still scene, and
 * the moving one (balls=on), which no still map shows. */
static const char *const choose[] = { "coords=per_vertex|per_pixel:filter=linear|trilinear",
				      "balls=on:coords=per_vertex|per_pixel", NULL };

/* std140 twin of the Params block in shaders/sem/sem.*. */
typedef struct uniforms {
	float mvp[16];
	float view[16];
	float mix_bias[4];
} uniforms;

typedef struct state {
	tb_reflect r;              /* first: tb_reflect_state_destroy and _ideal take the state */
	uniforms u;
	int coords, defect;
	tb_tech_texture map;       /* the sphere map and its box mipmaps; r.env_tex is its device copy */
} state;
_Static_assert(offsetof(state, r) == 0, "the reflector first");

/* The fixed-function stage draws one texture, REPLACE, coordinates per
 * vertex, no shader bias. */
static bool check(const tb_params *p, char *err, size_t errlen)
{
	bool fits = tb_param_enum(p, "variant") != FIXED ||
		    (tb_param_enum(p, "coords") == PER_VERTEX && tb_param_num(p, "mix") == 1 &&
		     tb_param_num(p, "bias") == 0 && tb_param_enum(p, "defect") == DEFECT_NONE);
	return tb_reflect_check_fixed(p, fits, "the sphere map alone with per-vertex coordinates",
				      "coords=per_vertex, mix=1, bias=0, defect=none",
				      (const char *const[]){ "coords", "mix", "bias", "defect", NULL }, err, errlen);
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_reflect_free(&s->r);
	tb_tech_texture_free(&s->map);
	free(s);
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = tb_tech_alloc(sizeof *s, "sem", env);
	if (!s)
		return TB_ERROR;
	s->coords = tb_param_enum(p, "coords");
	s->r.fixed = tb_param_enum(p, "variant") == FIXED;
	s->defect = tb_param_enum(p, "defect");
	int n = (int)tb_param_num(p, "size"), filter = tb_param_enum(p, "filter");
	float mix = (float)tb_param_num(p, "mix"), bias = (float)tb_param_num(p, "bias");
	uint8_t *map = malloc((size_t)n * (size_t)n * 4);
	if (!map || !tb_env_sphere_map(n, map) ||
	    !tb_tech_texture_take(&s->map, map, n, n, filter == TB_REFLECT_TRILINEAR)) {
		snprintf(env->reason, sizeof env->reason, "sem: out of memory for a %dx%d sphere map", n, n);
		release(s);
		return TB_ERROR;
	}
	if (!tb_reflect_init(&s->r, "sem", p, mix, env) || (s->r.balls && !tb_reflect_dyn(&s->r, 1, env))) {
		release(s);
		return TB_ERROR;
	}
	memcpy(s->u.mvp, s->r.sc.cam.view_proj.m, sizeof s->u.mvp);
	memcpy(s->u.view, s->r.sc.cam.view.m, sizeof s->u.view);
	memcpy(s->u.mix_bias, (float[4]){ mix, bias, 0, 0 }, sizeof s->u.mix_bias);
	s->r.env_sampler = tb_reflect_sampler(filter, false, false);
	env->needs = (tb_requirements){ .texture_width = n, .texture_height = n, .lod_bias = bias,
					.fixed_function = s->r.fixed };
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	char defines[96] = "";
	snprintf(defines, sizeof defines, "%s%s", s->coords == PER_VERTEX ? "#define PER_VERTEX 1\n" : "",
		 s->defect == DEFECT_NO_FACTOR_2 ? "#define DEFECT_NO_FACTOR_2 1\n" : "");
	tb_program_desc pd = { .technique = "sem", .name = "sem", .depth_test = true, .cull = TB_CULL_BACK,
			       .defines = defines };
	if (s->r.fixed) /* the sphere map on unit 0, GL_SPHERE_MAP on s and t */
		pd.fixed = (tb_fixed_desc){ .enabled = true, .texenv = TB_TEXENV_REPLACE, .texgen = TB_TEXGEN_SPHERE_MAP };
	bool ok = tb_tech_texture_create(&s->map, dev, "sem sphere map");
	s->r.env_tex = s->map.tex; /* the reflector destroys it */
	s->map.tex = (tb_texture){ 0 };
	if (!ok || !tb_reflect_create(&s->r, dev, &pd, NULL))
		return tb_case_device_failure(env, dev, "sem");
	return TB_OK;
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	return tb_reflect_draw(&s->r, dev, target, &s->u, sizeof s->u, NULL, env);
}

/* C twins of shaders/sem/sem.vert and sem.frag: varyings are the eye-space
 * position and normal, st, and (per vertex) the sphere-map coordinates.
 * Hand twins, on purpose (why: techniques/common/lifecycle.h); guarded by
 * sem's conformance and golden cases and defect=no_factor_2, planted in
 * the GLSL only (ctest sem, golden, negative_controls). */
enum { VAR_POS = 0, VAR_NORMAL = 3, VAR_ST = 6, VAR_SM = 8, VARYINGS = 10 };

static void sphere_st(const float *pos, const float *normal, float st[2])
{
	float u[3], n[3], r[3];
	tb_vec3_store(tb_vec3_normalize(tb_vec3_load(pos)), u);
	tb_vec3_store(tb_vec3_normalize(tb_vec3_load(normal)), n);
	tb_ref_reflect(u, n, r);
	tb_ref_sphere_map_st(r, st);
}

static void sem_vs(const void *up, const float *v, tb_ref_vertex_out *out, bool per_vertex)
{
	const uniforms *u = up;
	tb_mat4 mvp, view;
	memcpy(mvp.m, u->mvp, sizeof mvp.m);
	memcpy(view.m, u->view, sizeof view.m);
	tb_mat4_apply(mvp, &v[TB_MESH_POSITION], 1, out->clip);
	float pe[4];
	tb_mat4_apply(view, &v[TB_MESH_POSITION], 1, pe);
	memcpy(&out->var[VAR_POS], pe, 3 * sizeof(float));
	tb_vec3_store(tb_mat3_apply(tb_mat3_from_mat4(view), tb_vec3_load(&v[TB_MESH_NORMAL])), &out->var[VAR_NORMAL]);
	memcpy(&out->var[VAR_ST], &v[TB_MESH_TEXCOORD], 2 * sizeof(float));
	out->var[VAR_SM] = out->var[VAR_SM + 1] = 0;
	if (per_vertex)
		sphere_st(&out->var[VAR_POS], &out->var[VAR_NORMAL], &out->var[VAR_SM]);
}

static void sem_vs_vertex(const void *up, const float *v, tb_ref_vertex_out *out)
{
	sem_vs(up, v, out, true);
}

static void sem_vs_pixel(const void *up, const float *v, tb_ref_vertex_out *out)
{
	sem_vs(up, v, out, false);
}

static void sem_fs(const void *up, tb_ref_frag *f, float out[4], bool per_vertex)
{
	const uniforms *u = up;
	float sm[2], base[4], env[4];
	if (per_vertex)
		memcpy(sm, &f->var[VAR_SM], sizeof sm);
	else
		sphere_st(&f->var[VAR_POS], &f->var[VAR_NORMAL], sm);
	tb_ref_texture_2d(f, 0, &f->var[VAR_ST], 0, base);
	tb_ref_texture_2d(f, 1, sm, u->mix_bias[1], env);
	float m = u->mix_bias[0];
	for (int c = 0; c < 3; c++)
		out[c] = base[c] * (1 - m) + env[c] * m;
	out[3] = 1;
}

static void sem_fs_vertex(const void *up, tb_ref_frag *f, float out[4])
{
	sem_fs(up, f, out, true);
}

static void sem_fs_pixel(const void *up, tb_ref_frag *f, float out[4])
{
	sem_fs(up, f, out, false);
}

/* The fixed-function stage: the sphere map alone on unit 0, REPLACE. */
static void sem_fs_fixed(const void *up, tb_ref_frag *f, float out[4])
{
	(void)up;
	tb_ref_texture_2d(f, 0, &f->var[VAR_SM], 0, out);
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	bool pv = s->coords == PER_VERTEX;
	tb_ref_draw_desc d = { .vs = pv ? sem_vs_vertex : sem_vs_pixel, .fs = pv ? sem_fs_vertex : sem_fs_pixel,
			       .uniforms = &s->u, .varyings = VARYINGS, .depth_test = true, .cull = TB_CULL_BACK,
			       .textures = { &s->r.sc.ref_base, &s->map.ref },
			       .samplers = { s->r.sc.base_sampler, s->r.env_sampler } };
	if (s->r.fixed) {
		d.fs = sem_fs_fixed;
		tb_reflect_ref_fixed(&s->r, &d, &s->map.ref);
	}
	tb_mesh_ref_geometry(&s->r.sc.mesh, &d);
	if (tb_tech_reference(ref, s->r.sc.clear, &d, "sem", env) != TB_OK)
		return TB_ERROR;
	return tb_reflect_ref_balls(&s->r, ref, env->frame) ? TB_OK : tb_tech_reference_failure(ref, "sem", env);
}

const tb_technique tb_technique_sem = {
	.name = "sem",
	.family = "reflections",
	.summary = "sphere environment mapping: a sphere or torus reflecting a sphere map, coordinates per vertex "
		   "or per pixel",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.choose_cases = choose,
	.check = check,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.ideal = tb_reflect_state_ideal, /* the true world-space reflection, whatever the view */
	.destroy = tb_reflect_state_destroy,
	.release = release,
};

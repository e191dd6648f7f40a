/* bump.c - bump mapping (issue 10): a torus or a plane whose normal is
 * perturbed per pixel from a texture, lit by a moving point light with
 * Phong's model (techniques/common/phong.h, and its sources), and judged
 * against its C twins and the true surface.
 *
 * The relief is bench/scene/relief.h's height field (bricks, mortar
 * grooves, round bumps); its three maps (base, normal, height: built in or
 * the user's, --normal-map, --height-map, --base-map; a bad file FAILs the
 * case, naming it), their units and filters are relief_maps.h's.
 * The plane is mirrored at x = 0 (s runs backwards on x > 0, tangent w =
 * -1 there), as mirrored UV islands are, so that handedness matters.
 * Options: mesh, relief, space, normal_y, taps, scale, steps, Phong's,
 * filter; defect plants a GLSL-only fault (negative controls, never in the
 * default suite). The decision suite (choose, docs/choosing.md): every
 * relief on the torus at a shallow (0.03) and a deep (0.08) depth. The light
 * orbits with the frame clock: verified at the same frame on every backend.
 *
 * Verification: the reference shades with the C twins (bump_twin.c);
 * lookups are judged by the lookup rules, the lighting by the interval twin
 * tb__bump_fs_interval (normalize, dot, max, pow, reflect are not monotonic
 * in the texels). Tolerance, and where it comes from: the verifier's colour
 * threshold, 2^-7 strict (an 8-bit framebuffer less one bit; 2^-6 where a
 * lookup filters linearly) around the interval enclosure of the shading
 * over every legal lookup result, plus two widenings in the twin for float
 * error GLSL leaves to the implementation: the unit L and E by 2^-13 per
 * component (interpolated, normalised varyings and pow = exp2(f log2 x):
 * measured on llvmpipe, one highlight pixel in 65536 was 5/255 off with
 * exact vectors), and each height tap by 1/255 (8-bit filtering arithmetic,
 * which the finite differences multiply by scale times the map's size).
 * What is left is far inside the threshold: under 4e-4 in R.E, 1.5/255 of
 * the specular term at f = 32; the planted faults move tens of 1/255.
 * Quality: the ideal is the true surface (relief_maps.h), 3 x 3 rays a pixel.
 */
#include "bench/run/inputs.h"
#include "techniques/bump.h"
#include "techniques/common/lifecycle.h"
#include "techniques/common/phong.h"       /* the light, its options, the ideal's shading */
#include "techniques/common/relief_maps.h" /* the maps and the true surface */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { FILTER_LINEAR, FILTER_TRILINEAR };

static const tb_option options[] = {
	{ .name = "mesh", .def = "torus", .allowed = "torus|plane", .map = TB_MAP(TB_RELIEF_TORUS, TB_RELIEF_PLANE),
	  .help = "a torus, or a plane mirrored at x = 0 (tangent handedness -1 on its right half)" },
	{ .name = "relief", .role = TB_ROLE_VARIANT, .def = "normal_map",
	  .allowed = "none_per_vertex|none_per_pixel|normal_map|height_map|parallax|parallax_occlusion",
	  .help = "Phong per vertex (Gouraud) or per pixel without relief; the normal from a normal map, from a height "
		  "map by finite differences; the normal map at a parallax-offset coordinate, or where a ray march "
		  "through the height field meets it" },
	{ .name = "space", .role = TB_ROLE_VARIANT, .def = "tangent", .allowed = "tangent|world", .map = TB_MAP(TB__BUMP_TANGENT, TB__BUMP_WORLD),
	  .omit_default = true, .case_prefix = "space_",
	  .help = "light and eye moved into tangent space per vertex, or the normal into world space per pixel" },
	{ .name = "normal_y", .role = TB_ROLE_VARIANT, .def = "up", .allowed = "up|down", .omit_default = true, .case_prefix = "y_",
	  .help = "the normal map's green: along +t (OpenGL's convention) or -t (the built-in map is made to match)" },
	{ .name = "taps", .role = TB_ROLE_VARIANT, .def = "4", .allowed = "3|4|sobel",
	  .map = TB_MAP(TB__BUMP_TAPS_3, TB__BUMP_TAPS_4, TB__BUMP_TAPS_SOBEL), .omit_default = true, .case_prefix = "taps",
	  .help = "height_map: forward differences (3 taps), central (4), or Sobel (as 4 bilinear taps)" },
	{ .name = "scale", .def = "0.03", .min = 0, .max = 0.2f, .omit_default = true, .case_prefix = "scale",
	  .help = "the relief's depth in texture units, a number in [0, 0.2] (the built-in normal map is made for it)" },
	{ .name = "steps", .role = TB_ROLE_VARIANT, .def = "5", .allowed = "1|2|3|4|5", .omit_default = true, .case_prefix = "steps",
	  .help = "parallax_occlusion: layers of the ray march (5 at most: 6 height lookups, the base and the normal "
		  "fill the reference's 8 per fragment)" },
	TB_OPTIONS_PHONG,
	{ .name = "defect", .role = TB_ROLE_CONTROL, .def = "none",
	  .allowed = "none|green_flip|handedness|world_light|reflect_sign|no_renormalize|deriv_scale|parallax_sign",
	  .omit_default = true, .case_prefix = "defect_",
	  .help = "a fault planted in the GLSL only (negative controls): the green channel flipped, the tangent's "
		  "handedness ignored, the light vector left in world space, reflect(L, N), the normal not "
		  "renormalised, the height difference not scaled by the map's size, the parallax offset (or the "
		  "occlusion march) taken toward the eye instead of away" },
	{ .name = "filter", .def = "linear", .allowed = "linear|trilinear", .map = TB_MAP(FILTER_LINEAR, FILTER_TRILINEAR),
	  .omit_default = true, .case_prefix = "",
	  .help = "the base and normal maps: LINEAR on level 0 (every relief alike, against a supersampled ideal), "
		  "or LINEAR_MIPMAP_LINEAR over box mipmaps (not with parallax_occlusion: its march moves the "
		  "coordinate discontinuously between the pixels of a quad, so the derivatives and the LOD are "
		  "not the surface's there and no two conformant devices agree; that needs textureGrad)" },
	TB_OPTION_POT,
};

static const char *const cases[] = {
	"mesh=torus:relief=none_per_vertex", "mesh=torus:relief=none_per_pixel", "mesh=torus:relief=normal_map",
	"mesh=plane:relief=normal_map:space=world", "mesh=torus:relief=height_map:taps=sobel",
	"mesh=plane:relief=parallax:camera=grazing", "mesh=plane:relief=parallax_occlusion:camera=grazing", NULL,
};

static const char *const full[] = {
	/* the relief family on the plane from high and grazing (the defaults have the low view) */
	"mesh=plane:relief=*:camera=high|grazing",
	"mesh=torus:relief=normal_map|parallax_occlusion:camera=high",
	/* shallow and deep relief: where the normal map is as good as the march, and where not */
	"mesh=plane:relief=normal_map|parallax_occlusion:scale=0.005|0.08:camera=high|grazing",
	/* the document's parameters as sweeps: where each variant breaks */
	"mesh=torus:relief=normal_map:light=*:shininess=8|128",
	"mesh=torus:relief=normal_map|parallax_occlusion:ambient_tint=cool:diffuse_tint=warm:specular_tint=blue",
	"mesh=plane:relief=parallax_occlusion:camera=grazing:light=grazing:shininess=8|128",
	"mesh=plane:relief=height_map:taps=3|sobel",
	"mesh=plane:relief=parallax_occlusion:camera=grazing:steps=2",
	"mesh=torus:relief=height_map|parallax:space=world",
	"mesh=plane:relief=normal_map:normal_y=down",
	"mesh=torus:relief=normal_map|height_map:filter=trilinear",
	NULL,
};

static const char *const choose[] = { "relief=none_per_vertex|none_per_pixel",
				      "scale=0.03|0.08:relief=normal_map|parallax",
				      "scale=0.03|0.08:relief=height_map:taps=3|4|sobel",
				      "scale=0.03|0.08:relief=parallax_occlusion:steps=3|5", NULL };

#define PLANE_CELLS 8  /* quads per side of each mirrored half */
#define IDEAL_RAYS 3   /* a side, per pixel */

typedef struct state {
	tb__bump_twin tw;
	int mesh;
	float light_radius, light_elev;
	tb_mesh geo;
	tb_relief_surface surf; /* the true surface under geo */
	tb_camera cam;
	tb_rmaps maps;
	float clear[4];
	char defines[256];
	tb_tech_mesh gpu; /* GPU side, with the maps' */
} state;

static bool check(const tb_params *p, char *err, size_t errlen)
{
	int relief = tb_param_enum(p, "relief"), defect = tb_param_enum(p, "defect");
	bool mapped = relief == TB__BUMP_NORMAL_MAP || relief == TB__BUMP_PARALLAX || relief == TB__BUMP_POM;
	bool tangent = tb_param_enum(p, "space") == TB__BUMP_TANGENT && relief != TB__BUMP_NONE_VERTEX;
	/* what each planted fault (in the order of defect's values) needs to show, and whether the case has it */
	static const char *const needs[] = { NULL, "a relief with a normal map (normal_map, parallax, parallax_occlusion)",
		"space=tangent and a per-pixel relief", "space=tangent and a per-pixel relief", NULL,
		"a relief with a normal map (normal_map, parallax, parallax_occlusion)", "relief=height_map",
		"relief=parallax or parallax_occlusion" };
	bool fits[] = { true, mapped, tangent, tangent, true, mapped, relief == TB__BUMP_HEIGHT_MAP,
			relief == TB__BUMP_PARALLAX || relief == TB__BUMP_POM };
	const char *need = fits[defect] ? NULL : needs[defect];
	if (!need && relief == TB__BUMP_POM && tb_param_enum(p, "filter") == FILTER_TRILINEAR) {
		snprintf(err, errlen, "bump: filter=trilinear does not go with relief=parallax_occlusion (its LOD is "
			 "undefined where the march changes layer within a quad; see `texbench list`)");
		return false;
	}
	if (need) {
		snprintf(err, errlen, "bump: defect=%s needs %s (relief=%s, space=%s)", tb_param_text(p, "defect"),
			 need, tb_param_text(p, "relief"), tb_param_text(p, "space"));
		return false;
	}
	/* an option given for a relief that does not read it: the case would
	 * be another's under a name that says otherwise */
	const char *unused = NULL, *why = NULL;
	if (tb_param_given(p, "taps") && relief != TB__BUMP_HEIGHT_MAP)
		unused = "taps", why = "is for relief=height_map (its finite differences)";
	else if (tb_param_given(p, "steps") && relief != TB__BUMP_POM)
		unused = "steps", why = "is for relief=parallax_occlusion (its march)";
	else if (tb_param_given(p, "normal_y") && !mapped)
		unused = "normal_y", why = "is the normal map's convention (relief=normal_map, parallax or "
					   "parallax_occlusion read one)";
	else if (tb_param_given(p, "scale") && (relief == TB__BUMP_NONE_VERTEX || relief == TB__BUMP_NONE_PIXEL))
		unused = "scale", why = "is the relief's depth (a relief other than none_per_vertex or none_per_pixel)";
	if (unused)
		snprintf(err, errlen, "bump: %s=%s %s, and relief=%s does not use it (leave %s out, or pick such a relief)",
			 unused, tb_param_text(p, unused), why, tb_param_text(p, "relief"), unused);
	return !unused;
}

static void release(void *sp)
{
	state *s = sp;
	if (!s)
		return;
	tb_mesh_free(&s->geo);
	tb_rmaps_free(&s->maps);
	free(s);
}

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = tb_tech_alloc(sizeof *s, "bump", env);
	if (!s)
		return TB_ERROR;
	tb__bump_twin *w = &s->tw;
	s->mesh = tb_param_enum(p, "mesh");
	w->relief = tb_param_enum(p, "relief");
	w->space = tb_param_enum(p, "space");
	w->taps = tb_param_enum(p, "taps");
	w->steps = (int)tb_param_num(p, "steps");
	w->heights = w->relief == TB__BUMP_HEIGHT_MAP ? (w->taps == TB__BUMP_TAPS_3 ? 3 : 4)
		     : w->relief == TB__BUMP_PARALLAX ? 1 : w->relief == TB__BUMP_POM ? w->steps + 1 : 0;
	int ysign = tb_param_is(p, "normal_y", "down") ? -1 : 1;
	float scale = (float)tb_param_num(p, "scale");
	bool pot = tb_param_enum(p, "pot") == 1, trilinear = tb_param_enum(p, "filter") == FILTER_TRILINEAR;
	tb_result r = tb_rmaps_mesh(s->mesh, PLANE_CELLS, scale, &s->geo, &s->surf, "bump", env) ? TB_OK : TB_ERROR;
	if (r == TB_OK)
		r = tb_rmaps_load(&s->maps, "bump", pot, ysign, scale, trilinear, env);
	if (r != TB_OK) {
		release(s);
		return r;
	}
	/* the plane seen closer the lower the camera, so that it fills the view */
	static const float plane_dist[3] = { 2.6f, 2.3f, 1.6f };
	int at = tb_param_enum(p, "camera");
	s->cam = tb_phong_camera(tb_phong_elevation(TB_PHONG_CAMERA, at),
				 s->mesh == TB_RELIEF_PLANE ? plane_dist[at] : 3.2f, env);
	s->light_elev = tb_phong_elevation(TB_PHONG_LIGHT, tb_param_enum(p, "light"));
	s->light_radius = s->mesh == TB_RELIEF_PLANE ? 2.0f : 2.6f;
	tb__bump_uniforms *u = &w->u;
	memcpy(u->mvp, s->cam.view_proj.m, sizeof u->mvp);
	memcpy(u->eye, (float[4]){ s->cam.desc.eye.x, s->cam.desc.eye.y, s->cam.desc.eye.z, 1 }, sizeof u->eye);
	tb_phong_terms(p, u->ambient, u->diffuse, u->specular);
	const tb_tech_texture *hm = &s->maps.map[TB_RMAP_HEIGHT];
	memcpy(u->relief, (float[4]){ scale, (float)ysign, (float)hm->w, (float)hm->h }, sizeof u->relief);
	tb_phong_orbit(u->light, s->light_radius, s->light_elev, 0);
	memcpy(s->clear, (float[4]){ 0.05f, 0.06f, 0.08f, 1 }, sizeof s->clear);
	char defect[64];
	tb_tech_defect_define(p, defect, sizeof defect);
	snprintf(s->defines, sizeof s->defines, "#define RELIEF %d\n#define TAPS %d\n#define STEPS %d\n%s%s", w->relief,
		 w->taps, w->steps, w->space == TB__BUMP_WORLD ? "#define SPACE_WORLD 1\n" : "", defect);
	cJSON_AddNumberToObject(env->metrics, "height_lookups", w->heights);
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	tb_program_desc pd = { .technique = "bump", .name = "bump", .depth_test = true,
			       .cull = s->mesh == TB_RELIEF_TORUS ? TB_CULL_BACK : TB_CULL_NONE, .defines = s->defines };
	if (!tb_tech_mesh_create(&s->gpu, dev, &s->geo, &pd, TB_MESH_ATTR_ALL) || !tb_rmaps_create(&s->maps, dev, "bump"))
		return tb_case_device_failure(env, dev, "bump");
	return TB_OK;
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	tb_phong_orbit(s->tw.u.light, s->light_radius, s->light_elev, env->time_s);
	tb_draw_desc d = { .uniforms = &s->tw.u, .uniforms_size = sizeof s->tw.u };
	tb_rmaps_bind(&s->maps, &d);
	return tb_tech_pass(dev, target, s->clear, &s->gpu, &d, "bump", env);
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	const tb__bump_twin *w = &s->tw;
	tb_phong_orbit(s->tw.u.light, s->light_radius, s->light_elev, env->time_s);
	bool gouraud = w->relief == TB__BUMP_NONE_VERTEX, world = w->space == TB__BUMP_WORLD;
	tb_ref_draw_desc d = {
		.vs = gouraud ? tb__bump_vs_vertex : world ? tb__bump_vs_world : tb__bump_vs_tangent,
		.fs = tb__bump_fs, .fs_interval = w->relief >= TB__BUMP_NORMAL_MAP ? tb__bump_fs_interval : NULL,
		.uniforms = w, .depth_test = true, .cull = s->mesh == TB_RELIEF_TORUS ? TB_CULL_BACK : TB_CULL_NONE,
		.varyings = gouraud ? TB__BUMP_VARYINGS_VERTEX : world ? TB__BUMP_VARYINGS_WORLD : TB__BUMP_VARYINGS_TANGENT };
	tb_rmaps_ref(&s->maps, &d);
	tb_mesh_ref_geometry(&s->geo, &d);
	return tb_tech_reference(ref, s->clear, &d, "bump", env);
}

/* The true surface, at the verified frame's light. */
static tb_result ideal(void *sp, uint8_t *out, const char **method, tb_case_env *env)
{
	state *s = sp;
	tb__bump_uniforms *u = &s->tw.u;
	tb_phong_orbit(u->light, s->light_radius, s->light_elev, env->time_s);
	tb_rmaps_light light = { u->light, u->eye, u->ambient, u->diffuse, u->specular };
	tb_mat4 inv = tb_mat4_inverse(s->cam.view_proj);
	return tb_rmaps_ideal(&s->maps, &s->surf, &light, inv.m, s->clear, IDEAL_RAYS, out, method, env);
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_tech_mesh_destroy(&s->gpu, dev);
	tb_rmaps_destroy(&s->maps, dev);
}

const tb_technique tb_technique_bump = {
	.name = "bump",
	.family = "relief",
	.summary = "bump mapping: normal maps, height maps, parallax and parallax occlusion under a moving Phong light",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.full_cases = full,
	.choose_cases = choose,
	.animated = true, /* the light moves with the frame: the ideal is the verified frame's */
	.check = check,
	.inputs = TB_INPUT_NORMAL_MAP | TB_INPUT_HEIGHT_MAP | TB_INPUT_BASE_MAP,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.ideal = ideal,
	.destroy = destroy,
	.release = release,
};

/* test_bands.c - the reference rasterizer gives the same target however
 * its rows are cut into bands (bench/ref/raster.c: one thread per band,
 * each with its own lookups and alternatives, merged at the end of a
 * draw). For cases that exercise every path (silhouettes and their
 * alternatives, depth ties, culling, several draws into one target, cube
 * and 2D lookups, dependent lookups), the reference drawn in one band and
 * in 3, 5 and 8 (more than this machine's cores: the rest run in turn) must
 * agree in every pixel's colour, depth, record and lookups, in its list of
 * alternatives, and in its coverage flags. A planted difference (one
 * pixel's recorded lookup moved) must be found.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/run/run.h"
#include "check.h"
#include "techniques/registry.h"

enum { W = 97, H = 61 }; /* odd: bands end inside quads' rows only where they must not */

static bool same_lookups(const tb_ref_lookup *a, const tb_ref_lookup *b, int n)
{
	for (int k = 0; k < n; k++)
		if (a[k].unit != b[k].unit || a[k].cube != b[k].cube || a[k].bias != b[k].bias ||
		    memcmp(a[k].coord, b[k].coord, sizeof a[k].coord) || memcmp(a[k].ddx, b[k].ddx, sizeof a[k].ddx) ||
		    memcmp(a[k].ddy, b[k].ddy, sizeof a[k].ddy))
			return false;
	return true;
}

static bool same_record(const tb_ref_target *ta, const tb_ref_pixel *a, const tb_ref_target *tb,
			const tb_ref_pixel *b)
{
	tb_ref_pixel x = *a, y = *b;
	x.lookup_at = y.lookup_at = 0; /* where the lookups lie may differ; what they are may not */
	return memcmp(&x, &y, sizeof x) == 0 &&
	       same_lookups(tb_ref_pixel_lookups(ta, a), tb_ref_pixel_lookups(tb, b), a->lookups);
}

/* The first pixel where the two targets differ, -1 when none. */
static long first_difference(const tb_ref_target *a, const tb_ref_target *b)
{
	for (size_t i = 0; i < (size_t)W * H; i++) {
		if (memcmp(&a->color[i * 4], &b->color[i * 4], 4 * sizeof(float)) || a->depth[i] != b->depth[i] ||
		    a->uncertain[i] != b->uncertain[i] || a->certain[i] != b->certain[i] || a->zslope[i] != b->zslope[i] ||
		    !same_record(a, &a->pixels[i], b, &b->pixels[i]))
			return (long)i;
		const tb_ref_alt *x = tb_ref_pixel_alt(a, i, NULL), *y = tb_ref_pixel_alt(b, i, NULL);
		for (; x && y; x = tb_ref_pixel_alt(a, i, x), y = tb_ref_pixel_alt(b, i, y))
			if (x->z != y->z || x->level != y->level || !same_record(a, &x->rec, b, &y->rec))
				return (long)i;
		if (x || y)
			return (long)i;
	}
	return -1;
}

static tb_ref_target *draw(const tb_case *c, int bands, char *why, size_t len)
{
	cJSON *metrics = cJSON_CreateObject();
	tb_case_env env = { .width = W, .height = H, .metrics = metrics };
	void *state = NULL;
	tb_ref_target *ref = NULL;
	tb_ref_set_bands(bands);
	if (c->tech->prepare(&state, &c->params, &env) != TB_OK) {
		snprintf(why, len, "prepare: %.300s", env.reason);
	} else {
		env.frame = c->tech->animated || env.animated ? TB_VERIFY_FRAMES - 1 : 0;
		env.time_s = env.frame / TB_FRAME_HZ;
		ref = tb_ref_target_create(W, H);
		if (!ref || c->tech->reference(state, ref, &env) != TB_OK) {
			snprintf(why, len, "reference: %.300s", env.reason);
			tb_ref_target_destroy(ref);
			ref = NULL;
		}
	}
	if (state)
		c->tech->release(state);
	cJSON_Delete(metrics);
	tb_ref_set_bands(0);
	return ref;
}

int main(void)
{
	tb_registry_use();
	char *specs[] = { "filters:levels=box:min=linear_mipmap_linear:aniso=4",
				"filters:view=closeup:mag=nearest",
				"sem:object=torus:coords=per_vertex:balls=on",
				"cem_static:object=torus:view=side:filter=trilinear",
				"cem_dynamic:object=sphere:face=32",
				"bump:relief=parallax_occlusion",
				"bump:mesh=plane:relief=height_map:camera=grazing",
				"texenv:mode=blend:format=rgba",
				"lit_torus" };
	tb_case_list list;
	char err[TB_ERR_LEN];
	if (!CHECK(tb_cases_build(&list, specs, (int)(sizeof specs / sizeof specs[0]), NULL, 0, err, sizeof err),
		   "cases: %s", err))
		return check_summary();
	int alts = 0;
	for (int i = 0; i < list.count; i++) {
		const tb_case *c = &list.items[i];
		char why[TB_ERR_LEN] = "";
		tb_ref_target *one = draw(c, 1, why, sizeof why);
		if (!CHECK(one, "%s in one band: %s", c->name, why))
			continue;
		for (size_t p = 0; p < (size_t)W * H; p++)
			alts += tb_ref_pixel_alt(one, p, NULL) != NULL;
		const int counts[] = { 3, 5, 8 };
		for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
			tb_ref_target *many = draw(c, counts[k], why, sizeof why);
			if (!CHECK(many, "%s in %d bands: %s", c->name, counts[k], why))
				continue;
			long at = first_difference(one, many);
			CHECK(at < 0, "%s: %d bands draw what one does (first difference at x %ld, y %ld)", c->name,
			      counts[k], at % W, at / W);
			if (k == 0 && at < 0) { /* the comparison finds a planted difference */
				for (size_t p = 0; p < (size_t)W * H; p++)
					if (many->pixels[p].lookups > 0) {
						((tb_ref_lookup *)tb_ref_pixel_lookups(many, &many->pixels[p]))[0].coord[0] += 1e-3f;
						CHECK(first_difference(one, many) == (long)p, "%s: a lookup moved at pixel %zu is "
						      "found", c->name, p);
						break;
					}
			}
			tb_ref_target_destroy(many);
		}
		tb_ref_target_destroy(one);
	}
	CHECK(alts > 100, "the cases have alternatives to compare (%d pixels with some)", alts);
	tb_cases_free(&list);
	return check_summary();
}

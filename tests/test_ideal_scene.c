/* test_ideal_scene.c - every variant of one family scene has one ideal.
 *
 * The run makes a family scene's ideal once and judges every variant of
 * that scene against it (bench/run/figures.c: the cache is keyed by
 * family and scene, tb_case_scene), which is sound only if each variant's
 * own ideal is that same image: the options whose role is
 * TB_ROLE_VARIANT must play no part in it, and the techniques of one
 * family must make one ideal of one scene (sem's, cem_static's and
 * cem_dynamic's ray-traced reflections alike). Here each case of the
 * decision suite makes its ideal by itself, at a small size and at the
 * frame the harness verifies, and the ideals of a family scene must be
 * equal byte for byte; the ideals of two different scenes must differ (so
 * that the comparison can fail: bump's shallow and deep relief, the
 * reflections with and without the balls).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/run/run.h"
#include "check.h"
#include "techniques/registry.h"

enum { W = 48, H = 36, MAX_SCENES = 32 };

static const char *option_value(void *ctx, int i)
{
	return ((const tb_params *)ctx)->value[i];
}

/* FNV-1a 64 of the case's ideal made by itself (its technique's, or the
 * lookup ideal of its reference); false with why. */
static bool ideal_hash(const tb_case *c, uint64_t *hash, char *why, size_t whylen)
{
	cJSON *metrics = cJSON_CreateObject();
	tb_case_env env = { .width = W, .height = H, .metrics = metrics };
	void *state = NULL;
	uint8_t *px = malloc((size_t)W * H * 4);
	tb_ref_target *ref = NULL;
	bool ok = false;
	if (c->tech->prepare(&state, &c->params, &env) != TB_OK) {
		snprintf(why, whylen, "prepare: %.400s", env.reason);
		goto out;
	}
	env.frame = c->tech->animated || env.animated ? TB_VERIFY_FRAMES - 1 : 0; /* the harness's verified frame */
	env.time_s = env.frame / TB_FRAME_HZ;
	ref = tb_ref_target_create(W, H);
	if (!ref || c->tech->reference(state, ref, &env) != TB_OK) {
		snprintf(why, whylen, "reference: %.400s", env.reason);
		goto out;
	}
	const char *method = NULL;
	if (c->tech->ideal ? c->tech->ideal(state, px, &method, &env) != TB_OK
			   : !tb_ref_ideal(ref, px, env.reason, sizeof env.reason)) {
		snprintf(why, whylen, "ideal: %.400s", env.reason);
		goto out;
	}
	uint64_t h = 1469598103934665603ull;
	for (size_t i = 0; i < (size_t)W * H * 4; i++)
		h = (h ^ px[i]) * 1099511628211ull;
	*hash = h;
	ok = true;
out:
	tb_ref_target_destroy(ref);
	if (state)
		c->tech->release(state);
	cJSON_Delete(metrics);
	free(px);
	return ok;
}

int main(void)
{
	tb_registry_use();
	tb_case_list list;
	char err[TB_ERR_LEN];
	if (!CHECK(tb_cases_build_suite(&list, TB_SUITE_CHOOSE, NULL, 0, NULL, 0, err, sizeof err), "choose: %s", err))
		return check_summary();
	char scenes[MAX_SCENES][700], first[MAX_SCENES][TB_CASE_NAME_LEN];
	uint64_t hashes[MAX_SCENES];
	int count[MAX_SCENES] = { 0 }, differing[MAX_SCENES] = { 0 }, nscenes = 0;
	for (int i = 0; i < list.count; i++) {
		const tb_case *c = &list.items[i];
		char scene[600], key[700], why[TB_ERR_LEN] = "";
		uint64_t h = 0;
		if (!CHECK(c->tech->family, "%s: a technique of the decision suite has a family", c->name) ||
		    !CHECK(ideal_hash(c, &h, why, sizeof why), "%s: its ideal: %s", c->name, why))
			continue;
		tb_case_scene(c->tech, option_value, (void *)&c->params, scene, sizeof scene);
		snprintf(key, sizeof key, "%s: %s", c->tech->family, scene);
		int k = 0;
		while (k < nscenes && strcmp(scenes[k], key) != 0)
			k++;
		if (k == MAX_SCENES)
			continue;
		if (k == nscenes) {
			snprintf(scenes[k], sizeof scenes[k], "%s", key);
			snprintf(first[k], sizeof first[k], "%s", c->name);
			hashes[k] = h;
			nscenes++;
		}
		count[k]++;
		if (h != hashes[k]) {
			differing[k]++;
			CHECK(false, "%s: its own ideal differs from %s's, of the same scene '%s'", c->name, first[k], key);
		}
	}
	for (int k = 0; k < nscenes; k++)
		CHECK(differing[k] == 0, "'%s': %d variants, one ideal (%d differ)", scenes[k], count[k], differing[k]);
	/* two scenes of one family are different images: the comparison above can fail */
	int pairs = 0;
	for (int a = 0; a < nscenes; a++)
		for (int b = a + 1; b < nscenes; b++) {
			size_t fa = strcspn(scenes[a], ":");
			if (fa != strcspn(scenes[b], ":") || strncmp(scenes[a], scenes[b], fa) != 0)
				continue;
			pairs++;
			CHECK(hashes[a] != hashes[b], "'%s' and '%s': two scenes, two ideals", scenes[a], scenes[b]);
		}
	CHECK(pairs >= 2, "at least two families with two scenes each (%d pairs): relief shallow and deep, the "
	      "reflections still and moving", pairs);
	tb_cases_free(&list);
	return check_summary();
}

/* report.h - what the report writers share with the commands of reports/:
 * a case's family and scene. The results document itself (written by the
 * run, read back here) is bench/run/results.h.
 */
#ifndef TB_REPORT_H
#define TB_REPORT_H

#include "bench/run/results.h"

/* reports/recommend.c: a case's family and scene ("filtering: wrap=repeat
 * ..."), the group within which its variants' quality figures compare (one
 * ideal: the HTML report's Pareto fronts); false for a case of no family or
 * one not compared on quality (filters with marked levels). */
bool tb_case_family_scene(const cJSON *c, char *out, size_t outlen);

/* reports/recommend.c: the recommendation over a results document (schema
 * texbench-recommend/1, docs/choosing.md): per device, family and scene
 * the pick by TB_PICK_RULE (reports/pick.h). Zero in a field of the ask
 * means its default: a 16.7 ms frame, no memory budget, any FLIP, the
 * margin TB_SAME_FLIP, the run's own size, every started backend. path:
 * the results' name, recorded. The caller deletes the document. */
typedef struct tb_recommend_ask {
	double budget_ms, budget_mb, min_quality, same_flip;
	int width, height;   /* the resolution costs are scaled to */
	const char *backend; /* only this one */
} tb_recommend_ask;
cJSON *tb_recommend_doc(const cJSON *res, const char *path, const tb_recommend_ask *ask);
/* A device's answer (an entry of the document's devices) for one family
 * and scene, or NULL. */
const cJSON *tb_recommend_answer(const cJSON *dev, const char *family, const char *scene);

#endif

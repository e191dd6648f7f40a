/* pick.h - the rule that picks a variant among the candidates of one
 * scene on one device (reports/pick.c), shared by texbench recommend
 * (reports/recommend.c) and what uses its answers. Private to reports/
 * (tb__).
 *
 *   tb__candidate cs[N] = { ... one per conformant variant ... };
 *   cJSON *answer = tb__pick_decide(cs, n, &(tb__ask){ .budget_ms = 4, .min_quality = 1,
 *                                                     .same_flip = TB_SAME_FLIP, .scale = 1 });
 *   // { candidates, pick, runner_up {lost}, best_quality, with_larger_budget }, or NULL when n == 0
 */
#ifndef TB_REPORTS_PICK_H
#define TB_REPORTS_PICK_H

#include <cjson/cJSON.h>
#include <stdbool.h>

/* The margin: two variants whose mean FLIPs against the scene's ideal
 * differ by less than this are not told apart (see TB_PICK_RULE). Where it
 * comes from (docs/choosing.md): two conformant devices drawing the same
 * variant differ by that much on their own. llvmpipe (gl) and SwiftShader
 * (vk) on the default suite's 59 cases with quality figures, measured
 * 2026-12-22: |FLIP difference| median 0.0024, 90th percentile 0.014,
 * largest 0.026 (llvmpipe and lavapipe, one rasterizer, 7e-6). A
 * difference that one variant's implementations make alone cannot tell
 * two variants apart; 0.01 sits between the median and the 90th
 * percentile. The FLIP paper (Andersson et al. 2020) gives no pooled
 * threshold of its own. */
#define TB_SAME_FLIP 0.01
#define TB_PICK_RULE                                                                                                   \
	"candidates: the conformant variants (PASS, QUALITY_WARNING) of one scene; they fit when their cost is within "  \
	"--budget-ms, their memory within --budget-mb and their FLIP at most --min-quality. Of those that fit, the "    \
	"ones whose FLIP is within --same-flip of the best are not told apart from it; the pick is the cheapest of "   \
	"them, two costs whose 95% intervals overlap being a tie, which goes to less memory, then to less load-time " \
	"cost (load_ms: a mip chain's making), then to the lower FLIP. "                                              \
	"The runner-up is the pick of the rest; the next budget step is the cheapest variant that does not fit and "    \
	"is visibly better (FLIP lower by more than the margin)."

typedef struct tb__candidate {
	const char *name, *status;
	double measured_ms, cost_ms, flip, psnr;
	double cost_lo, cost_hi; /* the scaled median's 95% interval (cost_ms both when not measured) */
	double memory_bytes;     /* < 0: not recorded */
	double load_ms;          /* the load-time cost, apart from the frame (a chain's making); NAN: none */
} tb__candidate;

typedef struct tb__ask {
	double budget_ms, min_quality; /* min_quality: the largest FLIP accepted */
	double budget_bytes;           /* 0: no memory budget */
	double same_flip;              /* the margin: FLIPs closer than this are not told apart */
	double scale;                  /* target pixels over measured pixels */
} tb__ask;

/* The family's answer (TB_PICK_RULE): pick, runner-up and why it lost,
 * the best quality within the budgets where the pick is not it, the next
 * budget step; NULL when n is 0. Sorts cs (best quality first). */
cJSON *tb__pick_decide(tb__candidate *cs, int n, const tb__ask *q);

#endif

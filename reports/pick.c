/* pick.c - the rule that picks a variant (pick.h, TB_PICK_RULE): which
 * candidates fit the budgets, which are not told apart from the best,
 * ties of cost, the runner-up, the best quality, the next budget step. */
#include "pick.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Better first: lower FLIP, then cheaper. */
static int by_quality(const void *pa, const void *pb)
{
	const tb__candidate *a = pa, *b = pb;
	if (a->flip != b->flip)
		return a->flip < b->flip ? -1 : 1;
	return (a->cost_ms > b->cost_ms) - (a->cost_ms < b->cost_ms);
}

static cJSON *candidate_json(const tb__candidate *c)
{
	cJSON *o = cJSON_CreateObject();
	cJSON_AddStringToObject(o, "case", c->name);
	cJSON_AddStringToObject(o, "status", c->status);
	cJSON_AddNumberToObject(o, "cost_ms", c->cost_ms);
	cJSON *ci = cJSON_AddArrayToObject(o, "cost_ci95");
	cJSON_AddItemToArray(ci, cJSON_CreateNumber(c->cost_lo));
	cJSON_AddItemToArray(ci, cJSON_CreateNumber(c->cost_hi));
	cJSON_AddNumberToObject(o, "measured_ms", c->measured_ms);
	cJSON_AddNumberToObject(o, "flip", c->flip);
	if (isfinite(c->psnr))
		cJSON_AddNumberToObject(o, "psnr_db", c->psnr);
	if (c->memory_bytes >= 0)
		cJSON_AddNumberToObject(o, "memory_bytes", c->memory_bytes);
	if (isfinite(c->load_ms)) /* paid once when the texture is made, not in every frame */
		cJSON_AddNumberToObject(o, "load_ms", c->load_ms);
	return o;
}


static bool fits(const tb__candidate *c, const tb__ask *q)
{
	return c->cost_ms <= q->budget_ms && c->flip <= q->min_quality &&
	       !(q->budget_bytes > 0 && c->memory_bytes > q->budget_bytes);
}

/* Two costs tie when their intervals overlap: the measurement cannot
 * order them. */
static bool cost_tie(const tb__candidate *a, const tb__candidate *b)
{
	return a->cost_lo <= b->cost_hi && b->cost_lo <= a->cost_hi;
}

/* A load-time cost that is not recorded is none. */
static double load_of(const tb__candidate *c)
{
	return isfinite(c->load_ms) ? c->load_ms : 0;
}

/* a before b as a pick among candidates of no visible quality difference:
 * the cheaper, or at a tie the one of less memory, then of less load time
 * (paid once, but paid: a FLIP difference within the margin is not worth
 * it), then the better FLIP. */
static bool cheaper(const tb__candidate *a, const tb__candidate *b)
{
	if (!cost_tie(a, b))
		return a->cost_ms < b->cost_ms;
	double ma = a->memory_bytes < 0 ? INFINITY : a->memory_bytes, mb = b->memory_bytes < 0 ? INFINITY : b->memory_bytes;
	if (ma != mb)
		return ma < mb;
	if (load_of(a) != load_of(b))
		return load_of(a) < load_of(b);
	return a->flip < b->flip || (a->flip == b->flip && a->cost_ms < b->cost_ms);
}

/* The rule (texbench recommend --help): among the candidates that fit
 * the budgets, those whose FLIP is within the margin of the best are not
 * told apart from it; of those the cheapest (cheaper) is picked. Returns
 * the index, or -1 when nothing fits; skip: an index to leave out (-1). */
static int choose_one(const tb__candidate *cs, int n, const tb__ask *q, int skip)
{
	double best = INFINITY;
	for (int i = 0; i < n; i++)
		if (i != skip && fits(&cs[i], q) && cs[i].flip < best)
			best = cs[i].flip;
	int pick = -1;
	for (int i = 0; i < n; i++)
		if (i != skip && fits(&cs[i], q) && cs[i].flip <= best + q->same_flip &&
		    (pick < 0 || cheaper(&cs[i], &cs[pick])))
			pick = i;
	return pick;
}

static void why_lost(const tb__candidate *r, const tb__candidate *p, const tb__ask *q, char *out, size_t len)
{
	if (r->flip > p->flip + q->same_flip)
		snprintf(out, len, "visibly lower quality: FLIP %.4f against %.4f (margin %.4f)", r->flip, p->flip,
			 q->same_flip);
	else if (!cost_tie(r, p))
		snprintf(out, len, "no visible quality difference (FLIP %.4f against %.4f, within %.4f), dearer: "
			 "%.3f ms against %.3f ms", r->flip, p->flip, q->same_flip, r->cost_ms, p->cost_ms);
	else
		snprintf(out, len, "no visible quality difference (FLIP %.4f against %.4f, within %.4f) and a cost "
			 "tie (%.3f ms against %.3f ms, intervals overlap): %s", r->flip, p->flip, q->same_flip,
			 r->cost_ms, p->cost_ms,
			 r->memory_bytes > p->memory_bytes ? "more memory"
			 : load_of(r) > load_of(p)	    ? "a longer load at the same memory"
							    : "lower quality at the same memory and load");
}

cJSON *tb__pick_decide(tb__candidate *cs, int n, const tb__ask *q)
{
	if (n == 0)
		return NULL;
	qsort(cs, (size_t)n, sizeof *cs, by_quality);
	cJSON *o = cJSON_CreateObject();
	cJSON_AddNumberToObject(o, "candidates", n);
	cJSON *costs = cJSON_AddObjectToObject(o, "costs"); /* every candidate's cost, by case: for comparisons */
	for (int i = 0; i < n; i++)
		cJSON_AddNumberToObject(costs, cs[i].name, cs[i].cost_ms);
	int pick = choose_one(cs, n, q, -1);
	if (pick < 0) {
		int cheapest = 0;
		for (int i = 1; i < n; i++)
			if (cs[i].cost_ms < cs[cheapest].cost_ms)
				cheapest = i;
		char why[256];
		snprintf(why, sizeof why, "nothing fits: the cheapest, %.120s, costs %.3f ms (FLIP %.4f)",
			 cs[cheapest].name, cs[cheapest].cost_ms, cs[cheapest].flip);
		cJSON_AddNullToObject(o, "pick");
		cJSON_AddStringToObject(o, "why", why);
	} else {
		cJSON_AddItemToObject(o, "pick", candidate_json(&cs[pick]));
		int runner = choose_one(cs, n, q, pick);
		if (runner >= 0) {
			cJSON *r = candidate_json(&cs[runner]);
			char lost[300];
			why_lost(&cs[runner], &cs[pick], q, lost, sizeof lost);
			cJSON_AddStringToObject(r, "lost", lost);
			cJSON_AddItemToObject(o, "runner_up", r);
		}
		/* cs is best first: the first that fits is the best quality within the budgets */
		for (int i = 0; i < n; i++)
			if (fits(&cs[i], q)) {
				if (i != pick && cs[i].flip < cs[pick].flip) {
					cJSON *b = candidate_json(&cs[i]);
					cJSON_AddStringToObject(b, "note", "the best quality within the budgets, not "
									   "visibly better than the pick");
					cJSON_AddItemToObject(o, "best_quality", b);
				}
				break;
			}
	}
	/* the next budget step: the cheapest that does not fit and is visibly better than the pick (or than
	 * nothing) */
	int step = -1;
	for (int i = 0; i < n; i++)
		if (!fits(&cs[i], q) && cs[i].flip <= q->min_quality &&
		    (pick < 0 || cs[i].flip < cs[pick].flip - q->same_flip) && (step < 0 || cheaper(&cs[i], &cs[step])))
			step = i;
	if (step >= 0) {
		cJSON *l = candidate_json(&cs[step]);
		cJSON_AddNumberToObject(l, "budget_ms_needed", cs[step].cost_ms > q->budget_ms ? cs[step].cost_ms
												: q->budget_ms);
		if (q->budget_bytes > 0 && cs[step].memory_bytes > q->budget_bytes)
			cJSON_AddNumberToObject(l, "budget_mb_needed", cs[step].memory_bytes / (1024.0 * 1024.0));
		cJSON_AddItemToObject(o, "with_larger_budget", l);
	}
	return o;
}

/* result.h - a case and what running it measured: the types the harness
 * fills and the report writers (reports/) read, apart from the harness so
 * that the reports need nothing of how cases run.
 *
 * Ownership: a tb_case_result owns its metrics (tb_case_result_free).
 */
#ifndef TB_RESULT_H
#define TB_RESULT_H

#include "bench/run/stats.h"
#include "bench/run/technique.h"
#include "bench/judge/judge.h"

#define TB_CASE_NAME_LEN 256
#define TB_PATH_LEN 1024

typedef struct tb_case {
	const tb_technique *tech;
	tb_params params;
	char name[TB_CASE_NAME_LEN];
} tb_case;

/* A timed operation's cost (tb_technique.timed_op), in ms per run. */
typedef struct tb_op_result {
	char name[TB_OP_NAME_LEN];
	double bytes;           /* declared data per run; 0: none (no throughput) */
	bool has_ms, has_gpu;
	tb_stats ms, gpu_ms;
} tb_op_result;

/* How a case warmed up before its timed frames. */
typedef struct tb_warmup {
	int frames;  /* frames drawn untimed */
	double ms;   /* how long they took */
	bool steady; /* the last two windows agreed (or --warmup N was given) */
} tb_warmup;

/* One finished case, as the child measured it. */
typedef struct tb_case_result {
	const tb_case *c;
	const char *backend;
	tb_status status;
	char reason[TB_ERR_LEN];
	bool has_frame, has_gpu;
	tb_stats frame_ms, gpu_ms;
	double *frame_samples;  /* the timed frames' times in order, ms (owned; frame_ms.samples) */
	tb_warmup warmup;
	int frame_sample_count;
	int pass_count;         /* passes with their own GPU time in every timed frame (0: none) */
	tb_stats pass_gpu_ms[TB_MAX_PASSES];
	int op_count;
	tb_op_result ops[TB_MAX_OPS];
	bool verified;
	tb_verify_result verify;
	double ref_ms, verify_ms;
	int image_count;
	char images[3][TB_PATH_LEN];
	cJSON *metrics;         /* the technique's own results (owned; tb_case_result_free) */
} tb_case_result;

void tb_case_result_free(tb_case_result *r);

#endif

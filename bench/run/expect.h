/* expect.h - regression CI around a run (issue 12, sections 3 and 4):
 * expectation baselines, flake lists with retries, baselines written from a
 * run's failures, and shards of the case list (bench/run/expect.c,
 * bench/run/shard.c; `texbench merge` joins shards: reports/merge.c).
 *
 *   tb_case_rules expect;
 *   if (!tb_case_rules_load("baseline.txt", TB_RULES_EXPECT, &expect, err, sizeof err)) ...
 *   cfg.ci.expect = &expect;                 // the run's exit status counts unexpected results only
 *   ...tb_run(&cfg, &list)...
 *   tb_case_rules_free(&expect);
 *
 * An expectation file (deqp-runner's baseline style) has a line per rule,
 * `backend,case-glob,STATUS[ warned_pixels=N][,reason]`; a flake file a line per rule,
 * `[backend,]case-glob`. In both, blank lines and lines whose first
 * non-blank character is '#' are ignored, fields are trimmed, the backend
 * is a backend's name or a glob over the names ("*"), the case glob is
 * fnmatch(3) over the dotted case name, and the first rule that matches a
 * case decides. A bad line is refused as "FILE:LINE: what is wrong
 * (expected ...)".
 *
 * Ownership: a tb_case_rules owns its copy of the text, into which its
 * rules point (tb_case_rules_free). The cJSON functions below change the
 * results they are given in place and return new trees the caller deletes.
 */
#ifndef TB_EXPECT_H
#define TB_EXPECT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cjson/cJSON.h>

#include "bench/judge/verify.h"

struct tb_case_list;

typedef struct tb_case_rule {
	const char *backend;  /* a backend's name or a glob over the names */
	const char *glob;     /* over the case's dotted name */
	tb_status status;     /* expectations: the status expected; flakes: TB_STATUS_COUNT */
	const char *reason;   /* expectations: the rest of the line ("" when none) */
	long warned_pixels;   /* expectations: "STATUS warned_pixels=N" (expect.c); -1 when not given */
	int line;             /* 1-based, in the file */
} tb_case_rule;

/* Warned pixels (verify.warned_pixels: those that pass only the relaxed
 * profile) are a regression when they grow beyond max(TB_WARNED_GROWTH x
 * the earlier count, the earlier count + TB_WARNED_FLOOR): in `texbench
 * compare` and `ab` (BASE against NEW) and with --expect (the rule's
 * warned_pixels=N against the run). QUALITY_WARNING never fails a run by
 * itself, so this is what sees a driver whose precision loss spreads from
 * a few pixels to a region. Tenfold: one build on one driver warns the
 * same pixels every run (llvmpipe is deterministic: 86 to 146 on gl's
 * trilinear floor here, by texbench version), and a change of the
 * verifier or the driver moves them by tens of percent; an order of
 * magnitude is a different behaviour. The floor, so that a count from 0
 * or 1 to 3 (pixels at an edge) is not one. */
#define TB_WARNED_GROWTH 10
#define TB_WARNED_FLOOR 16
static inline long tb_warned_limit(long before)
{
	long grown = before * TB_WARNED_GROWTH, floor = before + TB_WARNED_FLOOR;
	return grown > floor ? grown : floor;
}

typedef struct tb_case_rules {
	char name[256];       /* the file's name, for messages and the results */
	tb_case_rule *rules;
	int count;
	char *text;           /* the parsed copy the rules point into */
} tb_case_rules;

typedef enum { TB_RULES_EXPECT, TB_RULES_FLAKES } tb_rules_kind;

/* Parses len bytes of text (any bytes: a fuzzer's input is fine) as an
 * expectation file (`backend,case-glob,STATUS[,reason]`) or a flake file
 * (`[backend,]case-glob`); name is the file's name for messages. False with
 * "NAME:LINE: ..." in err, out then empty. tb_case_rules_load reads the
 * file first ("cannot read 'FILE': why"). */
bool tb_case_rules_parse(const char *text, size_t len, const char *name, tb_rules_kind kind, tb_case_rules *out,
			 char *err, size_t errlen);
bool tb_case_rules_load(const char *path, tb_rules_kind kind, tb_case_rules *out, char *err, size_t errlen);
void tb_case_rules_free(tb_case_rules *r);

/* The first rule that matches the case on the backend, or NULL. */
const tb_case_rule *tb_case_rules_match(const tb_case_rules *r, const char *backend, const char *case_name);

/* --shard K/N: the cases whose rank in the sorted list of distinct case
 * names is K-1 modulo N (round-robin: shards differ by one case at most,
 * and each technique's cases spread over the shards), run in the list's
 * order. The run records what it was asked for before the shard was taken,
 * so that `texbench merge` can tell shards of one run. */
typedef struct tb_shard {
	int index, count;        /* K and N (1-based); count 0: not sharded */
	const char *suite;       /* the suite's name, recorded */
	int suite_cases;         /* cases before sharding */
	uint64_t suite_hash;     /* FNV-1a 64 over their sorted names, each with its NUL */
} tb_shard;
#define TB_SHARD_METHOD "round-robin over the sorted case names"

/* "K/N" with 1 <= K <= N <= 100000, digits only; false for anything else. */
bool tb_shard_parse(const char *text, int *index, int *count);
/* Records the list's count and hash in s, then keeps only shard
 * s->index/s->count of it (all of it when s->count is 0). */
void tb_cases_shard(struct tb_case_list *list, tb_shard *s);

/* What tb_run does for CI (tb_run_config.ci). Zero: none of it. */
#define TB_DEFAULT_RETRIES 2
#define TB_MAX_RETRIES 10
typedef struct tb_ci_options {
	const tb_case_rules *expect;     /* --expect FILE: the exit status counts unexpected results only */
	const tb_case_rules *flakes;     /* --flakes FILE: failing matching cases are run again */
	int retries;                     /* --retries N: at most N more attempts; 0: TB_DEFAULT_RETRIES */
	const char *write_expectations;  /* --write-expectations FILE: the run's failures as a baseline */
	tb_shard shard;                  /* --shard K/N and the suite (tb_cases_shard) */
} tb_ci_options;

/* A result (a case's JSON) to run again: --flakes matches it, its status
 * fails the run, and --expect does not expect that status. */
bool tb_ci_should_retry(const tb_ci_options *o, const cJSON *result);
/* Joins a new attempt to the earlier ones: returns again, with "attempts"
 * (each attempt's status and reason, in order) and "flaky" (true when it
 * no longer fails the run: only failing attempts are retried). */
cJSON *tb_ci_join_attempts(const cJSON *earlier, cJSON *again);

/* After the run: marks each case with its expectation when o->expect is
 * set ("expected", "expectation", "outcome": expected, unexpected failure,
 * unexpected pass, unexpected status) and returns the top-level members
 * the results file gets: "suite", "shard" (null when not sharded),
 * "expectations" and "flakes" (tb_ci_summary). */
cJSON *tb_ci_finish(const tb_ci_options *o, cJSON *cases);
/* The summaries from the cases' marks alone (so that merge can rebuild
 * them): expectations {file, rules, expected_failures,
 * unexpected_failures, unexpected_passes, unexpected_statuses} and flakes
 * {file, retries, flaky, failed_every_attempt}; the lists hold {backend,
 * case, status, expected | attempts}. expect_file / flakes_file NULL: that
 * summary is left out. */
void tb_ci_summarize(cJSON *top, const cJSON *cases, const char *expect_file, int rules, const char *flakes_file,
		     int retries);
/* Cases whose status fails the run and that are not expected ("expected"
 * true): what makes the exit status 1. */
int tb_ci_unexpected_failures(const cJSON *cases);
/* The summaries in words, after the run's table: each unexpected failure,
 * unexpected pass ("remove it from the baseline") and flaky case. */
void tb_ci_print(FILE *out, const cJSON *top);

/* Writes the cases whose status fails the run as an expectation file that
 * a later --expect accepts, and each QUALITY_WARNING with its warned
 * pixels ("QUALITY_WARNING warned_pixels=N": more than tb_warned_limit(N)
 * later is an unexpected failure); NOT_SUPPORTED needs no line. False with
 * the reason in err. */
bool tb_expect_write(const char *path, const cJSON *cases, char *err, size_t errlen);

#endif

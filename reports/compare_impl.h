/* compare_impl.h - what the parts of `texbench compare` share (reports/:
 * compare_load.c reads the sides and their environments, compare.c judges
 * each case and runs the comparison, compare_write.c writes the table,
 * JSON and JUnit); not for other files: they use compare.h. */
#ifndef TB_COMPARE_IMPL_H
#define TB_COMPARE_IMPL_H

#include "compare.h"
#include "report.h"
#include "writers.h"

#include "bench/run/significance.h"

#include <stdbool.h>
#include <stdio.h>

enum { MIN_SAMPLES = 10 };

/* One case on one backend, over a side's files (rounds). */
typedef struct side_case {
	const char *name, *backend;
	tb_status status;          /* the worst over the rounds */
	const char *status_name;   /* its name ("unknown" when texbench does not know it) */
	const char *reason;
	int rounds, unstable, timed; /* rounds with this case, unstable ones, timed ones */
	const char *unstable_why;  /* the first unstable round's stable_reason */
	double *x;                 /* every pooled round's samples, in order */
	int n, cap;
	int *groups;               /* samples per pooled round */
	int busy;                  /* rounds timed on a busy machine: not pooled, unless every round was */
	const char *busy_why;      /* the first busy round's stable_reason */
	double *bx;                /* the busy rounds' samples, groups, rounds (pooled when there is no other) */
	int bn, bcap, *bgroups, btimed;
	bool all_busy;             /* the pool is the busy rounds': no verdict */
	double flip;               /* the first round's mean FLIP; < 0 none */
	long warned;               /* the largest verify.warned_pixels over the rounds; < 0 none recorded */
	bool matched;
} side_case;

typedef struct side {
	const char *label; /* "BASE", "NEW", "A", "B" */
	char **paths;      /* the results files read (folders resolved) */
	cJSON **docs;
	int file_count;
	side_case *cases;
	int count, cap;
} side;

typedef struct env_diff {
	char field[96], base[160], new_[160];
} env_diff;

typedef struct diffs {
	env_diff *items;
	int count, cap;
} diffs;

typedef enum { CH_NONE, CH_REGRESSION, CH_CHANGED, CH_FIX, CH_ONLY_BASE, CH_ONLY_NEW } change;
extern const char *const tb__change_names[];

typedef struct row {
	side_case *b, *n;        /* BASE's and NEW's; one is NULL for a case in one run only */
	change status;
	bool tested;             /* both timed: an interval and a test */
	tb_ratio_ci ci;
	tb_mann_whitney mw;
	double p_holm;
	tb_time_verdict verdict;
	char why[320];           /* for unknown: what to run more of; else empty */
	bool has_flip;
	double flip_delta;
	int quality;             /* 1 worse, -1 better, 0 within the threshold or not measured */
	bool warned_grew;        /* NEW's warned pixels beyond tb_warned_limit(BASE's) */
} row;

typedef struct counts {
	int compared, status_regressions, slower, worse_quality, fixes, changed, faster, same, unknown, only_base,
		only_new, better_quality, warned_regressions;
} counts;

/* compare_load.c: the sides read and their environments compared */
side_case *tb__cmp_find_case(side *s, const char *name, const char *backend);
void tb__cmp_side_free(side *s);
bool tb__cmp_side_load(side *s, const tb__compare_options *o, const char *label, char **paths, int count);
void tb__cmp_environment_diffs(diffs *d, const side *base, const side *new_);

/* compare.c: the verdicts of one case */
bool tb__cmp_unstable(const side_case *c);
int tb__cmp_rounds_timed(const side_case *c);
bool tb__cmp_regressed(const row *r);
int tb__cmp_cmp_conformance(const void *pa, const void *pb);
int tb__cmp_cmp_time(const void *pa, const void *pb);

/* compare_write.c: the writers */
int tb__cmp_regressions(const counts *k);
void tb__cmp_print_table(FILE *f, const tb__compare_options *o, const side *sb, const side *sn, const diffs *d,
			row **rows, int count, int tested, const counts *k);
bool tb__cmp_write_json(const char *path, const tb__compare_options *o, const side *sb, const side *sn,
		       const diffs *d, row **rows, int count, const counts *k);
bool tb__cmp_write_junit(const char *path, const tb__compare_options *o, row **rows, int count, const counts *k);

#endif

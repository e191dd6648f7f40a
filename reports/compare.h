/* compare.h - regression CI: `texbench compare BASE NEW` (two results
 * files) and `texbench ab` (the same cases run alternately by two set-ups
 * in separate processes, then compared the same way).
 *
 *   texbench compare base/results.json new/ [--threshold 3%] [--flip-threshold 0.01]
 *                    [--json F] [--junit F]
 *   texbench ab --a 'LP_NUM_THREADS=1' --b 'LP_NUM_THREADS=1 --size 263x263' --rounds 5
 *               --backend gl --case 'filters.closeup.*'
 *
 * Both exit 0 when nothing regressed, 1 on a regression (a status that got
 * worse, a case slower, a FLIP beyond the threshold worse), 2 on a usage
 * error or results that cannot be read (the reason names the file).
 *
 * Ownership: the tb__compare_* functions read the files they are given and
 * free all they made before returning.
 */
#ifndef TB_COMPARE_H
#define TB_COMPARE_H

#include <stdbool.h>

int tb_compare_main(int argc, char **argv);
int tb_ab_main(int argc, char **argv);

/* --- shared by reports/compare.c and reports/ab.c --- */

typedef struct tb__compare_options {
	double threshold;      /* --threshold: the least change of the median that counts (0.03) */
	double flip_threshold; /* --flip-threshold: the least change of the mean FLIP that counts (0.01) */
	double alpha;          /* the family-wise error rate of the time tests (0.05) */
	int resamples;         /* bootstrap resamples per case (2000) */
	const char *json_path, *junit_path; /* --json, --junit: NULL when not asked */
	const char *command;   /* "compare" or "ab": the prefix of messages */
	const char *base_label, *new_label; /* "BASE" and "NEW", or "A" and "B" */
	bool quiet;            /* nothing printed or written: only the exit status and the unknown count */
} tb__compare_options;

tb__compare_options tb__compare_defaults(const char *command);

/* Takes one of the options the comparison shares (--threshold,
 * --flip-threshold, --json, --junit) at argv[*i], advancing *i past its
 * value: 1 taken, 0 not one of them, 2 a usage error (said on stderr). */
int tb__compare_option(tb__compare_options *o, int argc, char **argv, int *i);

/* Compares side BASE (nbase results files, each a results.json or the
 * folder holding it: one process's run, or the rounds of `ab` pooled) with
 * side NEW: prints the table on stdout, writes --json and --junit (neither
 * when o->quiet). The exit status (0, 1, 2 as above); *unknown (when not
 * NULL) the count of cases whose time is unknown. */
int tb__compare_files(const tb__compare_options *o, char **base, int nbase, char **new_, int nnew, int *unknown);

#endif

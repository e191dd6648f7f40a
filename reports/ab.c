/* ab.c - `texbench ab`: interleaved A/B runs, so that the machine's drift
 * falls on both sides, then the comparison of `texbench compare`.
 *
 *   texbench ab [--a 'ENV=VALUE... [run options]'] [--b '...'] [--a-bin PATH] [--b-bin PATH]
 *               [--rounds N] [--max-rounds M] [--prefix 'CMD...'] [--out DIR] [--threshold 3%]
 *               [--flip-threshold 0.01] [--json F] [--junit F] [run options and CASES...]
 *
 * Each round runs `BIN run COMMON SIDE --out DIR/a/ROUND --quiet` for A
 * and the same for B, A first in odd rounds and B first in even ones (A B
 * B A A B...: a drift that is linear in time falls equally on both sides,
 * not always against the side that runs second), each in its own process (its output in
 * DIR/a/ROUND.log); COMMON is every argument ab does not take itself (the
 * cases, --backend, --time-cap...), SIDE the words of --a or --b after
 * their leading NAME=VALUE assignments, which are set in that side's
 * environment. BIN is --a-bin / --b-bin, else this texbench; --prefix
 * words come before it on both sides (e.g. 'taskset -c 1' to pin). The
 * rounds of a side are then pooled, one group per round (the bootstrap
 * resamples rounds, then samples: reports/compare.c), and compared, A as
 * the base. With --max-rounds M, while a case's time is unknown after
 * round N (unstable, timed on a busy machine in every round so far, or an
 * interval that straddles the threshold), another
 * round follows, up to M (ezbench's "more runs when unsure"). Then
 * the comparison is printed; the comparison is written to DIR/compare.json unless --json
 * names another file. Its regressions are compare's: statuses, time,
 * FLIP, and warned pixels (B's most over its rounds beyond max(10 x A's
 * most, A's + 16): tb_warned_limit), which only a status such as
 * QUALITY_WARNING that fails no run would otherwise hide. Exit status as compare's; 2 also when a round's
 * texbench refused its arguments or did not write its results, 130/143
 * when a round was interrupted.
 */
#include "compare.h"
#include "report.h"

#include "bench/run/busy.h"
#include "bench/run/harness.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

enum { MAX_ROUNDS = 100 };

/* Words of a command line: split at spaces, '...' and "..." quoting. */
typedef struct words {
	char **w;
	int count;
} words;

static void words_free(words *ws)
{
	for (int i = 0; i < ws->count; i++)
		free(ws->w[i]);
	free(ws->w);
	*ws = (words){ 0 };
}

/* False with the reason when a quote is not closed or memory runs out. */
static bool split_words(const char *s, words *out, char *err, size_t errlen)
{
	*out = (words){ 0 };
	size_t len = strlen(s);
	out->w = calloc(len / 2 + 2, sizeof *out->w); /* at most one word per two characters, plus one */
	char *buf = malloc(len + 1);
	if (!out->w || !buf) {
		free(buf);
		snprintf(err, errlen, "out of memory");
		return false;
	}
	const char *p = s;
	while (*p) {
		while (*p == ' ' || *p == '\t')
			p++;
		if (!*p)
			break;
		size_t n = 0;
		while (*p && *p != ' ' && *p != '\t') {
			if (*p == '\'' || *p == '"') {
				char q = *p++;
				while (*p && *p != q)
					buf[n++] = *p++;
				if (!*p) {
					snprintf(err, errlen, "unclosed %c in '%.200s'", q, s);
					free(buf);
					words_free(out);
					return false;
				}
				p++;
			} else {
				buf[n++] = *p++;
			}
		}
		buf[n] = 0;
		if (!(out->w[out->count++] = strdup(buf))) {
			snprintf(err, errlen, "out of memory");
			free(buf);
			words_free(out);
			return false;
		}
	}
	free(buf);
	return true;
}

/* NAME=VALUE with NAME a shell variable name. */
static bool is_assignment(const char *w)
{
	const char *eq = strchr(w, '=');
	if (!eq || eq == w || (w[0] >= '0' && w[0] <= '9'))
		return false;
	for (const char *c = w; c < eq; c++)
		if (!(*c == '_' || (*c >= 'A' && *c <= 'Z') || (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9')))
			return false;
	return true;
}

typedef struct ab_side {
	const char *label;  /* "A", "B" */
	const char *folder; /* "a", "b" */
	const char *spec;   /* --a / --b as given */
	const char *bin;    /* --a-bin / --b-bin, or this texbench */
	words words;        /* the spec split: assignments first */
	int assignments;    /* how many of words are NAME=VALUE */
	char *paths[MAX_ROUNDS];
} ab_side;

/* One round of one side: the texbench run in its own process; 0 when it
 * wrote its results (exit 0 or 1: a case that fails is a result), else the
 * exit status for ab with the reason said. */
static int run_round(ab_side *s, int round, const words *prefix, char **common, int ncommon, const char *out)
{
	char dir[1200], log[1300];
	snprintf(dir, sizeof dir, "%.1000s/%s/%d", out, s->folder, round);
	snprintf(log, sizeof log, "%.1000s/%s/%d.log", out, s->folder, round);
	if (!tb_make_dirs(dir)) {
		fprintf(stderr, "texbench ab: cannot create '%s': %s\n", dir, strerror(errno));
		return 2;
	}
	size_t len = strlen(dir) + sizeof "/results.json";
	s->paths[round - 1] = malloc(len);
	if (!s->paths[round - 1]) {
		fprintf(stderr, "texbench ab: out of memory\n");
		return 2;
	}
	snprintf(s->paths[round - 1], len, "%s/results.json", dir);
	unlink(s->paths[round - 1]); /* a previous ab's results must not stand in for this round's */
	int argc = prefix->count + 2 + ncommon + (s->words.count - s->assignments) + 3;
	char **argv = calloc((size_t)argc + 1, sizeof *argv);
	if (!argv) {
		fprintf(stderr, "texbench ab: out of memory\n");
		return 2;
	}
	int k = 0;
	for (int i = 0; i < prefix->count; i++)
		argv[k++] = prefix->w[i];
	argv[k++] = (char *)s->bin;
	argv[k++] = "run";
	for (int i = 0; i < ncommon; i++)
		argv[k++] = common[i];
	for (int i = s->assignments; i < s->words.count; i++)
		argv[k++] = s->words.w[i];
	argv[k++] = "--out";
	argv[k++] = dir;
	argv[k++] = "--quiet";
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
		if (fd >= 0) {
			dup2(fd, 1);
			dup2(fd, 2);
			close(fd);
		}
		for (int i = 0; i < s->assignments; i++) { /* the child's copy of NAME=VALUE, cut at '=' */
			char *eq = strchr(s->words.w[i], '=');
			*eq = 0;
			setenv(s->words.w[i], eq + 1, 1);
		}
		execvp(argv[0], argv);
		fprintf(stderr, "texbench ab: cannot run '%s': %s\n", argv[0], strerror(errno));
		_exit(127);
	}
	free(argv);
	int status = 0;
	if (pid < 0 || waitpid(pid, &status, 0) < 0) {
		fprintf(stderr, "texbench ab: cannot start round %d of %s: %s\n", round, s->label, strerror(errno));
		return 2;
	}
	if (WIFEXITED(status) && (WEXITSTATUS(status) == 130 || WEXITSTATUS(status) == 143)) {
		fprintf(stderr, "texbench ab: round %d of %s was interrupted (see %s)\n", round, s->label, log);
		return WEXITSTATUS(status);
	}
	bool ran = WIFEXITED(status) && WEXITSTATUS(status) <= 1 && access(s->paths[round - 1], R_OK) == 0;
	if (!ran) {
		if (WIFEXITED(status))
			fprintf(stderr, "texbench ab: round %d of %s: '%s run ...' exited with %d without results (its "
					"output is in %s)\n", round, s->label, s->bin, WEXITSTATUS(status), log);
		else
			fprintf(stderr, "texbench ab: round %d of %s: '%s run ...' was killed by signal %d (its output "
					"is in %s)\n", round, s->label, s->bin, WIFSIGNALED(status) ? WTERMSIG(status) : 0, log);
		/* the reason the run gave: its last lines */
		FILE *f = fopen(log, "r");
		char lines[3][512] = { "", "", "" }, line[512];
		int count = 0;
		while (f && fgets(line, sizeof line, f))
			if (line[0] != '\n')
				snprintf(lines[count++ % 3], sizeof lines[0], "%s", line);
		if (f)
			fclose(f);
		for (int i = count > 3 ? count - 3 : 0; i < count; i++) {
			const char *l = lines[i % 3];
			fprintf(stderr, "  %s%s", l, l[strlen(l) - 1] == '\n' ? "" : "\n");
		}
		return 2;
	}
	return 0;
}

/* Says when a round of a side timed cases on a busy machine (busy.h):
 * compare leaves such a round out of the side's pool while the side has
 * other rounds of the case. */
static void say_busy(const ab_side *s, int round)
{
	char err[600];
	cJSON *doc = tb_json_load_results(s->paths[round - 1], err, sizeof err);
	int busy = 0, timed = 0;
	double most = 0, share;
	const cJSON *c;
	cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(doc, "cases"))
	{
		timed += cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(c, "frame_ms"));
		if (tb_busy_case(c, &share)) {
			busy++;
			most = share > most ? share : most;
		}
	}
	if (busy)
		fprintf(stderr, "ab: round %d: %s timed %d of %d cases on a busy machine (others used up to %.0f%% of the "
				"cores): left out of %s's pool where its other rounds have the case\n",
			round, s->label, busy, timed, 100 * most, s->label);
	cJSON_Delete(doc);
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

static const char usage_line[] = "(usage: texbench ab [--a 'ENV=VALUE... [run options]'] [--b '...'] [--a-bin PATH] "
				 "[--b-bin PATH] [--rounds N] [--max-rounds M] [--prefix 'CMD'] [--out DIR] [--threshold 3%] "
				 "[--flip-threshold 0.01] [--json F] [--junit F] [run options] CASES...)\n"
				 "(see texbench ab --help)";

static const char see_help[] = "(see texbench ab --help)";

/* Splits a side's spec; 0 or 2 with the reason said. */
static int side_parse(ab_side *s, const char *option)
{
	char err[400];
	if (!split_words(s->spec ? s->spec : "", &s->words, err, sizeof err)) {
		fprintf(stderr, "texbench ab: %s: %s\n%s\n", option, err, see_help);
		return 2;
	}
	while (s->assignments < s->words.count && is_assignment(s->words.w[s->assignments]))
		s->assignments++;
	for (int i = s->assignments; i < s->words.count; i++)
		if (strcmp(s->words.w[i], "--out") == 0 || strcmp(s->words.w[i], "--report") == 0) {
			fprintf(stderr, "texbench ab: %s: '%s' is ab's to choose (each round goes to OUT/%s/ROUND; "
					"use --out for ab)\n%s\n", option, s->words.w[i], s->folder, see_help);
			return 2;
		} else if (is_assignment(s->words.w[i])) {
			fprintf(stderr, "texbench ab: %s: '%s' after a texbench option (expected the NAME=VALUE "
					"assignments first, then the options, as in a shell command)\n%s\n", option, s->words.w[i],
				see_help);
			return 2;
		}
	return 0;
}

int tb_ab_main(int argc, char **argv)
{
	tb__compare_options o = tb__compare_defaults("ab");
	o.base_label = "A";
	o.new_label = "B";
	static char self[4096];
	ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
	self[n > 0 ? n : 0] = 0;
	ab_side sides[2] = { { .label = "A", .folder = "a", .bin = n > 0 ? self : argv[0] },
			     { .label = "B", .folder = "b", .bin = n > 0 ? self : argv[0] } };
	const char *out = "ab", *prefix_spec = "";
	int rounds = 5, max_rounds = 0, ncommon = 0, rc = 0;
	char **common = calloc((size_t)argc + 1, sizeof *common);
	words prefix = { 0 };
	if (!common) {
		fprintf(stderr, "texbench ab: out of memory for %d arguments\n", argc);
		return 2;
	}
	for (int i = 2; i < argc && !rc; i++) {
		const char *a = argv[i];
		int taken = tb__compare_option(&o, argc, argv, &i);
		if (taken) {
			rc = taken == 2 ? 2 : 0;
			continue;
		}
		static const char *const own[] = { "--a",    "--b",	 "--a-bin",   "--b-bin",
						   "--rounds", "--out", "--prefix", "--max-rounds" };
		int which = -1;
		for (int k = 0; k < (int)(sizeof own / sizeof own[0]); k++)
			if (strcmp(a, own[k]) == 0)
				which = k;
		if (which < 0) {
			common[ncommon++] = argv[i]; /* for texbench run, both sides */
			continue;
		}
		if (i + 1 >= argc) {
			fprintf(stderr, "texbench ab: option '%s' needs a value\n%s\n", a, usage_line);
			rc = 2;
			break;
		}
		const char *v = argv[++i];
		char *end;
		switch (which) {
		case 0:
		case 1:
			sides[which].spec = v;
			break;
		case 2:
		case 3:
			sides[which - 2].bin = v;
			break;
		case 4:
		case 7: {
			errno = 0;
			long r = strtol(v, &end, 10);
			if (errno || end == v || *end || r < 1 || r > MAX_ROUNDS) {
				fprintf(stderr, "texbench ab: %s: bad value '%s' (expected an integer 1..%d)\n%s\n", a, v,
					MAX_ROUNDS, see_help);
				rc = 2;
			}
			*(which == 4 ? &rounds : &max_rounds) = (int)r;
			break;
		}
		case 5:
			out = v;
			break;
		case 6:
			prefix_spec = v;
			break;
		}
	}
	for (int k = 0; k < ncommon && !rc; k++)
		if (strcmp(common[k], "--out") == 0 || strcmp(common[k], "--report") == 0) {
			fprintf(stderr, "texbench ab: '%s' is ab's to choose (each round goes to OUT/a/N and OUT/b/N; use "
					"--out DIR for ab's OUT)\n%s\n", common[k], see_help);
			rc = 2;
		}
	char err[400];
	if (!rc && !split_words(prefix_spec, &prefix, err, sizeof err)) {
		fprintf(stderr, "texbench ab: --prefix: %s\n%s\n", err, see_help);
		rc = 2;
	}
	if (!rc)
		rc = side_parse(&sides[0], "--a");
	if (!rc)
		rc = side_parse(&sides[1], "--b");
	char json[1200];
	if (!rc && !o.json_path) {
		snprintf(json, sizeof json, "%.1000s/compare.json", out);
		o.json_path = json;
	}
	if (!rc && !tb_make_dirs(out)) {
		fprintf(stderr, "texbench ab: cannot create the output folder '%s': %s\n", out, strerror(errno));
		rc = 2;
	}
	if (!rc && strcmp(sides[0].bin, sides[1].bin) == 0 &&
	    strcmp(sides[0].spec ? sides[0].spec : "", sides[1].spec ? sides[1].spec : "") == 0)
		fprintf(stderr, "texbench ab: A and B are the same set-up: this A/A run measures the noise\n");
	if (!rc && max_rounds && max_rounds < rounds) {
		fprintf(stderr, "texbench ab: --max-rounds %d is below --rounds %d (expected M >= N: more rounds while "
				"unsure)\n%s\n", max_rounds, rounds, see_help);
		rc = 2;
	}
	if (!max_rounds)
		max_rounds = rounds;
	int done = 0;
	for (int r = 1; r <= max_rounds && !rc; r++) {
		double t[2];
		for (int k = 0; k < 2 && !rc; k++) {
			int s = r % 2 ? k : 1 - k; /* ABBA: B first in even rounds */
			double t0 = now_s();
			rc = run_round(&sides[s], r, &prefix, common, ncommon, out);
			t[s] = now_s() - t0;
		}
		if (rc)
			break;
		done = r;
		if (r <= rounds)
			fprintf(stderr, "ab: round %d/%d: A %.1f s, B %.1f s\n", r, rounds, t[0], t[1]);
		else
			fprintf(stderr, "ab: round %d (of at most %d: a time was unknown): A %.1f s, B %.1f s\n", r,
				max_rounds, t[0], t[1]);
		say_busy(&sides[0], r);
		say_busy(&sides[1], r);
		if (r >= rounds && r < max_rounds) { /* unsure: another round, else stop */
			tb__compare_options quiet = o;
			quiet.quiet = true;
			int unknown = 0;
			rc = tb__compare_files(&quiet, sides[0].paths, r, sides[1].paths, r, &unknown);
			rc = rc == 2 ? 2 : 0;
			if (!unknown)
				break;
		}
	}
	if (!rc) {
		fprintf(stdout, "texbench ab: %d rounds, A B B A... (A: %s%s%s; B: %s%s%s)\n\n", done,
			sides[0].bin, sides[0].spec ? " " : "", sides[0].spec ? sides[0].spec : "", sides[1].bin,
			sides[1].spec ? " " : "", sides[1].spec ? sides[1].spec : "");
		rc = tb__compare_files(&o, sides[0].paths, done, sides[1].paths, done, NULL);
		if (rc != 2)
			printf("comparison: %s\n", o.json_path);
	}
	for (int s = 0; s < 2; s++) {
		for (int r = 0; r < MAX_ROUNDS; r++)
			free(sides[s].paths[r]);
		words_free(&sides[s].words);
	}
	words_free(&prefix);
	free(common);
	return rc;
}

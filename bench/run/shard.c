/* shard.c - --shard K/N (expect.h): a deterministic 1/N of the case list,
 * round-robin over the sorted distinct case names, so that every case is in
 * exactly one shard whatever order the command line gave the cases in, and
 * the shards' sizes differ by one at most; the list's count and hash are
 * kept so that `texbench merge` joins only shards of one run. */
#include "bench/run/run.h"

#include <stdlib.h>
#include <string.h>

/* A positive decimal integer of at most six digits, nothing else. */
static bool parse_part(const char *s, size_t len, int *out)
{
	if (len == 0 || len > 6 || strspn(s, "0123456789") < len)
		return false;
	int v = 0;
	for (size_t i = 0; i < len; i++)
		v = v * 10 + (s[i] - '0');
	*out = v;
	return true;
}

bool tb_shard_parse(const char *text, int *index, int *count)
{
	const char *slash = strchr(text, '/');
	int k, n;
	if (!slash || !parse_part(text, (size_t)(slash - text), &k) || !parse_part(slash + 1, strlen(slash + 1), &n))
		return false;
	if (n < 1 || n > 100000 || k < 1 || k > n)
		return false;
	*index = k;
	*count = n;
	return true;
}

static int by_name(const void *a, const void *b)
{
	return strcmp((*(const tb_case *const *)a)->name, (*(const tb_case *const *)b)->name);
}

static uint64_t fnv1a(uint64_t h, const char *s)
{
	do { /* the NUL too: "ab","c" differs from "a","bc" */
		h ^= (unsigned char)*s;
		h *= 0x100000001b3u;
	} while (*s++);
	return h;
}

void tb_cases_shard(struct tb_case_list *list, tb_shard *s)
{
	int n = list->count;
	const tb_case **sorted = malloc((size_t)(n ? n : 1) * sizeof *sorted);
	bool *keep = calloc((size_t)(n ? n : 1), sizeof *keep);
	if (!sorted || !keep) { /* no memory for a list this size: run it whole rather than guess */
		fprintf(stderr, "texbench: --shard: out of memory for %d cases; running them all\n", n);
		free(sorted);
		free(keep);
		s->suite_cases = n;
		s->count = 0;
		return;
	}
	for (int i = 0; i < n; i++)
		sorted[i] = &list->items[i];
	qsort(sorted, (size_t)n, sizeof *sorted, by_name);
	uint64_t h = 0xcbf29ce484222325u;
	int rank = -1;
	for (int i = 0; i < n; i++) {
		h = fnv1a(h, sorted[i]->name);
		rank += i == 0 || strcmp(sorted[i]->name, sorted[i - 1]->name) != 0; /* a repeated case: one shard */
		keep[sorted[i] - list->items] = s->count <= 0 || rank % s->count == s->index - 1;
	}
	s->suite_cases = n;
	s->suite_hash = h;
	int kept = 0;
	for (int i = 0; i < n; i++)
		if (keep[i])
			list->items[kept++] = list->items[i];
	list->count = kept;
	free(sorted);
	free(keep);
}

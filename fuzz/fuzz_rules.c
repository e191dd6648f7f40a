/* fuzz_rules.c - expectation and flake files: tb_case_rules_parse
 * (bench/run/expect.h, a pure function over a buffer), matching, and the
 * baseline written back: the expectations that fail a run, written by
 * tb_expect_write as --write-expectations writes them, must load again
 * with the same statuses, each glob matching its case alone.
 *
 * Input: byte 0 picks the kind ('F' a flake file, anything else an
 * expectation file); the rest is the file, any bytes. Seeds: fuzz/seeds/rules/ (the forms the
 * tests use: comments, blanks, globs, reasons with commas).
 */
#include "fuzz/fuzz.h"

#include <fnmatch.h>
#include <string.h>

#include "bench/run/expect.h"
#include "bench/run/harness.h"

/* Names a rule may be matched against: real backends and case names. */
static const char *const backends[] = { "gl", "vk", "gl:compat", "gl:egl", "null" };
static const char *const cases[] = { "filters.floor.mag_linear.min_linear_mipmap_linear.wrap_repeat.pot",
				     "texenv.modulate.rgba", "selftest.pass", "cem_static.sphere.front" };

/* The failing expectations written as a baseline and read back. */
static void check_written_baseline(const tb_case_rules *r)
{
	cJSON *list = cJSON_CreateArray();
	TB__FUZZ_CHECK(list != NULL, "out of memory");
	int failing = 0;
	for (int i = 0; i < r->count; i++) {
		const tb_case_rule *e = &r->rules[i];
		if (!tb_status_fails_run(e->status) || strlen(e->glob) >= TB_CASE_NAME_LEN)
			continue;
		cJSON *c = cJSON_CreateObject();
		cJSON_AddStringToObject(c, "backend", e->backend);
		cJSON_AddStringToObject(c, "case", e->glob); /* the glob's text as a case's name */
		cJSON_AddStringToObject(c, "status", tb_status_name(e->status));
		cJSON_AddStringToObject(c, "reason", e->reason);
		cJSON_AddItemToArray(list, c);
		failing++;
	}
	char path[TB__FUZZ_PATH], err[TB_ERR_LEN];
	tb__fuzz_path(path, sizeof path, "baseline.txt");
	TB__FUZZ_CHECK(tb_expect_write(path, list, err, sizeof err), "a baseline can be written");
	tb_case_rules back;
	if (!tb_case_rules_load(path, TB_RULES_EXPECT, &back, err, sizeof err)) {
		tb__fuzz_fail(__FILE__, __LINE__, err, "a written baseline loads again");
	}
	TB__FUZZ_CHECK(back.count == failing, "one rule per failing case");
	int k = 0;
	const cJSON *c;
	cJSON_ArrayForEach(c, list)
	{
		const tb_case_rule *b = &back.rules[k++];
		const char *name = cJSON_GetObjectItemCaseSensitive(c, "case")->valuestring;
		TB__FUZZ_CHECK(strcmp(b->backend, cJSON_GetObjectItemCaseSensitive(c, "backend")->valuestring) == 0,
			       "the backend comes back");
		TB__FUZZ_CHECK(fnmatch(b->glob, name, 0) == 0, "the written glob matches its case");
		TB__FUZZ_CHECK(strcmp(tb_status_name(b->status),
				      cJSON_GetObjectItemCaseSensitive(c, "status")->valuestring) == 0,
			       "the status comes back");
	}
	tb_case_rules_free(&back);
	cJSON_Delete(list);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size < 1)
		return 0;
	tb_rules_kind kind = data[0] == 'F' ? TB_RULES_FLAKES : TB_RULES_EXPECT;
	tb_case_rules r;
	char err[TB_ERR_LEN] = "";
	if (!tb_case_rules_parse((const char *)data + 1, size - 1, "rules.txt", kind, &r, err, sizeof err)) {
		TB__FUZZ_CHECK(strncmp(err, "rules.txt:", 10) == 0, "a refused line is named FILE:LINE");
		TB__FUZZ_CHECK(r.count == 0 && r.rules == NULL, "a refused file leaves no rules");
		tb_case_rules_free(&r);
		return 0;
	}
	for (int i = 0; i < r.count; i++) {
		const tb_case_rule *e = &r.rules[i];
		TB__FUZZ_CHECK(e->backend[0] && e->glob[0] && e->line >= 1, "a rule has a backend, a glob, a line");
		TB__FUZZ_CHECK(kind == TB_RULES_EXPECT ? e->status < TB_STATUS_COUNT : e->status == TB_STATUS_COUNT,
			       "expectations have a status, flakes none");
		/* The rule's own glob read as a case name: the first rule that
		 * matches it decides, so a match is this rule or an earlier one. */
		const tb_case_rule *m = tb_case_rules_match(&r, "gl", e->glob);
		TB__FUZZ_CHECK(!m || (m >= r.rules && m < r.rules + r.count), "a match is one of the rules");
	}
	for (size_t b = 0; b < sizeof backends / sizeof backends[0]; b++)
		for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
			const tb_case_rule *m = tb_case_rules_match(&r, backends[b], cases[c]);
			TB__FUZZ_CHECK(!m || (fnmatch(m->backend, backends[b], 0) == 0 && fnmatch(m->glob, cases[c], 0) == 0),
				       "a match matches");
		}
	if (kind == TB_RULES_EXPECT)
		check_written_baseline(&r);
	tb_case_rules_free(&r);
	return 0;
}

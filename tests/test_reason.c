/* test_reason.c - a case's reason is never cut silently (bench/run/case.c,
 * tb__reason_add): what fits is kept, the rest is marked with how many
 * bytes were lost, and a crash's description (1024 bytes and more) fits
 * whole in a case's reason (TB_REASON_LEN).
 */
#include "check.h"
#include "bench/run/result.h"

#include <string.h>

int main(void)
{
	char r[64] = "";
	tb__reason_add(r, sizeof r, true, "first");
	CHECK(strcmp(r, "first") == 0, "no separator before the first part: '%s'", r);
	tb__reason_add(r, sizeof r, true, "second %d", 2);
	CHECK(strcmp(r, "first; second 2") == 0, "'; ' between parts: '%s'", r);
	tb__reason_add(r, sizeof r, false, "!");
	CHECK(strcmp(r, "first; second 2!") == 0, "no separator when not asked: '%s'", r);

	char big[200];
	memset(big, 'x', sizeof big - 1);
	big[sizeof big - 1] = 0;
	tb__reason_add(r, sizeof r, true, "%s", big);
	const char *cut = strstr(r, TB_REASON_CUT);
	CHECK(strlen(r) == sizeof r - 1 && cut && strncmp(r, "first; second 2!; xx", 20) == 0,
	      "what does not fit is cut where marked, the start kept: '%s'", r);
	/* 16 + 2 + 199 bytes wanted in 63, 42 kept before the mark's 21: 175 lost */
	CHECK(cut && strstr(cut, "175 bytes]") != NULL, "the mark says how much was cut: '%s'", r);

	char full[32];
	memset(full, 'y', sizeof full - 1);
	full[sizeof full - 1] = 0;
	tb__reason_add(full, sizeof full, true, "more");
	CHECK(strlen(full) == sizeof full - 1 && strstr(full, TB_REASON_CUT) != NULL,
	      "a full reason that gets more ends in the mark: '%s'", full);

	char crash[1100];
	memset(crash, 'c', sizeof crash - 1);
	crash[sizeof crash - 1] = 0;
	tb_case_result res = { 0 };
	tb__reason_add(res.reason, sizeof res.reason, false, "%s", crash);
	CHECK(strlen(res.reason) == sizeof crash - 1 && !strstr(res.reason, TB_REASON_CUT),
	      "a 1099-byte crash description fits whole in a case's reason (%zu of %zu)", strlen(res.reason),
	      sizeof crash - 1);
	return check_summary();
}

/* check.h - the checks the standalone C tests share: count, keep going,
 * say where and what failed, end with a summary.
 *
 *   #include "check.h"
 *   CHECK(n == 3, "level count of %dx%d: %d", w, h, n);   // false when it failed
 *   CHECK_INT("levels", 3, n);                             // expected, actual
 *   CHECK_NEAR("median", 5.0, s.median, 1e-9);             // expected, actual, tolerance
 *   check_section = "wrap";                                // optional: "[wrap]" in failures
 *   return check_summary();                                // "N checks, M failed"; exit code
 *
 * A failed check prints "FAIL file:line: message" and the test goes on.
 * Every macro is an expression that is true when the check passed, so a
 * test can skip what depends on it (if (!CHECK(...)) return;).
 * Header-only: the counters are static, one set per test program (include
 * it from one .c file).
 */
#ifndef TB_TEST_CHECK_H
#define TB_TEST_CHECK_H

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>

static int check_count, check_failures;
static const char *check_section; /* NULL or "": no section in failure messages */

static inline bool check_at(bool ok, const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

static inline bool check_at(bool ok, const char *file, int line, const char *fmt, ...)
{
	check_count++;
	if (ok)
		return true;
	check_failures++;
	va_list ap;
	va_start(ap, fmt);
	printf("FAIL %s:%d: ", file, line);
	if (check_section && check_section[0])
		printf("[%s] ", check_section);
	vprintf(fmt, ap);
	printf("\n");
	va_end(ap);
	return false;
}

/* Equal, or within tol (doubles; floats convert exactly). Infinities pass
 * when equal. */
static inline bool check_near_at(const char *file, int line, const char *what, double expected, double actual,
				 double tol)
{
	return check_at(expected == actual || fabs(expected - actual) <= tol, file, line,
			"%s: expected %.9g, got %.9g (tol %g)", what, expected, actual, tol);
}

static inline bool check_int_at(const char *file, int line, const char *what, long expected, long actual)
{
	return check_at(expected == actual, file, line, "%s: expected %ld, got %ld", what, expected, actual);
}

/* Prints "N checks, M failed"; returns the exit status (0 or 1). */
static inline int check_summary(void)
{
	printf("%d checks, %d failed\n", check_count, check_failures);
	return check_failures ? 1 : 0;
}

#define CHECK(cond, ...) check_at((cond) ? true : false, __FILE__, __LINE__, __VA_ARGS__)
#define CHECK_NEAR(what, expected, actual, tol) check_near_at(__FILE__, __LINE__, (what), (expected), (actual), (tol))
#define CHECK_INT(what, expected, actual) check_int_at(__FILE__, __LINE__, (what), (expected), (actual))

#endif

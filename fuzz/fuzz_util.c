/* fuzz_util.c - the scratch folder and small helpers of the fuzz targets
 * (fuzz/fuzz.h). */
#define _XOPEN_SOURCE 700 /* nftw */
#include "fuzz/fuzz.h"

#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char scratch[TB__FUZZ_PATH];

_Noreturn void tb__fuzz_fail(const char *file, int line, const char *cond, const char *msg)
{
	fprintf(stderr, "%s:%d: invariant broken: %s (%s)\n", file, line, msg, cond);
	abort();
}

static int remove_one(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st;
	(void)flag;
	(void)ftw;
	remove(path);
	return 0;
}

static void remove_scratch(void)
{
	if (scratch[0])
		nftw(scratch, remove_one, 16, FTW_DEPTH | FTW_PHYS);
}

const char *tb__fuzz_dir(void)
{
	if (scratch[0])
		return scratch;
	const char *tmp = getenv("TMPDIR");
	snprintf(scratch, sizeof scratch, "%s/tbfuzz.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
	if (!mkdtemp(scratch)) {
		perror("tb fuzz: mkdtemp");
		abort();
	}
	atexit(remove_scratch);
	return scratch;
}

void tb__fuzz_path(char *out, size_t outlen, const char *name)
{
	int n = snprintf(out, outlen, "%s/%s", tb__fuzz_dir(), name);
	TB__FUZZ_CHECK(n > 0 && (size_t)n < outlen, "scratch path too long");
}

void tb__fuzz_write(const char *path, const void *data, size_t size)
{
	FILE *f = fopen(path, "wb");
	TB__FUZZ_CHECK(f != NULL, "cannot create a scratch file");
	TB__FUZZ_CHECK(size == 0 || fwrite(data, 1, size, f) == size, "cannot write a scratch file");
	TB__FUZZ_CHECK(fclose(f) == 0, "cannot close a scratch file");
}

char *tb__fuzz_text(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1);
	TB__FUZZ_CHECK(s != NULL, "out of memory for the input");
	if (size)
		memcpy(s, data, size);
	s[size] = 0;
	return s;
}

void tb__fuzz_quiet_stdout(void)
{
	static bool done;
	if (!done) {
		done = true;
		fflush(stdout);
		TB__FUZZ_CHECK(freopen("/dev/null", "w", stdout) != NULL, "cannot silence stdout");
	}
}

/* replay.c - the main of a fuzz target in the normal build: runs
 * LLVMFuzzerTestOneInput on every file of the folders (and files) given,
 * folders recursively in name order, as libFuzzer would replay a corpus.
 * A crash, a sanitizer report or a broken invariant (tb__fuzz_fail aborts)
 * fails the process; so does finding no input at all, which would mean a
 * corpus went missing and the test proved nothing.
 *
 *   fuzz_replay_rules fuzz/seeds/rules fuzz/regressions/rules
 */
#define _XOPEN_SOURCE 700 /* scandir, alphasort */
#include "fuzz/fuzz.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int replay_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		fprintf(stderr, "replay: cannot read '%s'\n", path);
		exit(1);
	}
	uint8_t *data = NULL;
	size_t size = 0, cap = 0;
	for (;;) {
		if (size == cap) {
			cap = cap ? cap * 2 : 4096;
			data = realloc(data, cap);
			if (!data) {
				fprintf(stderr, "replay: out of memory for '%s'\n", path);
				exit(1);
			}
		}
		size_t n = fread(data + size, 1, cap - size, f);
		size += n;
		if (n == 0)
			break;
	}
	fclose(f);
	/* A copy of exactly its size, as libFuzzer gives it, so that a read past
	 * the end is caught under AddressSanitizer. */
	uint8_t *exact = malloc(size ? size : 1);
	if (!exact) {
		fprintf(stderr, "replay: out of memory for '%s'\n", path);
		exit(1);
	}
	if (size)
		memcpy(exact, data, size);
	free(data);
	LLVMFuzzerTestOneInput(exact, size);
	free(exact);
	return 1;
}

static int replay(const char *path)
{
	struct stat st;
	if (stat(path, &st) != 0) {
		fprintf(stderr, "replay: '%s' does not exist\n", path);
		exit(1);
	}
	if (!S_ISDIR(st.st_mode))
		return replay_file(path);
	struct dirent **names;
	int n = scandir(path, &names, NULL, alphasort);
	if (n < 0) {
		fprintf(stderr, "replay: cannot list '%s'\n", path);
		exit(1);
	}
	int count = 0;
	for (int i = 0; i < n; i++) {
		if (names[i]->d_name[0] != '.') { /* skips ., .. and hidden files such as .gitkeep */
			char child[TB__FUZZ_PATH];
			snprintf(child, sizeof child, "%s/%s", path, names[i]->d_name);
			count += replay(child);
		}
		free(names[i]);
	}
	free(names);
	return count;
}

int main(int argc, char **argv)
{
	if (argc < 2) {
		fprintf(stderr, "usage: %s CORPUS-FOLDER-OR-FILE...\n", argv[0]);
		return 2;
	}
	int count = 0;
	for (int i = 1; i < argc; i++)
		count += replay(argv[i]);
	fprintf(stderr, "%s: replayed %d inputs\n", argv[0], count);
	return count > 0 ? 0 : 1;
}

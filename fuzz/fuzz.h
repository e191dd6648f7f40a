/* fuzz.h - what the fuzz targets in fuzz/ share.
 *
 * Each target (fuzz/fuzz_<name>.c) defines LLVMFuzzerTestOneInput: built
 * with clang -fsanitize=fuzzer,address,undefined it is a libFuzzer binary
 * (`make fuzz`); built by the normal build with fuzz/replay.c it replays
 * the seed corpus and fuzz/regressions/ as a ctest test.
 *
 *   const char *dir = tb__fuzz_dir();            // this process's scratch folder
 *   char path[TB__FUZZ_PATH];
 *   tb__fuzz_path(path, sizeof path, "in.png");  // dir/in.png
 *   tb__fuzz_write(path, data, size);
 *   TB__FUZZ_CHECK(ok || err[0], "a failure must say why");
 *
 * Ownership: tb__fuzz_text returns a malloc'd copy the caller frees; the
 * scratch folder is removed when the process exits normally.
 */
#ifndef TB_FUZZ_H
#define TB_FUZZ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TB__FUZZ_PATH 1024

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A private folder under $TMPDIR (or /tmp), made on first use and removed
 * with its contents at exit; aborts when it cannot be made (the target
 * cannot run at all). */
const char *tb__fuzz_dir(void);
/* dir/name into out; aborts when it does not fit (a programming error). */
void tb__fuzz_path(char *out, size_t outlen, const char *name);
/* Writes size bytes to path (replacing it); aborts on failure. */
void tb__fuzz_write(const char *path, const void *data, size_t size);
/* The input as a NUL-terminated string (any NUL inside ends it early, as it
 * would for a C string from a file or the command line). */
char *tb__fuzz_text(const uint8_t *data, size_t size);
/* Sends the library's stdout to /dev/null, once: the report and compare
 * tables would otherwise flood the replay tests' output (fuzz/run.sh's
 * -close_fd_mask=3 drops texbench's stdout and stderr in the fuzzer, and
 * with them a broken invariant's message: run the target on the crash
 * input alone to read it; sanitizer reports still come through). */
void tb__fuzz_quiet_stdout(void);

/* An invariant of the code under test: a broken one aborts with the
 * message, which libFuzzer and the replay test count as a crash. */
#define TB__FUZZ_CHECK(cond, msg) ((cond) ? (void)0 : tb__fuzz_fail(__FILE__, __LINE__, #cond, msg))
_Noreturn void tb__fuzz_fail(const char *file, int line, const char *cond, const char *msg);

#endif

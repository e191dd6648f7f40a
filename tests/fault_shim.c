/* fault_shim.c - an LD_PRELOAD library that plants failures of the C
 * library in one function of texbench's runner (tests/runner_faults.sh),
 * found by name from the call's return address (dladdr: texbench exports
 * its functions), in the process that loaded it only (not its children):
 *   TB_FAULT_FORK_IN=FUNCTION     the first fork() FUNCTION calls fails with
 *                                 EAGAIN (as at the process limit)
 *   TB_FAULT_REALLOC_IN=FUNCTION  every realloc() FUNCTION calls fails with
 *                                 ENOMEM (a child's line that does not fit)
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

static pid_t loaded_in;

__attribute__((constructor)) static void loaded(void)
{
	loaded_in = getpid();
}

/* Whether the call returning to `at` comes from the function the variable names. */
static bool called_from(const char *var, void *at)
{
	const char *want = getenv(var);
	Dl_info info;
	return want && want[0] && getpid() == loaded_in && dladdr(at, &info) && info.dli_sname &&
	       strcmp(info.dli_sname, want) == 0;
}

pid_t fork(void)
{
	static pid_t (*real)(void);
	static bool failed;
	if (!real)
		real = (pid_t(*)(void))dlsym(RTLD_NEXT, "fork");
	if (!failed && called_from("TB_FAULT_FORK_IN", __builtin_return_address(0))) {
		failed = true;
		errno = EAGAIN;
		return -1;
	}
	return real();
}

void *realloc(void *p, size_t size)
{
	static void *(*real)(void *, size_t);
	if (!real)
		real = (void *(*)(void *, size_t))dlsym(RTLD_NEXT, "realloc");
	if (called_from("TB_FAULT_REALLOC_IN", __builtin_return_address(0))) {
		errno = ENOMEM;
		return NULL;
	}
	return real(p, size);
}

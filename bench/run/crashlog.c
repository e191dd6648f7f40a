/* crashlog.c - where a case's child died: a handler for the signals that
 * kill it (SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT) writes the signal and
 * a backtrace to a pipe the parent reads after the child is gone, then lets
 * the signal kill the process as before (its wait status is unchanged).
 * SIGQUIT, which the parent sends a child that timed out, does the same:
 * the backtrace says where the case hung.
 * deqp-runner and piglit keep a crashed test's output for the same reason:
 * "CRASH" alone does not say whether texbench, the driver or a layer died.
 *
 * The handler runs on its own stack in the main thread (a stack overflow
 * there still reports; other threads' crashes use their own stacks) and
 * calls only write(), backtrace() and backtrace_symbols_fd(), which do not
 * allocate once backtrace()'s first call (which may load libgcc) is made,
 * at installation. Frames are "module(function+off)"
 * as backtrace_symbols_fd() gives them; the parent names texbench's own
 * unexported functions with addr2line (binutils) where it is installed,
 * and elsewhere they stay "texbench(+OFFSET)", for `addr2line -f -e`. */
#define _DEFAULT_SOURCE /* sigaltstack, SA_ONSTACK: beyond the POSIX level the build sets */
#include "crashlog.h"

#include <errno.h>
#include <execinfo.h>
#include <fcntl.h>
#include <poll.h>
#include <stdbool.h>
#include <stdio.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

enum { MAX_FRAMES = 48 };

static const int fatal_signals[] = { SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGQUIT };
static int crash_fd = -1;

static void put(const char *s)
{
	size_t n = strlen(s);
	while (n) {
		ssize_t k = write(crash_fd, s, n);
		if (k <= 0)
			return;
		s += k;
		n -= (size_t)k;
	}
}

static void on_fatal(int sig)
{
	char num[16];
	int i = (int)sizeof num - 1;
	num[i] = '\0';
	int v = sig;
	do
		num[--i] = (char)('0' + v % 10);
	while ((v /= 10) && i > 0);
	put("signal ");
	put(num + i);
	put("\n");
	void *frames[MAX_FRAMES];
	int n = backtrace(frames, MAX_FRAMES);
	/* frames[0] is this handler, frames[1] libc's signal trampoline */
	if (n > 2)
		backtrace_symbols_fd(frames + 2, n - 2, crash_fd);
	if (sig == SIGQUIT) /* the parent's question (a timeout): answered, gone, no core file */
		_exit(128 + SIGQUIT);
	/* SA_RESETHAND made the disposition SIG_DFL: re-raised, the signal kills
	 * the process once this handler returns (a faulting instruction faults
	 * again; abort() raises again) */
	raise(sig);
}

void tb__crashlog_install(int fd)
{
	static char alt_stack[64 * 1024];
	void *warm[2];
	backtrace(warm, 2); /* loads what backtrace() needs, outside a handler */
	crash_fd = fd;
	stack_t ss = { .ss_sp = alt_stack, .ss_size = sizeof alt_stack };
	sigaltstack(&ss, NULL);
	struct sigaction sa = { .sa_handler = on_fatal, .sa_flags = SA_RESETHAND | SA_ONSTACK };
	sigemptyset(&sa.sa_mask);
	for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
		sigaction(fatal_signals[i], &sa, NULL);
}

void tb__crashlog_ask(pid_t pid, int fd, double seconds)
{
	/* the main thread, where the case runs (a process-directed signal may
	 * go to any of the driver's threads) */
	if (fd < 0 || syscall(SYS_tgkill, pid, pid, SIGQUIT) != 0)
		return;
	struct timespec t0, t;
	clock_gettime(CLOCK_MONOTONIC, &t0);
	for (;;) {
		clock_gettime(CLOCK_MONOTONIC, &t);
		double left = seconds - (double)(t.tv_sec - t0.tv_sec) - (double)(t.tv_nsec - t0.tv_nsec) * 1e-9;
		struct pollfd p = { .fd = fd, .events = POLLIN };
		if (left <= 0 || poll(&p, 1, (int)(left * 1000) + 1) < 0 || (p.revents & (POLLHUP | POLLERR)))
			return; /* the child is gone (the pipe's end), or out of time */
		if (p.revents & POLLIN) { /* the first bytes: wait for the end, not read them */
			struct timespec ms = { 0, 10 * 1000000L };
			nanosleep(&ms, NULL);
		}
	}
}

/* A frame as the reason shows it: the function when named, else the
 * module's file name and offset ("libvulkan_lvp.so(+0x1234)"). */
static void short_frame(const char *line, char *out, size_t len)
{
	const char *open = strchr(line, '('), *plus = open ? strchr(open, '+') : NULL;
	if (open && plus && plus > open + 1) {
		snprintf(out, len, "%.*s", (int)(plus - open - 1), open + 1);
		return;
	}
	const char *end = open ? open : line + strlen(line);
	const char *base = line;
	for (const char *p = line; p < end; p++)
		if (*p == '/')
			base = p + 1;
	const char *close = plus ? strchr(plus, ')') : NULL;
	if (plus && close)
		snprintf(out, len, "%.*s(%.*s)", (int)(end - base), base, (int)(close - plus), plus);
	else
		snprintf(out, len, "%.*s", (int)(end - base), base);
}

/* A frame of the way raise() and abort() come to kill: the signal's own
 * functions, glibc's fatal-message path and its unexported internals. */
static bool abort_path(const char *brief)
{
	static const char *const names[] = { "raise", "abort", "gsignal", "__libc_message", "malloc_printerr",
					     "__libc_fatal", "__fortify_fail", "__chk_fail" };
	for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
		if (strcmp(brief, names[i]) == 0)
			return true;
	return strstr(brief, "pthread_kill") != NULL || strncmp(brief, "libc.so", 7) == 0;
}

/* The frames of this executable ("EXE(+0xOFF)[0x...]", its unexported
 * functions) named by addr2line when it is installed: func[i] and where[i]
 * filled ("draw", "selftest.c:130"), others left empty. Each return
 * address less one is looked up: the call, not what follows it (a call to
 * abort() can be a function's last instruction). */
static void symbolize(char frames[][512], int n, char func[][128], char where[][128])
{
	char exe[1024];
	ssize_t el = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (el <= 0)
		return;
	exe[el] = '\0';
	size_t exe_len = (size_t)el;
	char offs[MAX_FRAMES + 8][24];
	int which[MAX_FRAMES + 8], m = 0;
	for (int i = 0; i < n && m < MAX_FRAMES + 8; i++) {
		unsigned long long off;
		if (strncmp(frames[i], exe, exe_len) == 0 && sscanf(frames[i] + exe_len, "(+%llx)", &off) == 1 && off > 0) {
			snprintf(offs[m], sizeof offs[m], "0x%llx", off - 1);
			which[m++] = i;
		}
	}
	if (!m)
		return;
	int out[2];
	if (pipe(out) != 0)
		return;
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		char *argv[MAX_FRAMES + 16];
		int a = 0;
		argv[a++] = "addr2line";
		argv[a++] = "-f";
		argv[a++] = "-s";
		argv[a++] = "-C";
		argv[a++] = "-e";
		argv[a++] = exe;
		for (int k = 0; k < m; k++)
			argv[a++] = offs[k];
		argv[a] = NULL;
		dup2(out[1], 1);
		int null = open("/dev/null", O_WRONLY);
		if (null >= 0)
			dup2(null, 2);
		close(out[0]);
		execvp("addr2line", argv);
		_exit(127);
	}
	close(out[1]);
	FILE *f = pid > 0 ? fdopen(out[0], "r") : NULL;
	if (!f)
		close(out[0]);
	char a[256], b[256];
	for (int k = 0; f && k < m && fgets(a, sizeof a, f) && fgets(b, sizeof b, f); k++) {
		a[strcspn(a, "\n")] = b[strcspn(b, "\n")] = '\0';
		if (strcmp(a, "??") != 0)
			snprintf(func[which[k]], 128, "%.127s", a);
		if (strncmp(b, "??", 2) != 0)
			snprintf(where[which[k]], 128, "%.127s", b);
	}
	if (f)
		fclose(f);
	if (pid > 0)
		while (waitpid(pid, NULL, 0) < 0 && errno == EINTR)
			;
}

cJSON *tb__crashlog_parse(const char *text, char *summary, size_t summary_len)
{
	if (summary_len)
		summary[0] = '\0';
	if (!text || strncmp(text, "signal ", 7) != 0)
		return NULL;
	static char frames[MAX_FRAMES + 8][512];
	static char func[MAX_FRAMES + 8][128], where[MAX_FRAMES + 8][128];
	int n = 0;
	for (const char *line = strchr(text, '\n'); line && line[1] && n < MAX_FRAMES + 8; n++) {
		line++;
		const char *end = strchr(line, '\n');
		size_t len = end ? (size_t)(end - line) : strlen(line);
		snprintf(frames[n], sizeof frames[n], "%.*s", (int)(len < sizeof frames[n] ? len : sizeof frames[n] - 1),
			 line);
		func[n][0] = where[n][0] = '\0';
		line = end;
	}
	symbolize(frames, n, func, where);
	cJSON *crash = cJSON_CreateObject();
	cJSON_AddNumberToObject(crash, "signal", atoi(text + 7));
	cJSON *list = cJSON_AddArrayToObject(crash, "backtrace");
	bool skipping = true;
	size_t at = 0;
	int shown = 0;
	for (int i = 0; i < n; i++) {
		char full[800], brief[160];
		snprintf(full, sizeof full, "%.511s%s%.127s%s%.127s", frames[i], func[i][0] ? " " : "", func[i],
			 where[i][0] ? " at " : "", where[i]);
		cJSON_AddItemToArray(list, cJSON_CreateString(full));
		if (func[i][0])
			snprintf(brief, sizeof brief, "%.127s", func[i]);
		else
			short_frame(frames[i], brief, sizeof brief);
		/* the reason names the innermost frames outside libc's signal and
		 * abort path (raise, abort, malloc's checks: the caller is the news) */
		skipping = skipping && abort_path(brief);
		if (shown < 4 && !skipping && at + 1 < summary_len) {
			int k = snprintf(summary + at, summary_len - at, "%s%s", shown ? " < " : "", brief);
			at += k > 0 ? (size_t)k : 0;
			at = at < summary_len ? at : summary_len - 1;
			shown++;
		}
	}
	return crash;
}

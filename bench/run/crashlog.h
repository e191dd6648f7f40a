/* crashlog.h - a crashed case's signal and backtrace, from the child that
 * died to its results (bench/run/runner.c).
 *
 *   child:  tb__crashlog_install(pipe_write_end);      // before the cases
 *   parent: on a timeout, tb__crashlog_ask(pid, pipe_read_end, 2.0), kill;
 *           after waitpid, read the pipe to its end, then
 *           cJSON *crash = tb__crashlog_parse(text, brief, sizeof brief);
 *           // {"signal": 11, "backtrace": ["module(func+0x1f) [0x...]", ...]},
 *           // brief: "func < caller < ..." (the innermost frames), or NULL
 *           // when the child wrote nothing (it exited, or was killed)
 */
#ifndef TB_CRASHLOG_H
#define TB_CRASHLOG_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include <sys/types.h>

void tb__crashlog_install(int fd);
/* A child that timed out asked where it is: SIGQUIT to its main thread,
 * whose handler writes the backtrace to the pipe (read end fd) and ends
 * the process; returns when the pipe closes or after `seconds`. The caller
 * kills the child whatever happened, then reads the pipe as for a crash. */
void tb__crashlog_ask(pid_t pid, int fd, double seconds);
cJSON *tb__crashlog_parse(const char *text, char *summary, size_t summary_len);

#endif

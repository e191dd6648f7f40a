/* crashlog.h - a crashed case's signal and backtrace, from the child that
 * died to its results (bench/run/harness.c).
 *
 *   child:  tb__crashlog_install(pipe_write_end);      // before the cases
 *   parent: after waitpid, read the pipe to its end, then
 *           cJSON *crash = tb__crashlog_parse(text, brief, sizeof brief);
 *           // {"signal": 11, "backtrace": ["module(func+0x1f) [0x...]", ...]},
 *           // brief: "func < caller < ..." (the innermost frames), or NULL
 *           // when the child wrote nothing (it exited, or was killed)
 */
#ifndef TB_CRASHLOG_H
#define TB_CRASHLOG_H

#include <cjson/cJSON.h>
#include <stddef.h>

void tb__crashlog_install(int fd);
cJSON *tb__crashlog_parse(const char *text, char *summary, size_t summary_len);

#endif

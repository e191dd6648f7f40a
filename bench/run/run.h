/* run.h - the one header of bench/run/ that other rooms include:
 * the run: the technique interface, case results, statistics and the harness. */
#ifndef TB_RUN_ROOM_H
#define TB_RUN_ROOM_H

#include "bench/run/stats.h"
#include "bench/run/technique.h"
#include "bench/run/result.h"
#include "bench/run/harness.h"

#endif

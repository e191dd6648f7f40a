/* judge.h - the one header of bench/judge/ that other rooms include:
 * the judges: the lookup verifier and the judgment of generated mip chains. */
#ifndef TB_JUDGE_ROOM_H
#define TB_JUDGE_ROOM_H

#include "bench/judge/verify.h"
#include "bench/judge/mipcheck.h"

#endif

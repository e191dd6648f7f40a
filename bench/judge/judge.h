/* judge.h - the one header of bench/judge/ that other rooms include:
 * the judges: the lookup verifier and the lookup ranges it accepts, the
 * judgment of generated mip chains and the image quality metrics (PSNR,
 * SSIM, FLIP). */
#ifndef TB_JUDGE_ROOM_H
#define TB_JUDGE_ROOM_H

#include "bench/judge/verify.h"
#include "bench/judge/lookup_range.h"
#include "bench/judge/mipcheck.h"
#include "bench/judge/quality.h"

#endif

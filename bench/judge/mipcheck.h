/* mipcheck.h - the verdict on a mip chain the device generated, shared by
 * mipmap_auto and mipmap_manual's fallback to automatic mipmaps.
 *
 *   tb_status st = tb_mip_check_generated(read, level0, box, w, h, levels, env->metrics,
 *                                         env->reason, sizeof env->reason);
 *
 * Level 0 must be unchanged (exact); each further level is judged against
 * the one above (bench/ref/mipgen.h: box or bilinear PASS, within bounds
 * QUALITY_WARNING, else FAIL) and compared, as PSNR, with an OpenImageIO
 * lanczos3 downsample of level 0. Per-level results go into metrics as
 * "levels" and "level0_unchanged"; a status other than PASS comes with its
 * reason. Nothing is kept: the caller owns every array.
 */
#ifndef TB_MIPCHECK_H
#define TB_MIPCHECK_H

#include <cjson/cJSON.h>

#include "bench/judge/verify.h"

/* read: the levels read back from the device; level0: what was uploaded;
 * box: a CPU box chain of level0 for comparison ("psnr_box_vs_lanczos3"),
 * or NULL. */
tb_status tb_mip_check_generated(uint8_t *const read[TB_MAX_LEVELS], const uint8_t *level0,
				 uint8_t *const box[TB_MAX_LEVELS], int w, int h, int levels, cJSON *metrics,
				 char *reason, size_t reasonlen);

#endif

/* mipgen.h - mip chains on the CPU and the judgment of generated levels
 * (../shared/SPEC.md, "Automatic mipmaps").
 *
 *   uint8_t *levels[TB_MAX_LEVELS];
 *   int n = tb_mip_box_chain(rgba, w, h, 0, levels);      // level 0 copied, 1..n-1 box filtered
 *   tb_mip_judgment j;
 *   tb_mip_judge_level(&(tb_ref_image){w, h, levels[0]}, &(tb_ref_image){w/2, h/2, levels[1]}, &j);
 *   tb_mip_free_chain(levels, n);
 *
 * Ownership: tb_mip_box_chain allocates every level (level 0 a copy);
 * tb_mip_free_chain frees them. Nothing else allocates.
 */
#ifndef TB_REF_MIPGEN_H
#define TB_REF_MIPGEN_H

#include "sample.h"

/* One level from the one above (max(1, w/2) x max(1, h/2)) with a box
 * filter; odd sizes take the 2x2 (or 2x1 / 1x2, or 3-wide at an odd edge)
 * footprint of each destination texel as GL implementations recommend. */
void tb_mip_box_level(const tb_ref_image *src, uint8_t *dst);

/* Full chain (levels == 0) or `levels` levels from RGBA8 level 0.
 * Returns the number of levels, 0 when out of memory. */
int tb_mip_box_chain(const uint8_t *rgba, int w, int h, int levels, uint8_t *out[TB_MAX_LEVELS]);
void tb_mip_free_chain(uint8_t *levels[TB_MAX_LEVELS], int n);

typedef enum {
	TB_MIP_BOX = 0,        /* matches a box filter of the level above (PASS) */
	TB_MIP_BILINEAR,       /* matches a bilinear downsample (PASS) */
	TB_MIP_WITHIN_BOUNDS,  /* inside the min/max of each source neighbourhood (QUALITY_WARNING) */
	TB_MIP_OUT_OF_BOUNDS,  /* some texel outside its neighbourhood's min/max (FAIL) */
} tb_mip_verdict;

typedef struct tb_mip_judgment {
	tb_mip_verdict verdict;
	int texels;            /* in the judged level */
	int off_box;           /* texels farther than the threshold from the box result */
	int off_bilinear;      /* ... from the bilinear result */
	int out_of_bounds;     /* texels outside their neighbourhood's min/max */
	int max_error;         /* largest channel difference from the better of box / bilinear, 0..255 */
	int first_bad_x, first_bad_y; /* first out-of-bounds texel, -1 when none */
} tb_mip_judgment;

/* Judges level n (dst) against level n-1 (src): box or bilinear within a
 * threshold of 2/255 per channel is PASS, else within the min/max of the
 * source neighbourhood (the footprint, widened by one texel) is a quality
 * warning, else a failure. */
void tb_mip_judge_level(const tb_ref_image *src, const tb_ref_image *dst, tb_mip_judgment *out);
const char *tb_mip_verdict_name(tb_mip_verdict v);

#endif

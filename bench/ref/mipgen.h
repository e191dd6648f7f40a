/* mipgen.h - mip chains on the CPU and the judgment of generated levels
 * (../shared/SPEC.md, "Automatic mipmaps").
 *
 *   uint8_t *levels[TB_MAX_LEVELS];
 *   int n = tb_mip_box_chain(rgba, w, h, 0, levels);      // level 0 copied, 1..n-1 box filtered
 *   tb_mip_judgment j[TB_MAX_LEVELS];
 *   tb_ref_image read[TB_MAX_LEVELS] = { ... the levels read back ... };
 *   tb_mip_judge_chain(read, n, j);                       // j[k]: level k against level k-1
 *   tb_mip_free_chain(levels, n);
 *
 * The judge, level n (dst) against level n-1 (src), per channel, with a
 * threshold of 2/255 (TB_MIP_THRESHOLD):
 *   1. every texel within the threshold of a box filter of src (either box:
 *      the 3-wide last footprint at an odd edge, or the plain 2x2 that drops
 *      the odd column/row), or every texel within it of a bilinear
 *      downsample of src (texel centres mapped, (x + 1/2) * sw / dw):
 *      TB_MIP_BOX / TB_MIP_BILINEAR, PASS;
 *   2. else every texel inside [min - t, max + t] of its source
 *      neighbourhood (its footprint in src widened by one texel), AND, when
 *      a box chain of level 0 is given (tb_mip_judge_level_chain,
 *      tb_mip_judge_chain), inside [min - t', max + t'] of the box chain's
 *      level n over the 3x3 texels around it, t' = t + 1/4 of the source
 *      neighbourhood's range + the largest difference between src and the
 *      box chain's level n-1 over that neighbourhood (the drift the levels
 *      above already had is allowed, each level may add only its own):
 *      TB_MIP_WITHIN_BOUNDS, QUALITY_WARNING;
 *   3. else TB_MIP_OUT_OF_BOUNDS, FAIL.
 * Why the chain bound: a generator that picks one texel of each footprint
 * instead of filtering stays inside every footprint's min/max, so a local
 * test alone can only warn. Whole-chain, picking shows: on stripes of
 * period 8, level 3 of a box chain is flat (each texel averages one whole
 * period) while picking keeps a full-contrast stripe colour there, outside
 * the box chain's bounds by half the contrast. A smoother legal filter
 * (a 4x4 tent, a wider kernel) moves texels toward their wider
 * neighbourhood's mean, which the box chain's 3x3 neighbourhood plus a
 * quarter of the local contrast covers, and its drift from the box chain
 * carries down the levels, which the inherited deviation covers; so it
 * warns and does not fail. Picking at level 3 of the stripes inherits no
 * drift (levels 1 and 2 of picked stripes equal the box's) and is off by
 * half the contrast, twice the slack.
 * The bound applies only to levels that are not box or bilinear of their
 * own level above: a level that filters its source correctly passes even
 * when an earlier level went wrong (that level already failed).
 *
 * Ownership: tb_mip_box_chain allocates every level (level 0 a copy);
 * tb_mip_free_chain frees them. tb_mip_judge_chain allocates a box chain
 * for its own use and frees it. Nothing else allocates.
 */
#ifndef TB_REF_MIPGEN_H
#define TB_REF_MIPGEN_H

#include "bench/ref/sample.h"

#define TB_MIP_THRESHOLD 2 /* per channel, in 1/255 */

/* Levels of a full chain: floor(log2(max(w, h))) + 1. */
int tb_mip_level_count(int w, int h);

/* One level from the one above (max(1, w/2) x max(1, h/2)) with a box
 * filter: the 2x2 footprint of each destination texel (2x1 / 1x2 when the
 * source is one texel wide or high), 3 wide (or high) for the last texel
 * at an odd edge so that no source texel is dropped, equal weights, the
 * mean rounded to nearest. */
void tb_mip_box_level(const tb_ref_image *src, uint8_t *dst);

/* The same size by bilinear sampling: destination texel centre x + 1/2
 * maps to source coordinate (x + 1/2) * sw / dw, filtered as LINEAR with
 * clamp to edge (what a linear blit does; identical to the box at even
 * sizes). */
void tb_mip_bilinear_level(const tb_ref_image *src, uint8_t *dst);

/* Test-only defect: each destination texel takes the top-left (first)
 * texel of its footprint, a generator that picks instead of filtering. */
void tb_mip_pick_level(const tb_ref_image *src, uint8_t *dst);

/* Full chain (levels == 0) or `levels` levels from RGBA8 level 0.
 * Returns the number of levels, 0 when out of memory. */
int tb_mip_box_chain(const uint8_t *rgba, int w, int h, int levels, uint8_t *out[TB_MAX_LEVELS]);
void tb_mip_free_chain(uint8_t *levels[TB_MAX_LEVELS], int n);
/* A 2D reference texture over the first `levels` levels of a chain whose
 * level 0 is w x h, for sampling it (tb_ref_draw). It points at the chain,
 * which must outlive it. */
tb_ref_texture tb_mip_ref_texture(int w, int h, int levels, uint8_t *const *chain);

typedef enum {
	TB_MIP_BOX = 0,        /* matches a box filter of the level above (PASS) */
	TB_MIP_BILINEAR,       /* matches a bilinear downsample (PASS) */
	TB_MIP_WITHIN_BOUNDS,  /* inside the bounds of rule 2 above (QUALITY_WARNING) */
	TB_MIP_OUT_OF_BOUNDS,  /* some texel outside them (FAIL) */
} tb_mip_verdict;

/* The counts are made on every level; out_of_bounds and off_chain decide
 * only between rules 2 and 3 (a box or bilinear level passes whatever they
 * say, e.g. a correct box of a level above that already failed). */
typedef struct tb_mip_judgment {
	tb_mip_verdict verdict;
	int texels;            /* in the judged level */
	int off_box;           /* texels farther than the threshold from the (better) box result */
	int off_bilinear;      /* ... from the bilinear result */
	int out_of_bounds;     /* texels outside their source neighbourhood's min/max */
	int off_chain;         /* texels outside the box chain's bounds (0 without a chain) */
	int max_error;         /* largest channel difference from the better of box / bilinear, 0..255 */
	int first_bad_x, first_bad_y; /* first texel outside either bound, -1 when none */
} tb_mip_judgment;

/* Judges level n (dst) against level n-1 (src) with rules 1 to 3, without
 * the chain bound. */
void tb_mip_judge_level(const tb_ref_image *src, const tb_ref_image *dst, tb_mip_judgment *out);
/* The same with the chain bound: box_src and box_dst are levels n-1 and n
 * of a box chain made from level 0 (the sizes of src and dst); NULL (or a
 * size mismatch) gives tb_mip_judge_level. */
void tb_mip_judge_level_chain(const tb_ref_image *src, const tb_ref_image *dst, const tb_ref_image *box_src,
			      const tb_ref_image *box_dst, tb_mip_judgment *out);
/* Judges a whole chain of n levels (e.g. read back from a device): out[k]
 * is level k against level k-1 with the chain bound from a box chain of
 * levels[0]; out[0] is not a judgment (verdict BOX, counts 0, its texels).
 * False when out of memory (out untouched). */
bool tb_mip_judge_chain(const tb_ref_image *levels, int n, tb_mip_judgment *out);
const char *tb_mip_verdict_name(tb_mip_verdict v);

/* --- dynamic cube maps ------------------------------------------------------ */

/* The cameras that render a dynamic cube map's faces (SPEC.md, "Cube
 * maps"): face f = +X, -X, +Y, -Y, +Z, -Z looks along look[f] with up
 * up[f], 90 degree field of view, aspect 1. A face rendered so reads back
 * (row 0 = NDC y = -1) with its texel rows in t order, columns in s. */
extern const float tb_cube_face_look[6][3], tb_cube_face_up[6][3];

/* A cube texture built from six rendered faces, owning its texels. */
typedef struct tb_mip_cube {
	tb_ref_texture tex;
	int levels;
	uint8_t *data[6][TB_MAX_LEVELS];
} tb_mip_cube;

/* faces[f]: n x n RGBA8 as read back from face f's target. Level 0 is a
 * copy; levels 1 .. levels-1 (0: the full chain) are the device's own
 * read-back chain when chain is given (chain[f][k], judge it first with
 * tb_mip_judge_chain as mipmap_auto does), else the box chain of each
 * face. Returns false when out of memory (nothing kept). */
bool tb_mip_cube_from_faces(const uint8_t *const faces[6], int n, int levels,
			    const uint8_t *const (*chain)[TB_MAX_LEVELS], tb_mip_cube *out);
void tb_mip_free_cube(tb_mip_cube *c);

#endif

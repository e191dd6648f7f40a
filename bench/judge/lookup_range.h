/* lookup_range.h - what the lookup verifier may accept from one lookup
 * (../shared/SPEC.md, "How a result is judged"): colour ranges over
 * footprints, weight-consistent membership, min/max pyramids, rho bounds.
 *
 * The reference (bench/ref/sample.h) computes the one exact answer; the
 * judge decides which others the rules allow, from the same rules (wrap,
 * texel, seamless edge texel, level selection, cube face). The functions
 * keep the tb_ref_ names they had in bench/ref/sample.h.
 *
 *   float lo[4], hi[4];
 *   tb_ref_lookup_range(&tex, &s, s0, s1, t0, t1, lambda0, lambda1, lo, hi);
 *
 * Nothing here allocates but tb_ref_minmax_build; textures are borrowed.
 */
#ifndef TB_JUDGE_LOOKUP_RANGE_H
#define TB_JUDGE_LOOKUP_RANGE_H

#include "bench/ref/ref.h"

/* --- rho ------------------------------------------------------------------ */

/* The bounds an implementation may use instead of the exact rho
 * (tb_ref_rho; SPEC.md, 8.14.1). vulkan_upper: allow sqrt(2) times the sum. */
void tb_ref_rho_bounds(float dudx, float dvdx, float dudy, float dvdy, bool vulkan_upper, float *lo, float *hi);

/* --- ranges for the verifier --------------------------------------------- */

/* Per-channel [lo, hi] of every result a level's filter can give for
 * texel-space coordinates u in [u0,u1], v in [v0,v1]. NEAREST: the texels
 * the interval touches; LINEAR: the bilinear results over the 2x2 quads and
 * weights the interval allows (extremes lie at the weight corners). */
void tb_ref_level_range(const tb_ref_image *img, const tb_sampler_desc *s, tb_filter filter, float u0, float u1,
			float v0, float v1, float lo[4], float hi[4]);

/* Per-channel [lo, hi] over all results allowed for a lookup at normalised
 * coordinates [s0,s1] x [t0,t1] and lambda in [lambda0, lambda1]: magnifying
 * and minifying branches, every candidate level and both legal
 * NEAREST_MIPMAP roundings, LINEAR_MIPMAP blends over the allowed fractions. */
void tb_ref_lookup_range(const tb_ref_texture *tex, const tb_sampler_desc *s, float s0, float s1, float t0,
			 float t1, float lambda0, float lambda1, float lo[4], float hi[4]);

/* The same for a cube lookup in direction r, allowing every direction of the
 * box r +- dir_tol (per axis): every face the box reaches, each over a
 * superset of the (s,t) it reaches there; seamless when s->seamless_cube. */
void tb_ref_lookup_range_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float dir_tol,
			      float lambda0, float lambda1, float lo[4], float hi[4]);

/* Builds the pyramid of an image (NULL when out of memory or empty). */
tb_ref_minmax *tb_ref_minmax_build(const tb_ref_image *img);
void tb_ref_minmax_free(tb_ref_minmax *m);

/* --- weight-consistent membership ------------------------------------------ */

/* What a lookup's result c must satisfy: its image out = a + m c under the
 * (affine) rest of the fragment shader lies in [lo, hi] on every output
 * channel (bounds may be infinite). One filter result is one set of weights
 * for all four channels, as VK-GL-CTS's lookup verifier holds it
 * (isLinearRangeValid, tcuTexLookupVerifier.cpp): unions of per-channel
 * ranges would accept colours no single set of weights produces. */
typedef struct tb_ref_accept {
	float a[4];
	float m[4][4];    /* out_i = a_i + sum_j m[i][j] c_j */
	float lo[4], hi[4];
	float tol;        /* search slack in texture colour units (> 0): the weights
			   * are searched on a grid fine enough that a legal result
			   * is within tol of a grid point in every channel */
	bool boxes;       /* each level's result anywhere in its footprint's
			   * per-channel range, one mip blend weight for all
			   * channels: for anisotropic filters, whose taps are
			   * implementation-defined (any convex combination of the
			   * footprint's texels lies in that range) */
} tb_ref_accept;

/* Is some result the rules allow for a lookup in [s0,s1] x [t0,t1] with
 * lambda in [lambda0, lambda1] (the same candidates as tb_ref_lookup_range)
 * accepted by acc? 1 yes, 0 no, -1 too many candidates to search (the
 * caller decides another way: with acc->boxes, which always decides). */
int tb_ref_lookup_allows(const tb_ref_texture *tex, const tb_sampler_desc *s, float s0, float s1, float t0,
			 float t1, float lambda0, float lambda1, const tb_ref_accept *acc);

/* The same for a cube lookup in the box of directions r +- dir_tol. */
int tb_ref_lookup_allows_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float dir_tol,
			      float lambda0, float lambda1, const tb_ref_accept *acc);

#endif

/* sample.h - spec-exact texture sampling on the CPU (../shared/SPEC.md).
 *
 * Small pure functions, one rule each, unit-tested against the specification's
 * own examples (tests/test_ref.c). The same functions serve the reference
 * renderer (one exact answer) and the lookup verifier (the range of answers
 * the rules allow, tb_ref_lookup_range).
 *
 *   tb_ref_texture t = { .type = TB_TEXTURE_2D, .levels = n };
 *   t.image[0][k] = (tb_ref_image){ w >> k, h >> k, pixels_k };   // borrowed
 *   tb_sampler_desc s = tb_sampler_desc_defaults(&(tb_sampler_desc){ ... });
 *   float rgba[4];
 *   tb_ref_sample_2d(&t, &s, st, lambda, rgba);
 *
 * Ownership: tb_ref_texture borrows its pixel arrays; nothing here allocates.
 * Colours are floats in [0,1]; texels are RGBA8 as uploaded (row 0 = t = 0).
 */
#ifndef TB_REF_SAMPLE_H
#define TB_REF_SAMPLE_H

#include "bench/render/render.h"

typedef struct tb_ref_image {
	int width, height;
	const uint8_t *rgba;
} tb_ref_image;

/* Min/max pyramid of one image (opaque): exact colour ranges over large
 * footprints in logarithmic time. Optional: without one, ranges visit
 * every texel of the footprint (exact too, only slower). */
typedef struct tb_ref_minmax tb_ref_minmax;

typedef struct tb_ref_texture {
	tb_texture_type type; /* 2D or CUBE */
	int levels;           /* levels present in image[face][0..levels-1] */
	tb_ref_image image[6][TB_MAX_LEVELS]; /* [face][level]; 2D uses face 0 */
	const tb_ref_minmax *minmax[6][TB_MAX_LEVELS]; /* optional, borrowed (tb_ref_minmax_build) */
} tb_ref_texture;

/* Which legal rounding NEAREST_MIPMAP_* uses for the reference image. */
typedef enum {
	TB_REF_ROUND_GL = 0,  /* ceil(lambda + 1/2) - 1 (GL 8.14.3) */
	TB_REF_ROUND_FLOOR,   /* floor(lambda + 1/2) (Vulkan, dEQP) */
} tb_ref_rounding;

/* Test-only: when 1, MIRRORED_REPEAT uses the wrong mirror(a) = -a (a
 * planted defect for the negative-control tests); never set outside tests. */
extern int tb__ref_defect_wrap;

/* --- single rules ------------------------------------------------------ */

/* Wrapped texel index for a level of `size` texels; -1 means "border". */
int tb_ref_wrap(tb_wrap mode, int i, int size);

/* One texel with wrapping applied on both axes; border texels give the
 * sampler's border colour. */
void tb_ref_texel(const tb_ref_image *img, const tb_sampler_desc *s, int i, int j, float out[4]);

/* Filtered lookup in one level at texel coordinates u = s*w, v = t*h. */
void tb_ref_filter_level(const tb_ref_image *img, const tb_sampler_desc *s, tb_filter filter, float u, float v,
			 float out[4]);

/* rho, the scale factor, from derivatives in texels (exact sqrt form). */
float tb_ref_rho(float dudx, float dvdx, float dudy, float dvdy);
/* The bounds an implementation may use instead (SPEC.md, 8.14.1).
 * vulkan_upper: allow sqrt(2) times the sum. */
void tb_ref_rho_bounds(float dudx, float dvdx, float dudy, float dvdy, bool vulkan_upper, float *lo, float *hi);

/* lambda from log2(rho): bias clamped to +-max_lod_bias, then min/max LOD. */
float tb_ref_lambda(float log2_rho, float bias_texobj, float bias_shader, float max_lod_bias, float min_lod,
		    float max_lod);

/* Level chosen by NEAREST_MIPMAP_* (base level 0, q = levels - 1). */
int tb_ref_nearest_level(float lambda, int levels, tb_ref_rounding rounding);

/* Full 2D sampling at normalised (s,t) with a given lambda: magnification
 * when lambda <= 0, else the min filter with its mip mode. */
void tb_ref_sample_2d(const tb_ref_texture *tex, const tb_sampler_desc *s, const float st[2], float lambda,
		      tb_ref_rounding rounding, float out[4]);

/* --- cube maps ----------------------------------------------------------- */

/* Face (0..5 = +X,-X,+Y,-Y,+Z,-Z) and face coordinates s,t in [0,1] for a
 * direction, from Table 8.19; ties go z over y over x. */
int tb_ref_cube_face(const float r[3], float *s, float *t);

/* The inverse of Table 8.19: the direction whose face coordinates on face
 * (0..5) are (s, t), with |major axis| = 1 (not unit length):
 * tb_ref_cube_face gives back face, s and t for s, t in (0, 1). A face out
 * of range gives (0, 0, 0). */
void tb_ref_cube_face_dir(int face, float s, float t, float dir[3]);

/* The faces' names in that order (+X, -X, +Y, -Y, +Z, -Z), as file names
 * and results say them: posx, negx, posy, negy, posz, negz. */
extern const char *const tb_cube_face_names[6];

/* Cube texel fetch with seamless edges: i,j may be -1 or size (one texel
 * past the edge); they are taken from the neighbouring face. At a corner the
 * missing texel is the average of its three neighbours. */
void tb_ref_cube_texel_seamless(const tb_ref_texture *tex, int face, int level, int i, int j, float out[4]);

/* Cube sampling; seamless when s->seamless_cube. */
void tb_ref_sample_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const float r[3], float lambda,
			tb_ref_rounding rounding, float out[4]);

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

/* --- weight-consistent membership for the verifier ------------------------ */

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

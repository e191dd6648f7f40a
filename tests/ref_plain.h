/* ref_plain.h - a second, deliberately plain implementation of the sampling
 * rules of ../shared/SPEC.md, for tests only.
 *
 * bench/ref/sample.c serves both the reference renderer and the lookup
 * verifier, so a rule it gets wrong is wrong in both and no image comparison
 * notices. This file is the independent witness (tests/test_sample_diff.c
 * compares the two on millions of random inputs). It is written from SPEC.md,
 * not from sample.c, and shaped differently on purpose: double precision; one
 * call from (s,t), the screen-space derivatives of s and t, the biases and the
 * sampler to a colour; level sizes, wrapped indices and weights recomputed on
 * every call; texels read one at a time; cube faces from a table of Table 8.19
 * and seamless edges by folding the face plane over its edge. No caching, no
 * shortcuts, no ranges: slow and obvious.
 *
 *   tb_plain_lookup in = { .s = 0.3, .t = 0.7, .dsdx = 1.0 / 64, .dtdy = 1.0 / 64, .max_lod_bias = 16 };
 *   tb_plain_result r;
 *   tb_plain_sample_2d(&tex, &desc, &in, TB_REF_ROUND_GL, &r);   // r.rgba, r.lambda
 *
 * Textures and samplers are the reference's own data types (tb_ref_texture,
 * tb_sampler_desc), borrowed and only read; the sampler must have its defaults
 * filled in (tb_sampler_desc_defaults). Levels must have the sizes of the rule,
 * max(1, floor(size0 / 2^k)) (tb_plain_check_texture). Nothing allocates.
 *
 * Besides the colour, a result says how close the lookup came to a decision
 * boundary (the magnification switch, a NEAREST_MIPMAP rounding point, a texel
 * edge under NEAREST): within that distance an implementation computing in
 * another precision may legitimately decide the other way.
 */
#ifndef TB_TEST_REF_PLAIN_H
#define TB_TEST_REF_PLAIN_H

#include "bench/ref/ref.h"

/* One 2D lookup as a shader issues it. */
typedef struct tb_plain_lookup {
	double s, t;                   /* normalised coordinates */
	double dsdx, dtdx, dsdy, dtdy; /* their screen-space derivatives */
	double bias_shader;            /* the shader's bias (texture(..., bias)) */
	double max_lod_bias;           /* the device's MAX_TEXTURE_LOD_BIAS, >= 0 */
} tb_plain_lookup;

typedef struct tb_plain_result {
	double rgba[4];
	double lambda;       /* the LOD after bias and clamps; magnification when <= 0 */
	double lambda_prime; /* before the MIN_LOD / MAX_LOD clamp (lambda when given) */
	int level_a, level_b; /* levels sampled: b == a when one level was used */
	double weight_b;     /* weight of level_b in the blend (LINEAR_MIPMAP) */
	int face;            /* cube lookups: 0..5 = +X,-X,+Y,-Y,+Z,-Z; 2D: 0 */
	/* Distance of lambda from the nearest LOD decision point (0, and
	 * k + 1/2 under NEAREST_MIPMAP); 0 when exactly on one. */
	double lod_margin;
	/* Smallest distance of a NEAREST texel coordinate from a texel edge,
	 * divided by max(1, |coordinate|, level size) (the scale of its
	 * rounding error); 1 when no NEAREST coordinate was taken. A
	 * coordinate exactly on an edge does not count: s * size of a float s
	 * is exact in double and in float alike. */
	double texel_margin;
} tb_plain_result;

/* max(1, floor(size0 / 2^level)). */
int tb_plain_level_size(int size0, int level);

/* True when every level present has the size the rule gives (cube faces:
 * all six square and equal). */
bool tb_plain_check_texture(const tb_ref_texture *tex);

/* The texel index wrap mode `mode` maps index i to in a level of n texels,
 * or -1 for the border colour (CLAMP_TO_BORDER outside [0, n-1]). */
int tb_plain_wrap(tb_wrap mode, long i, int n);

/* lambda' for a 2D lookup: rho from the derivatives in texels of level 0
 * (exact square roots), log2, plus the sampler's and the shader's bias
 * clamped to +-max_lod_bias; -infinity when rho = 0. */
double tb_plain_lambda_prime(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in);

/* The bounds an implementation may use for rho (SPEC.md 8.14.1), from the
 * derivatives in texels: max(|ux|, |vx|, |uy|, |vy|) <= f <= max(|ux| + |vx|,
 * |uy| + |vy|), the upper one times sqrt(2) under Vulkan. */
void tb_plain_rho_bounds(double ux, double vx, double uy, double vy, bool vulkan, double *lo, double *hi);

/* lambda: lambda' clamped to [min_lod, max_lod]. */
double tb_plain_lambda(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in);

/* NEAREST_MIPMAP level for lambda > 0 under either legal rounding, q the
 * highest level (base 0). */
int tb_plain_nearest_level(double lambda, int q, tb_ref_rounding rounding);

/* A 2D lookup: tb_plain_lambda, then tb_plain_sample_2d_at. */
void tb_plain_sample_2d(const tb_ref_texture *tex, const tb_sampler_desc *s, const tb_plain_lookup *in,
			tb_ref_rounding rounding, tb_plain_result *out);

/* A 2D lookup at (s,t) with lambda given. */
void tb_plain_sample_2d_at(const tb_ref_texture *tex, const tb_sampler_desc *s, double st_s, double st_t,
			   double lambda, tb_ref_rounding rounding, tb_plain_result *out);

/* Table 8.19: the face of direction r (ties z over y over x) and its s,t in
 * [0,1]. r must not be the zero vector. */
int tb_plain_cube_face(const double r[3], double *s, double *t);

/* A cube lookup in direction r with lambda given: each face clamped on its
 * own, or seamless when s->seamless_cube (NEAREST clamps to the face's edge;
 * LINEAR takes the texels past an edge from the neighbouring face, and at a
 * corner the average of the three texels sharing it). */
void tb_plain_sample_cube(const tb_ref_texture *tex, const tb_sampler_desc *s, const double r[3], double lambda,
			  tb_ref_rounding rounding, tb_plain_result *out);

#endif

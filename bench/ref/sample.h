/* sample.h - spec-exact texture sampling on the CPU (../shared/SPEC.md).
 *
 * Small pure functions, one rule each, unit-tested against the specification's
 * own examples (tests/test_ref.c). They give the reference renderer its one
 * exact answer; the lookup verifier builds the range of answers the rules
 * allow from them (bench/judge/lookup_range.h, tb_ref_lookup_range).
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

/* Min/max pyramid of one image (opaque, the judge's: built and read by
 * bench/judge/lookup_range.c): exact colour ranges over large footprints in
 * logarithmic time. Optional: without one, ranges visit every texel of the
 * footprint (exact too, only slower). */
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

/* RGBA8 channel to float, c / 255 correctly rounded: the table every texel
 * read uses, the reference's and the verifier's ranges alike. */
extern const float tb_ref_unorm8[256];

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

/* Table 8.19 for a given face (0..5): sc, tc and the major axis ma of r as
 * that face sees them (s = (sc / ma + 1) / 2; ma <= 0: r is not on it). */
void tb_ref_cube_face_coords(int face, const float r[3], float *sc, float *tc, float *ma);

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

#endif

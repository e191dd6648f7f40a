/* verify.h - the judgment of a rendered image against the CPU reference
 * (../shared/SPEC.md, "How a result is judged", after dEQP).
 *
 * 1. Fast path: a pixel within the colour threshold of the reference image
 *    passes.
 * 2. Otherwise the lookup verifier rebuilds the set of results the rules
 *    allow for that pixel from the reference's per-pixel record: coordinate
 *    intervals from the sub-texel precision, LOD intervals from the rho
 *    bounds over the pixel and its 8 neighbours widened by the LOD
 *    precision, every candidate level and both NEAREST_MIPMAP roundings,
 *    anisotropy between log2(Pmax/N) and log2(Pmax); the fragment shader is
 *    rerun with each lookup channel at either end of its range, every
 *    combination (valid for shaders monotonic in each texture channel, as
 *    the texture environment is); a shader that is not (normalize, dot,
 *    pow: lighting) gives its interval twin (tb_ref_draw_desc.fs_interval),
 *    evaluated over the ranges and their halves.
 *    A pixel with one lookup whose shader is affine in it (identity,
 *    REPLACE, MODULATE, BLEND) is judged with one set of filter weights for
 *    all channels (tb_ref_lookup_allows): per-channel ranges would accept
 *    colours no filter gives. Others (two lookups, DECAL, anisotropy, whose
 *    filter is implementation-defined) use the channel-by-channel box.
 * 3. Pixels whose coverage is uncertain (an edge passes within the
 *    profile's sub-pixel tolerance of the centre, tb_ref_target.uncertain)
 *    may be covered by one rasterizer and not the other: there the clear
 *    colour, or a neighbour's lookups, are also accepted; nowhere else.
 *
 * Two profiles: strict (the device's precision, PASS) and relaxed
 * (QUALITY_WARNING when only it passes); neither: FAIL.
 *
 *   tb_verify_result r;
 *   tb_verify(ref, ref_rgba8, rendered, &tb_verify_strict(caps), &relaxed, mask, &r);
 */
#ifndef TB_VERIFY_H
#define TB_VERIFY_H

#include "bench/ref/ref.h"
#include "bench/judge/lookup_range.h" /* the ranges and membership tests verify.c uses */

#include <stdio.h>

typedef enum {
	TB_STATUS_PASS = 0,
	TB_STATUS_QUALITY_WARNING,
	TB_STATUS_FAIL,
	TB_STATUS_NOT_SUPPORTED,
	TB_STATUS_INTERNAL_ERROR,
	TB_STATUS_CRASH,
	TB_STATUS_TIMEOUT,
	TB_STATUS_COUNT
} tb_status;

const char *tb_status_name(tb_status s);
/* TB_STATUS_COUNT when the name is unknown. */
tb_status tb_status_from_name(const char *name);
/* The order of verdicts, one table for every use: PASS < QUALITY_WARNING <
 * NOT_SUPPORTED < FAIL < INTERNAL_ERROR < TIMEOUT < CRASH. An unknown value
 * ranks as INTERNAL_ERROR. */
int tb_status_rank(tb_status s);
tb_status tb_status_worse(tb_status a, tb_status b);
/* FAIL and everything ranked above it: the run's exit status is 1. */
bool tb_status_fails_run(tb_status s);

typedef struct tb_verify_profile {
	const char *name;      /* "strict" or "relaxed" */
	float interp_accuracy; /* relative accuracy of the fixed-function interpolation's
				* arithmetic (verify.c interp_slack) */
	int subtexel_bits;     /* coordinate precision: 2^-bits of a texel */
	int coord_bits;        /* accurate bits of an interpolated coordinate's float
				* (VK-GL-CTS coordBits): its error is 2^(exponent - bits) */
	int subpixel_bits;     /* vertex snapping, 2^-bits pixel (raster.h): the coverage
				* tolerance at silhouettes and the distance an interpolated
				* attribute's sample point may move */
	int lod_bits;          /* LOD precision */
	int color_bits;        /* colour threshold = 2^-color_bits (one less for linear filtering) */
	bool vulkan_rho;       /* allow rho up to sqrt(2) times the sum (Vulkan) */
	float max_lod_bias;
	float aniso_footprint;    /* anisotropic taps within this many pixels' derivatives */
	float aniso_extra_texels; /* wider anisotropic footprint accepted, in level-0 texels */
	bool aniso_minor_lod;     /* the LOD may follow the shorter derivative alone (llvmpipe) */
	int aniso_finer_levels;   /* levels finer than log2(Pmax / max anisotropy) accepted
				   * (relaxed: 1, llvmpipe truncates the anisotropic LOD) */
	unsigned allowances;      /* the allowances granted (bit TB_ALLOW_*): none strict */
} tb_verify_profile;

/* Profiles for a device: strict from its limits (the specifications'
 * minimums where the API reports none), relaxed the strict one with every
 * named allowance below granted. */
tb_verify_profile tb_verify_strict(const tb_caps *caps);
tb_verify_profile tb_verify_relaxed(const tb_caps *caps);

/* What the relaxed profile grants beyond the strict one, each by name: a
 * pixel that passes only the relaxed profile is counted under the first
 * allowance that alone lets it pass (tb_verify_result.allowance_pixels),
 * or under TB_VERIFY_ALLOWANCES ("several") when none alone does. */
enum {
	TB_ALLOW_SUBPIXEL_MIN,  /* sub-pixel precision at the 4 bits both APIs require at least */
	TB_ALLOW_SUBTEXEL_MIN,  /* sub-texel precision at Vulkan's required 4 bits */
	TB_ALLOW_MIPMAP_MIN,    /* LOD precision at Vulkan's required 4 bits */
	TB_ALLOW_COORD_16,      /* interpolated coordinates with 16 accurate bits, not 20 */
	TB_ALLOW_COLOR_6,       /* the colour threshold one bit wider (2^-6) */
	TB_ALLOW_RHO_VULKAN,    /* on GL, rho up to sqrt(2) times the sum of derivatives */
	TB_ALLOW_ANISO_LLVMPIPE, /* llvmpipe's anisotropic LOD (minor axis, truncated) and EWA footprint:
				  * granted to llvmpipe and lavapipe only (caps.renderer) */
	TB_VERIFY_ALLOWANCES
};
/* Warned pixels whose allowance is found, per image (each costs up to
 * TB_VERIFY_ALLOWANCES more judgments): the rest are counted, not
 * attributed, and the allowance counts then add up to this many. */
#define TB_VERIFY_ATTRIBUTED 256
/* "subpixel_min", ... ; "several" for TB_VERIFY_ALLOWANCES. */
const char *tb_verify_allowance_name(int allowance);

typedef struct tb_verify_result {
	tb_status status;         /* PASS, QUALITY_WARNING or FAIL */
	int total_pixels;
	int failed_pixels;        /* failing the relaxed profile */
	int warned_pixels;        /* passing only the relaxed profile */
	int fast_path_pixels;     /* passed by the colour threshold alone */
	int box_pixels;           /* judged (pass or fail) by the channel-by-channel box of
				   * every lookup colour instead of one set of weights: two
				   * lookups, or shaders not affine in their lookup */
	const char *profile;      /* the profile that decided */
	int allowance_pixels[TB_VERIFY_ALLOWANCES + 1]; /* warned pixels by the allowance they needed,
							 * of the first TB_VERIFY_ATTRIBUTED per image */
} tb_verify_result;

/* Judges `rendered` (RGBA8, row 0 = NDC y = -1) against the reference.
 * mask (optional, RGBA8 of the same size): black where a pixel passed,
 * yellow where only the relaxed profile passed, red where it failed. */
void tb_verify(const tb_ref_target *ref, const uint8_t *ref_rgba8, const uint8_t *rendered,
	       const tb_verify_profile *strict, const tb_verify_profile *relaxed, uint8_t *mask,
	       tb_verify_result *out);

/* Prints what the verifier knew at pixel (x, y) (row 0 = NDC y = -1): its
 * coverage and alternatives, under each profile every lookup's coordinate
 * and slack, LOD interval and levels, the colours allowed, and the rule
 * that accepted the rendered colour or that none did (texbench explain). */
void tb_verify_explain(FILE *f, const tb_ref_target *ref, const uint8_t *ref_rgba8, const uint8_t *rendered,
		       const tb_verify_profile *strict, const tb_verify_profile *relaxed, int x, int y);

#endif

/* quality.h - image quality metrics for comparing a rendered image with a
 * reference: PSNR, SSIM (Wang et al. 2004) and LDR-FLIP (Andersson et al.
 * 2020), and FLIP's heat map colouring. C11, libm, and for SSIM and FLIP
 * the threads of bench/ref/parallel.h (rows spread over the cores; the
 * results are the same, bit for bit, on any number of them).
 *
 *   char err[TB_QUALITY_ERR_LEN];
 *   double db, ssim, flip;
 *   float *map = malloc((size_t)w * h * sizeof *map);     // or NULL
 *   if (!tb_quality_psnr(ref, img, w, h, &db, err, sizeof err) ||
 *       !tb_quality_ssim(ref, img, w, h, &ssim, err, sizeof err) ||
 *       !tb_quality_flip(ref, img, w, h, map, &flip, err, sizeof err))
 *           fprintf(stderr, "%s\n", err);
 *   tb_quality_heatmap_rgba8(map, w, h, rgba);             // rgba: w * h * 4 bytes
 *
 * Images are RGBA8, row-major, w * h * 4 bytes; alpha is ignored. Every
 * metric returns false, with a short reason in err, on bad input (a NULL
 * image, w or h not positive, an image too small for the metric) or when
 * out of memory; its outputs are then left as they were. Nothing is kept
 * between calls: the caller owns every array.
 */
#ifndef TB_QUALITY_H
#define TB_QUALITY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TB_QUALITY_ERR_LEN 128

/* PSNR in dB over R, G and B: the mean squared error over the three
 * channels of every pixel, peak 255. Identical images give INFINITY (a
 * JSON writer has to map it: JSON has no infinity). */
bool tb_quality_psnr(const uint8_t *a, const uint8_t *b, int w, int h, double *db, char *err, size_t errlen);

/* The mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of the luminance
 * Y = 0.299 R + 0.587 G + 0.114 B (Rec. 601 weights, on the 0..255 values)
 * with an 11x11 Gaussian window of sigma 1.5, K1 = 0.01, K2 = 0.03,
 * L = 255 and population covariances, averaged over the pixels where the
 * whole window fits (5 pixels in from each border), as scikit-image's
 * structural_similarity(gaussian_weights=True, sigma=1.5,
 * use_sample_covariance=False, data_range=255) does. Needs w, h >= 11. */
bool tb_quality_ssim(const uint8_t *a, const uint8_t *b, int w, int h, double *ssim, char *err, size_t errlen);

/* LDR-FLIP (Andersson et al., "FLIP: A Difference Evaluator for
 * Alternating Images", HPG 2020) with its defaults: sRGB input, 67.02
 * pixels per degree (a 0.7 m wide 3840 pixel monitor seen from 0.7 m),
 * qc = 0.7, pc = 0.4, pt = 0.95, qf = 0.5. ref is the reference, test the
 * image judged (LDR-FLIP is symmetric in the two). Fills map (w * h
 * floats, row-major; may be NULL) with the per-pixel error in [0, 1] and
 * *mean with its mean. */
bool tb_quality_flip(const uint8_t *ref, const uint8_t *test, int w, int h, float *map, double *mean, char *err,
		     size_t errlen);

/* FLIP's heat map: map (values in [0, 1], clamped; NaN counts as 0)
 * through the 256-entry magma colour map that FLIP's tools use, indexed by
 * round(255 * value), into out (w * h * 4 bytes, alpha 255). */
void tb_quality_heatmap_rgba8(const float *map, int w, int h, uint8_t *out);

#endif

/* figures.h - a case's quality figures against its ideal image, and the
 * anisotropy verdict that needs them (issue 8, sections 3 and 4).
 *
 * The ideal (bench/ref/ideal.h, or the technique's own: tb_technique.ideal)
 * is made from the case's reference target once per case and size in a run: the first backend to need it writes it
 * to cfg->ideal_cache (PNG, lossless), the others read it back. Metrics of
 * the rendered image against it: PSNR over RGB, SSIM on luminance, the
 * mean of LDR-FLIP (bench/judge/quality.h).
 *
 * The anisotropy verdict: when the case hands an isotropic twin of its
 * frame (tb_case_image.isotropic_twin), the frame's mean FLIP against the
 * ideal in each band of rows where anisotropy is engaged (the mean ratio
 * of the footprints' axes, Pmax / Pmin, is at least TB_ANISO_MIN_RATIO)
 * must not exceed the twin's by more than TB_ANISO_MARGIN_ABS +
 * TB_ANISO_MARGIN_REL times it; otherwise the case FAILs with
 * "anisotropic filtering aliases: worse than <twin> in rows a..b" (rows
 * counted from the top of the picture, as in the PNGs). Where the ideal or
 * the figures cannot be had, the verdict is not reached and says so:
 * metrics.anisotropy_quality {"pass": null, "skipped": why} and "the
 * anisotropy verdict was not reached: why" in the reason (never a silent
 * PASS; the reports show it).
 * Where footprints are nearly round the rules let an anisotropic filter
 * differ from the isotropic one in either direction (llvmpipe's, whose
 * level follows the minor axis unclamped, is sharper there and further
 * from the ideal than trilinear by FLIP 0.01-0.02 on the floor): those
 * bands are reported, not judged.
 */
#ifndef TB_FIGURES_H
#define TB_FIGURES_H

#include "bench/run/harness.h"

#define TB_ANISO_BANDS 16
#define TB_ANISO_MARGIN_ABS 0.02
#define TB_ANISO_MARGIN_REL 0.10
#define TB_ANISO_MIN_RATIO 2.0

/* The quality figures of the case into r->quality (r->quality.why when
 * they cannot be had); with twin, the verdict into r->status and r->reason
 * and per band figures into r->metrics ("anisotropy_quality"). *ideal and
 * *heat (RGBA8 w x h, row 0 = bottom, malloc'd; NULL when not made) are
 * the ideal image and the FLIP heat map, for the caller to keep. */
void tb__case_figures(const tb_run_config *cfg, const tb_ref_target *ref, void *state, tb_case_env *env,
		      const uint8_t *rendered, const uint8_t *twin, const char *twin_name, int w, int h,
		      tb_case_result *r, uint8_t **ideal, uint8_t **heat);

/* The verdict alone, from the FLIP maps (w x h, row 0 = bottom) of the
 * frame and the twin against the ideal and each band's footprint ratio:
 * fills band_frame and band_twin (TB_ANISO_BANDS means each, band 0 at the
 * top) and returns the first failing band's index, or -1 when none fails.
 * For tests. */
int tb__aniso_bands(const float *frame_map, const float *twin_map, const double *ratio, int w, int h,
		    double *band_frame, double *band_twin);

#endif

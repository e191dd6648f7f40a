/* mipcheck.c - the verdict on a device-generated mip chain (see mipcheck.h). */
#include "bench/judge/mipcheck.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/io/io.h"
#include "bench/ref/ref.h"

static cJSON *psnr_json(double db)
{
	return isfinite(db) ? cJSON_CreateNumber(round(db * 100) / 100) : cJSON_CreateNull();
}

static tb_status status_of_verdict(tb_mip_verdict v)
{
	return v <= TB_MIP_BILINEAR ? TB_STATUS_PASS : v == TB_MIP_WITHIN_BOUNDS ? TB_STATUS_QUALITY_WARNING
										  : TB_STATUS_FAIL;
}

/* Level k's PSNR against a lanczos3 downsample of level 0 (NAN when the
 * resize fails), and the box chain's for comparison. */
static void level_psnr(const uint8_t *level0, int w, int h, const tb_ref_image *lv, const uint8_t *box_k,
		       double *psnr, double *psnr_box)
{
	uint8_t *lz = malloc((size_t)lv->width * (size_t)lv->height * 4);
	char err[TB_ERR_LEN];
	*psnr = *psnr_box = NAN;
	if (lz && tb_image_resize(level0, w, h, lz, lv->width, lv->height, "lanczos3", err, sizeof err)) {
		*psnr = tb_image_psnr(lv->rgba, lz, lv->width, lv->height);
		if (box_k)
			*psnr_box = tb_image_psnr(box_k, lz, lv->width, lv->height);
	}
	free(lz);
}

tb_status tb_mip_check_generated(uint8_t *const read[TB_MAX_LEVELS], const uint8_t *level0,
				 uint8_t *const box[TB_MAX_LEVELS], int w, int h, int levels, cJSON *metrics,
				 char *reason, size_t reasonlen)
{
	size_t n0 = (size_t)w * (size_t)h;
	int changed = 0;
	for (size_t i = 0; i < n0; i++)
		changed += memcmp(&read[0][i * 4], &level0[i * 4], 4) != 0;
	cJSON_AddBoolToObject(metrics, "level0_unchanged", changed == 0);

	tb_ref_texture chain = tb_mip_ref_texture(w, h, levels, read);
	const tb_ref_image *lv = chain.image[0];
	tb_mip_judgment j[TB_MAX_LEVELS];
	if (!tb_mip_judge_chain(lv, levels, j)) {
		snprintf(reason, reasonlen, "out of memory judging the mip chain");
		return TB_STATUS_FAIL;
	}
	cJSON *out = cJSON_AddArrayToObject(metrics, "levels");
	tb_status worst = TB_STATUS_PASS;
	int worst_level = -1;
	for (int k = 1; k < levels; k++) {
		double psnr, psnr_box;
		level_psnr(level0, w, h, &lv[k], box ? box[k] : NULL, &psnr, &psnr_box);
		cJSON *o = cJSON_CreateObject();
		cJSON_AddNumberToObject(o, "level", k);
		cJSON_AddNumberToObject(o, "width", lv[k].width);
		cJSON_AddNumberToObject(o, "height", lv[k].height);
		cJSON_AddStringToObject(o, "verdict", tb_mip_verdict_name(j[k].verdict));
		cJSON_AddNumberToObject(o, "max_error", j[k].max_error);
		cJSON_AddNumberToObject(o, "off_box", j[k].off_box);
		cJSON_AddNumberToObject(o, "off_bilinear", j[k].off_bilinear);
		cJSON_AddNumberToObject(o, "out_of_bounds", j[k].out_of_bounds);
		cJSON_AddNumberToObject(o, "off_chain", j[k].off_chain);
		cJSON_AddItemToObject(o, "psnr_vs_lanczos3", psnr_json(psnr));
		if (box)
			cJSON_AddItemToObject(o, "psnr_box_vs_lanczos3", psnr_json(psnr_box));
		cJSON_AddItemToArray(out, o);
		tb_status st = status_of_verdict(j[k].verdict);
		if (st != TB_STATUS_PASS && (worst_level < 0 || tb_status_rank(st) > tb_status_rank(worst))) {
			worst = st;
			worst_level = k;
		}
	}
	if (changed) {
		snprintf(reason, reasonlen, "level 0 (%dx%d) changed by mipmap generation: %d of %zu texels differ", w,
			 h, changed, n0);
		return TB_STATUS_FAIL;
	}
	if (worst_level < 0)
		return TB_STATUS_PASS;
	const tb_mip_judgment *b = &j[worst_level];
	if (worst == TB_STATUS_FAIL)
		snprintf(reason, reasonlen,
			 "level %d (%dx%d) is neither box nor bilinear of level %d (max error %d) and %d of %d "
			 "texels lie outside the bounds (%d outside their source neighbourhood, %d outside the box "
			 "chain's; first at %d,%d)",
			 worst_level, lv[worst_level].width, lv[worst_level].height, worst_level - 1, b->max_error,
			 b->out_of_bounds > b->off_chain ? b->out_of_bounds : b->off_chain, b->texels, b->out_of_bounds,
			 b->off_chain, b->first_bad_x, b->first_bad_y);
	else
		snprintf(reason, reasonlen,
			 "level %d (%dx%d) is neither box nor bilinear of level %d (max error %d, %d texels off the "
			 "box) but within the bounds",
			 worst_level, lv[worst_level].width, lv[worst_level].height, worst_level - 1, b->max_error,
			 b->off_box);
	return worst;
}

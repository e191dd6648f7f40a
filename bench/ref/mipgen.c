/* mipgen.c - mip chains on the CPU and the judge of generated levels
 * (mipgen.h has the rules).
 *
 * Footprints: destination texel x of a level dw wide covers source texels
 * 2x and 2x+1; the last one also covers 2x+2 when the source width is odd
 * (so 5 -> 2 takes {0,1} and {2,3,4}); a one-texel-wide source gives {0}.
 * The same holds for rows. All arithmetic is on integers except the
 * bilinear downsample, which uses the lerp form of sample.c.
 */
#include "bench/ref/mipgen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int clampi(int x, int lo, int hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

static int dst_size(int s)
{
	return s > 1 ? s / 2 : 1;
}

/* Box footprint [*a, *b] of destination index x; three_wide: the last
 * index at an odd source size takes the odd texel too. */
static void footprint(int x, int ssize, int dsize, bool three_wide, int *a, int *b)
{
	if (ssize == 1) {
		*a = *b = 0;
		return;
	}
	*a = 2 * x;
	*b = 2 * x + 1;
	if (three_wide && x == dsize - 1 && (ssize & 1))
		*b = ssize - 1;
	if (*b > ssize - 1)
		*b = ssize - 1;
}

static const uint8_t *texel(const tb_ref_image *img, int x, int y)
{
	return &img->rgba[((size_t)y * (size_t)img->width + (size_t)x) * 4];
}

int tb_mip_level_count(int w, int h)
{
	int m = w > h ? w : h, n = 1;
	while (m > 1 && n < TB_MAX_LEVELS) {
		m >>= 1;
		n++;
	}
	return n;
}

static void box_texel(const tb_ref_image *src, int dw, int dh, int x, int y, bool three_wide, uint8_t out[4])
{
	int x0, x1, y0, y1;
	footprint(x, src->width, dw, three_wide, &x0, &x1);
	footprint(y, src->height, dh, three_wide, &y0, &y1);
	unsigned sum[4] = { 0, 0, 0, 0 }, n = (unsigned)((x1 - x0 + 1) * (y1 - y0 + 1));
	for (int j = y0; j <= y1; j++)
		for (int i = x0; i <= x1; i++) {
			const uint8_t *p = texel(src, i, j);
			for (int c = 0; c < 4; c++)
				sum[c] += p[c];
		}
	for (int c = 0; c < 4; c++)
		out[c] = (uint8_t)((sum[c] + n / 2) / n);
}

void tb_mip_box_level(const tb_ref_image *src, uint8_t *dst)
{
	int dw = dst_size(src->width), dh = dst_size(src->height);
	for (int y = 0; y < dh; y++)
		for (int x = 0; x < dw; x++)
			box_texel(src, dw, dh, x, y, true, &dst[((size_t)y * (size_t)dw + (size_t)x) * 4]);
}

/* Source coordinate (texel-centre space) of destination index x. */
static void bilinear_axis(int x, int ssize, int dsize, int *i0, int *i1, float *f)
{
	float u = ((float)x + 0.5f) * (float)ssize / (float)dsize - 0.5f;
	int i = (int)floorf(u);
	*f = u - (float)i;
	*i0 = clampi(i, 0, ssize - 1);
	*i1 = clampi(i + 1, 0, ssize - 1);
}

static void bilinear_texel(const tb_ref_image *src, int dw, int dh, int x, int y, uint8_t out[4])
{
	int i0, i1, j0, j1;
	float fx, fy;
	bilinear_axis(x, src->width, dw, &i0, &i1, &fx);
	bilinear_axis(y, src->height, dh, &j0, &j1, &fy);
	const uint8_t *a = texel(src, i0, j0), *b = texel(src, i1, j0), *c = texel(src, i0, j1),
		      *d = texel(src, i1, j1);
	for (int k = 0; k < 4; k++) {
		float top = (float)a[k] + fx * (float)(b[k] - a[k]);
		float bot = (float)c[k] + fx * (float)(d[k] - c[k]);
		float v = top + fy * (bot - top);
		out[k] = (uint8_t)clampi((int)(v + 0.5f), 0, 255);
	}
}

void tb_mip_bilinear_level(const tb_ref_image *src, uint8_t *dst)
{
	int dw = dst_size(src->width), dh = dst_size(src->height);
	for (int y = 0; y < dh; y++)
		for (int x = 0; x < dw; x++)
			bilinear_texel(src, dw, dh, x, y, &dst[((size_t)y * (size_t)dw + (size_t)x) * 4]);
}

void tb_mip_pick_level(const tb_ref_image *src, uint8_t *dst)
{
	int dw = dst_size(src->width), dh = dst_size(src->height);
	for (int y = 0; y < dh; y++)
		for (int x = 0; x < dw; x++) {
			int x0, x1, y0, y1;
			footprint(x, src->width, dw, true, &x0, &x1);
			footprint(y, src->height, dh, true, &y0, &y1);
			memcpy(&dst[((size_t)y * (size_t)dw + (size_t)x) * 4], texel(src, x0, y0), 4);
		}
}

void tb_mip_free_chain(uint8_t *levels[TB_MAX_LEVELS], int n)
{
	for (int k = 0; k < n && k < TB_MAX_LEVELS; k++) {
		free(levels[k]);
		levels[k] = NULL;
	}
}

tb_ref_texture tb_mip_ref_texture(int w, int h, int levels, uint8_t *const *chain)
{
	tb_ref_texture t = { .type = TB_TEXTURE_2D, .levels = levels };
	for (int k = 0; k < levels; k++)
		t.image[0][k] = (tb_ref_image){ tb_level_size(w, k), tb_level_size(h, k), chain[k] };
	return t;
}

int tb_mip_box_chain(const uint8_t *rgba, int w, int h, int levels, uint8_t *out[TB_MAX_LEVELS])
{
	int full = tb_mip_level_count(w, h);
	int n = levels <= 0 || levels > full ? full : levels;
	for (int k = 0; k < TB_MAX_LEVELS; k++)
		out[k] = NULL;
	for (int k = 0; k < n; k++) {
		int lw = tb_level_size(w, k), lh = tb_level_size(h, k);
		out[k] = malloc((size_t)lw * (size_t)lh * 4);
		if (!out[k]) {
			tb_mip_free_chain(out, k);
			return 0;
		}
		if (k == 0)
			memcpy(out[0], rgba, (size_t)w * (size_t)h * 4);
		else {
			tb_ref_image above = { tb_level_size(w, k - 1), tb_level_size(h, k - 1), out[k - 1] };
			tb_mip_box_level(&above, out[k]);
		}
	}
	return n;
}

/* --- the judge ------------------------------------------------------------ */

/* Per-channel min/max over [x0,x1] x [y0,y1] of img (clamped to it). */
static void bounds(const tb_ref_image *img, int x0, int x1, int y0, int y1, int lo[4], int hi[4])
{
	x0 = clampi(x0, 0, img->width - 1), x1 = clampi(x1, 0, img->width - 1);
	y0 = clampi(y0, 0, img->height - 1), y1 = clampi(y1, 0, img->height - 1);
	for (int c = 0; c < 4; c++)
		lo[c] = 255, hi[c] = 0;
	for (int j = y0; j <= y1; j++)
		for (int i = x0; i <= x1; i++) {
			const uint8_t *p = texel(img, i, j);
			for (int c = 0; c < 4; c++) {
				lo[c] = p[c] < lo[c] ? p[c] : lo[c];
				hi[c] = p[c] > hi[c] ? p[c] : hi[c];
			}
		}
}

/* Per-channel max |a - b| over [x0,x1] x [y0,y1] (clamped); a, b the same size. */
static void deviation(const tb_ref_image *a, const tb_ref_image *b, int x0, int x1, int y0, int y1, int dev[4])
{
	x0 = clampi(x0, 0, a->width - 1), x1 = clampi(x1, 0, a->width - 1);
	y0 = clampi(y0, 0, a->height - 1), y1 = clampi(y1, 0, a->height - 1);
	for (int c = 0; c < 4; c++)
		dev[c] = 0;
	for (int j = y0; j <= y1; j++)
		for (int i = x0; i <= x1; i++) {
			const uint8_t *p = texel(a, i, j), *q = texel(b, i, j);
			for (int c = 0; c < 4; c++) {
				int d = abs((int)p[c] - (int)q[c]);
				dev[c] = d > dev[c] ? d : dev[c];
			}
		}
}

static int max_diff(const uint8_t *a, const uint8_t *b)
{
	int m = 0;
	for (int c = 0; c < 4; c++) {
		int d = abs((int)a[c] - (int)b[c]);
		m = d > m ? d : m;
	}
	return m;
}

void tb_mip_judge_level_chain(const tb_ref_image *src, const tb_ref_image *dst, const tb_ref_image *box_src,
			      const tb_ref_image *box_dst, tb_mip_judgment *out)
{
	const int t = TB_MIP_THRESHOLD;
	int dw = dst->width, dh = dst->height;
	int off_box3 = 0, off_box2 = 0, off_bil = 0, err_box3 = 0, err_box2 = 0, err_bil = 0;
	memset(out, 0, sizeof *out);
	out->texels = dw * dh;
	out->first_bad_x = out->first_bad_y = -1;
	if (!box_src || !box_dst || box_dst->width != dw || box_dst->height != dh || box_src->width != src->width ||
	    box_src->height != src->height)
		box_src = box_dst = NULL;
	for (int y = 0; y < dh; y++)
		for (int x = 0; x < dw; x++) {
			const uint8_t *d = texel(dst, x, y);
			uint8_t b3[4], b2[4], bl[4];
			box_texel(src, dw, dh, x, y, true, b3);
			box_texel(src, dw, dh, x, y, false, b2);
			bilinear_texel(src, dw, dh, x, y, bl);
			int e3 = max_diff(d, b3), e2 = max_diff(d, b2), el = max_diff(d, bl);
			off_box3 += e3 > t, off_box2 += e2 > t, off_bil += el > t;
			err_box3 = e3 > err_box3 ? e3 : err_box3;
			err_box2 = e2 > err_box2 ? e2 : err_box2;
			err_bil = el > err_bil ? el : err_bil;

			int x0, x1, y0, y1, lo[4], hi[4];
			footprint(x, src->width, dw, true, &x0, &x1);
			footprint(y, src->height, dh, true, &y0, &y1);
			bounds(src, x0 - 1, x1 + 1, y0 - 1, y1 + 1, lo, hi);
			bool local_bad = false, chain_bad = false;
			for (int c = 0; c < 4; c++)
				local_bad |= d[c] < lo[c] - t || d[c] > hi[c] + t;
			if (box_dst) {
				int clo[4], chi[4], dev[4];
				bounds(box_dst, x - 1, x + 1, y - 1, y + 1, clo, chi);
				deviation(src, box_src, x0 - 1, x1 + 1, y0 - 1, y1 + 1, dev);
				for (int c = 0; c < 4; c++) {
					int slack = t + (hi[c] - lo[c]) / 4 + dev[c];
					chain_bad |= d[c] < clo[c] - slack || d[c] > chi[c] + slack;
				}
			}
			out->out_of_bounds += local_bad;
			out->off_chain += chain_bad;
			if ((local_bad || chain_bad) && out->first_bad_x < 0)
				out->first_bad_x = x, out->first_bad_y = y;
		}
	out->off_box = off_box3 < off_box2 ? off_box3 : off_box2;
	out->off_bilinear = off_bil;
	int best_box = off_box3 == 0 ? err_box3 : off_box2 == 0 ? err_box2 : err_box3 < err_box2 ? err_box3 : err_box2;
	if (off_box3 == 0 || off_box2 == 0) {
		out->verdict = TB_MIP_BOX;
		out->max_error = off_bil == 0 && err_bil < best_box ? err_bil : best_box;
	} else if (off_bil == 0) {
		out->verdict = TB_MIP_BILINEAR;
		out->max_error = err_bil;
	} else {
		out->verdict = out->out_of_bounds || out->off_chain ? TB_MIP_OUT_OF_BOUNDS : TB_MIP_WITHIN_BOUNDS;
		out->max_error = err_bil < best_box ? err_bil : best_box;
	}
	if (out->verdict <= TB_MIP_BILINEAR)
		out->first_bad_x = out->first_bad_y = -1;
}

void tb_mip_judge_level(const tb_ref_image *src, const tb_ref_image *dst, tb_mip_judgment *out)
{
	tb_mip_judge_level_chain(src, dst, NULL, NULL, out);
}

bool tb_mip_judge_chain(const tb_ref_image *levels, int n, tb_mip_judgment *out)
{
	uint8_t *box[TB_MAX_LEVELS];
	if (n < 1)
		return true;
	int got = tb_mip_box_chain(levels[0].rgba, levels[0].width, levels[0].height, n, box);
	if (got == 0)
		return false;
	memset(&out[0], 0, sizeof out[0]);
	out[0].verdict = TB_MIP_BOX;
	out[0].texels = levels[0].width * levels[0].height;
	out[0].first_bad_x = out[0].first_bad_y = -1;
	for (int k = 1; k < n; k++) {
		const tb_ref_image bsrc = { levels[k - 1].width, levels[k - 1].height, k < got ? box[k - 1] : NULL };
		const tb_ref_image bdst = { levels[k].width, levels[k].height, k < got ? box[k] : NULL };
		bool have = k < got;
		tb_mip_judge_level_chain(&levels[k - 1], &levels[k], have ? &bsrc : NULL, have ? &bdst : NULL, &out[k]);
	}
	tb_mip_free_chain(box, got);
	return true;
}

const char *tb_mip_verdict_name(tb_mip_verdict v)
{
	switch (v) {
	case TB_MIP_BOX:
		return "box";
	case TB_MIP_BILINEAR:
		return "bilinear";
	case TB_MIP_WITHIN_BOUNDS:
		return "within_bounds";
	case TB_MIP_OUT_OF_BOUNDS:
		return "out_of_bounds";
	}
	return "unknown";
}

/* --- dynamic cube maps ------------------------------------------------------ */

const float tb_cube_face_look[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
const float tb_cube_face_up[6][3] = { { 0, -1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 }, { 0, -1, 0 }, { 0, -1, 0 } };

void tb_mip_free_cube(tb_mip_cube *c)
{
	for (int f = 0; f < 6; f++)
		tb_mip_free_chain(c->data[f], c->levels);
	memset(c, 0, sizeof *c);
}

bool tb_mip_cube_from_faces(const uint8_t *const faces[6], int n, int levels,
			    const uint8_t *const (*chain)[TB_MAX_LEVELS], tb_mip_cube *out)
{
	memset(out, 0, sizeof *out);
	int full = tb_mip_level_count(n, n);
	out->levels = levels <= 0 || levels > full ? full : levels;
	out->tex = (tb_ref_texture){ .type = TB_TEXTURE_CUBE, .levels = out->levels };
	for (int f = 0; f < 6; f++) {
		if (chain) {
			for (int k = 0; k < out->levels; k++) {
				int m = tb_level_size(n, k);
				size_t bytes = (size_t)m * (size_t)m * 4;
				out->data[f][k] = malloc(bytes);
				if (!out->data[f][k]) {
					tb_mip_free_cube(out);
					return false;
				}
				memcpy(out->data[f][k], k == 0 ? faces[f] : chain[f][k], bytes);
			}
		} else if (tb_mip_box_chain(faces[f], n, n, out->levels, out->data[f]) != out->levels) {
			tb_mip_free_cube(out);
			return false;
		}
		for (int k = 0; k < out->levels; k++)
			out->tex.image[f][k] = (tb_ref_image){ tb_level_size(n, k), tb_level_size(n, k), out->data[f][k] };
	}
	return true;
}

/* images.c - images in the HTML report: PNG files embedded as data: URIs
 * (base64) in CSS rules, each distinct picture once, and two backends' renderings of a case compared (the largest
 * difference, the share of pixels that differ, PSNR, a difference image). */
#include "writers.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bench/io/image.h"

#include <unistd.h>

enum { MAX_EMBED = 4 << 20 };
/* Pictures wider or taller than this are embedded as a box-filtered copy
 * of at most this side, linked to the full-size file: at 1920x1080 the
 * report of a decision-suite run was 37 MB of full-size images. */
enum { EMBED_SIDE = 640 };

static void base64(FILE *f, const unsigned char *p, size_t n)
{
	static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	for (size_t i = 0; i < n; i += 3) {
		uint32_t v = (uint32_t)p[i] << 16 | (i + 1 < n ? (uint32_t)p[i + 1] << 8 : 0) |
			     (i + 2 < n ? p[i + 2] : 0);
		fputc(digits[v >> 18 & 63], f);
		fputc(digits[v >> 12 & 63], f);
		fputc(i + 1 < n ? digits[v >> 6 & 63] : '=', f);
		fputc(i + 2 < n ? digits[v & 63] : '=', f);
	}
}

void tb__embedded_free(tb__embedded *e)
{
	free(e->hashes);
	*e = (tb__embedded){ 0 };
}

/* FNV-1a over the file's bytes: which embedded image a file repeats. */
static uint64_t content_hash(const unsigned char *p, size_t n)
{
	uint64_t h = 1469598103934665603ull;
	for (size_t i = 0; i < n; i++)
		h = (h ^ p[i]) * 1099511628211ull;
	return h ^ n;
}

/* The image's number among those embedded, *fresh when it is new (its CSS
 * rule still to write); false when out of memory. */
static bool number_of(tb__embedded *e, uint64_t h, int *index, bool *fresh)
{
	*fresh = false;
	for (*index = 0; *index < e->count; ++*index)
		if (e->hashes[*index] == h)
			return true;
	if (e->count == e->capacity) {
		int cap = e->capacity ? e->capacity * 2 : 64;
		uint64_t *more = realloc(e->hashes, (size_t)cap * sizeof *more);
		if (!more)
			return false;
		e->hashes = more;
		e->capacity = cap;
	}
	e->hashes[e->count++] = h;
	*fresh = true;
	return true;
}

/* A copy of the PNG at path of at most EMBED_SIDE a side, written to tmp;
 * false when it cannot be made (the full size is embedded then). */
static bool reduced_copy(const char *path, const char *tmp)
{
	tb_image img = { 0 };
	char err[512];
	if (!tb_image_load(path, &img, err, sizeof err))
		return false;
	double scale = (double)EMBED_SIDE / (img.width > img.height ? img.width : img.height);
	int w = (int)(img.width * scale + 0.5), h = (int)(img.height * scale + 0.5);
	uint8_t *px = malloc((size_t)(w > 0 ? w : 1) * (size_t)(h > 0 ? h : 1) * 4);
	bool ok = px && w > 0 && h > 0 && tb_image_resize(img.rgba, img.width, img.height, px, w, h, "box", err, sizeof err) &&
		  tb_image_write_png(tmp, w, h, px, false, err, sizeof err);
	free(px);
	tb_image_free(&img);
	return ok;
}

bool tb__embed_png_reduced(FILE *f, tb__embedded *e, const char *path, const char *alt, const char *tmp)
{
	unsigned char head[24];
	FILE *in = fopen(path, "rb");
	size_t n = in ? fread(head, 1, sizeof head, in) : 0;
	if (in)
		fclose(in);
	unsigned w = n == sizeof head ? (unsigned)head[16] << 24 | (unsigned)head[17] << 16 | (unsigned)head[18] << 8 | head[19] : 0;
	unsigned h = n == sizeof head ? (unsigned)head[20] << 24 | (unsigned)head[21] << 16 | (unsigned)head[22] << 8 | head[23] : 0;
	if ((w <= EMBED_SIDE && h <= EMBED_SIDE) || !reduced_copy(path, tmp))
		return tb__embed_png(f, e, path, alt);
	fputs("<a class=\"full\" href=\"", f);
	tb__markup_text(f, path);
	fprintf(f, "\" title=\"%ux%u: the full-size image\">", w, h);
	bool ok = tb__embed_png(f, e, tmp, alt);
	fputs("</a>", f);
	unlink(tmp);
	return ok;
}

bool tb__embed_png(FILE *f, tb__embedded *e, const char *path, const char *alt)
{
	FILE *in = fopen(path, "rb");
	if (!in)
		return false;
	unsigned char *data = malloc(MAX_EMBED + 1);
	size_t n = data ? fread(data, 1, MAX_EMBED + 1, in) : 0;
	fclose(in);
	/* the signature, then IHDR: width and height at bytes 16 and 20 */
	bool ok = n > 24 && n <= MAX_EMBED && memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0;
	if (ok) {
		unsigned w = (unsigned)data[16] << 24 | (unsigned)data[17] << 16 | (unsigned)data[18] << 8 | data[19];
		unsigned h = (unsigned)data[20] << 24 | (unsigned)data[21] << 16 | (unsigned)data[22] << 8 | data[23];
		int index;
		bool fresh;
		ok = number_of(e, content_hash(data, n), &index, &fresh);
		if (ok && fresh) {
			fprintf(f, "<style>.im%d{background-image:url(data:image/png;base64,", index);
			base64(f, data, n);
			fputs(")}</style>", f);
		}
		if (ok) {
			fprintf(f, "<span class=\"im im%d\" role=\"img\" style=\"aspect-ratio:%u/%u\" aria-label=\"", index,
				w, h);
			tb__markup_text(f, alt);
			fputs("\"></span>", f);
		}
	}
	free(data);
	return ok;
}

bool tb__compare_images(const char *a, const char *b, const char *tmp, tb__image_diff *d, char *err, size_t errlen)
{
	tb_image ia = { 0 }, ib = { 0 };
	bool ok = tb_image_load(a, &ia, err, errlen) && tb_image_load(b, &ib, err, errlen);
	if (ok && (ia.width != ib.width || ia.height != ib.height)) {
		snprintf(err, errlen, "%dx%d against %dx%d", ia.width, ia.height, ib.width, ib.height);
		ok = false;
	}
	size_t pixels = ok ? (size_t)ia.width * (size_t)ia.height : 0;
	uint8_t *diff = ok ? malloc(pixels * 4) : NULL;
	if (ok && !diff) {
		snprintf(err, errlen, "out of memory for a %dx%d difference", ia.width, ia.height);
		ok = false;
	}
	if (ok) {
		size_t differ = 0;
		*d = (tb__image_diff){ .width = ia.width, .height = ia.height };
		for (size_t i = 0; i < pixels; i++) {
			int m = 0;
			for (int ch = 0; ch < 4; ch++)
				m = (int)fmax(m, abs(ia.rgba[i * 4 + ch] - ib.rgba[i * 4 + ch]));
			differ += m > 0;
			d->max_diff = m > d->max_diff ? m : d->max_diff;
			/* black where equal; red from 1/255, to yellow at 48/255 and more */
			uint8_t *o = diff + i * 4;
			o[0] = m ? (uint8_t)fmin(255, 160 + 12 * m) : 0;
			o[1] = (uint8_t)(m > 16 ? fmin(255, (m - 16) * 8) : 0);
			o[2] = 0;
			o[3] = 255;
		}
		d->share = pixels ? (double)differ / (double)pixels : 0;
		d->psnr_db = tb_image_psnr(ia.rgba, ib.rgba, ia.width, ia.height);
		char werr[256];
		d->image = differ && tb_image_write_png(tmp, ia.width, ia.height, diff, false, werr, sizeof werr);
	}
	free(diff);
	tb_image_free(&ia);
	tb_image_free(&ib);
	return ok;
}

int tb__mark_flagged(FILE *f, const char *path)
{
	tb_image m = { 0 };
	char err[512];
	if (!tb_image_load(path, &m, err, sizeof err))
		return -1;
	int flagged = 0;
	size_t n = (size_t)m.width * (size_t)m.height;
	for (size_t i = 0; i < n; i++) /* red (fails) or yellow (relaxed only); black passes */
		flagged += m.rgba[i * 4] > 0 || m.rgba[i * 4 + 1] > 0;
	if (flagged > 0 && flagged <= TB__MARK_MAX) {
		double radius = fmax(3, (m.width > m.height ? m.width : m.height) / 24.0);
		fprintf(f, "<svg class=\"marks\" viewBox=\"0 0 %d %d\" style=\"aspect-ratio:%d/%d\" aria-hidden=\"true\">",
			m.width, m.height, m.width, m.height);
		for (size_t i = 0; i < n; i++)
			if (m.rgba[i * 4] > 0 || m.rgba[i * 4 + 1] > 0)
				fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\"/>", (double)(i % (size_t)m.width) + 0.5,
					(double)(i / (size_t)m.width) + 0.5, radius);
		fputs("</svg>", f);
	}
	tb_image_free(&m);
	return flagged;
}

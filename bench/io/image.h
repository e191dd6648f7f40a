/* image.h - images in and out, through OpenImageIO (bench/io/image.cpp).
 *
 * One small C++ file behind a C API so the rest of texbench stays C11.
 * Pixels are RGBA8, tightly packed, straight (unassociated) alpha; row 0 of
 * the array is the first row of the file unless stated otherwise.
 *
 *   tb_image img;
 *   if (!tb_image_load("brick.tga", &img, err, sizeof err)) report(err);
 *   tb_image_write_png("out.png", img.width, img.height, img.rgba, false, err, sizeof err);
 *   tb_image_free(&img);
 *
 * Ownership: tb_image_load allocates img->rgba; tb_image_free releases it.
 */
#ifndef TB_IMAGE_H
#define TB_IMAGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tb_image {
	int width, height;
	uint8_t *rgba;
	int channels; /* in the file: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA (alpha: 2 or 4) */
} tb_image;

/* Largest side accepted on load: protects against absurd declared sizes. */
#define TB_IMAGE_MAX_SIDE 16384

/* Loads any format OpenImageIO reads (BMP, TGA, PNG, ...) as RGBA8 with
 * straight alpha (1 or 3 channel images get alpha 255, grey is expanded).
 * Fails with a message naming the file and the reason: missing, a
 * directory, empty, unreadable/corrupt, zero or over TB_IMAGE_MAX_SIDE
 * dimensions, unsupported channel count or depth. img->channels tells
 * what the file held (so callers know whether it had alpha). */
bool tb_image_load(const char *path, tb_image *img, char *err, size_t errlen);
void tb_image_free(tb_image *img);

/* Writes RGBA8 as PNG. flip_rows: write the last row first (for images whose
 * row 0 is the bottom, e.g. readbacks, so the PNG looks upright). */
bool tb_image_write_png(const char *path, int width, int height, const uint8_t *rgba, bool flip_rows, char *err,
			size_t errlen);

/* Resizes RGBA8 w x h into dst (dw x dh, allocated by the caller) with
 * OpenImageIO's ImageBufAlgo::resize and the named filter ("lanczos3",
 * "box", "gaussian", ...; see OIIO's filter list), the filter width its
 * default for that filter, the full image windows mapped onto each other.
 * Channels are filtered as given (straight alpha stays straight), results
 * clamped to 0..255. False with the reason (e.g. an unknown filter) in err;
 * never throws. */
bool tb_image_resize(const uint8_t *src, int w, int h, uint8_t *dst, int dw, int dh, const char *filter, char *err,
		     size_t errlen);

/* Loads the image module (OpenImageIO, bench/io/image.c) now, as the first
 * image call would: the runner does it before it forks, so that its
 * children share it instead of each loading it. False with why in err. */
bool tb_image_preload(char *err, size_t errlen);

/* PSNR in dB over RGB of two same-sized RGBA8 images (INFINITY when equal). */
double tb_image_psnr(const uint8_t *a, const uint8_t *b, int width, int height);

#ifdef __cplusplus
}
#endif
#endif

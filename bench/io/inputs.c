/* inputs.c - user images as textures (bench/io/inputs.h).
 *
 * What: loads a user's file (--texture, --mip-base) through OpenImageIO
 * (bench/io/image.cpp), checks the power-of-two rule when asked, flips the rows
 * to the texture convention (row 0 = t = 0 = the bottom of the picture, so
 * it appears upright) and records the input in the case's metrics.
 * Why here: every technique that takes an image needs the same checks and
 * the same messages; a bad file is the user's problem (TB_BAD_INPUT, the
 * case FAILs with the reason), never a crash or an internal error. The
 * image loader already refuses missing files, folders, empty, truncated or
 * corrupt files and absurd declared sizes before allocating pixels.
 */
#include "bench/io/inputs.h"

#include "bench/io/image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool is_pot(int n)
{
	return n > 0 && (n & (n - 1)) == 0;
}

/* inputs.h: file order (top first) to texture order, in place. */
void tb_input_flip_rows(uint8_t *px, int w, int h)
{
	size_t row = (size_t)w * 4;
	for (int y = 0; y < h / 2; y++) {
		uint8_t *a = px + (size_t)y * row, *b = px + (size_t)(h - 1 - y) * row;
		for (size_t i = 0; i < row; i++) {
			uint8_t t = a[i];
			a[i] = b[i];
			b[i] = t;
		}
	}
}

/* "input": {path, user: true[, width, height, pot]} replacing any earlier
 * entry; loaded is false when the file could not be read. */
/* The record goes to `into`: appended to an array, else under `key`
 * (replacing what was there). */
static void record(cJSON *into, const char *key, const char *path, const tb_input *in, bool loaded)
{
	if (!into)
		return;
	cJSON *o = cJSON_CreateObject();
	if (!o)
		return;
	if (cJSON_IsArray(into)) {
		cJSON_AddItemToArray(into, o);
	} else {
		cJSON_DeleteItemFromObjectCaseSensitive(into, key);
		cJSON_AddItemToObject(into, key, o);
	}
	cJSON_AddStringToObject(o, "path", path ? path : "");
	if (loaded) {
		cJSON_AddNumberToObject(o, "width", in->width);
		cJSON_AddNumberToObject(o, "height", in->height);
		cJSON_AddBoolToObject(o, "pot", in->pot);
		cJSON_AddBoolToObject(o, "alpha", in->has_alpha);
	}
	cJSON_AddBoolToObject(o, "user", true);
}

tb_result tb_input_load(const char *path, bool require_pot, tb_input *in, cJSON *metrics, char *reason,
			size_t reasonlen)
{
	return tb_input_load_as(path, require_pot, in, metrics, "input", reason, reasonlen);
}

tb_result tb_input_load_as(const char *path, bool require_pot, tb_input *in, cJSON *into, const char *key,
			   char *reason, size_t reasonlen)
{
	char err[TB_ERR_LEN];
	tb_image img;

	memset(in, 0, sizeof *in);
	if (reason && reasonlen)
		reason[0] = 0;
	if (!tb_image_load(path, &img, err, sizeof err)) {
		record(into, key, path, in, false);
		if (reason && reasonlen)
			snprintf(reason, reasonlen, "%s", err);
		return TB_BAD_INPUT;
	}
	in->width = img.width;
	in->height = img.height;
	in->pot = is_pot(img.width) && is_pot(img.height);
	in->has_alpha = img.channels == 2 || img.channels == 4;
	record(into, key, path, in, true);
	if (require_pot && !in->pot) {
		if (reason && reasonlen)
			snprintf(reason, reasonlen, "texture '%s' is %dx%d: pot=require asks for power-of-two sides",
				 path, img.width, img.height);
		tb_image_free(&img);
		memset(in, 0, sizeof *in);
		return TB_BAD_INPUT;
	}
	tb_input_flip_rows(img.rgba, img.width, img.height);
	in->rgba = img.rgba; /* ownership passes to in; tb_input_free releases it */
	return TB_OK;
}

void tb_input_free(tb_input *in)
{
	if (!in)
		return;
	tb_image img = { .width = in->width, .height = in->height, .rgba = in->rgba };
	tb_image_free(&img);
	memset(in, 0, sizeof *in);
}

/* golden.c - `texbench golden`: the reference images checked against, or
 * written to, golden/<technique>/<case>.png. */
#include "bench/run/harness_impl.h"

#include <stdio.h>
#include <stdlib.h>

#include "bench/io/io.h"

/* --- goldens ------------------------------------------------------------------- */

int tb_golden(const tb_case_list *list, const char *golden_dir, bool update, int w, int h)
{
	int bad = 0, written = 0, same = 0;
	char err[TB_ERR_LEN];
	for (int i = 0; i < list->count; i++) {
		const tb_case *c = &list->items[i];
		char dir[512], path[TB_PATH_LEN];
		snprintf(dir, sizeof dir, "%s/%s", golden_dir, c->tech->name);
		snprintf(path, sizeof path, "%s/%s.png", dir, c->name);
		uint8_t *px = tb_case_reference(c, w, h, err, sizeof err);
		if (!px) {
			fprintf(stderr, "golden: %s\n", err);
			bad++;
			continue;
		}
		if (update) {
			if (tb_make_dirs(dir) && tb_image_write_png(path, w, h, px, true, err, sizeof err)) {
				written++;
			} else {
				fprintf(stderr, "golden: cannot write '%s': %s\n", path, err);
				bad++;
			}
			free(px);
			continue;
		}
		tb_image gold = { 0 };
		if (!tb_image_load(path, &gold, err, sizeof err)) {
			fprintf(stderr, "golden: %s (run `texbench golden --update` after checking the reference)\n", err);
			bad++;
		} else if (gold.width != w || gold.height != h) {
			fprintf(stderr, "golden: '%s' is %dx%d, the reference is %dx%d\n", path, gold.width, gold.height, w,
				h);
			bad++;
		} else {
			/* Goldens are stored upright (row 0 = top); the reference's row 0 is the bottom. */
			int diff = 0, maxd = 0;
			for (int y = 0; y < h; y++)
				for (int x = 0; x < w * 4; x++) {
					int a = px[(size_t)y * (size_t)w * 4 + (size_t)x];
					int b = gold.rgba[(size_t)(h - 1 - y) * (size_t)w * 4 + (size_t)x];
					int d = abs(a - b);
					maxd = d > maxd ? d : maxd;
					diff += d > 1;
				}
			if (diff) {
				fprintf(stderr, "golden: %s: %d channel values differ by more than 1 (max %d) from '%s'\n",
					c->name, diff, maxd, path);
				bad++;
			} else {
				same++;
			}
		}
		tb_image_free(&gold);
		free(px);
	}
	if (update)
		printf("golden: wrote %d reference images to %s, %d failed\n", written, golden_dir, bad);
	else
		printf("golden: %d of %d cases match their golden images\n", same, list->count);
	return bad ? 1 : 0;
}

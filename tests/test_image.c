/* test_image.c - bench/io/image.cpp on files this test writes itself.
 *
 * Standalone: writes BMP and TGA files by hand (little-endian headers, raw
 * and RLE, both TGA origins) and a PNG through tb_image_write_png into a
 * mkdtemp folder, checks that each loads back with exact RGBA8 values,
 * straight alpha and the file's channel count, then checks every error
 * path's message (file name plus a keyword): missing, directory, empty,
 * truncated, wrong magic, zero and oversized dimensions, a bogus bit depth. Prints each failed check, keeps
 * going, ends with "N checks, M failed" and exits 1 if any failed.
 */
#include "check.h"
#include "bench/io/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <sys/stat.h>

static char dir[64];
static char created[64][128];
static int ncreated;

/* A call that must succeed; its message is shown when it does not. */
#define CHECK_OK(what, ok, err) CHECK((ok), "%s: %s", (what), (err))
/* The message names the file and contains the keyword. */
#define CHECK_MSG(what, err, name, keyword)                                                                            \
	CHECK(strstr((err), (name)) && strstr((err), (keyword)),                                                       \
	      "%s: expected a message with '%s' and '%s', got \"%s\"", (what), (name), (keyword), (err))

/* Path of a new file in the test folder, remembered for cleanup. */
static const char *path_of(const char *name)
{
	char *p = created[ncreated < 63 ? ncreated++ : 63];

	snprintf(p, sizeof created[0], "%s/%s", dir, name);
	return p;
}

static bool write_file(const char *path, const void *data, size_t len)
{
	FILE *f = fopen(path, "wb");
	bool ok;

	if (!f)
		return false;
	ok = fwrite(data, 1, len, f) == len;
	return fclose(f) == 0 && ok;
}

static void put16(uint8_t *p, unsigned v)
{
	p[0] = (uint8_t)(v & 0xff);
	p[1] = (uint8_t)(v >> 8);
}

static void put32(uint8_t *p, uint32_t v)
{
	put16(p, v & 0xffff);
	put16(p + 2, v >> 16);
}

/* The 3x2 test image, rows top first; pixel (2,0) has alpha 0 and a colour. */
#define W 3
#define H 2
static const uint8_t ref[W * H * 4] = {
	255, 0,	  0,   255, 0,	 255, 0,   128, 10,  20,  30,  0,
	1,   2,	  3,   4,   200, 100, 50,  255, 255, 255, 255, 255,
};

static bool same_pixels(const tb_image *img, const uint8_t *expect, int w, int h, bool ignore_alpha)
{
	if (img->width != w || img->height != h || !img->rgba)
		return false;
	for (int i = 0; i < w * h * 4; i++) {
		if (ignore_alpha && i % 4 == 3) {
			if (img->rgba[i] != 255)
				return false;
			continue;
		}
		if (img->rgba[i] != expect[i]) {
			printf("  pixel %d channel %d: expected %u, got %u\n", i / 4, i % 4, expect[i], img->rgba[i]);
			return false;
		}
	}
	return true;
}

/* 24-bit BMP: BGR, rows bottom first, each padded to 4 bytes. */
static bool write_bmp24(const char *path, const uint8_t *rgba, int w, int h, int bitcount)
{
	int stride = (w * 3 + 3) & ~3;
	size_t size = 54 + (size_t)stride * h;
	uint8_t *b = calloc(1, size);
	bool ok;

	if (!b)
		return false;
	b[0] = 'B';
	b[1] = 'M';
	put32(b + 2, (uint32_t)size);
	put32(b + 10, 54);
	put32(b + 14, 40);
	put32(b + 18, (uint32_t)w);
	put32(b + 22, (uint32_t)h);
	put16(b + 26, 1);
	put16(b + 28, (unsigned)bitcount);
	put32(b + 30, 0); /* BI_RGB */
	put32(b + 34, (uint32_t)(stride * h));
	put32(b + 38, 2835);
	put32(b + 42, 2835);
	for (int y = 0; y < h; y++) {
		const uint8_t *src = rgba + (size_t)(h - 1 - y) * w * 4;
		uint8_t *dst = b + 54 + (size_t)y * stride;
		for (int x = 0; x < w; x++) {
			dst[x * 3 + 0] = src[x * 4 + 2];
			dst[x * 3 + 1] = src[x * 4 + 1];
			dst[x * 3 + 2] = src[x * 4 + 0];
		}
	}
	ok = write_file(path, b, size);
	free(b);
	return ok;
}

static void tga_header(uint8_t *h, int type, int w, int hgt, int bpp, int descriptor)
{
	memset(h, 0, 18);
	h[2] = (uint8_t)type;
	put16(h + 12, (unsigned)w);
	put16(h + 14, (unsigned)hgt);
	h[16] = (uint8_t)bpp;
	h[17] = (uint8_t)descriptor;
}

/* One pixel in TGA order: BGR (24), BGRA (32), grey (8) or grey + alpha
 * (16, written as a type 3 grey image here, not as 5-5-5 colour). */
static size_t tga_pixel(uint8_t *dst, const uint8_t *px, int bpp)
{
	if (bpp == 8 || bpp == 16) {
		dst[0] = px[0];
		if (bpp == 16)
			dst[1] = px[3];
		return (size_t)bpp / 8;
	}
	dst[0] = px[2];
	dst[1] = px[1];
	dst[2] = px[0];
	if (bpp == 32)
		dst[3] = px[3];
	return (size_t)bpp / 8;
}

/* TGA image type 2 (or 3 for grey, bpp 8 or 16) / 10 (or 11: RLE), top_left picks the
 * origin bit and the row order. RLE packets never cross a row. */
static bool write_tga(const char *path, const uint8_t *rgba, int w, int h, int bpp, bool top_left, bool rle)
{
	size_t cap = 18 + (size_t)w * h * (bpp / 8 + 1) + 26;
	uint8_t *b = malloc(cap), *p;
	int alpha_bits = bpp == 32 || bpp == 16 ? 8 : 0;
	bool ok;

	if (!b)
		return false;
	tga_header(b, (rle ? 8 : 0) + (bpp <= 16 ? 3 : 2), w, h, bpp, alpha_bits | (top_left ? 0x20 : 0));
	p = b + 18;
	for (int y = 0; y < h; y++) {
		const uint8_t *row = rgba + (size_t)(top_left ? y : h - 1 - y) * w * 4;
		int x = 0;
		while (x < w) {
			if (!rle) {
				p += tga_pixel(p, row + x * 4, bpp);
				x++;
				continue;
			}
			int run = 1;
			while (x + run < w && run < 128 && !memcmp(row + x * 4, row + (x + run) * 4, 4))
				run++;
			if (run >= 2) {
				*p++ = (uint8_t)(0x80 | (run - 1));
				p += tga_pixel(p, row + x * 4, bpp);
				x += run;
				continue;
			}
			int raw = 1;
			while (x + raw < w && raw < 128 &&
			       (x + raw + 1 >= w || memcmp(row + (x + raw) * 4, row + (x + raw + 1) * 4, 4)))
				raw++;
			*p++ = (uint8_t)(raw - 1);
			for (int i = 0; i < raw; i++)
				p += tga_pixel(p, row + (x + i) * 4, bpp);
			x += raw;
		}
	}
	ok = write_file(path, b, (size_t)(p - b));
	free(b);
	return ok;
}

static void test_bmp24(void)
{
	const char *p = path_of("rgb24.bmp");
	char err[512];
	tb_image img;

	CHECK(write_bmp24(p, ref, W, H, 24), "bmp24 written");
	snprintf(err, sizeof err, "a stale message");
	CHECK_OK("bmp24 loads", tb_image_load(p, &img, err, sizeof err), err);
	CHECK(err[0] == 0, "bmp24 success clears err (it held '%s')", err);
	CHECK_INT("bmp24 width", W, img.width);
	CHECK_INT("bmp24 height", H, img.height);
	CHECK(same_pixels(&img, ref, W, H, true), "bmp24 pixels, alpha 255");
	CHECK_INT("bmp24 channels in the file", 3, img.channels);
	tb_image_free(&img);
	CHECK(img.rgba == NULL && img.width == 0, "free clears the pointer");
	tb_image_free(&img);
}

static void test_tga(const char *name, int bpp, bool top_left, bool rle)
{
	const char *p = path_of(name);
	char what[128], err[512];
	tb_image img;

	snprintf(what, sizeof what, "%s written", name);
	CHECK(write_tga(p, ref, W, H, bpp, top_left, rle), "%s", what);
	snprintf(what, sizeof what, "%s loads", name);
	CHECK_OK(what, tb_image_load(p, &img, err, sizeof err), err);
	snprintf(what, sizeof what, "%s pixels (top row first%s)", name, bpp == 32 ? ", straight alpha" : "");
	CHECK(same_pixels(&img, ref, W, H, bpp != 32), "%s", what);
	snprintf(what, sizeof what, "%s channels in the file", name);
	CHECK_INT(what, bpp / 8, img.channels);
	tb_image_free(&img);
}

/* A larger RLE image with long runs, both origins, against each other. */
static void test_tga_origins(void)
{
	enum { RW = 40, RH = 5 };
	static uint8_t px[RW * RH * 4];
	const char *top = path_of("rle_top.tga"), *bottom = path_of("rle_bottom.tga");
	char err[512];
	tb_image a = { 0 }, b = { 0 };

	for (int y = 0; y < RH; y++)
		for (int x = 0; x < RW; x++) {
			uint8_t *q = px + (y * RW + x) * 4;
			q[0] = (uint8_t)(y * 50);
			q[1] = (uint8_t)(x < 20 ? 7 : x * 3);
			q[2] = (uint8_t)(x / 10);
			q[3] = (uint8_t)(x % 3 ? 255 : 0);
		}
	CHECK(write_tga(top, px, RW, RH, 32, true, true), "rle top-left written");
	CHECK(write_tga(bottom, px, RW, RH, 32, false, true), "rle bottom-left written");
	CHECK_OK("rle top-left loads", tb_image_load(top, &a, err, sizeof err), err);
	CHECK_OK("rle bottom-left loads", tb_image_load(bottom, &b, err, sizeof err), err);
	CHECK(same_pixels(&a, px, RW, RH, false), "rle top-left pixels");
	CHECK(same_pixels(&b, px, RW, RH, false), "rle bottom-left pixels");
	CHECK(a.rgba && b.rgba && !memcmp(a.rgba, b.rgba, RW * 4) && !memcmp(a.rgba, px, RW * 4),
	      "both origins give the same top row");
	tb_image_free(&a);
	tb_image_free(&b);
}

/* 8-bit grey TGA (type 3): grey expands to RGB, alpha 255. */
static void test_grey(void)
{
	uint8_t grey[W * H * 4], expect[W * H * 4];
	const char *p = path_of("grey.tga");
	char err[512];
	tb_image img;

	for (int i = 0; i < W * H; i++) {
		grey[i * 4] = (uint8_t)(i * 40 + 5);
		expect[i * 4 + 0] = expect[i * 4 + 1] = expect[i * 4 + 2] = grey[i * 4];
		expect[i * 4 + 3] = 255;
	}
	CHECK(write_tga(p, grey, W, H, 8, true, false), "grey tga written");
	CHECK_OK("grey tga loads", tb_image_load(p, &img, err, sizeof err), err);
	CHECK(same_pixels(&img, expect, W, H, false), "grey tga expanded to RGB");
	CHECK_INT("grey tga channels in the file", 1, img.channels);
	tb_image_free(&img);

	/* grey + alpha: the alpha-0 pixel keeps its grey */
	for (int i = 0; i < W * H; i++)
		grey[i * 4 + 3] = expect[i * 4 + 3] = (uint8_t)(i == 2 ? 0 : i * 50);
	p = path_of("grey_alpha.tga");
	CHECK(write_tga(p, grey, W, H, 16, false, false), "grey+alpha tga written");
	CHECK_OK("grey+alpha tga loads", tb_image_load(p, &img, err, sizeof err), err);
	CHECK(same_pixels(&img, expect, W, H, false), "grey+alpha tga expanded, straight alpha");
	CHECK_INT("grey+alpha tga channels in the file", 2, img.channels);
	tb_image_free(&img);
}

static void test_png(void)
{
	const char *p = path_of("out.png"), *pf = path_of("flipped.png");
	uint8_t flipped[W * H * 4];
	char err[512];
	tb_image img;

	CHECK_OK("png written", tb_image_write_png(p, W, H, ref, false, err, sizeof err), err);
	CHECK_OK("png loads", tb_image_load(p, &img, err, sizeof err), err);
	CHECK(same_pixels(&img, ref, W, H, false), "png pixels, straight alpha");
	CHECK_INT("png channels in the file", 4, img.channels);
	CHECK(img.rgba && img.rgba[8] == 10 && img.rgba[9] == 20 && img.rgba[10] == 30 && img.rgba[11] == 0,
	      "png alpha-0 pixel keeps its colour");
	tb_image_free(&img);

	memcpy(flipped, ref + W * 4, W * 4);
	memcpy(flipped + W * 4, ref, W * 4);
	CHECK_OK("flipped png written", tb_image_write_png(pf, W, H, ref, true, err, sizeof err), err);
	CHECK_OK("flipped png loads", tb_image_load(pf, &img, err, sizeof err), err);
	CHECK(same_pixels(&img, flipped, W, H, false), "flipped png: last row first");
	tb_image_free(&img);

	CHECK(!tb_image_write_png(pf, 0, 0, ref, false, err, sizeof err), "png write of a 0x0 image fails");
	CHECK_MSG("png write 0x0 message", err, "flipped.png", "invalid");
	char bad[160];
	snprintf(bad, sizeof bad, "%s/no/such/dir/x.png", dir);
	CHECK(!tb_image_write_png(bad, W, H, ref, false, err, sizeof err), "png write into a missing folder fails");
	CHECK_MSG("png write missing folder message", err, "x.png", "cannot write");
}

static void test_psnr(void)
{
	uint8_t b[W * H * 4];

	memcpy(b, ref, sizeof b);
	CHECK(isinf(tb_image_psnr(ref, b, W, H)), "psnr identical is infinite");
	b[3] = 0; /* alpha is not counted */
	CHECK(isinf(tb_image_psnr(ref, b, W, H)), "psnr ignores alpha");
	b[4] = 10; /* green 0 -> 10: MSE 100 / 18 */
	CHECK_NEAR("psnr one channel off by 10", 10.0 * log10(65025.0 * 18.0 / 100.0), tb_image_psnr(ref, b, W, H),
		   1e-9);
	CHECK(isnan(tb_image_psnr(NULL, b, W, H)), "psnr of NULL is NaN");
}

/* Loading fails, leaves an empty image, and the message has name and keyword. */
static void expect_fail(const char *what, const char *path, const char *name, const char *keyword)
{
	char err[512], label[160];
	tb_image img = { 7, 7, (uint8_t *)&img, 7 };

	snprintf(label, sizeof label, "%s fails", what);
	if (!CHECK(!tb_image_load(path, &img, err, sizeof err), "%s", label)) {
		tb_image_free(&img);
		return;
	}
	snprintf(label, sizeof label, "%s leaves an empty image", what);
	CHECK(img.rgba == NULL && img.width == 0 && img.height == 0 && img.channels == 0, "%s", label);
	snprintf(label, sizeof label, "%s message", what);
	CHECK_MSG(label, err, name, keyword);
}

static void test_errors(void)
{
	uint8_t hdr[18 + 64 * 64 * 4], junk[256];
	const char *p;
	char err[512];
	tb_image img;
	unsigned seed = 12345;

	expect_fail("missing file", path_of("missing.tga"), "missing.tga", "not found");

	p = path_of("subdir");
	CHECK(mkdir(p, 0700) == 0, "subdir created");
	expect_fail("directory", p, "subdir", "is a directory");

	p = path_of("empty.png");
	CHECK(write_file(p, "", 0), "empty file written");
	expect_fail("empty file", p, "empty.png", "empty file");

	tga_header(hdr, 2, 64, 64, 32, 8);
	p = path_of("header_only.tga");
	CHECK(write_file(p, hdr, 18), "header-only tga written");
	expect_fail("header-only tga", p, "header_only.tga", "cannot read");

	memset(hdr + 18, 0x55, 64 * 64 * 4);
	p = path_of("half.tga");
	CHECK(write_file(p, hdr, 18 + 64 * 64 * 2), "half tga written");
	expect_fail("half-pixel-data tga", p, "half.tga", "cannot read");

	tga_header(hdr, 10, 64, 64, 32, 8);
	hdr[18] = 0xff; /* a run of 128 pixels, then nothing */
	p = path_of("half_rle.tga");
	CHECK(write_file(p, hdr, 18 + 1 + 4), "truncated rle tga written");
	expect_fail("truncated rle tga", p, "half_rle.tga", "cannot read");

	for (size_t i = 0; i < sizeof junk; i++) {
		seed = seed * 1103515245u + 12345u;
		junk[i] = (uint8_t)(seed >> 16);
	}
	junk[0] = 'X'; /* no accidental magic */
	const char *junk_png = p = path_of("junk.png");
	CHECK(write_file(p, junk, sizeof junk), "junk png written");
	expect_fail("random bytes named .png", p, "junk.png", "cannot read");
	p = path_of("junk.bmp");
	CHECK(write_file(p, junk, sizeof junk), "junk bmp written");
	expect_fail("random bytes named .bmp", p, "junk.bmp", "cannot read");
	/* One err through two failing loads: the second message replaces the first. */
	tb_image_load(junk_png, &img, err, sizeof err);
	tb_image_load(p, &img, err, sizeof err);
	CHECK(strstr(err, "junk.png") == NULL && strstr(err, "junk.bmp") != NULL,
	      "errors do not accumulate across calls: '%s'", err);

	tga_header(hdr, 2, 0, 4, 32, 8);
	p = path_of("zero.tga");
	CHECK(write_file(p, hdr, 18 + 64), "zero-width tga written");
	expect_fail("zero-width tga", p, "zero.tga", "zero dimensions");

	tga_header(hdr, 2, 65535, 65535, 32, 8);
	p = path_of("big.tga");
	CHECK(write_file(p, hdr, 18 + 1024), "65535x65535 tga written");
	struct timespec t0, t1;
	clock_gettime(CLOCK_MONOTONIC, &t0);
	expect_fail("65535x65535 tga", p, "big.tga", "declared size 65535x65535 exceeds the maximum 16384x16384");
	clock_gettime(CLOCK_MONOTONIC, &t1);
	double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
	CHECK_NEAR("65535x65535 tga fails fast (seconds)", 0.0, secs, 0.5);

	tga_header(hdr, 2, TB_IMAGE_MAX_SIDE + 1, 1, 32, 8);
	p = path_of("wide.tga");
	CHECK(write_file(p, hdr, 18 + 64), "16385x1 tga written");
	expect_fail("16385x1 tga", p, "wide.tga", "exceeds");

	tga_header(hdr, 2, TB_IMAGE_MAX_SIDE, 1, 32, 8);
	p = path_of("maxside.tga");
	CHECK(write_file(p, hdr, 18 + 64), "16384x1 tga written");
	expect_fail("16384x1 truncated tga (within the limit)", p, "maxside.tga", "cannot read");

	p = path_of("bits7.bmp");
	CHECK(write_bmp24(p, ref, W, H, 7), "7-bit bmp written");
	expect_fail("bmp with 7 bits per pixel", p, "bits7.bmp", "cannot read");

}

static void cleanup(void)
{
	for (int i = ncreated - 1; i >= 0; i--) {
		struct stat st;
		if (stat(created[i], &st) != 0)
			continue;
		if (S_ISDIR(st.st_mode))
			rmdir(created[i]);
		else
			unlink(created[i]);
	}
	rmdir(dir);
}

int main(void)
{
	snprintf(dir, sizeof dir, "/tmp/tb_test_image_XXXXXX");
	if (!mkdtemp(dir)) {
		perror("mkdtemp");
		return 1;
	}
	test_bmp24();
	test_tga("rgb24.tga", 24, true, false);
	test_tga("rgba32_top.tga", 32, true, false);
	test_tga("rgba32_bottom.tga", 32, false, false);
	test_tga("rgba32_rle.tga", 32, false, true);
	test_tga_origins();
	test_grey();
	test_png();
	test_psnr();
	test_errors();
	cleanup();
	return check_summary();
}

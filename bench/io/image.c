/* image.c - bench/io/image.h: loading, writing and resizing go through
 * OpenImageIO in the module libtb_oiio.so (bench/io/image.cpp), opened on
 * the first call (or tb_image_preload): a process that reads or writes no
 * image never pays for OpenImageIO's 260 libraries (0.3 s of start-up
 * here). The module's path is the build's (TB_OIIO_MODULE), else the one
 * beside the running program. */
#include "bench/io/image.h"

#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef bool (*load_fn)(const char *, tb_image *, char *, size_t);
typedef bool (*write_fn)(const char *, int, int, const uint8_t *, bool, char *, size_t);
typedef bool (*resize_fn)(const uint8_t *, int, int, uint8_t *, int, int, const char *, char *, size_t);

static struct {
	pthread_once_t once;
	load_fn load;
	write_fn write_png;
	resize_fn resize;
	char error[640];
} oiio = { .once = PTHREAD_ONCE_INIT };

static void *open_module(void)
{
	void *h = dlopen(TB_OIIO_MODULE, RTLD_NOW | RTLD_LOCAL);
	if (h)
		return h;
	snprintf(oiio.error, sizeof oiio.error, "%s", dlerror());
	char exe[1024];
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 32);
	if (n > 0) { /* beside the program: a build folder moved elsewhere */
		exe[n] = 0;
		char *slash = strrchr(exe, '/');
		if (slash) {
			strcpy(slash + 1, "libtb_oiio.so");
			h = dlopen(exe, RTLD_NOW | RTLD_LOCAL);
		}
	}
	return h;
}

static void load_module(void)
{
	void *h = open_module();
	if (!h)
		return;
	oiio.load = (load_fn)dlsym(h, "tb__oiio_load");
	oiio.write_png = (write_fn)dlsym(h, "tb__oiio_write_png");
	oiio.resize = (resize_fn)dlsym(h, "tb__oiio_resize");
	if (!oiio.load || !oiio.write_png || !oiio.resize) {
		snprintf(oiio.error, sizeof oiio.error, "'%s' lacks texbench's image functions", TB_OIIO_MODULE);
		oiio.load = NULL;
	}
}

static bool module(char *err, size_t errlen)
{
	pthread_once(&oiio.once, load_module);
	if (oiio.load)
		return true;
	if (err && errlen)
		snprintf(err, errlen, "images cannot be read or written: the image module (OpenImageIO) does not "
				      "load: %s", oiio.error);
	return false;
}

bool tb_image_preload(char *err, size_t errlen)
{
	return module(err, errlen);
}

bool tb_image_load(const char *path, tb_image *img, char *err, size_t errlen)
{
	if (img)
		*img = (tb_image){ 0 };
	return module(err, errlen) && oiio.load(path, img, err, errlen);
}

bool tb_image_write_png(const char *path, int width, int height, const uint8_t *rgba, bool flip_rows, char *err,
			size_t errlen)
{
	return module(err, errlen) && oiio.write_png(path, width, height, rgba, flip_rows, err, errlen);
}

bool tb_image_resize(const uint8_t *src, int w, int h, uint8_t *dst, int dw, int dh, const char *filter, char *err,
		     size_t errlen)
{
	return module(err, errlen) && oiio.resize(src, w, h, dst, dw, dh, filter, err, errlen);
}

void tb_image_free(tb_image *img)
{
	if (!img)
		return;
	free(img->rgba);
	img->rgba = NULL;
	img->width = img->height = img->channels = 0;
}

double tb_image_psnr(const uint8_t *a, const uint8_t *b, int width, int height)
{
	if (!a || !b || width <= 0 || height <= 0)
		return NAN;
	size_t count = (size_t)width * (size_t)height;
	double sum = 0.0;
	for (size_t i = 0; i < count; i++) {
		for (int c = 0; c < 3; c++) {
			double d = (double)a[i * 4 + c] - (double)b[i * 4 + c];
			sum += d * d;
		}
	}
	if (sum == 0.0)
		return INFINITY;
	double mse = sum / (double)(count * 3);
	return 10.0 * log10(255.0 * 255.0 / mse);
}

/* image.cpp - images in and out through OpenImageIO 2.4 (bench/io/image.h):
 * the module libtb_oiio.so, which bench/io/image.c loads on first use (its
 * 260 libraries cost a process 0.3 s to start; `texbench --help`, list,
 * compare and the runner's usage errors need none of them).
 *
 * The only C++ in texbench: OpenImageIO has no C API, so this file wraps it
 * behind extern "C" functions (tb__oiio_*) that never throw. Loading checks the file with
 * stat() first (missing, directory, empty), then the declared spec (zero or
 * oversized dimensions, volumes, channel counts other than 1..4) before any
 * pixel memory is allocated, so a corrupt header cannot ask for gigabytes.
 * Pixels are read as UINT8 straight into the RGBA8 array (pixel stride 4)
 * and expanded in place: grey to RGB, missing alpha to 255. Alpha stays
 * straight because both reader and writer get oiio:UnassociatedAlpha = 1.
 * Every failure clears OpenImageIO's error state (per object and global) so
 * messages never pile up across calls. tb_image_resize wraps the caller's
 * pixels in an ImageBuf (no copy) and runs ImageBufAlgo::resize.
 */
#include "bench/io/image.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include <sys/stat.h>

static void set_err(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void set_err(char *err, size_t errlen, const char *fmt, ...)
{
	va_list ap;

	if (!err || errlen == 0)
		return;
	va_start(ap, fmt);
	vsnprintf(err, errlen, fmt, ap);
	va_end(ap);
}

/* One line from an OpenImageIO message: newlines become "; ", no trailing
 * blanks, and a fallback when the library said nothing. */
static std::string one_line(const std::string &msg)
{
	std::string out;
	bool sep = false;

	for (char c : msg) {
		if (c == '\n' || c == '\r') {
			sep = !out.empty();
			continue;
		}
		if (sep)
			out += "; ";
		sep = false;
		out += c;
	}
	while (!out.empty() && (out.back() == ' ' || out.back() == '\t'))
		out.pop_back();
	return out.empty() ? std::string("unknown error") : out;
}

/* The pending error of an input or output object, else the global one;
 * both are cleared. */
template <typename T> static std::string take_error(const T *obj)
{
	std::string msg;

	if (obj)
		msg = obj->geterror();
	std::string global = OIIO::geterror();
	if (msg.empty())
		msg = global;
	return one_line(msg);
}

/* stat() checks that give clearer reasons than the image library would. */
static bool check_file(const char *path, char *err, size_t errlen)
{
	struct stat st;

	if (stat(path, &st) != 0) {
		if (errno == ENOENT || errno == ENOTDIR)
			set_err(err, errlen, "image '%s': not found", path);
		else
			set_err(err, errlen, "image '%s': cannot access: %s", path, strerror(errno));
		return false;
	}
	if (S_ISDIR(st.st_mode)) {
		set_err(err, errlen, "image '%s': is a directory, expected an image file", path);
		return false;
	}
	if (!S_ISREG(st.st_mode)) {
		set_err(err, errlen, "image '%s': not a regular file", path);
		return false;
	}
	if (st.st_size == 0) {
		set_err(err, errlen, "image '%s': empty file", path);
		return false;
	}
	return true;
}

static bool check_spec(const char *path, const OIIO::ImageSpec &spec, char *err, size_t errlen)
{
	if (spec.width <= 0 || spec.height <= 0) {
		set_err(err, errlen, "image '%s': zero dimensions %dx%d", path, spec.width, spec.height);
		return false;
	}
	if (spec.width > TB_IMAGE_MAX_SIDE || spec.height > TB_IMAGE_MAX_SIDE) {
		set_err(err, errlen, "image '%s': declared size %dx%d exceeds the maximum %dx%d", path, spec.width,
			spec.height, TB_IMAGE_MAX_SIDE, TB_IMAGE_MAX_SIDE);
		return false;
	}
	if (spec.depth != 1) {
		set_err(err, errlen, "image '%s': volume image (depth %d) unsupported, expected a 2D image", path,
			spec.depth);
		return false;
	}
	if (spec.nchannels < 1 || spec.nchannels > 4) {
		set_err(err, errlen, "image '%s': unsupported channel count %d, expected 1 to 4", path,
			spec.nchannels);
		return false;
	}
	return true;
}

/* Channels 0..nch-1 are in bytes 0..nch-1 of each 4-byte pixel. */
static void expand_to_rgba(uint8_t *px, size_t count, int nch)
{
	for (size_t i = 0; i < count; i++, px += 4) {
		switch (nch) {
		case 1:
			px[1] = px[2] = px[0];
			px[3] = 255;
			break;
		case 2:
			px[3] = px[1];
			px[1] = px[2] = px[0];
			break;
		case 3:
			px[3] = 255;
			break;
		default:
			break;
		}
	}
}

static bool load(const char *path, tb_image *img, char *err, size_t errlen)
{
	OIIO::ImageSpec config;
	config.attribute("oiio:UnassociatedAlpha", 1);

	auto in = OIIO::ImageInput::open(path, &config);
	if (!in) {
		std::string msg = take_error<OIIO::ImageInput>(nullptr);
		set_err(err, errlen, "image '%s': cannot read: %s", path, msg.c_str());
		return false;
	}
	const OIIO::ImageSpec spec = in->spec();
	if (!check_spec(path, spec, err, errlen)) {
		in->close();
		take_error(in.get());
		return false;
	}

	size_t count = (size_t)spec.width * (size_t)spec.height;
	uint8_t *rgba = (uint8_t *)calloc(count, 4);
	if (!rgba) {
		set_err(err, errlen, "image '%s': out of memory for %dx%d pixels", path, spec.width, spec.height);
		in->close();
		return false;
	}
	bool ok = in->read_image(in->current_subimage(), in->current_miplevel(), 0, spec.nchannels,
				 OIIO::TypeDesc::UINT8, rgba, 4, (OIIO::stride_t)spec.width * 4);
	if (ok && in->has_error())
		ok = false;
	if (!ok) {
		std::string msg = take_error(in.get());
		set_err(err, errlen, "image '%s': cannot read: %s", path, msg.c_str());
		in->close();
		take_error(in.get());
		free(rgba);
		return false;
	}
	in->close();
	take_error(in.get());

	expand_to_rgba(rgba, count, spec.nchannels);
	img->width = spec.width;
	img->height = spec.height;
	img->rgba = rgba;
	img->channels = spec.nchannels;
	return true;
}

extern "C" bool tb__oiio_load(const char *path, tb_image *img, char *err, size_t errlen)
{
	set_err(err, errlen, "%s", "");
	if (!img) {
		set_err(err, errlen, "image '%s': no output image given", path ? path : "(null)");
		return false;
	}
	img->width = img->height = img->channels = 0;
	img->rgba = nullptr;
	if (!path || !*path) {
		set_err(err, errlen, "image '': no file name given");
		return false;
	}
	if (!check_file(path, err, errlen))
		return false;
	try {
		return load(path, img, err, errlen);
	} catch (const std::exception &e) {
		set_err(err, errlen, "image '%s': cannot read: %s", path, e.what());
	} catch (...) {
		set_err(err, errlen, "image '%s': cannot read: unknown exception", path);
	}
	try {
		OIIO::geterror();
	} catch (...) {
	}
	free(img->rgba);
	img->rgba = nullptr;
	img->width = img->height = img->channels = 0;
	return false;
}

static bool write_png(const char *path, int width, int height, const uint8_t *rgba, bool flip_rows, char *err,
		      size_t errlen)
{
	auto out = OIIO::ImageOutput::create("png");
	if (!out) {
		std::string msg = take_error<OIIO::ImageOutput>(nullptr);
		set_err(err, errlen, "image '%s': no PNG writer: %s", path, msg.c_str());
		return false;
	}
	OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
	spec.attribute("oiio:UnassociatedAlpha", 1);
	if (!out->open(path, spec)) {
		std::string msg = take_error(out.get());
		set_err(err, errlen, "image '%s': cannot write: %s", path, msg.c_str());
		return false;
	}
	OIIO::stride_t row = (OIIO::stride_t)width * 4;
	const uint8_t *first = flip_rows ? rgba + (size_t)(height - 1) * (size_t)row : rgba;
	bool ok = out->write_image(OIIO::TypeDesc::UINT8, first, 4, flip_rows ? -row : row);
	ok = out->close() && ok;
	if (!ok || out->has_error()) {
		std::string msg = take_error(out.get());
		set_err(err, errlen, "image '%s': cannot write: %s", path, msg.c_str());
		return false;
	}
	return true;
}

extern "C" bool tb__oiio_write_png(const char *path, int width, int height, const uint8_t *rgba, bool flip_rows,
				  char *err, size_t errlen)
{
	set_err(err, errlen, "%s", "");
	if (!path || !*path) {
		set_err(err, errlen, "image '': no file name given");
		return false;
	}
	if (width <= 0 || height <= 0 || !rgba) {
		set_err(err, errlen, "image '%s': cannot write: invalid image %dx%d%s", path, width, height,
			rgba ? "" : " without pixels");
		return false;
	}
	try {
		return write_png(path, width, height, rgba, flip_rows, err, errlen);
	} catch (const std::exception &e) {
		set_err(err, errlen, "image '%s': cannot write: %s", path, e.what());
	} catch (...) {
		set_err(err, errlen, "image '%s': cannot write: unknown exception", path);
	}
	try {
		OIIO::geterror();
	} catch (...) {
	}
	return false;
}

static bool resize(const uint8_t *src, int w, int h, uint8_t *dst, int dw, int dh, const char *filter, char *err,
		   size_t errlen)
{
	OIIO::ImageSpec sspec(w, h, 4, OIIO::TypeDesc::UINT8);
	sspec.attribute("oiio:UnassociatedAlpha", 1);
	OIIO::ImageBuf in(sspec, const_cast<uint8_t *>(src));
	OIIO::ImageSpec dspec(dw, dh, 4, OIIO::TypeDesc::UINT8);
	dspec.attribute("oiio:UnassociatedAlpha", 1);
	OIIO::ImageBuf out(dspec);
	if (!OIIO::ImageBufAlgo::resize(out, in, filter, 0.0f)) {
		std::string msg = one_line(out.geterror());
		OIIO::geterror();
		set_err(err, errlen, "resize %dx%d to %dx%d with '%s': %s", w, h, dw, dh, filter, msg.c_str());
		return false;
	}
	if (!out.get_pixels(OIIO::ROI(0, dw, 0, dh, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, dst)) {
		std::string msg = one_line(out.geterror());
		OIIO::geterror();
		set_err(err, errlen, "resize %dx%d to %dx%d with '%s': %s", w, h, dw, dh, filter, msg.c_str());
		return false;
	}
	return true;
}

extern "C" bool tb__oiio_resize(const uint8_t *src, int w, int h, uint8_t *dst, int dw, int dh, const char *filter,
			       char *err, size_t errlen)
{
	set_err(err, errlen, "%s", "");
	if (!src || !dst || w <= 0 || h <= 0 || dw <= 0 || dh <= 0) {
		set_err(err, errlen, "resize %dx%d to %dx%d: invalid image%s", w, h, dw, dh,
			src && dst ? "" : " without pixels");
		return false;
	}
	if (!filter || !*filter) {
		set_err(err, errlen, "resize %dx%d to %dx%d: no filter named", w, h, dw, dh);
		return false;
	}
	try {
		return resize(src, w, h, dst, dw, dh, filter, err, errlen);
	} catch (const std::exception &e) {
		set_err(err, errlen, "resize %dx%d to %dx%d with '%s': %s", w, h, dw, dh, filter, e.what());
	} catch (...) {
		set_err(err, errlen, "resize %dx%d to %dx%d with '%s': unknown exception", w, h, dw, dh, filter);
	}
	try {
		OIIO::geterror();
	} catch (...) {
	}
	return false;
}

/* render.c - the render interface: backend registry, defaults, wrappers.
 *
 * The wrappers fill defaults (the only place they are filled), check the
 * handle and the arguments once for every backend, then call the ops table.
 */
#include "render.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern const tb_backend_ops tb__null_ops;
extern const tb_backend_ops tb__gl_osmesa_ops;
extern const tb_backend_ops tb__gl_egl_ops;
extern const tb_backend_ops tb__gl_compat_ops;
extern const tb_backend_ops tb__vk_ops;

static const struct {
	const char *name;
	const tb_backend_ops *ops;
} backends[] = {
	{ "gl", &tb__gl_osmesa_ops },
	{ "gl:egl", &tb__gl_egl_ops },
	{ "gl:compat", &tb__gl_compat_ops },
	{ "vk", &tb__vk_ops },
	{ "null", &tb__null_ops },
};

const tb_backend_ops *tb_backend_find(const char *name)
{
	for (size_t i = 0; i < sizeof backends / sizeof backends[0]; i++)
		if (strcmp(backends[i].name, name) == 0)
			return backends[i].ops;
	return NULL;
}

const char *tb_backend_names(void)
{
	return "gl, gl:egl, gl:compat, vk, null";
}

bool tb__device_fail(tb_device *dev, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(dev->error, sizeof dev->error, fmt, ap);
	va_end(ap);
	dev->error_unsupported = false;
	return false;
}

bool tb__device_unsupported(tb_device *dev, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(dev->error, sizeof dev->error, fmt, ap);
	va_end(ap);
	dev->error_unsupported = true;
	return false;
}

bool tb_device_error_unsupported(const tb_device *dev)
{
	return dev->error_unsupported;
}

tb_device *tb_device_open(const char *backend, const tb_device_opts *opts, char *err, size_t errlen)
{
	const tb_backend_ops *ops = tb_backend_find(backend);
	if (!ops) {
		snprintf(err, errlen, "unknown backend '%s' (allowed: %s)", backend, tb_backend_names());
		return NULL;
	}
	tb_device_opts o = opts ? *opts : (tb_device_opts){ 0 };
	if (!o.shader_dir)
		o.shader_dir = TB_SHADER_DIR;
	tb_device *dev = calloc(1, sizeof *dev);
	if (!dev) {
		snprintf(err, errlen, "out of memory opening backend '%s'", backend);
		return NULL;
	}
	dev->ops = ops;
	dev->shader_dir = o.shader_dir;
	dev->defines = o.defines;
	snprintf(dev->backend_name, sizeof dev->backend_name, "%s", backend);
	/* Fixed precision profile unless the backend knows better (Vulkan). */
	dev->caps.subtexel_bits = 8;
	dev->caps.mipmap_bits = 6;
	dev->caps.max_anisotropy = 1;
	if (!ops->open(dev, &o)) {
		snprintf(err, errlen, "backend '%s' cannot start: %s", backend,
			 dev->error[0] ? dev->error : "no reason given");
		free(dev);
		return NULL;
	}
	return dev;
}

void tb_device_close(tb_device *dev)
{
	if (!dev)
		return;
	dev->ops->close(dev);
	free(dev);
}

const char *tb_device_error(const tb_device *dev)
{
	return dev->error;
}

const tb_caps *tb_device_caps(const tb_device *dev)
{
	return &dev->caps;
}

int tb_level_size(int size0, int level)
{
	int s = size0 >> level;
	return s < 1 ? 1 : s;
}

static int full_chain(int w, int h)
{
	int m = w > h ? w : h, n = 1;
	while (m > 1) {
		m >>= 1;
		n++;
	}
	return n;
}

tb_texture_desc tb_texture_desc_defaults(const tb_texture_desc *desc)
{
	tb_texture_desc d = *desc;
	if (d.type == TB_TEXTURE_DEFAULT)
		d.type = TB_TEXTURE_2D;
	if (d.format == TB_FORMAT_DEFAULT)
		d.format = TB_FORMAT_RGBA8;
	int full = full_chain(d.width, d.height);
	if (d.levels <= 0 || d.levels > full)
		d.levels = full;
	if (d.levels > TB_MAX_LEVELS)
		d.levels = TB_MAX_LEVELS;
	return d;
}

const char *tb_wrap_name(tb_wrap w)
{
	switch (w) {
	case TB_WRAP_REPEAT: return "REPEAT";
	case TB_WRAP_CLAMP_TO_EDGE: return "CLAMP_TO_EDGE";
	case TB_WRAP_CLAMP_TO_BORDER: return "CLAMP_TO_BORDER";
	case TB_WRAP_MIRRORED_REPEAT: return "MIRRORED_REPEAT";
	default: return "?";
	}
}

tb_sampler_desc tb_sampler_desc_defaults(const tb_sampler_desc *desc)
{
	tb_sampler_desc d = *desc;
	if (d.mag_filter == TB_FILTER_DEFAULT)
		d.mag_filter = TB_FILTER_LINEAR;
	if (d.min_filter == TB_FILTER_DEFAULT)
		d.min_filter = TB_FILTER_LINEAR;
	if (d.mip_filter == TB_MIP_DEFAULT)
		d.mip_filter = TB_MIP_NONE;
	if (d.wrap_s == TB_WRAP_DEFAULT)
		d.wrap_s = TB_WRAP_REPEAT;
	if (d.wrap_t == TB_WRAP_DEFAULT)
		d.wrap_t = TB_WRAP_REPEAT;
	if (d.wrap_r == TB_WRAP_DEFAULT)
		d.wrap_r = TB_WRAP_REPEAT;
	if (d.max_lod == 0)
		d.max_lod = 1000;
	if (d.max_anisotropy < 1)
		d.max_anisotropy = 1;
	return d;
}

tb_buffer_desc tb_buffer_desc_defaults(const tb_buffer_desc *desc)
{
	tb_buffer_desc d = *desc;
	if (d.type == TB_BUFFER_DEFAULT)
		d.type = TB_BUFFER_VERTEX;
	return d;
}

tb_program_desc tb_program_desc_defaults(const tb_program_desc *desc)
{
	tb_program_desc d = *desc;
	if (d.primitive == TB_PRIM_DEFAULT)
		d.primitive = TB_PRIM_TRIANGLES;
	if (d.blend == TB_BLEND_DEFAULT)
		d.blend = TB_BLEND_NONE;
	if (d.fixed.texenv == TB_TEXENV_DEFAULT)
		d.fixed.texenv = TB_TEXENV_MODULATE;
	if (d.fixed.texgen == TB_TEXGEN_DEFAULT)
		d.fixed.texgen = TB_TEXGEN_NONE;
	return d;
}

/* Shaders are looked up in dev->shader_dir first, then in the built-in
 * TB_SHADER_DIR: an override folder (--shader-dir) holds only the files it
 * replaces, e.g. the planted defects of the negative-control tests. */
static FILE *open_shader(const char *dir, const char *technique, const char *name, const char *ext, char *path,
			 size_t pathlen)
{
	snprintf(path, pathlen, "%s/%s/%s.%s", dir, technique, name, ext);
	return fopen(path, "rb");
}

char *tb__load_shader(tb_device *dev, const char *technique, const char *name, const char *ext)
{
	char path[1024];
	FILE *f = open_shader(dev->shader_dir, technique, name, ext, path, sizeof path);
	if (!f && strcmp(dev->shader_dir, TB_SHADER_DIR) != 0)
		f = open_shader(TB_SHADER_DIR, technique, name, ext, path, sizeof path);
	if (!f) {
		tb__device_fail(dev, "shader '%s' cannot be opened: %s", path, strerror(errno));
		return NULL;
	}
	char *text = NULL;
	if (fseek(f, 0, SEEK_END) == 0) {
		long n = ftell(f);
		if (n > 0 && n < (1 << 20) && fseek(f, 0, SEEK_SET) == 0) {
			text = malloc((size_t)n + 1);
			if (text && fread(text, 1, (size_t)n, f) == (size_t)n)
				text[n] = 0;
			else {
				free(text);
				text = NULL;
			}
		}
	}
	fclose(f);
	if (!text)
		tb__device_fail(dev, "shader '%s' cannot be read (empty, over 1 MiB or unreadable)", path);
	return text;
}

/* --- wrappers ------------------------------------------------------------- */

tb_texture tb_make_texture(tb_device *dev, const tb_texture_desc *desc)
{
	tb_texture_desc d = tb_texture_desc_defaults(desc);
	if (d.width <= 0 || d.height <= 0) {
		tb__device_fail(dev, "texture '%s': size %dx%d, expected positive", d.label ? d.label : "", d.width,
				d.height);
		return (tb_texture){ 0 };
	}
	int max = d.type == TB_TEXTURE_CUBE ? dev->caps.max_cube_size : dev->caps.max_texture_size;
	if (max > 0 && (d.width > max || d.height > max)) {
		tb__device_fail(dev, "texture '%s': size %dx%d exceeds the device maximum %d", d.label ? d.label : "",
				d.width, d.height, max);
		return (tb_texture){ 0 };
	}
	if (d.type == TB_TEXTURE_CUBE && d.width != d.height) {
		tb__device_fail(dev, "cube texture '%s': faces must be square, got %dx%d", d.label ? d.label : "",
				d.width, d.height);
		return (tb_texture){ 0 };
	}
	return (tb_texture){ dev->ops->texture_create(dev, &d) };
}

bool tb_texture_upload(tb_device *dev, tb_texture tex, int face, int level, const uint8_t *rgba)
{
	if (!tex.id)
		return tb__device_fail(dev, "texture upload: invalid texture handle");
	return dev->ops->texture_upload(dev, tex.id, face, level, rgba);
}

bool tb_texture_generate_mipmaps(tb_device *dev, tb_texture tex)
{
	if (!tex.id)
		return tb__device_fail(dev, "generate mipmaps: invalid texture handle");
	return dev->ops->texture_generate_mipmaps(dev, tex.id);
}

bool tb_texture_read(tb_device *dev, tb_texture tex, int face, int level, uint8_t *rgba)
{
	if (!tex.id)
		return tb__device_fail(dev, "texture read: invalid texture handle");
	if (!dev->ops->texture_read)
		return tb__device_fail(dev, "texture read: not supported by backend '%s'", dev->backend_name);
	return dev->ops->texture_read(dev, tex.id, face, level, rgba);
}

bool tb_texture_read_levels(tb_device *dev, tb_texture tex, int w, int h, int levels, uint8_t *out[TB_MAX_LEVELS])
{
	for (int k = 0; k < levels; k++) {
		size_t n = (size_t)tb_level_size(w, k) * (size_t)tb_level_size(h, k) * 4;
		if (!out[k] && !(out[k] = malloc(n)))
			return tb__device_fail(dev, "texture read: out of memory for level %d (%zu bytes)", k, n);
		if (!tb_texture_read(dev, tex, 0, k, out[k]))
			return false;
	}
	return true;
}

void tb_destroy_texture(tb_device *dev, tb_texture tex)
{
	if (tex.id)
		dev->ops->texture_destroy(dev, tex.id);
}

tb_sampler tb_make_sampler(tb_device *dev, const tb_sampler_desc *desc)
{
	tb_sampler_desc d = tb_sampler_desc_defaults(desc);
	if (d.max_anisotropy > dev->caps.max_anisotropy)
		d.max_anisotropy = dev->caps.max_anisotropy; /* GL and VK clamp the same way */
	return (tb_sampler){ dev->ops->sampler_create(dev, &d) };
}

void tb_destroy_sampler(tb_device *dev, tb_sampler smp)
{
	if (smp.id)
		dev->ops->sampler_destroy(dev, smp.id);
}

tb_buffer tb_make_buffer(tb_device *dev, const tb_buffer_desc *desc)
{
	tb_buffer_desc d = tb_buffer_desc_defaults(desc);
	if (!d.data || d.size == 0) {
		tb__device_fail(dev, "buffer '%s': no data (size %zu)", d.label ? d.label : "", d.size);
		return (tb_buffer){ 0 };
	}
	return (tb_buffer){ dev->ops->buffer_create(dev, &d) };
}

void tb_destroy_buffer(tb_device *dev, tb_buffer buf)
{
	if (buf.id)
		dev->ops->buffer_destroy(dev, buf.id);
}

tb_program tb_make_program(tb_device *dev, const tb_program_desc *desc)
{
	tb_program_desc d = tb_program_desc_defaults(desc);
	if (d.fixed.enabled) {
		if (!dev->caps.fixed_function || !dev->ops->program_create) {
			tb__device_unsupported(dev, "fixed-function texturing needs a GL compatibility context (backend "
						    "gl:compat); backend '%s' has none", dev->backend_name);
			return (tb_program){ 0 };
		}
		return (tb_program){ dev->ops->program_create(dev, &d, NULL, NULL) };
	}
	char *vs = tb__load_shader(dev, d.technique, d.name, "vert");
	char *fs = vs ? tb__load_shader(dev, d.technique, d.name, "frag") : NULL;
	uint32_t id = 0;
	char *defines = NULL;
	if (dev->defines) { /* the device's defines, then the program's own */
		size_t n = strlen(dev->defines) + (d.defines ? strlen(d.defines) : 0) + 2;
		defines = malloc(n);
		if (defines)
			snprintf(defines, n, "%s\n%s", dev->defines, d.defines ? d.defines : "");
		d.defines = defines;
	}
	if (vs && fs)
		id = dev->ops->program_create(dev, &d, vs, fs);
	free(defines);
	free(vs);
	free(fs);
	return (tb_program){ id };
}

void tb_destroy_program(tb_device *dev, tb_program prog)
{
	if (prog.id)
		dev->ops->program_destroy(dev, prog.id);
}

tb_target tb_make_target(tb_device *dev, const tb_target_desc *desc)
{
	if (!desc->texture.id && (desc->width <= 0 || desc->height <= 0)) {
		tb__device_fail(dev, "render target: size %dx%d, expected positive", desc->width, desc->height);
		return (tb_target){ 0 };
	}
	return (tb_target){ dev->ops->target_create(dev, desc) };
}

bool tb_target_read(tb_device *dev, tb_target target, uint8_t *rgba)
{
	if (!target.id)
		return tb__device_fail(dev, "target read: invalid target handle");
	return dev->ops->target_read(dev, target.id, rgba);
}

void tb_destroy_target(tb_device *dev, tb_target target)
{
	if (target.id)
		dev->ops->target_destroy(dev, target.id);
}

bool tb_frame_begin(tb_device *dev)
{
	return dev->ops->frame_begin(dev);
}

bool tb_pass_begin(tb_device *dev, tb_target target, const float clear_rgba[4])
{
	if (!target.id)
		return tb__device_fail(dev, "pass begin: invalid target handle");
	return dev->ops->pass_begin(dev, target.id, clear_rgba);
}

bool tb__draw_levels(tb_device *dev, const tb_draw_desc *d, int i, int levels, int *base, int *count)
{
	const tb_level_range *r = &d->levels[i];
	if (r->base < 0 || r->base >= levels)
		return tb__device_fail(dev, "draw: binding %d: base level %d outside texture %u's levels 0..%d", i + 1,
				       r->base, d->textures[i].texture.id, levels - 1);
	int rest = levels - r->base;
	if (r->count < 0 || r->count > rest)
		return tb__device_fail(dev, "draw: binding %d: %d levels from base level %d, texture %u has %d there "
					    "(expected 0..%d; 0: all of them)", i + 1, r->count, r->base,
				       d->textures[i].texture.id, rest, rest);
	*base = r->base;
	*count = r->count ? r->count : rest;
	return true;
}

bool tb_draw(tb_device *dev, const tb_draw_desc *desc)
{
	if (!desc->program.id || !desc->vertices.id)
		return tb__device_fail(dev, "draw: invalid program or vertex buffer handle");
	for (int i = 0; i < TB_MAX_TEXTURES; i++) {
		const tb_level_range *r = &desc->levels[i];
		if (r->base < 0 || r->base >= TB_MAX_LEVELS || r->count < 0 || r->count > TB_MAX_LEVELS)
			return tb__device_fail(dev, "draw: binding %d: base level %d, %d levels (expected base 0..%d, "
						    "count 0..%d)", i + 1, r->base, r->count, TB_MAX_LEVELS - 1,
					       TB_MAX_LEVELS);
		if (!desc->textures[i].texture.id && (r->base || r->count))
			return tb__device_fail(dev, "draw: binding %d: a level range (base %d, %d levels) without a "
						    "texture", i + 1, r->base, r->count);
	}
	if (desc->uniforms_size > TB_MAX_UNIFORM_BYTES)
		return tb__device_fail(dev, "draw: %zu uniform bytes, at most %d", desc->uniforms_size,
				       TB_MAX_UNIFORM_BYTES);
	return dev->ops->draw(dev, desc);
}

bool tb_pass_end(tb_device *dev)
{
	return dev->ops->pass_end(dev);
}

bool tb_frame_end(tb_device *dev, double *gpu_ms)
{
	*gpu_ms = -1;
	return dev->ops->frame_end(dev, gpu_ms);
}

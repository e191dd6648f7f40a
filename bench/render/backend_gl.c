/* backend_gl.c - the OpenGL backend (ops tables "gl", "gl:egl", "gl:compat").
 *
 * One implementation of every op for a 3.3..4.5 context; the tables differ
 * only in who makes the context (gl_context.c: OSMesa or headless EGL with
 * the core profile, OSMesa with the compatibility profile for gl:compat).
 * Only gl:compat has the fixed-function stage (tb_fixed_desc): such a
 * program has no GL program object, and its draws feed the legacy arrays,
 * matrices, texture environment and texgen of unit 0, then switch them all
 * off again so the shader draws that follow see the state they expect. Functions come from glad2, loaded through the provider's
 * GetProcAddress; OSMesa's returns non-NULL for any name, so support is
 * decided from the version and the extension list only.
 *
 * Objects live in small pools indexed by id (id 0 invalid; a slot is reused
 * after destroy); close destroys whatever is left. GL state the ops rely on:
 * pack/unpack alignment 1 (set at open), texture unit 0 for uploads and
 * reads, units 1..TB_MAX_TEXTURES for shader draws (unit 0 for fixed-function
 * draws, sampler unbound again afterwards), every texture at its whole level
 * range between draws (a binding's level range is GL_TEXTURE_BASE_LEVEL /
 * GL_TEXTURE_MAX_LEVEL, texture state in GL, so a draw sets it and puts it
 * back: glGenerateMipmap and render targets see all levels), one ring of uniform memory bound
 * at binding 0, seamless cube filtering switched at draw time (GL has one
 * global switch, no per-sampler one).
 *
 * Calls arrive checked by render.c (call order, handles, ranges, bindings,
 * uniform sizes: render_impl.h), so the ops only translate them to GL and
 * report what GL itself refuses (a GL error, an incomplete framebuffer, a
 * shader the driver does not compile) or a feature the context lacks.
 *
 * Shaders arrive as GLSL 450; for an older context the #version line is
 * rewritten and the extensions that make bindings and varying locations
 * legal there are required (program_create fails naming a missing one).
 */
#include "bench/render/gl_context.h"
#include "bench/render/render_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Only one GL device per process: glad's function pointers are global. */
static bool gl_device_open;

/* --- pools ---------------------------------------------------------------- */

/* Every pooled struct starts with `bool used`. */
typedef struct pool {
	unsigned char *items;
	uint32_t count;
	size_t elem;
} pool;

static void *pool_get(const pool *p, uint32_t id)
{
	if (id == 0 || id > p->count)
		return NULL;
	void *e = p->items + (size_t)(id - 1) * p->elem;
	return *(bool *)e ? e : NULL;
}

static uint32_t pool_add(pool *p)
{
	uint32_t i = 0;
	while (i < p->count && *(bool *)(p->items + (size_t)i * p->elem))
		i++;
	if (i == p->count) {
		uint32_t n = p->count ? p->count * 2 : 16;
		unsigned char *items = realloc(p->items, (size_t)n * p->elem);
		if (!items)
			return 0;
		memset(items + (size_t)p->count * p->elem, 0, (size_t)(n - p->count) * p->elem);
		p->items = items;
		p->count = n;
	}
	unsigned char *e = p->items + (size_t)i * p->elem;
	memset(e, 0, p->elem);
	*(bool *)e = true;
	return i + 1;
}

static void pool_free(pool *p)
{
	free(p->items);
	p->items = NULL;
	p->count = 0;
}

typedef struct gl_texture {
	bool used;
	GLuint name;
	GLenum target; /* GL_TEXTURE_2D or GL_TEXTURE_CUBE_MAP */
	tb_texture_desc desc; /* an RGB8 texture is GL_RGB8: alpha reads and samples as 1 */
	char label[64];
} gl_texture;

typedef struct gl_sampler {
	bool used;
	GLuint name;
	bool seamless;
} gl_sampler;

typedef struct gl_buffer {
	bool used;
	GLuint name;
	char label[64];
} gl_buffer;

typedef struct gl_program {
	bool used;
	GLuint program, vao;
	tb_program_desc desc; /* technique, name and defines cleared (see label) */
	bool fixed;           /* fixed function: no program object, desc.fixed */
	GLint block_size;     /* GL's data size of the block at binding 0; 0: none */
	char label[160];      /* "technique/name" */
} gl_program;

typedef struct gl_target {
	bool used;
	GLuint fbo, color_rb, depth_rb;
	int width, height;
	uint32_t texture; /* 0: own colour renderbuffer */
	int face, level;
} gl_target;

typedef struct gl_state {
	tb__gl_context *ctx;
	int major, minor, glsl;
	bool compat; /* compatibility profile: the fixed-function stage */
	bool has_storage, has_aniso, has_seamless, has_timer, has_420pack, has_sso, has_debug;
	bool trusted_timer;
	pool textures, samplers, buffers, programs, targets;
	GLuint ubo;
	GLintptr ubo_offset;
	GLsizeiptr ubo_size, ubo_slot;
	GLuint query;
	bool timing; /* a GL_TIME_ELAPSED query is open (inside a frame) */
	int seamless_on; /* -1 unknown, 0 off, 1 on */
	uint8_t staging[TB_MAX_UNIFORM_BYTES];
} gl_state;

#define UBO_SLOTS 256

static gl_state *S(tb_device *dev)
{
	return dev->impl;
}

/* --- errors --------------------------------------------------------------- */

static const char *gl_error_name(GLenum e)
{
	switch (e) {
	case GL_NO_ERROR: return "GL_NO_ERROR";
	case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
	case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
	case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
	case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
	case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
	case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
	case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
	default: return "unknown GL error";
	}
}

static const char *fbo_status_name(GLenum s)
{
	switch (s) {
	case GL_FRAMEBUFFER_COMPLETE: return "GL_FRAMEBUFFER_COMPLETE";
	case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
	case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
	case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
	case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
	case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
	case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
	case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
	case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
	default: return "unknown framebuffer status";
	}
}

/* Drains the GL error queue; on an error fails with "<what>: <GL error>". */
static bool gl_ok(tb_device *dev, const char *what)
{
	GLenum e = glGetError(), first = e;
	while (e != GL_NO_ERROR)
		e = glGetError();
	if (first == GL_NO_ERROR)
		return true;
	return tb__device_fail(dev, "%s: %s", what, gl_error_name(first));
}

static void gl_clear_errors(void)
{
	while (glGetError() != GL_NO_ERROR)
		;
}

static void gl_label(gl_state *s, GLenum kind, GLuint name, const char *label)
{
	if (s->has_debug && label && label[0])
		glObjectLabel(kind, name, -1, label);
}

/* KHR_debug's messages into the device's debug report: GL errors and
 * undefined behaviour are errors, the rest (notifications aside) warnings. */
static void GLAD_API_PTR debug_message(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
				       const GLchar *message, const void *user)
{
	(void)source;
	(void)id;
	(void)length;
	if (severity == GL_DEBUG_SEVERITY_NOTIFICATION)
		return;
	bool error = type == GL_DEBUG_TYPE_ERROR || type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR;
	tb__device_debug((tb_device *)user, error,
			 error ? "error" : type == GL_DEBUG_TYPE_PERFORMANCE ? "performance" : "warning", message);
}

/* --- open / close --------------------------------------------------------- */

static void copy_string(char *dst, size_t n, const GLubyte *src)
{
	snprintf(dst, n, "%s", src ? (const char *)src : "");
}

static void fill_caps(tb_device *dev, bool core)
{
	gl_state *s = S(dev);
	tb_caps *c = &dev->caps;
	snprintf(c->api, sizeof c->api, "OpenGL");
	snprintf(c->api_version, sizeof c->api_version, "%d.%d %s", s->major, s->minor, core ? "core" : "compatibility");
	copy_string(c->renderer, sizeof c->renderer, glGetString(GL_RENDERER));
	copy_string(c->vendor, sizeof c->vendor, glGetString(GL_VENDOR));
	copy_string(c->driver, sizeof c->driver, glGetString(GL_VERSION));
	bool software = strstr(c->renderer, "llvmpipe") || strstr(c->renderer, "softpipe") ||
			strstr(c->renderer, "swrast");
	snprintf(c->device_type, sizeof c->device_type, "%s", software ? "cpu" : "");
	c->glsl_version = s->glsl;
	GLint v = 0;
	glGetIntegerv(GL_MAX_TEXTURE_SIZE, &v);
	c->max_texture_size = v;
	v = 0;
	glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &v);
	c->max_cube_size = v;
	c->max_anisotropy = 1;
	if (s->has_aniso) {
		GLfloat a = 1;
		glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &a);
		c->max_anisotropy = a < 1 ? 1 : a;
	}
	GLfloat bias = 0;
	glGetFloatv(GL_MAX_TEXTURE_LOD_BIAS, &bias);
	c->max_lod_bias = bias;
	/* GL 4.6 core, Table 23.55: SUBPIXEL_BITS, at least 4 */
	v = 0;
	glGetIntegerv(GL_SUBPIXEL_BITS, &v);
	c->subpixel_bits = v >= 4 ? v : 4;
	c->subtexel_bits = 8;
	c->mipmap_bits = 6;
	c->npot = s->major >= 3;
	c->fixed_function = s->compat;
	c->seamless_cube = s->has_seamless;
	c->seamless_always = false;
	c->timestamps = s->has_timer;
	bool untrusted = strstr(c->renderer, "llvmpipe") || strstr(c->renderer, "softpipe");
	c->timestamps_trusted = s->has_timer && !untrusted;
	s->trusted_timer = c->timestamps_trusted;
	if (!s->has_timer)
		snprintf(c->timestamps_note, sizeof c->timestamps_note, "no GL_ARB_timer_query");
	else if (untrusted)
		snprintf(c->timestamps_note, sizeof c->timestamps_note,
			 "GL_TIME_ELAPSED is about 7x too low on llvmpipe/softpipe: use wall time");
	else
		snprintf(c->timestamps_note, sizeof c->timestamps_note, "GL_TIME_ELAPSED query around each frame");
}

static void gl_close(tb_device *dev);

static bool gl_open(tb_device *dev, const tb_device_opts *opts, tb__gl_provider provider)
{
	if (gl_device_open)
		return tb__device_fail(dev, "another OpenGL device is open in this process (one at a time: the GL "
					    "function pointers are global)");
	gl_state *s = calloc(1, sizeof *s);
	if (!s)
		return tb__device_fail(dev, "out of memory");
	s->textures.elem = sizeof(gl_texture);
	s->samplers.elem = sizeof(gl_sampler);
	s->buffers.elem = sizeof(gl_buffer);
	s->programs.elem = sizeof(gl_program);
	s->targets.elem = sizeof(gl_target);
	s->seamless_on = -1;
	s->compat = provider == TB__GL_OSMESA_COMPAT;
	char err[TB_ERR_LEN];
	s->ctx = tb__gl_context_create(provider, opts->device, opts->debug, err, sizeof err);
	if (!s->ctx) {
		free(s);
		return tb__device_fail(dev, "%s", err);
	}
	dev->impl = s;
	gl_device_open = true;
	int version = gladLoadGLUserPtr(tb__gl_context_proc, s->ctx);
	if (!version) {
		tb__device_fail(dev, "%s: glad could not load OpenGL", tb__gl_context_describe(s->ctx));
		gl_close(dev);
		return false;
	}
	GLint major = 0, minor = 0, mask = 0;
	glGetIntegerv(GL_MAJOR_VERSION, &major);
	glGetIntegerv(GL_MINOR_VERSION, &minor);
	glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
	s->major = major;
	s->minor = minor;
	int ver = major * 10 + minor;
	if (ver < 33) {
		tb__device_fail(dev, "%s: OpenGL %d.%d, need 3.3 or later", tb__gl_context_describe(s->ctx), major,
				minor);
		gl_close(dev);
		return false;
	}
	const char *glsl = (const char *)glGetString(GL_SHADING_LANGUAGE_VERSION);
	int gmaj = 0, gmin = 0;
	if (!glsl || sscanf(glsl, "%d.%d", &gmaj, &gmin) != 2) {
		tb__device_fail(dev, "cannot parse GL_SHADING_LANGUAGE_VERSION '%s'", glsl ? glsl : "(null)");
		gl_close(dev);
		return false;
	}
	s->glsl = gmaj * 100 + gmin;
	bool core = (mask & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
	if (s->compat && core) {
		tb__device_fail(dev, "%s: asked for a compatibility profile, got a core one (no fixed function)",
				tb__gl_context_describe(s->ctx));
		gl_close(dev);
		return false;
	}
	s->has_storage = ver >= 42;
	s->has_aniso = ver >= 46 || GLAD_GL_ARB_texture_filter_anisotropic || GLAD_GL_EXT_texture_filter_anisotropic;
	s->has_seamless = ver >= 32 || GLAD_GL_ARB_seamless_cube_map;
	s->has_timer = ver >= 33 || GLAD_GL_ARB_timer_query;
	s->has_420pack = s->glsl >= 420 || GLAD_GL_ARB_shading_language_420pack;
	s->has_sso = s->glsl >= 410 || GLAD_GL_ARB_separate_shader_objects;
	s->has_debug = ver >= 43 || GLAD_GL_KHR_debug;
	fill_caps(dev, core);

	if (opts->debug && s->has_debug) {
		glEnable(GL_DEBUG_OUTPUT);
		glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
		glDebugMessageCallback(debug_message, dev);
		dev->debugging = true;
	}
	glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
	glPixelStorei(GL_PACK_ALIGNMENT, 1);
	glDisable(GL_DITHER);
	glDisable(GL_CULL_FACE);

	GLint align = 256;
	glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &align);
	if (align < 16)
		align = 16;
	s->ubo_slot = (TB_MAX_UNIFORM_BYTES + align - 1) / align * align;
	s->ubo_size = s->ubo_slot * UBO_SLOTS;
	glGenBuffers(1, &s->ubo);
	glBindBuffer(GL_UNIFORM_BUFFER, s->ubo);
	glBufferData(GL_UNIFORM_BUFFER, s->ubo_size, NULL, GL_STREAM_DRAW);
	if (s->has_timer)
		glGenQueries(1, &s->query);
	if (!gl_ok(dev, "open: creating the uniform buffer")) {
		gl_close(dev); /* keeps dev->error */
		return false;
	}
	return true;
}

static bool gl_open_osmesa(tb_device *dev, const tb_device_opts *opts)
{
	return gl_open(dev, opts, TB__GL_OSMESA);
}

static bool gl_open_egl(tb_device *dev, const tb_device_opts *opts)
{
	return gl_open(dev, opts, TB__GL_EGL);
}

static bool gl_open_compat(tb_device *dev, const tb_device_opts *opts)
{
	return gl_open(dev, opts, TB__GL_OSMESA_COMPAT);
}

static void texture_destroy(tb_device *dev, uint32_t id);
static void sampler_destroy(tb_device *dev, uint32_t id);
static void buffer_destroy(tb_device *dev, uint32_t id);
static void program_destroy(tb_device *dev, uint32_t id);
static void target_destroy(tb_device *dev, uint32_t id);

static void gl_close(tb_device *dev)
{
	gl_state *s = S(dev);
	if (!s)
		return;
	if (s->major) {
		if (s->timing)
			glEndQuery(GL_TIME_ELAPSED);
		for (uint32_t i = 1; i <= s->targets.count; i++)
			target_destroy(dev, i);
		for (uint32_t i = 1; i <= s->programs.count; i++)
			program_destroy(dev, i);
		for (uint32_t i = 1; i <= s->buffers.count; i++)
			buffer_destroy(dev, i);
		for (uint32_t i = 1; i <= s->samplers.count; i++)
			sampler_destroy(dev, i);
		for (uint32_t i = 1; i <= s->textures.count; i++)
			texture_destroy(dev, i);
		if (s->ubo)
			glDeleteBuffers(1, &s->ubo);
		if (s->query)
			glDeleteQueries(1, &s->query);
		glFinish();
	}
	pool_free(&s->targets);
	pool_free(&s->programs);
	pool_free(&s->buffers);
	pool_free(&s->samplers);
	pool_free(&s->textures);
	tb__gl_context_destroy(s->ctx);
	free(s);
	dev->impl = NULL;
	gl_device_open = false;
}

/* --- textures ------------------------------------------------------------- */

/* Ids come from render.c, which hands in only live ones; NULL (with a
 * message) would mean the two disagree. */
static gl_texture *get_texture(tb_device *dev, uint32_t id, const char *op)
{
	gl_texture *t = pool_get(&S(dev)->textures, id);
	if (!t)
		tb__device_fail(dev, "%s: internal error: GL texture %u does not exist", op, id);
	return t;
}

static GLenum face_target(const gl_texture *t, int face)
{
	return t->target == GL_TEXTURE_CUBE_MAP ? (GLenum)(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face) : GL_TEXTURE_2D;
}

static uint32_t texture_create(tb_device *dev, const tb_texture_desc *desc)
{
	gl_state *s = S(dev);
	/* RGB8: base format RGB, so sampling and glGetTexImage give alpha 1 and
	 * the texture environment uses its RGB formulas; data still travels as
	 * GL_RGBA / GL_UNSIGNED_BYTE (the alpha bytes are dropped). */
	GLenum internal = desc->format == TB_FORMAT_RGB8 ? GL_RGB8 : GL_RGBA8;
	uint32_t id = pool_add(&s->textures);
	if (!id) {
		tb__device_fail(dev, "texture '%s': out of memory", desc->label ? desc->label : "");
		return 0;
	}
	gl_texture *t = pool_get(&s->textures, id);
	t->desc = *desc;
	t->desc.label = NULL;
	snprintf(t->label, sizeof t->label, "%s", desc->label ? desc->label : "");
	t->target = desc->type == TB_TEXTURE_CUBE ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D;
	gl_clear_errors();
	glGenTextures(1, &t->name);
	glActiveTexture(GL_TEXTURE0);
	glBindTexture(t->target, t->name);
	if (s->has_storage) {
		glTexStorage2D(t->target, desc->levels, internal, desc->width, desc->height);
	} else {
		int faces = t->target == GL_TEXTURE_CUBE_MAP ? 6 : 1;
		for (int f = 0; f < faces; f++)
			for (int l = 0; l < desc->levels; l++)
				glTexImage2D(face_target(t, f), l, (GLint)internal, tb_level_size(desc->width, l),
					     tb_level_size(desc->height, l), 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
	}
	glTexParameteri(t->target, GL_TEXTURE_BASE_LEVEL, 0);
	glTexParameteri(t->target, GL_TEXTURE_MAX_LEVEL, desc->levels - 1);
	gl_label(s, GL_TEXTURE, t->name, t->label);
	glBindTexture(t->target, 0);
	char what[128];
	snprintf(what, sizeof what, "texture '%s' (%s %s %dx%d, %d levels): create", t->label,
		 desc->format == TB_FORMAT_RGB8 ? "RGB8" : "RGBA8", desc->type == TB_TEXTURE_CUBE ? "cube" : "2D",
		 desc->width, desc->height, desc->levels);
	if (!gl_ok(dev, what)) {
		texture_destroy(dev, id);
		return 0;
	}
	return id;
}

static bool texture_upload(tb_device *dev, uint32_t id, int face, int level, const uint8_t *rgba)
{
	gl_texture *t = get_texture(dev, id, "upload");
	if (!t)
		return false;
	gl_clear_errors();
	glActiveTexture(GL_TEXTURE0);
	glBindTexture(t->target, t->name);
	glTexSubImage2D(face_target(t, face), level, 0, 0, tb_level_size(t->desc.width, level),
			tb_level_size(t->desc.height, level), GL_RGBA, GL_UNSIGNED_BYTE, rgba);
	glBindTexture(t->target, 0);
	char what[128];
	snprintf(what, sizeof what, "texture '%s': upload face %d level %d", t->label, face, level);
	return gl_ok(dev, what);
}

static bool texture_generate_mipmaps(tb_device *dev, uint32_t id)
{
	gl_texture *t = get_texture(dev, id, "generate mipmaps");
	if (!t)
		return false;
	gl_clear_errors();
	glActiveTexture(GL_TEXTURE0);
	glBindTexture(t->target, t->name);
	glGenerateMipmap(t->target);
	glBindTexture(t->target, 0);
	char what[128];
	snprintf(what, sizeof what, "texture '%s': generate mipmaps", t->label);
	return gl_ok(dev, what);
}

static bool texture_read(tb_device *dev, uint32_t id, int face, int level, uint8_t *rgba)
{
	gl_texture *t = get_texture(dev, id, "read");
	if (!t)
		return false;
	gl_clear_errors();
	glActiveTexture(GL_TEXTURE0);
	glBindTexture(t->target, t->name);
	glGetTexImage(face_target(t, face), level, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
	glBindTexture(t->target, 0);
	char what[128];
	snprintf(what, sizeof what, "texture '%s': read face %d level %d", t->label, face, level);
	return gl_ok(dev, what);
}

static void texture_destroy(tb_device *dev, uint32_t id)
{
	gl_texture *t = pool_get(&S(dev)->textures, id);
	if (!t)
		return;
	glDeleteTextures(1, &t->name);
	t->used = false;
}

/* --- samplers ------------------------------------------------------------- */

static bool gl_wrap(tb_wrap w, GLint *out)
{
	switch (w) {
	case TB_WRAP_REPEAT: *out = GL_REPEAT; return true;
	case TB_WRAP_CLAMP_TO_EDGE: *out = GL_CLAMP_TO_EDGE; return true;
	case TB_WRAP_CLAMP_TO_BORDER: *out = GL_CLAMP_TO_BORDER; return true;
	case TB_WRAP_MIRRORED_REPEAT: *out = GL_MIRRORED_REPEAT; return true;
	default: return false;
	}
}

static bool gl_min_filter(tb_filter min, tb_mip_filter mip, GLint *out)
{
	bool lin = min == TB_FILTER_LINEAR;
	if (min != TB_FILTER_NEAREST && min != TB_FILTER_LINEAR)
		return false;
	switch (mip) {
	case TB_MIP_NONE: *out = lin ? GL_LINEAR : GL_NEAREST; return true;
	case TB_MIP_NEAREST: *out = lin ? GL_LINEAR_MIPMAP_NEAREST : GL_NEAREST_MIPMAP_NEAREST; return true;
	case TB_MIP_LINEAR: *out = lin ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_LINEAR; return true;
	default: return false;
	}
}

static uint32_t sampler_create(tb_device *dev, const tb_sampler_desc *d)
{
	gl_state *s = S(dev);
	GLint min, mag, ws, wt, wr;
	if (!gl_min_filter(d->min_filter, d->mip_filter, &min)) {
		tb__device_fail(dev, "sampler: invalid min filter %d / mip filter %d", (int)d->min_filter,
				(int)d->mip_filter);
		return 0;
	}
	if (d->mag_filter != TB_FILTER_NEAREST && d->mag_filter != TB_FILTER_LINEAR) {
		tb__device_fail(dev, "sampler: invalid mag filter %d", (int)d->mag_filter);
		return 0;
	}
	mag = d->mag_filter == TB_FILTER_LINEAR ? GL_LINEAR : GL_NEAREST;
	if (!gl_wrap(d->wrap_s, &ws) || !gl_wrap(d->wrap_t, &wt) || !gl_wrap(d->wrap_r, &wr)) {
		tb__device_fail(dev, "sampler: invalid wrap mode (s %d, t %d, r %d)", (int)d->wrap_s, (int)d->wrap_t,
				(int)d->wrap_r);
		return 0;
	}
	if (d->seamless_cube && !s->has_seamless) {
		tb__device_fail(dev, "sampler: seamless cube filtering needs GL 3.2 or GL_ARB_seamless_cube_map");
		return 0;
	}
	if (d->max_anisotropy > 1 && !s->has_aniso) {
		tb__device_fail(dev, "sampler: anisotropy %g needs GL_ARB/EXT_texture_filter_anisotropic",
				(double)d->max_anisotropy);
		return 0;
	}
	uint32_t id = pool_add(&s->samplers);
	if (!id) {
		tb__device_fail(dev, "sampler: out of memory");
		return 0;
	}
	gl_sampler *smp = pool_get(&s->samplers, id);
	smp->seamless = d->seamless_cube;
	gl_clear_errors();
	glGenSamplers(1, &smp->name);
	glSamplerParameteri(smp->name, GL_TEXTURE_MIN_FILTER, min);
	glSamplerParameteri(smp->name, GL_TEXTURE_MAG_FILTER, mag);
	glSamplerParameteri(smp->name, GL_TEXTURE_WRAP_S, ws);
	glSamplerParameteri(smp->name, GL_TEXTURE_WRAP_T, wt);
	glSamplerParameteri(smp->name, GL_TEXTURE_WRAP_R, wr);
	glSamplerParameterfv(smp->name, GL_TEXTURE_BORDER_COLOR, d->border_color);
	glSamplerParameterf(smp->name, GL_TEXTURE_LOD_BIAS, d->lod_bias);
	glSamplerParameterf(smp->name, GL_TEXTURE_MIN_LOD, d->min_lod);
	glSamplerParameterf(smp->name, GL_TEXTURE_MAX_LOD, d->max_lod);
	if (s->has_aniso)
		glSamplerParameterf(smp->name, GL_TEXTURE_MAX_ANISOTROPY, d->max_anisotropy < 1 ? 1 : d->max_anisotropy);
	if (!gl_ok(dev, "sampler: create")) {
		sampler_destroy(dev, id);
		return 0;
	}
	return id;
}

static void sampler_destroy(tb_device *dev, uint32_t id)
{
	gl_sampler *smp = pool_get(&S(dev)->samplers, id);
	if (!smp)
		return;
	glDeleteSamplers(1, &smp->name);
	smp->used = false;
}

/* --- buffers -------------------------------------------------------------- */

static uint32_t buffer_create(tb_device *dev, const tb_buffer_desc *d)
{
	gl_state *s = S(dev);
	const char *label = d->label ? d->label : "";
	uint32_t id = pool_add(&s->buffers);
	if (!id) {
		tb__device_fail(dev, "buffer '%s': out of memory", label);
		return 0;
	}
	gl_buffer *b = pool_get(&s->buffers, id);
	snprintf(b->label, sizeof b->label, "%s", label);
	GLenum target = d->type == TB_BUFFER_INDEX ? GL_ELEMENT_ARRAY_BUFFER : GL_ARRAY_BUFFER;
	gl_clear_errors();
	glBindVertexArray(0);
	glGenBuffers(1, &b->name);
	glBindBuffer(target, b->name);
	glBufferData(target, (GLsizeiptr)d->size, d->data, GL_STATIC_DRAW);
	gl_label(s, GL_BUFFER, b->name, b->label);
	glBindBuffer(target, 0);
	char what[128];
	snprintf(what, sizeof what, "buffer '%s' (%zu bytes): create", b->label, d->size);
	if (!gl_ok(dev, what)) {
		buffer_destroy(dev, id);
		return 0;
	}
	return id;
}

static void buffer_destroy(tb_device *dev, uint32_t id)
{
	gl_buffer *b = pool_get(&S(dev)->buffers, id);
	if (!b)
		return;
	glDeleteBuffers(1, &b->name);
	b->used = false;
}

/* --- programs ------------------------------------------------------------- */

/* Appends to a growing string; false when out of memory. */
typedef struct strbuf {
	char *p;
	size_t len, cap;
} strbuf;

static bool sb_add(strbuf *b, const char *s, size_t n)
{
	if (b->len + n + 1 > b->cap) {
		size_t cap = (b->len + n + 1) * 2;
		char *p = realloc(b->p, cap);
		if (!p)
			return false;
		b->p = p;
		b->cap = cap;
	}
	memcpy(b->p + b->len, s, n);
	b->len += n;
	b->p[b->len] = 0;
	return true;
}

static bool sb_str(strbuf *b, const char *s)
{
	return sb_add(b, s, strlen(s));
}

/* The source adapted to this context: the #version line rewritten when the
 * context's GLSL is older than the source's, the extensions that older GLSL
 * needs, then the defines, then #line so compiler messages keep the file's
 * line numbers. NULL with the reason in dev->error. */
static char *adapt_source(tb_device *dev, const char *file, const char *src, const char *defines)
{
	gl_state *s = S(dev);
	const char *p = src;
	int line = 1;
	/* #version must be the first thing but comments and blank lines. */
	for (;;) {
		while (*p == ' ' || *p == '\t' || *p == '\r')
			p++;
		if (*p == '\n') {
			p++;
			line++;
		} else if (p[0] == '/' && p[1] == '/') {
			while (*p && *p != '\n')
				p++;
		} else {
			break;
		}
	}
	int src_version = 0;
	if (strncmp(p, "#version", 8) != 0 || sscanf(p + 8, "%d", &src_version) != 1) {
		tb__device_fail(dev, "shader %s: no '#version N' line at the start", file);
		return NULL;
	}
	const char *rest = strchr(p, '\n');
	rest = rest ? rest + 1 : p + strlen(p);
	char head[256];
	head[0] = 0;
	if (s->glsl < src_version) {
		int target = s->glsl;
		if (target < 330) {
			tb__device_unsupported(dev, "shader %s: GLSL %d, the context has only %d", file, src_version, s->glsl);
			return NULL;
		}
		if (target < 420 && !s->has_420pack) {
			tb__device_unsupported(dev, "shader %s: needs GL_ARB_shading_language_420pack (layout(binding)) on GLSL %d",
					file, target);
			return NULL;
		}
		if (target < 410 && !s->has_sso) {
			tb__device_unsupported(dev, "shader %s: needs GL_ARB_separate_shader_objects (layout(location) on "
					"varyings) on GLSL %d", file, target);
			return NULL;
		}
		snprintf(head, sizeof head, "#version %d core\n%s%s", target,
			 target < 420 ? "#extension GL_ARB_shading_language_420pack : require\n" : "",
			 target < 410 ? "#extension GL_ARB_separate_shader_objects : require\n" : "");
	}
	char line_directive[32];
	snprintf(line_directive, sizeof line_directive, "#line %d\n", line + 1);
	strbuf b = { 0 };
	/* Unchanged: everything up to and including the #version line. */
	bool ok = head[0] ? sb_str(&b, head) : sb_add(&b, src, (size_t)(rest - src));
	if (ok && defines && defines[0]) {
		ok = sb_str(&b, defines);
		if (ok && defines[strlen(defines) - 1] != '\n')
			ok = sb_str(&b, "\n");
	}
	ok = ok && sb_str(&b, line_directive) && sb_str(&b, rest);
	if (!ok) {
		free(b.p);
		tb__device_fail(dev, "shader %s: out of memory", file);
		return NULL;
	}
	return b.p;
}

static GLuint compile(tb_device *dev, GLenum stage, const char *file, const char *src, const char *defines)
{
	char *text = adapt_source(dev, file, src, defines);
	if (!text)
		return 0;
	GLuint sh = glCreateShader(stage);
	const GLchar *srcs[] = { text };
	glShaderSource(sh, 1, srcs, NULL);
	glCompileShader(sh);
	free(text);
	GLint ok = 0;
	glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
	if (!ok) {
		char log[TB_ERR_LEN];
		log[0] = 0;
		glGetShaderInfoLog(sh, sizeof log, NULL, log);
		glDeleteShader(sh);
		tb__device_fail(dev, "shader %s (GLSL %d): compile failed: %s", file, S(dev)->glsl, log);
		return 0;
	}
	return sh;
}

/* Fixed-function attribute locations (render.h's convention). */
enum { FF_POSITION = 0, FF_TEXCOORD = 1, FF_COLOR = 2, FF_NORMAL = 3, FF_LOCATIONS = 4 };

/* Checks a fixed-function description: modes known, attributes at the
 * convention's locations with sizes the legacy pointers accept, a position. */
static bool fixed_desc_ok(tb_device *dev, const tb_program_desc *d, const char *label)
{
	const tb_fixed_desc *f = &d->fixed;
	if (f->texenv < TB_TEXENV_REPLACE || f->texenv > TB_TEXENV_BLEND)
		return tb__device_fail(dev, "program %s: unknown texture environment mode %d", label, (int)f->texenv);
	if (f->texgen < TB_TEXGEN_NONE || f->texgen > TB_TEXGEN_REFLECTION_MAP)
		return tb__device_fail(dev, "program %s: unknown texgen mode %d", label, (int)f->texgen);
	static const char *const names[FF_LOCATIONS] = { "position", "texture coordinate", "colour", "normal" };
	static const int min_c[FF_LOCATIONS] = { 2, 1, 3, 3 }, max_c[FF_LOCATIONS] = { 4, 4, 4, 3 };
	bool seen[FF_LOCATIONS] = { false };
	for (int i = 0; i < TB_MAX_ATTRIBS && d->attribs[i].components; i++) {
		const tb_vertex_attrib *a = &d->attribs[i];
		if (a->location >= FF_LOCATIONS)
			return tb__device_fail(dev, "program %s (fixed function): attribute %d at location %d; the "
						    "convention has 0 position, 1 texture coordinate, 2 colour, 3 normal",
					       label, i, a->location);
		if (seen[a->location])
			return tb__device_fail(dev, "program %s (fixed function): two attributes at location %d (%s)",
					       label, a->location, names[a->location]);
		seen[a->location] = true;
		if (a->components < min_c[a->location] || a->components > max_c[a->location])
			return tb__device_fail(dev, "program %s (fixed function): %s (location %d) with %d components, "
						    "expected %d..%d", label, names[a->location], a->location,
					       a->components, min_c[a->location], max_c[a->location]);
	}
	if (!seen[FF_POSITION])
		return tb__device_fail(dev, "program %s (fixed function): no position attribute (location 0)", label);
	return true;
}

/* A fixed-function program: the description (modes, layout) and a VAO of
 * its own for the legacy arrays; no GL program object. */
static uint32_t fixed_program_create(tb_device *dev, const tb_program_desc *d, const char *label)
{
	gl_state *s = S(dev);
	if (!s->compat) {
		tb__device_unsupported(dev, "program %s: fixed-function texturing needs a compatibility profile "
					    "(backend gl:compat)", label);
		return 0;
	}
	if (!fixed_desc_ok(dev, d, label))
		return 0;
	uint32_t id = pool_add(&s->programs);
	if (!id) {
		tb__device_fail(dev, "program %s: out of memory", label);
		return 0;
	}
	gl_program *p = pool_get(&s->programs, id);
	p->fixed = true;
	p->desc = *d;
	p->desc.technique = p->desc.name = p->desc.defines = NULL;
	snprintf(p->label, sizeof p->label, "%s", label);
	gl_clear_errors();
	glGenVertexArrays(1, &p->vao);
	char what[200];
	snprintf(what, sizeof what, "program %s (fixed function): create", label);
	if (!gl_ok(dev, what)) {
		program_destroy(dev, id);
		return 0;
	}
	return id;
}

/* GLSL from code->vs / fs, adapted to the context; the SPIR-V (render.c's
 * reflection) is not used: the driver compiles the GLSL itself. */
static uint32_t program_create(tb_device *dev, const tb_program_desc *d, const tb__shader_code *code)
{
	gl_state *s = S(dev);
	const char *vs_src = code->vs, *fs_src = code->fs;
	char label[160];
	if (d->fixed.enabled && !d->technique && !d->name)
		snprintf(label, sizeof label, "fixed-function");
	else
		snprintf(label, sizeof label, "%s/%s", d->technique ? d->technique : "", d->name ? d->name : "");
	if (d->fixed.enabled)
		return fixed_program_create(dev, d, label);
	if (!vs_src || !fs_src) {
		tb__device_fail(dev, "program %s: no shader sources and no fixed-function stage", label);
		return 0;
	}
	char vs_file[176], fs_file[176];
	snprintf(vs_file, sizeof vs_file, "%s.vert", label);
	snprintf(fs_file, sizeof fs_file, "%s.frag", label);
	gl_clear_errors();
	GLuint vs = compile(dev, GL_VERTEX_SHADER, vs_file, vs_src, d->defines);
	if (!vs)
		return 0;
	GLuint fs = compile(dev, GL_FRAGMENT_SHADER, fs_file, fs_src, d->defines);
	if (!fs) {
		glDeleteShader(vs);
		return 0;
	}
	GLuint prog = glCreateProgram();
	glAttachShader(prog, vs);
	glAttachShader(prog, fs);
	glLinkProgram(prog);
	glDetachShader(prog, vs);
	glDetachShader(prog, fs);
	glDeleteShader(vs);
	glDeleteShader(fs);
	GLint linked = 0;
	glGetProgramiv(prog, GL_LINK_STATUS, &linked);
	if (!linked) {
		char log[TB_ERR_LEN];
		log[0] = 0;
		glGetProgramInfoLog(prog, sizeof log, NULL, log);
		glDeleteProgram(prog);
		tb__device_fail(dev, "program %s (%s + %s): link failed: %s", label, vs_file, fs_file, log);
		return 0;
	}
	uint32_t id = pool_add(&s->programs);
	if (!id) {
		glDeleteProgram(prog);
		tb__device_fail(dev, "program %s: out of memory", label);
		return 0;
	}
	gl_program *p = pool_get(&s->programs, id);
	p->program = prog;
	p->desc = *d;
	snprintf(p->label, sizeof p->label, "%s", label);
	p->desc.technique = p->desc.name = p->desc.defines = NULL;
	GLint blocks = 0;
	glGetProgramiv(prog, GL_ACTIVE_UNIFORM_BLOCKS, &blocks);
	for (GLint i = 0; i < blocks; i++) {
		GLint binding = -1, size = 0;
		glGetActiveUniformBlockiv(prog, (GLuint)i, GL_UNIFORM_BLOCK_BINDING, &binding);
		glGetActiveUniformBlockiv(prog, (GLuint)i, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
		if (binding == 0 && size > p->block_size)
			p->block_size = size;
	}
	if (p->block_size > TB_MAX_UNIFORM_BYTES) /* render.c's reflection allowed it; GL pads more */
		p->block_size = TB_MAX_UNIFORM_BYTES;
	glGenVertexArrays(1, &p->vao);
	glBindVertexArray(p->vao);
	for (int i = 0; i < TB_MAX_ATTRIBS && d->attribs[i].components; i++)
		glEnableVertexAttribArray((GLuint)d->attribs[i].location);
	glBindVertexArray(0);
	gl_label(s, GL_PROGRAM, p->program, p->label);
	char what[200];
	snprintf(what, sizeof what, "program %s: create", label);
	if (!gl_ok(dev, what)) {
		program_destroy(dev, id);
		return 0;
	}
	return id;
}

static void program_destroy(tb_device *dev, uint32_t id)
{
	gl_program *p = pool_get(&S(dev)->programs, id);
	if (!p)
		return;
	if (p->program)
		glDeleteProgram(p->program);
	if (p->vao)
		glDeleteVertexArrays(1, &p->vao);
	p->used = false;
}

/* --- targets -------------------------------------------------------------- */

static uint32_t target_create(tb_device *dev, const tb__target_call *d)
{
	gl_state *s = S(dev);
	gl_texture *t = NULL;
	int w = d->width, h = d->height;
	if (d->texture && !(t = get_texture(dev, d->texture, "render target")))
		return 0;
	GLint max_rb = 0;
	glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
	if (w > max_rb || h > max_rb) {
		tb__device_fail(dev, "render target %dx%d exceeds GL_MAX_RENDERBUFFER_SIZE %d", w, h, max_rb);
		return 0;
	}
	uint32_t id = pool_add(&s->targets);
	if (!id) {
		tb__device_fail(dev, "render target: out of memory");
		return 0;
	}
	gl_target *g = pool_get(&s->targets, id);
	g->width = w;
	g->height = h;
	g->texture = d->texture;
	g->face = d->face;
	g->level = d->level;
	gl_clear_errors();
	glGenFramebuffers(1, &g->fbo);
	glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
	if (t) {
		glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, face_target(t, d->face), t->name, d->level);
	} else {
		glGenRenderbuffers(1, &g->color_rb);
		glBindRenderbuffer(GL_RENDERBUFFER, g->color_rb);
		glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
		glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g->color_rb);
	}
	glGenRenderbuffers(1, &g->depth_rb);
	glBindRenderbuffer(GL_RENDERBUFFER, g->depth_rb);
	glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h); /* as Vulkan's and the reference's */
	glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g->depth_rb);
	glBindRenderbuffer(GL_RENDERBUFFER, 0);
	const GLenum draw = GL_COLOR_ATTACHMENT0;
	glDrawBuffers(1, &draw);
	glReadBuffer(GL_COLOR_ATTACHMENT0);
	GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
	glBindFramebuffer(GL_FRAMEBUFFER, 0); /* targets are made outside passes */
	char what[160];
	if (t)
		snprintf(what, sizeof what, "render target on texture '%s' face %d level %d (%dx%d)", t->label,
			 d->face, d->level, w, h);
	else
		snprintf(what, sizeof what, "render target %dx%d", w, h);
	if (!gl_ok(dev, what)) {
		target_destroy(dev, id);
		return 0;
	}
	if (status != GL_FRAMEBUFFER_COMPLETE) {
		tb__device_fail(dev, "%s: framebuffer incomplete (%s)", what, fbo_status_name(status));
		target_destroy(dev, id);
		return 0;
	}
	return id;
}

static gl_target *get_target(tb_device *dev, uint32_t id, const char *op)
{
	gl_target *g = pool_get(&S(dev)->targets, id);
	if (!g)
		tb__device_fail(dev, "%s: internal error: GL render target %u does not exist", op, id);
	return g;
}

static bool target_read(tb_device *dev, uint32_t id, uint8_t *rgba)
{
	gl_target *g = get_target(dev, id, "target read");
	if (!g)
		return false;
	gl_clear_errors();
	glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo);
	glReadPixels(0, 0, g->width, g->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
	glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
	char what[64];
	snprintf(what, sizeof what, "target read: render target %u", id);
	return gl_ok(dev, what);
}

static void target_destroy(tb_device *dev, uint32_t id)
{
	gl_target *g = pool_get(&S(dev)->targets, id);
	if (!g)
		return;
	glDeleteFramebuffers(1, &g->fbo);
	if (g->color_rb)
		glDeleteRenderbuffers(1, &g->color_rb);
	if (g->depth_rb)
		glDeleteRenderbuffers(1, &g->depth_rb);
	g->used = false;
}

/* --- frames, passes, draws ------------------------------------------------ */

static bool frame_begin(tb_device *dev)
{
	gl_state *s = S(dev);
	if (tb__test_api_misuse())
		glEnable(0x1234); /* GL_INVALID_ENUM, for KHR_debug to report (cleared below) */
	gl_clear_errors();
	s->timing = s->trusted_timer && !dev->pipelined;
	if (s->timing)
		glBeginQuery(GL_TIME_ELAPSED, s->query);
	return gl_ok(dev, "frame begin");
}

static bool pass_begin(tb_device *dev, uint32_t id, const float clear_rgba[4])
{
	gl_target *g = get_target(dev, id, "pass begin");
	if (!g)
		return false;
	const float *c = clear_rgba;
	gl_clear_errors();
	glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
	glViewport(0, 0, g->width, g->height);
	glDisable(GL_SCISSOR_TEST);
	glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
	glDepthMask(GL_TRUE);
	glClearColor(c[0], c[1], c[2], c[3]);
	glClearDepth(1.0);
	glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
	char what[64];
	snprintf(what, sizeof what, "pass begin: render target %u", id);
	return gl_ok(dev, what);
}

/* GL's one seamless-cube switch: 1 on, 0 off, -1 (no cube texture) off. */
static void set_seamless(gl_state *s, int seamless)
{
	int on = seamless == 1;
	if (s->has_seamless && on != s->seamless_on) {
		if (on)
			glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
		else
			glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
		s->seamless_on = on;
	}
}

/* Levels base..base+count-1 of texture t, bound on the active unit, are
 * what it samples (checked by render.c). */
static void set_levels(const gl_texture *t, int base, int count)
{
	if (base != 0 || count != t->desc.levels) {
		glTexParameteri(t->target, GL_TEXTURE_BASE_LEVEL, base);
		glTexParameteri(t->target, GL_TEXTURE_MAX_LEVEL, base + count - 1);
	}
}

/* After a draw: the textures of bindings 0..n-1 (on units unit0 + i,
 * still bound) back to their whole level range. */
static void reset_levels(gl_state *s, const tb__draw_call *d, int n, GLuint unit0)
{
	for (int i = 0; i < n; i++) {
		const tb__draw_binding *b = &d->textures[i];
		gl_texture *t = b->texture ? pool_get(&s->textures, b->texture) : NULL;
		if (!t || (b->base == 0 && b->count == t->desc.levels))
			continue;
		glActiveTexture(GL_TEXTURE0 + unit0 + (GLuint)i);
		glTexParameteri(t->target, GL_TEXTURE_BASE_LEVEL, 0);
		glTexParameteri(t->target, GL_TEXTURE_MAX_LEVEL, t->desc.levels - 1);
	}
}

/* The texture and sampler of binding b, looked up by their GL pools. */
static bool resolve_binding(tb_device *dev, const tb__draw_binding *b, gl_texture **tex, gl_sampler **sampler)
{
	gl_state *s = S(dev);
	*tex = pool_get(&s->textures, b->texture);
	*sampler = pool_get(&s->samplers, b->sampler);
	return (*tex && *sampler) ||
	       tb__device_fail(dev, "draw: internal error: GL texture %u / sampler %u does not exist", b->texture,
			       b->sampler);
}

/* Binds the draw's textures and samplers to units 1..; sets the seamless
 * switch from the cube samplers and each binding's level range. Every
 * binding is resolved before any state changes. */
static bool bind_textures(tb_device *dev, const tb__draw_call *d)
{
	gl_state *s = S(dev);
	int seamless = -1; /* -1: no cube texture */
	int seamless_from = 0;
	gl_texture *tex[TB_MAX_TEXTURES] = { 0 };
	gl_sampler *smp[TB_MAX_TEXTURES] = { 0 };
	for (int i = 0; i < TB_MAX_TEXTURES; i++) {
		GLuint unit = (GLuint)(1 + i);
		if (!d->textures[i].texture)
			continue;
		if (!resolve_binding(dev, &d->textures[i], &tex[i], &smp[i]))
			return false;
		if (tex[i]->target == GL_TEXTURE_CUBE_MAP) {
			int want = smp[i]->seamless ? 1 : 0;
			if (seamless >= 0 && want != seamless)
				return tb__device_fail(dev, "draw: cube textures at bindings %d and %u ask for different "
							    "seamless filtering; GL has one global switch",
						       seamless_from, unit);
			seamless = want;
			seamless_from = (int)unit;
		}
	}
	for (int i = 0; i < TB_MAX_TEXTURES; i++) {
		GLuint unit = (GLuint)(1 + i);
		glActiveTexture(GL_TEXTURE0 + unit);
		if (!tex[i]) {
			glBindTexture(GL_TEXTURE_2D, 0);
			glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
			glBindSampler(unit, 0);
			continue;
		}
		gl_texture *t = tex[i];
		glBindTexture(t->target == GL_TEXTURE_CUBE_MAP ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP, 0);
		glBindTexture(t->target, t->name);
		glBindSampler(unit, smp[i]->name);
		set_levels(t, d->textures[i].base, d->textures[i].count);
	}
	set_seamless(s, seamless);
	return true;
}

/* Copies the uniforms into the next slot of the ring, zero up to the
 * block's size, and binds it at 0. */
static void bind_uniforms(gl_state *s, const tb__draw_call *d, const gl_program *p)
{
	size_t size = d->uniforms ? d->uniforms_size : 0;
	size_t block = d->block_size > (size_t)p->block_size ? d->block_size : (size_t)p->block_size;
	size_t bind = size > block ? size : block;
	if (bind == 0)
		return;
	bind = (bind + 15) / 16 * 16;
	if (s->ubo_offset + s->ubo_slot > s->ubo_size) {
		/* Orphan: the driver keeps the old storage for draws in flight. */
		glBindBuffer(GL_UNIFORM_BUFFER, s->ubo);
		glBufferData(GL_UNIFORM_BUFFER, s->ubo_size, NULL, GL_STREAM_DRAW);
		s->ubo_offset = 0;
	}
	if (size)
		memcpy(s->staging, d->uniforms, size);
	memset(s->staging + size, 0, bind - size);
	glBindBuffer(GL_UNIFORM_BUFFER, s->ubo);
	/* Unsynchronized: slots are written once between orphanings, so no
	 * draw in flight reads this one (glBufferSubData would make llvmpipe
	 * flush and wait for the scene on every draw). */
	void *dst = glMapBufferRange(GL_UNIFORM_BUFFER, s->ubo_offset, (GLsizeiptr)bind,
				     GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_RANGE_BIT | GL_MAP_UNSYNCHRONIZED_BIT);
	if (dst) {
		memcpy(dst, s->staging, bind);
		glUnmapBuffer(GL_UNIFORM_BUFFER);
	}
	glBindBufferRange(GL_UNIFORM_BUFFER, 0, s->ubo, s->ubo_offset, (GLsizeiptr)bind);
	s->ubo_offset += s->ubo_slot;
}

/* Depth and blend state of program p, then the draw call itself (the
 * program's VAO is bound, its vertex arrays set). */
static void raster_and_draw(const tb__draw_call *d, const gl_program *p, const gl_buffer *ib)
{
	if (p->desc.cull == TB_CULL_BACK || p->desc.cull == TB_CULL_FRONT) {
		glEnable(GL_CULL_FACE);
		glFrontFace(GL_CCW); /* the FBO's y is NDC's: counter-clockwise in NDC is front */
		glCullFace(p->desc.cull == TB_CULL_BACK ? GL_BACK : GL_FRONT);
	} else {
		glDisable(GL_CULL_FACE);
	}
	if (p->desc.depth_test) {
		glEnable(GL_DEPTH_TEST);
		glDepthFunc(GL_LESS);
		glDepthMask(GL_TRUE);
	} else {
		glDisable(GL_DEPTH_TEST);
	}
	if (p->desc.blend == TB_BLEND_ALPHA) {
		glEnable(GL_BLEND);
		glBlendEquation(GL_FUNC_ADD);
		glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
	} else {
		glDisable(GL_BLEND);
	}
	GLenum mode = p->desc.primitive == TB_PRIM_TRIANGLE_STRIP ? GL_TRIANGLE_STRIP : GL_TRIANGLES;
	if (ib) {
		glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ib->name);
		glDrawElements(mode, d->count, GL_UNSIGNED_INT, (const void *)((uintptr_t)d->first * 4));
	} else {
		glDrawArrays(mode, d->first, d->count);
	}
}

/* An all-zero matrix (the field left unset) means identity: a zero matrix
 * would collapse every vertex onto one point. */
static const GLfloat *matrix_or_identity(const float *m)
{
	static const GLfloat identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
	for (int i = 0; m && i < 16; i++)
		if (m[i] != 0)
			return m;
	return identity;
}

/* A fixed-function draw (gl:compat): no program object; the VBO feeds the
 * legacy arrays by render.h's locations; the draw's matrices; textures[0]
 * on unit 0 with its sampler, the program's texture environment and texgen;
 * lighting off. Everything switched on here is switched off again before
 * returning, so shader draws are unaffected. */
static bool draw_fixed(tb_device *dev, const tb__draw_call *d, const gl_program *p, const gl_buffer *vb,
		       const gl_buffer *ib)
{
	gl_state *s = S(dev);
	const tb_fixed_desc *f = &p->desc.fixed;
	gl_texture *t = NULL;
	gl_sampler *smp = NULL;
	if (d->textures[0].texture && !resolve_binding(dev, &d->textures[0], &t, &smp))
		return false;
	set_seamless(s, t && t->target == GL_TEXTURE_CUBE_MAP ? smp->seamless : -1);
	glUseProgram(0);

	/* Vertex arrays, in the program's own VAO; the current values stand in
	 * for absent attributes (they are undefined after an array draw). */
	glBindVertexArray(p->vao);
	glBindBuffer(GL_ARRAY_BUFFER, vb->name);
	glColor4f(1, 1, 1, 1);
	glNormal3f(0, 0, 1);
	glMultiTexCoord4f(GL_TEXTURE0, 0, 0, 0, 1);
	glClientActiveTexture(GL_TEXTURE0);
	for (int i = 0; i < TB_MAX_ATTRIBS && p->desc.attribs[i].components; i++) {
		const tb_vertex_attrib *a = &p->desc.attribs[i];
		const void *at = (const void *)(uintptr_t)a->offset;
		GLsizei stride = p->desc.stride;
		switch (a->location) {
		case FF_POSITION:
			glVertexPointer(a->components, GL_FLOAT, stride, at);
			glEnableClientState(GL_VERTEX_ARRAY);
			break;
		case FF_TEXCOORD:
			glTexCoordPointer(a->components, GL_FLOAT, stride, at);
			glEnableClientState(GL_TEXTURE_COORD_ARRAY);
			break;
		case FF_COLOR:
			glColorPointer(a->components, GL_FLOAT, stride, at);
			glEnableClientState(GL_COLOR_ARRAY);
			break;
		case FF_NORMAL:
			glNormalPointer(GL_FLOAT, stride, at);
			glEnableClientState(GL_NORMAL_ARRAY);
			break;
		default: break; /* fixed_desc_ok allowed no other location */
		}
	}

	/* Matrices (column-major, as glLoadMatrixf takes them). */
	glMatrixMode(GL_PROJECTION);
	glLoadMatrixf(matrix_or_identity(d->ff_projection));
	glMatrixMode(GL_MODELVIEW);
	glLoadMatrixf(matrix_or_identity(d->ff_modelview));
	glDisable(GL_LIGHTING);
	glDisable(GL_ALPHA_TEST);
	glDisable(GL_FOG);

	/* Unit 0: the texture, environment and coordinate generation. */
	glActiveTexture(GL_TEXTURE0);
	glMatrixMode(GL_TEXTURE);
	glLoadMatrixf(matrix_or_identity(d->ff_texture));
	glMatrixMode(GL_MODELVIEW);
	glDisable(GL_TEXTURE_2D);
	glDisable(GL_TEXTURE_CUBE_MAP);
	if (t) {
		static const GLint env_modes[] = {
			[TB_TEXENV_REPLACE] = GL_REPLACE, [TB_TEXENV_MODULATE] = GL_MODULATE,
			[TB_TEXENV_DECAL] = GL_DECAL, [TB_TEXENV_BLEND] = GL_BLEND,
		};
		glBindTexture(t->target == GL_TEXTURE_CUBE_MAP ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP, 0);
		glBindTexture(t->target, t->name);
		set_levels(t, d->textures[0].base, d->textures[0].count);
		glBindSampler(0, smp->name);
		glEnable(t->target);
		glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, env_modes[f->texenv]);
		glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, f->texenv_color);
		switch (f->texgen) {
		case TB_TEXGEN_OBJECT_LINEAR:
			glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
			glTexGenfv(GL_S, GL_OBJECT_PLANE, f->texgen_planes[0]);
			glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
			glTexGenfv(GL_T, GL_OBJECT_PLANE, f->texgen_planes[1]);
			glEnable(GL_TEXTURE_GEN_S);
			glEnable(GL_TEXTURE_GEN_T);
			break;
		case TB_TEXGEN_SPHERE_MAP:
			glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
			glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
			glEnable(GL_TEXTURE_GEN_S);
			glEnable(GL_TEXTURE_GEN_T);
			break;
		case TB_TEXGEN_REFLECTION_MAP:
			glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_REFLECTION_MAP);
			glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_REFLECTION_MAP);
			glTexGeni(GL_R, GL_TEXTURE_GEN_MODE, GL_REFLECTION_MAP);
			glEnable(GL_TEXTURE_GEN_S);
			glEnable(GL_TEXTURE_GEN_T);
			glEnable(GL_TEXTURE_GEN_R);
			break;
		default: break; /* NONE: coordinates from attribute 1 */
		}
	}

	raster_and_draw(d, p, ib);

	/* Back to the state shader draws and the other ops expect. */
	glDisable(GL_TEXTURE_GEN_S);
	glDisable(GL_TEXTURE_GEN_T);
	glDisable(GL_TEXTURE_GEN_R);
	if (t) {
		reset_levels(s, d, 1, 0);
		glDisable(t->target);
		glBindSampler(0, 0);
		glBindTexture(t->target, 0);
	}
	glDisableClientState(GL_VERTEX_ARRAY);
	glDisableClientState(GL_TEXTURE_COORD_ARRAY);
	glDisableClientState(GL_COLOR_ARRAY);
	glDisableClientState(GL_NORMAL_ARRAY);
	glBindVertexArray(0);
	char what[240];
	snprintf(what, sizeof what, "draw %s (fixed function, %s texture environment)", p->label,
		 f->texenv == TB_TEXENV_REPLACE ? "REPLACE" : f->texenv == TB_TEXENV_MODULATE ? "MODULATE"
			 : f->texenv == TB_TEXENV_DECAL ? "DECAL" : "BLEND");
	return gl_ok(dev, what);
}

static bool draw(tb_device *dev, const tb__draw_call *d)
{
	gl_state *s = S(dev);
	gl_program *p = pool_get(&s->programs, d->program);
	gl_buffer *vb = pool_get(&s->buffers, d->vertices);
	gl_buffer *ib = d->indices ? pool_get(&s->buffers, d->indices) : NULL;
	if (!p || !vb || (d->indices && !ib))
		return tb__device_fail(dev, "draw: internal error: GL program %u / buffers %u, %u do not exist",
				       d->program, d->vertices, d->indices);
	gl_clear_errors();
	if (p->fixed)
		return draw_fixed(dev, d, p, vb, ib);
	if (!bind_textures(dev, d))
		return false;
	glUseProgram(p->program);
	bind_uniforms(s, d, p);
	glBindVertexArray(p->vao);
	glBindBuffer(GL_ARRAY_BUFFER, vb->name);
	for (int i = 0; i < TB_MAX_ATTRIBS && p->desc.attribs[i].components; i++) {
		const tb_vertex_attrib *a = &p->desc.attribs[i];
		glVertexAttribPointer((GLuint)a->location, a->components, GL_FLOAT, GL_FALSE, p->desc.stride,
				      (const void *)(uintptr_t)a->offset);
	}
	raster_and_draw(d, p, ib);
	reset_levels(s, d, TB_MAX_TEXTURES, 1);
	glBindVertexArray(0);
	char what[200];
	snprintf(what, sizeof what, "draw %s", p->label);
	return gl_ok(dev, what);
}

static bool pass_end(tb_device *dev)
{
	glBindFramebuffer(GL_FRAMEBUFFER, 0);
	return gl_ok(dev, "pass end");
}

static bool frame_end(tb_device *dev, double *gpu_ms)
{
	gl_state *s = S(dev);
	*gpu_ms = -1;
	if (s->timing)
		glEndQuery(GL_TIME_ELAPSED);
	glFinish();
	if (s->timing) {
		GLuint64 ns = 0;
		glGetQueryObjectui64v(s->query, GL_QUERY_RESULT, &ns);
		*gpu_ms = (double)ns / 1e6;
	}
	s->timing = false;
	return gl_ok(dev, "frame end");
}

/* Pipelined: the frame flushed to the driver, not waited for. */
static bool frame_submit(tb_device *dev)
{
	glFlush();
	return gl_ok(dev, "frame submit");
}

static bool finish(tb_device *dev)
{
	glFinish();
	return gl_ok(dev, "finish");
}

/* --- ops tables ----------------------------------------------------------- */

#define GL_OPS_COMMON                                                                                                \
	.close = gl_close, .texture_create = texture_create, .texture_upload = texture_upload,                          \
	.texture_generate_mipmaps = texture_generate_mipmaps, .texture_read = texture_read,                            \
	.texture_destroy = texture_destroy, .sampler_create = sampler_create, .sampler_destroy = sampler_destroy,     \
	.buffer_create = buffer_create, .buffer_destroy = buffer_destroy, .program_create = program_create,          \
	.program_destroy = program_destroy, .target_create = target_create, .target_read = target_read,              \
	.target_destroy = target_destroy, .frame_begin = frame_begin, .pass_begin = pass_begin, .draw = draw,       \
	.pass_end = pass_end, .frame_end = frame_end, .frame_submit = frame_submit, .finish = finish

const tb_backend_ops tb__gl_osmesa_ops = {
	.name = "gl",
	.open = gl_open_osmesa,
	GL_OPS_COMMON,
};

const tb_backend_ops tb__gl_egl_ops = {
	.name = "gl:egl",
	.open = gl_open_egl,
	GL_OPS_COMMON,
};

/* OSMesa, compatibility profile: everything "gl" does, plus fixed function. */
const tb_backend_ops tb__gl_compat_ops = {
	.name = "gl:compat",
	.open = gl_open_compat,
	GL_OPS_COMMON,
};

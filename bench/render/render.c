/* render.c - the render layer: backend registry, defaults, handles and the
 * one validation layer every backend shares (sokol_gfx's model).
 *
 * The wrappers fill defaults (the only place they are filled), look every
 * handle up in its pool, check the call against the state machine (frame,
 * pass), the objects it names and their descriptions, and only then call the
 * ops table with the backend's own ids (render_impl.h). A refused call
 * changes nothing, so the device goes on as if it had not been made.
 *
 * Handles: each kind of object has a pool of slots; a handle is the slot's
 * index (bits 0..15) and the slot's generation (bits 16..31, 1..65535),
 * bumped each time the slot is given to a new object. A look-up is one
 * compare: the slot's current id equals the handle and it is alive. A freed
 * slot keeps its last id and name, so a handle used after its destroy says
 * which object it named; once the slot holds a new object, the old handle
 * is reported stale and never reaches the new one. Slots are reused last
 * freed first.
 *
 * Per-draw cost: one look-up per handle and a few compares per binding. What
 * would need a walk is done when the object is made: an index buffer's
 * largest index, a program's uniform block size and sampler bindings (its
 * SPIR-V, bench/render/spirv.c). Only a draw whose index buffer holds indices past
 * its vertex buffer walks its own index range (once per range).
 */
#include "bench/render/render_impl.h"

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

/* "vk:DEVICE": the device part is a word of a device's name or an index:
 * letters, digits and . _ - only, so that list syntax (',' '=' '|') and what
 * a file name (images/<backend>/) or a report's link would have to escape
 * never reach a backend's name; and not longer than the device keeps it. */
_Static_assert(sizeof(((struct tb_device *)0)->backend_name) > TB_BACKEND_NAME_MAX,
	       "tb_device.backend_name holds a TB_BACKEND_NAME_MAX name");
static bool vk_device_name(const char *name)
{
	const char *dev = name + 3;
	return strncmp(name, "vk:", 3) == 0 && dev[0] && strlen(name) <= TB_BACKEND_NAME_MAX &&
	       strspn(dev, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") == strlen(dev);
}

const tb_backend_ops *tb_backend_find(const char *name)
{
	if (vk_device_name(name))
		return &tb__vk_ops;
	for (size_t i = 0; i < sizeof backends / sizeof backends[0]; i++)
		if (strcmp(backends[i].name, name) == 0)
			return backends[i].ops;
	return NULL;
}

const char *tb_backend_names(void)
{
	return "gl, gl:egl, gl:compat, vk, vk:DEVICE, null";
}

/* --- pools ---------------------------------------------------------------- */

enum kind { K_TEXTURE, K_SAMPLER, K_BUFFER, K_PROGRAM, K_TARGET, K_COUNT };

static const char *const kind_names[K_COUNT] = { "texture", "sampler", "buffer", "program", "render target" };

#define SLOT_BITS 16
#define SLOT_MASK 0xffffu
#define MAX_SLOTS 0xffffu
#define NAME_LEN 112

typedef struct tex_info {
	tb_texture_desc desc; /* defaults filled; label NULL (see the slot's name) */
} tex_info;

typedef struct buf_info {
	tb_buffer_type type;
	size_t size;
	uint32_t *indices;      /* an index buffer's copy, for the rare walk */
	uint32_t count;         /* indices */
	uint32_t max_index;     /* the largest of them */
	int seen_first, seen_count; /* the last range walked ... */
	uint32_t seen_max;      /* ... and its largest index */
} buf_info;

typedef struct prog_info {
	int stride;
	bool fixed, attribs;    /* fixed function; has vertex attributes */
	size_t block_size;      /* rounded up to 16; 0: no uniform block */
	tb_texture_type samples[TB_MAX_TEXTURES]; /* at binding 1 + i; TB_TEXTURE_DEFAULT: nothing */
} prog_info;

typedef struct target_info {
	int width, height;
	uint32_t texture;       /* the handle of the texture it renders into; 0: its own image */
	int face, level;
	bool orphaned;          /* that texture was destroyed: no backend object any more */
} target_info;

typedef struct slot {
	uint32_t id;            /* the handle naming it now or last; 0: never used */
	bool alive;
	uint32_t backend;       /* the backend's id for the object */
	uint32_t next_free;
	size_t bytes;           /* device memory it takes (tb_device_memory) */
	char name[NAME_LEN];    /* how messages name it: "texture 'floor'", "vertex buffer 'quad'", ... */
	union {
		tex_info tex;
		buf_info buf;
		prog_info prog;
		target_info tgt;
	} u;
} slot;

typedef struct pool {
	slot *slots;            /* slots[0] is never used: id 0 is invalid */
	uint32_t cap, top;      /* allocated; highest index given out */
	uint32_t free_head;     /* last freed slot, 0: none */
} pool;

/* A destroy asked inside a frame, done after frame_end. */
typedef struct pending {
	enum kind kind;
	uint32_t backend;
} pending;

struct tb__validation {
	pool pools[K_COUNT];
	bool in_frame, in_pass;
	uint32_t pass_target;   /* handle of the open pass's target */
	uint32_t pass_texture;  /* the texture it renders into, 0: none */
	int pass_face, pass_level;
	pending *pending;
	size_t npending, cap_pending;
	size_t bytes[K_COUNT];  /* the live objects' memory, by kind (slot.bytes) */
};

/* A fresh slot for a new object of kind k (its generation bumped), not yet
 * alive; NULL with the reason when the pool is full. */
static slot *slot_new(tb_device *dev, enum kind k, const char *what)
{
	pool *p = &dev->val->pools[k];
	uint32_t i = p->free_head;
	if (i) {
		p->free_head = p->slots[i].next_free;
	} else {
		if (p->top == MAX_SLOTS) {
			tb__device_fail(dev, "%s: more than %u live %ss", what, MAX_SLOTS, kind_names[k]);
			return NULL;
		}
		if (p->top + 1 >= p->cap) {
			uint32_t cap = p->cap ? p->cap * 2 : 64;
			if (cap > MAX_SLOTS + 1)
				cap = MAX_SLOTS + 1;
			slot *s = realloc(p->slots, cap * sizeof *s);
			if (!s) {
				tb__device_fail(dev, "%s: out of memory for %u %s slots", what, cap, kind_names[k]);
				return NULL;
			}
			memset(s + p->cap, 0, (cap - p->cap) * sizeof *s);
			p->slots = s;
			p->cap = cap;
		}
		i = ++p->top;
	}
	slot *s = &p->slots[i];
	uint32_t gen = (s->id >> SLOT_BITS) + 1;
	if (gen > SLOT_MASK)
		gen = 1;
	memset(s, 0, sizeof *s);
	s->id = i | gen << SLOT_BITS;
	return s;
}

/* Gives a slot back (its id and name stay, for the messages of stale handles). */
/* The slot's object made: alive, its memory counted. */
static void slot_live(tb_device *dev, enum kind k, slot *s, size_t bytes)
{
	s->alive = true;
	s->bytes = bytes;
	dev->val->bytes[k] += bytes;
}

static void slot_free(tb_device *dev, enum kind k, slot *s)
{
	pool *p = &dev->val->pools[k];
	dev->val->bytes[k] -= s->bytes;
	s->bytes = 0;
	s->alive = false;
	s->backend = 0;
	s->next_free = p->free_head;
	p->free_head = s->id & SLOT_MASK;
}

/* The live object handle id names, or NULL with a message that says what
 * the handle is: 0, never given out, destroyed, or stale (its slot reused). */
static slot *get(tb_device *dev, enum kind k, uint32_t id, const char *op)
{
	const pool *p = &dev->val->pools[k];
	uint32_t i = id & SLOT_MASK, gen = id >> SLOT_BITS;
	slot *s = i && i <= p->top ? &p->slots[i] : NULL;
	if (s && s->id == id && s->alive)
		return s;
	const char *kind = kind_names[k];
	if (!id)
		tb__device_fail(dev, "%s: invalid %s handle 0", op, kind);
	else if (!s || gen == 0 || gen > s->id >> SLOT_BITS)
		tb__device_fail(dev, "%s: %s handle 0x%08x does not exist", op, kind, id);
	else if (s->id == id)
		tb__device_fail(dev, "%s: %s was destroyed (handle 0x%08x)", op, s->name, id);
	else if (s->alive)
		tb__device_fail(dev, "%s: stale %s handle 0x%08x: that %s was destroyed and its slot now holds %s", op,
				kind, id, kind, s->name);
	else
		tb__device_fail(dev, "%s: stale %s handle 0x%08x: that %s was destroyed", op, kind, id, kind);
	return NULL;
}

/* The live object handle id names, or NULL: for destroys, which ignore
 * handles that name nothing alive. */
static slot *find(tb_device *dev, enum kind k, uint32_t id)
{
	const pool *p = &dev->val->pools[k];
	uint32_t i = id & SLOT_MASK;
	slot *s = i && i <= p->top ? &p->slots[i] : NULL;
	return s && s->id == id && s->alive ? s : NULL;
}

static void backend_destroy(tb_device *dev, enum kind k, uint32_t backend)
{
	const tb_backend_ops *o = dev->ops;
	switch (k) {
	case K_TEXTURE: o->texture_destroy(dev, backend); break;
	case K_SAMPLER: o->sampler_destroy(dev, backend); break;
	case K_BUFFER: o->buffer_destroy(dev, backend); break;
	case K_PROGRAM: o->program_destroy(dev, backend); break;
	case K_TARGET: o->target_destroy(dev, backend); break;
	default: break;
	}
}

/* Destroys a backend object now, or after frame_end inside a frame (the
 * frame's recorded commands may still use it). */
static void release(tb_device *dev, enum kind k, uint32_t backend)
{
	struct tb__validation *v = dev->val;
	if (!backend)
		return;
	if (v->in_frame) {
		if (v->npending == v->cap_pending) {
			size_t cap = v->cap_pending ? v->cap_pending * 2 : 16;
			pending *p = realloc(v->pending, cap * sizeof *p);
			if (p) {
				v->pending = p;
				v->cap_pending = cap;
			}
		}
		if (v->npending < v->cap_pending) {
			v->pending[v->npending++] = (pending){ k, backend };
			return;
		}
		/* Out of memory for the queue: destroying now is the lesser evil. */
	}
	backend_destroy(dev, k, backend);
}

static void flush_pending(tb_device *dev)
{
	struct tb__validation *v = dev->val;
	for (size_t i = 0; i < v->npending; i++)
		backend_destroy(dev, v->pending[i].kind, v->pending[i].backend);
	v->npending = 0;
}

/* --- device --------------------------------------------------------------- */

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

void tb__device_debug(tb_device *dev, bool error, const char *kind, const char *text)
{
	tb_debug_report *d = &dev->debug;
	if (error)
		d->errors++;
	else
		d->warnings++;
	size_t used = strlen(d->text);
	if (used + 8 < sizeof d->text)
		snprintf(d->text + used, sizeof d->text - used, "%s: %s\n", kind, text);
}

void tb_device_debug_take(tb_device *dev, tb_debug_report *out)
{
	*out = dev->debug;
	memset(&dev->debug, 0, sizeof dev->debug);
}

bool tb_device_debugging(const tb_device *dev)
{
	return dev->debugging;
}

bool tb__test_api_misuse(void)
{
	const char *v = getenv("TB_TEST_API_MISUSE");
	return v && strcmp(v, "1") == 0;
}

void tb_device_clear_error(tb_device *dev)
{
	dev->error[0] = 0;
	dev->error_unsupported = false;
}

static void free_validation(struct tb__validation *v)
{
	if (!v)
		return;
	const pool *bufs = &v->pools[K_BUFFER];
	for (uint32_t i = 1; i <= bufs->top; i++)
		free(bufs->slots[i].u.buf.indices);
	for (int k = 0; k < K_COUNT; k++)
		free(v->pools[k].slots);
	free(v->pending);
	free(v);
}

tb_device *tb_device_open(const char *backend, const tb_device_opts *opts, char *err, size_t errlen)
{
	const tb_backend_ops *ops = tb_backend_find(backend);
	if (!ops) {
		snprintf(err, errlen, "unknown backend '%s' (allowed: %s)", backend, tb_backend_names());
		return NULL;
	}
	tb_device_opts o = opts ? *opts : (tb_device_opts){ 0 };
	if (vk_device_name(backend)) /* the device named in the backend's name wins over opts->device */
		o.device = backend + 3;
	if (!o.shader_dir)
		o.shader_dir = TB_SHADER_DIR;
	tb_device *dev = calloc(1, sizeof *dev);
	struct tb__validation *val = calloc(1, sizeof *val);
	if (!dev || !val) {
		snprintf(err, errlen, "out of memory opening backend '%s'", backend);
		free(dev);
		free(val);
		return NULL;
	}
	dev->ops = ops;
	dev->val = val;
	dev->shader_dir = o.shader_dir;
	dev->defines = o.defines;
	snprintf(dev->backend_name, sizeof dev->backend_name, "%s", backend);
	/* Fixed precision profile unless the backend knows better (Vulkan). */
	dev->caps.subpixel_bits = 8;
	dev->caps.subtexel_bits = 8;
	dev->caps.mipmap_bits = 6;
	dev->caps.max_anisotropy = 1;
	if (!ops->open(dev, &o)) {
		snprintf(err, errlen, "backend '%s' cannot start: %s", backend,
			 dev->error[0] ? dev->error : "no reason given");
		free_validation(val);
		free(dev);
		return NULL;
	}
	return dev;
}

/* The backend's close destroys every object it still holds, pending
 * destroys included. */
void tb_device_close(tb_device *dev)
{
	if (!dev)
		return;
	dev->ops->close(dev);
	free_validation(dev->val);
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

const char *tb_device_backend_name(const tb_device *dev)
{
	return dev->backend_name;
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
	if (d.cull == TB_CULL_DEFAULT)
		d.cull = TB_CULL_NONE;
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

/* --- checks shared by the wrappers ---------------------------------------- */

/* Objects are made outside passes. */
static bool outside_pass(tb_device *dev, const char *what)
{
	if (!dev->val->in_pass)
		return true;
	return tb__device_fail(dev, "%s: created inside a pass (make objects outside passes)", what);
}

/* Uploads and reads happen outside frames. */
static bool outside_frame(tb_device *dev, const char *op, const slot *s, const char *verb)
{
	const struct tb__validation *v = dev->val;
	if (!v->in_frame)
		return true;
	return tb__device_fail(dev, "%s: %s: inside a %s; %s happen outside frames (after tb_frame_end)", op, s->name,
			       v->in_pass ? "pass" : "frame", verb);
}

static bool check_face_level(tb_device *dev, const char *op, const slot *t, int face, int level)
{
	const tb_texture_desc *d = &t->u.tex.desc;
	int faces = d->type == TB_TEXTURE_CUBE ? 6 : 1;
	if (face < 0 || face >= faces)
		return tb__device_fail(dev, "%s: %s: face %d out of range (faces 0..%d)", op, t->name, face, faces - 1);
	if (level < 0 || level >= d->levels)
		return tb__device_fail(dev, "%s: %s: level %d out of range (levels 0..%d)", op, t->name, level,
				       d->levels - 1);
	return true;
}

static const char *type_name(tb_texture_type t)
{
	return t == TB_TEXTURE_CUBE ? "cube" : t == TB_TEXTURE_2D ? "2D" : "?";
}

/* --- textures ------------------------------------------------------------- */

tb_texture tb_make_texture(tb_device *dev, const tb_texture_desc *desc)
{
	tb_texture_desc d = tb_texture_desc_defaults(desc);
	const char *label = d.label ? d.label : "";
	char what[NAME_LEN];
	snprintf(what, sizeof what, "texture '%s'", label);
	if (!outside_pass(dev, what))
		return (tb_texture){ 0 };
	if (d.type != TB_TEXTURE_2D && d.type != TB_TEXTURE_CUBE) {
		tb__device_fail(dev, "%s: unknown type %d", what, (int)d.type);
		return (tb_texture){ 0 };
	}
	if (d.format != TB_FORMAT_RGBA8 && d.format != TB_FORMAT_RGB8) {
		tb__device_fail(dev, "%s: unknown format %d", what, (int)d.format);
		return (tb_texture){ 0 };
	}
	if (d.width <= 0 || d.height <= 0) {
		tb__device_fail(dev, "%s: size %dx%d, expected positive", what, d.width, d.height);
		return (tb_texture){ 0 };
	}
	int max = d.type == TB_TEXTURE_CUBE ? dev->caps.max_cube_size : dev->caps.max_texture_size;
	if (max > 0 && (d.width > max || d.height > max)) {
		tb__device_fail(dev, "%s: size %dx%d exceeds the device maximum %d", what, d.width, d.height, max);
		return (tb_texture){ 0 };
	}
	if (d.type == TB_TEXTURE_CUBE && d.width != d.height) {
		tb__device_fail(dev, "cube %s: faces must be square, got %dx%d", what, d.width, d.height);
		return (tb_texture){ 0 };
	}
	slot *s = slot_new(dev, K_TEXTURE, what);
	if (!s)
		return (tb_texture){ 0 };
	if (label[0])
		snprintf(s->name, sizeof s->name, "%s", what);
	else
		snprintf(s->name, sizeof s->name, "texture #%u", s->id & SLOT_MASK);
	d.label = label;
	s->backend = dev->ops->texture_create(dev, &d);
	if (!s->backend) {
		slot_free(dev, K_TEXTURE, s);
		return (tb_texture){ 0 };
	}
	d.label = NULL;
	s->u.tex.desc = d;
	size_t texels = 0;
	for (int l = 0; l < d.levels; l++)
		texels += (size_t)tb_level_size(d.width, l) * (size_t)tb_level_size(d.height, l);
	slot_live(dev, K_TEXTURE, s, texels * (d.type == TB_TEXTURE_CUBE ? 6 : 1) * (d.format == TB_FORMAT_RGB8 ? 3 : 4));
	return (tb_texture){ s->id };
}

bool tb_texture_upload(tb_device *dev, tb_texture tex, int face, int level, const uint8_t *rgba)
{
	const char *op = "texture upload";
	slot *t = get(dev, K_TEXTURE, tex.id, op);
	if (!t || !outside_frame(dev, op, t, "uploads") || !check_face_level(dev, op, t, face, level))
		return false;
	if (!rgba)
		return tb__device_fail(dev, "%s: %s face %d level %d: no data", op, t->name, face, level);
	return dev->ops->texture_upload(dev, t->backend, face, level, rgba);
}

bool tb_texture_generate_mipmaps(tb_device *dev, tb_texture tex)
{
	const char *op = "generate mipmaps";
	slot *t = get(dev, K_TEXTURE, tex.id, op);
	if (!t)
		return false;
	if (dev->val->in_pass)
		return tb__device_fail(dev, "%s: %s: inside a pass; mipmaps are generated outside passes", op, t->name);
	return dev->ops->texture_generate_mipmaps(dev, t->backend);
}

bool tb_texture_read(tb_device *dev, tb_texture tex, int face, int level, uint8_t *rgba)
{
	const char *op = "texture read";
	slot *t = get(dev, K_TEXTURE, tex.id, op);
	if (!t || !outside_frame(dev, op, t, "reads") || !check_face_level(dev, op, t, face, level))
		return false;
	if (!rgba)
		return tb__device_fail(dev, "%s: %s face %d level %d: no memory to read into", op, t->name, face,
				       level);
	if (!dev->ops->texture_read)
		return tb__device_fail(dev, "%s: not supported by backend '%s'", op, dev->backend_name);
	return dev->ops->texture_read(dev, t->backend, face, level, rgba);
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

/* Targets rendering into the texture lose their device objects now (they
 * fail from then on, naming the texture); the target handles stay for
 * their owners to destroy. */
static void orphan_targets(tb_device *dev, uint32_t tex)
{
	pool *p = &dev->val->pools[K_TARGET];
	for (uint32_t i = 1; i <= p->top; i++) {
		slot *g = &p->slots[i];
		if (g->alive && g->u.tgt.texture == tex && !g->u.tgt.orphaned) {
			release(dev, K_TARGET, g->backend);
			g->backend = 0;
			g->u.tgt.orphaned = true;
		}
	}
}

void tb_destroy_texture(tb_device *dev, tb_texture tex)
{
	slot *t = find(dev, K_TEXTURE, tex.id);
	if (!t)
		return;
	orphan_targets(dev, tex.id);
	release(dev, K_TEXTURE, t->backend);
	slot_free(dev, K_TEXTURE, t);
}

/* --- samplers ------------------------------------------------------------- */

static bool known_wrap(tb_wrap w)
{
	return w >= TB_WRAP_REPEAT && w <= TB_WRAP_MIRRORED_REPEAT;
}

tb_sampler tb_make_sampler(tb_device *dev, const tb_sampler_desc *desc)
{
	tb_sampler_desc d = tb_sampler_desc_defaults(desc);
	if (!outside_pass(dev, "sampler"))
		return (tb_sampler){ 0 };
	if ((d.min_filter != TB_FILTER_NEAREST && d.min_filter != TB_FILTER_LINEAR) || d.mip_filter < TB_MIP_NONE ||
	    d.mip_filter > TB_MIP_LINEAR) {
		tb__device_fail(dev, "sampler: invalid min filter %d / mip filter %d", (int)d.min_filter,
				(int)d.mip_filter);
		return (tb_sampler){ 0 };
	}
	if (d.mag_filter != TB_FILTER_NEAREST && d.mag_filter != TB_FILTER_LINEAR) {
		tb__device_fail(dev, "sampler: invalid mag filter %d", (int)d.mag_filter);
		return (tb_sampler){ 0 };
	}
	if (!known_wrap(d.wrap_s) || !known_wrap(d.wrap_t) || !known_wrap(d.wrap_r)) {
		tb__device_fail(dev, "sampler: invalid wrap mode (s %d, t %d, r %d)", (int)d.wrap_s, (int)d.wrap_t,
				(int)d.wrap_r);
		return (tb_sampler){ 0 };
	}
	if (d.seamless_cube && !dev->caps.seamless_cube) {
		tb__device_unsupported(dev, "sampler: seamless cube filtering asked, backend '%s' has none",
				       dev->backend_name);
		return (tb_sampler){ 0 };
	}
	if (d.max_anisotropy > dev->caps.max_anisotropy)
		d.max_anisotropy = dev->caps.max_anisotropy; /* GL and VK clamp the same way */
	slot *s = slot_new(dev, K_SAMPLER, "sampler");
	if (!s)
		return (tb_sampler){ 0 };
	snprintf(s->name, sizeof s->name, "sampler #%u", s->id & SLOT_MASK);
	s->backend = dev->ops->sampler_create(dev, &d);
	if (!s->backend) {
		slot_free(dev, K_SAMPLER, s);
		return (tb_sampler){ 0 };
	}
	slot_live(dev, K_SAMPLER, s, 0);
	return (tb_sampler){ s->id };
}

void tb_destroy_sampler(tb_device *dev, tb_sampler smp)
{
	slot *s = find(dev, K_SAMPLER, smp.id);
	if (s) {
		release(dev, K_SAMPLER, s->backend);
		slot_free(dev, K_SAMPLER, s);
	}
}

/* --- buffers -------------------------------------------------------------- */

tb_buffer tb_make_buffer(tb_device *dev, const tb_buffer_desc *desc)
{
	tb_buffer_desc d = tb_buffer_desc_defaults(desc);
	const char *label = d.label ? d.label : "";
	char what[NAME_LEN];
	snprintf(what, sizeof what, "%s '%s'", d.type == TB_BUFFER_INDEX ? "index buffer" : "buffer", label);
	if (!outside_pass(dev, what))
		return (tb_buffer){ 0 };
	if (d.type != TB_BUFFER_VERTEX && d.type != TB_BUFFER_INDEX) {
		tb__device_fail(dev, "%s: unknown type %d", what, (int)d.type);
		return (tb_buffer){ 0 };
	}
	if (!d.data || d.size == 0) {
		tb__device_fail(dev, "%s: no data (size %zu)", what, d.size);
		return (tb_buffer){ 0 };
	}
	if (d.type == TB_BUFFER_INDEX && d.size % 4) {
		tb__device_fail(dev, "%s: %zu bytes, not a whole number of uint32 indices", what, d.size);
		return (tb_buffer){ 0 };
	}
	uint32_t *indices = NULL, max = 0;
	if (d.type == TB_BUFFER_INDEX) {
		if (!(indices = malloc(d.size))) {
			tb__device_fail(dev, "%s: out of memory for %zu bytes", what, d.size);
			return (tb_buffer){ 0 };
		}
		memcpy(indices, d.data, d.size);
		for (size_t i = 0; i < d.size / 4; i++)
			max = indices[i] > max ? indices[i] : max;
	}
	slot *s = slot_new(dev, K_BUFFER, what);
	if (!s) {
		free(indices);
		return (tb_buffer){ 0 };
	}
	const char *kind = d.type == TB_BUFFER_INDEX ? "index buffer" : "vertex buffer";
	if (label[0])
		snprintf(s->name, sizeof s->name, "%s '%s'", kind, label);
	else
		snprintf(s->name, sizeof s->name, "%s #%u", kind, s->id & SLOT_MASK);
	d.label = label;
	s->backend = dev->ops->buffer_create(dev, &d);
	if (!s->backend) {
		free(indices);
		slot_free(dev, K_BUFFER, s);
		return (tb_buffer){ 0 };
	}
	s->u.buf = (buf_info){ .type = d.type, .size = d.size, .indices = indices, .count = (uint32_t)(d.size / 4),
			       .max_index = max, .seen_first = -1 };
	slot_live(dev, K_BUFFER, s, d.size);
	return (tb_buffer){ s->id };
}

void tb_destroy_buffer(tb_device *dev, tb_buffer buf)
{
	slot *s = find(dev, K_BUFFER, buf.id);
	if (s) {
		free(s->u.buf.indices);
		s->u.buf.indices = NULL;
		release(dev, K_BUFFER, s->backend);
		slot_free(dev, K_BUFFER, s);
	}
}

/* --- programs ------------------------------------------------------------- */

/* The source with `defines` inserted after the #version line and a #line
 * directive that keeps the compiler's line numbers those of the file. */
static char *with_defines(const char *src, const char *defines)
{
	const char *ver = strstr(src, "#version");
	const char *eol = ver ? strchr(ver, '\n') : NULL;
	size_t head = eol ? (size_t)(eol + 1 - src) : 0, n = strlen(src) + strlen(defines) + 32;
	int line = 1;
	for (size_t i = 0; i < head; i++)
		line += src[i] == '\n';
	char *out = malloc(n);
	if (out)
		snprintf(out, n, "%.*s%s\n#line %d\n%s", (int)head, src, defines, line, src + head);
	return out;
}

/* Compiles one stage to SPIR-V in the backend's flavour and takes from it
 * the uniform block and samplers into p. False with the reason. */
static bool reflect_stage(tb_device *dev, const char *label, char stage, const char *src, const char *defines,
			  uint32_t **words, size_t *count, prog_info *p)
{
	char err[TB_ERR_LEN];
	char *text = defines ? with_defines(src, defines) : NULL;
	if (defines && !text)
		return tb__device_fail(dev, "program '%s': out of memory", label);
	*words = tb__glsl_to_spirv(stage, text ? text : src, dev->ops->spirv_vulkan, count, err, sizeof err);
	free(text);
	if (!*words)
		return tb__device_fail(dev, "program '%s': %s", label, err);
	tb__spirv_info info;
	if (!tb__spirv_reflect(*words, *count, &info, err, sizeof err))
		return tb__device_fail(dev, "program '%s': %s shader: %s", label, stage == 'v' ? "vertex" : "fragment",
				       err);
	for (int i = 0; i < info.count; i++) {
		const tb__spirv_resource *r = &info.res[i];
		const char *what = r->sampler ? "sampler" : "uniform block";
		if (r->set != 0)
			return tb__device_fail(dev, "program '%s': %s '%s' in descriptor set %d; render.h binds set 0 "
						    "only", label, what, r->name, r->set);
		if (!r->sampler) {
			if (r->binding != 0)
				return tb__device_fail(dev, "program '%s': uniform block '%s' at binding %d; the "
							    "block is at binding 0", label, r->name, r->binding);
			if (r->size > TB_MAX_UNIFORM_BYTES)
				return tb__device_fail(dev, "program '%s': uniform block '%s' of %zu bytes, at most %d",
						       label, r->name, r->size, TB_MAX_UNIFORM_BYTES);
			size_t size = (r->size + 15) / 16 * 16;
			p->block_size = size > p->block_size ? size : p->block_size;
			continue;
		}
		if (r->binding < 1 || r->binding > TB_MAX_TEXTURES)
			return tb__device_fail(dev, "program '%s': sampler '%s' at binding %d: textures bind at 1..%d "
						    "(TB_MAX_TEXTURES units)", label, r->name, r->binding,
					       TB_MAX_TEXTURES);
		if (r->type != TB_TEXTURE_2D && r->type != TB_TEXTURE_CUBE)
			return tb__device_fail(dev, "program '%s': sampler '%s' at binding %d is neither a sampler2D "
						    "nor a samplerCube", label, r->name, r->binding);
		tb_texture_type *t = &p->samples[r->binding - 1];
		if (*t != TB_TEXTURE_DEFAULT && *t != r->type)
			return tb__device_fail(dev, "program '%s': binding %d is a %s sampler in one stage and a %s "
						    "one in the other", label, r->binding, type_name(*t),
					       type_name(r->type));
		*t = r->type;
	}
	return true;
}

/* Vertex attributes: 1..4 floats at locations 0..15, inside the stride. */
static bool attribs_ok(tb_device *dev, const tb_program_desc *d, const char *label, bool *any)
{
	*any = false;
	for (int i = 0; i < TB_MAX_ATTRIBS && d->attribs[i].components; i++) {
		const tb_vertex_attrib *a = &d->attribs[i];
		*any = true;
		if (a->components < 1 || a->components > 4 || a->location < 0 || a->location > 15 || a->offset < 0 ||
		    d->stride <= 0 || a->offset + 4 * a->components > d->stride)
			return tb__device_fail(dev, "program '%s': attribute %d (location %d, %d floats at offset %d) "
						    "does not fit stride %d (1..4 floats, locations 0..15)", label, i,
					       a->location, a->components, a->offset, d->stride);
	}
	return true;
}

tb_program tb_make_program(tb_device *dev, const tb_program_desc *desc)
{
	tb_program_desc d = tb_program_desc_defaults(desc);
	char label[NAME_LEN - 16];
	if (d.fixed.enabled && !d.technique && !d.name)
		snprintf(label, sizeof label, "fixed-function");
	else
		snprintf(label, sizeof label, "%s/%s", d.technique ? d.technique : "", d.name ? d.name : "");
	char what[NAME_LEN];
	snprintf(what, sizeof what, "program '%s'", label);
	prog_info info = { .stride = d.stride, .fixed = d.fixed.enabled };
	if (!outside_pass(dev, what))
		return (tb_program){ 0 };
	if (d.primitive != TB_PRIM_TRIANGLES && d.primitive != TB_PRIM_TRIANGLE_STRIP) {
		tb__device_fail(dev, "%s: unknown primitive %d", what, (int)d.primitive);
		return (tb_program){ 0 };
	}
	if (d.blend != TB_BLEND_NONE && d.blend != TB_BLEND_ALPHA) {
		tb__device_fail(dev, "%s: unknown blend mode %d", what, (int)d.blend);
		return (tb_program){ 0 };
	}
	if (!attribs_ok(dev, &d, label, &info.attribs))
		return (tb_program){ 0 };
	if (d.fixed.enabled && (!dev->caps.fixed_function || !dev->ops->program_create)) {
		tb__device_unsupported(dev, "fixed-function texturing needs a GL compatibility context (backend "
					    "gl:compat); backend '%s' has none", dev->backend_name);
		return (tb_program){ 0 };
	}
	tb__shader_code code = { 0 };
	char *vs = NULL, *fs = NULL, *defines = NULL;
	uint32_t *vs_spirv = NULL, *fs_spirv = NULL;
	uint32_t id = 0;
	if (!d.fixed.enabled) {
		vs = tb__load_shader(dev, d.technique, d.name, "vert");
		fs = vs ? tb__load_shader(dev, d.technique, d.name, "frag") : NULL;
		if (!fs)
			goto out;
		if (dev->defines) { /* the device's defines, then the program's own */
			size_t n = strlen(dev->defines) + (d.defines ? strlen(d.defines) : 0) + 2;
			if (!(defines = malloc(n))) {
				tb__device_fail(dev, "%s: out of memory", what);
				goto out;
			}
			snprintf(defines, n, "%s\n%s", dev->defines, d.defines ? d.defines : "");
			d.defines = defines;
		}
		if (!reflect_stage(dev, label, 'v', vs, d.defines, &vs_spirv, &code.vs_words, &info) ||
		    !reflect_stage(dev, label, 'f', fs, d.defines, &fs_spirv, &code.fs_words, &info))
			goto out;
		code = (tb__shader_code){ vs, fs, vs_spirv, fs_spirv, code.vs_words, code.fs_words };
	}
	slot *s = slot_new(dev, K_PROGRAM, what);
	if (!s)
		goto out;
	snprintf(s->name, sizeof s->name, "%s", what);
	s->backend = dev->ops->program_create(dev, &d, &code);
	if (!s->backend) {
		slot_free(dev, K_PROGRAM, s);
		goto out;
	}
	s->u.prog = info;
	slot_live(dev, K_PROGRAM, s, 0);
	id = s->id;
out:
	free(vs_spirv);
	free(fs_spirv);
	free(defines);
	free(vs);
	free(fs);
	return (tb_program){ id };
}

void tb_destroy_program(tb_device *dev, tb_program prog)
{
	slot *s = find(dev, K_PROGRAM, prog.id);
	if (s) {
		release(dev, K_PROGRAM, s->backend);
		slot_free(dev, K_PROGRAM, s);
	}
}

/* --- render targets ------------------------------------------------------- */

tb_target tb_make_target(tb_device *dev, const tb_target_desc *desc)
{
	const char *op = "render target";
	tb__target_call call = { desc->width, desc->height, 0, 0, 0 };
	const slot *t = NULL;
	if (!outside_pass(dev, op))
		return (tb_target){ 0 };
	if (desc->texture.id) {
		if (!(t = get(dev, K_TEXTURE, desc->texture.id, op)) ||
		    !check_face_level(dev, op, t, desc->face, desc->level))
			return (tb_target){ 0 };
		call = (tb__target_call){ tb_level_size(t->u.tex.desc.width, desc->level),
					  tb_level_size(t->u.tex.desc.height, desc->level), t->backend, desc->face,
					  desc->level };
	} else if (desc->width <= 0 || desc->height <= 0) {
		tb__device_fail(dev, "%s: size %dx%d, expected positive", op, desc->width, desc->height);
		return (tb_target){ 0 };
	}
	char tex_name[NAME_LEN];
	snprintf(tex_name, sizeof tex_name, "%s", t ? t->name : "");
	slot *s = slot_new(dev, K_TARGET, op); /* t may move no more: another pool */
	if (!s)
		return (tb_target){ 0 };
	if (t)
		snprintf(s->name, sizeof s->name, "render target #%u (%.72s face %d level %d)", s->id & SLOT_MASK,
			 tex_name, call.face, call.level);
	else
		snprintf(s->name, sizeof s->name, "render target #%u (%dx%d)", s->id & SLOT_MASK, call.width,
			 call.height);
	s->backend = dev->ops->target_create(dev, &call);
	if (!s->backend) {
		slot_free(dev, K_TARGET, s);
		return (tb_target){ 0 };
	}
	s->u.tgt = (target_info){ call.width, call.height, t ? desc->texture.id : 0, call.face, call.level, false };
	/* its depth buffer (D32F), and its own colour image unless it draws into a texture */
	size_t px = (size_t)call.width * (size_t)call.height;
	slot_live(dev, K_TARGET, s, px * 4 + (t ? 0 : px * 4));
	return (tb_target){ s->id };
}

/* The target handle names, with a device object behind it. */
static slot *get_target(tb_device *dev, uint32_t id, const char *op)
{
	slot *g = get(dev, K_TARGET, id, op);
	if (g && g->u.tgt.orphaned) {
		tb__device_fail(dev, "%s: %s: its texture was destroyed", op, g->name);
		return NULL;
	}
	return g;
}

bool tb_target_read(tb_device *dev, tb_target target, uint8_t *rgba)
{
	const char *op = "target read";
	slot *g = get_target(dev, target.id, op);
	if (!g || !outside_frame(dev, op, g, "reads"))
		return false;
	if (!rgba)
		return tb__device_fail(dev, "%s: %s: no memory to read into", op, g->name);
	return dev->ops->target_read(dev, g->backend, rgba);
}

void tb_destroy_target(tb_device *dev, tb_target target)
{
	slot *s = find(dev, K_TARGET, target.id);
	if (s) {
		release(dev, K_TARGET, s->backend);
		slot_free(dev, K_TARGET, s);
	}
}

/* --- frames and passes ---------------------------------------------------- */

bool tb_frame_begin(tb_device *dev)
{
	struct tb__validation *v = dev->val;
	if (v->in_frame)
		return tb__device_fail(dev, "frame begin: a frame is already open (call tb_frame_end first)");
	dev->pass_timed = 0;
	if (!dev->ops->frame_begin(dev))
		return false;
	v->in_frame = true;
	return true;
}

bool tb_pass_begin(tb_device *dev, tb_target target, const float clear_rgba[4])
{
	struct tb__validation *v = dev->val;
	const char *op = "pass begin";
	static const float black[4] = { 0, 0, 0, 0 };
	slot *g = get_target(dev, target.id, op);
	if (!g)
		return false;
	if (!v->in_frame)
		return tb__device_fail(dev, "%s: %s: outside a frame (call tb_frame_begin first)", op, g->name);
	if (v->in_pass) {
		const slot *open = find(dev, K_TARGET, v->pass_target);
		return tb__device_fail(dev, "%s: %s: a pass on %s is open (call tb_pass_end first)", op, g->name,
				       open ? open->name : "a destroyed render target");
	}
	if (!dev->ops->pass_begin(dev, g->backend, clear_rgba ? clear_rgba : black))
		return false;
	v->in_pass = true;
	v->pass_target = g->id;
	v->pass_texture = g->u.tgt.texture;
	v->pass_face = g->u.tgt.face;
	v->pass_level = g->u.tgt.level;
	return true;
}

bool tb_pass_end(tb_device *dev)
{
	struct tb__validation *v = dev->val;
	if (!v->in_pass)
		return tb__device_fail(dev, "pass end: no pass is open (call tb_pass_begin first)");
	bool ok = dev->ops->pass_end(dev);
	v->in_pass = false; /* the backend has closed it either way */
	v->pass_target = v->pass_texture = 0;
	return ok;
}

void tb_frame_abort(tb_device *dev)
{
	struct tb__validation *v = dev->val;
	char error[sizeof dev->error];
	double ignored;
	memcpy(error, dev->error, sizeof error);
	if (v->in_pass)
		tb_pass_end(dev);
	if (v->in_frame)
		tb_frame_end(dev, &ignored);
	memcpy(dev->error, error, sizeof error);
}

bool tb_frame_end(tb_device *dev, double *gpu_ms)
{
	struct tb__validation *v = dev->val;
	*gpu_ms = -1;
	if (!v->in_frame)
		return tb__device_fail(dev, "frame end: no frame is open (call tb_frame_begin first)");
	if (v->in_pass) {
		const slot *open = find(dev, K_TARGET, v->pass_target);
		return tb__device_fail(dev, "frame end: the pass on %s is not ended (call tb_pass_end first)",
				       open ? open->name : "a destroyed render target");
	}
	if (dev->pipelined) { /* the frame may still run: its destroys wait for tb_device_finish */
		bool ok = dev->ops->frame_submit(dev);
		v->in_frame = false;
		dev->pass_timed = 0;
		return ok;
	}
	bool ok = dev->ops->frame_end(dev, gpu_ms);
	v->in_frame = false; /* submitted (or failed) either way */
	flush_pending(dev);
	if (!ok || !dev->caps.timestamps_trusted)
		dev->pass_timed = 0;
	return ok;
}

bool tb_device_pipelines(const tb_device *dev)
{
	return dev->ops->frame_submit && dev->ops->finish;
}

bool tb_device_finish(tb_device *dev)
{
	if (dev->val->in_frame)
		return tb__device_fail(dev, "finish: a frame is open (call tb_frame_end first)");
	bool ok = !dev->pipelined || dev->ops->finish(dev);
	flush_pending(dev);
	return ok;
}

bool tb_device_set_pipelined(tb_device *dev, bool on)
{
	if (dev->val->in_frame)
		return tb__device_fail(dev, "set pipelined: a frame is open (call tb_frame_end first)");
	if (on && !tb_device_pipelines(dev))
		return false;
	bool ok = on || tb_device_finish(dev);
	dev->pipelined = on;
	return ok;
}

int tb_frame_pass_ms(const tb_device *dev, double *ms, int max)
{
	int n = dev->pass_timed < max ? dev->pass_timed : max;
	for (int i = 0; i < n; i++)
		ms[i] = dev->pass_ms[i];
	return dev->pass_timed;
}

/* --- draws ---------------------------------------------------------------- */

/* Index range [first, first + count) of ib against a vertex buffer of
 * `vertices` vertices: O(1) when the buffer's largest index fits; else the
 * range is walked (once per range) to find whether it holds one past them. */
static bool indices_fit(tb_device *dev, slot *ib, const slot *vb, int first, int count, size_t vertices)
{
	buf_info *b = &ib->u.buf;
	if (b->max_index < vertices)
		return true;
	if (b->seen_first != first || b->seen_count != count) {
		uint32_t m = 0;
		for (int i = first; i < first + count; i++)
			m = b->indices[i] > m ? b->indices[i] : m;
		b->seen_first = first;
		b->seen_count = count;
		b->seen_max = m;
	}
	if (b->seen_max < vertices)
		return true;
	for (int i = first; i < first + count; i++)
		if (b->indices[i] >= vertices)
			return tb__device_fail(dev, "draw: index %u at %d of %s is past the %zu vertices of %s",
					       b->indices[i], i, ib->name, vertices, vb->name);
	return true;
}

/* Binding i of draw d: handles, sampler, the pass's target, the program's
 * sampler type, the level range. */
static bool check_binding(tb_device *dev, const tb_draw_desc *d, const slot *prog, int i, tb__draw_binding *out)
{
	const struct tb__validation *v = dev->val;
	const tb_binding *b = &d->textures[i];
	const tb_level_range *r = &d->levels[i];
	const prog_info *p = &prog->u.prog;
	int unit = i + 1;
	if (r->base < 0 || r->base >= TB_MAX_LEVELS || r->count < 0 || r->count > TB_MAX_LEVELS)
		return tb__device_fail(dev, "draw: binding %d: base level %d, %d levels (expected base 0..%d, count "
					    "0..%d)", unit, r->base, r->count, TB_MAX_LEVELS - 1, TB_MAX_LEVELS);
	if (!b->texture.id) {
		if (r->base || r->count)
			return tb__device_fail(dev, "draw: binding %d: a level range (base %d, %d levels) without a "
						    "texture", unit, r->base, r->count);
		if (p->samples[i] != TB_TEXTURE_DEFAULT)
			return tb__device_fail(dev, "draw: %s samples a %s texture at binding %d; the draw binds none "
						    "there", prog->name, type_name(p->samples[i]), unit);
		*out = (tb__draw_binding){ 0 };
		return true;
	}
	if (p->fixed && i > 0)
		return tb__device_fail(dev, "draw: %s: fixed-function programs sample textures[0] only (unit 0); "
					    "textures[%d] is set", prog->name, i);
	const slot *t = get(dev, K_TEXTURE, b->texture.id, "draw");
	if (!t)
		return false;
	const tb_texture_desc *td = &t->u.tex.desc;
	if (!b->sampler.id)
		return tb__device_fail(dev, "draw: binding %d: %s without a sampler", unit, t->name);
	const slot *s = get(dev, K_SAMPLER, b->sampler.id, "draw");
	if (!s)
		return false;
	if (v->pass_texture == b->texture.id) {
		if (td->type == TB_TEXTURE_CUBE)
			return tb__device_fail(dev, "draw: binding %d: cube %s is sampled while its face %d level %d "
						    "is the pass's render target", unit, t->name, v->pass_face,
					       v->pass_level);
		return tb__device_fail(dev, "draw: binding %d: %s is sampled while its level %d is the pass's render "
					    "target", unit, t->name, v->pass_level);
	}
	if (!p->fixed && p->samples[i] != TB_TEXTURE_DEFAULT && p->samples[i] != td->type)
		return tb__device_fail(dev, "draw: binding %d: %s samples a %s texture there, %s is a %s texture",
				       unit, prog->name, type_name(p->samples[i]), t->name, type_name(td->type));
	int levels = td->levels;
	if (r->base >= levels)
		return tb__device_fail(dev, "draw: binding %d: base level %d outside %s's levels 0..%d", unit, r->base,
				       t->name, levels - 1);
	int rest = levels - r->base;
	if (r->count > rest)
		return tb__device_fail(dev, "draw: binding %d: %d levels from base level %d, %s has %d there "
					    "(expected 0..%d; 0: all of them)", unit, r->count, r->base, t->name, rest,
				       rest);
	*out = (tb__draw_binding){ t->backend, s->backend, r->base, r->count ? r->count : rest };
	return true;
}

bool tb_draw(tb_device *dev, const tb_draw_desc *desc)
{
	const struct tb__validation *v = dev->val;
	const slot *prog = get(dev, K_PROGRAM, desc->program.id, "draw");
	if (!prog)
		return false;
	const prog_info *p = &prog->u.prog;
	if (!v->in_pass)
		return tb__device_fail(dev, "draw: %s: outside a pass (call tb_pass_begin first)", prog->name);
	const slot *vb = get(dev, K_BUFFER, desc->vertices.id, "draw");
	if (!vb)
		return false;
	if (vb->u.buf.type != TB_BUFFER_VERTEX)
		return tb__device_fail(dev, "draw: %s: %s given as the vertex buffer", prog->name, vb->name);
	slot *ib = NULL;
	if (desc->indices.id) {
		if (!(ib = get(dev, K_BUFFER, desc->indices.id, "draw")))
			return false;
		if (ib->u.buf.type != TB_BUFFER_INDEX)
			return tb__device_fail(dev, "draw: %s: %s given as the index buffer", prog->name, ib->name);
	}
	if (desc->first < 0 || desc->count < 0)
		return tb__device_fail(dev, "draw: %s: first %d, count %d (expected >= 0)", prog->name, desc->first,
				       desc->count);
	size_t vertices = p->attribs ? vb->u.buf.size / (size_t)p->stride : SIZE_MAX;
	size_t end = (size_t)desc->first + (size_t)desc->count;
	if (ib) {
		if (end > ib->u.buf.count)
			return tb__device_fail(dev, "draw: %s: indices %d..%zu past the end of %s (%u indices)",
					       prog->name, desc->first, end - 1, ib->name, ib->u.buf.count);
		if (desc->count && !indices_fit(dev, ib, vb, desc->first, desc->count, vertices))
			return false;
	} else if (end > vertices) {
		return tb__device_fail(dev, "draw: %s: vertices %d..%zu past the end of %s (%zu vertices of %d bytes)",
				       prog->name, desc->first, end - 1, vb->name, vertices, p->stride);
	}
	if (desc->uniforms_size && !desc->uniforms)
		return tb__device_fail(dev, "draw: %s: %zu uniform bytes and no uniforms pointer", prog->name,
				       desc->uniforms_size);
	if (!p->fixed && desc->uniforms_size > p->block_size) {
		if (!p->block_size)
			return tb__device_fail(dev, "draw: %s: %zu uniform bytes, its shaders declare no uniform block",
					       prog->name, desc->uniforms_size);
		return tb__device_fail(dev, "draw: %s: %zu uniform bytes, its uniform block holds %zu", prog->name,
				       desc->uniforms_size, p->block_size);
	}
	tb__draw_call call = {
		.program = prog->backend,
		.vertices = vb->backend,
		.indices = ib ? ib->backend : 0,
		.first = desc->first,
		.count = desc->count,
		.uniforms = p->fixed ? NULL : desc->uniforms,
		.uniforms_size = p->fixed ? 0 : desc->uniforms_size,
		.block_size = p->block_size,
		.ff_modelview = desc->ff_modelview,
		.ff_projection = desc->ff_projection,
		.ff_texture = desc->ff_texture,
	};
	for (int i = 0; i < TB_MAX_TEXTURES; i++)
		if (!check_binding(dev, desc, prog, i, &call.textures[i]))
			return false;
	if (desc->count == 0)
		return true;
	return dev->ops->draw(dev, &call);
}

tb_memory tb_device_memory(const tb_device *dev)
{
	const size_t *b = dev->val->bytes;
	return (tb_memory){ .textures = b[K_TEXTURE], .targets = b[K_TARGET], .buffers = b[K_BUFFER] };
}

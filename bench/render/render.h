/* render.h - the render interface every technique draws through.
 *
 * One ops table per backend (gl, gl:egl, gl:compat, vk, null; vk:DEVICE is vk on
 * the device DEVICE names); techniques call the
 * tb_* wrappers below and never GL or Vulkan directly. Descriptions are
 * zero-initialised structs where 0 means "default"; the defaults are filled
 * in one place (tb_texture_desc_defaults, tb_sampler_desc_defaults, ... in
 * render.c), shared by every backend and by the CPU reference.
 *
 *   tb_device *dev = tb_device_open("vk", &(tb_device_opts){0}, err, sizeof err);
 *   tb_texture tex = tb_make_texture(dev, &(tb_texture_desc){ .width = 64, .height = 64 });
 *   tb_texture_upload(dev, tex, 0, 0, pixels);       // face 0, level 0, RGBA8
 *   ...
 *   tb_device_close(dev);
 *
 * Ownership: whoever creates destroys; destroying an invalid (id 0) or an
 * already destroyed handle is a no-op. A failed create or call returns 0 /
 * false and leaves the reason in tb_device_error().
 *
 * Handles: a slot index and the slot's generation packed in the id (as
 * sokol_gfx does), so a handle used after its object was destroyed, even
 * once its slot holds a new object, fails with a message naming the kind of
 * object instead of reaching the new one.
 *
 * Validation (render.c, the same checks and messages on every backend, one
 * O(1) look-up per handle; nothing walks indices or texels in a frame):
 * - Call order: frame_begin, then passes (pass_begin, draws, pass_end),
 *   then frame_end. Uploads and reads (tb_texture_upload, tb_texture_read,
 *   tb_target_read) happen outside a frame; mipmap generation outside a
 *   pass (between passes it is part of the frame); objects are made outside
 *   a pass. A destroy asked inside a frame takes effect for the handle at
 *   once and for the device object after frame_end.
 * - A draw must not sample the texture the pass renders into (for a cube,
 *   any of its faces); each bound texture needs a sampler, and its type must
 *   be the one the program samples at that binding; a texture the program
 *   samples must be bound.
 * - Buffers: an index buffer's largest index is recorded when it is made;
 *   a draw's index range must lie in the index buffer and its indices below
 *   the vertex buffer's vertex count (size / the program's stride), a
 *   non-indexed draw's vertices in the vertex buffer.
 * - Programs: shaders are compiled to SPIR-V once when made (reflection):
 *   one uniform block at binding 0 of at most TB_MAX_UNIFORM_BYTES,
 *   samplers at bindings 1..TB_MAX_TEXTURES; a draw's uniforms must fit the
 *   block (bytes the draw leaves out read as zero).
 * - Level ranges and faces are checked against the texture they name.
 *
 * Conventions shared by all backends and the reference:
 * - Texel data: RGBA8, tightly packed, row 0 is t = 0 (the first row in memory
 *   is sampled at the smallest t), level sizes max(1, size >> k).
 * - Cube faces are indexed +X, -X, +Y, -Y, +Z, -Z (0..5), as GL and Vulkan do.
 * - Clip space is GL's (z in [-1, 1]); the Vulkan shaders remap z under
 *   #ifdef VULKAN. Readback row 0 is the row at NDC y = -1 on every backend.
 * - Shaders: shaders/<technique>/<name>.vert|frag, GLSL 450, uniform block at
 *   binding 0 (std140), textures at bindings 1..TB_MAX_TEXTURES.
 * - Blending is (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) on all four channels. One
 *   GL device per process (the GL loader's pointers are global); several
 *   Vulkan devices are fine.
 */
#ifndef TB_RENDER_H
#define TB_RENDER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TB_MAX_LEVELS 16
#define TB_MAX_TEXTURES 4
#define TB_MAX_PASSES 16    /* passes per frame with their own GPU time */
#define TB_MAX_ATTRIBS 8
#define TB_MAX_UNIFORM_BYTES 4096
#define TB_ERR_LEN 512

/* Handles: 0 is invalid; else slot | generation << 16 (render.c owns them). */
typedef struct { uint32_t id; } tb_texture;
typedef struct { uint32_t id; } tb_sampler;
typedef struct { uint32_t id; } tb_buffer;
typedef struct { uint32_t id; } tb_program;
typedef struct { uint32_t id; } tb_target;

typedef enum { TB_TEXTURE_DEFAULT = 0, TB_TEXTURE_2D, TB_TEXTURE_CUBE } tb_texture_type;
typedef enum { TB_FILTER_DEFAULT = 0, TB_FILTER_NEAREST, TB_FILTER_LINEAR } tb_filter;
/* Mip filter: NONE gives the plain NEAREST / LINEAR min filters. */
typedef enum { TB_MIP_DEFAULT = 0, TB_MIP_NONE, TB_MIP_NEAREST, TB_MIP_LINEAR } tb_mip_filter;
typedef enum {
	TB_WRAP_DEFAULT = 0,
	TB_WRAP_REPEAT,
	TB_WRAP_CLAMP_TO_EDGE,
	TB_WRAP_CLAMP_TO_BORDER,
	TB_WRAP_MIRRORED_REPEAT,
} tb_wrap;
typedef enum { TB_BUFFER_DEFAULT = 0, TB_BUFFER_VERTEX, TB_BUFFER_INDEX } tb_buffer_type;
typedef enum { TB_PRIM_DEFAULT = 0, TB_PRIM_TRIANGLES, TB_PRIM_TRIANGLE_STRIP } tb_primitive;
typedef enum { TB_BLEND_DEFAULT = 0, TB_BLEND_NONE, TB_BLEND_ALPHA } tb_blend;
/* Face culling. Front faces wind counter-clockwise in NDC (x right, y up)
 * on every backend and in the reference. */
typedef enum { TB_CULL_DEFAULT = 0, TB_CULL_NONE, TB_CULL_BACK, TB_CULL_FRONT } tb_cull;
/* Texel formats. Data is always uploaded and read back as RGBA8; an RGB8
 * texture has no alpha: it samples (and reads back) alpha 1, and the
 * fixed-function texture environment uses its RGB formulas. */
typedef enum { TB_FORMAT_DEFAULT = 0, TB_FORMAT_RGBA8, TB_FORMAT_RGB8 } tb_format;

/* The optional fixed-function stage (GL 1.x texture environment and texture
 * coordinate generation). Only the gl:compat backend implements it; every
 * other backend fails such programs as unsupported (NOT_SUPPORTED). */
typedef enum {
	TB_TEXENV_DEFAULT = 0, /* MODULATE */
	TB_TEXENV_REPLACE,
	TB_TEXENV_MODULATE,
	TB_TEXENV_DECAL,
	TB_TEXENV_BLEND,
} tb_texenv_mode;
typedef enum {
	TB_TEXGEN_DEFAULT = 0, /* NONE: texture coordinates from attribute 1 */
	TB_TEXGEN_NONE,
	TB_TEXGEN_OBJECT_LINEAR,
	TB_TEXGEN_SPHERE_MAP,
	TB_TEXGEN_REFLECTION_MAP,
} tb_texgen_mode;

/* With enabled, a program has no shaders: vertex attributes follow the
 * fixed-function convention (location 0 position, 1 texture coordinate,
 * 2 colour RGBA, 3 normal), the draw's ff_modelview / ff_projection /
 * ff_texture are the matrices (all zero means identity), texture unit 0 is textures[0] (the
 * others must be empty), lighting is off, uniforms are ignored. */
typedef struct tb_fixed_desc {
	bool enabled;
	tb_texenv_mode texenv;
	float texenv_color[4];      /* GL_TEXTURE_ENV_COLOR, for BLEND */
	tb_texgen_mode texgen;      /* s, t (and r for reflection maps) */
	float texgen_planes[2][4];  /* OBJECT_LINEAR planes for s and t */
} tb_fixed_desc;

typedef struct tb_texture_desc {
	tb_texture_type type; /* default 2D */
	int width, height;    /* required; cube: width == height */
	int levels;           /* 0: the full chain down to 1x1 */
	tb_format format;     /* default RGBA8 */
	const char *label;
} tb_texture_desc;

typedef struct tb_sampler_desc {
	tb_filter mag_filter;     /* default LINEAR */
	tb_filter min_filter;     /* default LINEAR */
	tb_mip_filter mip_filter; /* default NONE */
	tb_wrap wrap_s, wrap_t, wrap_r; /* default REPEAT */
	float border_color[4];    /* default transparent black (0,0,0,0) */
	float lod_bias;           /* sampler (texture object) bias, default 0 */
	float min_lod;            /* default 0 */
	float max_lod;            /* 0 means default 1000 */
	float max_anisotropy;     /* 0 means 1 (off) */
	bool seamless_cube;       /* cube maps only; Vulkan is always seamless */
} tb_sampler_desc;

typedef struct tb_buffer_desc {
	tb_buffer_type type; /* default VERTEX */
	const void *data;
	size_t size;
	const char *label;
} tb_buffer_desc;

typedef struct tb_vertex_attrib {
	int location; /* shader location */
	int components; /* 1..4 floats; 0 ends the list */
	int offset;   /* bytes into the vertex */
} tb_vertex_attrib;

typedef struct tb_program_desc {
	const char *technique; /* shaders/<technique>/<name>.vert|frag */
	const char *name;
	tb_vertex_attrib attribs[TB_MAX_ATTRIBS];
	int stride;            /* bytes per vertex */
	tb_primitive primitive; /* default TRIANGLES */
	bool depth_test;       /* LESS, with depth writes; depth is 32-bit float (D32F) on every
				* backend, as the reference keeps it, so ties resolve alike */
	tb_cull cull;          /* default NONE */
	tb_blend blend;        /* default NONE */
	const char *defines;   /* extra "#define ..." lines, may be NULL */
	tb_fixed_desc fixed;   /* fixed function instead of shaders (gl:compat only) */
} tb_program_desc;

/* A render target: its own RGBA8 colour image, or one face and level of a
 * texture (e.g. a cube face for dynamic environment maps). Every target has
 * a depth buffer. */
typedef struct tb_target_desc {
	int width, height;     /* ignored with a texture: the level's size is used */
	tb_texture texture;    /* 0: the target owns its colour image */
	int face, level;
} tb_target_desc;

/* A texture and the sampler it is sampled with (a texture needs one). */
typedef struct tb_binding {
	tb_texture texture;
	tb_sampler sampler;
} tb_binding;

/* The levels of a binding's texture a draw samples (GL_TEXTURE_BASE_LEVEL
 * and GL_TEXTURE_MAX_LEVEL, a Vulkan image view's baseMipLevel and
 * levelCount). The base level is then level 0 for every sampling rule:
 * lambda is computed from its size, the sampler's LOD clamps count from it,
 * and q = base + count - 1. The CPU reference gets the same from a
 * tb_ref_texture whose image[0] is the base level and whose level count is
 * count. All zero: every level. */
typedef struct tb_level_range {
	int base;  /* first level sampled; default 0 */
	int count; /* levels sampled from base on; 0: all the rest */
} tb_level_range;

typedef struct tb_draw_desc {
	tb_program program;
	tb_buffer vertices;
	tb_buffer indices;     /* 0: non-indexed; else uint32 indices */
	int first, count;      /* vertices or indices */
	const void *uniforms;  /* copied at draw time into the binding-0 block */
	size_t uniforms_size;  /* at most the program's block; the rest of the block reads 0 */
	tb_binding textures[TB_MAX_TEXTURES]; /* binding 1 + i */
	float ff_modelview[16], ff_projection[16]; /* fixed-function programs only */
	float ff_texture[16];  /* fixed function: unit 0's texture matrix (all zero: identity), applied to
				* the generated or given coordinates (e.g. eye-space reflection vectors to world) */
	tb_level_range levels[TB_MAX_TEXTURES]; /* the levels textures[i] samples; zero: all */
} tb_draw_desc;

/* What a backend can do; filled by the backend at open. */
typedef struct tb_caps {
	char api[32];            /* "OpenGL" or "Vulkan" or "null" */
	char api_version[64];    /* "4.5 core", "1.3.230" */
	char renderer[128];
	char vendor[128];
	char driver[128];        /* driver name and version */
	char device_type[32];    /* "cpu", "discrete-gpu", ... when known */
	int glsl_version;        /* 450, 330, ... ; 0 when not GLSL-based */
	int max_texture_size;
	int max_cube_size;
	float max_anisotropy;    /* 1 when anisotropic filtering is absent */
	float max_lod_bias;
	int subpixel_bits;       /* vertex positions' fractional bits in window coordinates: Vulkan
				  * subPixelPrecisionBits, GL SUBPIXEL_BITS (both at least 4) */
	int subtexel_bits;       /* Vulkan limits; GL: a fixed profile of 8 */
	int mipmap_bits;         /* Vulkan limits; GL: a fixed profile of 6 */
	bool npot;
	bool fixed_function;     /* the tb_fixed_desc stage (gl:compat) */
	bool seamless_cube;      /* can be switched on (GL) or is always on (VK) */
	bool seamless_always;    /* Vulkan: cube sampling is always seamless */
	bool timestamps;         /* GPU timing exists */
	bool timestamps_trusted; /* and can be believed (not GL_TIME_ELAPSED on llvmpipe) */
	char timestamps_note[128];
} tb_caps;

typedef struct tb_device_opts {
	const char *shader_dir; /* default: TB_SHADER_DIR compiled in */
	const char *device;     /* vk: device NAME substring or INDEX; NULL: the default pick (tb_vk_devices);
				 * a backend named vk:DEVICE uses DEVICE instead */
	const char *defines;    /* "#define ..." lines added to every program (tests' planted defects) */
	bool debug;             /* validation layers / debug output when available */
} tb_device_opts;

/* The device and the backends' ops table are private to the render layer
 * (bench/render/render_impl.h). */
typedef struct tb_device tb_device;
typedef struct tb_backend_ops tb_backend_ops;

/* Registry of backends ("gl", "gl:egl", "gl:compat", "vk", "null"), and
 * "vk:DEVICE": the Vulkan backend on the device DEVICE names (an index or a
 * case-insensitive part of its name: letters, digits and . _ -; the whole
 * name at most TB_BACKEND_NAME_MAX characters). The results keep the whole
 * name, so each such device is a backend of its own in every report.
 * tb_backend_names lists them for messages. */
#define TB_BACKEND_NAME_MAX 31
const tb_backend_ops *tb_backend_find(const char *name);
const char *tb_backend_names(void); /* "gl, gl:egl, gl:compat, vk, vk:DEVICE, null" */

/* The Vulkan ICDs texbench adds to the loader's list: SwiftShader's
 * (TB_SWIFTSHADER_ICD, from Debian's chromium) when that file exists and
 * neither VK_ICD_FILENAMES nor VK_DRIVER_FILES is set (they restrict the
 * loader on purpose), appended to VK_ADD_DRIVER_FILES in this process. The
 * first call decides and sets the variable; later calls return the same.
 * texbench calls it before any Vulkan call (and before it forks); the vk
 * backend's open calls it too. */
typedef struct tb_vk_icds {
	char added[256]; /* the ICD file on VK_ADD_DRIVER_FILES by texbench's doing, "" when none */
	char note[384];  /* what was done and why, or why not */
} tb_vk_icds;
const tb_vk_icds *tb_vk_icds_add(void);

/* The Vulkan devices in the loader's order (texbench list and caps). Plain
 * "vk" (without tb_device_opts.device) picks is_default: a GPU where there
 * is one (discrete, then integrated, virtual, other, then cpu), never a
 * device from an ICD texbench added while another device exists. */
typedef struct tb_vk_device_info {
	int index;          /* what vk:INDEX and --device INDEX name */
	char name[256];     /* VkPhysicalDeviceProperties.deviceName */
	char type[32];      /* "discrete-gpu", "cpu", ... */
	char driver[128];   /* driver name and info, or its version */
	char backend[TB_BACKEND_NAME_MAX + 1]; /* the backend name that picks it: "vk:swiftshader", "vk:2" */
	bool added;         /* from the ICD tb_vk_icds_add added */
	bool is_default;    /* what plain "vk" picks */
} tb_vk_device_info;
/* Fills up to max devices; returns how many the loader lists, or -1 with
 * the reason in err (no loader, no driver). */
int tb_vk_devices(tb_vk_device_info *out, int max, char *err, size_t errlen);

/* Opens a backend; on failure returns NULL and writes the reason to err. */
tb_device *tb_device_open(const char *backend, const tb_device_opts *opts, char *err, size_t errlen);
void tb_device_close(tb_device *dev);
const char *tb_device_error(const tb_device *dev);
/* True when the last failure came from a feature the device lacks (the
 * harness reports NOT_SUPPORTED); tb_device_clear_error forgets the last
 * failure (message and flag), e.g. before a step whose failure is judged. */
bool tb_device_error_unsupported(const tb_device *dev);

/* The device memory of the objects alive now, in bytes, as their formats
 * say (what a driver adds for alignment, padding of RGB8 to 4 bytes or
 * compression metadata is its own): textures with every level and face
 * (RGBA8 4 bytes a texel, RGB8 3), render targets' depth buffers (D32F, 4
 * bytes) and their own colour images (RGBA8; none for a target drawing
 * into a texture, which the texture counts), buffers. */
typedef struct tb_memory {
	size_t textures, targets, buffers;
} tb_memory;
tb_memory tb_device_memory(const tb_device *dev);
void tb_device_clear_error(tb_device *dev);
const tb_caps *tb_device_caps(const tb_device *dev);
const char *tb_device_backend_name(const tb_device *dev); /* as given to tb_device_open */

/* The defaults, in one place. */
tb_texture_desc tb_texture_desc_defaults(const tb_texture_desc *desc);
tb_sampler_desc tb_sampler_desc_defaults(const tb_sampler_desc *desc);
tb_buffer_desc tb_buffer_desc_defaults(const tb_buffer_desc *desc);
tb_program_desc tb_program_desc_defaults(const tb_program_desc *desc);
int tb_level_size(int size0, int level);              /* max(1, size0 >> level) */
const char *tb_wrap_name(tb_wrap w);                  /* "REPEAT", ...; "?" when unknown */

/* Wrappers techniques call. */
tb_texture tb_make_texture(tb_device *dev, const tb_texture_desc *desc);
bool tb_texture_upload(tb_device *dev, tb_texture tex, int face, int level, const uint8_t *rgba);
bool tb_texture_generate_mipmaps(tb_device *dev, tb_texture tex);
bool tb_texture_read(tb_device *dev, tb_texture tex, int face, int level, uint8_t *rgba);
void tb_destroy_texture(tb_device *dev, tb_texture tex);
/* Reads levels 0..levels-1 of face 0 of a w x h texture; out[k] is
 * allocated where NULL (the caller frees each with free()). */
bool tb_texture_read_levels(tb_device *dev, tb_texture tex, int w, int h, int levels, uint8_t *out[TB_MAX_LEVELS]);
tb_sampler tb_make_sampler(tb_device *dev, const tb_sampler_desc *desc);
void tb_destroy_sampler(tb_device *dev, tb_sampler smp);
tb_buffer tb_make_buffer(tb_device *dev, const tb_buffer_desc *desc);
void tb_destroy_buffer(tb_device *dev, tb_buffer buf);
tb_program tb_make_program(tb_device *dev, const tb_program_desc *desc);
void tb_destroy_program(tb_device *dev, tb_program prog);
tb_target tb_make_target(tb_device *dev, const tb_target_desc *desc);
bool tb_target_read(tb_device *dev, tb_target target, uint8_t *rgba);
void tb_destroy_target(tb_device *dev, tb_target target);
bool tb_frame_begin(tb_device *dev);
bool tb_pass_begin(tb_device *dev, tb_target target, const float clear_rgba[4]);
bool tb_draw(tb_device *dev, const tb_draw_desc *desc);
bool tb_pass_end(tb_device *dev);
bool tb_frame_end(tb_device *dev, double *gpu_ms);
/* After a failure inside a frame: ends the pass and the frame left open
 * (if any), so that the device takes the next frame; the error stays the
 * failure's (tb_device_error). */
void tb_frame_abort(tb_device *dev);
/* The GPU time of each pass of the last frame, in order, where the timer is
 * trusted (caps.timestamps_trusted): copies up to max into ms and returns
 * how many passes were timed (0 when none: an untrusted timer, or more
 * than TB_MAX_PASSES passes). */
int tb_frame_pass_ms(const tb_device *dev, double *ms, int max);

/* The API's own judgment of our calls, with tb_device_opts.debug: the
 * Khronos validation layer through a debug messenger (vk), KHR_debug (gl).
 * tb_device_debug_take copies what was said since the last take and
 * forgets it: errors (a validation error, a GL error), warnings (warnings
 * and performance messages), and the messages, one a line ("error:
 * ...", "warning: ...", "performance: ..."), as many as fit.
 * tb_device_debugging: whether the backend's debug output is on. */
typedef struct tb_debug_report {
	int errors, warnings;
	char text[2048];
} tb_debug_report;
void tb_device_debug_take(tb_device *dev, tb_debug_report *out);
bool tb_device_debugging(const tb_device *dev);

/* Pipelining, for throughput: while on, tb_frame_end submits the frame
 * and returns without waiting for it (no GPU time), so that the next frame
 * is recorded while the device still draws the last; tb_device_finish
 * waits for every frame submitted. Between set_pipelined(true) and
 * set_pipelined(false) (which finishes) only frames are allowed: no
 * uploads, reads or object creation. Returns false, and leaves the device
 * waiting for each frame, where the backend cannot (tb_device_pipelines). */
bool tb_device_set_pipelined(tb_device *dev, bool on);
bool tb_device_pipelines(const tb_device *dev);
bool tb_device_finish(tb_device *dev);

#endif

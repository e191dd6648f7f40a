/* render_impl.h - the private side of the render layer: the device, the ops
 * table a backend fills and what render.c hands it.
 *
 * Only render.c, the backends (backend_*.c) and spirv.c include this;
 * everything else sees tb_device as an opaque type through render.h.
 *
 * Division of work: render.c owns every handle (a pool slot per object,
 * with a generation counter) and checks every call once, for every
 * backend, with one message: call order, handles, descriptions, ranges,
 * bindings, uniform sizes. A backend op is called only with a valid call:
 * its ids are the backend's own (as it returned them from *_create), its
 * descriptions have their defaults filled and fit the object they name. A
 * backend reports only what the API itself refuses (a GL error, a VkResult)
 * or a feature the device lacks, with tb__device_fail / tb__device_unsupported.
 *
 * Ownership: render.c calls an object's destroy op exactly once (a destroy
 * asked inside a frame is delayed until tb_frame_end, since the frame's
 * recorded commands may use the object); close destroys whatever is left.
 */
#ifndef TB_RENDER_IMPL_H
#define TB_RENDER_IMPL_H

#include "bench/render/render.h"

/* One binding of a draw as the backend gets it: ids and the level range
 * resolved (count >= 1). texture 0: nothing bound there. */
typedef struct tb__draw_binding {
	uint32_t texture, sampler;
	int base, count;
} tb__draw_binding;

/* A checked draw: every id names a live object of the right kind, the
 * ranges fit the buffers, the uniforms fit the program's block (bytes
 * uniforms_size..block_size-1 of the block are zero), no texture is the
 * pass's render target. count >= 1. */
typedef struct tb__draw_call {
	uint32_t program, vertices;
	uint32_t indices; /* 0: non-indexed */
	int first, count;
	const void *uniforms;
	size_t uniforms_size;
	size_t block_size; /* the program's uniform block (std140, rounded up to 16 bytes); 0: none */
	tb__draw_binding textures[TB_MAX_TEXTURES]; /* binding 1 + i */
	const float *ff_modelview, *ff_projection, *ff_texture; /* fixed-function programs only */
} tb__draw_call;

/* A checked render target: texture is the backend's id (0: the target owns
 * a width x height colour image), face and level fit it, width and height
 * are that level's size. */
typedef struct tb__target_call {
	int width, height;
	uint32_t texture;
	int face, level;
} tb__target_call;

/* A program's shader code: the GLSL 450 texts as loaded from shaders/
 * (the backend adds desc->defines itself) and their SPIR-V, which render.c
 * compiles for reflection (uniform block size, sampler bindings) in the
 * flavour ops->spirv_vulkan asks for, the defines included. All NULL for a
 * fixed-function program. */
typedef struct tb__shader_code {
	const char *vs, *fs;
	const uint32_t *vs_spirv, *fs_spirv;
	size_t vs_words, fs_words;
} tb__shader_code;

/* The ops table a backend fills (designated initializers, NULL = absent).
 * Every op reports failure by returning 0 / false and writing the reason
 * with tb__device_fail(). */
struct tb_backend_ops {
	const char *name;
	bool spirv_vulkan; /* the SPIR-V of tb__shader_code targets Vulkan (else OpenGL, reflection only) */
	bool (*open)(tb_device *dev, const tb_device_opts *opts);
	void (*close)(tb_device *dev);

	uint32_t (*texture_create)(tb_device *dev, const tb_texture_desc *desc);
	bool (*texture_upload)(tb_device *dev, uint32_t tex, int face, int level, const uint8_t *rgba);
	bool (*texture_generate_mipmaps)(tb_device *dev, uint32_t tex);
	bool (*texture_read)(tb_device *dev, uint32_t tex, int face, int level, uint8_t *rgba);
	void (*texture_destroy)(tb_device *dev, uint32_t tex);

	uint32_t (*sampler_create)(tb_device *dev, const tb_sampler_desc *desc);
	void (*sampler_destroy)(tb_device *dev, uint32_t smp);

	uint32_t (*buffer_create)(tb_device *dev, const tb_buffer_desc *desc);
	void (*buffer_destroy)(tb_device *dev, uint32_t buf);

	uint32_t (*program_create)(tb_device *dev, const tb_program_desc *desc, const tb__shader_code *code);
	void (*program_destroy)(tb_device *dev, uint32_t prog);

	uint32_t (*target_create)(tb_device *dev, const tb__target_call *target);
	bool (*target_read)(tb_device *dev, uint32_t target, uint8_t *rgba);
	void (*target_destroy)(tb_device *dev, uint32_t target);

	/* A frame: frame_begin, then passes of draws, then frame_end, which
	 * submits, waits for completion (finish) and returns the GPU time of the
	 * frame in ms, or a negative value when there is none to trust, and
	 * each pass's in dev->pass_ms (dev->pass_timed, reset to 0 by render.c
	 * before frame_begin). Uploads
	 * and reads never happen inside a frame; mipmap generation may happen
	 * between passes. */
	bool (*frame_begin)(tb_device *dev);
	bool (*pass_begin)(tb_device *dev, uint32_t target, const float clear_rgba[4]);
	bool (*draw)(tb_device *dev, const tb__draw_call *call);
	bool (*pass_end)(tb_device *dev);
	bool (*frame_end)(tb_device *dev, double *gpu_ms);
	/* Optional, both or neither: frame_end without the wait (while
	 * dev->pipelined; frame_begin then starts no timer), and the wait for
	 * every frame submitted. */
	bool (*frame_submit)(tb_device *dev);
	bool (*finish)(tb_device *dev);
};

struct tb__validation; /* render.c's handle pools and call-order state */

struct tb_device {
	const tb_backend_ops *ops;
	void *impl;              /* the backend's own state */
	struct tb__validation *val;
	tb_caps caps;
	char backend_name[32];
	char error[TB_ERR_LEN];  /* last error */
	bool error_unsupported;  /* it was a missing feature */
	const char *shader_dir;
	const char *defines;     /* from tb_device_opts */
	/* GPU time of each pass of the last frame, filled by the backend's
	 * frame_end where its timer is trusted (pass_timed of them; 0: none) */
	double pass_ms[TB_MAX_PASSES];
	int pass_timed;
	bool pipelined;          /* tb_device_set_pipelined: frames are submitted, not waited for */
	/* The API's own messages (tb_device_opts.debug) since tb_device_debug_take */
	bool debugging;          /* the backend's debug output is on */
	tb_debug_report debug;
};

/* A message from the API's own checks (a debug callback): error counts
 * towards the case's INTERNAL_ERROR, anything else is recorded. */
void tb__device_debug(tb_device *dev, bool error, const char *kind, const char *text);

/* Test-only: with the environment variable TB_TEST_API_MISUSE=1 the gl and
 * vk backends make one call at each frame's start that their API rejects
 * (an invalid enum; a viewport count of 0), the planted misuse that proves
 * a debug message reaches the case's status (tests/debug.sh). Never set it
 * outside tests. */
bool tb__test_api_misuse(void);

/* Record the reason of a failure (printf-style). Returns false. */
bool tb__device_fail(tb_device *dev, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The same for a failure caused by a feature the device lacks: the harness
 * reports the case NOT_SUPPORTED (with the reason) instead of an error. */
bool tb__device_unsupported(tb_device *dev, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Reads shaders/<technique>/<name>.<ext> into a malloc'd string (caller
 * frees); NULL with the reason in dev->error when missing. */
char *tb__load_shader(tb_device *dev, const char *technique, const char *name, const char *ext);

/* Compiles GLSL to SPIR-V with glslang (bench/render/spirv.c). stage: 'v' or 'f'.
 * vulkan: target Vulkan 1.1 (defines VULKAN) or else OpenGL SPIR-V. Returns
 * malloc'd words (caller frees) or NULL with the log in err. */
uint32_t *tb__glsl_to_spirv(char stage, const char *src, bool vulkan, size_t *word_count, char *err, size_t errlen);

/* What a shader's SPIR-V declares at the bindings render.h's convention
 * uses (descriptor set 0): uniform blocks and sampled textures. */
#define TB__SPIRV_MAX_RESOURCES 16
typedef struct tb__spirv_resource {
	bool sampler;           /* a sampled texture; else a uniform block */
	int set, binding;
	tb_texture_type type;   /* sampler: 2D or CUBE; TB_TEXTURE_DEFAULT for any other kind of image */
	size_t size;            /* uniform block: the bytes its members span (std140 offsets) */
	char name[64];          /* the variable's (or the block's) name, when the SPIR-V has one */
} tb__spirv_resource;

typedef struct tb__spirv_info {
	tb__spirv_resource res[TB__SPIRV_MAX_RESOURCES];
	int count;
} tb__spirv_info;

/* Lists the uniform blocks and samplers of one stage's SPIR-V. False with
 * the reason in err when the words are not SPIR-V it can read or declare
 * more than TB__SPIRV_MAX_RESOURCES of them, or storage it does not know. */
bool tb__spirv_reflect(const uint32_t *words, size_t count, tb__spirv_info *info, char *err, size_t errlen);

#endif

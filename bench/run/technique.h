/* technique.h - what a texturing technique module provides to the harness.
 *
 * A technique (techniques/<name>.c) is self-contained, after glmark2's
 * scenes: it declares its options as data, lists its default cases as
 * option strings (the default suite, `make run`) and optionally the
 * matrix of its full suite (`--suite full`) as option strings whose values
 * may name several alternatives, builds its scene on the CPU and declares
 * what it needs from the device (prepare), creates its GPU resources
 * through the render interface (create), draws one frame (draw),
 * optionally runs other operations to be timed (timed_op), draws the same
 * frame with the reference rasterizer and its C shaders (reference), and
 * frees what it made (destroy, release). The harness, never the technique,
 * checks the needs, times, verifies and reports.
 *
 *   static const tb_option opts[] = {
 *           { .name = "wrap", .def = "repeat", .allowed = "repeat|clamp_to_edge",
 *             .map = TB_MAP(TB_WRAP_REPEAT, TB_WRAP_CLAMP_TO_EDGE) },
 *           { .name = "bias", .def = "0", .min = -4, .max = 4 },   // no allowed list: a number
 *   };
 *   static const char *const full[] = { "min=*:wrap=repeat|clamp_to_edge", NULL };  // 6 x 2 cases
 *   const tb_technique tb_technique_filters = { .name = "filters", .options = opts, .full_cases = full, ... };
 *   prepare: sd.wrap_s = tb_param_enum(p, "wrap");  sd.lod_bias = tb_param_num(p, "bias");
 *            env->needs.anisotropy = ...;           // checked before create
 *
 * Ownership: prepare allocates the state; release frees it; destroy frees
 * only the GPU objects create made (it must cope with a partial create).
 */
#ifndef TB_TECHNIQUE_H
#define TB_TECHNIQUE_H

#include <cjson/cJSON.h>

#include "bench/ref/ref.h"
#include "bench/render/render.h"
#include "bench/judge/judge.h"

#define TB_MAX_OPTIONS 24
#define TB_VALUE_LEN 64
#define TB_MAX_OPS 12
#define TB_OP_NAME_LEN 48

/* The end of a TB_MAP list (no option value may be this). */
#define TB_MAP_END (-2147483647 - 1)
/* The value each allowed name stands for, in the order of `allowed` (a
 * compound literal: in option tables at file scope). */
#define TB_MAP(...) ((const int[]){ __VA_ARGS__, TB_MAP_END })

/* One option. With `allowed` the value is one of its names, and
 * tb_param_enum gives the map entry of that name (its index without a
 * map); without, it is a number in [min, max] (tb_param_num). A name that
 * is a number ("16") also reads with tb_param_num. The default must be a
 * value the option takes, and a map has one entry per name: the parser
 * refuses an option table that breaks either (a programming error). */
typedef struct tb_option {
	const char *name;
	const char *def;          /* default value */
	const char *allowed;      /* "a|b|c"; NULL: a number in [min, max] */
	const int *map;           /* TB_MAP(...): what each allowed name stands for; NULL: its index */
	const char *help;
	const char *case_prefix;  /* in case names: prefix + value ("min_" + "linear") */
	bool omit_default;        /* leave the option out of case names when default */
	float min, max;
	int role;                 /* TB_ROLE_*: what the option is to the family's choice; zero: scene */
} tb_option;

/* What an option is to choosing a variant (docs/choosing.md). Zero, a
 * part of the scene: what is drawn, which the case's ideal depends on. A
 * variant option picks one of the ways to draw that scene, the choice a
 * user makes (a filter, a map's size); the ideal does not depend on it,
 * so that every variant of one scene is judged against one ideal, made
 * once (tb_case_scene). A control neither draws nor chooses: a planted
 * defect, a cost sweep, a size requirement. */
enum { TB_ROLE_SCENE, TB_ROLE_VARIANT, TB_ROLE_CONTROL };

/* Option values of one case, in the order of the technique's options:
 * the text as given (case names, results) and, parsed once, the allowed
 * name's index (-1 for a number) and the number (NAN when the text is not
 * one). */
typedef struct tb_params {
	int count;
	const char *technique;
	const tb_option *defs;
	char value[TB_MAX_OPTIONS][TB_VALUE_LEN];
	int index[TB_MAX_OPTIONS];
	double number[TB_MAX_OPTIONS];
	bool given[TB_MAX_OPTIONS]; /* named in the option string (not only the default) */
} tb_params;

/* What a case needs from the device, declared by prepare in env->needs;
 * zero needs nothing. The harness checks it against the device's
 * capabilities before create and reports the case NOT_SUPPORTED with one
 * reason per unmet need: "needs <what the case asks>, the device <what it
 * has>" (tb_requirements_check). */
typedef struct tb_requirements {
	int texture_width, texture_height; /* the largest 2D texture: max_texture_size, and npot for a
					      side that is not a power of two */
	const char *texture_name;          /* names it in the reason (a user's file); NULL: none */
	int cube_size;                     /* a cube map's face size: max_cube_size (npot likewise) */
	float anisotropy;                  /* the sampler's maximum anisotropy; 0 or 1: none */
	float lod_bias;                    /* the largest LOD bias in magnitude (sampler or shader) */
	bool seamless_cube;                /* seamless cube-map filtering */
	bool fixed_function;               /* the render interface's fixed-function stage */
} tb_requirements;

/* An operation the harness times apart from the frames (tb_technique.timed_op). */
typedef struct tb_timed_op {
	char name[TB_OP_NAME_LEN]; /* its key under "ops" in the results */
	double bytes;              /* data it processes, for a throughput in MB/s; 0: none */
} tb_timed_op;

/* What the harness tells a technique about the case it runs. */
typedef struct tb_case_env {
	int width, height;     /* render target size */
	const tb_caps *caps;   /* NULL while only the reference runs */
	const char *texture_path;  /* --texture: a user image for techniques that take one */
	const char *mip_base_path; /* --mip-base: the base image of a manual mip chain */
	const char *cube_faces_pattern; /* --cube-faces: six images, "{face}" for posx, negx, ... */
	const char *normal_map_path; /* --normal-map: bump's tangent-space normal map */
	const char *height_map_path; /* --height-map: bump's height map (red channel) */
	const char *base_map_path;   /* --base-map: bump's base (albedo) map */
	cJSON *metrics;        /* the technique adds its own results here ("metrics" in the JSON) */
	tb_requirements needs; /* prepare declares what the case needs (checked before create) */
	int op_count;          /* prepare or create declares the timed operations (tb_case_add_op) */
	tb_timed_op ops[TB_MAX_OPS];
	/* The frame being drawn: 0, 1, ... over the warm-up and timed frames,
	 * and its time on a TB_FRAME_HZ clock (frame / TB_FRAME_HZ), so that an
	 * animated scene is the same in draw and reference. The reference is
	 * asked for the frame drawn last, the image verified (goldens: 0;
	 * an animated technique's: TB_VERIFY_FRAMES - 1). */
	int frame;
	double time_s;
	int image_count;       /* prepare or create: images to verify besides the frame's (technique.image) */
	bool animated;         /* prepare: this case's images depend on frame, as an animated technique's
				  do (technique.animated), though its technique's other cases need not */
	char reason[TB_ERR_LEN]; /* the technique explains NOT_SUPPORTED / errors here */
} tb_case_env;

#define TB_FRAME_HZ 60.0
#define TB_VERIFY_FRAMES 12 /* the frames an animated case draws before its verified one (technique.animated) */

/* One more image a case hands the harness to verify (the faces of a
 * dynamic cube map, say): what the device drew, read back (RGBA8, row 0 =
 * NDC y = -1, malloc'd) and its reference (tb_ref_target_create'd); the
 * harness verifies it like the frame, and frees both. */
typedef struct tb_case_image {
	char name[48];           /* in file names and results: [A-Za-z0-9_-] */
	int width, height;
	uint8_t *rendered;
	tb_ref_target *ref;
	/* The case's frame drawn with the isotropic twin of its anisotropic
	 * sampler (tb_floor_isotropic_image): besides its own verification, the
	 * frame must be at least as close to the case's ideal as this image in
	 * every band of rows, or the case FAILs ("anisotropic filtering
	 * aliases"). */
	bool isotropic_twin;
} tb_case_image;

/* TB_BAD_INPUT: a user-supplied input (image file) is unusable: the case
 * is FAIL with the reason, never an internal error. Before any case runs
 * the harness looks for it (tb_technique.inputs), so that a run with such
 * a file is a usage error rather than a FAIL that reads as the device's. */
typedef enum { TB_OK = 0, TB_NOT_SUPPORTED, TB_ERROR, TB_BAD_INPUT } tb_result;

/* The files a technique reads (tb_technique.inputs): the run's options
 * that name them, and TB_INPUT_SHIPPED for a technique whose default
 * without the option is a file too (mipmap_manual's brick.tga). */
enum {
	TB_INPUT_TEXTURE = 1 << 0,    /* --texture */
	TB_INPUT_MIP_BASE = 1 << 1,   /* --mip-base */
	TB_INPUT_CUBE_FACES = 1 << 2, /* --cube-faces */
	TB_INPUT_NORMAL_MAP = 1 << 3, /* --normal-map */
	TB_INPUT_HEIGHT_MAP = 1 << 4, /* --height-map */
	TB_INPUT_BASE_MAP = 1 << 5,   /* --base-map */
	TB_INPUT_SHIPPED = 1 << 6,
};

typedef struct tb_technique {
	const char *name;
	const char *summary;
	const tb_option *options;
	int option_count;
	const char *const *cases; /* default cases as option strings; NULL-terminated */
	/* Optional: the full suite's matrix, NULL-terminated; each string stands
	 * for every combination of its values, where a value may list
	 * alternatives ("wrap=repeat|clamp_to_edge") or be "*" (every allowed
	 * value). The full suite is the default cases plus these. */
	const char *const *full_cases;
	/* Optional: the decision suite's variants (--suite choose, texbench
	 * choose), NULL-terminated matrices as full_cases: every variant of
	 * the technique's effect family that is worth choosing, drawn on the
	 * family's one scene so that their quality figures compare against
	 * one ideal (docs/choosing.md). The choose suite is these alone. */
	const char *const *choose_cases;
	/* The effect family whose variants compete (docs/choosing.md):
	 * techniques of one family that draw one scene are compared, and share
	 * the scene's ideal, so their ideals must be one function of the scene
	 * options (tests/test_ideal_scene). NULL: no family. */
	const char *family;
	bool hidden;              /* left out of the default suite and of `list` unless asked */
	/* Its images depend on env->frame: after the timing the harness draws
	 * frames 0 .. TB_VERIFY_FRAMES - 1 anew and verifies the last, so the
	 * verified frame is the same on every backend and in every case (and
	 * a technique with a history, such as a cube updated one face a frame,
	 * must start it afresh when the frame index goes back). */
	bool animated;
	/* Optional: whether the options of a case fit together (e.g. a base
	 * level the texture has, a value given for an option that another
	 * option's value leaves unused: tb_param_given), asked when the case
	 * list is built; false with a message naming both options and their
	 * values, which makes the command a usage error. */
	bool (*check)(const tb_params *p, char *err, size_t errlen);
	/* TB_INPUT_* bits: the files prepare reads. Before the first case, the
	 * run prepares (and releases, with no device) every case of a
	 * technique that reads a file the user named, or TB_INPUT_SHIPPED; a
	 * TB_BAD_INPUT there (a file that does not fit the case's options:
	 * pot=require and a 100x60 image, more levels than the image has)
	 * is a usage error naming the case and the file (tb_inputs_check). */
	unsigned inputs;
	tb_result (*prepare)(void **state, const tb_params *p, tb_case_env *env);
	tb_result (*create)(void *state, tb_device *dev, tb_case_env *env);
	tb_result (*draw)(void *state, tb_device *dev, tb_target target, tb_case_env *env);
	tb_result (*reference)(void *state, tb_ref_target *ref, tb_case_env *env);
	void (*destroy)(void *state, tb_device *dev);
	void (*release)(void *state);
	/* Optional: runs operation `index` of env->ops once (e.g. generates a
	 * texture's mipmaps). After the timed frames the harness times each
	 * declared operation as it times frames, one frame around each run,
	 * and reports "ops": {name: {ms, gpu_ms, bytes, mb_per_s}}. */
	tb_result (*timed_op)(void *state, tb_device *dev, int index, tb_case_env *env);
	/* Optional: reads back, right after the frame verified (before the
	 * timed operations and the reference), what the reference needs from
	 * the device: e.g. the faces of a dynamic cube map that the frame
	 * sampled, which the reference then samples in turn (so the final
	 * image is judged on its own and the faces apart, as images). */
	tb_result (*readback)(void *state, tb_device *dev, tb_case_env *env);
	/* Optional: the technique's own judgment after the timed frames (e.g.
	 * mip levels read back and compared). Returns PASS, QUALITY_WARNING,
	 * FAIL or NOT_SUPPORTED with the reason in env->reason; the case's
	 * status is the worse of this and the image verdict. */
	tb_status (*validate)(void *state, tb_device *dev, tb_case_env *env);
	/* Optional: image index (0 .. env->image_count - 1) to verify besides
	 * the frame's, after the timed frames; each is counted in the case's
	 * verdict and pixels, and kept on failure under its own name. */
	tb_result (*image)(void *state, tb_device *dev, int index, tb_case_image *out, tb_case_env *env);
	/* Optional: the case's ideal image for the quality figures (RGBA8,
	 * env->width x env->height, row 0 = NDC y = -1) where the lookup ideal
	 * (each lookup integrated over its pixel's footprint, bench/ref/ideal.h)
	 * is not what the technique approximates: a ray-traced reflection, the
	 * true displaced surface. *method: one line on how it was made. Runs
	 * after the reference; TB_ERROR with the reason in env->reason. */
	tb_result (*ideal)(void *state, uint8_t *out, const char **method, tb_case_env *env);
} tb_technique;

/* The techniques a process knows, given once before any case list is made
 * by the binary or test that links them (techniques/registry.h:
 * tb_registry_use()); the run room itself names no technique. Before that
 * the list is empty. */
void tb_techniques_use(const tb_technique *const *list, int count);
const tb_technique *const *tb_techniques(int *count);
const tb_technique *tb_technique_find(const char *name);

/* A case's scene (docs/choosing.md): "name=value" of each option whose
 * role is TB_ROLE_SCENE, in the technique's order, space-separated;
 * value(ctx, i) gives option i's value (NULL: left out). Variants of one
 * family and scene are compared against one ideal. Returns out. */
char *tb_case_scene(const tb_technique *t, const char *(*value)(void *ctx, int option), void *ctx, char *out,
		    size_t outlen);

/* bench/run/options.c: option strings and case names. */

/* Fills p with the technique's defaults, then applies "k=v:k=v" (may be
 * empty). On a bad key or value writes a message naming it and listing the
 * allowed ones, and returns false; likewise for an option table that
 * breaks the rules of tb_option. */
bool tb_params_parse(const tb_technique *t, const char *spec, tb_params *p, char *err, size_t errlen);
/* The typed values techniques read. Asking for an option the technique
 * does not declare, tb_param_enum of a number, tb_param_num of a name that
 * is not a number, is a programming error: the message names the option
 * and the technique, and the process aborts (the case is a CRASH; the
 * tests run every case and value through prepare to catch it first). */
int tb_param_enum(const tb_params *p, const char *name);   /* the map entry (or index) of the value */
double tb_param_num(const tb_params *p, const char *name); /* the value as a number */
const char *tb_param_text(const tb_params *p, const char *name); /* the value as given, for messages */
/* Whether the technique has the option: for code that handles every
 * technique (tests, tools), which asks before it reads. */
bool tb_param_has(const tb_params *p, const char *name);
/* Whether the option string named the option (its value may equal the
 * default): for a check that refuses a value no other option lets count
 * ("n=3 without update=every_n"). A misuse when there is no such option. */
bool tb_param_given(const tb_params *p, const char *name);
/* The value equals `value`; a misuse (no such option, or a value it does
 * not allow) aborts as above. */
bool tb_param_is(const tb_params *p, const char *name, const char *value);
/* Dotted case name: technique.prefix+value... ('.' in values becomes 'p',
 * '-' becomes 'm', so "-1.5" reads "m1p5"). */
void tb_case_name(const tb_technique *t, const tb_params *p, char *out, size_t outlen);

/* Declares a timed operation (tb_technique.timed_op) in prepare or create;
 * false with env->reason set when there are already TB_MAX_OPS. */
bool tb_case_add_op(tb_case_env *env, const char *name, double bytes);

/* bench/run/case.c: whether caps meet needs; false with one "needs ..., the
 * device ..." clause per unmet need ("; " between them) in why. */
bool tb_requirements_check(const tb_requirements *needs, const tb_caps *caps, char *why, size_t whylen);

/* A render-interface call failed: env->reason becomes "what: <device
 * error>" (just the error when what is NULL). Returns TB_ERROR; the harness
 * reports NOT_SUPPORTED instead when the device said a feature is missing. */
tb_result tb_case_device_failure(tb_case_env *env, tb_device *dev, const char *what);

#endif

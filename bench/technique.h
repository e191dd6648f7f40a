/* technique.h - what a texturing technique module provides to the harness.
 *
 * A technique (techniques/<name>.c) is self-contained, after glmark2's
 * scenes: it declares its options as data, lists its default cases as
 * option strings (the default suite, `make run`) and optionally the
 * matrix of its full suite (`--suite full`) as option strings whose values
 * may name several alternatives, builds its scene on the CPU (prepare), creates its GPU
 * resources through the render interface (create), draws one frame (draw),
 * draws the same frame with the reference rasterizer and its C shaders
 * (reference), and frees what it made (destroy, release). The harness, never
 * the technique, times, verifies and reports.
 *
 *   static const tb_option opts[] = { { .name = "wrap", .def = "repeat", .allowed = "repeat|clamp_to_edge" }, ... };
 *   static const char *const full[] = { "min=*:wrap=repeat|clamp_to_edge", NULL };  // 6 x 2 cases
 *   const tb_technique tb_technique_filters = { .name = "filters", .options = opts, .full_cases = full, ... };
 *
 * Ownership: prepare allocates the state; release frees it; destroy frees
 * only the GPU objects create made (it must cope with a partial create).
 */
#ifndef TB_TECHNIQUE_H
#define TB_TECHNIQUE_H

#include <cjson/cJSON.h>

#include "ref/raster.h"
#include "render.h"
#include "verify.h"

#define TB_MAX_OPTIONS 16
#define TB_VALUE_LEN 64

typedef struct tb_option {
	const char *name;
	const char *def;          /* default value */
	const char *allowed;      /* "a|b|c"; NULL: any value */
	const char *help;
	const char *case_prefix;  /* in case names: prefix + value ("min_" + "linear") */
	bool omit_default;        /* leave the option out of case names when default */
	bool numeric;             /* the value must be a number in [min, max] */
	float min, max;
} tb_option;

/* Option values of one case, in the order of the technique's options. */
typedef struct tb_params {
	int count;
	const tb_option *defs;
	char value[TB_MAX_OPTIONS][TB_VALUE_LEN];
} tb_params;

/* What the harness tells a technique about the case it runs. */
typedef struct tb_case_env {
	int width, height;     /* render target size */
	const tb_caps *caps;   /* NULL while only the reference runs */
	const char *texture_path;  /* --texture: a user image for techniques that take one */
	const char *mip_base_path; /* --mip-base: the base image of a manual mip chain */
	cJSON *metrics;        /* the technique adds its own results here ("metrics" in the JSON) */
	char reason[TB_ERR_LEN]; /* the technique explains NOT_SUPPORTED / errors here */
} tb_case_env;

/* TB_BAD_INPUT: a user-supplied input (image file) is unusable: the case
 * is FAIL with the reason, never an internal error. */
typedef enum { TB_OK = 0, TB_NOT_SUPPORTED, TB_ERROR, TB_BAD_INPUT } tb_result;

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
	bool hidden;              /* left out of the default suite and of `list` unless asked */
	/* Optional: whether the options of a case fit together (e.g. a base
	 * level the texture has), asked when the case list is built; false with
	 * a message naming the values, which makes the command a usage error. */
	bool (*check)(const tb_params *p, char *err, size_t errlen);
	tb_result (*prepare)(void **state, const tb_params *p, tb_case_env *env);
	tb_result (*create)(void *state, tb_device *dev, tb_case_env *env);
	tb_result (*draw)(void *state, tb_device *dev, tb_target target, tb_case_env *env);
	tb_result (*reference)(void *state, tb_ref_target *ref, tb_case_env *env);
	void (*destroy)(void *state, tb_device *dev);
	void (*release)(void *state);
	/* Optional: the technique's own judgment after the timed frames (e.g.
	 * mip levels read back and compared). Returns PASS, QUALITY_WARNING,
	 * FAIL or NOT_SUPPORTED with the reason in env->reason; the case's
	 * status is the worse of this and the image verdict. */
	tb_status (*validate)(void *state, tb_device *dev, tb_case_env *env);
} tb_technique;

/* techniques/registry.c: the explicit list. */
const tb_technique *const *tb_techniques(int *count);
const tb_technique *tb_technique_find(const char *name);

/* bench/options.c: option strings and case names. */

/* Fills p with the technique's defaults, then applies "k=v:k=v" (may be
 * empty). On a bad key or value writes a message naming it and listing the
 * allowed ones, and returns false. */
bool tb_params_parse(const tb_technique *t, const char *spec, tb_params *p, char *err, size_t errlen);
const char *tb_param(const tb_params *p, const char *name); /* "" when absent */
bool tb_param_is(const tb_params *p, const char *name, const char *value);
/* Dotted case name: technique.prefix+value... ('.' in values becomes 'p',
 * '-' becomes 'm', so "-1.5" reads "m1p5"). */
void tb_case_name(const tb_technique *t, const tb_params *p, char *out, size_t outlen);

/* A render-interface call failed: env->reason becomes "what: <device
 * error>" (just the error when what is NULL). Returns TB_ERROR; the harness
 * reports NOT_SUPPORTED instead when the device said a feature is missing. */
tb_result tb_case_device_failure(tb_case_env *env, tb_device *dev, const char *what);

#endif

/* inputs.h - user images as textures, shared by the techniques that take
 * one (--texture, --mip-base, --cube-faces, bump's maps), and the run's
 * check of them before its first case (tb_inputs_check).
 *
 *   tb_input in;
 *   tb_result r = tb_input_load(path, require_pot, &in, env->metrics, env->reason, sizeof env->reason);
 *   if (r != TB_OK) return r;        // TB_BAD_INPUT: the case is FAIL with the reason
 *   ... in.rgba (texture rows: row 0 = t = 0, so the image appears upright) ...
 *   tb_input_free(&in);
 *
 * Loading goes through OpenImageIO (bench/io/image.h), straight alpha, RGBA8.
 * Ownership: tb_input_load allocates in->rgba; tb_input_free releases it.
 */
#ifndef TB_INPUTS_H
#define TB_INPUTS_H

#include "bench/run/run.h"

typedef struct tb_input {
	int width, height;
	bool pot;        /* both sides powers of two */
	bool has_alpha;  /* the file had an alpha channel */
	uint8_t *rgba;   /* rows flipped to the texture convention */
} tb_input;

/* Loads `path`. require_pot (option pot=require): a non-power-of-two image
 * is rejected with a message naming the file and its size. Records the
 * input in metrics as "input": {path, width, height, pot, user: true}. On
 * failure returns TB_BAD_INPUT with a reason naming the file and what was
 * expected. */
tb_result tb_input_load(const char *path, bool require_pot, tb_input *in, cJSON *metrics, char *reason,
			size_t reasonlen);
/* The same, the record going to `into` under `key`, or appended when
 * `into` is an array: for a technique that takes several inputs (a cube's
 * six faces, bump's three maps). */
tb_result tb_input_load_as(const char *path, bool require_pot, tb_input *in, cJSON *into, const char *key,
			   char *reason, size_t reasonlen);
void tb_input_free(tb_input *in);
/* The six faces of a cube (--cube-faces PATTERN: "{face}" in it becomes
 * posx, negx, posy, negy, posz, negz), each loaded as tb_input_load_as
 * (recorded in `into`, an array, when not NULL); all six must be square
 * and of one size, at most max_side (0: the loader's limit). On failure
 * TB_BAD_INPUT with a reason naming the pattern, the face's file and what
 * was expected, and nothing kept; on success faces[f] owns its pixels. */
tb_result tb_input_load_cube(const char *pattern, bool require_pot, int max_side, tb_input faces[6], cJSON *into,
			     char *reason, size_t reasonlen);

/* Before the first case (texbench run): every file the command line names
 * (cfg's --texture, --mip-base, --cube-faces, --normal-map, --height-map,
 * --base-map) is opened and decoded, a cube's set checked (six faces,
 * square, one size); then every case in `list` of a technique that reads
 * one of them (tb_technique.inputs) is prepared without a device, which
 * finds a file that does not fit the case's options (pot=require and a
 * 100x60 image). This runs in a child process unless cfg->no_fork (a
 * decoder's crash or threads stay out of the runner). False with one line
 * per problem in err, each naming the option, the file and what was
 * expected: the run is a usage error (exit 2) and no case starts. */
bool tb_inputs_check(const tb_run_config *cfg, const tb_case_list *list, char *err, size_t errlen);
/* Swaps rows i and h-1-i of a w x h RGBA8 image in place: file order (top
 * first) to texture order. For images loaded without tb_input_load (the
 * levels of a manual mip chain). */
void tb_input_flip_rows(uint8_t *px, int w, int h);

/* The option every image-taking technique declares. */
#define TB_OPTION_POT                                                                                                  \
	{ .name = "pot", .role = TB_ROLE_CONTROL, .def = "allow", .allowed = "allow|require", .omit_default = true, .case_prefix = "pot_",        \
	  .help = "power-of-two sizes: allow any size (recorded), or require them as the source document does" }

#endif

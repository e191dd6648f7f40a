/* bump.h - what techniques/bump.c and its C twins (bump_twin.c) share:
 * the variants, the uniform block and the twins' entry points. Private to
 * the technique (tb__ names). */
#ifndef TB_BUMP_H
#define TB_BUMP_H

#include "bench/ref/ref.h"

enum {
	TB__BUMP_NONE_VERTEX,
	TB__BUMP_NONE_PIXEL,
	TB__BUMP_NORMAL_MAP,
	TB__BUMP_HEIGHT_MAP,
	TB__BUMP_PARALLAX,
	TB__BUMP_POM
};
enum { TB__BUMP_TANGENT, TB__BUMP_WORLD };
enum { TB__BUMP_TAPS_3 = 3, TB__BUMP_TAPS_4 = 4, TB__BUMP_TAPS_SOBEL = 5 };
enum { TB__BUMP_UNIT_BASE, TB__BUMP_UNIT_NORMAL, TB__BUMP_UNIT_HEIGHT };

/* std140 twin of the Params block in shaders/bump/bump.*. */
typedef struct tb__bump_uniforms {
	float mvp[16];
	float eye[4];
	float light[4];
	float ambient[4];
	float diffuse[4];
	float specular[4]; /* w: shininess */
	float relief[4];   /* scale, green sign, height map width, height */
} tb__bump_uniforms;

/* What the C twins read: the block and the program's #defines. */
typedef struct tb__bump_twin {
	tb__bump_uniforms u;
	int relief, space, taps, steps, heights; /* heights: the height lookups before the base map's */
} tb__bump_twin;

/* Varyings each vertex twin writes. */
enum { TB__BUMP_VARYINGS_VERTEX = 4, TB__BUMP_VARYINGS_WORLD = 12, TB__BUMP_VARYINGS_TANGENT = 8 };

/* C twins of shaders/bump/bump.vert (Gouraud, world frame, tangent space)
 * and bump.frag; the uniforms are a twin. */
void tb__bump_vs_vertex(const void *up, const float *v, tb_ref_vertex_out *out);
void tb__bump_vs_world(const void *up, const float *v, tb_ref_vertex_out *out);
void tb__bump_vs_tangent(const void *up, const float *v, tb_ref_vertex_out *out);
void tb__bump_fs(const void *up, tb_ref_frag *f, float out[4]);
/* The interval twin of tb__bump_fs for the reliefs whose normal comes
 * from a map (normal_map and after). */
void tb__bump_fs_interval(const void *up, const float *var, const tb_ival (*lk)[4], tb_ival out[4]);

#endif

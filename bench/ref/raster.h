/* raster.h - the reference rasterizer: a technique's geometry drawn on the
 * CPU with the technique's C version of its shaders.
 *
 * Triangles are clipped against the near and far planes, rasterized at pixel
 * centres with perspective-correct varyings, and shaded per 2x2 pixel quad
 * as GPUs do: every pixel of a quad the triangle touches runs the fragment
 * shader once to capture its texture coordinates (helper pixels included),
 * derivatives are the differences within the quad, then the covered pixels
 * run again and sample with the resulting LOD. For each pixel the target
 * keeps the sampling inputs (coordinates, derivatives, bias, draw) the
 * lookup verifier needs (bench/judge/verify.h).
 *
 *   tb_ref_target *t = tb_ref_target_create(256, 256);
 *   tb_ref_clear(t, clear_rgba);
 *   tb_ref_draw(t, &(tb_ref_draw_desc){ .vs = my_vs, .fs = my_fs, ... });
 *   tb_ref_target_rgba8(t, pixels);     // row 0 = NDC y = -1, like readbacks
 *   tb_ref_target_destroy(t);
 *
 * Ownership: the target copies each draw description (not the data it
 * points to: vertices, uniforms and textures must outlive the target).
 */
#ifndef TB_REF_RASTER_H
#define TB_REF_RASTER_H

#include "bench/ref/interval.h"
#include "bench/ref/sample.h"

#define TB_REF_MAX_VARYINGS 16
/* Texture lookups one fragment may make; a shader making more fails its
 * draw with a message (tb_ref_target.error), never a silent zero. */
#define TB_REF_MAX_LOOKUPS 8
#define TB_REF_MAX_DRAWS 16

typedef struct tb_ref_vertex_out {
	float clip[4];
	float var[TB_REF_MAX_VARYINGS];
} tb_ref_vertex_out;

/* What one texture lookup of a fragment used. */
typedef struct tb_ref_lookup {
	int unit;
	bool cube;
	float coord[3];        /* s,t (2D) or the direction r (cube) */
	float ddx[3], ddy[3];  /* their derivatives within the pixel's quad */
	float bias;            /* the shader's bias argument */
} tb_ref_lookup;

typedef struct tb_ref_frag tb_ref_frag;

typedef void (*tb_ref_vs_fn)(const void *uniforms, const float *vertex, tb_ref_vertex_out *out);
/* Reads frag->var, calls tb_ref_texture_2d / _cube, writes out (RGBA). */
typedef void (*tb_ref_fs_fn)(const void *uniforms, tb_ref_frag *frag, float out[4]);
/* The interval twin of a fragment shader (interval.h): from the varyings
 * and an interval per channel of each lookup's colour (in the order the
 * shader makes them), an enclosure of every output channel. */
typedef void (*tb_ref_fs_interval_fn)(const void *uniforms, const float *var, const tb_ival (*lookups)[4],
				      tb_ival out[4]);

typedef struct tb_ref_draw_desc {
	tb_ref_vs_fn vs;
	tb_ref_fs_fn fs;
	/* Optional, required for shaders not monotonic in each lookup channel
	 * (normalize, dot, max, pow, reflect): the verifier bounds them with it.
	 * Without it, it takes the shader's extremes at the corners of the
	 * lookups' colour boxes, which only monotonic shaders have there. */
	tb_ref_fs_interval_fn fs_interval;
	const void *uniforms;
	const float *vertices;     /* floats_per_vertex floats each */
	int floats_per_vertex;
	const uint32_t *indices;   /* NULL: vertices in order */
	int count;                 /* vertices or indices; a multiple of 3 */
	int varyings;              /* how many of var[] the vertex shader writes */
	bool depth_test;           /* LESS, float depth (as D32F) */
	tb_cull cull;              /* default NONE; front = counter-clockwise in NDC */
	tb_blend blend;
	const tb_ref_texture *textures[TB_MAX_TEXTURES]; /* unit i = binding 1 + i */
	tb_sampler_desc samplers[TB_MAX_TEXTURES];       /* defaults filled by tb_ref_draw */
	tb_ref_rounding rounding;  /* NEAREST_MIPMAP rule for the reference image */
} tb_ref_draw_desc;

/* Per-pixel record. */
typedef struct tb_ref_pixel {
	uint8_t covered;   /* a draw wrote this pixel */
	uint8_t recorded;  /* the lookups below are valid (covered or a helper) */
	uint8_t lookups;
	uint8_t draw;      /* index of the draw that wrote (or touched) it */
	float var[TB_REF_MAX_VARYINGS]; /* the varyings it was shaded with */
	/* How ill-conditioned their interpolation is (the judge's precision
	 * model, verify.c interp_slack): w_ratio = w at the pixel times the
	 * largest 1/w of its triangle's vertices (1 when every vertex has the
	 * pixel's w; large for a floor clipped at the near plane, seen at its
	 * horizon), var_range[i] = how far varying i at a vertex lies from its
	 * value here. */
	float w_ratio;
	float var_range[TB_REF_MAX_VARYINGS];
	/* sum over its triangle's vertices of |d(screen barycentric)/dx| and
	 * /dy: how much the sample point's snapping error (a barycentric mix of
	 * the vertices' errors) may differ between neighbouring pixels; 2/size
	 * for a triangle `size` pixels across, large for a sliver */
	float bary_dx, bary_dy;
	float extrap; /* sum of |screen barycentrics|: 1 inside its triangle, more outside */
	uint32_t lookup_at; /* its lookups: tb_ref_pixel_lookups(target, pixel)[0 .. lookups-1] */
} tb_ref_pixel;

/* Coverage tolerances: how far an edge may move before a pixel's coverage
 * may differ between two conformant rasterizers. A rasterizer snaps each
 * vertex's framebuffer x and y to its sub-pixel grid of 2^-bits pixels
 * (Vulkan 1.3, "Rasterization", subPixelPrecisionBits; GL 4.6 core 14.6 and
 * Table 23.55, SUBPIXEL_BITS; at least 4 in both, Vulkan Table "Required
 * Limits"). Each vertex moves by at most e = 2^-bits along each axis, so
 * every point of an edge does too, and the edge's distance to a pixel
 * centre changes by at most e (|nx| + |ny|) <= e sqrt(2). The reference
 * marks uncertainty at one tolerance per precision from
 * TB_REF_SUBPIXEL_MAX down to TB_REF_SUBPIXEL_MIN bits (level k: bits
 * TB_REF_SUBPIXEL_MAX - k), so that the judge can take the device's own
 * precision after the reference was drawn. A device with more bits than
 * the maximum is judged at the maximum (slightly more lenient). */
#define TB_REF_SUBPIXEL_MAX 8
#define TB_REF_SUBPIXEL_MIN 4
#define TB_REF_COVER_LEVELS (TB_REF_SUBPIXEL_MAX - TB_REF_SUBPIXEL_MIN + 1)
/* The level for a device's sub-pixel bits (clamped to the range above). */
int tb_ref_cover_level(int subpixel_bits);
/* The tolerance radius of level k, in pixels: sqrt(2) 2^-(bits). */
double tb_ref_cover_radius(int level);

/* Another fragment that could have won a pixel: its triangle's edge passes
 * within the coverage tolerance of the centre (a torus occluding itself, a
 * sphere's rim over a floor), in front of the winner or behind one whose
 * own coverage is uncertain; or it covers the pixel too and its depth is
 * so close to the winner's that vertex snapping (which moves each depth by
 * up to 2^-bits times its slope) can reverse the depth test. The record holds its values at the pixel
 * centre (extrapolated like a helper's). */
typedef struct tb_ref_alt {
	tb_ref_pixel rec;
	float z;       /* its window depth (0..1), or -inf without a depth test */
	uint8_t level; /* the finest coverage level (tb_ref_cover_level) at which it is an
			* alternative: a device whose level is at least this may draw it */
	uint32_t next; /* the pixel's next alternative, index + 1; 0 ends */
} tb_ref_alt;

typedef struct tb_ref_target {
	int width, height;
	float *color;        /* RGBA float, width * height * 4 */
	float *depth;
	tb_ref_pixel *pixels;
	/* Per pixel, bit k set when at coverage level k some draw's triangles
	 * cover only part of the disc of that tolerance around the pixel centre,
	 * so its coverage by that draw is uncertain (the silhouette rule applies
	 * only there). Shared edges inside a draw do not count. */
	uint8_t *uncertain;
	uint16_t *cover_tmp; /* private: the draw's masks of 9 points per level */
	tb_ref_lookup *pool; /* every recorded pixel's lookups, appended (private) */
	size_t pool_len, pool_cap;
	tb_ref_alt *alts;    /* alternatives, linked per pixel from alt_head (private) */
	size_t alt_len, alt_cap;
	uint32_t *alt_head;  /* per pixel: index + 1 of its first alternative, 0 none */
	uint8_t *certain;    /* per pixel: its winner's triangle covers the whole tolerance disc */
	float *zslope;       /* per pixel: its winner's |dz/dx| + |dz/dy| (window depth per pixel) */
	char error[160];     /* why the last tb_ref_draw failed ("" when it did not) */
	float clear[4];
	int draws;
	tb_ref_draw_desc draw[TB_REF_MAX_DRAWS];
} tb_ref_target;

struct tb_ref_frag {
	float var[TB_REF_MAX_VARYINGS];
	int x, y;
	/* private to the rasterizer and the verifier */
	int mode;            /* capture, shade, or override */
	int next;            /* lookup counter within one invocation */
	int resolved;        /* capture: lookups before this one have their derivatives */
	bool overflow;       /* more than TB_REF_MAX_LOOKUPS lookups */
	tb_ref_lookup *lookups; /* this fragment's records */
	const tb_ref_draw_desc *draw;
	const float (*override)[4]; /* override mode: the colour each lookup returns */
};

/* Once per process, before the first target: keeps the targets' buffers
 * (tens of MB per case) in the heap for reuse instead of fresh mappings
 * from the kernel each case, whose page faults cost about 10 us each on
 * this VM (measured: 1875 more faults, about 25 ms, per 256x256 case). */
void tb_ref_memory_tune(void);

tb_ref_target *tb_ref_target_create(int width, int height);
void tb_ref_target_destroy(tb_ref_target *t);
void tb_ref_clear(tb_ref_target *t, const float rgba[4]);
/* Draws; false when the description is invalid, there are too many draws,
 * or a fragment made more than TB_REF_MAX_LOOKUPS lookups (t->error says
 * which). Dependent lookups are exact: the quad's fragments run in step,
 * one lookup at a time, so a lookup whose coordinate comes from an earlier
 * lookup's colour sees that colour and gets its own derivatives. */
bool tb_ref_draw(tb_ref_target *t, const tb_ref_draw_desc *desc);
/* Colours as RGBA8 (round to nearest), row 0 = NDC y = -1. */
void tb_ref_target_rgba8(const tb_ref_target *t, uint8_t *out);

/* For fragment shaders: a lookup in the texture bound at `unit`. */
void tb_ref_texture_2d(tb_ref_frag *f, int unit, const float st[2], float bias, float out[4]);
void tb_ref_texture_cube(tb_ref_frag *f, int unit, const float r[3], float bias, float out[4]);

/* For tests: the number of bands of rows a draw is cut into, one thread
 * each (0: automatic, one per core with at least 64 rows each). More
 * bands than cores run in turn; every count must give the same target. */
void tb_ref_set_bands(int bands);

/* A pixel's lookups (px->lookups of them). */
static inline const tb_ref_lookup *tb_ref_pixel_lookups(const tb_ref_target *t, const tb_ref_pixel *px)
{
	return t->pool + px->lookup_at;
}

/* The alternatives of pixel idx (y * width + x): the first with prev NULL,
 * then the one after prev; NULL at the end. */
static inline const tb_ref_alt *tb_ref_pixel_alt(const tb_ref_target *t, size_t idx, const tb_ref_alt *prev)
{
	uint32_t n = prev ? prev->next : t->alt_head[idx];
	return n ? &t->alts[n - 1] : NULL;
}

/* For the verifier: rerun a record's fragment shader (the pixel's own, or
 * one of its alternatives) with each lookup k returning lookup_colors[k]. */
void tb_ref_shade_record(const tb_ref_target *t, const tb_ref_pixel *px, int x, int y,
			 const float (*lookup_colors)[4], float out[4]);
/* For the verifier: rerun a record's fragment shader with lookup k
 * returning lookup_colors[k] and write the coordinate each lookup asks for
 * into coords[k]: where a dependent lookup goes when the colours it
 * depends on change. */
/* Both at once: the coordinates (as tb_ref_probe_coords) and the output. */
void tb_ref_probe(const tb_ref_target *t, const tb_ref_pixel *px, int x, int y, const float (*lookup_colors)[4],
		  float (*coords)[3], float out[4]);
void tb_ref_probe_coords(const tb_ref_target *t, const tb_ref_pixel *px, int x, int y,
			 const float (*lookup_colors)[4], float (*coords)[3]);
/* For the verifier: rerun a pixel's fragment shader with each lookup k
 * returning lookup_colors[k]. */
void tb_ref_shade_override(const tb_ref_target *t, int x, int y, const float (*lookup_colors)[4], float out[4]);

/* Texel-space derivatives {du/dx, dv/dx, du/dy, dv/dy} of a lookup for a
 * level-0 size w x h (cube: on the face the coordinate selects). */
void tb_ref_lookup_texel_derivs(const tb_ref_lookup *l, int w, int h, float d[4]);

/* The level-0 size (in texels) of the texture a lookup used. */
void tb_ref_lookup_size(const tb_ref_target *t, const tb_ref_pixel *px, int k, int *w, int *h);

#endif

/* relief_ideal.h - the true surface bump mapping's maps describe, ray-cast
 * (issue 10's quality figures).
 *
 * The surface is the mesh displaced along its normal by -depth (1 - h(s,
 * t)) (bench/scene/relief.h's depth convention): for the plane, the point
 * (x, y, z) lies on it where y = -depth (1 - h); for the torus, where its
 * distance from the ring circle is minor - depth (1 - h). Each ray is
 * sphere-traced to the mesh's outer shell, then marched through the shell
 * in steps of depth / 4 and refined by bisection; the normal is the
 * gradient of that implicit function (central differences in double), the
 * exact normal of the surface, not a map's. The caller shades each hit.
 * The plane's relief is seen through its square only (a ray that meets
 * y = 0 outside it misses, as on the mesh the techniques draw: there are
 * no side walls).
 *
 *   tb_relief_surface surf = { .shape = TB_RELIEF_TORUS, .radius = 1, .minor = 0.4, .repeat = { 5, 2 },
 *                              .depth = 0.04 };
 *   tb_relief_ideal(&surf, inv_view_proj, my_shade, my_ctx, clear, w, h, 3, out, err, sizeof err);
 *
 * Ownership: nothing is kept; out (RGBA8, w x h, row 0 = NDC y = -1) is
 * the caller's.
 */
#ifndef TB_RELIEF_IDEAL_H
#define TB_RELIEF_IDEAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

enum { TB_RELIEF_PLANE, TB_RELIEF_TORUS };

/* The height at (s, t) in [0, 1] (any reals; the field's period is 1) and
 * its derivatives. */
typedef void (*tb_relief_height_fn)(const void *ctx, double s, double t, double *h, double *dh_ds, double *dh_dt);

typedef struct tb_relief_surface {
	int shape;
	/* TB_RELIEF_PLANE: the 2 x 2 square in the x-z plane at y = 0, s = x + 1
	 * on x < 0 and 1 - x on x >= 0 (mirrored at x = 0), t = 1 - z.
	 * TB_RELIEF_TORUS: tb_mesh_torus's ring (radius, minor, repeat). */
	double radius, minor;
	double repeat[2];
	double depth;               /* world units below the mesh where h = 0 */
	tb_relief_height_fn height; /* NULL: tb_relief_height */
	const void *height_ctx;
} tb_relief_surface;

/* Colour of a hit: world point p, unit normal n, texture coordinate. */
typedef void (*tb_relief_shade_fn)(const void *ctx, const double p[3], const double n[3], double s, double t,
                                   double rgb[3]);

/* The plane's texture coordinate at x, z (the mirrored mapping). */
void tb_relief_plane_st(double x, double z, double *s, double *t);
/* The plane bump draws, [-1, 1]^2 at y = 0 facing +y, with that mapping: s
 * = x + 1 on the left half and 1 - x on the right (mirrored: tangent -x,
 * handedness w = -1), t = 1 - z; `cells` quads a side of each half, each
 * a tb_mesh_quad with its own tangent frame. False with m->error set. */
typedef struct tb_mesh tb_mesh;
bool tb_relief_plane_mesh(tb_mesh *m, int cells);
/* The texture coordinate of the point p: that of its projection on the
 * mesh (the torus's s in [0, repeat[0]), t in [0, repeat[1])). */
void tb_relief_surface_st(const tb_relief_surface *sf, const double p[3], double *s, double *t);

/* ss x ss rays a pixel through the inverse of the view-projection matrix
 * (column-major); misses take clear. False with err when out of memory. */
bool tb_relief_ideal(const tb_relief_surface *surf, const float inv_view_proj[16], tb_relief_shade_fn shade,
                     const void *ctx, const float clear[4], int width, int height, int ss, uint8_t *out, char *err,
                     size_t errlen);

#endif

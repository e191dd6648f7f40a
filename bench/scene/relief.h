/* relief.h - bump mapping's relief (issue 10): the height field defined
 * once in C, the maps made from it, and the true surface those maps
 * describe, ray-cast for the quality figures.
 *
 * The field is one brick tile with period 1 in u and v: four rows of two
 * bricks (each other row shifted by half a brick), mortar grooves with
 * smooth bevels between them, and a few round bumps on the bricks. Height
 * is 1 at the top of a bump, TB_RELIEF_BRICK on a brick, 0 in the mortar.
 * The maps (texture rows: row 0 = t = 0) are box-filtered over 4x4 points
 * per texel: the height map grey, the normal map the average of the unit
 * normals n = normalize(-scale dh/du, -scale dh/dv, 1) stored as
 * (n + 1) / 2 (not renormalised: shorter where the surface bends within
 * a texel), green along +v (normal_y=up) or -v (down), and the base map's
 * brick colours. bench/io/mkassets.c writes the same maps at build time
 * (assets/bump/), so the shipped files and the built-in maps agree.
 *
 *   uint8_t *h = malloc(n * n * 4);
 *   tb_relief_bake_height(n, h);
 *   double v, du, dv;
 *   tb_relief_height(0.3, 0.7, &v, &du, &dv);
 *
 * Depth convention (parallax mapping's): the mesh is the top of the relief
 * (h = 1); the true surface lies depth * (1 - h) below it along the mesh
 * normal, depth = scale * lambda in world units, lambda the mesh's world
 * length per texture unit.
 *
 * This file needs only libm and <stdint.h> (mkassets links it alone); the
 * ray caster (tb_relief_ideal) is in relief_ideal.c, with the library.
 */
#ifndef TB_RELIEF_H
#define TB_RELIEF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TB_RELIEF_BRICK 0.75 /* a brick's height */
#define TB_RELIEF_SIZE 256   /* the built-in and shipped maps' side */
#define TB_RELIEF_SCALE 0.03 /* the shipped normal map's scale (texture units of depth) */

/* The field at (u, v) (any reals: period 1) and its derivatives. */
void tb_relief_height(double u, double v, double *h, double *dh_du, double *dh_dv);
/* The base (albedo) colour at (u, v), RGB in [0, 1]. */
void tb_relief_base(double u, double v, double rgb[3]);

/* n x n RGBA8 maps in texture rows (row 0 = t = 0), alpha 255. */
void tb_relief_bake_height(int n, uint8_t *rgba);
/* ysign +1: green along +v (OpenGL's convention), -1: along -v. */
void tb_relief_bake_normal(int n, double scale, int ysign, uint8_t *rgba);
void tb_relief_bake_base(int n, uint8_t *rgba);

#endif

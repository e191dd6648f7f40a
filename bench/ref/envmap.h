/* envmap.h - environment-map coordinates on the CPU (../shared/SPEC.md).
 *
 * The reflection vector and the sphere-map coordinates of the compatibility
 * profile (12.1.3; GL 1.1 2.10.4), as small pure functions the reference
 * renderer and the tests share (tests/test_spheremap.c checks them against
 * the specification's example). Cube-map face selection is in sample.h
 * (tb_ref_cube_face).
 *
 *   float u[3] = { ... };       // unit eye-space position of the vertex
 *   float n[3] = { ... };       // eye-space normal
 *   float r[3], st[2];
 *   tb_ref_reflect(u, n, r);    // r = u - 2 (n . u) n
 *   tb_ref_sphere_map_st(r, st);
 *
 * Nothing allocates; outputs may not alias inputs.
 */
#ifndef TB_REF_ENVMAP_H
#define TB_REF_ENVMAP_H

/* r = i - 2 (n . i) n: i reflected about the plane with normal n (n is
 * used as given; the rule assumes it is unit length). */
void tb_ref_reflect(const float i[3], const float n[3], float r[3]);

/* Sphere-map coordinates of reflection vector r: m = 2 sqrt(rx^2 + ry^2 +
 * (rz + 1)^2), s = rx / m + 1/2, t = ry / m + 1/2. At r = (0, 0, -1), where
 * m = 0, the result is the limit from rx > 0, ry = 0: (1, 1/2), a point on
 * the map's rim. */
void tb_ref_sphere_map_st(const float r[3], float st[2]);

#endif

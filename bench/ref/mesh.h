/* mesh.h - the meshes techniques draw: a plane, a sphere, a torus and a cube
 * with positions, normals, tangents and texture coordinates, built once on
 * the CPU and drawn from the same arrays by the GPU (bench/scene/mesh_gpu.h) and
 * the reference rasterizer (tb_mesh_ref_geometry).
 *
 *   tb_mesh m;
 *   if (!tb_mesh_torus(&m, &(tb_mesh_desc){ .segments = 48, .repeat = { 4, 1 } }))
 *   	... m.error says why ...
 *   tb_ref_draw_desc d = { .vs = my_vs, .fs = my_fs, ... };
 *   tb_mesh_ref_geometry(&m, &d);       // vertices, floats_per_vertex, indices, count
 *   ...
 *   tb_mesh_free(&m);
 *
 * Vertex layout: TB_MESH_FLOATS_PER_VERTEX floats per vertex, the offsets
 * below in floats (TB_MESH_STRIDE and times sizeof(float) in bytes):
 *   position xyz, normal xyz (unit), tangent xyzw, texture coordinate st.
 * The tangent's xyz is the unit direction of dP/ds; its w (+1 or -1) is the
 * handedness: the bitangent, the direction of dP/dt, is w * cross(N, T).
 * Every builder here gives w = +1 (no mirrored mappings); a shader should
 * use w all the same.
 * Triangles: uint32 indices, three per triangle, counter-clockwise seen
 * from outside (the front face; cross(b - a, c - a) points along the vertex
 * normals), no degenerate triangle.
 * Seams: vertices are duplicated where the texture coordinates (sphere,
 * torus) or the normals (cube edges) jump, at exactly the same position, so
 * the surface is closed when vertices are compared by position.
 *
 * Ownership: a builder allocates the arrays of the tb_mesh it fills;
 * tb_mesh_free releases them (safe on a zeroed or failed mesh, and twice).
 */
#ifndef TB_REF_MESH_H
#define TB_REF_MESH_H

#include "bench/ref/raster.h"

#include <stdbool.h>
#include <stdint.h>

enum {
	TB_MESH_POSITION = 0,   /* xyz */
	TB_MESH_NORMAL = 3,     /* xyz */
	TB_MESH_TANGENT = 6,    /* xyzw */
	TB_MESH_TEXCOORD = 10,  /* st */
	TB_MESH_FLOATS_PER_VERTEX = 12,
	TB_MESH_STRIDE = TB_MESH_FLOATS_PER_VERTEX * 4, /* bytes; floats are 4 bytes (mesh.c checks) */
};

/* Zero means default, per shape (the defaults are filled in mesh.c only):
 * segments 1 for the plane and the cube (quads per side), 32 for the
 * sphere (around the y axis) and the torus (around its ring); rings 16
 * (sphere: pole to pole; torus: around the tube). size 2 (the plane's and
 * the cube's edge); radius 1 (sphere, the torus's ring); minor_radius 0.25
 * (the torus's tube, less than radius); repeat 1 (texture periods over
 * the whole s and t range). */
typedef struct tb_mesh_desc {
	int segments; /* plane, cube: 1..4096; sphere, torus: 3..4096 */
	int rings;    /* sphere: 2..4096; torus: 3..4096; plane, cube: unused */
	float size;
	float radius;
	float minor_radius;
	float repeat[2]; /* s and t go from 0 to repeat[0] and repeat[1] */
} tb_mesh_desc;

typedef struct tb_mesh {
	float *vertices;    /* vertex_count * TB_MESH_FLOATS_PER_VERTEX */
	uint32_t *indices;  /* index_count, a multiple of 3 */
	int vertex_count, index_count;
	char error[96];     /* why a builder failed */
} tb_mesh;

/* A quad written into caller storage: vertices[4 * TB_MESH_FLOATS_PER_VERTEX]
 * from the four corners (counter-clockwise seen from the front) and their
 * texture coordinates, indices[6] = 0, 1, 2, 0, 2, 3; the normal from the
 * corners, the tangent along dP/ds with its handedness (along the first
 * edge when the coordinates are degenerate). Returns the mesh viewing that
 * storage: not owned, never tb_mesh_free it. */
tb_mesh tb_mesh_quad(float *vertices, uint32_t indices[6], const float corners[4][3], const float st[4][2]);

/* Builders; each resets *m first. False with the reason in m->error (a
 * value out of range, no memory), the arrays then NULL.
 * plane: the square [-size/2, size/2]^2 in the x-z plane at y = 0, facing
 *   +y; s grows along +x, t along -z (s, t = 0 at (-size/2, 0, size/2)),
 *   segments x segments quads.
 * sphere: centred at the origin; s goes once around the y axis (from +x
 *   towards -z, counter-clockwise seen from +y), t from the south pole
 *   (-y, t = 0) to the north pole; a seam at s = 0 and 1. The pole
 *   vertices are one per segment, at s of the middle of their segment.
 * torus: its ring in the x-z plane around the y axis, radius `radius`, the
 *   tube `minor_radius`; s goes around the ring as the sphere's does, t
 *   around the tube starting on the outer equator, then up (+y); seams at
 *   s = 0 and t = 0.
 * cube: the cube [-size/2, size/2]^3; each face its own vertices (its
 *   normal is the face's) with s, t from 0 to repeat across it, the face's
 *   image upright seen from outside (t up along +y on the four side faces,
 *   along -z on top, +z on the bottom). */
bool tb_mesh_plane(tb_mesh *m, const tb_mesh_desc *desc);
bool tb_mesh_sphere(tb_mesh *m, const tb_mesh_desc *desc);
bool tb_mesh_torus(tb_mesh *m, const tb_mesh_desc *desc);
bool tb_mesh_cube(tb_mesh *m, const tb_mesh_desc *desc);
void tb_mesh_free(tb_mesh *m);

/* Points the geometry fields of a reference draw (vertices,
 * floats_per_vertex, indices, count) at the mesh; the mesh must outlive
 * the reference target. Other fields are left as they are. */
void tb_mesh_ref_geometry(const tb_mesh *m, tb_ref_draw_desc *d);

#endif

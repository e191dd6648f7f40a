/* mesh_gpu.h - a tb_mesh (bench/ref/mesh.h) on the device: its vertex and
 * index buffers in one call, the vertex layout for tb_make_program, and the
 * geometry fields of a draw.
 *
 *   tb_mesh m;
 *   tb_mesh_sphere(&m, &(tb_mesh_desc){ .segments = 64 });
 *   tb_program_desc pd = { .technique = "envmap", .name = "reflect", .depth_test = true };
 *   tb_mesh_layout(&pd, 0);                     // all four attributes
 *   tb_program prog = tb_make_program(dev, &pd);
 *   tb_mesh_gpu g = tb_mesh_gpu_create(dev, &m); // g.vertices.id == 0: tb_device_error(dev)
 *   tb_draw_desc dd = { .program = prog, .uniforms = &u, .uniforms_size = sizeof u };
 *   tb_mesh_gpu_geometry(&g, &dd);              // vertices, indices, first, count
 *   tb_draw(dev, &dd);
 *   ...
 *   tb_mesh_gpu_destroy(dev, &g);               // then tb_mesh_free(&m) when the reference is done
 *
 * Attribute locations (TB_MESH_LOC_*) follow the fixed-function convention
 * of render.h where it has one (0 position, 1 texture coordinate, 3
 * normal), so a mesh drawn by a fixed-function program (sphere-map texgen
 * needs normals) uses the same layout without its tangent; the tangent is
 * at 4.
 *
 * Ownership: the buffers are the tb_mesh_gpu's (tb_mesh_gpu_destroy, safe on
 * a failed or zeroed one and twice); the tb_mesh stays the caller's and may
 * be freed once the buffers exist (the device keeps its own copy).
 */
#ifndef TB_MESH_GPU_H
#define TB_MESH_GPU_H

#include "bench/render/render.h"
#include "bench/ref/ref.h"

enum {
	TB_MESH_LOC_POSITION = 0,
	TB_MESH_LOC_TEXCOORD = 1,
	TB_MESH_LOC_NORMAL = 3,
	TB_MESH_LOC_TANGENT = 4,
};

/* Which attributes tb_mesh_layout declares; 0 means all four. */
enum {
	TB_MESH_ATTR_POSITION = 1 << 0,
	TB_MESH_ATTR_NORMAL = 1 << 1,
	TB_MESH_ATTR_TANGENT = 1 << 2,
	TB_MESH_ATTR_TEXCOORD = 1 << 3,
	TB_MESH_ATTR_ALL = 15,
};

typedef struct tb_mesh_gpu {
	tb_buffer vertices, indices;
	int count; /* indices to draw */
} tb_mesh_gpu;

/* Uploads m's vertices and indices. On failure both handles are 0 (what was
 * made is destroyed) and tb_device_error(dev) says why. */
tb_mesh_gpu tb_mesh_gpu_create(tb_device *dev, const tb_mesh *m);
void tb_mesh_gpu_destroy(tb_device *dev, tb_mesh_gpu *g);

/* Sets the program's attribs (the TB_MESH_ATTR_* bits of `attrs`, in the
 * order position, texture coordinate, normal, tangent, at TB_MESH_LOC_*)
 * and stride (TB_MESH_STRIDE). The rest of the description is left as it
 * is; attribs beyond those set are cleared. */
void tb_mesh_layout(tb_program_desc *pd, unsigned attrs);

/* Sets the draw's vertices, indices, first (0) and count from g. */
void tb_mesh_gpu_geometry(const tb_mesh_gpu *g, tb_draw_desc *d);

#endif

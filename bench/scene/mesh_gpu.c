/* mesh_gpu.c - tb_mesh buffers, vertex layout and draw geometry on the
 * render interface (mesh_gpu.h). Kept out of bench/ref/ so the reference
 * side of the mesh needs no device.
 */
#include "bench/scene/mesh_gpu.h"

#include <string.h>

tb_mesh_gpu tb_mesh_gpu_create(tb_device *dev, const tb_mesh *m)
{
	tb_mesh_gpu g = { .count = m->index_count };
	g.vertices = tb_make_buffer(dev, &(tb_buffer_desc){
						 .type = TB_BUFFER_VERTEX,
						 .data = m->vertices,
						 .size = (size_t)m->vertex_count * TB_MESH_STRIDE,
						 .label = "mesh vertices",
					 });
	if (!g.vertices.id)
		return (tb_mesh_gpu){ 0 };
	g.indices = tb_make_buffer(dev, &(tb_buffer_desc){
						.type = TB_BUFFER_INDEX,
						.data = m->indices,
						.size = (size_t)m->index_count * sizeof(uint32_t),
						.label = "mesh indices",
					});
	if (!g.indices.id) {
		tb_destroy_buffer(dev, g.vertices);
		return (tb_mesh_gpu){ 0 };
	}
	return g;
}

void tb_mesh_gpu_destroy(tb_device *dev, tb_mesh_gpu *g)
{
	tb_destroy_buffer(dev, g->indices);
	tb_destroy_buffer(dev, g->vertices);
	*g = (tb_mesh_gpu){ 0 };
}

void tb_mesh_layout(tb_program_desc *pd, unsigned attrs)
{
	static const struct {
		unsigned bit;
		tb_vertex_attrib a;
	} table[] = {
		{ TB_MESH_ATTR_POSITION, { TB_MESH_LOC_POSITION, 3, TB_MESH_POSITION * (int)sizeof(float) } },
		{ TB_MESH_ATTR_TEXCOORD, { TB_MESH_LOC_TEXCOORD, 2, TB_MESH_TEXCOORD * (int)sizeof(float) } },
		{ TB_MESH_ATTR_NORMAL, { TB_MESH_LOC_NORMAL, 3, TB_MESH_NORMAL * (int)sizeof(float) } },
		{ TB_MESH_ATTR_TANGENT, { TB_MESH_LOC_TANGENT, 4, TB_MESH_TANGENT * (int)sizeof(float) } },
	};
	if (!attrs)
		attrs = TB_MESH_ATTR_ALL;
	memset(pd->attribs, 0, sizeof pd->attribs);
	int n = 0;
	for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
		if (attrs & table[k].bit)
			pd->attribs[n++] = table[k].a;
	pd->stride = TB_MESH_STRIDE;
}

void tb_mesh_gpu_geometry(const tb_mesh_gpu *g, tb_draw_desc *d)
{
	d->vertices = g->vertices;
	d->indices = g->indices;
	d->first = 0;
	d->count = g->count;
}

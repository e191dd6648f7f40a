/* test_misuse.c - render.c's validation layer: every misuse of the render
 * interface fails with the same message on every backend, and the device
 * goes on working after it.
 *
 *   test_misuse <backend>      e.g. null, gl, gl:compat, gl:egl, vk
 *
 * Each entry of the table below makes one mistake (call order, a texture
 * sampled while rendered into, out-of-range indices, oversized uniforms, a
 * sampler past the texture units, destroyed and stale handles of every kind
 * of object, ...) and names the exact message render.h's contract gives
 * for it, the same for every backend ("HANDLE" stands for the handle the
 * entry used, as 0x%08x). After each mistake a correct frame must still
 * draw (a flat colour over the clear colour; the null backend, which draws
 * nothing, shows the clear colour). Exit 0: all passed; 1: a check failed;
 * 77: the backend cannot open here (ctest skips). Shaders:
 * shaders/test_backend/quad.* and shaders/test_misuse/.
 */
#include "check.h"
#include "bench/render/render.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quad_params.h"

/* What every entry uses; made in this order on a fresh device, so slot
 * numbers in the messages ("render target #1") are the same everywhere. */
typedef struct fixture {
	tb_device *dev;
	bool draws;            /* not the null backend */
	tb_texture tex, rt, cube;
	tb_sampler smp;
	tb_buffer quad, quad_idx, bad_idx;
	tb_program strip, tris, cube_prog;
	tb_target main, second, rt_target, cube_target;
	char msg[TB_ERR_LEN];  /* the failed call's message */
} fixture;

static const params flat_red = { { 0, 0, 0, 0 }, { 1, 0, 0, 1 }, { 1, 1, 0, 0 }, { 0, 0, 0, 0 } };
static const float clear_blue[4] = { 0, 0, 1, 1 };

static tb_draw_desc quad_draw(const fixture *f)
{
	tb_draw_desc d = { .program = f->strip, .vertices = f->quad, .count = 4, .uniforms = &flat_red,
			   .uniforms_size = sizeof flat_red };
	d.textures[0] = (tb_binding){ f->tex, f->smp };
	return d;
}

/* Keeps the message of the call that just failed; true when it failed. */
static bool refused(fixture *f, bool ok)
{
	snprintf(f->msg, sizeof f->msg, "%s", ok ? "(the call succeeded)" : tb_device_error(f->dev));
	return !ok;
}

static bool open_frame_pass(fixture *f, tb_target t)
{
	return CHECK(tb_frame_begin(f->dev) && tb_pass_begin(f->dev, t, clear_blue), "frame and pass: %s",
		     tb_device_error(f->dev));
}

static void close_pass_frame(fixture *f)
{
	double ms;
	CHECK(tb_pass_end(f->dev) && tb_frame_end(f->dev, &ms), "pass and frame end: %s", tb_device_error(f->dev));
}

/* --- the misuses ---------------------------------------------------------- */

static bool draw_outside_pass(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	tb_draw_desc d = quad_draw(f);
	CHECK(tb_frame_begin(f->dev), "frame begin: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_draw(f->dev, &d));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	return r;
}

static bool draw_outside_frame(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	return refused(f, tb_draw(f->dev, &d));
}

static bool pass_outside_frame(fixture *f, uint32_t *h)
{
	(void)h;
	return refused(f, tb_pass_begin(f->dev, f->main, clear_blue));
}

static bool pass_inside_pass(fixture *f, uint32_t *h)
{
	(void)h;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_pass_begin(f->dev, f->second, clear_blue));
	close_pass_frame(f);
	return r;
}

static bool pass_end_without_begin(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	CHECK(tb_frame_begin(f->dev), "frame begin: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_pass_end(f->dev));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	return r;
}

static bool frame_inside_frame(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	CHECK(tb_frame_begin(f->dev), "frame begin: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_frame_begin(f->dev));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	return r;
}

static bool frame_end_without_begin(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	return refused(f, tb_frame_end(f->dev, &ms));
}

static bool frame_end_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_frame_end(f->dev, &ms));
	close_pass_frame(f);
	return r;
}

static uint8_t texels[8 * 8 * 4];

static bool upload_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_texture_upload(f->dev, f->tex, 0, 0, texels));
	close_pass_frame(f);
	return r;
}

/* Between two passes: GL once allowed this where Vulkan refused it. */
static bool upload_between_passes(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	if (!open_frame_pass(f, f->main))
		return false;
	CHECK(tb_pass_end(f->dev), "pass end: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_texture_upload(f->dev, f->tex, 0, 0, texels));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	return r;
}

static bool texture_read_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	uint8_t px[8 * 8 * 4];
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_texture_read(f->dev, f->tex, 0, 0, px));
	close_pass_frame(f);
	return r;
}

static bool target_read_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	uint8_t px[8 * 8 * 4];
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_target_read(f->dev, f->second, px));
	close_pass_frame(f);
	return r;
}

static bool mipmaps_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_texture_generate_mipmaps(f->dev, f->tex));
	close_pass_frame(f);
	return r;
}

static bool texture_made_in_pass(fixture *f, uint32_t *h)
{
	(void)h;
	if (!open_frame_pass(f, f->main))
		return false;
	tb_texture t = tb_make_texture(f->dev, &(tb_texture_desc){ .width = 4, .height = 4, .label = "late" });
	bool r = refused(f, t.id != 0);
	close_pass_frame(f);
	tb_destroy_texture(f->dev, t);
	return r;
}

static bool sample_pass_target(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.textures[0].texture = f->rt;
	if (!open_frame_pass(f, f->rt_target))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool sample_cube_of_target_face(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.program = f->cube_prog;
	d.textures[0].texture = f->cube;
	if (!open_frame_pass(f, f->cube_target))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

/* bad_idx is 0, 1, 2, 2, 1, 7 over 4 vertices: its first triangle is fine. */
static bool index_past_vertices(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.program = f->tris;
	d.indices = f->bad_idx;
	d.count = 6;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	d.count = 3;
	CHECK(tb_draw(f->dev, &d), "the first triangle of the bad index buffer (indices 0, 1, 2) is refused: %s",
	      tb_device_error(f->dev));
	close_pass_frame(f);
	return r;
}

static bool indices_past_index_buffer(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.program = f->tris;
	d.indices = f->quad_idx;
	d.first = 3;
	d.count = 6;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool vertices_past_vertex_buffer(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.count = 5;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool uniforms_past_block(fixture *f, uint32_t *h)
{
	(void)h;
	float big[20] = { 0 };
	tb_draw_desc d = quad_draw(f);
	d.uniforms = big;
	d.uniforms_size = sizeof big;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool sampler_past_units(fixture *f, uint32_t *h)
{
	(void)h;
	tb_program p = tb_make_program(f->dev, &(tb_program_desc){
		.technique = "test_misuse", .name = "units", .attribs = { { 0, 2, 0 }, { 1, 2, 8 } }, .stride = 16,
		.primitive = TB_PRIM_TRIANGLE_STRIP });
	bool r = refused(f, p.id != 0);
	tb_destroy_program(f->dev, p);
	return r;
}

static bool cube_where_2d_sampled(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.textures[0].texture = f->cube;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool sampled_binding_empty(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.textures[0] = (tb_binding){ 0 };
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool texture_without_sampler(fixture *f, uint32_t *h)
{
	(void)h;
	tb_draw_desc d = quad_draw(f);
	d.textures[0].sampler = (tb_sampler){ 0 };
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

/* --- destroyed and stale handles, one kind at a time ---------------------- */

static tb_texture new_texture(fixture *f, const char *label)
{
	tb_texture t =
		tb_make_texture(f->dev, &(tb_texture_desc){ .width = 8, .height = 8, .levels = 1, .label = label });
	CHECK(t.id != 0, "make texture '%s': %s", label, tb_device_error(f->dev));
	return t;
}

static bool destroyed_texture(fixture *f, uint32_t *h)
{
	tb_texture t = new_texture(f, "gone");
	tb_destroy_texture(f->dev, t);
	*h = t.id;
	return refused(f, tb_texture_upload(f->dev, t, 0, 0, texels));
}

/* The old handle fails naming the new object; the new one works, and
 * destroying the old handle again leaves it alone. */
static bool stale_texture(fixture *f, uint32_t *h)
{
	tb_texture old = new_texture(f, "old");
	tb_destroy_texture(f->dev, old);
	tb_texture t = new_texture(f, "new");
	*h = old.id;
	CHECK((t.id & 0xffff) == (old.id & 0xffff) && t.id != old.id, "texture 'new' (0x%08x) did not reuse the slot "
	      "of 'old' (0x%08x) with a new generation", t.id, old.id);
	bool r = refused(f, tb_texture_upload(f->dev, old, 0, 0, texels));
	tb_destroy_texture(f->dev, old);
	CHECK(tb_texture_upload(f->dev, t, 0, 0, texels), "texture 'new' after destroying the stale handle again: %s",
	      tb_device_error(f->dev));
	tb_destroy_texture(f->dev, t);
	return r;
}

static bool destroyed_sampler(fixture *f, uint32_t *h)
{
	tb_sampler s = tb_make_sampler(f->dev, &(tb_sampler_desc){ 0 });
	tb_destroy_sampler(f->dev, s);
	*h = s.id;
	tb_draw_desc d = quad_draw(f);
	d.textures[0].sampler = s;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool stale_sampler(fixture *f, uint32_t *h)
{
	tb_sampler old = tb_make_sampler(f->dev, &(tb_sampler_desc){ 0 });
	tb_destroy_sampler(f->dev, old);
	tb_sampler s = tb_make_sampler(f->dev, &(tb_sampler_desc){ .mag_filter = TB_FILTER_NEAREST });
	*h = old.id;
	tb_draw_desc d = quad_draw(f);
	d.textures[0].sampler = old;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	tb_destroy_sampler(f->dev, old);
	d.textures[0].sampler = s;
	CHECK(tb_draw(f->dev, &d), "draw with the new sampler: %s", tb_device_error(f->dev));
	close_pass_frame(f);
	tb_destroy_sampler(f->dev, s);
	return r;
}

static const float quad_vertices[] = { -1, -1, 0, 0, 1, -1, 1, 0, -1, 1, 0, 1, 1, 1, 1, 1 };

static tb_buffer new_quad(fixture *f, const char *label)
{
	tb_buffer b = tb_make_buffer(f->dev, &(tb_buffer_desc){ .data = quad_vertices, .size = sizeof quad_vertices,
								.label = label });
	CHECK(b.id != 0, "make buffer '%s': %s", label, tb_device_error(f->dev));
	return b;
}

static bool destroyed_buffer(fixture *f, uint32_t *h)
{
	tb_buffer b = new_quad(f, "gone");
	tb_destroy_buffer(f->dev, b);
	*h = b.id;
	tb_draw_desc d = quad_draw(f);
	d.vertices = b;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool stale_buffer(fixture *f, uint32_t *h)
{
	tb_buffer old = new_quad(f, "old");
	tb_destroy_buffer(f->dev, old);
	tb_buffer b = new_quad(f, "new");
	*h = old.id;
	tb_draw_desc d = quad_draw(f);
	d.vertices = old;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	tb_destroy_buffer(f->dev, old);
	d.vertices = b;
	CHECK(tb_draw(f->dev, &d), "draw from the new buffer: %s", tb_device_error(f->dev));
	close_pass_frame(f);
	tb_destroy_buffer(f->dev, b);
	return r;
}

static tb_program new_program(fixture *f, const char *technique, const char *name)
{
	tb_program p = tb_make_program(f->dev, &(tb_program_desc){
		.technique = technique, .name = name, .attribs = { { 0, 2, 0 }, { 1, 2, 8 } }, .stride = 16,
		.primitive = TB_PRIM_TRIANGLE_STRIP });
	CHECK(p.id != 0, "program %s/%s: %s", technique, name, tb_device_error(f->dev));
	return p;
}

static bool destroyed_program(fixture *f, uint32_t *h)
{
	tb_program p = new_program(f, "test_backend", "quad");
	tb_destroy_program(f->dev, p);
	*h = p.id;
	tb_draw_desc d = quad_draw(f);
	d.program = p;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

static bool stale_program(fixture *f, uint32_t *h)
{
	tb_program old = new_program(f, "test_backend", "quad");
	tb_destroy_program(f->dev, old);
	tb_program p = new_program(f, "test_misuse", "cube");
	*h = old.id;
	tb_draw_desc d = quad_draw(f);
	d.program = old;
	if (!open_frame_pass(f, f->main))
		return false;
	bool r = refused(f, tb_draw(f->dev, &d));
	tb_destroy_program(f->dev, old);
	d.program = p;
	d.textures[0].texture = f->cube;
	CHECK(tb_draw(f->dev, &d), "draw with the new program: %s", tb_device_error(f->dev));
	close_pass_frame(f);
	tb_destroy_program(f->dev, p);
	return r;
}

static bool destroyed_target(fixture *f, uint32_t *h)
{
	double ms;
	tb_target t = tb_make_target(f->dev, &(tb_target_desc){ .width = 16, .height = 16 });
	CHECK(t.id != 0, "make target: %s", tb_device_error(f->dev));
	tb_destroy_target(f->dev, t);
	*h = t.id;
	CHECK(tb_frame_begin(f->dev), "frame begin: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_pass_begin(f->dev, t, clear_blue));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	return r;
}

static bool stale_target(fixture *f, uint32_t *h)
{
	double ms;
	tb_target old = tb_make_target(f->dev, &(tb_target_desc){ .width = 16, .height = 16 });
	tb_destroy_target(f->dev, old);
	tb_target t = tb_make_target(f->dev, &(tb_target_desc){ .width = 8, .height = 8 });
	CHECK(old.id && t.id, "make targets: %s", tb_device_error(f->dev));
	*h = old.id;
	uint8_t px[8 * 8 * 4];
	bool r = refused(f, tb_target_read(f->dev, old, px));
	tb_destroy_target(f->dev, old);
	CHECK(tb_frame_begin(f->dev) && tb_pass_begin(f->dev, t, clear_blue) && tb_pass_end(f->dev) &&
	      tb_frame_end(f->dev, &ms) && tb_target_read(f->dev, t, px), "a pass on the new target: %s",
	      tb_device_error(f->dev));
	tb_destroy_target(f->dev, t);
	return r;
}

/* A target whose texture is destroyed fails from then on (its handle stays
 * the owner's to destroy). */
static bool target_of_destroyed_texture(fixture *f, uint32_t *h)
{
	(void)h;
	double ms;
	tb_texture tex = new_texture(f, "doomed");
	tb_target t = tb_make_target(f->dev, &(tb_target_desc){ .texture = tex });
	CHECK(t.id != 0, "make target on 'doomed': %s", tb_device_error(f->dev));
	tb_destroy_texture(f->dev, tex);
	CHECK(tb_frame_begin(f->dev), "frame begin: %s", tb_device_error(f->dev));
	bool r = refused(f, tb_pass_begin(f->dev, t, clear_blue));
	CHECK(tb_frame_end(f->dev, &ms), "frame end: %s", tb_device_error(f->dev));
	tb_destroy_target(f->dev, t);
	return r;
}

/* A texture destroyed inside a frame: the handle dies at once, the device
 * object after frame_end (the frame's commands may still use it). */
static bool destroyed_inside_frame(fixture *f, uint32_t *h)
{
	tb_texture t = new_texture(f, "brief");
	CHECK(tb_texture_upload(f->dev, t, 0, 0, texels), "upload 'brief': %s", tb_device_error(f->dev));
	tb_draw_desc d = quad_draw(f);
	d.textures[0].texture = t;
	*h = t.id;
	if (!open_frame_pass(f, f->main))
		return false;
	CHECK(tb_draw(f->dev, &d), "draw sampling 'brief': %s", tb_device_error(f->dev));
	tb_destroy_texture(f->dev, t);
	bool r = refused(f, tb_draw(f->dev, &d));
	close_pass_frame(f);
	return r;
}

typedef struct misuse {
	const char *what;
	bool (*run)(fixture *f, uint32_t *handle);
	const char *message; /* "HANDLE": the handle the entry used, as 0x%08x */
} misuse;

static const misuse misuses[] = {
	{ "draw outside a pass", draw_outside_pass,
	  "draw: program 'test_backend/quad': outside a pass (call tb_pass_begin first)" },
	{ "draw outside a frame", draw_outside_frame,
	  "draw: program 'test_backend/quad': outside a pass (call tb_pass_begin first)" },
	{ "pass outside a frame", pass_outside_frame,
	  "pass begin: render target #1 (16x16): outside a frame (call tb_frame_begin first)" },
	{ "pass inside a pass", pass_inside_pass,
	  "pass begin: render target #2 (8x8): a pass on render target #1 (16x16) is open (call tb_pass_end first)" },
	{ "pass end without begin", pass_end_without_begin, "pass end: no pass is open (call tb_pass_begin first)" },
	{ "frame inside a frame", frame_inside_frame,
	  "frame begin: a frame is already open (call tb_frame_end first)" },
	{ "frame end without begin", frame_end_without_begin,
	  "frame end: no frame is open (call tb_frame_begin first)" },
	{ "frame end with a pass open", frame_end_in_pass,
	  "frame end: the pass on render target #1 (16x16) is not ended (call tb_pass_end first)" },
	{ "upload inside a pass", upload_in_pass,
	  "texture upload: texture 'tex': inside a pass; uploads happen outside frames (after tb_frame_end)" },
	{ "upload between passes", upload_between_passes,
	  "texture upload: texture 'tex': inside a frame; uploads happen outside frames (after tb_frame_end)" },
	{ "texture read-back inside a pass", texture_read_in_pass,
	  "texture read: texture 'tex': inside a pass; reads happen outside frames (after tb_frame_end)" },
	{ "target read-back inside a pass", target_read_in_pass,
	  "target read: render target #2 (8x8): inside a pass; reads happen outside frames (after tb_frame_end)" },
	{ "mipmap generation inside a pass", mipmaps_in_pass,
	  "generate mipmaps: texture 'tex': inside a pass; mipmaps are generated outside passes" },
	{ "a texture made inside a pass", texture_made_in_pass,
	  "texture 'late': created inside a pass (make objects outside passes)" },
	{ "sampling the pass's render target", sample_pass_target,
	  "draw: binding 1: texture 'rt' is sampled while its level 0 is the pass's render target" },
	{ "sampling a cube whose face is the render target", sample_cube_of_target_face,
	  "draw: binding 1: cube texture 'cube' is sampled while its face 2 level 0 is the pass's render target" },
	{ "an index past the vertex buffer", index_past_vertices,
	  "draw: index 7 at 5 of index buffer 'bad indices' is past the 4 vertices of vertex buffer 'quad'" },
	{ "indices past the index buffer", indices_past_index_buffer,
	  "draw: program 'test_backend/quad': indices 3..8 past the end of index buffer 'quad indices' (6 indices)" },
	{ "vertices past the vertex buffer", vertices_past_vertex_buffer,
	  "draw: program 'test_backend/quad': vertices 0..4 past the end of vertex buffer 'quad' (4 vertices of 16 "
	  "bytes)" },
	{ "uniforms larger than the block", uniforms_past_block,
	  "draw: program 'test_backend/quad': 80 uniform bytes, its uniform block holds 64" },
	{ "a sampler past the texture units", sampler_past_units,
	  "program 'test_misuse/units': sampler 'extra' at binding 5: textures bind at 1..4 (TB_MAX_TEXTURES units)" },
	{ "a cube texture where the program samples a 2D one", cube_where_2d_sampled,
	  "draw: binding 1: program 'test_backend/quad' samples a 2D texture there, texture 'cube' is a cube "
	  "texture" },
	{ "no texture where the program samples one", sampled_binding_empty,
	  "draw: program 'test_backend/quad' samples a 2D texture at binding 1; the draw binds none there" },
	{ "a texture without a sampler", texture_without_sampler,
	  "draw: binding 1: texture 'tex' without a sampler" },
	{ "a destroyed texture", destroyed_texture, "texture upload: texture 'gone' was destroyed (handle HANDLE)" },
	{ "a stale texture handle (slot reused)", stale_texture,
	  "texture upload: stale texture handle HANDLE: that texture was destroyed and its slot now holds texture "
	  "'new'" },
	{ "a destroyed sampler", destroyed_sampler, "draw: sampler #2 was destroyed (handle HANDLE)" },
	{ "a stale sampler handle (slot reused)", stale_sampler,
	  "draw: stale sampler handle HANDLE: that sampler was destroyed and its slot now holds sampler #2" },
	{ "a destroyed buffer", destroyed_buffer, "draw: vertex buffer 'gone' was destroyed (handle HANDLE)" },
	{ "a stale buffer handle (slot reused)", stale_buffer,
	  "draw: stale buffer handle HANDLE: that buffer was destroyed and its slot now holds vertex buffer 'new'" },
	{ "a destroyed program", destroyed_program, "draw: program 'test_backend/quad' was destroyed (handle HANDLE)" },
	{ "a stale program handle (slot reused)", stale_program,
	  "draw: stale program handle HANDLE: that program was destroyed and its slot now holds program "
	  "'test_misuse/cube'" },
	{ "a destroyed render target", destroyed_target,
	  "pass begin: render target #5 (16x16) was destroyed (handle HANDLE)" },
	{ "a stale render target handle (slot reused)", stale_target,
	  "target read: stale render target handle HANDLE: that render target was destroyed and its slot now holds "
	  "render target #5 (8x8)" },
	{ "a render target whose texture was destroyed", target_of_destroyed_texture,
	  "pass begin: render target #5 (texture 'doomed' face 0 level 0): its texture was destroyed" },
	{ "a texture destroyed inside a frame", destroyed_inside_frame,
	  "draw: texture 'brief' was destroyed (handle HANDLE)" },
};

/* The expected message with HANDLE replaced by the handle. */
static void expected(const char *msg, uint32_t handle, char *out, size_t n)
{
	const char *at = strstr(msg, "HANDLE");
	if (at)
		snprintf(out, n, "%.*s0x%08x%s", (int)(at - msg), msg, handle, at + 6);
	else
		snprintf(out, n, "%s", msg);
}

/* A correct frame: a flat red quad over the blue clear on the main target
 * (the null backend shows the clear only). */
static void good_frame(fixture *f, const char *after)
{
	double ms;
	tb_draw_desc d = quad_draw(f);
	uint8_t px[16 * 16 * 4];
	bool ok = tb_frame_begin(f->dev) && tb_pass_begin(f->dev, f->main, clear_blue) && tb_draw(f->dev, &d) &&
		  tb_pass_end(f->dev) && tb_frame_end(f->dev, &ms) && tb_target_read(f->dev, f->main, px);
	if (!CHECK(ok, "after '%s': a correct frame fails: %s", after, tb_device_error(f->dev)))
		return;
	const uint8_t want[4] = { (uint8_t)(f->draws ? 255 : 0), 0, (uint8_t)(f->draws ? 0 : 255), 255 };
	int bad = 0;
	for (int i = 0; i < 16 * 16; i++)
		bad += memcmp(px + 4 * i, want, 4) != 0;
	CHECK(bad == 0, "after '%s': %d of 256 pixels are not %d,%d,%d,%d", after, bad, want[0], want[1], want[2],
	      want[3]);
}

static bool setup(fixture *f)
{
	tb_device *dev = f->dev;
	static const uint32_t idx[] = { 0, 1, 2, 2, 1, 3 }, bad[] = { 0, 1, 2, 2, 1, 7 };
	const tb_vertex_attrib attribs[2] = { { 0, 2, 0 }, { 1, 2, 8 } };
	for (size_t i = 0; i < sizeof texels; i++)
		texels[i] = (uint8_t)(i * 37);
	f->tex = tb_make_texture(dev, &(tb_texture_desc){ .width = 8, .height = 8, .levels = 1, .label = "tex" });
	f->rt = tb_make_texture(dev, &(tb_texture_desc){ .width = 16, .height = 16, .levels = 1, .label = "rt" });
	f->cube = tb_make_texture(dev, &(tb_texture_desc){ .type = TB_TEXTURE_CUBE, .width = 8, .height = 8,
							   .levels = 1, .label = "cube" });
	f->smp = tb_make_sampler(dev, &(tb_sampler_desc){ .mag_filter = TB_FILTER_NEAREST });
	f->quad = tb_make_buffer(dev, &(tb_buffer_desc){ .data = quad_vertices, .size = sizeof quad_vertices,
							 .label = "quad" });
	f->quad_idx = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = idx, .size = sizeof idx,
							     .label = "quad indices" });
	f->bad_idx = tb_make_buffer(dev, &(tb_buffer_desc){ .type = TB_BUFFER_INDEX, .data = bad, .size = sizeof bad,
							    .label = "bad indices" });
	tb_program_desc pd = { .technique = "test_backend", .name = "quad", .stride = 16,
			       .primitive = TB_PRIM_TRIANGLE_STRIP };
	memcpy(pd.attribs, attribs, sizeof attribs);
	f->strip = tb_make_program(dev, &pd);
	pd.primitive = TB_PRIM_TRIANGLES;
	f->tris = tb_make_program(dev, &pd);
	pd = (tb_program_desc){ .technique = "test_misuse", .name = "cube", .stride = 16,
				.primitive = TB_PRIM_TRIANGLE_STRIP };
	memcpy(pd.attribs, attribs, sizeof attribs);
	f->cube_prog = tb_make_program(dev, &pd);
	f->main = tb_make_target(dev, &(tb_target_desc){ .width = 16, .height = 16 });
	f->second = tb_make_target(dev, &(tb_target_desc){ .width = 8, .height = 8 });
	f->rt_target = tb_make_target(dev, &(tb_target_desc){ .texture = f->rt });
	f->cube_target = tb_make_target(dev, &(tb_target_desc){ .texture = f->cube, .face = 2 });
	bool ok = f->tex.id && f->rt.id && f->cube.id && f->smp.id && f->quad.id && f->quad_idx.id && f->bad_idx.id &&
		  f->strip.id && f->tris.id && f->cube_prog.id && f->main.id && f->second.id && f->rt_target.id &&
		  f->cube_target.id;
	if (!CHECK(ok, "setup: %s", tb_device_error(dev)))
		return false;
	ok = CHECK(tb_texture_upload(dev, f->tex, 0, 0, texels), "upload 'tex': %s", tb_device_error(dev));
	for (int face = 0; face < 6 && ok; face++)
		ok = CHECK(tb_texture_upload(dev, f->cube, face, 0, texels), "upload 'cube' face %d: %s", face,
			   tb_device_error(dev));
	return ok;
}

static void teardown(fixture *f)
{
	tb_device *dev = f->dev;
	tb_destroy_target(dev, f->cube_target);
	tb_destroy_target(dev, f->rt_target);
	tb_destroy_target(dev, f->second);
	tb_destroy_target(dev, f->main);
	tb_destroy_program(dev, f->cube_prog);
	tb_destroy_program(dev, f->tris);
	tb_destroy_program(dev, f->strip);
	tb_destroy_buffer(dev, f->bad_idx);
	tb_destroy_buffer(dev, f->quad_idx);
	tb_destroy_buffer(dev, f->quad);
	tb_destroy_sampler(dev, f->smp);
	tb_destroy_texture(dev, f->cube);
	tb_destroy_texture(dev, f->rt);
	tb_destroy_texture(dev, f->tex);
}

int main(int argc, char **argv)
{
	if (argc != 2) {
		fprintf(stderr, "usage: test_misuse <backend> (one of %s)\n", tb_backend_names());
		return 2;
	}
	char err[TB_ERR_LEN];
	fixture f = { 0 };
	f.dev = tb_device_open(argv[1], &(tb_device_opts){ 0 }, err, sizeof err);
	if (!f.dev) {
		printf("SKIP: %s\n", err);
		return 77;
	}
	f.draws = strcmp(tb_device_caps(f.dev)->api, "null") != 0;
	printf("test_misuse %s\n", argv[1]);
	if (setup(&f)) {
		good_frame(&f, "setup");
		for (size_t i = 0; i < sizeof misuses / sizeof misuses[0]; i++) {
			const misuse *m = &misuses[i];
			uint32_t handle = 0;
			char want[TB_ERR_LEN];
			tb_device_clear_error(f.dev);
			bool failed = m->run(&f, &handle);
			expected(m->message, handle, want, sizeof want);
			if (CHECK(failed, "%s: the call succeeded", m->what) &&
			    CHECK(strcmp(f.msg, want) == 0, "%s: message\n       '%s'\n  want '%s'", m->what, f.msg,
				  want))
				printf("   %-50s %s\n", m->what, f.msg);
			good_frame(&f, m->what);
		}
	}
	teardown(&f);
	tb_device_close(f.dev);
	printf("test_misuse %s: ", argv[1]);
	return check_summary();
}

/* test_cull.c - one culling and one depth behaviour on every backend and in
 * the reference: a triangle counter-clockwise in NDC and one clockwise,
 * drawn with each cull mode, and two coplanar quads with LESS (the tie
 * keeps the first), compared pixel by pixel with the reference rasterizer
 * drawing the same.
 * Also the GPU time of each pass: a frame of three passes reports three
 * times within the frame's where the timer is trusted, none elsewhere.
 * Usage: test_cull BACKEND (exit 77 when it cannot open).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/ref/ref.h"
#include "bench/render/render.h"
#include "check.h"

enum { N = 32 };

typedef struct flat_u {
	float color[4];
} flat_u;

static void flat_vs(const void *u, const float *v, tb_ref_vertex_out *out)
{
	(void)u;
	out->clip[0] = v[0], out->clip[1] = v[1], out->clip[2] = v[2], out->clip[3] = 1;
}

static void flat_fs(const void *u, tb_ref_frag *f, float out[4])
{
	(void)f;
	memcpy(out, ((const flat_u *)u)->color, 4 * sizeof(float));
}

/* Draws tris (3 vertices of xyz each, one colour per triangle) on the device
 * and in the reference; the two images must agree on every pixel. */
static void compare(tb_device *dev, const char *what, tb_cull cull, bool depth, const float *tris, int ntris,
		    const float (*colors)[4], int expect_colored)
{
	tb_program prog = tb_make_program(dev, &(tb_program_desc){
						       .technique = "test_cull", .name = "flat",
						       .attribs = { { .location = 0, .components = 3, .offset = 0 } },
						       .stride = 3 * sizeof(float), .cull = cull, .depth_test = depth });
	tb_buffer vb = tb_make_buffer(dev, &(tb_buffer_desc){ .data = tris, .size = (size_t)ntris * 9 * sizeof(float) });
	tb_target tg = tb_make_target(dev, &(tb_target_desc){ .width = N, .height = N });
	if (!CHECK(prog.id && vb.id && tg.id, "%s: objects: %s", what, tb_device_error(dev)))
		return;
	static const float clear[4] = { 0, 0, 0, 1 };
	bool ok = tb_frame_begin(dev) && tb_pass_begin(dev, tg, clear);
	flat_u u[8];
	for (int i = 0; ok && i < ntris; i++) {
		memcpy(u[i].color, colors[i], sizeof u[i].color);
		ok = tb_draw(dev, &(tb_draw_desc){ .program = prog, .vertices = vb, .first = 3 * i, .count = 3,
						   .uniforms = &u[i], .uniforms_size = sizeof u[i] });
	}
	double gpu_ms;
	ok = ok && tb_pass_end(dev) && tb_frame_end(dev, &gpu_ms);
	uint8_t got[N * N * 4], want[N * N * 4];
	ok = ok && tb_target_read(dev, tg, got);
	if (!CHECK(ok, "%s: drawn: %s", what, tb_device_error(dev)))
		return;
	tb_ref_target *ref = tb_ref_target_create(N, N);
	tb_ref_clear(ref, clear);
	for (int i = 0; i < ntris; i++)
		tb_ref_draw(ref, &(tb_ref_draw_desc){ .vs = flat_vs, .fs = flat_fs, .uniforms = &u[i],
						      .vertices = tris + 9 * i, .floats_per_vertex = 3, .count = 3,
						      .depth_test = depth, .cull = cull });
	tb_ref_target_rgba8(ref, want);
	int differ = 0, colored = 0;
	for (int i = 0; i < N * N; i++) {
		differ += memcmp(&got[i * 4], &want[i * 4], 3) != 0;
		colored += got[i * 4] || got[i * 4 + 1] || got[i * 4 + 2];
	}
	/* edge pixels may differ by the rasterizers' sub-pixel rounding; the
	 * triangles' edges stay off pixel centres, so none should */
	CHECK(expect_colored < 0 || differ == 0, "%s: %d pixels differ from the reference", what, differ);
	CHECK(expect_colored < 0 || (colored > 0) == (expect_colored > 0), "%s: %d pixels drawn, expected %s", what,
	      colored, expect_colored ? "some" : "none");
	tb_ref_target_destroy(ref);
	tb_destroy_target(dev, tg);
	tb_destroy_buffer(dev, vb);
	tb_destroy_program(dev, prog);
}

int main(int argc, char **argv)
{
	const char *backend = argc > 1 ? argv[1] : "gl";
	char err[TB_ERR_LEN];
	tb_device *dev = tb_device_open(backend, &(tb_device_opts){ 0 }, err, sizeof err);
	if (!dev) {
		printf("skip %s: %s\n", backend, err);
		return 77;
	}
	/* counter-clockwise in NDC on the left, clockwise on the right; vertex
	 * coordinates off the 1/16 pixel grid so no edge meets a centre */
	static const float ccw[9] = { -0.9f, -0.81f, 0, -0.11f, -0.81f, 0, -0.5f, 0.79f, 0 };
	static const float cw[9] = { 0.11f, -0.81f, 0, 0.5f, 0.79f, 0, 0.9f, -0.81f, 0 };
	float both[18];
	memcpy(both, ccw, sizeof ccw);
	memcpy(both + 9, cw, sizeof cw);
	static const float colors[2][4] = { { 1, 0, 0, 1 }, { 0, 1, 0, 1 } };
	/* the null backend draws nothing: only its calls are checked (-1) */
	bool null = strcmp(backend, "null") == 0;
	compare(dev, "cull none", TB_CULL_NONE, false, both, 2, colors, null ? -1 : 1);
	compare(dev, "cull back keeps the counter-clockwise one", TB_CULL_BACK, false, ccw, 1, colors, null ? -1 : 1);
	compare(dev, "cull back drops the clockwise one", TB_CULL_BACK, false, cw, 1, colors + 1, null ? -1 : 0);
	compare(dev, "cull front drops the counter-clockwise one", TB_CULL_FRONT, false, ccw, 1, colors, null ? -1 : 0);
	compare(dev, "cull front keeps the clockwise one", TB_CULL_FRONT, false, cw, 1, colors + 1, null ? -1 : 1);
	/* depth: a tie keeps the first (LESS), a nearer second wins */
	static const float tie[18] = { -0.83f, -0.87f, 0.25f, 0.91f, -0.87f, 0.25f, 0.03f, 0.93f, 0.25f,
				       -0.83f, -0.87f, 0.25f, 0.91f, -0.87f, 0.25f, 0.03f, 0.93f, 0.25f };
	compare(dev, "a depth tie keeps the first", TB_CULL_NONE, true, tie, 2, colors, null ? -1 : 1);
	float nearer[18];
	memcpy(nearer, tie, sizeof tie);
	for (int i = 9; i < 18; i += 3)
		nearer[i + 2] = 0.2499f;
	compare(dev, "a nearer second wins", TB_CULL_NONE, true, nearer, 2, colors, null ? -1 : 1);
	/* per-pass GPU time */
	const tb_caps *caps = tb_device_caps(dev);
	tb_target tg = tb_make_target(dev, &(tb_target_desc){ .width = N, .height = N });
	static const float clear[4] = { 0, 0, 0, 1 };
	double frame_ms = -1, pass[TB_MAX_PASSES];
	bool ok = tg.id && tb_frame_begin(dev);
	for (int i = 0; ok && i < 3; i++)
		ok = tb_pass_begin(dev, tg, clear) && tb_pass_end(dev);
	ok = ok && tb_frame_end(dev, &frame_ms);
	int n = tb_frame_pass_ms(dev, pass, TB_MAX_PASSES);
	if (CHECK(ok, "a frame of three passes: %s", tb_device_error(dev))) {
		if (caps->timestamps_trusted) {
			double sum = 0;
			for (int i = 0; i < n; i++)
				sum += pass[i] >= 0 ? pass[i] : 1e9;
			CHECK(n == 3 && sum <= frame_ms + 1e-6, "three passes timed within the frame: %d, sum %.4f of %.4f ms",
			      n, sum, frame_ms);
		} else {
			CHECK(n == 0, "an untrusted timer times no pass: %d", n);
		}
	}
	tb_destroy_target(dev, tg);
	tb_device_close(dev);
	printf("test_cull %s: ", backend);
	return check_summary();
}

/* test_mipmap.c - bench/ref/mipgen.c, tb_image_resize and the null
 * backend's generate mipmaps against hand-computed expectations.
 *
 * Standalone: prints every failed check, keeps going after a failure, ends
 * with "N checks, M failed" and exits 1 if any failed. Covers the box of
 * known 2x2 blocks, odd sizes (5x3 -> 2x1, 3x1 -> 1x1, 1x5 -> 1x2, 7x4 ->
 * 3x2), level counts and chains; the judge: a box level is BOX, a bilinear
 * downsample at odd sizes BILINEAR, a 4x4 tent WITHIN_BOUNDS (a quality
 * warning, every level), a generator that picks the top-left texel of each
 * footprint on stripes of period 8 OUT_OF_BOUNDS at level 3 (only within
 * bounds for the level-local judge: the chain bound is what fails it), and
 * random garbage OUT_OF_BOUNDS; OpenImageIO resizing; the null backend's
 * box generator and its planted picking defect (TB_NULL_MIPGEN=pick).
 */
#include "bench/io/io.h"
#include "bench/ref/ref.h"
#include "bench/render/render.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Grey RGBA8 image from values (alpha 255). */
static void grey(uint8_t *px, const int *v, int n)
{
	for (int i = 0; i < n; i++) {
		px[i * 4] = px[i * 4 + 1] = px[i * 4 + 2] = (uint8_t)v[i];
		px[i * 4 + 3] = 255;
	}
}

static void test_box_2x2(void)
{
	/* 4x2: blocks {0,4,8,12} -> 6, {100,200,50,250} -> 150 (rounded 600/4). */
	const int v[8] = { 0, 4, 100, 200, 8, 12, 50, 250 };
	uint8_t src[8 * 4], dst[2 * 4];
	grey(src, v, 8);
	tb_mip_box_level(&(tb_ref_image){ 4, 2, src }, dst);
	CHECK_INT("box 4x2 -> 2x1 texel 0", 6, dst[0]);
	CHECK_INT("box 4x2 -> 2x1 texel 1", 150, dst[4]);
	CHECK_INT("box keeps alpha", 255, dst[3]);
	/* rounding to nearest: {1,2,2,2} = 7/4 = 1.75 -> 2; {1,1,1,2} = 1.25 -> 1 */
	const int r[8] = { 1, 2, 1, 1, 2, 2, 1, 2 };
	grey(src, r, 8);
	tb_mip_box_level(&(tb_ref_image){ 4, 2, src }, dst);
	CHECK_INT("box rounds 1.75 to 2", 2, dst[0]);
	CHECK_INT("box rounds 1.25 to 1", 1, dst[4]);
}

static void test_box_odd(void)
{
	/* 5x3 -> 2x1: columns {0,1} and {2,3,4}, all three rows. */
	int v[15];
	for (int i = 0; i < 15; i++)
		v[i] = (i % 5) * 10 + (i / 5) * 3; /* column * 10 + row * 3 */
	uint8_t src[15 * 4], dst[2 * 4];
	grey(src, v, 15);
	tb_mip_box_level(&(tb_ref_image){ 5, 3, src }, dst);
	CHECK_INT("box 5x3 -> 2x1 texel 0 = mean of columns 0-1, rows 0-2", 8, dst[0]);   /* (0+10)/2 + 3 */
	CHECK_INT("box 5x3 -> 2x1 texel 1 = mean of columns 2-4, rows 0-2", 33, dst[4]); /* 30 + 3 */

	const int w3[3] = { 10, 20, 61 };
	uint8_t s3[3 * 4], d1[4];
	grey(s3, w3, 3);
	tb_mip_box_level(&(tb_ref_image){ 3, 1, s3 }, d1);
	CHECK_INT("box 3x1 -> 1x1 averages all three", 30, d1[0]);

	const int c5[5] = { 0, 2, 10, 20, 30 };
	uint8_t s5[5 * 4], d2[2 * 4];
	grey(s5, c5, 5);
	tb_mip_box_level(&(tb_ref_image){ 1, 5, s5 }, d2);
	CHECK_INT("box 1x5 -> 1x2 texel 0 = rows 0-1", 1, d2[0]);
	CHECK_INT("box 1x5 -> 1x2 texel 1 = rows 2-4", 20, d2[4]);

	const int one[1] = { 77 };
	uint8_t s1[4], o1[4];
	grey(s1, one, 1);
	tb_mip_box_level(&(tb_ref_image){ 1, 1, s1 }, o1);
	CHECK_INT("box 1x1 -> 1x1 copies", 77, o1[0]);

	/* 7x4 -> 3x2: the last column footprint is {4,5,6}. */
	int v7[28];
	for (int i = 0; i < 28; i++)
		v7[i] = (i % 7) * 30;
	uint8_t s7[28 * 4], d7[6 * 4];
	grey(s7, v7, 28);
	tb_mip_box_level(&(tb_ref_image){ 7, 4, s7 }, d7);
	CHECK_INT("box 7x4 -> 3x2 texel (0,0)", 15, d7[0]);
	CHECK_INT("box 7x4 -> 3x2 texel (1,1)", 75, d7[(1 * 3 + 1) * 4]);
	CHECK_INT("box 7x4 -> 3x2 texel (2,1) takes 3 columns", 150, d7[(1 * 3 + 2) * 4]);
}

static void test_counts_and_chain(void)
{
	CHECK_INT("levels of 256x256", 9, tb_mip_level_count(256, 256));
	CHECK_INT("levels of 200x120", 8, tb_mip_level_count(200, 120));
	CHECK_INT("levels of 61x37", 6, tb_mip_level_count(61, 37));
	CHECK_INT("levels of 1x1", 1, tb_mip_level_count(1, 1));
	CHECK_INT("levels of 1x64", 7, tb_mip_level_count(1, 64));

	int w = 13, h = 6;
	uint8_t *base = malloc((size_t)w * h * 4), *lv[TB_MAX_LEVELS], one[7 * 3 * 4];
	for (int i = 0; i < w * h * 4; i++)
		base[i] = (uint8_t)(i * 37 + 11);
	int n = tb_mip_box_chain(base, w, h, 0, lv);
	CHECK_INT("chain of 13x6 has 4 levels (13, 6, 3, 1)", 4, n);
	CHECK(n > 0 && lv[0] != base && memcmp(lv[0], base, (size_t)w * h * 4) == 0, "chain level 0 is a copy");
	tb_mip_box_level(&(tb_ref_image){ w, h, base }, one);
	CHECK(n > 1 && memcmp(lv[1], one, 6 * 3 * 4) == 0, "chain level 1 is the box of level 0");
	tb_mip_free_chain(lv, n);
	CHECK(lv[0] == NULL && lv[1] == NULL, "free_chain clears the pointers");
	lv[2] = lv[TB_MAX_LEVELS - 1] = base; /* stale pointers the chain must clear */
	CHECK_INT("a partial chain of 2 levels", 2, tb_mip_box_chain(base, w, h, 2, lv));
	CHECK(lv[2] == NULL && lv[TB_MAX_LEVELS - 1] == NULL, "levels past a partial chain are NULL");
	tb_mip_free_chain(lv, 2);
	free(base);
}

/* --- generators for the judge ------------------------------------------- */

typedef void (*gen_fn)(const tb_ref_image *src, uint8_t *dst);

static int clampi(int x, int lo, int hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/* A smoother legal filter: 4x4 tent (1,3,3,1)/8 per axis around 2x-1..2x+2,
 * clamped at the edges. */
static void tent_level(const tb_ref_image *s, uint8_t *d)
{
	static const int wt[4] = { 1, 3, 3, 1 };
	int dw = s->width > 1 ? s->width / 2 : 1, dh = s->height > 1 ? s->height / 2 : 1;
	for (int y = 0; y < dh; y++)
		for (int x = 0; x < dw; x++) {
			int acc[4] = { 0, 0, 0, 0 };
			for (int j = 0; j < 4; j++)
				for (int i = 0; i < 4; i++) {
					int sx = clampi(2 * x - 1 + i, 0, s->width - 1);
					int sy = clampi(2 * y - 1 + j, 0, s->height - 1);
					const uint8_t *p = &s->rgba[((size_t)sy * (size_t)s->width + (size_t)sx) * 4];
					for (int c = 0; c < 4; c++)
						acc[c] += wt[i] * wt[j] * p[c];
				}
			for (int c = 0; c < 4; c++)
				d[((size_t)y * (size_t)dw + (size_t)x) * 4 + (size_t)c] = (uint8_t)((acc[c] + 32) / 64);
		}
}

static uint32_t seed = 1;

static uint8_t rnd8(void)
{
	seed = seed * 1664525u + 1013904223u;
	return (uint8_t)(seed >> 24);
}

static void garbage_level(const tb_ref_image *s, uint8_t *d)
{
	int dw = s->width > 1 ? s->width / 2 : 1, dh = s->height > 1 ? s->height / 2 : 1;
	for (int i = 0; i < dw * dh * 4; i++)
		d[i] = (i & 3) == 3 ? 255 : rnd8();
}

/* Level 0 content: 0 stripes of period 8 (red across s, green across t,
 * blue a ramp), 1 ramps and noise, 2 white noise. */
static void content(uint8_t *px, int w, int h, int kind)
{
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			uint8_t *p = &px[((size_t)y * (size_t)w + (size_t)x) * 4];
			if (kind == 0) {
				p[0] = ((x / 4) & 1) ? 230 : 20;
				p[1] = ((y / 4) & 1) ? 220 : 30;
				p[2] = (uint8_t)(30 + (x + y) * 200 / (w + h - 2));
			} else if (kind == 1) {
				p[0] = (uint8_t)clampi(40 + x * 170 / w + (rnd8() % 41) - 20, 0, 255);
				p[1] = (uint8_t)clampi(210 - y * 150 / h + (rnd8() % 41) - 20, 0, 255);
				p[2] = (uint8_t)clampi(128 + (rnd8() % 81) - 40, 0, 255);
			} else {
				p[0] = rnd8(), p[1] = rnd8(), p[2] = rnd8();
			}
			p[3] = 255;
		}
}

typedef struct chain {
	int n;
	uint8_t *px[TB_MAX_LEVELS];
	tb_ref_image lv[TB_MAX_LEVELS];
} chain;

/* Level 0 from content(kind), each further level gen(level above). */
static void make_chain(chain *c, int w, int h, int kind, gen_fn gen)
{
	c->n = tb_mip_level_count(w, h);
	for (int k = 0; k < c->n; k++) {
		int lw = tb_level_size(w, k), lh = tb_level_size(h, k);
		c->px[k] = malloc((size_t)lw * (size_t)lh * 4);
		c->lv[k] = (tb_ref_image){ lw, lh, c->px[k] };
		if (k == 0)
			content(c->px[0], w, h, kind);
		else
			gen(&c->lv[k - 1], c->px[k]);
	}
}

static void free_chain(chain *c)
{
	for (int k = 0; k < c->n; k++)
		free(c->px[k]);
}

/* The worst verdict of a chain judged with tb_mip_judge_chain, and at
 * which level it first appears. */
static tb_mip_verdict worst_of(const chain *c, int *at, tb_mip_judgment *j)
{
	tb_mip_verdict worst = TB_MIP_BOX;
	*at = 0;
	if (!tb_mip_judge_chain(c->lv, c->n, j))
		return TB_MIP_OUT_OF_BOUNDS;
	for (int k = 1; k < c->n; k++)
		if (j[k].verdict > worst)
			worst = j[k].verdict, *at = k;
	return worst;
}

static void test_judge(void)
{
	static const struct {
		int w, h;
	} sizes[] = { { 256, 256 }, { 200, 120 }, { 61, 37 } };
	static const char *const kinds[] = { "stripes", "photo", "noise" };
	char what[160];
	tb_mip_judgment j[TB_MAX_LEVELS];
	for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
		for (int kind = 0; kind < 3; kind++) {
			int w = sizes[si].w, h = sizes[si].h, at;
			chain c;
			make_chain(&c, w, h, kind, tb_mip_box_level);
			snprintf(what, sizeof what, "box chain %dx%d %s: every level BOX", w, h, kinds[kind]);
			CHECK_INT(what, TB_MIP_BOX, (int)worst_of(&c, &at, j));
			snprintf(what, sizeof what, "box chain %dx%d %s: max error 0", w, h, kinds[kind]);
			CHECK_INT(what, 0, j[1].max_error);
			CHECK(j[1].first_bad_x == -1 && j[1].first_bad_y == -1,
			      "a passing level has no first bad texel");
			free_chain(&c);

			make_chain(&c, w, h, kind, tb_mip_bilinear_level);
			snprintf(what, sizeof what, "bilinear chain %dx%d %s: PASS (BOX or BILINEAR)", w, h,
				 kinds[kind]);
			CHECK(worst_of(&c, &at, j) <= TB_MIP_BILINEAR, "%s", what);
			free_chain(&c);

			make_chain(&c, w, h, kind, tent_level);
			snprintf(what, sizeof what, "4x4 tent chain %dx%d %s: WITHIN_BOUNDS (quality warning)", w, h,
				 kinds[kind]);
			CHECK_INT(what, TB_MIP_WITHIN_BOUNDS, (int)worst_of(&c, &at, j));
			free_chain(&c);

			make_chain(&c, w, h, kind, tb_mip_pick_level);
			snprintf(what, sizeof what, "picking chain %dx%d %s: OUT_OF_BOUNDS (FAIL)", w, h, kinds[kind]);
			CHECK_INT(what, TB_MIP_OUT_OF_BOUNDS, (int)worst_of(&c, &at, j));
			/* Whole periods (no odd footprints before level 3): */
			if (kind == 0 && w % 8 == 0 && h % 8 == 0) {
				snprintf(what, sizeof what, "picking %dx%d stripes: levels 1, 2 equal the box's", w, h);
				CHECK(j[1].verdict == TB_MIP_BOX && j[2].verdict == TB_MIP_BOX, "%s", what);
				snprintf(what, sizeof what, "picking %dx%d stripes: fails first at level 3", w, h);
				CHECK_INT(what, 3, at);
				CHECK(j[3].off_chain == j[3].texels,
				      "picking at level 3: every texel off the box chain");
				CHECK(j[3].out_of_bounds == 0, "picking at level 3: inside every source footprint");
				CHECK(j[3].first_bad_x == 0 && j[3].first_bad_y == 0,
				      "picking at level 3: the first bad texel is 0,0");
				tb_mip_judgment local;
				tb_mip_judge_level(&c.lv[2], &c.lv[3], &local);
				CHECK_INT("picking level 3 judged locally only: WITHIN_BOUNDS", TB_MIP_WITHIN_BOUNDS,
					  (int)local.verdict);
			}
			free_chain(&c);

			make_chain(&c, w, h, kind, tb_mip_box_level);
			garbage_level(&c.lv[1], c.px[2]);
			tb_mip_judgment g;
			tb_mip_judge_level(&c.lv[1], &c.lv[2], &g);
			snprintf(what, sizeof what, "random garbage at level 2 of %dx%d %s: OUT_OF_BOUNDS", w, h,
				 kinds[kind]);
			CHECK_INT(what, TB_MIP_OUT_OF_BOUNDS, (int)g.verdict);
			CHECK(g.out_of_bounds > 0, "garbage: texels out of their neighbourhood counted");
			free_chain(&c);
		}

	/* The bilinear downsample differs from the box at odd sizes: it is
	 * BILINEAR there, not BOX. */
	chain c;
	make_chain(&c, 61, 37, 2, tb_mip_bilinear_level);
	tb_mip_judgment b;
	tb_mip_judge_level(&c.lv[0], &c.lv[1], &b);
	CHECK_INT("bilinear 61x37 -> 30x18 on noise is BILINEAR", TB_MIP_BILINEAR, (int)b.verdict);
	CHECK(b.off_box > 0 && b.off_bilinear == 0, "bilinear at odd sizes is off the box");
	free_chain(&c);

	/* One texel off by 3 fails the box match; within the neighbourhood it
	 * is a warning. */
	make_chain(&c, 16, 16, 1, tb_mip_box_level);
	c.px[1][(3 * 8 + 5) * 4] = (uint8_t)(c.px[1][(3 * 8 + 5) * 4] > 128 ? c.px[1][(3 * 8 + 5) * 4] - 3
										: c.px[1][(3 * 8 + 5) * 4] + 3);
	tb_mip_judge_level(&c.lv[0], &c.lv[1], &b);
	CHECK(b.verdict >= TB_MIP_WITHIN_BOUNDS, "a texel off by 3/255 is neither box nor bilinear");
	CHECK_INT("a texel off by 3/255: max error 3", 3, b.max_error);
	CHECK_INT("a texel off by 3/255: one texel off the box", 1, b.off_box);
	free_chain(&c);

	CHECK(strcmp(tb_mip_verdict_name(TB_MIP_BOX), "box") == 0 &&
	          strcmp(tb_mip_verdict_name(TB_MIP_OUT_OF_BOUNDS), "out_of_bounds") == 0,
	      "verdict names");
}

static void test_resize(void)
{
	char err[512];
	uint8_t flat[16 * 16 * 4], out[5 * 3 * 4];
	for (int i = 0; i < 16 * 16; i++)
		flat[i * 4] = 100, flat[i * 4 + 1] = 50, flat[i * 4 + 2] = 200, flat[i * 4 + 3] = 255;
	CHECK(tb_image_resize(flat, 16, 16, out, 5, 3, "lanczos3", err, sizeof err), "lanczos3 resize 16x16 -> 5x3");
	bool same = true;
	for (int i = 0; i < 5 * 3; i++)
		same &= abs(out[i * 4] - 100) <= 1 && abs(out[i * 4 + 1] - 50) <= 1 && abs(out[i * 4 + 2] - 200) <= 1 &&
			out[i * 4 + 3] == 255;
	CHECK(same, "lanczos3 of a flat image is flat");

	const int v[16] = { 0, 40, 100, 100, 80, 120, 100, 100, 10, 10, 250, 250, 10, 10, 250, 250 };
	uint8_t src[16 * 4], box[4 * 4];
	grey(src, v, 16);
	CHECK(tb_image_resize(src, 4, 4, box, 2, 2, "box", err, sizeof err), "box resize 4x4 -> 2x2");
	CHECK(abs(box[0] - 60) <= 1 && abs(box[4] - 100) <= 1 && abs(box[8] - 10) <= 1 && abs(box[12] - 250) <= 1,
	      "box resize averages 2x2 blocks");

	CHECK(!tb_image_resize(src, 4, 4, box, 2, 2, "no_such_filter", err, sizeof err), "an unknown filter fails");
	CHECK(strstr(err, "no_such_filter") != NULL, "the message names the filter");
	CHECK(!tb_image_resize(NULL, 4, 4, box, 2, 2, "box", err, sizeof err), "no pixels fails");
	CHECK(!tb_image_resize(src, 4, 4, box, 0, 2, "box", err, sizeof err), "a zero size fails");
}

/* The null backend against the CPU chain; pick: TB_NULL_MIPGEN=pick. */
static void test_null_backend(bool pick)
{
	char err[TB_ERR_LEN], what[128];
	if (pick)
		setenv("TB_NULL_MIPGEN", "pick", 1);
	else
		unsetenv("TB_NULL_MIPGEN");
	tb_device *dev = tb_device_open("null", &(tb_device_opts){ 0 }, err, sizeof err);
	if (!CHECK(dev != NULL, "the null backend opens"))
		return;
	chain c;
	make_chain(&c, 24, 10, 0, pick ? tb_mip_pick_level : tb_mip_box_level);
	tb_texture t = tb_make_texture(dev, &(tb_texture_desc){ .width = 24, .height = 10 });
	CHECK(t.id && tb_texture_upload(dev, t, 0, 0, c.px[0]), "null: texture and upload");
	CHECK(tb_texture_generate_mipmaps(dev, t), "null: generate mipmaps");
	bool all = true;
	for (int k = 0; k < c.n; k++) {
		uint8_t px[24 * 10 * 4];
		all &= tb_texture_read(dev, t, 0, k, px) &&
		       memcmp(px, c.px[k], (size_t)c.lv[k].width * (size_t)c.lv[k].height * 4) == 0;
	}
	snprintf(what, sizeof what, "null: every level read back equals the CPU %s chain", pick ? "picking" : "box");
	CHECK(all, "%s", what);
	int at;
	tb_mip_judgment j[TB_MAX_LEVELS];
	snprintf(what, sizeof what, "null: the %s generator is judged %s", pick ? "picking" : "box",
		 pick ? "OUT_OF_BOUNDS" : "BOX");
	CHECK_INT(what, pick ? TB_MIP_OUT_OF_BOUNDS : TB_MIP_BOX, (int)worst_of(&c, &at, j));
	tb_texture u = tb_make_texture(dev, &(tb_texture_desc){ .width = 4, .height = 4 });
	CHECK(!tb_texture_generate_mipmaps(dev, u), "null: generate before level 0 was uploaded fails");
	tb_destroy_texture(dev, u);
	tb_destroy_texture(dev, t);
	free_chain(&c);
	tb_device_close(dev);
	unsetenv("TB_NULL_MIPGEN");
}

/* A dynamic cube map's orientation: the six faces rendered with SPEC's
 * face cameras from the centre of a box whose walls are coloured by their
 * world position, (p + 5) / 10, then built into a cube texture and sampled:
 * every direction must read the colour of the wall point it points at (a
 * face flipped or swapped reads another). With the device's chain given,
 * the levels are those; else the box chain. */
static void cube_vs(const void *u, const float *v, tb_ref_vertex_out *out)
{
	tb_mat4_apply(*(const tb_mat4 *)u, v, 1, out->clip);
	for (int i = 0; i < 3; i++)
		out->var[i] = v[i];
}

static void cube_fs(const void *u, tb_ref_frag *f, float out[4])
{
	(void)u;
	for (int i = 0; i < 3; i++)
		out[i] = (f->var[i] + 5) / 10;
	out[3] = 1;
}

static void test_cube_from_faces(void)
{
	check_section = "dynamic cube";
	enum { N = 32 };
	/* the box |x|,|y|,|z| <= 5: 8 corners, 12 triangles */
	float v[8][3];
	for (int i = 0; i < 8; i++)
		for (int a = 0; a < 3; a++)
			v[i][a] = (i >> a) & 1 ? 5.0f : -5.0f;
	static const uint32_t idx[36] = { 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3, 0, 4, 5, 0, 5, 1,
					  2, 3, 7, 2, 7, 6, 0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5 };
	uint8_t *faces[6];
	tb_ref_target *t = tb_ref_target_create(N, N);
	for (int f = 0; f < 6; f++) {
		tb_camera cam = tb_camera_make(&(tb_camera_desc){ .target = tb_vec3_load(tb_cube_face_look[f]),
								    .up = tb_vec3_load(tb_cube_face_up[f]), .fovy_deg = 90,
								    .aspect = 1, .znear = 0.1f, .zfar = 100 });
		tb_ref_clear(t, (float[4]){ 0, 0, 0, 1 });
		bool ok = tb_ref_draw(t, &(tb_ref_draw_desc){ .vs = cube_vs, .fs = cube_fs, .uniforms = &cam.view_proj,
							   .vertices = &v[0][0], .floats_per_vertex = 3, .indices = idx,
							   .count = 36, .varyings = 3 });
		CHECK(ok, "face %d drawn: %s", f, t->error);
		faces[f] = malloc(N * N * 4);
		tb_ref_target_rgba8(t, faces[f]);
	}
	tb_ref_target_destroy(t);
	tb_mip_cube cube;
	if (!CHECK(tb_mip_cube_from_faces((const uint8_t *const *)faces, N, 0, NULL, &cube) && cube.levels == 6,
		   "a cube from six faces, full chain: %d levels", cube.levels))
		return;
	tb_sampler_desc s = tb_sampler_desc_defaults(&(tb_sampler_desc){ .mag_filter = TB_FILTER_NEAREST,
									.min_filter = TB_FILTER_NEAREST });
	float worst = 0;
	unsigned seed = 7;
	for (int k = 0; k < 2000; k++) {
		float r[3], out[4], m = 0;
		for (int i = 0; i < 3; i++) {
			seed = seed * 1103515245u + 12345u;
			r[i] = (float)((seed >> 8) & 0xffff) / 32768.0f - 1.0f;
			m = fmaxf(m, fabsf(r[i]));
		}
		if (m < 0.05f)
			continue;
		tb_ref_sample_cube(&cube.tex, &s, r, 0, TB_REF_ROUND_GL, out);
		for (int i = 0; i < 3; i++) /* the wall point: r scaled to |r|max = 5 */
			worst = fmaxf(worst, fabsf(out[i] - (r[i] * 5 / m + 5) / 10));
	}
	/* a NEAREST texel spans 10/32 units of wall: 1/32 of colour */
	CHECK(worst <= 1.0f / 32 + 2.0f / 255, "every direction reads the wall it points at: worst error %.4f", worst);
	uint8_t *box1[TB_MAX_LEVELS];
	int nb = tb_mip_box_chain(faces[2], N, N, 0, box1);
	CHECK(nb == 6 && memcmp(cube.data[2][1], box1[1], 16 * 16 * 4) == 0, "without a device chain: the box chain");
	tb_mip_free_chain(box1, nb);
	tb_mip_free_cube(&cube);
	/* the device's chain: taken as given */
	static uint8_t dev[6][TB_MAX_LEVELS][N * N * 4];
	const uint8_t *chain[6][TB_MAX_LEVELS];
	for (int f = 0; f < 6; f++)
		for (int l = 0; l < TB_MAX_LEVELS; l++) {
			memset(dev[f][l], 10 * f + l, sizeof dev[f][l]);
			chain[f][l] = dev[f][l];
		}
	CHECK(tb_mip_cube_from_faces((const uint8_t *const *)faces, N, 3, chain, &cube) && cube.levels == 3 &&
		      cube.data[4][2][5] == 42 && cube.data[4][0][0] == faces[4][0],
	      "with a device chain of 3 levels: its levels, level 0 the faces");
	tb_mip_free_cube(&cube);
	for (int f = 0; f < 6; f++)
		free(faces[f]);
	check_section = NULL;
}

int main(void)
{
	test_cube_from_faces();
	test_box_2x2();
	test_box_odd();
	test_counts_and_chain();
	test_judge();
	test_resize();
	test_null_backend(false);
	test_null_backend(true);
	return check_summary();
}

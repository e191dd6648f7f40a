/* test_mesh.c - the meshes (bench/ref/mesh.h, bench/scene/mesh_gpu.h) and the
 * vector, matrix and camera math (bench/ref/mathx.h).
 *
 * Meshes, each shape at its defaults and at other options: vertex and
 * index counts; every index in range; unit normals; unit tangents
 * orthogonal to the normals with w = +-1; per triangle, the tangent along
 * the triangle's dP/ds and the handedness equal to the sign of the
 * triangle's dP/dt against cross(N, T); counter-clockwise winding seen from
 * outside (the geometric normal along the vertex normals); the closed
 * shapes watertight once vertices are merged by position (every edge in
 * exactly two triangles, once in each direction), with the number of
 * distinct positions and the Euler characteristic of the shape (so seams
 * exist only where mesh.h says); the extent of each shape; rejected
 * options. The reference draws a sphere through a camera and covers the
 * disc the projection predicts; the GPU half on the null backend.
 * Math: inverses on random matrices, the normal matrix under non-uniform
 * scale, look-at and perspective against their definitions, the camera,
 * reflect, rotations.
 * Standalone: exit status 0 when every check passes.
 */
#include "check.h"
#include "bench/scene/scene.h"
#include "bench/ref/ref.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static uint32_t rng_state = 2463534242u;

/* Uniform in [-1, 1] (xorshift32). */
static double rnd(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 17;
	rng_state ^= rng_state << 5;
	return (double)rng_state / 4294967295.0 * 2.0 - 1.0;
}

/* Small double-precision vector helpers of the test's own, independent of
 * mathx.c. */
static void sub3(const double a[3], const double b[3], double r[3])
{
	for (int k = 0; k < 3; k++)
		r[k] = a[k] - b[k];
}

static double dot3(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double r[3])
{
	r[0] = a[1] * b[2] - a[2] * b[1];
	r[1] = a[2] * b[0] - a[0] * b[2];
	r[2] = a[0] * b[1] - a[1] * b[0];
}

static double len3(const double a[3])
{
	return sqrt(dot3(a, a));
}

/* Attribute `off` of vertex i as doubles (3 components). */
static void attr(const tb_mesh *m, int i, int off, double out[3])
{
	const float *v = m->vertices + (size_t)i * TB_MESH_FLOATS_PER_VERTEX + off;
	for (int k = 0; k < 3; k++)
		out[k] = v[k];
}

static const float *vtx(const tb_mesh *m, int i)
{
	return m->vertices + (size_t)i * TB_MESH_FLOATS_PER_VERTEX;
}

/* What a shape must look like, besides the per-vertex and per-triangle
 * rules every mesh follows. */
typedef struct expect {
	const char *name;
	int vertices, indices;
	bool closed;
	int positions; /* distinct positions of a closed mesh */
	int euler;     /* V - E + F of a closed mesh over distinct positions */
	float repeat[2];
} expect;

/* Per vertex: unit normal, unit tangent orthogonal to it, w = +-1. */
static void check_vertices(const tb_mesh *m, const expect *e)
{
	int bad_n = 0, bad_t = 0, bad_o = 0, bad_w = 0, first = -1;
	for (int i = 0; i < m->vertex_count; i++) {
		double n[3], t[3];
		attr(m, i, TB_MESH_NORMAL, n);
		attr(m, i, TB_MESH_TANGENT, t);
		float w = vtx(m, i)[TB_MESH_TANGENT + 3];
		bool un = fabs(len3(n) - 1) <= 1e-6, ut = fabs(len3(t) - 1) <= 1e-6, o = fabs(dot3(n, t)) <= 1e-6;
		bool uw = w == 1.0f || w == -1.0f;
		bad_n += !un;
		bad_t += !ut;
		bad_o += !o;
		bad_w += !uw;
		if (!(un && ut && o && uw) && first < 0)
			first = i;
	}
	CHECK(!bad_n, "%s: %d normals not unit length (first bad vertex %d)", e->name, bad_n, first);
	CHECK(!bad_t, "%s: %d tangents not unit length (first bad vertex %d)", e->name, bad_t, first);
	CHECK(!bad_o, "%s: %d tangents not orthogonal to the normal (first bad vertex %d)", e->name, bad_o, first);
	CHECK(!bad_w, "%s: %d tangent w not +-1 (first bad vertex %d)", e->name, bad_w, first);
}

/* Per triangle: not degenerate, counter-clockwise from outside (its
 * geometric normal along each vertex normal), each vertex tangent along the
 * triangle's dP/ds (within 45 degrees) and its w the sign of the triangle's
 * dP/dt against cross(N, T). */
static void check_triangles(const tb_mesh *m, const expect *e)
{
	int degenerate = 0, winding = 0, tangent = 0, handed = 0, st_flat = 0, first = -1;
	for (int tr = 0; tr + 2 < m->index_count; tr += 3) {
		const uint32_t *ix = &m->indices[tr];
		double p[3][3], st[3][2];
		for (int k = 0; k < 3; k++) {
			attr(m, (int)ix[k], TB_MESH_POSITION, p[k]);
			st[k][0] = vtx(m, (int)ix[k])[TB_MESH_TEXCOORD];
			st[k][1] = vtx(m, (int)ix[k])[TB_MESH_TEXCOORD + 1];
		}
		double e1[3], e2[3], g[3];
		sub3(p[1], p[0], e1);
		sub3(p[2], p[0], e2);
		cross3(e1, e2, g);
		bool ok = true;
		if (len3(g) < 1e-12) {
			degenerate++;
			ok = false;
		}
		/* dP/ds and dP/dt over the triangle: e1 = Ps ds1 + Pt dt1, e2 = Ps ds2 + Pt dt2 */
		double ds1 = st[1][0] - st[0][0], dt1 = st[1][1] - st[0][1];
		double ds2 = st[2][0] - st[0][0], dt2 = st[2][1] - st[0][1];
		double det = ds1 * dt2 - ds2 * dt1, ps[3], pt[3];
		if (fabs(det) < 1e-12) {
			st_flat++;
			ok = false;
		} else {
			for (int k = 0; k < 3; k++) {
				ps[k] = (e1[k] * dt2 - e2[k] * dt1) / det;
				pt[k] = (e2[k] * ds1 - e1[k] * ds2) / det;
			}
		}
		for (int k = 0; k < 3 && ok; k++) {
			double n[3], t[3], nt[3];
			attr(m, (int)ix[k], TB_MESH_NORMAL, n);
			attr(m, (int)ix[k], TB_MESH_TANGENT, t);
			double w = vtx(m, (int)ix[k])[TB_MESH_TANGENT + 3];
			cross3(n, t, nt);
			bool ccw = dot3(g, n) > 0, along = dot3(ps, t) > cos(PI / 4) * len3(ps);
			bool hand = (dot3(nt, pt) > 0 ? 1 : -1) == w;
			winding += !ccw;
			tangent += !along;
			handed += !hand;
			ok = ccw && along && hand;
		}
		if (!ok && first < 0)
			first = tr / 3;
	}
	CHECK(!degenerate, "%s: %d degenerate triangles (first bad triangle %d)", e->name, degenerate, first);
	CHECK(!st_flat, "%s: %d triangles with degenerate texture coordinates (first %d)", e->name, st_flat, first);
	CHECK(!winding, "%s: %d vertex uses where the triangle is not counter-clockwise around the normal (first "
		       "triangle %d)", e->name, winding, first);
	CHECK(!tangent, "%s: %d vertex tangents not along the triangle's dP/ds (first triangle %d)", e->name, tangent,
	      first);
	CHECK(!handed, "%s: %d vertex handedness signs against the triangle's dP/dt (first triangle %d)", e->name,
	      handed, first);
}

static int cmp_edge(const void *a, const void *b)
{
	const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
	return x < y ? -1 : x > y;
}

/* A closed mesh: vertices merged by position (within 1e-6 of the shape's
 * unit size), every directed edge once and its reverse once (two triangles
 * per edge, consistently oriented), the expected number of positions and
 * Euler characteristic. */
static void check_closed(const tb_mesh *m, const expect *e)
{
	int nv = m->vertex_count, ne = m->index_count;
	int *weld = malloc((size_t)nv * sizeof *weld);
	uint64_t *edges = malloc((size_t)ne * sizeof *edges);
	if (!CHECK(weld && edges, "%s: out of memory", e->name))
		goto out_free;
	int positions = 0;
	for (int i = 0; i < nv; i++) {
		weld[i] = i;
		double pi[3], pj[3], d[3];
		attr(m, i, TB_MESH_POSITION, pi);
		for (int j = 0; j < i; j++) {
			if (weld[j] != j)
				continue;
			attr(m, j, TB_MESH_POSITION, pj);
			sub3(pi, pj, d);
			if (len3(d) < 1e-6) {
				weld[i] = j;
				break;
			}
		}
		positions += weld[i] == i;
	}
	CHECK_INT("distinct positions", e->positions, positions);
	for (int k = 0; k < ne; k++) {
		int tr = k / 3 * 3, a = weld[m->indices[k]], b = weld[m->indices[tr + (k + 1 - tr) % 3]];
		edges[k] = (uint64_t)a << 32 | (uint32_t)b;
	}
	qsort(edges, (size_t)ne, sizeof *edges, cmp_edge);
	int repeated = 0, unmatched = 0;
	for (int k = 0; k < ne; k++) {
		if (k + 1 < ne && edges[k + 1] == edges[k])
			repeated++;
		uint64_t rev = edges[k] << 32 | edges[k] >> 32;
		if (!bsearch(&rev, edges, (size_t)ne, sizeof *edges, cmp_edge))
			unmatched++;
	}
	CHECK(!repeated, "%s: %d directed edges in more than one triangle", e->name, repeated);
	CHECK(!unmatched, "%s: %d edges without a triangle on the other side (open, or wound the wrong way)",
	      e->name, unmatched);
	/* Each undirected edge is two directed ones: E = ne / 2 when the above hold. */
	CHECK_INT("Euler characteristic V - E + F", e->euler, positions - ne / 2 + ne / 3);
out_free:
	free(edges);
	free(weld);
}

/* Texture coordinates span [0, repeat] exactly on both axes. */
static void check_st_range(const tb_mesh *m, const expect *e)
{
	double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
	for (int i = 0; i < m->vertex_count; i++)
		for (int k = 0; k < 2; k++) {
			double v = vtx(m, i)[TB_MESH_TEXCOORD + k];
			lo[k] = fmin(lo[k], v);
			hi[k] = fmax(hi[k], v);
		}
	CHECK(lo[0] == 0 && lo[1] == 0 && hi[0] == e->repeat[0] && hi[1] == e->repeat[1],
	      "%s: texture coordinates span [%g, %g] x [%g, %g], expected [0, %g] x [0, %g]", e->name, lo[0], hi[0],
	      lo[1], hi[1], e->repeat[0], e->repeat[1]);
}

/* The rules every mesh follows, then what its shape expects. */
static bool check_mesh(const tb_mesh *m, const expect *e)
{
	check_section = e->name;
	CHECK_INT("vertex count", e->vertices, m->vertex_count);
	CHECK_INT("index count", e->indices, m->index_count);
	if (!CHECK(m->vertices && m->indices && m->index_count % 3 == 0, "arrays present, whole triangles"))
		return false;
	int out = 0;
	for (int k = 0; k < m->index_count; k++)
		out += m->indices[k] >= (uint32_t)m->vertex_count;
	if (!CHECK(!out, "%d indices out of range", out))
		return false;
	check_vertices(m, e);
	check_triangles(m, e);
	check_st_range(m, e);
	if (e->closed)
		check_closed(m, e);
	return true;
}

/* Largest deviation of |f(P)| from `want` over the vertices, where f is
 * the shape's own measure of distance (below). */
typedef double (*measure_fn)(const double p[3], const void *arg);

static double max_dev(const tb_mesh *m, measure_fn f, const void *arg, double want)
{
	double dev = 0;
	for (int i = 0; i < m->vertex_count; i++) {
		double p[3];
		attr(m, i, TB_MESH_POSITION, p);
		dev = fmax(dev, fabs(f(p, arg) - want));
	}
	return dev;
}

static double from_origin(const double p[3], const void *arg)
{
	(void)arg;
	return len3(p);
}

/* Distance from the torus's ring (radius *(const float *)arg in the x-z plane). */
static double from_ring(const double p[3], const void *arg)
{
	double big = *(const float *)arg, rho = sqrt(p[0] * p[0] + p[2] * p[2]);
	return sqrt((rho - big) * (rho - big) + p[1] * p[1]);
}

/* Half the largest absolute coordinate on each axis and the smallest. */
static void extent(const tb_mesh *m, double lo[3], double hi[3])
{
	for (int k = 0; k < 3; k++)
		lo[k] = INFINITY, hi[k] = -INFINITY;
	for (int i = 0; i < m->vertex_count; i++)
		for (int k = 0; k < 3; k++) {
			double v = vtx(m, i)[TB_MESH_POSITION + k];
			lo[k] = fmin(lo[k], v);
			hi[k] = fmax(hi[k], v);
		}
}

static void test_plane(void)
{
	static const struct {
		tb_mesh_desc d;
		int n;
		float half, rs, rt;
	} cases[] = {
		{ { 0 }, 1, 1, 1, 1 },
		{ { .segments = 3, .size = 5, .repeat = { 2, 3 } }, 3, 2.5f, 2, 3 },
		{ { .segments = 8, .size = 80, .repeat = { 20, 20 } }, 8, 40, 20, 20 },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		tb_mesh m;
		int n = cases[c].n;
		if (!CHECK(tb_mesh_plane(&m, &cases[c].d), "plane %zu: %s", c, m.error))
			continue;
		expect e = { "plane", (n + 1) * (n + 1), 6 * n * n, .repeat = { cases[c].rs, cases[c].rt } };
		check_mesh(&m, &e);
		double lo[3], hi[3];
		extent(&m, lo, hi);
		float h = cases[c].half;
		CHECK(lo[0] == -h && hi[0] == h && lo[2] == -h && hi[2] == h && lo[1] == 0 && hi[1] == 0,
		      "plane %zu spans [%g, %g] x [%g, %g] x [%g, %g], expected [-%g, %g] in x and z at y = 0", c,
		      lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], h, h);
		/* The documented corner: s, t = 0 at (-size/2, 0, size/2), facing +y. */
		const float *v0 = vtx(&m, 0);
		CHECK(v0[0] == -h && v0[2] == h && v0[TB_MESH_TEXCOORD] == 0 && v0[TB_MESH_TEXCOORD + 1] == 0 &&
			      v0[TB_MESH_NORMAL + 1] == 1,
		      "plane %zu: vertex 0 at (%g, %g, %g) st (%g, %g) normal y %g", c, v0[0], v0[1], v0[2],
		      v0[TB_MESH_TEXCOORD], v0[TB_MESH_TEXCOORD + 1], v0[TB_MESH_NORMAL + 1]);
		tb_mesh_free(&m);
	}
}

static void test_sphere(void)
{
	static const struct {
		tb_mesh_desc d;
		int n, rings;
		float r;
	} cases[] = {
		{ { 0 }, 32, 16, 1 },
		{ { .segments = 5, .rings = 2, .radius = 3 }, 5, 2, 3 },
		{ { .segments = 7, .rings = 9, .radius = 0.5f, .repeat = { 4, 2 } }, 7, 9, 0.5f },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		tb_mesh m;
		int n = cases[c].n, rg = cases[c].rings;
		if (!CHECK(tb_mesh_sphere(&m, &cases[c].d), "sphere %zu: %s", c, m.error))
			continue;
		expect e = { "sphere", 2 * n + (rg - 1) * (n + 1), 6 * n * (rg - 1), true, n * (rg - 1) + 2, 2,
			     { cases[c].d.repeat[0] ? cases[c].d.repeat[0] : 1,
			       cases[c].d.repeat[1] ? cases[c].d.repeat[1] : 1 } };
		check_mesh(&m, &e);
		CHECK(max_dev(&m, from_origin, NULL, cases[c].r) < 1e-6 * cases[c].r,
		      "sphere %zu: a vertex off the radius %g by %g", c, cases[c].r,
		      max_dev(&m, from_origin, NULL, cases[c].r));
		tb_mesh_free(&m);
	}
}

static void test_torus(void)
{
	static const struct {
		tb_mesh_desc d;
		int n, rings;
		float big, small;
	} cases[] = {
		{ { 0 }, 32, 16, 1, 0.25f },
		/* coarse, but fine enough that a triangle's dP/ds and dP/dt stay
		 * within 45 and 90 degrees of its vertices' frames */
		{ { .segments = 6, .rings = 4, .radius = 2, .minor_radius = 0.5f }, 6, 4, 2, 0.5f },
		{ { .segments = 12, .rings = 5, .radius = 1.5f, .minor_radius = 1, .repeat = { 3, 0.5f } }, 12, 5, 1.5f,
		  1 },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		tb_mesh m;
		int n = cases[c].n, rg = cases[c].rings;
		if (!CHECK(tb_mesh_torus(&m, &cases[c].d), "torus %zu: %s", c, m.error))
			continue;
		expect e = { "torus", (n + 1) * (rg + 1), 6 * n * rg, true, n * rg, 0,
			     { cases[c].d.repeat[0] ? cases[c].d.repeat[0] : 1,
			       cases[c].d.repeat[1] ? cases[c].d.repeat[1] : 1 } };
		check_mesh(&m, &e);
		double dev = max_dev(&m, from_ring, &cases[c].big, cases[c].small);
		CHECK(dev < 1e-6 * cases[c].big, "torus %zu: a vertex off the tube radius %g by %g", c, cases[c].small,
		      dev);
		tb_mesh_free(&m);
	}
}

static void test_cube(void)
{
	static const struct {
		tb_mesh_desc d;
		int n;
		float half;
	} cases[] = {
		{ { 0 }, 1, 1 },
		{ { .segments = 3, .size = 1, .repeat = { 2, 2 } }, 3, 0.5f },
		{ { .segments = 4, .size = 10 }, 4, 5 },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		tb_mesh m;
		int n = cases[c].n;
		if (!CHECK(tb_mesh_cube(&m, &cases[c].d), "cube %zu: %s", c, m.error))
			continue;
		/* Surface points of an (n+1)^3 lattice: (n+1)^3 - (n-1)^3. */
		int positions = (n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1);
		expect e = { "cube", 6 * (n + 1) * (n + 1), 36 * n * n, true, positions, 2,
			     { cases[c].d.repeat[0] ? cases[c].d.repeat[0] : 1,
			       cases[c].d.repeat[1] ? cases[c].d.repeat[1] : 1 } };
		check_mesh(&m, &e);
		double lo[3], hi[3];
		extent(&m, lo, hi);
		float h = cases[c].half;
		bool ok = true;
		for (int k = 0; k < 3; k++)
			ok = ok && lo[k] == -h && hi[k] == h;
		CHECK(ok, "cube %zu: spans [%g, %g] x [%g, %g] x [%g, %g], expected [-%g, %g]^3", c, lo[0], hi[0], lo[1],
		      hi[1], lo[2], hi[2], h, h);
		/* Every vertex on the face its normal names. */
		int off = 0;
		for (int i = 0; i < m.vertex_count; i++) {
			double p[3], nn[3];
			attr(&m, i, TB_MESH_POSITION, p);
			attr(&m, i, TB_MESH_NORMAL, nn);
			off += fabs(dot3(p, nn) - h) > 1e-6;
		}
		CHECK(!off, "cube %zu: %d vertices not on the face of their normal", c, off);
		tb_mesh_free(&m);
	}
}

/* Values out of range fail with a reason and no arrays. */
static void test_rejected(void)
{
	check_section = "rejected options";
	static const struct {
		bool (*build)(tb_mesh *, const tb_mesh_desc *);
		tb_mesh_desc d;
		const char *what;
	} cases[] = {
		{ tb_mesh_plane, { .segments = -1 }, "segments" },
		{ tb_mesh_plane, { .size = -2 }, "size" },
		{ tb_mesh_cube, { .segments = 5000 }, "segments" },
		{ tb_mesh_sphere, { .segments = 2 }, "segments" },
		{ tb_mesh_sphere, { .rings = 1 }, "rings" },
		{ tb_mesh_sphere, { .repeat = { -1, 1 } }, "repeat[0]" },
		{ tb_mesh_torus, { .radius = 1, .minor_radius = 1 }, "minor_radius" },
		{ tb_mesh_torus, { .rings = 2 }, "rings" },
		{ tb_mesh_torus, { .radius = NAN }, "radius" },
		{ tb_mesh_sphere, { .segments = 4096, .rings = 4096 }, "vertices" },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		tb_mesh m;
		bool ok = cases[c].build(&m, &cases[c].d);
		CHECK(!ok && !m.vertices && !m.indices && !m.vertex_count && strstr(m.error, cases[c].what),
		      "case %zu: built %d, error \"%s\", expected a failure naming %s", c, ok, m.error, cases[c].what);
		tb_mesh_free(&m);
	}
	tb_mesh m = { 0 };
	tb_mesh_free(&m); /* a zeroed mesh, and twice */
	tb_mesh_free(&m);
}

/* The reference draws the default sphere through a camera: the covered
 * pixels are the projected disc, radius tan(asin(r / d)) / tan(fovy / 2) in
 * NDC, less what the polygon cuts off (inscribed: at most 2% in radius). */
typedef struct sphere_uniforms {
	tb_mat4 mvp;
} sphere_uniforms;

static void sphere_vs(const void *up, const float *v, tb_ref_vertex_out *out)
{
	const sphere_uniforms *u = up;
	tb_mat4_apply(u->mvp, v + TB_MESH_POSITION, 1, out->clip);
	out->var[0] = v[TB_MESH_NORMAL + 2];
}

static void sphere_fs(const void *up, tb_ref_frag *f, float out[4])
{
	(void)up;
	out[0] = 1, out[1] = f->var[0] > 0 ? 1 : 0, out[2] = 0, out[3] = 1;
}

static void test_reference_draw(void)
{
	check_section = "reference draw";
	tb_mesh m;
	if (!CHECK(tb_mesh_sphere(&m, &(tb_mesh_desc){ 0 }), "sphere: %s", m.error))
		return;
	enum { W = 96 };
	tb_camera cam = tb_camera_make(&(tb_camera_desc){ .eye = { 0, 0, 3 }, .fovy_deg = 60 });
	sphere_uniforms u = { tb_mat4_mul(cam.view_proj, tb_mat4_identity()) };
	tb_ref_draw_desc d = { .vs = sphere_vs, .fs = sphere_fs, .uniforms = &u, .varyings = 1, .depth_test = true };
	tb_mesh_ref_geometry(&m, &d);
	CHECK(d.vertices == m.vertices && d.indices == m.indices && d.count == m.index_count &&
		      d.floats_per_vertex == TB_MESH_FLOATS_PER_VERTEX,
	      "tb_mesh_ref_geometry fills vertices, indices, count and floats_per_vertex");
	tb_ref_target *t = tb_ref_target_create(W, W);
	uint8_t *px = malloc(W * W * 4);
	if (!CHECK(t && px, "target and pixels"))
		goto out_free;
	tb_ref_clear(t, (const float[4]){ 0, 0, 0, 1 });
	if (!CHECK(tb_ref_draw(t, &d), "the reference draws the mesh"))
		goto out_free;
	tb_ref_target_rgba8(t, px);
	int covered = 0, facing = 0;
	for (int i = 0; i < W * W; i++) {
		covered += px[i * 4] == 255;
		facing += px[i * 4 + 1] == 255;
	}
	double rn = tan(asin(1.0 / 3.0)) / tan(PI / 6), area = PI * rn * rn / 4 * W * W;
	CHECK(covered < area * 1.01 && covered > area * 0.96, "covered %d pixels, the disc has %.0f", covered, area);
	/* With the depth test, the front half (normal z > 0) wins everywhere. */
	CHECK(facing == covered, "%d of %d covered pixels show the front half", facing, covered);
out_free:
	free(px);
	tb_ref_target_destroy(t);
	tb_mesh_free(&m);
}

/* The GPU half on the null backend: layout, buffers, draw geometry. */
static void test_gpu(void)
{
	check_section = "gpu";
	tb_program_desc pd = { .name = "x", .attribs = { [5] = { 9, 4, 0 } } };
	tb_mesh_layout(&pd, 0);
	CHECK_INT("stride", TB_MESH_FLOATS_PER_VERTEX * 4, pd.stride);
	static const tb_vertex_attrib want[4] = { { 0, 3, 0 }, { 1, 2, 40 }, { 3, 3, 12 }, { 4, 4, 24 } };
	bool same = true;
	for (int k = 0; k < 4; k++)
		same = same && !memcmp(&pd.attribs[k], &want[k], sizeof want[k]);
	CHECK(same && pd.attribs[4].components == 0 && pd.attribs[5].components == 0,
	      "all four attributes at locations 0, 1, 3, 4 with byte offsets 0, 40, 12, 24, the rest cleared");
	tb_mesh_layout(&pd, TB_MESH_ATTR_POSITION | TB_MESH_ATTR_NORMAL);
	CHECK(pd.attribs[0].location == 0 && pd.attribs[1].location == 3 && pd.attribs[1].offset == 12 &&
		      pd.attribs[2].components == 0,
	      "position and normal only");

	char err[TB_ERR_LEN];
	tb_device *dev = tb_device_open("null", &(tb_device_opts){ 0 }, err, sizeof err);
	if (!CHECK(dev, "null backend: %s", err))
		return;
	tb_mesh m;
	if (CHECK(tb_mesh_cube(&m, &(tb_mesh_desc){ 0 }), "cube: %s", m.error)) {
		tb_mesh_gpu g = tb_mesh_gpu_create(dev, &m);
		CHECK(g.vertices.id && g.indices.id && g.count == 36, "buffers %u %u, count %d: %s", g.vertices.id,
		      g.indices.id, g.count, tb_device_error(dev));
		tb_draw_desc dd = { .first = 5 };
		tb_mesh_gpu_geometry(&g, &dd);
		CHECK(dd.vertices.id == g.vertices.id && dd.indices.id == g.indices.id && dd.first == 0 &&
			      dd.count == 36,
		      "draw geometry from the mesh buffers");
		tb_mesh_gpu_destroy(dev, &g);
		CHECK(!g.vertices.id && !g.indices.id && !g.count, "destroyed handles are zero");
		tb_mesh_gpu_destroy(dev, &g); /* twice: a no-op */
		tb_mesh_free(&m);
	}
	tb_device_close(dev);
}

/* Math. */

static tb_mat4 rnd_mat4(void)
{
	tb_mat4 m;
	for (int k = 0; k < 16; k++)
		m.m[k] = (float)rnd();
	return m;
}

/* Largest |a - b| over the elements. */
static double diff4(tb_mat4 a, tb_mat4 b)
{
	double d = 0;
	for (int k = 0; k < 16; k++)
		d = fmax(d, fabs((double)a.m[k] - b.m[k]));
	return d;
}

static double diff3(tb_mat3 a, tb_mat3 b)
{
	double d = 0;
	for (int k = 0; k < 9; k++)
		d = fmax(d, fabs((double)a.m[k] - b.m[k]));
	return d;
}

static double vdiff(tb_vec3 a, tb_vec3 b)
{
	return fmax(fabs((double)a.x - b.x), fmax(fabs((double)a.y - b.y), fabs((double)a.z - b.z)));
}

static void test_inverse(void)
{
	check_section = "inverse";
	int tried = 0, bad4 = 0, bad3 = 0;
	double worst4 = 0, worst3 = 0;
	while (tried < 200) {
		tb_mat4 m = rnd_mat4();
		tb_mat3 m3 = tb_mat3_from_mat4(m);
		/* Well-conditioned enough for float: skip near-singular draws. */
		if (fabs(tb_mat4_determinant(m)) < 0.05 || fabs(tb_mat3_determinant(m3)) < 0.05)
			continue;
		tried++;
		tb_mat4 inv = tb_mat4_inverse(m);
		double d = fmax(diff4(tb_mat4_mul(inv, m), tb_mat4_identity()),
				diff4(tb_mat4_mul(m, inv), tb_mat4_identity()));
		worst4 = fmax(worst4, d);
		bad4 += d > 1e-4;
		tb_mat3 inv3 = tb_mat3_inverse(m3);
		double d3 = fmax(diff3(tb_mat3_mul(inv3, m3), tb_mat3_identity()),
				 diff3(tb_mat3_mul(m3, inv3), tb_mat3_identity()));
		worst3 = fmax(worst3, d3);
		bad3 += d3 > 1e-4;
	}
	CHECK(!bad4, "%d of 200 random 4x4 matrices: inverse * m off identity by up to %g", bad4, worst4);
	CHECK(!bad3, "%d of 200 random 3x3 matrices: inverse * m off identity by up to %g", bad3, worst3);
	/* Determinants and the singular case. */
	tb_mat4 s = tb_mat4_mul(tb_mat4_translate(tb_v3(5, -1, 2)), tb_mat4_scale(tb_v3(2, 3, 4)));
	CHECK_NEAR("det(translate * scale(2, 3, 4))", 24, tb_mat4_determinant(s), 1e-5);
	CHECK_NEAR("det(rotate)", 1, tb_mat4_determinant(tb_mat4_rotate(tb_v3(1, 2, 3), 37)), 1e-6);
	tb_mat4 sing = tb_mat4_scale(tb_v3(1, 0, 1));
	CHECK(diff4(tb_mat4_inverse(sing), (tb_mat4){ { 0 } }) == 0, "a singular 4x4 inverts to zero");
	CHECK(diff3(tb_mat3_inverse(tb_mat3_from_mat4(sing)), (tb_mat3){ { 0 } }) == 0,
	      "a singular 3x3 inverts to zero");
	/* Transposes: element (row, col) moves to (col, row). */
	tb_mat4 m = rnd_mat4(), t = tb_mat4_transpose(m);
	bool ok = true;
	for (int c = 0; c < 4; c++)
		for (int r = 0; r < 4; r++)
			ok = ok && t.m[c * 4 + r] == m.m[r * 4 + c];
	CHECK(ok, "mat4 transpose");
	tb_mat3 m3 = tb_mat3_from_mat4(m), t3 = tb_mat3_transpose(m3);
	ok = true;
	for (int c = 0; c < 3; c++)
		for (int r = 0; r < 3; r++)
			ok = ok && t3.m[c * 3 + r] == m.m[r * 4 + c] && m3.m[c * 3 + r] == m.m[c * 4 + r];
	CHECK(ok, "mat3 from mat4 is the upper 3x3; mat3 transpose");
}

/* Under a non-uniform scale the normal matrix keeps normals perpendicular to
 * the transformed surface, where the plain 3x3 does not. */
static void test_normal_matrix(void)
{
	check_section = "normal matrix";
	tb_mat4 model = tb_mat4_mul(tb_mat4_rotate(tb_v3(0.3f, 1, -0.2f), 50),
				    tb_mat4_mul(tb_mat4_translate(tb_v3(1, 2, 3)), tb_mat4_scale(tb_v3(1, 4, 0.25f))));
	tb_mat3 nm = tb_mat3_normal(model), plain = tb_mat3_from_mat4(model);
	int bad = 0, plain_bad = 0;
	for (int k = 0; k < 100; k++) {
		tb_vec3 a = tb_v3((float)rnd(), (float)rnd(), (float)rnd());
		tb_vec3 b = tb_v3((float)rnd(), (float)rnd(), (float)rnd());
		tb_vec3 n = tb_vec3_normalize(tb_vec3_cross(a, b));
		if (tb_vec3_length(tb_vec3_cross(a, b)) < 0.1f)
			continue;
		tb_vec3 ta = tb_vec3_normalize(tb_mat4_dir(model, a)), tbn = tb_vec3_normalize(tb_mat4_dir(model, b));
		tb_vec3 tn = tb_vec3_normalize(tb_mat3_apply(nm, n)), pn = tb_vec3_normalize(tb_mat3_apply(plain, n));
		bad += fabs(tb_vec3_dot(tn, ta)) > 1e-5 || fabs(tb_vec3_dot(tn, tbn)) > 1e-5;
		plain_bad += fabs(tb_vec3_dot(pn, ta)) > 1e-2 || fabs(tb_vec3_dot(pn, tbn)) > 1e-2;
	}
	CHECK(!bad, "%d transformed normals not perpendicular to the transformed tangents", bad);
	CHECK(plain_bad > 50, "the plain 3x3 fails the same check (%d of 100): the scale is non-uniform enough",
	      plain_bad);
	/* On a rotation and translation alone it is the rotation itself. */
	tb_mat4 rt = tb_mat4_mul(tb_mat4_translate(tb_v3(4, 5, 6)), tb_mat4_rotate(tb_v3(1, 1, 0), 33));
	CHECK(diff3(tb_mat3_normal(rt), tb_mat3_from_mat4(rt)) < 1e-6, "a rigid motion's normal matrix is its rotation");
	/* std140: columns padded to vec4. */
	float std[12];
	tb_mat3_std140(nm, std);
	CHECK(std[0] == nm.m[0] && std[4] == nm.m[3] && std[10] == nm.m[8] && std[3] == 0 && std[7] == 0 &&
		      std[11] == 0,
	      "std140 mat3 layout");
}

static void test_view_projection(void)
{
	check_section = "look-at and perspective";
	for (int k = 0; k < 50; k++) {
		tb_vec3 eye = tb_v3((float)(5 * rnd()), (float)(5 * rnd()), (float)(5 * rnd()));
		tb_vec3 target = tb_v3((float)(5 * rnd()), (float)(5 * rnd()), (float)(5 * rnd()));
		float dist = tb_vec3_length(tb_vec3_sub(target, eye));
		if (dist < 0.5f)
			continue;
		tb_camera cam = tb_camera_make(&(tb_camera_desc){ .eye = eye, .target = target, .fovy_deg = 45,
								  .aspect = 1.5f, .znear = 0.5f, .zfar = 50 });
		double e = vdiff(tb_mat4_point(cam.view, eye), tb_v3(0, 0, 0));
		double t = vdiff(tb_mat4_point(cam.view, target), tb_v3(0, 0, -dist));
		/* up (0, 1, 0) maps into the y-z plane with y > 0 */
		tb_vec3 up = tb_mat4_dir(cam.view, tb_v3(0, 1, 0));
		double ortho = diff3(tb_mat3_mul(tb_mat3_transpose(tb_mat3_from_mat4(cam.view)),
						 tb_mat3_from_mat4(cam.view)), tb_mat3_identity());
		double inv = diff4(tb_mat4_mul(cam.inv_view, cam.view), tb_mat4_identity());
		double vp = diff4(cam.view_proj, tb_mat4_mul(cam.proj, cam.view));
		double nm = diff3(cam.normal, tb_mat3_from_mat4(cam.view));
		if (!CHECK(e < 1e-5 && t < 1e-5 && fabs(up.x) < 1e-5 && up.y > 0 && ortho < 1e-6 && inv < 1e-5 &&
				   vp == 0 && nm < 1e-5,
			   "camera %d: eye -> %g from the origin, target %g from (0, 0, -%g), up (%g, %g, %g), "
			   "R^T R off I by %g, inv_view * view by %g, view_proj %g, normal %g",
			   k, e, t, dist, up.x, up.y, up.z, ortho, inv, vp, nm))
			break;
	}
	/* Perspective: eye-space -znear and -zfar go to NDC -1 and +1; the
	 * top of the field of view at any depth to y = 1, its side to x = 1. */
	tb_mat4 p = tb_mat4_perspective(60, 2, 0.25f, 40);
	double ty = tan(PI / 6);
	static const float depths[] = { 0.25f, 1, 7, 40 };
	for (int k = 0; k < 4; k++) {
		float z = depths[k], c[4];
		tb_mat4_apply(p, (const float[3]){ (float)(2 * ty * z), (float)(ty * z), -z }, 1, c);
		CHECK_NEAR("w = -z_eye", z, c[3], 1e-6 * z);
		CHECK_NEAR("x / w at the side of the view", 1, c[0] / c[3], 1e-5);
		CHECK_NEAR("y / w at the top of the view", 1, c[1] / c[3], 1e-5);
		if (k == 0)
			CHECK_NEAR("z / w at the near plane", -1, c[2] / c[3], 1e-5);
		if (k == 3)
			CHECK_NEAR("z / w at the far plane", 1, c[2] / c[3], 1e-5);
	}
	/* A zero description: at the origin looking down -z, the defaults. */
	tb_camera def = tb_camera_make(&(tb_camera_desc){ 0 });
	CHECK(diff4(def.view, tb_mat4_identity()) == 0 && def.desc.fovy_deg == 60 && def.desc.aspect == 1 &&
		      def.desc.znear == 0.1f && def.desc.zfar == 100 && def.desc.up.y == 1,
	      "zero camera description: identity view and the documented defaults");
	CHECK(diff4(def.proj, tb_mat4_perspective(60, 1, 0.1f, 100)) == 0, "zero camera: the default projection");
}

static void test_vectors(void)
{
	check_section = "vectors";
	CHECK(vdiff(tb_vec3_cross(tb_v3(1, 0, 0), tb_v3(0, 1, 0)), tb_v3(0, 0, 1)) == 0, "x cross y = z");
	CHECK(vdiff(tb_vec3_reflect(tb_v3(1, -1, 0), tb_v3(0, 1, 0)), tb_v3(1, 1, 0)) == 0,
	      "reflect (1, -1, 0) about +y = (1, 1, 0)");
	CHECK(vdiff(tb_vec3_normalize(tb_v3(0, 0, 0)), tb_v3(0, 0, 0)) == 0, "normalize(0) = 0");
	CHECK_NEAR("length (3, 4, 12)", 13, tb_vec3_length(tb_v3(3, 4, 12)), 0);
	CHECK_NEAR("vec4 dot", 70, tb_vec4_dot(tb_v4(1, 2, 3, 4), tb_v4(5, 6, 7, 8)), 0);
	int bad_cross = 0, bad_norm = 0, bad_refl = 0, bad_same = 0;
	for (int k = 0; k < 200; k++) {
		tb_vec3 a = tb_v3((float)rnd(), (float)rnd(), (float)rnd());
		tb_vec3 b = tb_v3((float)rnd(), (float)rnd(), (float)rnd());
		tb_vec3 c = tb_vec3_cross(a, b);
		bad_cross += fabs(tb_vec3_dot(c, a)) > 1e-6 || fabs(tb_vec3_dot(c, b)) > 1e-6;
		tb_vec3 n = tb_vec3_normalize(b);
		bad_norm += fabs(tb_vec3_length(n) - 1) > 1e-6 || tb_vec3_dot(n, b) <= 0;
		/* reflect keeps the length, flips the normal component, keeps the tangential one */
		tb_vec3 r = tb_vec3_reflect(a, n);
		double in = tb_vec3_dot(a, n), out = tb_vec3_dot(r, n);
		tb_vec3 ta = tb_vec3_sub(a, tb_vec3_scale(n, (float)in)), tr = tb_vec3_sub(r, tb_vec3_scale(n, (float)out));
		bad_refl += fabs(tb_vec3_length(r) - tb_vec3_length(a)) > 1e-6 || fabs(out + in) > 1e-6 ||
			    vdiff(ta, tr) > 1e-6;
		float ra[3], av[3], nv[3];
		tb_vec3_store(a, av);
		tb_vec3_store(n, nv);
		tb_ref_reflect(av, nv, ra);
		bad_same += vdiff(tb_vec3_load(ra), r) != 0;
	}
	CHECK(!bad_cross, "%d cross products not orthogonal to their factors", bad_cross);
	CHECK(!bad_norm, "%d normalized vectors not unit or not along the input", bad_norm);
	CHECK(!bad_refl, "%d reflections off the rule i - 2 (n . i) n", bad_refl);
	CHECK(!bad_same, "%d tb_ref_reflect results differ from tb_vec3_reflect", bad_same);
	/* Rotations: counter-clockwise about +y takes +x to -z; points move
	 * under translation, directions do not. */
	tb_mat4 ry = tb_mat4_rotate(tb_v3(0, 2, 0), 90);
	CHECK(vdiff(tb_mat4_dir(ry, tb_v3(1, 0, 0)), tb_v3(0, 0, -1)) < 1e-7, "rotate(+y, 90) takes +x to -z");
	CHECK(vdiff(tb_mat4_dir(tb_mat4_rotate(tb_v3(1, 0, 0), 90), tb_v3(0, 1, 0)), tb_v3(0, 0, 1)) < 1e-7,
	      "rotate(+x, 90) takes +y to +z");
	tb_mat4 tr = tb_mat4_translate(tb_v3(1, 2, 3));
	CHECK(vdiff(tb_mat4_point(tr, tb_v3(1, 1, 1)), tb_v3(2, 3, 4)) == 0 &&
		      vdiff(tb_mat4_dir(tr, tb_v3(1, 1, 1)), tb_v3(1, 1, 1)) == 0,
	      "translate moves points, not directions");
	tb_vec4 h = tb_mat4_apply4(tb_mat4_scale(tb_v3(2, 3, 4)), tb_v4(1, 1, 1, 5));
	CHECK(h.x == 2 && h.y == 3 && h.z == 4 && h.w == 5, "apply4 (%g, %g, %g, %g)", h.x, h.y, h.z, h.w);
}

/* tb_mesh_quad (the floor's quad): normal from the corners, tangent along
 * dP/ds, handedness from dP/dt; mirrored coordinates flip it. */
static void test_quad(void)
{
	float v[4 * TB_MESH_FLOATS_PER_VERTEX];
	uint32_t idx[6];
	const float corners[4][3] = { { -40, 0, 0 }, { 40, 0, 0 }, { 40, 0, -80 }, { -40, 0, -80 } };
	tb_mesh m = tb_mesh_quad(v, idx, corners, (const float[4][2]){ { 0, 0 }, { 20, 0 }, { 20, 20 }, { 0, 20 } });
	const float *a = v, *c = v + 2 * TB_MESH_FLOATS_PER_VERTEX;
	CHECK(m.vertex_count == 4 && m.index_count == 6 && idx[2] == 2 && idx[5] == 3, "a quad: 4 vertices, 6 indices");
	CHECK(a[TB_MESH_NORMAL + 1] == 1 && a[TB_MESH_TANGENT] == 1 && a[TB_MESH_TANGENT + 3] == 1,
	      "the floor's normal +y, tangent +x, w +1: (%g %g %g), (%g %g %g %g)", a[3], a[4], a[5], a[6], a[7], a[8],
	      a[9]);
	CHECK(c[TB_MESH_POSITION + 2] == -80 && c[TB_MESH_TEXCOORD] == 20, "corners and coordinates kept");
	tb_mesh_quad(v, idx, corners, (const float[4][2]){ { 0, 20 }, { 20, 20 }, { 20, 0 }, { 0, 0 } });
	CHECK(v[TB_MESH_TANGENT + 3] == -1, "t running against the bitangent: w -1 (%g)", v[TB_MESH_TANGENT + 3]);
}

int main(void)
{
	test_quad();
	test_plane();
	test_sphere();
	test_torus();
	test_cube();
	test_rejected();
	test_reference_draw();
	test_gpu();
	test_inverse();
	test_normal_matrix();
	test_view_projection();
	test_vectors();
	return check_summary();
}

/* verify.c - fast colour threshold, then the per-pixel lookup verifier
 * (see verify.h for the method). */
#include "bench/judge/verify.h"
#include "bench/ref/parallel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The one table of statuses: name and rank (worse is higher). A case's
 * verdict is the worst of its parts; INTERNAL_ERROR and the process-level
 * failures rank above FAIL so that no error can leave a case PASS. */
static const struct {
	const char *name;
	int rank;
} statuses[TB_STATUS_COUNT] = {
	[TB_STATUS_PASS] = { "PASS", 0 },
	[TB_STATUS_QUALITY_WARNING] = { "QUALITY_WARNING", 1 },
	[TB_STATUS_NOT_SUPPORTED] = { "NOT_SUPPORTED", 2 },
	[TB_STATUS_FAIL] = { "FAIL", 3 },
	[TB_STATUS_INTERNAL_ERROR] = { "INTERNAL_ERROR", 4 },
	[TB_STATUS_TIMEOUT] = { "TIMEOUT", 5 },
	[TB_STATUS_CRASH] = { "CRASH", 6 },
};

const char *tb_status_name(tb_status s)
{
	return (unsigned)s < TB_STATUS_COUNT ? statuses[s].name : "UNKNOWN";
}

tb_status tb_status_from_name(const char *name)
{
	for (int i = 0; i < TB_STATUS_COUNT; i++)
		if (strcmp(statuses[i].name, name) == 0)
			return (tb_status)i;
	return TB_STATUS_COUNT;
}

int tb_status_rank(tb_status s)
{
	return (unsigned)s < TB_STATUS_COUNT ? statuses[s].rank : statuses[TB_STATUS_INTERNAL_ERROR].rank;
}

tb_status tb_status_worse(tb_status a, tb_status b)
{
	return tb_status_rank(b) > tb_status_rank(a) ? b : a;
}

bool tb_status_fails_run(tb_status s)
{
	return tb_status_rank(s) >= tb_status_rank(TB_STATUS_FAIL);
}

tb_verify_profile tb_verify_strict(const tb_caps *caps)
{
	bool vk = strcmp(caps->api, "Vulkan") == 0;
	return (tb_verify_profile){
		.name = "strict",
		/* the device's own limit (Vulkan subPixelPrecisionBits, GL
		 * SUBPIXEL_BITS); 8 when unknown */
		.subpixel_bits = caps->subpixel_bits > 0 ? caps->subpixel_bits : 8,
		/* Vulkan 1.3, 3.? "Floating-Point Computation" (GL 4.6 core
		 * 2.3.4.1 the same words): "individual results of floating-point
		 * operations are accurate to about 1 part in 10^5" */
		.interp_accuracy = 1e-5f,
		.subtexel_bits = caps->subtexel_bits > 0 ? caps->subtexel_bits : 8,
		.coord_bits = 20, /* VK-GL-CTS's texture filtering tests: 20 of float's 24 */
		.lod_bits = caps->mipmap_bits > 0 ? caps->mipmap_bits : 6,
		.color_bits = 7, /* 8-bit framebuffer, minus one */
		.vulkan_rho = vk,
		.max_lod_bias = caps->max_lod_bias > 0 ? caps->max_lod_bias : 2,
		.aniso_footprint = 0.5f,
	};
}

/* The allowances, each what it changes in a profile. The precision
 * minimums: Vulkan 1.3, Table "Required Limits" (subPixelPrecisionBits,
 * subTexelPrecisionBits, mipmapPrecisionBits at least 4) and GL 4.6 core
 * Table 23.55 (SUBPIXEL_BITS at least 4); 16 coordinate bits and a 2^-6
 * colour threshold: dEQP's low-quality fallback in its texture filtering
 * tests, which turns their verdict into a quality warning as ours does. */
static void allow_subpixel(tb_verify_profile *p) { p->subpixel_bits = TB_REF_SUBPIXEL_MIN; }
static void allow_subtexel(tb_verify_profile *p) { p->subtexel_bits = p->subtexel_bits < 4 ? p->subtexel_bits : 4; }
static void allow_mipmap(tb_verify_profile *p) { p->lod_bits = p->lod_bits < 4 ? p->lod_bits : 4; }
static void allow_coord(tb_verify_profile *p) { p->coord_bits = 16; }
static void allow_color(tb_verify_profile *p) { p->color_bits = 6; }
static void allow_rho(tb_verify_profile *p) { p->vulkan_rho = true; }
/* llvmpipe's anisotropic filter (lod_interval's comment has the source) */
static void allow_aniso(tb_verify_profile *p)
{
	p->aniso_extra_texels = 1;
	p->aniso_footprint = 1.0f;
	p->aniso_minor_lod = true;
	p->aniso_finer_levels = 1;
}

static const struct {
	const char *name;
	void (*apply)(tb_verify_profile *p);
} allowances[TB_VERIFY_ALLOWANCES] = {
	[TB_ALLOW_SUBPIXEL_MIN] = { "subpixel_min", allow_subpixel },
	[TB_ALLOW_SUBTEXEL_MIN] = { "subtexel_min", allow_subtexel },
	[TB_ALLOW_MIPMAP_MIN] = { "mipmap_min", allow_mipmap },
	[TB_ALLOW_COORD_16] = { "coord_16", allow_coord },
	[TB_ALLOW_COLOR_6] = { "color_6", allow_color },
	[TB_ALLOW_RHO_VULKAN] = { "rho_vulkan", allow_rho },
	[TB_ALLOW_ANISO_LLVMPIPE] = { "aniso_llvmpipe", allow_aniso },
};

const char *tb_verify_allowance_name(int a)
{
	return a >= 0 && a < TB_VERIFY_ALLOWANCES ? allowances[a].name : "several";
}

tb_verify_profile tb_verify_relaxed(const tb_caps *caps)
{
	tb_verify_profile p = tb_verify_strict(caps);
	p.name = "relaxed";
	/* An allowance for one driver's known scheme is that driver's alone: a
	 * device that does not need it must not hide a defect behind it (on
	 * SwiftShader a planted LOD -0.75 under anisotropy hid there). */
	bool llvmpipe = strstr(caps->renderer, "llvmpipe") != NULL;
	for (int a = 0; a < TB_VERIFY_ALLOWANCES; a++)
		if (a != TB_ALLOW_ANISO_LLVMPIPE || llvmpipe) {
			allowances[a].apply(&p);
			p.allowances |= 1u << a;
		}
	return p;
}

/* The textures of every draw and unit, with min/max pyramids for the
 * levels large enough to need them (exact ranges over large footprints). */
typedef struct verify_ctx {
	const tb_ref_target *ref;
	tb_ref_texture tex[TB_REF_MAX_DRAWS][TB_MAX_TEXTURES];
	bool present[TB_REF_MAX_DRAWS][TB_MAX_TEXTURES];
} verify_ctx;

/* Pyramids pay off above this many texels; smaller levels are visited. */
#define PYRAMID_MIN_TEXELS 1024

static verify_ctx *ctx_create(const tb_ref_target *ref)
{
	verify_ctx *v = calloc(1, sizeof *v);
	if (!v)
		return NULL;
	v->ref = ref;
	for (int d = 0; d < ref->draws && d < TB_REF_MAX_DRAWS; d++)
		for (int u = 0; u < TB_MAX_TEXTURES; u++) {
			const tb_ref_texture *t = ref->draw[d].textures[u];
			if (!t)
				continue;
			v->present[d][u] = true;
			v->tex[d][u] = *t;
			int faces = t->type == TB_TEXTURE_CUBE ? 6 : 1;
			for (int f = 0; f < faces; f++)
				for (int l = 0; l < t->levels && l < TB_MAX_LEVELS; l++) {
					const tb_ref_image *img = &t->image[f][l];
					/* a texture another draw shares gets its own (cheap) copy */
					if (!t->minmax[f][l] && (long)img->width * img->height >= PYRAMID_MIN_TEXELS)
						v->tex[d][u].minmax[f][l] = tb_ref_minmax_build(img);
				}
		}
	return v;
}

static void ctx_destroy(verify_ctx *v)
{
	if (!v)
		return;
	for (int d = 0; d < TB_REF_MAX_DRAWS; d++)
		for (int u = 0; u < TB_MAX_TEXTURES; u++) {
			if (!v->present[d][u])
				continue;
			const tb_ref_texture *orig = v->ref->draw[d].textures[u];
			for (int f = 0; f < 6; f++)
				for (int l = 0; l < TB_MAX_LEVELS; l++)
					if (v->tex[d][u].minmax[f][l] != orig->minmax[f][l])
						tb_ref_minmax_free((tb_ref_minmax *)v->tex[d][u].minmax[f][l]);
		}
	free(v);
}

static bool sampler_is_linear(const tb_sampler_desc *s)
{
	return s->mag_filter == TB_FILTER_LINEAR || s->min_filter == TB_FILTER_LINEAR || s->mip_filter == TB_MIP_LINEAR;
}

static bool within_each(const float lo[4], const float hi[4], const uint8_t px[4], const float thr[4])
{
	for (int c = 0; c < 4; c++) {
		float v = px[c] / 255.0f;
		if (v < lo[c] - thr[c] || v > hi[c] + thr[c])
			return false;
	}
	return true;
}

static bool within(const float lo[4], const float hi[4], const uint8_t px[4], float thr)
{
	for (int c = 0; c < 4; c++) {
		float v = px[c] / 255.0f;
		if (v < lo[c] - thr || v > hi[c] + thr)
			return false;
	}
	return true;
}

/* A helper pixel outside a thin triangle extrapolates it: snapping moves
 * its sample point by up to e times its sum of |barycentrics| (raster.h
 * extrap) along x and y, and where the coordinate is far from linear (a
 * sphere map's reflection at the rim, where m nears 0) the derivative it
 * gives can change by much more than its first-order bound. For each quad
 * partner of the pixel that lies well outside (extrap > 1.5), the shader
 * is probed at the corners of that square (the varyings extrapolated along
 * the quad's differences) and rho taken over the derivatives they give.
 * Where one of them is more than twice or less than half the recorded one,
 * the derivative is ill-conditioned (the corners cannot bound what lies
 * between them: near the sphere map's pole the coordinate goes through
 * infinity) and any LOD is allowed. */
static void helper_rho(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y, int k,
		       const tb_verify_profile *p, float *rlo, float *rhi)
{
	const tb_ref_lookup *l = &tb_ref_pixel_lookups(ref, px)[k];
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	if (l->cube)
		return;
	int w, h;
	tb_ref_lookup_size(ref, px, k, &w, &h);
	const tb_ref_pixel *part[2] = { NULL, NULL };
	int sign[2];
	for (int axis = 0; axis < 2; axis++) {
		int nx = axis == 0 ? x ^ 1 : x, ny = axis == 0 ? y : y ^ 1;
		sign[axis] = axis == 0 ? (nx > x ? 1 : -1) : (ny > y ? 1 : -1);
		if (nx >= ref->width || ny >= ref->height)
			continue;
		const tb_ref_pixel *q = &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx];
		if (q->recorded && q->draw == px->draw && q->lookups > k)
			part[axis] = q;
	}
	for (int axis = 0; axis < 2; axis++) {
		const tb_ref_pixel *q = part[axis];
		if (!q || !(q->extrap > 1.5f))
			continue;
		float e = ldexpf(1.0f, -p->subpixel_bits) * q->extrap;
		/* the varyings' change per pixel along x and y, from the quad */
		float jac[2][TB_REF_MAX_VARYINGS] = { { 0 } };
		for (int a = 0; a < 2; a++)
			if (part[a])
				for (int i = 0; i < d->varyings; i++)
					jac[a][i] = (part[a]->var[i] - px->var[i]) * (float)sign[a];
		for (int corner = 0; corner < 4; corner++) {
			tb_ref_pixel moved = *q;
			float ox = corner & 1 ? e : -e, oy = corner & 2 ? e : -e;
			for (int i = 0; i < d->varyings; i++)
				moved.var[i] += ox * jac[0][i] + oy * jac[1][i];
			static const float zeros[TB_REF_MAX_LOOKUPS][4];
			float coords[TB_REF_MAX_LOOKUPS][3];
			tb_ref_probe_coords(ref, &moved, x, y, zeros, coords);
			tb_ref_lookup lk = *l;
			float *dv = axis == 0 ? lk.ddx : lk.ddy;
			for (int c = 0; c < 3; c++)
				dv[c] = (coords[k][c] - l->coord[c]) * (float)sign[axis];
			float dd[4], d0[4], lo, hi;
			tb_ref_lookup_texel_derivs(&lk, w, h, dd);
			tb_ref_lookup_texel_derivs(l, w, h, d0);
			tb_ref_rho_bounds(dd[0], dd[1], dd[2], dd[3], p->vulkan_rho, &lo, &hi);
			int a0 = axis * 2;
			float was = hypotf(d0[a0], d0[a0 + 1]), now = hypotf(dd[a0], dd[a0 + 1]);
			if (now > 2 * was || now < 0.5f * was) {
				*rlo = 0;
				*rhi = INFINITY;
				return;
			}
			*rlo = fminf(*rlo, lo);
			*rhi = fmaxf(*rhi, hi);
		}
	}
}

/* The LOD interval of lookup k of the pixel at (x, y): rho bounds over the
 * pixel and its recorded neighbours (GPUs may take derivatives from either
 * row or column of the quad, coarse or fine), anisotropy's lower end, the
 * bias, the LOD precision, then the sampler's clamps. */
static void lod_interval(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y, int k,
			 const tb_verify_profile *p, float *l0, float *l1)
{
	/* An alternative fragment (not the pixel's own record, extrapolated to
	 * the centre) has its own derivatives, and its quad's other pixels are
	 * among the neighbours of the same draw: their records count too. */
	const tb_ref_lookup *l = &tb_ref_pixel_lookups(ref, px)[k];
	const tb_sampler_desc *s = &ref->draw[px->draw].samplers[l->unit];
	int w, h;
	tb_ref_lookup_size(ref, px, k, &w, &h);
	float rlo = INFINITY, rhi = 0, snap = ldexpf(1.0f, -p->subpixel_bits);
	for (int dy = -1; dy <= 1; dy++)
		for (int dx = -1; dx <= 1; dx++) {
			int nx = x + dx, ny = y + dy;
			if (nx < 0 || ny < 0 || nx >= ref->width || ny >= ref->height)
				continue;
			const tb_ref_pixel *q = dx || dy ? &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx] : px;
			const tb_ref_lookup *ql = tb_ref_pixel_lookups(ref, q);
			if (!q->recorded || q->draw != px->draw || q->lookups <= k || ql[k].unit != l->unit)
				continue;
			float d[4], lo, hi;
			tb_ref_lookup_texel_derivs(&ql[k], w, h, d);
			/* Snapping moves the point each pixel is shaded at by a
			 * barycentric mix of the vertices' errors (up to e each along
			 * x and y): the two pixels of a derivative move apart by up
			 * to e times the change of the barycentrics between them
			 * (bary_dx, bary_dy: small on a large triangle, large on a
			 * sliver), so the derivative changes by that times the
			 * coordinate's gradient (bounded by |ddx| + |ddy|). */
			float g = fabsf(d[0]) + fabsf(d[1]) + fabsf(d[2]) + fabsf(d[3]);
			float ex = snap * q->bary_dx * g, ey = snap * q->bary_dy * g;
			/* a sliver so thin that snapping may move its barycentrics
			 * by half their range between two pixels: the first-order
			 * bound means nothing there, and any LOD may come out */
			if (snap * fmaxf(q->bary_dx, q->bary_dy) >= 0.5f) {
				rlo = 0;
				rhi = INFINITY;
				continue;
			}
			float dh[4], dl[4];
			for (int i = 0; i < 4; i++) {
				float e = i < 2 ? ex : ey;
				dh[i] = fabsf(d[i]) + e;
				dl[i] = copysignf(fmaxf(0.0f, fabsf(d[i]) - e), d[i]);
			}
			float lo2, hi2;
			tb_ref_rho_bounds(dl[0], dl[1], dl[2], dl[3], p->vulkan_rho, &lo, &hi2);
			tb_ref_rho_bounds(dh[0], dh[1], dh[2], dh[3], p->vulkan_rho, &lo2, &hi);
			d[0] = dl[0], d[1] = dl[1], d[2] = dl[2], d[3] = dl[3];
			/* Anisotropy: lambda = log2(Pmax / N), N = min(ceil(Pmax /
			 * Pmin), max anisotropy) (Vulkan's eta): never below the
			 * isotropic LOD by more than N's rounding up (a factor of
			 * 2), Pmin at its lowest the ellipse's minor axis
			 * |det| / Pmax, Pmax as loosely as rho.
			 * The relaxed profile also takes llvmpipe's rule (Mesa 22.3,
			 * gallivm lp_bld_sample.c): lp_build_pmin compares pmin2 >
			 * pmin2 * N^2, never true, so the ratio is never clamped and
			 * lambda = log2(min(|ddx|, |ddy|)); lp_build_lod_selector then
			 * takes itrunc(lambda) (one level finer at most). It does take
			 * enough taps: lp_build_sample_aniso (lp_bld_sample_soa.c)
			 * sums Gaussian-weighted texels over the whole pixel ellipse
			 * (Heckbert's EWA, radius one pixel plus one texel) at that
			 * level, so the colour stays inside the footprint's range
			 * (aniso_footprint). Measured here: without the minor-axis
			 * rule 868 horizon pixels of the pot 16x floor fail on gl
			 * and vk; with it, none. */
			if (s->max_anisotropy > 1) {
				float pmax = fmaxf(hypotf(d[0], d[1]), hypotf(d[2], d[3]));
				float pmin = fminf(hypotf(d[0], d[1]), hypotf(d[2], d[3]));
				float minor = pmax > 0 ? fabsf(d[0] * d[3] - d[1] * d[2]) / pmax : 0;
				lo = fmaxf(minor * 0.5f, lo / s->max_anisotropy);
				if (p->aniso_minor_lod)
					lo = fminf(lo, pmin);
				lo = ldexpf(lo, -p->aniso_finer_levels);
			}
			rlo = fminf(rlo, lo);
			rhi = fmaxf(rhi, hi);
		}
	/* the pixel's and its neighbours' quads (their derivatives counted above) */
	for (int dy = -1; dy <= 1; dy++)
		for (int dx = -1; dx <= 1; dx++) {
			int nx = x + dx, ny = y + dy;
			if (nx < 0 || ny < 0 || nx >= ref->width || ny >= ref->height)
				continue;
			const tb_ref_pixel *q = &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx];
			if (q->recorded && q->draw == px->draw && q->lookups > k &&
			    tb_ref_pixel_lookups(ref, q)[k].unit == l->unit)
				helper_rho(ref, q, nx, ny, k, p, &rlo, &rhi);
		}
	float bias = s->lod_bias + l->bias;
	bias = fmaxf(-p->max_lod_bias, fminf(p->max_lod_bias, bias));
	float prec = ldexpf(1.0f, -p->lod_bits);
	*l0 = fmaxf(s->min_lod, fminf(s->max_lod, log2f(rlo) + bias - prec));
	*l1 = fmaxf(s->min_lod, fminf(s->max_lod, log2f(rhi) + bias + prec));
}

/* Error of a float that carries `bits` accurate bits of its 24 (VK-GL-CTS
 * computeFloatingPointError): one unit in its last accurate place. */
static float float_error(float v, int bits)
{
	int e;
	frexpf(fabsf(v), &e); /* |v| = m 2^e, m in [0.5, 1) */
	return v == 0.0f ? 0.0f : ldexpf(1.0f, e - bits);
}

/* Vertex snapping (raster.h): every vertex moves by up to e = 2^-subpixel
 * bits along x and y, and the barycentrics of a pixel centre inside the
 * snapped triangle are those of a point within e of it (along each axis) in
 * the exact one, so each interpolated attribute, and a coordinate computed
 * from them, may take its value anywhere in that square: off by at most
 * e (|d/dx| + |d/dy|). The gradient is bounded by the largest quad
 * derivatives of the pixel and its recorded neighbours of the same draw
 * (the derivatives change across a pixel, fast near a horizon). An
 * alternative fragment has only its own. */
static void snap_gradient(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y, int k, float g[3])
{
	bool own = px == &ref->pixels[(size_t)y * (size_t)ref->width + (size_t)x];
	const tb_ref_lookup *l = &tb_ref_pixel_lookups(ref, px)[k];
	for (int c = 0; c < 3; c++)
		g[c] = fabsf(l->ddx[c]) + fabsf(l->ddy[c]);
	if (!own)
		return;
	for (int dy = -1; dy <= 1; dy++)
		for (int dx = -1; dx <= 1; dx++) {
			int nx = x + dx, ny = y + dy;
			if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= ref->width || ny >= ref->height)
				continue;
			const tb_ref_pixel *q = &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx];
			const tb_ref_lookup *ql = tb_ref_pixel_lookups(ref, q);
			if (!q->recorded || q->draw != px->draw || q->lookups <= k || ql[k].unit != l->unit)
				continue;
			for (int c = 0; c < 3; c++)
				g[c] = fmaxf(g[c], fabsf(ql[k].ddx[c]) + fabsf(ql[k].ddy[c]));
		}
}

/* The varyings' change per pixel at (x, y) along x and y, forward and
 * backward, from the recorded neighbours of the same draw (the other
 * side's where one is missing, zero where both are). */
static void varying_diffs(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y,
			  float diff[2][2][TB_REF_MAX_VARYINGS])
{
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	bool have[2][2] = { { false } };
	for (int axis = 0; axis < 2; axis++)
		for (int side = 0; side < 2; side++) {
			int nx = x + (axis == 0 ? (side ? 1 : -1) : 0), ny = y + (axis == 1 ? (side ? 1 : -1) : 0);
			if (nx < 0 || ny < 0 || nx >= ref->width || ny >= ref->height)
				continue;
			const tb_ref_pixel *q = &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx];
			if (!q->recorded || q->draw != px->draw)
				continue;
			have[axis][side] = true;
			for (int i = 0; i < d->varyings; i++)
				diff[axis][side][i] = side ? q->var[i] - px->var[i] : px->var[i] - q->var[i];
		}
	for (int axis = 0; axis < 2; axis++)
		for (int side = 0; side < 2; side++)
			if (!have[axis][side]) {
				if (have[axis][!side])
					memcpy(diff[axis][side], diff[axis][!side], sizeof diff[axis][side]);
				else
					memset(diff[axis][side], 0, sizeof diff[axis][side]);
			}
}

/* The record with its varyings moved to the corner (sx, sy) of the square
 * of half-width e around its sample point (sx, sy = 0 or 1: -e or +e). */
static tb_ref_pixel moved_record(const tb_ref_target *ref, const tb_ref_pixel *px,
				 const float diff[2][2][TB_REF_MAX_VARYINGS], float e, int sx, int sy)
{
	tb_ref_pixel moved = *px;
	for (int i = 0; i < ref->draw[px->draw].varyings; i++)
		moved.var[i] += e * ((sx ? 1 : -1) * diff[0][sx][i] + (sy ? 1 : -1) * diff[1][sy][i]);
	return moved;
}

/* How far lookup k's coordinate moves when the sample point moves to the
 * corners of the snapping square (snap_gradient's bound, taken by running
 * the shader: the coordinate need not be linear there, as a sphere map's
 * is not near its rim). An alternative fragment has no neighbours: 0. */
static void snap_probe(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y, int k,
		       const tb_verify_profile *p, float out[3])
{
	out[0] = out[1] = out[2] = 0;
	if (px != &ref->pixels[(size_t)y * (size_t)ref->width + (size_t)x] || !ref->draw[px->draw].varyings)
		return;
	float diff[2][2][TB_REF_MAX_VARYINGS], e = ldexpf(1.0f, -p->subpixel_bits);
	varying_diffs(ref, px, x, y, diff);
	static const float zeros[TB_REF_MAX_LOOKUPS][4];
	float base[TB_REF_MAX_LOOKUPS][3];
	tb_ref_probe_coords(ref, px, x, y, zeros, base);
	for (int corner = 0; corner < 4; corner++) {
		tb_ref_pixel moved = moved_record(ref, px, diff, e, corner & 1, corner >> 1);
		float coords[TB_REF_MAX_LOOKUPS][3];
		tb_ref_probe_coords(ref, &moved, x, y, zeros, coords);
		for (int c = 0; c < 3; c++)
			out[c] = fmaxf(out[c], fabsf(coords[k][c] - base[k][c]));
	}
}

/* The interpolation's own arithmetic (outside the shaders: the
 * specifications' general rule of results accurate to about 1 part in
 * 10^5, tb_verify_profile.interp_accuracy). The perspective-correct
 * weights are sums of terms as large as the triangle's largest 1/w, divided
 * by the pixel's own 1/w: a varying may be off by accuracy x w_ratio x
 * var_range (raster.h), which is nothing on a triangle facing the eye and a
 * good part of a texel at the horizon of a floor clipped at the near plane
 * (w from 0.1 to 80). Each varying moved by its bound, one at a time (the
 * errors add: a first-order sum), gives how far each lookup's coordinate
 * and the shader's output move. `in`: the lookups' colours meanwhile. */
static void interp_slack(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, const tb_verify_profile *p,
			 const float (*in)[4], float dcoord[TB_REF_MAX_LOOKUPS][3], float dout[4])
{
	const tb_ref_target *ref = v->ref;
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	memset(dcoord, 0, TB_REF_MAX_LOOKUPS * sizeof dcoord[0]);
	memset(dout, 0, 4 * sizeof *dout);
	float base[TB_REF_MAX_LOOKUPS][3], out0[4];
	bool probed = false;
	for (int i = 0; i < d->varyings; i++) {
		float delta = p->interp_accuracy * px->w_ratio * px->var_range[i];
		if (!(delta > 1e-9f))
			continue;
		if (!probed) {
			tb_ref_probe(ref, px, x, y, in, base, out0);
			probed = true;
		}
		tb_ref_pixel moved = *px;
		moved.var[i] += delta;
		float coords[TB_REF_MAX_LOOKUPS][3], out[4];
		tb_ref_probe(ref, &moved, x, y, in, coords, out);
		for (int k = 0; k < px->lookups; k++)
			for (int c = 0; c < 3; c++)
				dcoord[k][c] += fabsf(coords[k][c] - base[k][c]);
		for (int c = 0; c < 4; c++)
			dout[c] += fabsf(fmaxf(0, fminf(1, out[c])) - fmaxf(0, fminf(1, out0[c])));
	}
}

/* Where lookup k of the record at (x, y) may have sampled: its LOD interval
 * and, per coordinate, the slack (normalised units) around the recorded
 * coordinate. widen: extra slack in pixel steps (1 when judging a
 * neighbour's record). */
typedef struct lookup_box {
	const tb_ref_lookup *l;
	const tb_ref_texture *tex;
	const tb_sampler_desc *s;
	float l0, l1, tol[3];
	float interp[3]; /* of which the interpolation's arithmetic (interp_slack) */
	bool any_filter;  /* anisotropic with a NEAREST filter: LINEAR's colours are legal too */
} lookup_box;

static bool lookup_box_of(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, int k,
			  const tb_verify_profile *p, float widen, lookup_box *b)
{
	const tb_ref_target *ref = v->ref;
	const tb_ref_lookup *l = &tb_ref_pixel_lookups(ref, px)[k];
	if (px->draw >= TB_REF_MAX_DRAWS || !v->present[px->draw][l->unit])
		return false;
	b->l = l;
	b->tex = &v->tex[px->draw][l->unit];
	b->s = &ref->draw[px->draw].samplers[l->unit];
	/* Under anisotropy the filters are only to be "considered" (Vulkan 1.3,
	 * "Texel Anisotropic Filtering"): the taps may be bilinear whatever the
	 * sampler's NEAREST says (SwiftShader's anisotropic path always takes
	 * bilinear quads), so LINEAR's colours are legal beside NEAREST's. */
	b->any_filter = b->s->max_anisotropy > 1 &&
			(b->s->min_filter == TB_FILTER_NEAREST || b->s->mag_filter == TB_FILTER_NEAREST);
	int w, h;
	tb_ref_lookup_size(ref, px, k, &w, &h);
	lod_interval(ref, px, x, y, k, p, &b->l0, &b->l1);
	/* Coordinate slack (VK-GL-CTS computeNonNormalizedCoordBounds): the
	 * float error of the interpolated coordinate, the sub-texel precision,
	 * the anisotropic footprint along the major axis, and any extra pixel
	 * steps. The anisotropic filter itself is implementation-defined
	 * (Vulkan lets it replace even magnification): its taps lie within
	 * half a pixel's derivatives along each axis (strict), or within a
	 * whole pixel's and one level-0 texel more (relaxed), as elliptical
	 * (EWA) filters with a unit-radius minimum take (see lod_interval). */
	float step = ldexpf(1.0f, -p->subtexel_bits);
	float foot = widen + (b->s->max_anisotropy > 1 ? p->aniso_footprint : 0.0f);
	float aniso_texels = b->s->max_anisotropy > 1 ? p->aniso_extra_texels : 0;
	float grad[3], dcoord[TB_REF_MAX_LOOKUPS][3], dout[4], probed[3];
	snap_gradient(ref, px, x, y, k, grad);
	snap_probe(ref, px, x, y, k, p, probed);
	static const float zeros[TB_REF_MAX_LOOKUPS][4];
	interp_slack(v, px, x, y, p, zeros, dcoord, dout);
	float snap = ldexpf(1.0f, -p->subpixel_bits);
	for (int c = 0; c < 3; c++) {
		float size = c == 0 ? (float)w : (float)h;
		b->interp[c] = dcoord[k][c];
		b->tol[c] = (step + aniso_texels) / size + float_error(l->coord[c], p->coord_bits) +
			    foot * (fabsf(l->ddx[c]) + fabsf(l->ddy[c])) + fmaxf(snap * grad[c], probed[c]) +
			    b->interp[c];
	}
	return true;
}

/* Colour range of lookup k of the record at (x, y), channel by channel. */
/* Dependent lookups: lookup k's coordinate may follow the colours of the
 * lookups before it. Its slack grows by how far the coordinate moves when
 * those take the corners of their ranges (a coordinate monotonic in each
 * colour channel takes its extremes there, as parallax offsets and
 * perturbed reflections over a small range do). Only the channels the
 * coordinate depends on count (each free channel moved alone to the top of
 * its range: the coordinate moves or it does not); every corner of those
 * up to MAX_PROBE_CHANNELS, beyond that the sum of each channel's own
 * move (first order: exact for a coordinate affine in them, as a parallax
 * offset is in the height). */
#define MAX_PROBE_CHANNELS 8

static void dependent_slack(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, int k, float lo[][4],
			    float hi[][4], float extra[3])
{
	extra[0] = extra[1] = extra[2] = 0;
	int free_j[TB_REF_MAX_LOOKUPS * 4], free_c[TB_REF_MAX_LOOKUPS * 4], nfree = 0;
	const float *rec = tb_ref_pixel_lookups(v->ref, px)[k].coord;
	float sum[3] = { 0, 0, 0 };
	/* the coordinates with every earlier lookup at the bottom of its range */
	float at_lo[TB_REF_MAX_LOOKUPS][4] = { { 0 } }, base[TB_REF_MAX_LOOKUPS][3];
	for (int i = 0; i < k; i++)
		memcpy(at_lo[i], lo[i], sizeof at_lo[i]);
	tb_ref_probe_coords(v->ref, px, x, y, (const float(*)[4])at_lo, base);
	for (int j = 0; j < k; j++)
		for (int c = 0; c < 4; c++) {
			if (lo[j][c] == hi[j][c])
				continue;
			float in[TB_REF_MAX_LOOKUPS][4], coords[TB_REF_MAX_LOOKUPS][3];
			memcpy(in, at_lo, sizeof in);
			in[j][c] = hi[j][c];
			tb_ref_probe_coords(v->ref, px, x, y, (const float(*)[4])in, coords);
			bool moves = false;
			for (int e = 0; e < 3; e++) {
				float d = fabsf(coords[k][e] - base[k][e]);
				moves |= d > 0;
				sum[e] += d;
			}
			if (moves) {
				free_j[nfree] = j;
				free_c[nfree++] = c;
			}
		}
	if (nfree > MAX_PROBE_CHANNELS) {
		for (int e = 0; e < 3; e++)
			extra[e] = fabsf(base[k][e] - rec[e]) + sum[e];
		return;
	}
	for (int corner = 0; corner < (1 << nfree); corner++) {
		float in[TB_REF_MAX_LOOKUPS][4], coords[TB_REF_MAX_LOOKUPS][3];
		memcpy(in, at_lo, sizeof in);
		for (int f = 0; f < nfree; f++)
			if ((corner >> f) & 1)
				in[free_j[f]][free_c[f]] = hi[free_j[f]][free_c[f]];
		tb_ref_probe_coords(v->ref, px, x, y, (const float(*)[4])in, coords);
		for (int c = 0; c < 3; c++)
			extra[c] = fmaxf(extra[c], fabsf(coords[k][c] - rec[c]));
	}
}

static bool lookup_range(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, int k,
			 const tb_verify_profile *p, float widen, float lo[][4], float hi[][4])
{
	lookup_box b;
	if (!lookup_box_of(v, px, x, y, k, p, widen, &b))
		return false;
	if (k > 0) {
		float extra[3];
		dependent_slack(v, px, x, y, k, lo, hi, extra);
		for (int c = 0; c < 3; c++)
			b.tol[c] += extra[c];
	}
	lo += k;
	hi += k;
	tb_sampler_desc linear = *b.s;
	linear.min_filter = linear.mag_filter = TB_FILTER_LINEAR;
	for (int pass = 0; pass < (b.any_filter ? 2 : 1); pass++) {
		const tb_sampler_desc *s = pass ? &linear : b.s;
		float plo[4], phi[4];
		const float *c = b.l->coord;
		if (b.l->cube)
			tb_ref_lookup_range_cube(b.tex, s, c, fmaxf(b.tol[0], fmaxf(b.tol[1], b.tol[2])), b.l0, b.l1, plo,
						 phi);
		else
			tb_ref_lookup_range(b.tex, s, c[0] - b.tol[0], c[0] + b.tol[0], c[1] - b.tol[1], c[1] + b.tol[1],
					    b.l0, b.l1, plo, phi);
		for (int ch = 0; ch < 4; ch++) {
			lo[0][ch] = pass ? fminf(lo[0][ch], plo[ch]) : plo[ch];
			hi[0][ch] = pass ? fmaxf(hi[0][ch], phi[ch]) : phi[ch];
		}
	}
	return true;
}

/* The fragment shader of the record at (x, y) as a function of its one
 * lookup's colour: affine (out = a + m c) when probing says so. */
static bool shader_affine(const tb_ref_target *ref, const tb_ref_pixel *px, int x, int y, float a[4],
			  float m[4][4])
{
	float in[TB_REF_MAX_LOOKUPS][4] = { { 0 } }, out[4];
	tb_ref_shade_record(ref, px, x, y, (const float(*)[4])in, a);
	for (int j = 0; j < 4; j++) {
		memset(in, 0, sizeof in);
		in[0][j] = 1;
		tb_ref_shade_record(ref, px, x, y, (const float(*)[4])in, out);
		for (int i = 0; i < 4; i++)
			m[i][j] = out[i] - a[i];
	}
	static const float probes[][4] = { { 0.3f, 0.65f, 0.9f, 0.2f }, { 0.85f, 0.1f, 0.45f, 0.7f },
					   { 0.5f, 0.5f, 0.5f, 0.5f }, { 0.5f, 0.5f, 1.0f, 1.0f }, { 1, 1, 1, 1 } };
	for (size_t n = 0; n < sizeof probes / sizeof probes[0]; n++) {
		memcpy(in[0], probes[n], sizeof probes[n]);
		tb_ref_shade_record(ref, px, x, y, (const float(*)[4])in, out);
		for (int i = 0; i < 4; i++) {
			float e = a[i];
			for (int j = 0; j < 4; j++)
				e += m[i][j] * probes[n][j];
			if (!(fabsf(e - out[i]) <= 1e-5f))
				return false;
		}
	}
	return true;
}

/* Vertex snapping moves the point whose varyings a pixel is shaded with by
 * up to e = 2^-subpixel bits along x and y (snap_gradient): what the shader
 * makes of its varyings directly (Gouraud colours, lighting vectors) may
 * differ by as much as the shading at the corners of that square differs
 * from the centre's, the lookups' colours held at `in`. The varyings there
 * are extrapolated from the recorded neighbours of the same draw (each
 * side's own difference; the other side's where one is missing). */
static void varying_slack(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, const tb_verify_profile *p,
			  const float (*in)[4], float slack[4])
{
	const tb_ref_target *ref = v->ref;
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	memset(slack, 0, 4 * sizeof *slack);
	if (d->varyings == 0)
		return;
	float diff[2][2][TB_REF_MAX_VARYINGS];
	varying_diffs(ref, px, x, y, diff);
	float dcoord[TB_REF_MAX_LOOKUPS][3], dout[4];
	interp_slack(v, px, x, y, p, in, dcoord, dout);
	float e = ldexpf(1.0f, -p->subpixel_bits), centre[4];
	tb_ref_shade_record(ref, px, x, y, in, centre);
	for (int sy = 0; sy < 2; sy++)
		for (int sx = 0; sx < 2; sx++) {
			tb_ref_pixel moved = moved_record(ref, px, diff, e, sx, sy);
			float out[4];
			tb_ref_shade_record(ref, &moved, x, y, in, out);
			for (int c = 0; c < 4; c++)
				slack[c] = fmaxf(slack[c], fabsf(fmaxf(0, fminf(1, out[c])) - fmaxf(0, fminf(1, centre[c]))));
		}
	for (int c = 0; c < 4; c++)
		slack[c] += dout[c];
}

/* One set of filter weights for all channels: 1 allowed, 0 not, -1 this
 * method cannot decide (the caller uses the box). */
static int record_allows_exact(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, const uint8_t rendered[4],
			       const tb_verify_profile *p, float thr, const float vslack[4])
{
	const tb_ref_target *ref = v->ref;
	lookup_box b;
	tb_ref_accept acc;
	/* a shader with an interval twin is not affine, its technique says */
	if (ref->draw[px->draw].fs_interval || !lookup_box_of(v, px, x, y, 0, p, 0, &b) ||
	    !shader_affine(ref, px, x, y, acc.a, acc.m))
		return -1;
	/* Vulkan 1.3, "Texel Anisotropic Filtering": "The particular scheme for
	 * anisotropic texture filtering is implementation-dependent.
	 * Implementations should consider the magFilter, minFilter and
	 * mipmapMode": should, not must, so under anisotropy a NEAREST filter
	 * may average its taps too (SwiftShader does, measured: a level-5
	 * checker blended 0.18 under min=nearest, aniso=2). One set of weights
	 * over texel values cannot say that; the box of the footprint's range
	 * can (record_allows). */
	const tb_sampler_desc *asked = &ref->draw[px->draw].samplers[b.l->unit];
	if (asked->max_anisotropy > 1 && (asked->min_filter == TB_FILTER_NEAREST ||
					  asked->mag_filter == TB_FILTER_NEAREST || asked->mip_filter == TB_MIP_NEAREST))
		return -1;
	/* anisotropic taps are the implementation's: level ranges, one blend */
	acc.boxes = b.s->max_anisotropy > 1;
	/* the shader's output is clamped to [0, 1] before it is stored */
	for (int c = 0; c < 4; c++) {
		float r = rendered[c] / 255.0f;
		float t = thr + vslack[c];
		acc.lo[c] = r - t <= 0.0f ? -INFINITY : r - t;
		acc.hi[c] = r + t >= 1.0f ? INFINITY : r + t;
	}
	acc.tol = thr * 0.25f;
	const float *c = b.l->coord;
	float dir_tol = fmaxf(b.tol[0], fmaxf(b.tol[1], b.tol[2]));
	for (int pass = 0; pass < 2; pass++) {
		int r = b.l->cube ? tb_ref_lookup_allows_cube(b.tex, b.s, c, dir_tol, b.l0, b.l1, &acc)
				  : tb_ref_lookup_allows(b.tex, b.s, c[0] - b.tol[0], c[0] + b.tol[0], c[1] - b.tol[1],
							 c[1] + b.tol[1], b.l0, b.l1, &acc);
		if (r >= 0 || acc.boxes)
			return r;
		acc.boxes = true; /* too many candidates: level ranges, one blend weight */
	}
	return -1;
}

#define MAX_FREE_CHANNELS 12
/* Interval evaluations one pixel may take while splitting its boxes. */
#define INTERVAL_BUDGET 256

/* Shading judged with the shader's interval twin: the outputs over the
 * lookups' boxes enclose every legal result, so a rendered colour outside
 * them (plus the threshold) fails. Inside, the boxes are halved along their
 * widest channel while the budget lasts, and the colour must lie in the
 * enclosure of some piece: sound (a piece holds every legal input), and
 * sharper the smaller the pieces (less of interval arithmetic's excess). */
static bool interval_allows(const tb_ref_draw_desc *d, const tb_ref_pixel *px, float lo[][4], float hi[][4],
			    const uint8_t rendered[4], const float thr[4], int *budget)
{
	tb_ival in[TB_REF_MAX_LOOKUPS][4], out[4];
	for (int k = 0; k < px->lookups; k++)
		for (int c = 0; c < 4; c++)
			in[k][c] = tb_iv2(lo[k][c], hi[k][c]);
	d->fs_interval(d->uniforms, px->var, (const tb_ival(*)[4])in, out);
	(*budget)--;
	for (int c = 0; c < 4; c++)
		if (!tb_iv_contains(tb_iv_clamp01(out[c]), rendered[c] / 255.0f, thr[c]))
			return false;
	int wk = -1, wc = 0;
	float widest = 1.0f / 512; /* narrower than this: the enclosure is as good as it gets */
	for (int k = 0; k < px->lookups; k++)
		for (int c = 0; c < 4; c++)
			if (hi[k][c] - lo[k][c] > widest) {
				widest = hi[k][c] - lo[k][c];
				wk = k;
				wc = c;
			}
	if (wk < 0 || *budget < 2)
		return true;
	float save_lo = lo[wk][wc], save_hi = hi[wk][wc], mid = 0.5f * (save_lo + save_hi);
	hi[wk][wc] = mid;
	bool ok = interval_allows(d, px, lo, hi, rendered, thr, budget);
	hi[wk][wc] = save_hi;
	if (!ok) {
		lo[wk][wc] = mid;
		ok = interval_allows(d, px, lo, hi, rendered, thr, budget);
		lo[wk][wc] = save_lo;
	}
	return ok;
}

/* Does the fragment shader of the record at (x, y), fed with any colours its
 * lookups may return, give the rendered pixel? *boxed: the per-channel box
 * decided. */
static bool record_allows(const verify_ctx *v, const tb_ref_pixel *px, int x, int y, const uint8_t rendered[4],
			  const tb_verify_profile *p, float widen, bool *boxed)
{
	const tb_ref_target *ref = v->ref;
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	bool linear = false;
	for (int k = 0; k < px->lookups; k++)
		linear |= sampler_is_linear(&d->samplers[tb_ref_pixel_lookups(ref, px)[k].unit]);
	float thr = ldexpf(1.0f, -(p->color_bits - (linear ? 1 : 0)));
	float vslack[4], thrc[4];
	if (px->lookups == 1 && widen == 0) {
		static const float grey[TB_REF_MAX_LOOKUPS][4] = { { 0.5f, 0.5f, 0.5f, 0.5f } };
		varying_slack(v, px, x, y, p, grey, vslack);
		int r = record_allows_exact(v, px, x, y, rendered, p, thr, vslack);
		if (r >= 0)
			return r == 1;
	}
	*boxed = true;
	float lo[TB_REF_MAX_LOOKUPS][4], hi[TB_REF_MAX_LOOKUPS][4], mid[TB_REF_MAX_LOOKUPS][4] = { { 0 } };
	for (int k = 0; k < px->lookups; k++)
		if (!lookup_range(v, px, x, y, k, p, widen, lo, hi))
			return false;
	for (int k = 0; k < px->lookups; k++)
		for (int c = 0; c < 4; c++)
			mid[k][c] = 0.5f * (lo[k][c] + hi[k][c]);
	varying_slack(v, px, x, y, p, (const float(*)[4])mid, vslack);
	for (int c = 0; c < 4; c++)
		thrc[c] = thr + vslack[c];
	if (d->fs_interval) {
		int budget = INTERVAL_BUDGET;
		return interval_allows(d, px, lo, hi, rendered, thrc, &budget);
	}
	/* Every corner of the box of lookup colours, channel by channel: the
	 * shader may mix channels (DECAL blends by the texture's alpha), and a
	 * function monotonic in each input takes its extremes at corners. */
	int free_k[TB_REF_MAX_LOOKUPS * 4], free_c[TB_REF_MAX_LOOKUPS * 4], nfree = 0;
	for (int k = 0; k < px->lookups; k++)
		for (int c = 0; c < 4; c++)
			if (lo[k][c] != hi[k][c]) {
				free_k[nfree] = k;
				free_c[nfree++] = c;
			}
	/* 2^nfree shader runs: past MAX_FREE_CHANNELS this method cannot judge
	 * the pixel, which then fails (loudly, never a silent pass). */
	if (nfree > MAX_FREE_CHANNELS)
		return false;
	float olo[4] = { INFINITY, INFINITY, INFINITY, INFINITY }, ohi[4] = { -INFINITY, -INFINITY, -INFINITY, -INFINITY };
	for (int corner = 0; corner < (1 << nfree); corner++) {
		float in[TB_REF_MAX_LOOKUPS][4], out[4];
		memcpy(in, lo, sizeof in);
		for (int f = 0; f < nfree; f++)
			if ((corner >> f) & 1)
				in[free_k[f]][free_c[f]] = hi[free_k[f]][free_c[f]];
		tb_ref_shade_record(ref, px, x, y, (const float(*)[4])in, out);
		for (int c = 0; c < 4; c++) {
			float val = fmaxf(0, fminf(1, out[c]));
			olo[c] = fminf(olo[c], val);
			ohi[c] = fmaxf(ohi[c], val);
		}
	}
	return within_each(olo, ohi, rendered, thrc);
}

/* The rule that accepted a pixel (explain), or RULE_NONE. */
typedef enum {
	RULE_NONE = 0,
	RULE_OWN,       /* the fragment the reference drew there */
	RULE_ALT,       /* another fragment whose edge passes within the tolerance */
	RULE_CLEAR,     /* uncovered in the reference, the clear colour */
	RULE_EDGE_CLEAR, /* coverage uncertain: left uncovered */
	RULE_EDGE_NEIGHBOUR, /* coverage uncertain: a neighbour's fragment */
} rule;

static const char *const rule_names[] = {
	[RULE_NONE] = "no rule", [RULE_OWN] = "its own fragment's lookups",
	[RULE_ALT] = "another fragment whose edge passes within the sub-pixel tolerance",
	[RULE_CLEAR] = "the clear colour (uncovered)",
	[RULE_EDGE_CLEAR] = "the clear colour (coverage uncertain at the sub-pixel tolerance)",
	[RULE_EDGE_NEIGHBOUR] = "a neighbour's fragment (coverage uncertain at the sub-pixel tolerance)",
};

static rule pixel_rule(const verify_ctx *v, int x, int y, const uint8_t rendered[4], const tb_verify_profile *p,
		       bool *boxed)
{
	const tb_ref_target *ref = v->ref;
	size_t idx = (size_t)y * (size_t)ref->width + (size_t)x;
	const tb_ref_pixel *px = &ref->pixels[idx];
	int level = tb_ref_cover_level(p->subpixel_bits);
	if (px->covered && record_allows(v, px, x, y, rendered, p, 0, boxed))
		return RULE_OWN;
	/* Inside a mesh or where surfaces overlap: every fragment whose
	 * triangle's edge passes within the device's coverage tolerance of the
	 * centre could have won the pixel (tb_ref_pixel_alt). */
	for (const tb_ref_alt *a = tb_ref_pixel_alt(ref, idx, NULL); a; a = tb_ref_pixel_alt(ref, idx, a))
		if (a->level <= level && record_allows(v, &a->rec, x, y, rendered, p, 0, boxed))
			return RULE_ALT;
	float thr = ldexpf(1.0f, -p->color_bits);
	if (!px->covered && within(ref->clear, ref->clear, rendered, thr))
		return RULE_CLEAR;
	/* Only where an edge passes within the sub-pixel tolerance of the
	 * centre may either rasterizer own the pixel. */
	if (!(ref->uncertain[idx] & ((2u << level) - 1)))
		return RULE_NONE;
	if (within(ref->clear, ref->clear, rendered, thr))
		return RULE_EDGE_CLEAR;
	for (int dy = -1; dy <= 1; dy++)
		for (int dx = -1; dx <= 1; dx++) {
			int nx = x + dx, ny = y + dy;
			if ((dx || dy) && nx >= 0 && ny >= 0 && nx < ref->width && ny < ref->height &&
			    ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx].covered &&
			    record_allows(v, &ref->pixels[(size_t)ny * (size_t)ref->width + (size_t)nx], nx, ny, rendered, p,
					  1, boxed))
				return RULE_EDGE_NEIGHBOUR;
		}
	return RULE_NONE;
}

static bool pixel_ok(const verify_ctx *v, int x, int y, const uint8_t rendered[4], const tb_verify_profile *p,
		     bool *boxed)
{
	return pixel_rule(v, x, y, rendered, p, boxed) != RULE_NONE;
}

static int needed_allowance(const verify_ctx *v, int x, int y, const uint8_t rendered[4],
			    const tb_verify_profile *strict, const tb_verify_profile *relaxed);

/* What the verifier knew about one record: each lookup's coordinate and
 * slack (with its parts), its LOD interval, the colours the rules allow;
 * then whether the shader, fed with them, gives the rendered colour. */
static void explain_record(FILE *f, const verify_ctx *v, const tb_ref_pixel *px, int x, int y,
			   const uint8_t rendered[4], const tb_verify_profile *p, float widen)
{
	const tb_ref_target *ref = v->ref;
	const tb_ref_draw_desc *d = &ref->draw[px->draw];
	float lo[TB_REF_MAX_LOOKUPS][4], hi[TB_REF_MAX_LOOKUPS][4];
	fprintf(f, "      draw %d, %d lookup(s), shader %s\n", px->draw, px->lookups,
		d->fs_interval ? "judged by its interval twin" : "judged at the corners of the lookups' colour boxes");
	fprintf(f, "      its triangle: barycentrics change %.3f per pixel along x, %.3f along y; sum of |barycentrics| "
		"%.3f here; w ratio %.1f\n", px->bary_dx, px->bary_dy, px->extrap, px->w_ratio);
	for (int k = 0; k < px->lookups; k++) {
		const tb_ref_lookup *l = &tb_ref_pixel_lookups(ref, px)[k];
		lookup_box b;
		if (!lookup_box_of(v, px, x, y, k, p, widen, &b)) {
			fprintf(f, "      lookup %d: unit %d has no texture\n", k, l->unit);
			continue;
		}
		int w, h;
		tb_ref_lookup_size(ref, px, k, &w, &h);
		float grad[3];
		snap_gradient(ref, px, x, y, k, grad);
		fprintf(f, "      lookup %d: unit %d %s %dx%d, coord (%.6f, %.6f, %.6f)\n", k, l->unit,
			l->cube ? "cube" : "2D", w, h, l->coord[0], l->coord[1], l->coord[2]);
		fprintf(f, "        ddx (%.6f, %.6f, %.6f) ddy (%.6f, %.6f, %.6f), shader bias %.3f\n", l->ddx[0],
			l->ddx[1], l->ddx[2], l->ddy[0], l->ddy[1], l->ddy[2], l->bias);
		for (int c = 0; c < (l->cube ? 3 : 2); c++) {
			float size = c == 0 ? (float)w : (float)h;
			fprintf(f, "        slack %c +-%.6f: sub-texel %.6f, float %.6f, sub-pixel snap %.6f (gradient %.5f), "
				"interpolation %.6f (w ratio %.1f)", "str"[c], b.tol[c], ldexpf(1.0f, -p->subtexel_bits) / size,
				float_error(l->coord[c], p->coord_bits), ldexpf(1.0f, -p->subpixel_bits) * grad[c],
				grad[c], b.interp[c], px->w_ratio);
			if (widen > 0 || b.s->max_anisotropy > 1)
				fprintf(f, ", footprint %.6f", b.tol[c] - ldexpf(1.0f, -p->subtexel_bits) / size -
								   float_error(l->coord[c], p->coord_bits) -
								   ldexpf(1.0f, -p->subpixel_bits) * grad[c] - b.interp[c]);
			fprintf(f, "\n");
		}
		int top = b.s->mip_filter == TB_MIP_NONE ? 0 : b.tex->levels - 1;
		int lv0 = b.l0 <= 0 ? 0 : (int)floorf(b.l0), lv1 = b.l1 <= 0 ? 0 : (int)ceilf(b.l1);
		fprintf(f, "        lambda [%.4f, %.4f]: levels %d..%d of %d (min %s, mag %s, mip %s, aniso %g)\n", b.l0,
			b.l1, lv0 < top ? lv0 : top, lv1 < top ? lv1 : top, b.tex->levels,
			b.s->min_filter == TB_FILTER_LINEAR ? "linear" : "nearest",
			b.s->mag_filter == TB_FILTER_LINEAR ? "linear" : "nearest",
			b.s->mip_filter == TB_MIP_LINEAR ? "linear" : b.s->mip_filter == TB_MIP_NEAREST ? "nearest" : "none",
			(double)b.s->max_anisotropy);
		lookup_range(v, px, x, y, k, p, widen, lo, hi);
		if (k > 0) {
			float extra[3];
			dependent_slack(v, px, x, y, k, lo, hi, extra);
			fprintf(f, "        dependent slack (the earlier lookups' colour ranges) %.6f, %.6f, %.6f\n", extra[0],
				extra[1], extra[2]);
		}
		fprintf(f, "        colours allowed: R %.1f..%.1f G %.1f..%.1f B %.1f..%.1f A %.1f..%.1f (of 255)\n",
			lo[k][0] * 255, hi[k][0] * 255, lo[k][1] * 255, hi[k][1] * 255, lo[k][2] * 255, hi[k][2] * 255,
			lo[k][3] * 255, hi[k][3] * 255);
	}
	bool boxed = false;
	bool ok = record_allows(v, px, x, y, rendered, p, widen, &boxed);
	fprintf(f, "      -> %s (%s)\n", ok ? "allowed" : "refused",
		boxed ? "channel-by-channel box of the lookups' colours" : "one set of filter weights for all channels");
}

void tb_verify_explain(FILE *f, const tb_ref_target *ref, const uint8_t *ref_rgba8, const uint8_t *rendered,
		       const tb_verify_profile *strict, const tb_verify_profile *relaxed, int x, int y)
{
	if (x < 0 || y < 0 || x >= ref->width || y >= ref->height) {
		fprintf(f, "explain: pixel (%d,%d) is outside the %dx%d image\n", x, y, ref->width, ref->height);
		return;
	}
	verify_ctx *v = ctx_create(ref);
	if (!v) {
		fprintf(f, "explain: out of memory\n");
		return;
	}
	size_t idx = (size_t)y * (size_t)ref->width + (size_t)x;
	const uint8_t *r = &rendered[idx * 4], *e = &ref_rgba8[idx * 4];
	const tb_ref_pixel *px = &ref->pixels[idx];
	fprintf(f, "pixel (%d,%d) (row 0 at the bottom, as read back): rendered %d,%d,%d,%d, reference %d,%d,%d,%d\n",
		x, y, r[0], r[1], r[2], r[3], e[0], e[1], e[2], e[3]);
	fprintf(f, "  covered %s by draw %d; coverage uncertain at sub-pixel bits:", px->covered ? "yes" : "no", px->draw);
	bool any = false;
	for (int k = 0; k < TB_REF_COVER_LEVELS; k++)
		if (ref->uncertain[idx] & (1u << k)) {
			fprintf(f, " %d (edge within %.4f px)", TB_REF_SUBPIXEL_MAX - k, tb_ref_cover_radius(k));
			any = true;
		}
	fprintf(f, "%s\n", any ? "" : " none (every edge farther than the widest tolerance)");
	int alts = 0;
	for (const tb_ref_alt *a = tb_ref_pixel_alt(ref, idx, NULL); a; a = tb_ref_pixel_alt(ref, idx, a))
		alts++;
	fprintf(f, "  alternative fragments: %d\n", alts);
	float fast = ldexpf(1.0f, -strict->color_bits);
	bool fast_ok = true;
	for (int c = 0; c < 4; c++)
		fast_ok &= fabsf((float)r[c] - (float)e[c]) / 255.0f <= fast;
	fprintf(f, "  fast path (every channel within %.2f of the reference): %s\n", fast * 255, fast_ok ? "yes" : "no");
	const tb_verify_profile *profiles[2] = { strict, relaxed };
	for (int i = 0; i < 2; i++) {
		const tb_verify_profile *p = profiles[i];
		fprintf(f, "  profile %s: sub-pixel %d bits, sub-texel %d, coordinate float %d, LOD %d, colour 2^-%d, "
			"rho %s, aniso footprint %.2f px + %.1f texel%s%s\n", p->name, p->subpixel_bits, p->subtexel_bits,
			p->coord_bits, p->lod_bits, p->color_bits, p->vulkan_rho ? "up to sqrt(2) x sum (Vulkan)" : "GL",
			(double)p->aniso_footprint, (double)p->aniso_extra_texels,
			p->aniso_minor_lod ? ", minor-axis anisotropic LOD" : "",
			p->aniso_finer_levels ? ", one finer anisotropic level" : "");
		if (px->covered) {
			fprintf(f, "    own fragment:\n");
			explain_record(f, v, px, x, y, r, p, 0);
		}
		int level = tb_ref_cover_level(p->subpixel_bits), n = 0;
		for (const tb_ref_alt *a = tb_ref_pixel_alt(ref, idx, NULL); a; a = tb_ref_pixel_alt(ref, idx, a), n++) {
			fprintf(f, "    alternative %d (an edge within the tolerance of %d sub-pixel bits%s):\n", n,
				TB_REF_SUBPIXEL_MAX - a->level, a->level <= level ? "" : "; not this profile's");
			if (a->level <= level)
				explain_record(f, v, &a->rec, x, y, r, p, 0);
		}
		bool boxed = false;
		rule ru = pixel_rule(v, x, y, r, p, &boxed);
		if (i == 1 && ru) {
			bool strict_ok = pixel_rule(v, x, y, r, strict, &boxed) != RULE_NONE;
			if (!strict_ok)
				fprintf(f, "    needs the allowance: %s\n",
					tb_verify_allowance_name(needed_allowance(v, x, y, r, strict, relaxed)));
		}
		fprintf(f, "    verdict under %s: %s%s%s\n", p->name, ru ? "accepted by " : "refused",
			ru ? rule_names[ru] : "", ru || !(ref->uncertain[idx] & ((2u << level) - 1)) ? "" :
			" (neither the clear colour nor a neighbour's fragment fits)");
	}
	ctx_destroy(v);
}

/* The first allowance that alone lets a warned pixel pass, or
 * TB_VERIFY_ALLOWANCES when it needs several. */
static int needed_allowance(const verify_ctx *v, int x, int y, const uint8_t rendered[4],
			    const tb_verify_profile *strict, const tb_verify_profile *relaxed)
{
	for (int a = 0; a < TB_VERIFY_ALLOWANCES; a++) {
		if (!(relaxed->allowances & (1u << a)))
			continue;
		tb_verify_profile p = *strict;
		allowances[a].apply(&p);
		bool boxed = false;
		if (memcmp(&p, strict, sizeof p) && pixel_ok(v, x, y, rendered, &p, &boxed))
			return a;
	}
	return TB_VERIFY_ALLOWANCES;
}

typedef struct band {
	const tb_ref_target *ref;
	const verify_ctx *ctx;
	const uint8_t *ref_rgba8, *rendered;
	const tb_verify_profile *strict, *relaxed;
	uint8_t *mask;
	int first, step; /* rows first, first + step, ... */
	int attribute;   /* warned pixels of this band to attribute to an allowance */
	tb_verify_result counts;
} band;

static void verify_band(band *b)
{
	const tb_ref_target *ref = b->ref;
	float fast = ldexpf(1.0f, -b->strict->color_bits);
	for (int y = b->first; y < ref->height; y += b->step)
		for (int x = 0; x < ref->width; x++) {
			size_t i = ((size_t)y * (size_t)ref->width + (size_t)x) * 4;
			const uint8_t *r = &b->rendered[i];
			bool pass = true;
			for (int c = 0; c < 4; c++)
				if (fabsf((float)r[c] - (float)b->ref_rgba8[i + c]) / 255.0f > fast)
					pass = false;
			uint8_t colour[4] = { 0, 0, 0, 255 };
			bool boxed = false;
			if (pass) {
				b->counts.fast_path_pixels++;
			} else if (pixel_ok(b->ctx, x, y, r, b->strict, &boxed)) {
				/* strict lookup pass */
			} else if (pixel_ok(b->ctx, x, y, r, b->relaxed, &boxed)) {
				b->counts.warned_pixels++;
				if (b->counts.warned_pixels <= b->attribute)
					b->counts.allowance_pixels[needed_allowance(b->ctx, x, y, r, b->strict, b->relaxed)]++;
				colour[0] = colour[1] = 255;
			} else {
				b->counts.failed_pixels++;
				colour[0] = 255;
			}
			b->counts.box_pixels += boxed;
			if (b->mask)
				memcpy(&b->mask[i], colour, 4);
		}
}

/* Pixels are independent: interleaved rows (the hard ones cluster near
 * horizons) run on every core. */
typedef struct bands {
	band b[TB_PARALLEL_MAX_BANDS];
} bands;

static void run_band(void *ctx, int k, int n)
{
	band *b = &((bands *)ctx)->b[k];
	b->first = k;
	b->step = n;
	b->attribute = (TB_VERIFY_ATTRIBUTED + n - 1 - k) / n; /* the bands' shares add up to the cap */
	verify_band(b);
}

void tb_verify(const tb_ref_target *ref, const uint8_t *ref_rgba8, const uint8_t *rendered,
	       const tb_verify_profile *strict, const tb_verify_profile *relaxed, uint8_t *mask,
	       tb_verify_result *out)
{
	memset(out, 0, sizeof *out);
	out->total_pixels = ref->width * ref->height;
	verify_ctx *ctx = ctx_create(ref);
	if (!ctx) {
		out->status = TB_STATUS_INTERNAL_ERROR; /* never a device failure */
		out->profile = "out of memory";
		return;
	}
	bands all;
	for (int k = 0; k < TB_PARALLEL_MAX_BANDS; k++)
		all.b[k] = (band){ .ref = ref, .ctx = ctx, .ref_rgba8 = ref_rgba8, .rendered = rendered,
				   .strict = strict, .relaxed = relaxed, .mask = mask };
	int n = tb_parallel_bands(ref->height, run_band, &all);
	for (int k = 0; k < n; k++) {
		out->fast_path_pixels += all.b[k].counts.fast_path_pixels;
		out->warned_pixels += all.b[k].counts.warned_pixels;
		out->failed_pixels += all.b[k].counts.failed_pixels;
		out->box_pixels += all.b[k].counts.box_pixels;
		for (int a = 0; a <= TB_VERIFY_ALLOWANCES; a++)
			out->allowance_pixels[a] += all.b[k].counts.allowance_pixels[a];
	}
	ctx_destroy(ctx);
	if (out->failed_pixels) {
		out->status = TB_STATUS_FAIL;
		out->profile = relaxed->name;
	} else if (out->warned_pixels) {
		out->status = TB_STATUS_QUALITY_WARNING;
		out->profile = relaxed->name;
	} else {
		out->status = TB_STATUS_PASS;
		out->profile = strict->name;
	}
}

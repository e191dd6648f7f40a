/* quality.c - PSNR, SSIM and LDR-FLIP between two RGBA8 images, and FLIP's
 * heat map (see quality.h).
 *
 * SSIM follows Wang et al. 2004 with scikit-image's choices (Gaussian
 * window, population covariances, the border where the window does not fit
 * left out), so tests/ssim_skimage.sh can hold it to scikit-image.
 *
 * LDR-FLIP follows the HPG 2020 paper and the constants of NVIDIA's
 * reference implementation (github.com/NVlabs/flip). Two pipelines:
 *   colour: sRGB -> linear RGB -> XYZ -> YCxCz; each opponent channel
 *     filtered with its contrast sensitivity function (a sum of up to two
 *     Gaussians); back to linear RGB, clamped to [0, 1]; CIELAB with the
 *     Hunt adjustment; HyAB distance ^ qc, remapped to [0, 1] so that pc of
 *     the largest distance (green to blue) maps to pt;
 *   features: edges and points (first and second Gaussian derivatives) of
 *     the achromatic channel; the larger of the edge and point differences,
 *     scaled by 1/sqrt(2), ^ qf;
 * combined per pixel as colour ^ (1 - features).
 * Every filter is separable (the blue-yellow one as a weighted sum of two
 * separable Gaussians), correlates, and replicates the border, as the
 * reference implementation's filters do. Work is in float, as there.
 *
 * SSIM and FLIP spread their rows over the machine's cores
 * (bench/ref/parallel.h), one tb_parallel_bands call per stage: a stage
 * that reads neighbouring rows (a vertical filter) starts only once the
 * stage before has finished every row. Each value is computed by the same
 * arithmetic, in the same order, as on one thread, and the sums over the
 * image (FLIP's mean, SSIM's mean over the windows) are taken on one
 * thread, pixel by pixel in row-major order: the results do not depend on
 * the number of cores, bit for bit.
 */
#include "bench/judge/quality.h"
#include "bench/ref/parallel.h"
#include "bench/ref/say.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Most bytes a metric allocates per pixel: SSIM's 7 planes of doubles
 * (FLIP's 11 planes of floats take less). */
#define MAX_BYTES_PER_PIXEL 64

/* Both images present, w x h positive, at least min x min, and small enough
 * that the metric's work space cannot overflow a size_t. */
static bool check_pair(const char *what, const uint8_t *a, const uint8_t *b, int w, int h, int min, char *err,
		       size_t errlen)
{
	if (!a || !b)
		return tb_say_false(err, errlen, "%s: NULL image", what);
	if (w <= 0 || h <= 0)
		return tb_say_false(err, errlen, "%s: image size %dx%d, must be positive", what, w, h);
	if (w < min || h < min)
		return tb_say_false(err, errlen, "%s: image %dx%d is smaller than the %dx%d window", what, w, h, min, min);
	if ((size_t)w > SIZE_MAX / MAX_BYTES_PER_PIXEL / (size_t)h)
		return tb_say_false(err, errlen, "%s: image %dx%d is too large", what, w, h);
	return true;
}

/* The rows [*y0, *y1) of band `band` of `bands` over h rows: contiguous
 * runs, as even as can be, so that a vertical filter's neighbouring rows
 * stay in the same thread's cache. */
static void band_rows(int h, int band, int bands, int *y0, int *y1)
{
	*y0 = (int)((long long)h * band / bands);
	*y1 = (int)((long long)h * (band + 1) / bands);
}

/* ---- PSNR ---- */

bool tb_quality_psnr(const uint8_t *a, const uint8_t *b, int w, int h, double *db, char *err, size_t errlen)
{
	if (!check_pair("psnr", a, b, w, h, 1, err, errlen))
		return false;
	size_t n = (size_t)w * (size_t)h;
	uint64_t sum = 0; /* exact: at most 3 * 255^2 a pixel */
	for (size_t i = 0; i < n; i++) {
		for (int c = 0; c < 3; c++) {
			int d = (int)a[i * 4 + c] - (int)b[i * 4 + c];
			sum += (uint64_t)(d * d);
		}
	}
	if (sum == 0) {
		*db = INFINITY;
		return true;
	}
	double mse = (double)sum / (3.0 * (double)n);
	*db = 10.0 * log10(255.0 * 255.0 / mse);
	return true;
}

/* ---- SSIM ---- */

#define SSIM_SIGMA 1.5
#define SSIM_RADIUS 5 /* int(3.5 * sigma + 0.5): scipy's truncation at 3.5 sigma, an 11x11 window */
#define SSIM_TAPS (2 * SSIM_RADIUS + 1)
#define SSIM_K1 0.01
#define SSIM_K2 0.03
#define SSIM_L 255.0

/* Rec. 601 luma weights on the 0..255 values (tests/ssim_skimage.sh uses
 * the same). */
static double luminance(const uint8_t *px)
{
	return 0.299 * px[0] + 0.587 * px[1] + 0.114 * px[2];
}

/* What SSIM's stages share (tb_parallel_bands): the images, the kernel
 * and the planes. ya and yb are the luminances (w x h); hx .. hxy the
 * horizontal passes (wi x h, the columns where the window fits); hi the
 * rows where the window fits. */
struct ssim_job {
	const uint8_t *a, *b;
	int w, h, wi, hi;
	const double *k;
	double *ya, *yb, *hx, *hy, *hxx, *hyy, *hxy;
};

/* Stage 1, a band's rows of the h: luminance, then the horizontal passes
 * of x, y, x^2, y^2 and xy. A row reads only its own luminances, so the
 * two need no barrier between them. */
static void ssim_rows_horizontal(void *ctx, int band, int bands)
{
	const struct ssim_job *j = ctx;
	int w = j->w, wi = j->wi, y0, y1;
	band_rows(j->h, band, bands, &y0, &y1);
	const double *k = j->k;
	for (int y = y0; y < y1; y++) {
		double *ra = j->ya + (size_t)y * w, *rb = j->yb + (size_t)y * w;
		for (int x = 0; x < w; x++) {
			size_t i = (size_t)y * w + x;
			ra[x] = luminance(&j->a[i * 4]);
			rb[x] = luminance(&j->b[i * 4]);
		}
		for (int x = 0; x < wi; x++) {
			double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
			for (int i = 0; i < SSIM_TAPS; i++) {
				double u = ra[x + i], v = rb[x + i];
				sx += k[i] * u;
				sy += k[i] * v;
				sxx += k[i] * (u * u);
				syy += k[i] * (v * v);
				sxy += k[i] * (u * v);
			}
			size_t o = (size_t)y * wi + x;
			j->hx[o] = sx;
			j->hy[o] = sy;
			j->hxx[o] = sxx;
			j->hyy[o] = syy;
			j->hxy[o] = sxy;
		}
	}
}

/* Stage 2, a band's rows of the hi = h - 2 * SSIM_RADIUS where the
 * window fits: the vertical passes (reading SSIM_TAPS rows of stage 1's
 * planes, all finished) and each window's SSIM, stored into ya (wi x hi;
 * stage 1's luminances are no longer read) for the caller to sum in
 * order. */
static void ssim_rows_vertical(void *ctx, int band, int bands)
{
	const struct ssim_job *j = ctx;
	int wi = j->wi, y0, y1;
	band_rows(j->hi, band, bands, &y0, &y1);
	const double *k = j->k;
	const double c1 = (SSIM_K1 * SSIM_L) * (SSIM_K1 * SSIM_L), c2 = (SSIM_K2 * SSIM_L) * (SSIM_K2 * SSIM_L);
	for (int y = y0; y < y1; y++) {
		for (int x = 0; x < wi; x++) {
			double ux = 0, uy = 0, uxx = 0, uyy = 0, uxy = 0;
			for (int i = 0; i < SSIM_TAPS; i++) {
				size_t o = (size_t)(y + i) * wi + x;
				ux += k[i] * j->hx[o];
				uy += k[i] * j->hy[o];
				uxx += k[i] * j->hxx[o];
				uyy += k[i] * j->hyy[o];
				uxy += k[i] * j->hxy[o];
			}
			double vx = uxx - ux * ux, vy = uyy - uy * uy, vxy = uxy - ux * uy;
			j->ya[(size_t)y * wi + x] =
				((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
		}
	}
}

/* The means, mean squares and mean product of x and y under the Gaussian
 * window are filtered horizontally for the columns where the window fits
 * (into h x wi planes), then vertically for the rows where it fits; only
 * those pixels are averaged, so no border rule is needed. */
bool tb_quality_ssim(const uint8_t *a, const uint8_t *b, int w, int h, double *ssim, char *err, size_t errlen)
{
	if (!check_pair("ssim", a, b, w, h, SSIM_TAPS, err, errlen))
		return false;
	double k[SSIM_TAPS], ksum = 0.0;
	for (int i = 0; i < SSIM_TAPS; i++) {
		double x = i - SSIM_RADIUS;
		k[i] = exp(-0.5 * x * x / (SSIM_SIGMA * SSIM_SIGMA));
		ksum += k[i];
	}
	for (int i = 0; i < SSIM_TAPS; i++)
		k[i] /= ksum;

	size_t n = (size_t)w * (size_t)h;
	int wi = w - 2 * SSIM_RADIUS, hi = h - 2 * SSIM_RADIUS;
	size_t ni = (size_t)wi * (size_t)h;
	double *ya = malloc((2 * n + 5 * ni) * sizeof *ya);
	if (!ya)
		return tb_say_false(err, errlen, "ssim: out of memory for a %dx%d image", w, h);
	double *yb = ya + n, *hx = yb + n, *hy = hx + ni, *hxx = hy + ni, *hyy = hxx + ni, *hxy = hyy + ni;
	struct ssim_job job = { a, b, w, h, wi, hi, k, ya, yb, hx, hy, hxx, hyy, hxy };
	tb_parallel_bands(h, ssim_rows_horizontal, &job);
	tb_parallel_bands(hi, ssim_rows_vertical, &job);
	/* The windows' SSIM summed on one thread in row-major order, as
	 * they were computed before the rows were threaded: the same double. */
	double total = 0.0;
	for (size_t i = 0; i < (size_t)wi * (size_t)hi; i++)
		total += ya[i];
	free(ya);
	*ssim = total / ((double)wi * (double)hi);
	return true;
}

/* ---- LDR-FLIP ---- */

#define FLIP_PI 3.14159265358979323846
/* Pixels per degree: 0.7 m from a 0.7 m wide monitor of 3840 pixels. */
#define FLIP_PPD (0.7 * (3840.0 / 0.7) * FLIP_PI / 180.0)
#define FLIP_QC 0.7f
#define FLIP_PC 0.4f
#define FLIP_PT 0.95f
#define FLIP_QF 0.5f
#define FLIP_W 0.082 /* peak to trough of the edge detector, in degrees */
#define FLIP_MAX_RADIUS 16 /* 10 and 9 at the default ppd */
#define FLIP_MAX_TAPS (2 * FLIP_MAX_RADIUS + 1)

/* Linear sRGB (D65) to XYZ, exact fractions of the sRGB primaries, and its
 * inverse; the white point is the first matrix times (1, 1, 1). */
static const double rgb2xyz[3][3] = {
	{ 10135552.0 / 24577794, 8788810.0 / 24577794, 4435075.0 / 24577794 },
	{ 2613072.0 / 12288897, 8788810.0 / 12288897, 887015.0 / 12288897 },
	{ 1425312.0 / 73733382, 8788810.0 / 73733382, 70074185.0 / 73733382 },
};
static const double xyz2rgb[3][3] = {
	{ 3.241003275, -1.537398934, -0.498615861 },
	{ -0.969224334, 1.875930071, 0.041554224 },
	{ 0.055639423, -0.204011202, 1.057148933 },
};

/* The contrast sensitivity functions of the achromatic, red-green and
 * blue-yellow channels: a1 sqrt(pi / b1) exp(-pi^2 r^2 / b1) + the same in
 * a2, b2, with r in degrees (the paper's table; the b2 of A and RG only
 * avoid a division by zero: a2 = 0 there). */
static const struct {
	double a1, b1, a2, b2;
} flip_csf[3] = {
	{ 1.0, 0.0047, 0.0, 1e-5 },
	{ 1.0, 0.0053, 0.0, 1e-5 },
	{ 34.1, 0.04, 13.5, 0.025 },
};

/* The 1D kernels. A 2D CSF kernel normalised to sum 1 is, per Gaussian
 * term, weight[t] * k[t](x) * k[t](y) with k[t] normalised to sum 1. The
 * feature kernels are d(x) * g(y) with g normalised to sum 1 and d's
 * positive and negative taps to 1 and -1 (so the 2D kernel's are). */
struct flip_kernels {
	int rs, rf;                              /* spatial and feature radii */
	float csf[3][2][FLIP_MAX_TAPS];          /* channel, Gaussian term */
	float weight[3][2];
	float gauss[FLIP_MAX_TAPS], edge[FLIP_MAX_TAPS], point[FLIP_MAX_TAPS];
	float linear[256];                       /* sRGB byte to linear */
	float wp[3];                             /* white point, XYZ */
	float cmax, pccmax;                      /* largest distance ^ qc, pc * that */
};

static void normalise_signed(const double *d, int taps, float *out)
{
	double pos = 0.0, neg = 0.0;
	for (int i = 0; i < taps; i++) {
		if (d[i] > 0)
			pos += d[i];
		else
			neg -= d[i];
	}
	for (int i = 0; i < taps; i++)
		out[i] = (float)(d[i] > 0 ? d[i] / pos : d[i] / neg);
}

static float lab_f(float t)
{
	const float delta = 6.0f / 29.0f;
	return t > delta * delta * delta ? cbrtf(t) : t / (3.0f * delta * delta) + 4.0f / 29.0f;
}

/* Linear RGB to Hunt-adjusted CIELAB: L*, a* L* / 100, b* L* / 100. */
static void hunt_lab(const struct flip_kernels *k, const float rgb[3], float lab[3])
{
	float f[3];
	for (int i = 0; i < 3; i++) {
		float v = (float)rgb2xyz[i][0] * rgb[0] + (float)rgb2xyz[i][1] * rgb[1] + (float)rgb2xyz[i][2] * rgb[2];
		f[i] = lab_f(v / k->wp[i]);
	}
	float l = 116.0f * f[1] - 16.0f;
	lab[0] = l;
	lab[1] = 0.01f * l * 500.0f * (f[0] - f[1]);
	lab[2] = 0.01f * l * 200.0f * (f[1] - f[2]);
}

static float hyab(const float p[3], const float q[3])
{
	float dl = p[0] - q[0], da = p[1] - q[1], db = p[2] - q[2];
	return fabsf(dl) + sqrtf(da * da + db * db);
}

/* The kernels and constants for ppd pixels per degree; false when a
 * kernel would not fit FLIP_MAX_TAPS. */
static bool flip_setup(struct flip_kernels *k, double ppd)
{
	const double pi2 = FLIP_PI * FLIP_PI;
	double bmax = 0.0;
	for (int c = 0; c < 3; c++)
		bmax = fmax(bmax, fmax(flip_csf[c].b1, flip_csf[c].b2));
	/* Three standard deviations of the widest Gaussians, in pixels. */
	double sd = 0.5 * FLIP_W * ppd;
	k->rs = (int)ceil(3.0 * sqrt(bmax / (2.0 * pi2)) * ppd);
	k->rf = (int)ceil(3.0 * sd);
	if (k->rs > FLIP_MAX_RADIUS || k->rf > FLIP_MAX_RADIUS)
		return false;
	for (int c = 0; c < 3; c++) {
		double a[2] = { flip_csf[c].a1, flip_csf[c].a2 }, b[2] = { flip_csf[c].b1, flip_csf[c].b2 };
		double mass[2], g[FLIP_MAX_TAPS];
		for (int t = 0; t < 2; t++) {
			double sum = 0.0;
			for (int i = 0; i <= 2 * k->rs; i++) {
				double x = (i - k->rs) / ppd;
				g[i] = exp(-pi2 * x * x / b[t]);
				sum += g[i];
			}
			for (int i = 0; i <= 2 * k->rs; i++)
				k->csf[c][t][i] = (float)(g[i] / sum);
			mass[t] = a[t] * sqrt(FLIP_PI / b[t]) * sum * sum; /* the 2D term's sum */
		}
		k->weight[c][0] = (float)(mass[0] / (mass[0] + mass[1]));
		k->weight[c][1] = (float)(mass[1] / (mass[0] + mass[1]));
	}

	double g[FLIP_MAX_TAPS], d1[FLIP_MAX_TAPS], d2[FLIP_MAX_TAPS], gsum = 0.0;
	for (int i = 0; i <= 2 * k->rf; i++) {
		double x = i - k->rf;
		g[i] = exp(-x * x / (2.0 * sd * sd));
		gsum += g[i];
		d1[i] = -x * g[i];                       /* first derivative */
		d2[i] = (x * x / (sd * sd) - 1.0) * g[i]; /* second */
	}
	for (int i = 0; i <= 2 * k->rf; i++)
		k->gauss[i] = (float)(g[i] / gsum);
	normalise_signed(d1, 2 * k->rf + 1, k->edge);
	normalise_signed(d2, 2 * k->rf + 1, k->point);

	for (int v = 0; v < 256; v++) {
		double c = v / 255.0;
		k->linear[v] = (float)(c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4));
	}
	for (int i = 0; i < 3; i++)
		k->wp[i] = (float)(rgb2xyz[i][0] + rgb2xyz[i][1] + rgb2xyz[i][2]);

	const float green[3] = { 0, 1, 0 }, blue[3] = { 0, 0, 1 };
	float lg[3], lb[3];
	hunt_lab(k, green, lg);
	hunt_lab(k, blue, lb);
	k->cmax = powf(hyab(lg, lb), FLIP_QC);
	k->pccmax = FLIP_PC * k->cmax;
	return true;
}

/* out[x] = sum_i kern[i] in[x + i - r], the row's ends replicated; pad
 * holds n + 2r floats. */
static void correlate_row(const float *in, float *out, int n, const float *kern, int r, float *pad)
{
	for (int i = 0; i < r; i++) {
		pad[i] = in[0];
		pad[n + r + i] = in[n - 1];
	}
	memcpy(pad + r, in, (size_t)n * sizeof *in);
	for (int x = 0; x < n; x++) {
		float s = 0.0f;
		for (int i = 0; i <= 2 * r; i++)
			s += kern[i] * pad[x + i];
		out[x] = s;
	}
}

/* Row y of the vertical correlation of plane (w x h) with kern, the top
 * and bottom rows replicated. */
static void correlate_column(const float *plane, int w, int h, int y, const float *kern, int r, float *out)
{
	for (int x = 0; x < w; x++)
		out[x] = 0.0f;
	for (int i = -r; i <= r; i++) {
		int yy = y + i < 0 ? 0 : y + i >= h ? h - 1 : y + i;
		const float *row = plane + (size_t)yy * w;
		float kk = kern[i + r];
		for (int x = 0; x < w; x++)
			out[x] += kk * row[x];
	}
}

/* One band's scratch rows (w + 2 * FLIP_MAX_RADIUS floats each): the
 * vertical passes of one image row, and correlate_row's padded copy.
 * Every band has its own, so bands never share a row buffer. */
struct flip_rows {
	float *row[4], *pad;
};

/* The work space: planes of w * h floats, shared by the bands (each band
 * writes only its own rows of a plane), and per band scratch rows. */
struct flip_work {
	float *opp[3];  /* YCxCz of one image */
	float *hor[4];  /* horizontal passes */
	float *keep[3]; /* the reference's Hunt L*a*b*, later its edge and point magnitudes */
	float *colour;  /* colour error, then the result */
	struct flip_rows band[TB_PARALLEL_MAX_BANDS];
};

/* What a pipeline's stages read (tb_parallel_bands). err is flip_colour's
 * (NULL for the reference), ref flip_features'. */
struct flip_job {
	const struct flip_kernels *k;
	struct flip_work *wk;
	const uint8_t *img;
	int w, h;
	float *err;
	bool ref;
};

/* The colour pipeline, stage 1, a band's rows: YCxCz of each pixel, then
 * the row's horizontal CSF passes (they read only that row, so no barrier
 * is needed between the two). */
static void colour_rows_horizontal(void *ctx, int band, int bands)
{
	const struct flip_job *j = ctx;
	const struct flip_kernels *k = j->k;
	struct flip_work *wk = j->wk;
	float *pad = wk->band[band].pad;
	int w = j->w, y0, y1;
	band_rows(j->h, band, bands, &y0, &y1);
	for (int y = y0; y < y1; y++) {
		size_t o = (size_t)y * w;
		for (size_t i = o; i < o + (size_t)w; i++) {
			float rgb[3], xyz[3];
			for (int c = 0; c < 3; c++)
				rgb[c] = k->linear[j->img[i * 4 + c]];
			for (int c = 0; c < 3; c++)
				xyz[c] = ((float)rgb2xyz[c][0] * rgb[0] + (float)rgb2xyz[c][1] * rgb[1] +
					  (float)rgb2xyz[c][2] * rgb[2]) / k->wp[c];
			wk->opp[0][i] = 116.0f * xyz[1] - 16.0f;
			wk->opp[1][i] = 500.0f * (xyz[0] - xyz[1]);
			wk->opp[2][i] = 200.0f * (xyz[1] - xyz[2]);
		}
		correlate_row(wk->opp[0] + o, wk->hor[0] + o, w, k->csf[0][0], k->rs, pad);
		correlate_row(wk->opp[1] + o, wk->hor[1] + o, w, k->csf[1][0], k->rs, pad);
		correlate_row(wk->opp[2] + o, wk->hor[2] + o, w, k->csf[2][0], k->rs, pad);
		correlate_row(wk->opp[2] + o, wk->hor[3] + o, w, k->csf[2][1], k->rs, pad);
	}
}

/* The colour pipeline, stage 2, a band's rows: the vertical CSF passes
 * (reading stage 1's rows around y, all finished), back to linear RGB,
 * Hunt L*a*b*, and with err the remapped HyAB distance. Pixel i reads and
 * writes only pixel i of keep and err. */
static void colour_rows_vertical(void *ctx, int band, int bands)
{
	const struct flip_job *j = ctx;
	const struct flip_kernels *k = j->k;
	struct flip_work *wk = j->wk;
	float *const *row = wk->band[band].row;
	int w = j->w, h = j->h, y0, y1;
	band_rows(h, band, bands, &y0, &y1);
	for (int y = y0; y < y1; y++) {
		correlate_column(wk->hor[0], w, h, y, k->csf[0][0], k->rs, row[0]);
		correlate_column(wk->hor[1], w, h, y, k->csf[1][0], k->rs, row[1]);
		correlate_column(wk->hor[2], w, h, y, k->csf[2][0], k->rs, row[2]);
		correlate_column(wk->hor[3], w, h, y, k->csf[2][1], k->rs, row[3]);
		for (int x = 0; x < w; x++) {
			size_t i = (size_t)y * w + x;
			/* The A and RG filters are one Gaussian each (weight 1). */
			float cz = k->weight[2][0] * row[2][x] + k->weight[2][1] * row[3][x];
			float fy = (row[0][x] + 16.0f) / 116.0f;
			float xyz[3] = { (fy + row[1][x] / 500.0f) * k->wp[0], fy, (fy - cz / 200.0f) * k->wp[2] };
			float rgb[3], lab[3];
			for (int c = 0; c < 3; c++) {
				float v = (float)xyz2rgb[c][0] * xyz[0] + (float)xyz2rgb[c][1] * xyz[1] +
					  (float)xyz2rgb[c][2] * xyz[2];
				rgb[c] = v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v;
			}
			hunt_lab(k, rgb, lab);
			if (!j->err) {
				for (int c = 0; c < 3; c++)
					wk->keep[c][i] = lab[c];
				continue;
			}
			float ref[3] = { wk->keep[0][i], wk->keep[1][i], wk->keep[2][i] };
			float e = powf(hyab(ref, lab), FLIP_QC);
			e = e < k->pccmax ? FLIP_PT / k->pccmax * e
					  : FLIP_PT + (e - k->pccmax) / (k->cmax - k->pccmax) * (1.0f - FLIP_PT);
			/* Green to blue is the largest distance; float rounding
			 * could pass 1 by an ulp. */
			j->err[i] = e < 1.0f ? e : 1.0f;
		}
	}
}

/* The colour pipeline of img. With err NULL the Hunt L*a*b* of each
 * filtered pixel goes to w->keep; else err gets the remapped HyAB distance
 * from w->keep. Each tb_parallel_bands call returns once every row of its
 * stage is done: the barrier before the vertical passes. */
static void flip_colour(const struct flip_kernels *k, struct flip_work *wk, const uint8_t *img, int w, int h,
			float *err)
{
	struct flip_job job = { k, wk, img, w, h, err, false };
	tb_parallel_bands(h, colour_rows_horizontal, &job);
	tb_parallel_bands(h, colour_rows_vertical, &job);
}

/* The feature pipeline, stage 1, a band's rows: the luminance of each
 * pixel, then the row's horizontal edge, point and Gaussian passes. */
static void features_rows_horizontal(void *ctx, int band, int bands)
{
	const struct flip_job *j = ctx;
	const struct flip_kernels *k = j->k;
	struct flip_work *wk = j->wk;
	float *pad = wk->band[band].pad, *grey = wk->opp[0];
	int w = j->w, y0, y1;
	band_rows(j->h, band, bands, &y0, &y1);
	for (int y = y0; y < y1; y++) {
		size_t o = (size_t)y * w;
		for (size_t i = o; i < o + (size_t)w; i++) {
			float rgb[3];
			for (int c = 0; c < 3; c++)
				rgb[c] = k->linear[j->img[i * 4 + c]];
			/* (YCxCz's Y + 16) / 116: relative luminance, in [0, 1]. */
			grey[i] = ((float)rgb2xyz[1][0] * rgb[0] + (float)rgb2xyz[1][1] * rgb[1] +
				   (float)rgb2xyz[1][2] * rgb[2]) / k->wp[1];
		}
		correlate_row(grey + o, wk->hor[0] + o, w, k->edge, k->rf, pad);
		correlate_row(grey + o, wk->hor[1] + o, w, k->point, k->rf, pad);
		correlate_row(grey + o, wk->hor[2] + o, w, k->gauss, k->rf, pad);
	}
}

/* The feature pipeline, stage 2, a band's rows: the vertical passes
 * (reading stage 1's rows around y), edge and point magnitudes, and for
 * the test image the final error of each pixel (reading and writing only
 * pixel i of keep and colour). */
static void features_rows_vertical(void *ctx, int band, int bands)
{
	const struct flip_job *j = ctx;
	const struct flip_kernels *k = j->k;
	struct flip_work *wk = j->wk;
	float *const *row = wk->band[band].row;
	int w = j->w, h = j->h, y0, y1;
	band_rows(h, band, bands, &y0, &y1);
	const float inv_sqrt2 = (float)(1.0 / sqrt(2.0));
	for (int y = y0; y < y1; y++) {
		correlate_column(wk->hor[0], w, h, y, k->gauss, k->rf, row[0]); /* edges along x */
		correlate_column(wk->hor[2], w, h, y, k->edge, k->rf, row[1]);  /* along y */
		correlate_column(wk->hor[1], w, h, y, k->gauss, k->rf, row[2]); /* points along x */
		correlate_column(wk->hor[2], w, h, y, k->point, k->rf, row[3]); /* along y */
		for (int x = 0; x < w; x++) {
			size_t i = (size_t)y * w + x;
			float edge = sqrtf(row[0][x] * row[0][x] + row[1][x] * row[1][x]);
			float point = sqrtf(row[2][x] * row[2][x] + row[3][x] * row[3][x]);
			if (j->ref) {
				wk->keep[0][i] = edge;
				wk->keep[1][i] = point;
				continue;
			}
			float df = fmaxf(fabsf(edge - wk->keep[0][i]), fabsf(point - wk->keep[1][i]));
			float f = powf(inv_sqrt2 * df, FLIP_QF);
			wk->colour[i] = powf(wk->colour[i], 1.0f - f);
		}
	}
}

/* The feature pipeline of img: edge and point magnitudes of its
 * luminance. With ref true they go to w->keep[0] and [1]; else the colour
 * error in w->colour becomes the final error. One tb_parallel_bands call
 * per stage, as in flip_colour. */
static void flip_features(const struct flip_kernels *k, struct flip_work *wk, const uint8_t *img, int w, int h,
			  bool ref)
{
	struct flip_job job = { k, wk, img, w, h, NULL, ref };
	tb_parallel_bands(h, features_rows_horizontal, &job);
	tb_parallel_bands(h, features_rows_vertical, &job);
}

bool tb_quality_flip(const uint8_t *ref, const uint8_t *test, int w, int h, float *map, double *mean, char *err,
		     size_t errlen)
{
	if (!check_pair("flip", ref, test, w, h, 1, err, errlen))
		return false;
	struct flip_kernels k;
	if (!flip_setup(&k, FLIP_PPD))
		return tb_say_false(err, errlen, "flip: %.1f pixels per degree needs kernels wider than %d taps", FLIP_PPD,
			    FLIP_MAX_TAPS);
	size_t n = (size_t)w * (size_t)h;
	size_t rowlen = (size_t)w + 2 * FLIP_MAX_RADIUS;
	/* 11 planes, then 5 scratch rows for each band there can be. The
	 * planes take at most 44 of check_pair's 64 bytes a pixel; the rows
	 * are checked here. */
	size_t rows = 5 * (size_t)TB_PARALLEL_MAX_BANDS;
	if (rowlen > (SIZE_MAX / sizeof(float) - 11 * n) / rows)
		return tb_say_false(err, errlen, "flip: image %dx%d is too large", w, h);
	float *block = malloc((11 * n + rows * rowlen) * sizeof *block);
	if (!block)
		return tb_say_false(err, errlen, "flip: out of memory for a %dx%d image", w, h);
	struct flip_work wk;
	float *p = block;
	for (int i = 0; i < 3; i++, p += n)
		wk.opp[i] = p;
	for (int i = 0; i < 4; i++, p += n)
		wk.hor[i] = p;
	for (int i = 0; i < 3; i++, p += n)
		wk.keep[i] = p;
	wk.colour = p;
	p += n;
	for (int b = 0; b < TB_PARALLEL_MAX_BANDS; b++) {
		for (int i = 0; i < 4; i++, p += rowlen)
			wk.band[b].row[i] = p;
		wk.band[b].pad = p;
		p += rowlen;
	}

	flip_colour(&k, &wk, ref, w, h, NULL);
	flip_colour(&k, &wk, test, w, h, wk.colour);
	flip_features(&k, &wk, ref, w, h, true);
	flip_features(&k, &wk, test, w, h, false);

	/* On one thread, in pixel order: the same double as ever. */
	double sum = 0.0;
	for (size_t i = 0; i < n; i++)
		sum += wk.colour[i];
	if (map)
		memcpy(map, wk.colour, n * sizeof *map);
	free(block);
	*mean = sum / (double)n;
	return true;
}

/* ---- Heat map ---- */

/* matplotlib's magma (CC0; the table FLIP's tools index), in sRGB bytes:
 * round(255 * value). */
static const uint8_t magma[256][3] = {
	{ 0, 0, 4 }, { 1, 0, 5 }, { 1, 1, 6 }, { 1, 1, 8 }, { 2, 1, 9 },
	{ 2, 2, 11 }, { 2, 2, 13 }, { 3, 3, 15 }, { 3, 3, 18 }, { 4, 4, 20 },
	{ 5, 4, 22 }, { 6, 5, 24 }, { 6, 5, 26 }, { 7, 6, 28 }, { 8, 7, 30 },
	{ 9, 7, 32 }, { 10, 8, 34 }, { 11, 9, 36 }, { 12, 9, 38 }, { 13, 10, 41 },
	{ 14, 11, 43 }, { 16, 11, 45 }, { 17, 12, 47 }, { 18, 13, 49 }, { 19, 13, 52 },
	{ 20, 14, 54 }, { 21, 14, 56 }, { 22, 15, 59 }, { 24, 15, 61 }, { 25, 16, 63 },
	{ 26, 16, 66 }, { 28, 16, 68 }, { 29, 17, 71 }, { 30, 17, 73 }, { 32, 17, 75 },
	{ 33, 17, 78 }, { 34, 17, 80 }, { 36, 18, 83 }, { 37, 18, 85 }, { 39, 18, 88 },
	{ 41, 17, 90 }, { 42, 17, 92 }, { 44, 17, 95 }, { 45, 17, 97 }, { 47, 17, 99 },
	{ 49, 17, 101 }, { 51, 16, 103 }, { 52, 16, 105 }, { 54, 16, 107 }, { 56, 16, 108 },
	{ 57, 15, 110 }, { 59, 15, 112 }, { 61, 15, 113 }, { 63, 15, 114 }, { 64, 15, 116 },
	{ 66, 15, 117 }, { 68, 15, 118 }, { 69, 16, 119 }, { 71, 16, 120 }, { 73, 16, 120 },
	{ 74, 16, 121 }, { 76, 17, 122 }, { 78, 17, 123 }, { 79, 18, 123 }, { 81, 18, 124 },
	{ 82, 19, 124 }, { 84, 19, 125 }, { 86, 20, 125 }, { 87, 21, 126 }, { 89, 21, 126 },
	{ 90, 22, 126 }, { 92, 22, 127 }, { 93, 23, 127 }, { 95, 24, 127 }, { 96, 24, 128 },
	{ 98, 25, 128 }, { 100, 26, 128 }, { 101, 26, 128 }, { 103, 27, 128 }, { 104, 28, 129 },
	{ 106, 28, 129 }, { 107, 29, 129 }, { 109, 29, 129 }, { 110, 30, 129 }, { 112, 31, 129 },
	{ 114, 31, 129 }, { 115, 32, 129 }, { 117, 33, 129 }, { 118, 33, 129 }, { 120, 34, 129 },
	{ 121, 34, 130 }, { 123, 35, 130 }, { 124, 35, 130 }, { 126, 36, 130 }, { 128, 37, 130 },
	{ 129, 37, 129 }, { 131, 38, 129 }, { 132, 38, 129 }, { 134, 39, 129 }, { 136, 39, 129 },
	{ 137, 40, 129 }, { 139, 41, 129 }, { 140, 41, 129 }, { 142, 42, 129 }, { 144, 42, 129 },
	{ 145, 43, 129 }, { 147, 43, 128 }, { 148, 44, 128 }, { 150, 44, 128 }, { 152, 45, 128 },
	{ 153, 45, 128 }, { 155, 46, 127 }, { 156, 46, 127 }, { 158, 47, 127 }, { 160, 47, 127 },
	{ 161, 48, 126 }, { 163, 48, 126 }, { 165, 49, 126 }, { 166, 49, 125 }, { 168, 50, 125 },
	{ 170, 51, 125 }, { 171, 51, 124 }, { 173, 52, 124 }, { 174, 52, 123 }, { 176, 53, 123 },
	{ 178, 53, 123 }, { 179, 54, 122 }, { 181, 54, 122 }, { 183, 55, 121 }, { 184, 55, 121 },
	{ 186, 56, 120 }, { 188, 57, 120 }, { 189, 57, 119 }, { 191, 58, 119 }, { 192, 58, 118 },
	{ 194, 59, 117 }, { 196, 60, 117 }, { 197, 60, 116 }, { 199, 61, 115 }, { 200, 62, 115 },
	{ 202, 62, 114 }, { 204, 63, 113 }, { 205, 64, 113 }, { 207, 64, 112 }, { 208, 65, 111 },
	{ 210, 66, 111 }, { 211, 67, 110 }, { 213, 68, 109 }, { 214, 69, 108 }, { 216, 69, 108 },
	{ 217, 70, 107 }, { 219, 71, 106 }, { 220, 72, 105 }, { 222, 73, 104 }, { 223, 74, 104 },
	{ 224, 76, 103 }, { 226, 77, 102 }, { 227, 78, 101 }, { 228, 79, 100 }, { 229, 80, 100 },
	{ 231, 82, 99 }, { 232, 83, 98 }, { 233, 84, 98 }, { 234, 86, 97 }, { 235, 87, 96 },
	{ 236, 88, 96 }, { 237, 90, 95 }, { 238, 91, 94 }, { 239, 93, 94 }, { 240, 95, 94 },
	{ 241, 96, 93 }, { 242, 98, 93 }, { 242, 100, 92 }, { 243, 101, 92 }, { 244, 103, 92 },
	{ 244, 105, 92 }, { 245, 107, 92 }, { 246, 108, 92 }, { 246, 110, 92 }, { 247, 112, 92 },
	{ 247, 114, 92 }, { 248, 116, 92 }, { 248, 118, 92 }, { 249, 120, 93 }, { 249, 121, 93 },
	{ 249, 123, 93 }, { 250, 125, 94 }, { 250, 127, 94 }, { 250, 129, 95 }, { 251, 131, 95 },
	{ 251, 133, 96 }, { 251, 135, 97 }, { 252, 137, 97 }, { 252, 138, 98 }, { 252, 140, 99 },
	{ 252, 142, 100 }, { 252, 144, 101 }, { 253, 146, 102 }, { 253, 148, 103 }, { 253, 150, 104 },
	{ 253, 152, 105 }, { 253, 154, 106 }, { 253, 155, 107 }, { 254, 157, 108 }, { 254, 159, 109 },
	{ 254, 161, 110 }, { 254, 163, 111 }, { 254, 165, 113 }, { 254, 167, 114 }, { 254, 169, 115 },
	{ 254, 170, 116 }, { 254, 172, 118 }, { 254, 174, 119 }, { 254, 176, 120 }, { 254, 178, 122 },
	{ 254, 180, 123 }, { 254, 182, 124 }, { 254, 183, 126 }, { 254, 185, 127 }, { 254, 187, 129 },
	{ 254, 189, 130 }, { 254, 191, 132 }, { 254, 193, 133 }, { 254, 194, 135 }, { 254, 196, 136 },
	{ 254, 198, 138 }, { 254, 200, 140 }, { 254, 202, 141 }, { 254, 204, 143 }, { 254, 205, 144 },
	{ 254, 207, 146 }, { 254, 209, 148 }, { 254, 211, 149 }, { 254, 213, 151 }, { 254, 215, 153 },
	{ 254, 216, 154 }, { 253, 218, 156 }, { 253, 220, 158 }, { 253, 222, 160 }, { 253, 224, 161 },
	{ 253, 226, 163 }, { 253, 227, 165 }, { 253, 229, 167 }, { 253, 231, 169 }, { 253, 233, 170 },
	{ 253, 235, 172 }, { 252, 236, 174 }, { 252, 238, 176 }, { 252, 240, 178 }, { 252, 242, 180 },
	{ 252, 244, 182 }, { 252, 246, 184 }, { 252, 247, 185 }, { 252, 249, 187 }, { 252, 251, 189 },
	{ 252, 253, 191 },
};

void tb_quality_heatmap_rgba8(const float *map, int w, int h, uint8_t *out)
{
	if (!map || !out || w <= 0 || h <= 0)
		return;
	size_t n = (size_t)w * (size_t)h;
	for (size_t i = 0; i < n; i++) {
		float v = map[i] > 0.0f ? (map[i] < 1.0f ? map[i] : 1.0f) : 0.0f; /* NaN too: 0 */
		const uint8_t *c = magma[(int)(255.0f * v + 0.5f)];
		out[i * 4] = c[0];
		out[i * 4 + 1] = c[1];
		out[i * 4 + 2] = c[2];
		out[i * 4 + 3] = 255;
	}
}

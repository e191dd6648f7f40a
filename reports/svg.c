/* svg.c - the HTML report's inline SVG: the cost-against-quality plot of a
 * technique family (a point per variant and column, the p5-p95 range as a
 * bar, each column's Pareto front as a staircase) and the per-case box
 * plot of frame times. Elements carry classes and data- attributes that
 * the browser test counts: g.pt (a point), path.front (a front). */
#include "writers.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 560, H = 330, LEFT = 58, RIGHT = 16, TOP = 14, BOTTOM = 44 };

const char *tb__col_colour(int col)
{
	static const char *const palette[] = { "#1f77b4", "#d62728", "#2ca02c", "#9467bd",
					       "#ff7f0e", "#17becf", "#8c564b", "#e377c2" };
	return palette[col % (int)(sizeof palette / sizeof palette[0])];
}

/* A tick step of 1, 2 or 5 x 10^k giving about five ticks over range. */
static double tick_step(double range)
{
	double raw = range / 5, mag = pow(10, floor(log10(raw)));
	double n = raw / mag;
	return (n < 1.5 ? 1 : n < 3.5 ? 2 : n < 7.5 ? 5 : 10) * mag;
}

typedef struct point {
	int row, key, col;
	double x, p5, p95, y;
	bool conformant;
	const cJSON *c;
} point;

static int by_cost(const void *a, const void *b)
{
	const point *p = a, *q = b;
	return p->col != q->col ? p->col - q->col : (p->x > q->x) - (p->x < q->x);
}

/* The y value of a case: FLIP mean, or PSNR in dB (finite only). */
static bool figure(const cJSON *c, bool psnr, double *y)
{
	*y = tb__quality(c, psnr ? "psnr_db" : "flip_mean");
	return *y >= 0 && isfinite(*y);
}

static void axes(FILE *f, double x0, double x1, double y0, double y1, bool psnr)
{
	double sx = (W - LEFT - RIGHT) / (x1 - x0), sy = (H - TOP - BOTTOM) / (y1 - y0);
	fprintf(f, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" class=\"frame\"/>\n", LEFT, TOP,
		W - LEFT - RIGHT, H - TOP - BOTTOM);
	double step = tick_step(x1 - x0);
	for (double t = ceil(x0 / step) * step; t <= x1 + 1e-9; t += step) {
		double px = LEFT + (t - x0) * sx;
		fprintf(f, "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" class=\"grid\"/>"
			   "<text x=\"%.1f\" y=\"%d\" class=\"tick\" text-anchor=\"middle\">%g</text>\n",
			px, TOP, px, H - BOTTOM, px, H - BOTTOM + 14, t);
	}
	step = tick_step(y1 - y0);
	for (double t = ceil(y0 / step) * step; t <= y1 + 1e-9; t += step) {
		double py = H - BOTTOM - (t - y0) * sy;
		fprintf(f, "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" class=\"grid\"/>"
			   "<text x=\"%d\" y=\"%.1f\" class=\"tick\" text-anchor=\"end\">%g</text>\n",
			LEFT, py, W - RIGHT, py, LEFT - 4, py + 4, t);
	}
	fprintf(f, "<text x=\"%d\" y=\"%d\" class=\"axis\" text-anchor=\"middle\">median frame time, ms "
		   "(bar: p5 to p95)</text>\n",
		(W + LEFT - RIGHT) / 2, H - 8);
	fprintf(f, "<text transform=\"translate(14 %d) rotate(-90)\" class=\"axis\" text-anchor=\"middle\">%s</text>\n",
		(H - BOTTOM + TOP) / 2, psnr ? "PSNR, dB (higher is better)" : "mean FLIP (lower is better)");
}

int tb__svg_plot(FILE *f, const tb__report *r, const int *rows, const int *keys, int count, bool psnr)
{
	point *pts = calloc((size_t)count * (size_t)r->col_count + 1, sizeof *pts);
	int n = 0;
	if (!pts)
		return 0;
	for (int i = 0; i < count; i++)
		for (int col = 0; col < r->col_count; col++) {
			const cJSON *c = tb__cell(r, rows[i], col);
			point p = { .row = rows[i], .key = keys[i], .col = col, .c = c };
			if (!c || (p.x = tb__frame(c, "median")) < 0 || !figure(c, psnr, &p.y))
				continue;
			p.p5 = tb__frame(c, "p5");
			p.p95 = tb__frame(c, "p95");
			tb_status s = tb__status(c);
			p.conformant = s == TB_STATUS_PASS || s == TB_STATUS_QUALITY_WARNING;
			pts[n++] = p;
		}
	double x1 = 0, y0 = psnr ? INFINITY : 0, y1 = 0;
	for (int i = 0; i < n; i++) {
		x1 = fmax(x1, fmax(pts[i].x, pts[i].p95));
		y0 = psnr ? fmin(y0, pts[i].y) : 0;
		y1 = fmax(y1, pts[i].y);
	}
	if (psnr) { /* a margin of 2 dB each side, whole dB */
		y0 = n ? floor(y0 - 2) : 0;
		y1 = n ? ceil(y1 + 2) : 40;
	} else {
		y1 = fmax(y1 * 1.1, 0.02);
	}
	x1 = fmax(x1 * 1.08, 0.05);
	fprintf(f, "<svg class=\"plot %s\" viewBox=\"0 0 %d %d\" width=\"%d\" height=\"%d\" role=\"img\">\n",
		psnr ? "q-psnr" : "q-flip", W, H, W, H);
	axes(f, 0, x1, y0, y1, psnr);
	double sx = (W - LEFT - RIGHT) / x1, sy = (H - TOP - BOTTOM) / (y1 - y0);
	qsort(pts, (size_t)n, sizeof *pts, by_cost);
	/* Each column's front: its cheapest conformant point, then each costlier
	 * one better than all before it; drawn as the staircase that bounds
	 * the region they dominate, from the worse edge of the plot to the
	 * right-hand one. */
	double worse_edge = psnr ? H - BOTTOM : TOP;
	for (int i = 0; i < n;) {
		int col = pts[i].col, end = i;
		while (end < n && pts[end].col == col)
			end++;
		double best = 0;
		bool any = false;
		for (int k = i; k < end; k++) {
			if (!pts[k].conformant || (any && (psnr ? pts[k].y <= best : pts[k].y >= best)))
				continue;
			double px = LEFT + pts[k].x * sx, py = H - BOTTOM - (pts[k].y - y0) * sy;
			if (!any)
				fprintf(f, "<path class=\"front\" data-col=\"%d\" stroke=\"%s\" d=\"M%.1f %.1f", col,
					tb__col_colour(col), px, worse_edge);
			fprintf(f, " H%.1f V%.1f", px, py);
			best = pts[k].y;
			any = true;
		}
		if (any)
			fprintf(f, " H%d\"/>\n", W - RIGHT);
		i = end;
	}
	for (int i = 0; i < n; i++) {
		const point *p = &pts[i];
		double px = LEFT + p->x * sx, py = H - BOTTOM - (p->y - y0) * sy;
		const char *colour = tb__col_colour(p->col);
		fprintf(f, "<g class=\"pt\" data-col=\"%d\" data-status=\"%s\"><title>", p->col, tb__str(p->c, "status"));
		tb__markup_text(f, r->rows[p->row]);
		fputs(" on ", f);
		tb__markup_text(f, r->cols[p->col].label);
		fprintf(f, ": %s, %.3f ms (p5 %.3f, p95 %.3f), %s %.*f</title>", tb__str(p->c, "status"), p->x, p->p5,
			p->p95, psnr ? "PSNR" : "FLIP", psnr ? 2 : 4, p->y);
		if (p->p5 >= 0 && p->p95 >= 0)
			fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" class=\"range\"/>",
				LEFT + p->p5 * sx, py, LEFT + p->p95 * sx, py, colour);
		fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" stroke=\"%s\" fill=\"%s\"/>", px, py, colour,
			p->conformant ? colour : "white");
		fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"lbl\">%d</text></g>\n", px + 5, py - 5, p->key);
	}
	if (n == 0)
		fprintf(f, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" class=\"axis\">no case with a frame time "
			   "and a %s</text>\n",
			W / 2, H / 2, psnr ? "finite PSNR" : "FLIP figure");
	fputs("</svg>\n", f);
	free(pts);
	return n;
}

static int by_value(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The q-quantile of sorted v (linear between neighbours). */
static double quantile(const double *v, int n, double q)
{
	double at = q * (n - 1);
	int i = (int)at;
	return i + 1 < n ? v[i] + (at - i) * (v[i + 1] - v[i]) : v[n - 1];
}

bool tb__svg_box(FILE *f, const cJSON *c, double lo, double hi)
{
	const cJSON *samples = cJSON_GetObjectItemCaseSensitive(tb__obj(c, "frame_ms"), "samples");
	int n = cJSON_GetArraySize(samples);
	double *v = n > 0 ? malloc((size_t)n * sizeof *v) : NULL;
	if (!v)
		return false;
	int k = 0;
	const cJSON *s;
	cJSON_ArrayForEach(s, samples)
		if (cJSON_IsNumber(s))
			v[k++] = s->valuedouble;
	qsort(v, (size_t)k, sizeof *v, by_value);
	enum { BW = 180, BH = 22, PAD = 4 };
	double span = hi > lo ? hi - lo : 1;
#define BX(ms) (PAD + ((ms) - lo) / span * (BW - 2 * PAD))
	if (k > 0) {
		double q1 = quantile(v, k, 0.25), med = quantile(v, k, 0.5), q3 = quantile(v, k, 0.75);
		fprintf(f, "<svg class=\"box\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\"><title>%d samples: min "
			   "%.3f, p5 %.3f, quartiles %.3f %.3f %.3f, p95 %.3f, max %.3f ms</title>",
			BW, BH, BW, BH, k, v[0], quantile(v, k, 0.05), q1, med, q3, quantile(v, k, 0.95), v[k - 1]);
		fprintf(f, "<line x1=\"%.1f\" y1=\"11\" x2=\"%.1f\" y2=\"11\" class=\"whisker\"/>", BX(v[0]),
			BX(v[k - 1]));
		for (int i = 0; i < 2; i++) {
			double x = BX(quantile(v, k, i ? 0.95 : 0.05));
			fprintf(f, "<line x1=\"%.1f\" y1=\"6\" x2=\"%.1f\" y2=\"16\" class=\"whisker\"/>", x, x);
		}
		fprintf(f, "<rect x=\"%.1f\" y=\"4\" width=\"%.1f\" height=\"14\" class=\"iqr\"/>", BX(q1),
			fmax(BX(q3) - BX(q1), 1));
		fprintf(f, "<line x1=\"%.1f\" y1=\"3\" x2=\"%.1f\" y2=\"19\" class=\"med\"/></svg>", BX(med), BX(med));
	}
#undef BX
	free(v);
	return k > 0;
}

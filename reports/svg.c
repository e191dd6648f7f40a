/* svg.c - the HTML report's inline SVG: the cost-against-quality plot of a
 * technique family (a point per variant and column, the frame time on a log
 * axis with its p5-p95 range as a bar; a Pareto front per column and scene
 * as a staircase, its points ringed) and the per-case box plot of frame
 * times. Elements carry classes and data- attributes that
 * the browser test counts: g.pt (a point), path.front (a front). */
#include "writers.h"

#include "report.h" /* tb_case_family_scene */

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 640, H = 400, LEFT = 58, RIGHT = 16, TOP = 14, BOTTOM = 44 };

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
	bool conformant, on_front;
	bool compared;   /* it has a scene (tb_case_family_scene): it takes part in a front */
	char scene[256];
	const cJSON *c;
} point;

/* By column, scene, then cost: each front's points in a run. */
static int by_cost(const void *a, const void *b)
{
	const point *p = a, *q = b;
	int scene = strcmp(p->scene, q->scene);
	return p->col != q->col ? p->col - q->col : scene ? scene : (p->x > q->x) - (p->x < q->x);
}

/* The y value of a case: FLIP mean, or PSNR in dB (finite only). */
static bool figure(const cJSON *c, bool psnr, double *y)
{
	*y = tb__quality(c, psnr ? "psnr_db" : "flip_mean");
	return *y >= 0 && isfinite(*y);
}

/* The plot's scales: x the frame time on a log axis (costs span orders of
 * magnitude: a 0.3 ms filter beside a 30 ms anisotropic one), y linear. */
typedef struct scale {
	double lx0, lx1, y0, y1;
} scale;

static double px_of(const scale *s, double ms)
{
	return LEFT + (log10(fmax(ms, 1e-6)) - s->lx0) / (s->lx1 - s->lx0) * (W - LEFT - RIGHT);
}

static double py_of(const scale *s, double v)
{
	return H - BOTTOM - (v - s->y0) / (s->y1 - s->y0) * (H - TOP - BOTTOM);
}

static void axes(FILE *f, const scale *s, bool psnr)
{
	fprintf(f, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" class=\"frame\"/>\n", LEFT, TOP,
		W - LEFT - RIGHT, H - TOP - BOTTOM);
	/* 1, 2 and 5 x 10^k ms inside the range; every 1..9 x 10^k when it
	 * spans less than a factor 10 */
	static const int wide[] = { 1, 2, 5 }, narrow[] = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };
	bool few = s->lx1 - s->lx0 < 1;
	for (int k = (int)floor(s->lx0); k <= (int)ceil(s->lx1); k++)
		for (int m = 0; m < (few ? 9 : 3); m++) {
			double t = (few ? narrow[m] : wide[m]) * pow(10, k);
			if (log10(t) < s->lx0 || log10(t) > s->lx1)
				continue;
			double px = px_of(s, t);
			fprintf(f, "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" class=\"grid\"/>"
				   "<text x=\"%.1f\" y=\"%d\" class=\"tick\" text-anchor=\"middle\">%g</text>\n",
				px, TOP, px, H - BOTTOM, px, H - BOTTOM + 14, t);
		}
	double step = tick_step(s->y1 - s->y0);
	for (double t = ceil(s->y0 / step) * step; t <= s->y1 + 1e-9; t += step) {
		double py = py_of(s, t);
		fprintf(f, "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" class=\"grid\"/>"
			   "<text x=\"%d\" y=\"%.1f\" class=\"tick\" text-anchor=\"end\">%g</text>\n",
			LEFT, py, W - RIGHT, py, LEFT - 4, py + 4, t);
	}
	fprintf(f, "<text x=\"%d\" y=\"%d\" class=\"axis\" text-anchor=\"middle\">median frame time, ms, log scale "
		   "(bar: p5 to p95)</text>\n",
		(W + LEFT - RIGHT) / 2, H - 8);
	fprintf(f, "<text transform=\"translate(14 %d) rotate(-90)\" class=\"axis\" text-anchor=\"middle\">%s</text>\n",
		(H - BOTTOM + TOP) / 2, psnr ? "PSNR, dB (higher is better)" : "mean FLIP (lower is better)");
}

/* A label's box, to keep labels apart. */
typedef struct box {
	double x0, y0, x1, y1;
} box;

/* Where the key of the point at (px, py) goes: right above, right below,
 * left above or left below it, the first place whose box overlaps no label
 * placed before nor leaves the plot; false when none (the point's title
 * still names it). anchor_end: the text ends at *x. */
static bool place_label(box *placed, int *nplaced, double px, double py, int key, double *x, double *y,
			bool *anchor_end)
{
	double w = key >= 100 ? 20 : key >= 10 ? 14 : 8, h = 11;
	static const struct {
		double dx, dy;
		bool end;
	} at[] = { { 5, -5, false }, { 5, 13, false }, { -5, -5, true }, { -5, 13, true } };
	for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
		double tx = px + at[k].dx, ty = py + at[k].dy;
		box b = { at[k].end ? tx - w : tx, ty - h + 2, at[k].end ? tx : tx + w, ty + 2 };
		bool clear = b.x0 >= 0 && b.x1 <= W && b.y0 >= 0 && b.y1 <= H;
		for (int i = 0; clear && i < *nplaced; i++)
			clear = b.x1 <= placed[i].x0 || b.x0 >= placed[i].x1 || b.y1 <= placed[i].y0 || b.y0 >= placed[i].y1;
		if (clear) {
			placed[(*nplaced)++] = b;
			*x = tx, *y = ty, *anchor_end = at[k].end;
			return true;
		}
	}
	return false;
}

int tb__svg_plot(FILE *f, const tb__report *r, const int *rows, const int *keys, int count, const bool *picked,
		 bool psnr)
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
			tb_status s = tb_json_status(c);
			p.conformant = s == TB_STATUS_PASS || s == TB_STATUS_QUALITY_WARNING;
			p.compared = tb_case_family_scene(c, p.scene, sizeof p.scene);
			pts[n++] = p;
		}
	double lo = INFINITY, hi = 0;
	scale sc = { .y0 = psnr ? INFINITY : 0 };
	for (int i = 0; i < n; i++) {
		lo = fmin(lo, pts[i].p5 > 0 ? fmin(pts[i].x, pts[i].p5) : pts[i].x);
		hi = fmax(hi, fmax(pts[i].x, pts[i].p95));
		sc.y0 = psnr ? fmin(sc.y0, pts[i].y) : 0;
		sc.y1 = fmax(sc.y1, pts[i].y);
	}
	if (psnr) { /* a margin of 2 dB each side, whole dB */
		sc.y0 = n ? floor(sc.y0 - 2) : 0;
		sc.y1 = n ? ceil(sc.y1 + 2) : 40;
	} else {
		sc.y1 = fmax(sc.y1 * 1.1, 0.02);
	}
	/* a margin each side, and at least a factor 2 across */
	sc.lx0 = n ? log10(fmax(lo, 1e-4)) - 0.08 : -1;
	sc.lx1 = n ? log10(fmax(hi, 1e-4)) + 0.08 : 1;
	if (sc.lx1 - sc.lx0 < 0.3) {
		double mid = (sc.lx0 + sc.lx1) / 2;
		sc.lx0 = mid - 0.15;
		sc.lx1 = mid + 0.15;
	}
	fprintf(f, "<svg class=\"plot %s\" viewBox=\"0 0 %d %d\" width=\"%d\" height=\"%d\" role=\"img\">\n",
		psnr ? "q-psnr" : "q-flip", W, H, W, H);
	axes(f, &sc, psnr);
	qsort(pts, (size_t)n, sizeof *pts, by_cost);
	/* A front per column and scene (quality figures compare only against
	 * one ideal): the scene's cheapest conformant point, then each costlier
	 * one better than all before it, drawn as a staircase through them where
	 * the scene has two or more conformant points; those points get a ring. */
	for (int i = 0; i < n;) {
		int end = i, members = 0;
		while (end < n && pts[end].col == pts[i].col && strcmp(pts[end].scene, pts[i].scene) == 0)
			members += pts[end++].conformant;
		double best = 0;
		int on = 0;
		for (int k = i; k < end && members >= 2 && pts[i].compared; k++) {
			if (!pts[k].conformant || (on && (psnr ? pts[k].y <= best : pts[k].y >= best)))
				continue;
			double px = px_of(&sc, pts[k].x), py = py_of(&sc, pts[k].y);
			if (!on)
				fprintf(f, "<path class=\"front\" data-col=\"%d\" stroke=\"%s\" d=\"M%.1f %.1f", pts[k].col,
					tb__col_colour(pts[k].col), px, py);
			else
				fprintf(f, " H%.1f V%.1f", px, py);
			best = pts[k].y;
			pts[k].on_front = true;
			on++;
		}
		if (on) {
			fputs("\"><title>front of ", f);
			tb__markup_text(f, pts[i].scene);
			fputs("</title></path>\n", f);
		}
		i = end;
	}
	box *placed = calloc((size_t)n + 1, sizeof *placed);
	int nplaced = 0;
	for (int i = 0; i < n; i++) {
		const point *p = &pts[i];
		double px = px_of(&sc, p->x), py = py_of(&sc, p->y);
		bool pick = picked && picked[(size_t)p->row * (size_t)r->col_count + (size_t)p->col];
		const char *colour = tb__col_colour(p->col);
		fprintf(f, "<g class=\"pt\" data-col=\"%d\" data-status=\"%s\"><title>", p->col, tb__status_name(p->c));
		tb__markup_text(f, r->rows[p->row]);
		fputs(" on ", f);
		tb__markup_text(f, r->cols[p->col].label);
		fprintf(f, ": %s, %.3f ms (p5 %.3f, p95 %.3f), %s %.*f%s%s</title>", tb__status_name(p->c), p->x,
			p->p5, p->p95, psnr ? "PSNR" : "FLIP", psnr ? 2 : 4, p->y,
			p->on_front ? "; on its scene's Pareto front" : "", pick ? "; the pick on this device" : "");
		if (p->on_front)
			fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" stroke=\"%s\" fill=\"none\" class=\"ring\"/>", px,
				py, colour);
		if (p->p5 > 0 && p->p95 > 0)
			fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" class=\"range\"/>",
				px_of(&sc, p->p5), py, px_of(&sc, p->p95), py, colour);
		fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" stroke=\"%s\" fill=\"%s\"/>", px, py, colour,
			p->conformant ? colour : "white");
		if (pick) /* a five-pointed star around the point */
			fprintf(f, "<path class=\"pick\" stroke=\"%s\" d=\"M%.1f %.1fl2.9 6 6.6 1-4.8 4.6 1.1 6.6-5.8-3.1"
				   "-5.8 3.1 1.1-6.6-4.8-4.6 6.6-1z\"/>",
				colour, px, py - 10);
		double lx, ly;
		bool end;
		if (placed && place_label(placed, &nplaced, px, py, p->key, &lx, &ly, &end))
			fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"lbl\"%s>%d</text>", lx, ly,
				end ? " text-anchor=\"end\"" : "", p->key);
		fputs("</g>\n", f);
	}
	free(placed);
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
	const cJSON *samples = cJSON_GetObjectItemCaseSensitive(tb_json_obj(c, "frame_ms"), "samples");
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
	enum { BW = 180, BH = 34, PAD = 4 };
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
		fprintf(f, "<line x1=\"%.1f\" y1=\"3\" x2=\"%.1f\" y2=\"19\" class=\"med\"/>", BX(med), BX(med));
		/* the scale's numbers, ms: its ends and its middle */
		for (int i = 0; i < 3; i++)
			fprintf(f, "<text x=\"%.1f\" y=\"31\" class=\"tick\" text-anchor=\"%s\">%.3g</text>",
				BX(lo + span * i / 2), i == 0 ? "start" : i == 1 ? "middle" : "end", lo + span * i / 2);
		fputs("</svg>", f);
	}
#undef BX
	free(v);
	return k > 0;
}

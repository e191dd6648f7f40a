/* timing.c - how a case's frames and operations are timed: warm-up, batches,
 * trials, stability, throughput (docs/timing.md). */
#include "bench/run/harness_impl.h"

#include "bench/run/busy.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* --- timing ----------------------------------------------------------------------- */

/* One timed repetition: a frame around the draw (op < 0) or around timed
 * operation op. */
bool tb__repetition(tb_device *dev, const tb_case *c, void *state, tb_target target, int op, tb_case_env *env,
		       double *gpu_ms)
{
	if (!tb_frame_begin(dev))
		return false;
	env->time_s = env->frame / TB_FRAME_HZ;
	tb_result res = op < 0 ? c->tech->draw(state, dev, target, env) : c->tech->timed_op(state, dev, op, env);
	if (res != TB_OK) { /* the case fails; the device goes on to the next one */
		tb_frame_abort(dev);
		return false;
	}
	return tb_frame_end(dev, gpu_ms);
}

/* Timing (docs/timing.md):
 * - warm-up: cfg->warmup repetitions, or (negative) until steady: at least
 *   WARMUP_MIN_S and WARMUP_MIN_FRAMES (llvmpipe runs its first 50-100
 *   frames steadily slow; frames so long that these take WARMUP_FRAMES_S
 *   need no more), then until the medians of two consecutive
 *   windows of WARMUP_WINDOW agree within 1%; at most WARMUP_CAP_S and the time cap (a timed
 *   operation: at most its own time cap);
 * - batches: a sample times `batch` repetitions together and is their mean,
 *   so that the clock and scheduler noise of one short frame do not make
 *   the sample: cfg->batch, else 1 with --frames, else enough that a sample
 *   lasts SAMPLE_MIN_MS by the warm-up's last window (at most BATCH_MAX);
 * - trials: cfg->trials timed windows, each after a re-warm (REWARM_S and
 *   2 frames, at most REWARM_FRAMES; cfg->warmup frames when given), each
 *   of cfg->frames samples or (0) at least TRIAL_MIN_SAMPLES and
 *   TRIAL_MIN_S, then until its median's 95% CI is within 1.5% of it, at
 *   most (cap_s - the warm-up's time) / trials (at least 0.3 cap_s in all):
 *   warm-up and trials together take about cap_s;
 * - stable: the warm-up settled and every two trials' 95% intervals of the
 *   median overlap, each widened to at least +-STABLE_SLACK of its median:
 *   windows a little over 1% apart are within what texbench claims to
 *   resolve (llvmpipe's windows drift by about 1.5% here even when the
 *   runs' medians agree within 2%), further apart they are a disagreement;
 *   and the machine was not busy during the trials (busy.h: other
 *   processes used at most TB_BUSY_SHARE_DEFAULT of the cores this process
 *   may run on), which the trials' agreement cannot see: a load that lasts
 *   the whole case slows every trial alike.
 * The statistics are over every sample of every trial, the median's
 * interval widened by the trials' disagreement (widen_by_trials: the
 * between-trial spread is part of the uncertainty); the GPU statistics
 * only when every repetition had a GPU time. */
#define WARMUP_MIN_FRAMES 100
#define WARMUP_MIN_S 0.1
#define WARMUP_FRAMES_S 0.3 /* long frames: WARMUP_MIN_FRAMES or this long, whichever comes first */
#define WARMUP_WINDOW 20
#define WARMUP_CAP_S 1.0
#define SAMPLE_MIN_MS 1.0
#define BATCH_MAX 64
#define REWARM_FRAMES 20 /* at most; at least 2 and REWARM_S */
#define REWARM_S 0.01
#define TRIAL_MIN_SAMPLES 10
#define TRIAL_MIN_S 0.05
#define TRIAL_CI 0.015
#define STABLE_SLACK 0.01

static int cmp_ms(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double window_median(const double *t)
{
	double w[WARMUP_WINDOW];
	memcpy(w, t, sizeof w);
	qsort(w, WARMUP_WINDOW, sizeof w[0], cmp_ms);
	return 0.5 * (w[WARMUP_WINDOW / 2 - 1] + w[WARMUP_WINDOW / 2]);
}

/* What the timed repetitions of one case (frames or one operation) run
 * on, and the frame counter they advance. */
typedef struct timer {
	tb_device *dev;
	const tb_case *c;
	void *state;
	tb_target target;
	int op;           /* -1: frames; else the timed operation */
	tb_case_env *env;
	int drawn, frame; /* frames are numbered as drawn; an operation keeps env->frame */
} timer;

static bool rep(timer *t, double *gpu_ms)
{
	t->env->frame = t->op < 0 ? t->drawn : t->frame;
	bool ok = tb__repetition(t->dev, t->c, t->state, t->target, t->op, t->env, gpu_ms);
	t->drawn += ok;
	return ok;
}

/* The untimed warm-up, at most cap_s seconds; its times go into buf (cap
 * entries). Returns the median of its last window (ms; 0 when there was
 * none). */
static double warm_up(timer *t, const tb_run_config *cfg, double cap_s, double *buf, int cap, bool *ok, tb_warmup *w)
{
	double wstart = tb__now_s(), last = 0, prev = -1, g;
	memset(w, 0, sizeof *w);
	if (cfg->warmup >= 0) {
		for (int i = 0; *ok && i < cfg->warmup; i++)
			w->frames += *ok = rep(t, &g);
		w->steady = true; /* as asked */
	}
	while (cfg->warmup < 0 && *ok && !w->steady && w->frames < cap) {
		double t0 = tb__now_s();
		if (!(*ok = rep(t, &g)))
			break;
		buf[w->frames++] = (tb__now_s() - t0) * 1e3;
		double spent = tb__now_s() - wstart;
		if (spent >= cap_s)
			break;
		if ((w->frames < WARMUP_MIN_FRAMES && spent < WARMUP_FRAMES_S) || spent < WARMUP_MIN_S ||
		    w->frames % WARMUP_WINDOW)
			continue;
		last = window_median(&buf[w->frames - WARMUP_WINDOW]);
		w->steady = prev > 0 && fabs(last - prev) <= 0.01 * last;
		prev = last;
	}
	w->ms = (tb__now_s() - wstart) * 1e3;
	return last;
}

/* One sample: `batch` repetitions timed together, per repetition: *ms
 * (CPU), *gpu (-1 unless every repetition had one) and each pass's GPU
 * time (*npass of them, 0 unless every repetition timed the same passes). */
static bool sample(timer *t, int batch, double *ms, double *gpu, double *pass, int *npass)
{
	double gsum = 0, psum[TB_MAX_PASSES] = { 0 };
	bool all_gpu = true;
	int np = -1;
	double t0 = tb__now_s();
	for (int b = 0; b < batch; b++) {
		double g;
		if (!rep(t, &g))
			return false;
		all_gpu &= g >= 0;
		gsum += g;
		double p[TB_MAX_PASSES];
		int k = tb_frame_pass_ms(t->dev, p, TB_MAX_PASSES);
		np = np < 0 ? (k <= TB_MAX_PASSES ? k : 0) : (k == np ? np : 0);
		for (int i = 0; i < np; i++)
			psum[i] += p[i];
	}
	*ms = (tb__now_s() - t0) * 1e3 / batch;
	*gpu = all_gpu ? gsum / batch : -1;
	*npass = np > 0 ? np : 0;
	for (int i = 0; i < *npass; i++)
		pass[i] = psum[i] / batch;
	return true;
}

/* Marks timing unstable when the warm-up did not settle or two trials'
 * intervals do not overlap (the trials' reason); and when the machine was
 * busy during the trials, that first: it is why the rest may disagree. */
static void trials_agree(tb_timing *tm, const tb_warmup *w)
{
	tm->stable = true;
	tm->why[0] = 0;
	if (!w->steady) {
		tm->stable = false;
		snprintf(tm->why, sizeof tm->why, "the warm-up did not settle in %.0f ms (%d frames)", w->ms, w->frames);
		return;
	}
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < tm->trial_count; i++) {
		lo = fmin(lo, tm->trials[i].median);
		hi = fmax(hi, tm->trials[i].median);
	}
	tm->spread = tm->trial_count > 0 && lo > 0 ? (hi - lo) / lo : 0;
	for (int i = 0; i < tm->trial_count; i++)
		for (int j = i + 1; j < tm->trial_count; j++) {
			const tb_trial *a = &tm->trials[i], *b = &tm->trials[j];
			double sa = STABLE_SLACK * a->median, sb = STABLE_SLACK * b->median;
			if (fmin(a->ci95[0], a->median - sa) <= fmax(b->ci95[1], b->median + sb) &&
			    fmin(b->ci95[0], b->median - sb) <= fmax(a->ci95[1], a->median + sa))
				continue;
			tm->stable = false;
			snprintf(tm->why, sizeof tm->why,
				 "trials %d and %d disagree: medians %.4g and %.4g ms, 95%% intervals %.4g..%.4g and "
				 "%.4g..%.4g ms", i + 1, j + 1, a->median, b->median, a->ci95[0], a->ci95[1], b->ci95[0],
				 b->ci95[1]);
			return;
		}
}

static void judge_trials(tb_timing *tm, const tb_warmup *w)
{
	trials_agree(tm, w);
	if (!tm->machine.busy)
		return;
	char busy[sizeof tm->why], trials[sizeof tm->why];
	tb_busy_reason(&tm->machine, busy, sizeof busy);
	snprintf(trials, sizeof trials, "%s", tm->why);
	/* both fit: the busy reason is under 200 bytes, the trials' under 160 */
	snprintf(tm->why, sizeof tm->why, "%.200s%s%.190s", busy, trials[0] ? "; " : "", trials);
	tm->stable = false;
}

/* The pooled median's interval, widened by the trials' disagreement: to
 * hold every trial's median, and to the median -+ t(0.975, k - 1) times
 * the standard error of the k trials' medians (the trials as replicates
 * of the whole measurement, so that the interval speaks of what another
 * window would give, not only of this window's frames). */
static void widen_by_trials(tb_stats *ms, const tb_timing *tm)
{
	static const double t975[TB_MAX_TRIALS] = { 0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
						    2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131 };
	int k = tm->trial_count;
	double mean = 0, ss = 0;
	for (int i = 0; i < k; i++) {
		ms->ci95[0] = fmin(ms->ci95[0], tm->trials[i].median);
		ms->ci95[1] = fmax(ms->ci95[1], tm->trials[i].median);
		mean += tm->trials[i].median / k;
	}
	if (k < 2)
		return;
	for (int i = 0; i < k; i++)
		ss += (tm->trials[i].median - mean) * (tm->trials[i].median - mean);
	double half = t975[k - 1] * sqrt(ss / (k - 1) / k);
	ms->ci95[0] = fmin(ms->ci95[0], ms->median - half);
	ms->ci95[1] = fmax(ms->ci95[1], ms->median + half);
}

bool tb__time_repetitions(const tb_run_config *cfg, double cap_s, tb_device *dev, const tb_case *c, void *state,
			     tb_target target, int op, tb_case_env *env, bool *has_ms, tb_stats *ms, bool *has_gpu,
			     tb_stats *gpu_ms, int *pass_count, tb_stats *pass_ms, double **samples, int *nsamples,
			     tb_warmup *warmup, tb_timing *timing)
{
	int trials = cfg->trials > 0 ? cfg->trials : 1;
	if (trials > TB_MAX_TRIALS)
		trials = TB_MAX_TRIALS;
	int per_trial = cfg->frames > 0 ? cfg->frames : 100000;
	int cap = per_trial * trials;
	if (cap < WARMUP_CAP_S * 1e5)
		cap = (int)(WARMUP_CAP_S * 1e5); /* the warm-up's times share the buffer */
	double *cpu = malloc((size_t)cap * sizeof *cpu), *gpu = malloc((size_t)cap * sizeof *gpu);
	double *passes = NULL; /* per pass, when the device times passes: allocated at the first sample */
	int npass = -1;        /* passes timed in every sample so far; -1 before the first */
	bool ok = cpu && gpu;
	if (!ok)
		snprintf(env->reason, sizeof env->reason, "out of memory for %d repetition times", cap);
	timer t = { dev, c, state, target, op, env, 0, env->frame };
	tb_warmup w = { 0 };
	tb_timing tm = { 0 };
	/* an operation's warm-up shares its time cap (several operations share one) */
	double est = ok ? warm_up(&t, cfg, fmin(WARMUP_CAP_S, cap_s), cpu, cap, &ok, &w) : 0;
	if (warmup)
		*warmup = w;
	tm.batch = cfg->batch > 0 ? cfg->batch
		   : cfg->frames > 0 || est <= 0 ? 1
		   : est >= SAMPLE_MIN_MS ? 1 : (int)ceil(SAMPLE_MIN_MS / est);
	if (tm.batch > BATCH_MAX && cfg->batch <= 0)
		tm.batch = BATCH_MAX;
	int n = 0, ngpu = 0;
	tb_busy_mark busy; /* the machine's other load, over the trials (busy.h) */
	tb_busy_begin(&busy);
	double start = tb__now_s(), trial_cap = fmax(cap_s - w.ms / 1e3, 0.3 * cap_s) / trials;
	for (int k = 0; ok && k < trials; k++) {
		double g, r0 = tb__now_s();
		/* re-warm: the next window starts from a running pipeline */
		for (int i = 0; ok && k > 0 && i < (cfg->warmup >= 0 ? cfg->warmup : REWARM_FRAMES); i++) {
			ok = rep(&t, &g);
			if (cfg->warmup < 0 && i >= 1 && tb__now_s() - r0 >= REWARM_S)
				break;
		}
		int first = n;
		double t0 = tb__now_s();
		while (ok && n - first < per_trial) {
			double p[TB_MAX_PASSES];
			int np;
			if (!(ok = sample(&t, tm.batch, &cpu[n], &g, p, &np)))
				break;
			if (pass_count) {
				if (npass < 0 && np > 0)
					passes = malloc((size_t)cap * TB_MAX_PASSES * sizeof *passes);
				npass = npass < 0 ? (passes ? np : 0) : (np == npass ? npass : 0);
				for (int i = 0; i < npass; i++)
					passes[(size_t)i * (size_t)cap + (size_t)n] = p[i];
			}
			if (g >= 0)
				gpu[ngpu++] = g;
			n++;
			int m = n - first;
			double spent = tb__now_s() - t0;
			if (cfg->frames > 0)
				continue;
			if (spent >= trial_cap)
				break;
			if (m >= TRIAL_MIN_SAMPLES && spent >= TRIAL_MIN_S && (m & 7) == 0) {
				tb_stats s;
				tb_stats_compute(&cpu[first], m, &s);
				if (tb_stats_converged(&s, TRIAL_CI))
					break;
			}
		}
		tb_stats s;
		if (ok && tb_stats_compute(&cpu[first], n - first, &s)) {
			tb_trial *tr = &tm.trials[tm.trial_count++];
			*tr = (tb_trial){ .n = s.n, .median = s.median, .ci95 = { s.ci95[0], s.ci95[1] },
					  .ms = (tb__now_s() - t0) * 1e3 };
		}
	}
	tm.ms = (tb__now_s() - start) * 1e3;
	tb_busy_end(&busy, &tm.machine);
	judge_trials(&tm, &w);
	if (timing)
		*timing = tm;
	if (!ok && !env->reason[0])
		snprintf(env->reason, sizeof env->reason, "%s", tb_device_error(dev));
	env->frame = op < 0 && t.drawn > 0 ? t.drawn - 1 : t.frame;
	env->time_s = env->frame / TB_FRAME_HZ;
	if (n > 0 && (*has_ms = tb_stats_compute(cpu, n, ms)))
		widen_by_trials(ms, &tm);
	if (ngpu > 0 && ngpu == n)
		*has_gpu = tb_stats_compute(gpu, ngpu, gpu_ms);
	if (pass_count) {
		*pass_count = 0;
		for (int i = 0; n > 0 && i < npass; i++)
			if (tb_stats_compute(&passes[(size_t)i * (size_t)cap], n, &pass_ms[i]))
				*pass_count = i + 1;
	}
	free(passes);
	if (samples && n > 0) { /* the caller keeps the times, in order */
		*samples = cpu;
		*nsamples = n;
		cpu = NULL;
	}
	free(cpu);
	free(gpu);
	return ok;
}

/* Throughput (--pipelined N): samples of N frames submitted back to back
 * and one finish, a sample's time per frame; one window with a trial's
 * stopping rules after a re-warm, where the device pipelines. */
void tb__time_throughput(const tb_run_config *cfg, double cap_s, tb_device *dev, const tb_case *c, void *state,
			    tb_target target, tb_case_env *env, tb_case_result *r)
{
	tb_throughput *tp = &r->throughput;
	tp->frames_in_flight = cfg->pipelined;
	if (!tb_device_set_pipelined(dev, true)) {
		snprintf(tp->note, sizeof tp->note, "not measured: the %s backend waits for every frame", r->backend);
		return;
	}
	enum { CAP = 100000 };
	double *ms = malloc(CAP * sizeof *ms);
	timer t = { dev, c, state, target, -1, env, env->frame + 1, env->frame };
	bool ok = ms != NULL;
	int n = 0;
	double g, t0 = tb__now_s();
	for (int i = 0; ok && i < REWARM_FRAMES; i++)
		ok = rep(&t, &g);
	ok = ok && tb_device_finish(dev);
	while (ok && n < CAP) {
		double s0 = tb__now_s();
		for (int i = 0; ok && i < cfg->pipelined; i++)
			ok = rep(&t, &g);
		if (!ok || !(ok = tb_device_finish(dev)))
			break;
		ms[n++] = (tb__now_s() - s0) * 1e3 / cfg->pipelined;
		double spent = tb__now_s() - t0;
		if (cfg->frames > 0 ? n >= cfg->frames : spent >= cap_s)
			break;
		if (cfg->frames <= 0 && n >= TRIAL_MIN_SAMPLES && spent >= TRIAL_MIN_S && (n & 7) == 0) {
			tb_stats st;
			tb_stats_compute(ms, n, &st);
			if (tb_stats_converged(&st, TRIAL_CI))
				break;
		}
	}
	ok = tb_device_set_pipelined(dev, false) && ok;
	env->frame = t.drawn - 1; /* the image read back is the last frame drawn */
	env->time_s = env->frame / TB_FRAME_HZ;
	if (ok && n > 0 && tb_stats_compute(ms, n, &tp->ms)) {
		tp->has = true;
		double ratio = r->has_frame && r->frame_ms.median > 0 ? tp->ms.median / r->frame_ms.median : 0;
		tp->ratio = ratio;
		if (ratio > 0 && fabs(ratio - 1) <= 0.03)
			snprintf(tp->note, sizeof tp->note, "throughput and latency agree within 3%% (%.3f): frames do "
				 "not overlap on this device", ratio);
		else if (ratio > 0)
			snprintf(tp->note, sizeof tp->note, "a pipelined frame costs %.3f of a waited-for one", ratio);
	} else {
		snprintf(tp->note, sizeof tp->note, "not measured: %s", ok ? "no sample" : tb_device_error(dev));
	}
	free(ms);
}

/* The declared operations, each timed like the frames; together they get
 * one --time-cap. False with the reason in env->reason. */
bool tb__time_ops(const tb_run_config *cfg, tb_device *dev, const tb_case *c, void *state, tb_case_env *env,
		     tb_case_result *r)
{
	if (env->op_count > 0 && !c->tech->timed_op) {
		snprintf(env->reason, sizeof env->reason, "%s declares %d timed operations but has no timed_op",
			 c->tech->name, env->op_count);
		return false;
	}
	for (int i = 0; i < env->op_count; i++) {
		tb_op_result *o = &r->ops[r->op_count++];
		snprintf(o->name, sizeof o->name, "%s", env->ops[i].name);
		o->bytes = env->ops[i].bytes;
		if (!tb__time_repetitions(cfg, cfg->time_cap / env->op_count, dev, c, state, (tb_target){ 0 }, i, env,
				      &o->has_ms, &o->ms, &o->has_gpu, &o->gpu_ms, NULL, NULL, NULL, NULL, NULL, &o->timing)) {
			char why[TB_ERR_LEN];
			int used = snprintf(why, sizeof why, "timed operation '%s': ", o->name);
			snprintf(why + used, sizeof why - (size_t)used, "%s", env->reason);
			memcpy(env->reason, why, sizeof why);
			return false;
		}
	}
	return true;
}

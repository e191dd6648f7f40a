/* busy.c - the machine's other load while a case is timed, from /proc/stat
 * against this process's own CPU time; the threshold, the reason, the
 * line at the end of a run (busy.h). Linux only: elsewhere nothing is
 * measured and nothing judged. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_ISSET: beyond the POSIX level the build sets */
#include "bench/run/busy.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double clock_s(clockid_t id)
{
	struct timespec ts;
	if (clock_gettime(id, &ts) != 0)
		return -1;
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The busy, whole and stolen ticks of the CPUs this process may run on;
 * their count in *cores. False when /proc/stat cannot be read. */
static bool read_ticks(unsigned long long *busy, unsigned long long *total, unsigned long long *steal, int *cores)
{
	cpu_set_t set;
	bool have_set = sched_getaffinity(0, sizeof set, &set) == 0;
	FILE *f = fopen("/proc/stat", "r");
	if (!f)
		return false;
	char line[512];
	*busy = *total = *steal = 0;
	*cores = 0;
	while (fgets(line, sizeof line, f)) {
		int cpu;
		unsigned long long v[8] = { 0 }; /* user nice system idle iowait irq softirq steal */
		if (strncmp(line, "cpu", 3) != 0)
			break; /* the CPU lines come first */
		if (sscanf(line, "cpu%d %llu %llu %llu %llu %llu %llu %llu %llu", &cpu, &v[0], &v[1], &v[2], &v[3], &v[4],
			   &v[5], &v[6], &v[7]) < 5)
			continue; /* the "cpu" line of all CPUs together */
		if (have_set && (cpu < 0 || cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &set)))
			continue;
		/* guest time is already in user; iowait is idle */
		*busy += v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
		*total += v[0] + v[1] + v[2] + v[3] + v[4] + v[5] + v[6] + v[7];
		*steal += v[7];
		++*cores;
	}
	fclose(f);
	return *cores > 0;
}

void tb_busy_begin(tb_busy_mark *m)
{
	memset(m, 0, sizeof *m);
	m->wall_s = clock_s(CLOCK_MONOTONIC);
	m->self_s = clock_s(CLOCK_PROCESS_CPUTIME_ID);
	m->ok = m->self_s >= 0 && read_ticks(&m->busy, &m->total, &m->steal, &m->cores);
}

static double loadavg1(void)
{
	double l = -1;
	FILE *f = fopen("/proc/loadavg", "r");
	if (f) {
		if (fscanf(f, "%lf", &l) != 1)
			l = -1;
		fclose(f);
	}
	return l;
}

double tb_busy_threshold(void)
{
	static bool said;
	const char *s = getenv("TB_BUSY_SHARE");
	if (!s || !s[0])
		return TB_BUSY_SHARE_DEFAULT;
	char *end;
	double v = strtod(s, &end);
	if (end != s && !*end && v > 0 && isfinite(v))
		return v;
	if (!said)
		fprintf(stderr, "texbench: TB_BUSY_SHARE='%s' is not a fraction above 0 (e.g. 0.25; above 1 turns the "
				"busy rule off): the default %.2f holds\n", s, TB_BUSY_SHARE_DEFAULT);
	said = true;
	return TB_BUSY_SHARE_DEFAULT;
}

/* The share of the window's CPU time that others used: the busy ticks of
 * the CPUs less this process's CPU time, over the CPUs' whole ticks. The
 * counters move in clock ticks (1/100 s): each CPU's may be a tick off at
 * either end, so only a share beyond the threshold by that much is busy
 * (a short window needs more to be called busy, never less). */
void tb_busy_end(const tb_busy_mark *m, tb_machine *out)
{
	memset(out, 0, sizeof *out);
	out->threshold = tb_busy_threshold();
	out->loadavg = loadavg1();
	unsigned long long busy, total, steal;
	int cores;
	double wall = clock_s(CLOCK_MONOTONIC), self = clock_s(CLOCK_PROCESS_CPUTIME_ID);
	if (!m->ok || self < 0 || !read_ticks(&busy, &total, &steal, &cores) || cores != m->cores || total <= m->total)
		return;
	double hz = (double)sysconf(_SC_CLK_TCK);
	if (!(hz > 0))
		hz = 100;
	double whole = (double)(total - m->total) / hz, others = (double)(busy - m->busy) / hz - (self - m->self_s);
	out->has = true;
	out->cores = cores;
	out->wall_ms = (wall - m->wall_s) * 1e3;
	out->others_share = fmin(fmax(others / whole, 0), 1);
	out->steal_share = fmin((double)(steal - m->steal) / hz / whole, 1);
	double resolution = 2.0 * cores / hz;
	out->busy = others > out->threshold * whole + resolution;
}

void tb_busy_reason(const tb_machine *m, char *out, size_t len)
{
	int used = snprintf(out, len, "the machine was busy: other processes used %.0f%% of the %d core%s during the "
			    "timing (threshold %.0f%%", 100 * m->others_share, m->cores, m->cores == 1 ? "" : "s",
			    100 * m->threshold);
	if (used > 0 && (size_t)used < len && m->steal_share >= 0.005)
		used += snprintf(out + used, len - (size_t)used, "; %.0f%% stolen by the hypervisor", 100 * m->steal_share);
	if (used > 0 && (size_t)used < len && m->loadavg >= 0)
		used += snprintf(out + used, len - (size_t)used, "; load average %.2f", m->loadavg);
	if (used > 0 && (size_t)used < len)
		snprintf(out + used, len - (size_t)used, ")");
}

/* A timing object's machine (results.json: "timing": { "machine": ... }). */
static const cJSON *machine_of(const cJSON *timing)
{
	const cJSON *m = cJSON_GetObjectItemCaseSensitive(timing, "machine");
	return cJSON_IsObject(m) ? m : NULL;
}

static bool busy_timing(const cJSON *holder, double *share)
{
	const cJSON *m = machine_of(cJSON_GetObjectItemCaseSensitive(holder, "timing"));
	if (!cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(holder, "stable")) ||
	    !cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(m, "busy")))
		return false;
	const cJSON *s = cJSON_GetObjectItemCaseSensitive(m, "others_cpu_share");
	if (share)
		*share = cJSON_IsNumber(s) ? s->valuedouble : 0;
	return true;
}

bool tb_busy_case(const cJSON *rec, double *share)
{
	return busy_timing(rec, share);
}

int tb_busy_print(FILE *out, const cJSON *cases)
{
	int timed = 0, busy = 0, cores = 0;
	double most = 0, threshold = -1;
	const cJSON *c;
	cJSON_ArrayForEach(c, cases)
	{
		bool any = false, was_timed = cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(c, "timing"));
		double share;
		if (busy_timing(c, &share)) {
			any = true;
			most = fmax(most, share);
		}
		const cJSON *op;
		cJSON_ArrayForEach(op, cJSON_GetObjectItemCaseSensitive(c, "ops"))
		{
			was_timed |= cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(op, "timing"));
			if (busy_timing(op, &share)) {
				any = true;
				most = fmax(most, share);
			}
		}
		timed += was_timed;
		busy += any;
		const cJSON *m = machine_of(cJSON_GetObjectItemCaseSensitive(c, "timing"));
		const cJSON *n = cJSON_GetObjectItemCaseSensitive(m, "cores"), *t = cJSON_GetObjectItemCaseSensitive(m, "threshold");
		if (cJSON_IsNumber(n) && cJSON_IsNumber(t)) {
			cores = n->valueint;
			threshold = t->valuedouble;
		}
	}
	if (!busy)
		return 0;
	fprintf(out, "texbench: %d of %d timed cases were timed on a busy machine (other processes used up to %.0f%% of "
		     "the %d core%s, threshold %.0f%%): their times are not comparable (\"stable\": false; compare and ab "
		     "call them unknown); run them again on an idle machine\n",
		busy, timed, 100 * most, cores, cores == 1 ? "" : "s", 100 * threshold);
	return busy;
}

/* parallel.c - interleaved bands on threads (bench/ref/parallel.h). */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "bench/ref/parallel.h"

#include <pthread.h>
#include <sched.h>
#include <stdbool.h>
#include <unistd.h>

typedef struct job {
	void (*fn)(void *ctx, int band, int bands);
	void *ctx;
	int band, bands;
} job;

static void *run_job(void *arg)
{
	const job *j = arg;
	j->fn(j->ctx, j->band, j->bands);
	return NULL;
}

int tb_parallel_cores(void)
{
	cpu_set_t set;
	if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
		return CPU_COUNT(&set);
	long online = sysconf(_SC_NPROCESSORS_ONLN); /* no affinity to read: every core */
	return online < 1 ? 1 : (int)online;
}

int tb_parallel_bands(int most, void (*fn)(void *ctx, int band, int bands), void *ctx)
{
	int cores = tb_parallel_cores();
	int n = cores > TB_PARALLEL_MAX_BANDS ? TB_PARALLEL_MAX_BANDS : cores;
	if (n > most)
		n = most > 0 ? most : 1;
	job jobs[TB_PARALLEL_MAX_BANDS];
	pthread_t threads[TB_PARALLEL_MAX_BANDS];
	bool started[TB_PARALLEL_MAX_BANDS] = { false };
	for (int k = 0; k < n; k++) {
		jobs[k] = (job){ fn, ctx, k, n };
		if (k > 0)
			started[k] = pthread_create(&threads[k], NULL, run_job, &jobs[k]) == 0;
	}
	run_job(&jobs[0]);
	for (int k = 1; k < n; k++) {
		if (started[k])
			pthread_join(threads[k], NULL);
		else
			run_job(&jobs[k]); /* no thread: done here */
	}
	return n;
}

/* parallel.h - work split in interleaved bands over the machine's cores,
 * for CPU images whose pixels are independent (the verifier, ray-cast
 * ideals).
 *
 *   static void rows(void *ctx, int band, int bands)
 *   { for (int y = band; y < h; y += bands) ... }
 *   tb_parallel_bands(h, rows, &ctx);
 */
#ifndef TB_PARALLEL_H
#define TB_PARALLEL_H

#define TB_PARALLEL_MAX_BANDS 8

/* The cores this process may run on (its CPU affinity: `taskset -c 1`
 * gives 1), at least 1. */
int tb_parallel_cores(void);

/* Calls fn(ctx, k, n) for k = 0 .. n - 1, n = min(tb_parallel_cores(),
 * TB_PARALLEL_MAX_BANDS, most), each on its own thread (band 0 on the
 * caller's; a band whose thread cannot start runs on the caller's too),
 * and returns n once all are done. */
int tb_parallel_bands(int most, void (*fn)(void *ctx, int band, int bands), void *ctx);

#endif

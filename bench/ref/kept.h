/* kept.h - images made once per process and copied out again: a small
 * store of the last TB_KEPT results of a pure function, by a key of plain
 * bytes (its arguments). The scene's environment maps and bump's baked
 * maps depend on their arguments alone, and a run's cases ask for the same
 * few again and again (the full suite's references: 585 cases in one
 * process). Thread-safe; out of memory keeps nothing (made again).
 *
 *   static tb_kept cubes = TB_KEPT_INIT;
 *   struct { int n; } key = { n };
 *   if (!tb_kept_get(&cubes, &key, sizeof key, faces, 6, bytes)) {
 *           make(faces);
 *           tb_kept_put(&cubes, &key, sizeof key, faces, 6, bytes);
 *   }
 */
#ifndef TB_KEPT_H
#define TB_KEPT_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TB_KEPT 8
#define TB_KEPT_KEY 32 /* the longest key, bytes */

typedef struct tb_kept {
	pthread_mutex_t lock;
	int next;
	struct {
		size_t key_len; /* 0: empty */
		unsigned char key[TB_KEPT_KEY];
		uint8_t *data;  /* the pieces, one after the other */
	} slot[TB_KEPT];
} tb_kept;

#define TB_KEPT_INIT { .lock = PTHREAD_MUTEX_INITIALIZER }

/* Copies the `count` pieces of `bytes` each kept under key into out[0..];
 * false when none are kept. */
bool tb_kept_get(tb_kept *k, const void *key, size_t key_len, uint8_t *const *out, int count, size_t bytes);

/* Keeps a copy of the pieces under key, in place of the oldest. */
void tb_kept_put(tb_kept *k, const void *key, size_t key_len, uint8_t *const *in, int count, size_t bytes);

#endif

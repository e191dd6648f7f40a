/* kept.c - results made once per process (bench/ref/kept.h). */
#include "bench/ref/kept.h"

#include <stdlib.h>
#include <string.h>

bool tb_kept_get(tb_kept *k, const void *key, size_t key_len, uint8_t *const *out, int count, size_t bytes)
{
	bool hit = false;
	pthread_mutex_lock(&k->lock);
	for (int i = 0; i < TB_KEPT && !hit; i++)
		if (k->slot[i].key_len == key_len && memcmp(k->slot[i].key, key, key_len) == 0) {
			for (int p = 0; p < count; p++)
				memcpy(out[p], k->slot[i].data + (size_t)p * bytes, bytes);
			hit = true;
		}
	pthread_mutex_unlock(&k->lock);
	return hit;
}

void tb_kept_put(tb_kept *k, const void *key, size_t key_len, uint8_t *const *in, int count, size_t bytes)
{
	uint8_t *data = key_len > 0 && key_len <= TB_KEPT_KEY ? malloc(bytes * (size_t)count) : NULL;
	if (!data)
		return;
	for (int p = 0; p < count; p++)
		memcpy(data + (size_t)p * bytes, in[p], bytes);
	pthread_mutex_lock(&k->lock);
	int i = k->next;
	k->next = (k->next + 1) % TB_KEPT;
	free(k->slot[i].data);
	k->slot[i].data = data;
	k->slot[i].key_len = key_len;
	memcpy(k->slot[i].key, key, key_len);
	pthread_mutex_unlock(&k->lock);
}

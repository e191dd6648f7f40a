/* caps_impl.h - what caps.c (the probes, the document, the text, the
 * command) and caps_compare.c (two documents compared, the backends side
 * by side) share; not for other files. */
#ifndef TB_CAPS_IMPL_H
#define TB_CAPS_IMPL_H

#include <cjson/cJSON.h>
#include <stdbool.h>

const char *tb__caps_str_of(const cJSON *o, const char *key);
double tb__caps_num_of(const cJSON *o, const char *key);
int tb__caps_compare(const char *pa, const char *pb, bool json);
cJSON *tb__caps_side_by_side(const cJSON *list);
void tb__caps_print_side_by_side(const cJSON *cmp);

#endif

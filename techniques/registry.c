/* registry.c - the explicit list of techniques (no constructor tricks).
 * A new technique adds one extern line and one entry. */
#include "bench/run/run.h"

#include <string.h>

extern const tb_technique tb_technique_filters;
extern const tb_technique tb_technique_texenv;
extern const tb_technique tb_technique_mipmap_auto;
extern const tb_technique tb_technique_mipmap_manual;
extern const tb_technique tb_technique_sem;
extern const tb_technique tb_technique_cem_static;
extern const tb_technique tb_technique_cem_dynamic;
extern const tb_technique tb_technique_selftest;
extern const tb_technique tb_technique_lit_torus;
extern const tb_technique tb_technique_bump;

static const tb_technique *const all[] = {
	&tb_technique_filters,
	&tb_technique_texenv,
	&tb_technique_mipmap_auto,
	&tb_technique_mipmap_manual,
	&tb_technique_sem,
	&tb_technique_cem_static,
	&tb_technique_cem_dynamic,
	&tb_technique_selftest,
	&tb_technique_lit_torus,
	&tb_technique_bump,
};

const tb_technique *const *tb_techniques(int *count)
{
	*count = (int)(sizeof all / sizeof all[0]);
	return all;
}

const tb_technique *tb_technique_find(const char *name)
{
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (strcmp(all[i]->name, name) == 0)
			return all[i];
	return NULL;
}

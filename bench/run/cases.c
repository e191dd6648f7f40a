/* cases.c - case lists: a technique's option strings parsed into cases, the
 * default and full suites, the --case globs (harness.h). */
#include "bench/run/harness_impl.h"

#include <fnmatch.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* --- case lists ------------------------------------------------------------- */

static bool add_case(tb_case_list *list, const tb_technique *t, const char *opts, char *err, size_t errlen)
{
	if (list->count == list->capacity) {
		int cap = list->capacity ? list->capacity * 2 : 64;
		tb_case *items = realloc(list->items, (size_t)cap * sizeof *items);
		if (!items) {
			snprintf(err, errlen, "out of memory building the case list");
			return false;
		}
		list->items = items;
		list->capacity = cap;
	}
	tb_case *c = &list->items[list->count];
	c->tech = t;
	if (!tb_params_parse(t, opts, &c->params, err, errlen) || (t->check && !t->check(&c->params, err, errlen)))
		return false;
	tb_case_name(t, &c->params, c->name, sizeof c->name);
	for (int i = 0; i < list->count; i++)
		if (strcmp(list->items[i].name, c->name) == 0)
			return true; /* already listed */
	list->count++;
	return true;
}

/* One line of a full-suite matrix: the first option whose value lists
 * alternatives ("a|b") or is "*" (every allowed value) is replaced by each
 * of them in turn, and the rest expanded the same way; a line without
 * alternatives is one case. */
static bool add_matrix(tb_case_list *list, const tb_technique *t, const char *spec, char *err, size_t errlen)
{
	for (const char *item = spec; *item;) {
		const char *end = strchr(item, ':');
		size_t len = end ? (size_t)(end - item) : strlen(item);
		const char *eq = memchr(item, '=', len);
		const char *value = eq ? eq + 1 : NULL;
		size_t vlen = eq ? len - (size_t)(value - item) : 0;
		bool all = vlen == 1 && value[0] == '*';
		if (value && (all || memchr(value, '|', vlen))) {
			const char *alts = value;
			if (all) {
				int k = 0;
				while (k < t->option_count && (strlen(t->options[k].name) != (size_t)(eq - item) ||
							       strncmp(t->options[k].name, item, (size_t)(eq - item))))
					k++;
				if (k == t->option_count || !t->options[k].allowed) {
					snprintf(err, errlen, "%s: full-suite line '%s': '%.*s=*' needs an option with a list "
						 "of values", t->name, spec, (int)len, item);
					return false;
				}
				alts = t->options[k].allowed;
				vlen = strlen(alts);
			}
			for (const char *a = alts; a < alts + vlen;) {
				const char *bar = memchr(a, '|', (size_t)(alts + vlen - a));
				size_t alen = bar ? (size_t)(bar - a) : (size_t)(alts + vlen - a);
				char one[1024];
				int n = snprintf(one, sizeof one, "%.*s%.*s%s", (int)(value - spec), spec, (int)alen, a,
						 end ? end : "");
				if (n < 0 || (size_t)n >= sizeof one) {
					snprintf(err, errlen, "%s: full-suite line '%s' is too long", t->name, spec);
					return false;
				}
				if (!add_matrix(list, t, one, err, errlen))
					return false;
				a += alen + 1;
			}
			return true;
		}
		item = end ? end + 1 : item + len;
	}
	return add_case(list, t, spec, err, errlen);
}

/* A technique's cases in a suite: the default ones, then for the full
 * suite its matrix (cases already listed are not repeated). */
static bool add_suite(tb_case_list *list, const tb_technique *t, tb_suite suite, char *err, size_t errlen)
{
	if (suite == TB_SUITE_CHOOSE) {
		for (const char *const *s = t->choose_cases; s && *s; s++)
			if (!add_matrix(list, t, *s, err, errlen))
				return false;
		return true;
	}
	for (const char *const *s = t->cases; s && *s; s++)
		if (!add_case(list, t, *s, err, errlen))
			return false;
	for (const char *const *s = t->full_cases; suite == TB_SUITE_FULL && s && *s; s++)
		if (!add_matrix(list, t, *s, err, errlen))
			return false;
	return true;
}

bool tb_suite_parse(const char *name, tb_suite *out)
{
	if (strcmp(name, "default") == 0)
		*out = TB_SUITE_DEFAULT;
	else if (strcmp(name, "full") == 0)
		*out = TB_SUITE_FULL;
	else if (strcmp(name, "choose") == 0)
		*out = TB_SUITE_CHOOSE;
	else
		return false;
	return true;
}

const char *tb_suite_name(tb_suite suite)
{
	return suite == TB_SUITE_FULL ? "full" : suite == TB_SUITE_CHOOSE ? "choose" : "default";
}

static const tb_technique *const *known;
static int known_count;

void tb_techniques_use(const tb_technique *const *list, int count)
{
	known = list;
	known_count = count;
}

const tb_technique *const *tb_techniques(int *count)
{
	*count = known_count;
	return known;
}

const tb_technique *tb_technique_find(const char *name)
{
	for (int i = 0; i < known_count; i++)
		if (strcmp(known[i]->name, name) == 0)
			return known[i];
	return NULL;
}

char *tb_case_scene(const tb_technique *t, const char *(*value)(void *ctx, int option), void *ctx, char *out,
		    size_t outlen)
{
	size_t used = 0;
	out[0] = 0;
	for (int i = 0; i < t->option_count && used < outlen; i++) {
		const char *v = t->options[i].role == TB_ROLE_SCENE ? value(ctx, i) : NULL;
		if (!v)
			continue;
		int w = snprintf(out + used, outlen - used, "%s%s=%s", used ? " " : "", t->options[i].name, v);
		if (w < 0)
			break;
		used += (size_t)w;
	}
	return out;
}

static void technique_names(char *out, size_t outlen)
{
	int n;
	const tb_technique *const *all = tb_techniques(&n);
	size_t used = 0;
	out[0] = 0;
	for (int i = 0; i < n && used < outlen; i++)
		used += (size_t)snprintf(out + used, outlen - used, "%s%s", i ? ", " : "", all[i]->name);
}

bool tb_cases_build(tb_case_list *list, char **specs, int nspecs, char **globs, int nglobs, char *err,
		    size_t errlen)
{
	return tb_cases_build_suite(list, TB_SUITE_DEFAULT, specs, nspecs, globs, nglobs, err, errlen);
}

bool tb_cases_build_suite(tb_case_list *list, tb_suite suite, char **specs, int nspecs, char **globs, int nglobs,
			  char *err, size_t errlen)
{
	memset(list, 0, sizeof *list);
	tb_case_list all = { 0 };
	bool ok = true;
	if (nspecs == 0) {
		int n;
		const tb_technique *const *techs = tb_techniques(&n);
		for (int i = 0; i < n && ok; i++)
			if (!techs[i]->hidden)
				ok = add_suite(&all, techs[i], suite, err, errlen);
	}
	for (int i = 0; i < nspecs && ok; i++) {
		char name[64];
		const char *colon = strchr(specs[i], ':');
		size_t len = colon ? (size_t)(colon - specs[i]) : strlen(specs[i]);
		snprintf(name, sizeof name, "%.*s", (int)len, specs[i]);
		const tb_technique *t = tb_technique_find(name);
		if (!t) {
			char names[256];
			technique_names(names, sizeof names);
			snprintf(err, errlen, "unknown technique '%s' (techniques: %s)", name, names);
			ok = false;
		} else if (!colon) {
			ok = add_suite(&all, t, suite, err, errlen);
		} else {
			ok = add_case(&all, t, colon + 1, err, errlen);
		}
	}
	for (int g = 0; g < nglobs && ok; g++) {
		bool any = false;
		for (int i = 0; i < all.count; i++)
			any |= fnmatch(globs[g], all.items[i].name, 0) == 0;
		if (!any) {
			snprintf(err, errlen, "--case '%s' matches no case (see `texbench list`)", globs[g]);
			ok = false;
		}
	}
	if (!ok) {
		tb_cases_free(&all);
		return false;
	}
	if (nglobs == 0) {
		*list = all;
		return true;
	}
	for (int i = 0; i < all.count; i++) {
		bool keep = false;
		for (int g = 0; g < nglobs && !keep; g++)
			keep = fnmatch(globs[g], all.items[i].name, 0) == 0;
		if (keep)
			all.items[list->count++] = all.items[i];
	}
	list->items = all.items;
	list->capacity = all.capacity;
	return true;
}

void tb_cases_free(tb_case_list *list)
{
	free(list->items);
	memset(list, 0, sizeof *list);
}

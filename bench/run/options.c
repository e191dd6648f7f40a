/* options.c - technique option strings ("min=linear:wrap=repeat", as in
 * glmark2) parsed once into typed values, the accessors that read them,
 * dotted case names, the helpers techniques share (a device failure's
 * reason, timed operations), and "did you mean" for misspelt names
 * (suggest.h: a misspelt option or value here, and the command line's). */
#include "bench/run/technique.h"
#include "bench/run/suggest.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h> /* strncasecmp */

static int option_index(const tb_technique *t, const char *name, size_t len)
{
	for (int i = 0; i < t->option_count; i++)
		if (strlen(t->options[i].name) == len && strncmp(t->options[i].name, name, len) == 0)
			return i;
	return -1;
}

/* The index of v among the names of allowed ("a|b|c"), or -1. */
static int value_index(const char *allowed, const char *v)
{
	size_t n = strlen(v);
	int k = 0;
	for (const char *a = allowed; a; k++) {
		const char *bar = strchr(a, '|');
		size_t len = bar ? (size_t)(bar - a) : strlen(a);
		if (len == n && strncmp(a, v, n) == 0)
			return k;
		a = bar ? bar + 1 : NULL;
	}
	return -1;
}

/* The number v spells in full, or NAN. */
static double number_of(const char *v)
{
	char *end;
	double num = strtod(v, &end);
	return end == v || *end ? NAN : num;
}

static void list_names(const tb_technique *t, char *out, size_t outlen)
{
	size_t used = 0;
	out[0] = 0;
	for (int i = 0; i < t->option_count && used < outlen; i++)
		used += (size_t)snprintf(out + used, outlen - used, "%s%s", i ? ", " : "", t->options[i].name);
}

/* The rules of tb_option that no option string can break: names that are
 * not empty and not repeated, one map entry per name. */
static bool option_table_ok(const tb_technique *t, const tb_option *o, char *err, size_t errlen)
{
	if (!o->allowed) {
		if (!(o->min <= o->max)) {
			snprintf(err, errlen, "%s: option '%s' takes numbers in [%g, %g], an empty range "
				 "(expected min <= max)", t->name, o->name, (double)o->min, (double)o->max);
			return false;
		}
		return true;
	}
	int names = 0;
	for (const char *a = o->allowed; a; names++) {
		const char *bar = strchr(a, '|');
		size_t len = bar ? (size_t)(bar - a) : strlen(a);
		char one[TB_VALUE_LEN];
		snprintf(one, sizeof one, "%.*s", (int)len, a);
		if (len == 0 || len >= TB_VALUE_LEN || value_index(o->allowed, one) != names) {
			snprintf(err, errlen, "%s: option '%s' allows '%s': value %d is empty, too long or repeated",
				 t->name, o->name, o->allowed, names + 1);
			return false;
		}
		a = bar ? bar + 1 : NULL;
	}
	int mapped = 0;
	while (o->map && o->map[mapped] != TB_MAP_END)
		mapped++;
	if (o->map && mapped != names) {
		snprintf(err, errlen, "%s: option '%s' allows %d values (%s) but maps %d (expected one map entry "
			 "per value)", t->name, o->name, names, o->allowed, mapped);
		return false;
	}
	return true;
}

/* Sets option idx of p to v, or writes why v is not a value it takes. */
static bool set_value(const tb_technique *t, tb_params *p, int idx, const char *v, bool suggest, char *err,
		      size_t errlen)
{
	const tb_option *o = &t->options[idx];
	int k = o->allowed ? value_index(o->allowed, v) : -1;
	double num = number_of(v);
	if (o->allowed && k < 0) {
		tb_suggest s = tb_suggest_start(v);
		if (suggest) /* a user's value, not a table's default */
			tb_suggest_names(&s, o->allowed, "|");
		char near[320];
		snprintf(err, errlen, "%s: option '%s' has no value '%s' (allowed: %s)%s", t->name, o->name, v,
			 o->allowed, tb_suggest_text(&s, near, sizeof near));
		return false;
	}
	if (!o->allowed && !(num >= o->min && num <= o->max)) {
		snprintf(err, errlen, "%s: option '%s' has value '%s', expected a number in [%g, %g]", t->name,
			 o->name, v, (double)o->min, (double)o->max);
		return false;
	}
	snprintf(p->value[idx], TB_VALUE_LEN, "%s", v);
	p->index[idx] = k;
	p->number[idx] = num;
	return true;
}

bool tb_params_parse(const tb_technique *t, const char *spec, tb_params *p, char *err, size_t errlen)
{
	memset(p, 0, sizeof *p);
	if (t->option_count > TB_MAX_OPTIONS) {
		snprintf(err, errlen, "%s: %d options, at most %d", t->name, t->option_count, TB_MAX_OPTIONS);
		return false;
	}
	p->count = t->option_count;
	p->technique = t->name;
	p->defs = t->options;
	for (int i = 0; i < t->option_count; i++) {
		char why[TB_ERR_LEN];
		const char *name = t->options[i].name;
		if (option_index(t, name, strlen(name)) != i) {
			snprintf(err, errlen, "%s: two options are called '%s'", t->name, name);
			return false;
		}
		if (!option_table_ok(t, &t->options[i], err, errlen))
			return false;
		if (!set_value(t, p, i, t->options[i].def, false, why, sizeof why)) {
			snprintf(err, errlen, "%s (the option's default)", why);
			return false;
		}
	}
	const char *s = spec ? spec : "";
	while (*s) {
		const char *end = strchr(s, ':');
		size_t len = end ? (size_t)(end - s) : strlen(s);
		const char *eq = memchr(s, '=', len);
		if (len == 0) {
			s = end ? end + 1 : s + len;
			continue;
		}
		char names[512];
		if (!eq) {
			list_names(t, names, sizeof names);
			snprintf(err, errlen, "%s: option '%.*s' has no value (write name=value; options: %s)", t->name,
				 (int)len, s, names);
			return false;
		}
		int idx = option_index(t, s, (size_t)(eq - s));
		if (idx < 0) {
			char word[TB_VALUE_LEN], near[320];
			snprintf(word, sizeof word, "%.*s", (int)(eq - s), s);
			tb_suggest sg = tb_suggest_start(word);
			for (int i = 0; i < t->option_count; i++)
				tb_suggest_try(&sg, t->options[i].name, strlen(t->options[i].name));
			list_names(t, names, sizeof names);
			snprintf(err, errlen, "%s: unknown option '%.*s' (options: %s)%s", t->name, (int)(eq - s), s, names,
				 tb_suggest_text(&sg, near, sizeof near));
			return false;
		}
		size_t vlen = len - (size_t)(eq - s) - 1;
		if (vlen >= TB_VALUE_LEN) {
			snprintf(err, errlen, "%s: value of '%s' is too long (%zu characters, at most %d)", t->name,
				 t->options[idx].name, vlen, TB_VALUE_LEN - 1);
			return false;
		}
		char v[TB_VALUE_LEN];
		memcpy(v, eq + 1, vlen);
		v[vlen] = 0;
		if (!set_value(t, p, idx, v, true, err, errlen))
			return false;
		p->given[idx] = true;
		s = end ? end + 1 : s + len;
	}
	return true;
}

/* A technique asked for something its options do not have: says what and
 * stops, so that the tests that run every case catch it. */
static void misuse(const tb_params *p, const char *fmt, ...) __attribute__((format(printf, 2, 3), noreturn));

static void misuse(const tb_params *p, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "texbench: programming error in technique '%s': ", p->technique ? p->technique : "?");
	vfprintf(stderr, fmt, ap);
	fprintf(stderr, "\n");
	va_end(ap);
	abort();
}

static int find(const tb_params *p, const char *name)
{
	for (int i = 0; i < p->count; i++)
		if (strcmp(p->defs[i].name, name) == 0)
			return i;
	return -1;
}

/* The option called name; a misuse when there is none. */
static int find_declared(const tb_params *p, const char *name, const char *accessor)
{
	int i = find(p, name);
	if (i < 0) {
		char names[512] = "";
		size_t used = 0;
		for (int k = 0; k < p->count && used < sizeof names; k++)
			used += (size_t)snprintf(names + used, sizeof names - used, "%s%s", k ? ", " : "",
						 p->defs[k].name);
		misuse(p, "%s: no option '%s' (options: %s)", accessor, name, names);
	}
	return i;
}

int tb_param_enum(const tb_params *p, const char *name)
{
	int i = find_declared(p, name, "tb_param_enum");
	const tb_option *o = &p->defs[i];
	if (!o->allowed)
		misuse(p, "tb_param_enum: option '%s' is a number in [%g, %g], not one of a list (read it with "
		       "tb_param_num)", name, (double)o->min, (double)o->max);
	return o->map ? o->map[p->index[i]] : p->index[i];
}

double tb_param_num(const tb_params *p, const char *name)
{
	int i = find_declared(p, name, "tb_param_num");
	if (isnan(p->number[i]))
		misuse(p, "tb_param_num: option '%s' is '%s', not a number (allowed: %s)", name, p->value[i],
		       p->defs[i].allowed ? p->defs[i].allowed : "numbers");
	return p->number[i];
}

const char *tb_param_text(const tb_params *p, const char *name)
{
	return p->value[find_declared(p, name, "tb_param_text")];
}

bool tb_param_has(const tb_params *p, const char *name)
{
	return find(p, name) >= 0;
}

bool tb_param_given(const tb_params *p, const char *name)
{
	return p->given[find_declared(p, name, "tb_param_given")];
}

bool tb_param_is(const tb_params *p, const char *name, const char *value)
{
	int i = find(p, name);
	if (i < 0)
		misuse(p, "tb_param_is: no option '%s'", name);
	const tb_option *o = &p->defs[i];
	if (o->allowed && value_index(o->allowed, value) < 0)
		misuse(p, "tb_param_is: option '%s' has no value '%s' (allowed: %s)", name, value, o->allowed);
	return strcmp(p->value[i], value) == 0;
}

void tb_case_name(const tb_technique *t, const tb_params *p, char *out, size_t outlen)
{
	size_t used = (size_t)snprintf(out, outlen, "%s", t->name);
	for (int i = 0; i < p->count && used + 1 < outlen; i++) {
		const tb_option *o = &t->options[i];
		if (o->omit_default && strcmp(p->value[i], o->def) == 0)
			continue;
		used += (size_t)snprintf(out + used, outlen - used, ".%s", o->case_prefix ? o->case_prefix : "");
		if (used >= outlen) /* cut short (snprintf ended it): used counts what did not fit */
			return;
		for (const char *c = p->value[i]; *c && used + 1 < outlen; c++)
			out[used++] = *c == '.' ? 'p' : *c == '-' ? 'm' : *c;
		out[used] = 0;
	}
}

/* --- did you mean ------------------------------------------------------------------ */

/* The optimal-string-alignment distance between a and b (lengths below
 * 256), case ignored. */
static int edit_distance(const char *a, size_t la, const char *b, size_t lb)
{
	int rows[3][257];
	int *prev2 = rows[0], *prev = rows[1], *cur = rows[2];
	for (size_t j = 0; j <= lb; j++)
		prev[j] = (int)j;
	for (size_t i = 1; i <= la; i++) {
		cur[0] = (int)i;
		for (size_t j = 1; j <= lb; j++) {
			int ca = tolower((unsigned char)a[i - 1]), cb = tolower((unsigned char)b[j - 1]);
			int best = prev[j - 1] + (ca != cb);
			if (prev[j] + 1 < best)
				best = prev[j] + 1;
			if (cur[j - 1] + 1 < best)
				best = cur[j - 1] + 1;
			if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) &&
			    tolower((unsigned char)a[i - 2]) == cb && prev2[j - 2] + 1 < best)
				best = prev2[j - 2] + 1; /* two neighbours swapped */
			cur[j] = best;
		}
		int *t = prev2;
		prev2 = prev;
		prev = cur;
		cur = t;
	}
	return prev[lb];
}

tb_suggest tb_suggest_start(const char *word)
{
	return (tb_suggest){ .word = word ? word : "", .score = -1 };
}

void tb_suggest_try(tb_suggest *s, const char *name, size_t len)
{
	if (len == 0 || len >= sizeof s->best || strlen(s->word) >= sizeof s->best)
		return;
	/* an option's leading dashes are no part of its spelling: "--fast" is not near "--case" */
	const char *w = s->word, *n = name;
	size_t lw = strlen(w), ln = len;
	while (lw > 0 && ln > 0 && *w == '-' && *n == '-')
		w++, n++, lw--, ln--;
	int d = edit_distance(w, lw, n, ln);
	size_t longer = lw > ln ? lw : ln;
	/* scores: a word that begins the name 2 (the name written in part), d edits 4d, 1 more when
	 * the first letters differ (a slip seldom starts the word: "quite" is "quiet", not "suite") */
	bool part = lw >= 3 && lw < ln && strncasecmp(w, n, lw) == 0;
	int score = part ? 2 : 4 * d + (lw && ln && tolower((unsigned char)*w) != tolower((unsigned char)*n));
	if (!part && (size_t)d * 3 > longer + 1)
		return; /* too far to be a slip */
	if (s->score < 0 || score < s->score) {
		s->score = score;
		memcpy(s->best, name, len);
		s->best[len] = 0;
	}
}

void tb_suggest_names(tb_suggest *s, const char *names, const char *separators)
{
	for (const char *n = names ? names : ""; *n;) {
		n += strspn(n, separators);
		size_t len = strcspn(n, separators);
		tb_suggest_try(s, n, len);
		n += len;
	}
}

const char *tb_suggest_text(const tb_suggest *s, char *out, size_t outlen)
{
	if (s->score < 0)
		snprintf(out, outlen, "%s", "");
	else
		snprintf(out, outlen, "; did you mean '%s'?", s->best);
	return out;
}

tb_result tb_case_device_failure(tb_case_env *env, tb_device *dev, const char *what)
{
	snprintf(env->reason, sizeof env->reason, "%s%s%s", what ? what : "", what ? ": " : "", tb_device_error(dev));
	return TB_ERROR;
}

bool tb_case_add_op(tb_case_env *env, const char *name, double bytes)
{
	if (env->op_count == TB_MAX_OPS) {
		snprintf(env->reason, sizeof env->reason, "timed operation '%s': already %d, at most %d", name,
			 env->op_count, TB_MAX_OPS);
		return false;
	}
	tb_timed_op *op = &env->ops[env->op_count++];
	snprintf(op->name, sizeof op->name, "%s", name);
	op->bytes = bytes;
	return true;
}

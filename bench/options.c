/* options.c - technique option strings ("min=linear:wrap=repeat", as in
 * glmark2), dotted case names, and the failure report techniques share. */
#include "technique.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int option_index(const tb_technique *t, const char *name, size_t len)
{
	for (int i = 0; i < t->option_count; i++)
		if (strlen(t->options[i].name) == len && strncmp(t->options[i].name, name, len) == 0)
			return i;
	return -1;
}

static bool value_allowed(const char *allowed, const char *v)
{
	if (!allowed)
		return true;
	size_t n = strlen(v);
	for (const char *a = allowed; *a;) {
		const char *bar = strchr(a, '|');
		size_t len = bar ? (size_t)(bar - a) : strlen(a);
		if (len == n && strncmp(a, v, n) == 0)
			return true;
		if (!bar)
			break;
		a = bar + 1;
	}
	return false;
}

static void list_names(const tb_technique *t, char *out, size_t outlen)
{
	size_t used = 0;
	out[0] = 0;
	for (int i = 0; i < t->option_count && used < outlen; i++)
		used += (size_t)snprintf(out + used, outlen - used, "%s%s", i ? ", " : "", t->options[i].name);
}

bool tb_params_parse(const tb_technique *t, const char *spec, tb_params *p, char *err, size_t errlen)
{
	memset(p, 0, sizeof *p);
	p->count = t->option_count;
	p->defs = t->options;
	for (int i = 0; i < t->option_count; i++)
		snprintf(p->value[i], TB_VALUE_LEN, "%s", t->options[i].def);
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
			list_names(t, names, sizeof names);
			snprintf(err, errlen, "%s: unknown option '%.*s' (options: %s)", t->name, (int)(eq - s), s, names);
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
		if (!value_allowed(t->options[idx].allowed, v)) {
			snprintf(err, errlen, "%s: option '%s' has no value '%s' (allowed: %s)", t->name,
				 t->options[idx].name, v, t->options[idx].allowed);
			return false;
		}
		const tb_option *o = &t->options[idx];
		char *num_end;
		float num = strtof(v, &num_end);
		if (o->numeric && (num_end == v || *num_end || !(num >= o->min && num <= o->max))) {
			snprintf(err, errlen, "%s: option '%s' has value '%s', expected a number in [%g, %g]", t->name,
				 o->name, v, o->min, o->max);
			return false;
		}
		memcpy(p->value[idx], v, vlen + 1);
		s = end ? end + 1 : s + len;
	}
	return true;
}

const char *tb_param(const tb_params *p, const char *name)
{
	for (int i = 0; i < p->count; i++)
		if (strcmp(p->defs[i].name, name) == 0)
			return p->value[i];
	return "";
}

bool tb_param_is(const tb_params *p, const char *name, const char *value)
{
	return strcmp(tb_param(p, name), value) == 0;
}

void tb_case_name(const tb_technique *t, const tb_params *p, char *out, size_t outlen)
{
	size_t used = (size_t)snprintf(out, outlen, "%s", t->name);
	for (int i = 0; i < p->count && used + 1 < outlen; i++) {
		const tb_option *o = &t->options[i];
		if (o->omit_default && strcmp(p->value[i], o->def) == 0)
			continue;
		used += (size_t)snprintf(out + used, outlen - used, ".%s", o->case_prefix ? o->case_prefix : "");
		for (const char *c = p->value[i]; *c && used + 1 < outlen; c++)
			out[used++] = *c == '.' ? 'p' : *c == '-' ? 'm' : *c;
		out[used] = 0;
	}
}

tb_result tb_case_device_failure(tb_case_env *env, tb_device *dev, const char *what)
{
	snprintf(env->reason, sizeof env->reason, "%s%s%s", what ? what : "", what ? ": " : "", tb_device_error(dev));
	return TB_ERROR;
}

/* test_techniques.c - the capability checks of the techniques turn cases
 * NOT_SUPPORTED, with the reason, on a device that lacks the capability.
 *
 * The null backend stands in for a small device: its capabilities are
 * lowered one at a time (the struct is the backend's report, so this is
 * what a weaker driver would say), and the same case that runs on the
 * full null device must then come back NOT_SUPPORTED naming the limit.
 */
#include <string.h>

#include "bench/harness.h"
#include "bench/render_impl.h" /* lower() writes the device's caps: the struct is private now */
#include "check.h"

typedef struct limit {
	const char *what;
	const char *spec;     /* technique:options */
	void (*lower)(tb_caps *caps);
	const char *reason;   /* expected in the reason */
} limit;

static void no_aniso(tb_caps *c)
{
	c->max_anisotropy = 4;
}

static void small_bias(tb_caps *c)
{
	c->max_lod_bias = 1;
}

static void no_npot(tb_caps *c)
{
	c->npot = false;
}

static const limit limits[] = {
	{ "anisotropy above the device's maximum", "filters:min=linear_mipmap_linear:aniso=16", no_aniso,
	  "anisotropy 16 asked, the device's maximum is 4" },
	{ "LOD bias above the device's maximum", "filters:min=linear_mipmap_linear:bias=1.5", small_bias,
	  "LOD bias 1.5 asked, the device's maximum is 1" },
	{ "a non-power-of-two texture without NPOT", "filters:min=linear:tex=npot", no_npot, "NPOT" },
	{ "a non-power-of-two mip chain without NPOT", "mipmap_auto:size=200x120:view=clear", no_npot, "NPOT" },
	{ "fixed function without a compatibility context", "texenv:variant=fixed", NULL, "gl:compat" },
};

static tb_status run(const char *spec, void (*lower)(tb_caps *), char *reason, size_t len)
{
	char err[TB_ERR_LEN];
	tb_case_list list;
	char *specs[1] = { (char *)spec };
	if (!tb_cases_build(&list, specs, 1, NULL, 0, err, sizeof err)) {
		snprintf(reason, len, "%s", err);
		return TB_STATUS_COUNT;
	}
	tb_device *dev = tb_device_open("null", NULL, err, sizeof err);
	if (!dev) {
		snprintf(reason, len, "%s", err);
		tb_cases_free(&list);
		return TB_STATUS_COUNT;
	}
	if (lower)
		lower(&dev->caps);
	tb_run_config cfg = tb_run_config_defaults();
	cfg.frames = 1;
	cfg.warmup = 0;
	cfg.out_dir = TB_TEST_OUT;
	tb_case_result r;
	tb_run_case(&cfg, dev, &list.items[0], &r);
	snprintf(reason, len, "%s", r.reason);
	tb_status st = r.status;
	tb_case_result_free(&r);
	tb_device_close(dev);
	tb_cases_free(&list);
	return st;
}

int main(void)
{
	for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++) {
		const limit *l = &limits[i];
		char reason[TB_ERR_LEN];
		tb_status lowered = run(l->spec, l->lower, reason, sizeof reason);
		CHECK(lowered == TB_STATUS_NOT_SUPPORTED && strstr(reason, l->reason),
		      "%s: %s gives %s (%s), expected NOT_SUPPORTED naming '%s'", l->what, l->spec,
		      tb_status_name(lowered), reason, l->reason);
		if (!l->lower)
			continue;
		/* The same case on the full device is not refused. */
		tb_status full = run(l->spec, NULL, reason, sizeof reason);
		CHECK(full != TB_STATUS_NOT_SUPPORTED && full != TB_STATUS_INTERNAL_ERROR,
		      "%s: %s on the full null device gives %s (%s)", l->what, l->spec, tb_status_name(full), reason);
	}
	return check_summary();
}

/* test_negative.c - negative controls on the real backends: planted
 * defects must turn their cases to FAIL, and the same cases without the
 * defect must not (the control of the control).
 *
 * Defects: shaders from tests/defects (the --shader-dir overlay) that
 * sample NEAREST where LINEAR was asked, ignore mipmaps, or pick a level too
 * coarse; texture environment formulas that are wrong (DECAL, MODULATE);
 * and a reference whose MIRRORED_REPEAT rule is wrong.
 * Usage: test_negative BACKEND... (exit 77 when no backend opens).
 */
#include <stdio.h>
#include <string.h>

#include "bench/harness.h"

static int checks, failures, opened;

typedef struct control {
	const char *what;
	const char *opts;    /* "technique:options", or the options of a filters case */
	const char *define;  /* planted shader defect, or NULL */
	bool wrap_defect;    /* planted reference defect */
	const char *only;    /* run on this backend only (NULL: every one given) */
} control;

static const control controls[] = {
	{ "nearest where linear was asked", "view=closeup:min=linear:mag=linear:tex=npot", "TB_DEFECT_NEAREST", false,
	  NULL },
	{ "mipmaps ignored", "min=linear_mipmap_linear", "TB_DEFECT_NO_MIPMAPS", false, NULL },
	{ "the wrong level", "min=linear_mipmap_linear", "TB_DEFECT_WRONG_LEVEL", false, NULL },
	{ "clamp where repeat was asked, anisotropic", "min=linear_mipmap_linear:aniso=16:tex=npot", "TB_DEFECT_CLAMP",
	  false, NULL },
	{ "a reference with a wrong wrap rule", "view=closeup:min=linear:mag=nearest:wrap=mirrored_repeat", NULL, true, NULL },
	{ "DECAL with As and 1 - As swapped", "texenv:mode=decal:format=rgba", "TB_DEFECT_TEXENV_FORMULA", false, NULL },
	{ "DECAL with As and 1 - As swapped, NEAREST", "texenv:mode=decal:format=rgba:filter=nearest",
	  "TB_DEFECT_TEXENV_FORMULA", false, NULL },
	{ "MODULATE without the fragment colour, RGB", "texenv:mode=modulate:format=rgb", "TB_DEFECT_TEXENV_FORMULA",
	  false, NULL },
	{ "MODULATE without the fragment colour, RGBA", "texenv:mode=modulate:format=rgba", "TB_DEFECT_TEXENV_FORMULA",
	  false, NULL },
	/* The fixed-function image itself is right; the shader render it is
	 * compared with is not: the shader/fixed match check must fail it. */
	{ "fixed DECAL against a shader render with As swapped", "texenv:mode=decal:format=rgba:variant=fixed",
	  "TB_DEFECT_TEXENV_FORMULA", false, "gl:compat" },
};

static bool run(const char *backend, const control *c, bool planted, tb_status *status, int *failed)
{
	char defines[128] = "", err[TB_ERR_LEN];
	if (planted && c->define)
		snprintf(defines, sizeof defines, "#define %s 1\n", c->define);
	tb_device *dev = tb_device_open(backend,
					&(tb_device_opts){ .shader_dir = planted && c->define ? TB_TEST_DEFECTS : NULL,
							   .defines = defines[0] ? defines : NULL },
					err, sizeof err);
	if (!dev) {
		printf("skip %s: %s\n", backend, err);
		return false;
	}
	opened++;
	tb_run_config cfg = tb_run_config_defaults();
	cfg.frames = 1;
	cfg.warmup = 0;
	cfg.out_dir = TB_TEST_OUT;
	/* "texenv:mode=decal": the technique before the first ':' when it names one. */
	char tech[64] = "filters";
	const char *opts = c->opts, *colon = strchr(opts, ':'), *eq = strchr(opts, '=');
	if (colon && (!eq || colon < eq)) {
		snprintf(tech, sizeof tech, "%.*s", (int)(colon - opts), opts);
		opts = colon + 1;
	}
	tb_case tc = { .tech = tb_technique_find(tech) };
	if (!tc.tech || !tb_params_parse(tc.tech, opts, &tc.params, err, sizeof err)) {
		printf("FAIL %s: control '%s': %s\n", backend, c->what, tc.tech ? err : "unknown technique");
		failures++;
		tb_device_close(dev);
		return false;
	}
	tb_case_name(tc.tech, &tc.params, tc.name, sizeof tc.name);
	tb__ref_defect_wrap = planted && c->wrap_defect;
	tb_case_result r;
	tb_run_case(&cfg, dev, &tc, &r);
	tb__ref_defect_wrap = 0;
	*status = r.status;
	*failed = r.verify.failed_pixels;
	if (r.status != TB_STATUS_PASS && r.status != TB_STATUS_QUALITY_WARNING)
		printf("  %s %s: %s: %s\n", backend, tc.name, tb_status_name(r.status), r.reason);
	tb_case_result_free(&r);
	tb_device_close(dev);
	return true;
}

int main(int argc, char **argv)
{
	for (int b = 1; b < argc; b++)
		for (size_t i = 0; i < sizeof controls / sizeof controls[0]; i++) {
			const control *c = &controls[i];
			if (c->only && strcmp(c->only, argv[b]) != 0)
				continue;
			tb_status with, without;
			int fw, fo;
			if (!run(argv[b], c, true, &with, &fw) || !run(argv[b], c, false, &without, &fo))
				continue;
			checks += 2;
			bool ok_with = with == TB_STATUS_FAIL, ok_without = without == TB_STATUS_PASS ||
									   without == TB_STATUS_QUALITY_WARNING;
			failures += !ok_with + !ok_without;
			printf("%s %s: %s: planted %s (%d pixels failed), clean %s (%d)\n",
			       ok_with && ok_without ? "ok  " : "FAIL", argv[b], c->what, tb_status_name(with), fw,
			       tb_status_name(without), fo);
		}
	printf("%d checks, %d failed\n", checks, failures);
	if (!opened)
		return 77;
	return failures ? 1 : 0;
}

/* selftest.c - a technique that misbehaves on purpose, to test the harness:
 * statuses, crash and timeout isolation, reporting. Hidden from the default
 * suite; run it with `texbench run selftest:behaviour=crash --backend null`.
 *
 * It clears the target to a colour the reference also clears to, so it
 * passes on every backend; each other behaviour plants one fault:
 *   fail        - the render clears to another colour than the reference
 *   crash       - the draw raises SIGSEGV (as a null pointer's use would);
 *                 first it creates the file TB_TEST_CRASH_MARKER names, if
 *                 set (with the null backend's TB_NULL_BROKEN_IF: a crash
 *                 that leaves the device broken)
 *   abort       - the draw calls abort() (SIGABRT, as glibc's heap checks do)
 *   hang        - the draw never returns (TIMEOUT)
 *   error       - create fails (INTERNAL_ERROR, never FAIL)
 *   draw_error  - the draw fails inside its frame, a pass left open
 *                 (INTERNAL_ERROR; the device must take the next case)
 *   unsupported - create reports NOT_SUPPORTED
 *   slow        - each frame sleeps `ms` milliseconds (timing tests)
 *   drift       - frame n sleeps `ms` (1 + n / 5) milliseconds: each timed
 *                 window slower than the last (the stability flag)
 *   animate, animate_stale - the clear colour follows the frame index; the
 *                 stale reference ignores it (env->frame, env->time_s)
 *   images, images_fail - a second target, cleared in its own pass, handed
 *                 to the harness as one more image (technique.image); the
 *                 failing one clears it to another colour than its reference
 *   validate_error, validate_fail, validate_warning - the image passes, the
 *                 technique's own validate reports that status (the case
 *                 must rank it: INTERNAL_ERROR above FAIL above PASS)
 *   flaky       - fails its first attempt only (--flakes and --retries
 *                 tests): the attempt that finds no file at the path in
 *                 TB_TEST_FLAKY_MARKER creates it and fails, later ones
 *                 pass; without the variable create fails (INTERNAL_ERROR)
 */
#include "bench/run/run.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

/* The planted validate statuses are the behaviours' values. */
enum { PASS = TB_STATUS_PASS, VALIDATE_ERROR = TB_STATUS_INTERNAL_ERROR, VALIDATE_FAIL = TB_STATUS_FAIL,
       VALIDATE_WARNING = TB_STATUS_QUALITY_WARNING, FAIL = TB_STATUS_COUNT, CRASH, HANG, ERROR, UNSUPPORTED, SLOW,
       ANIMATE, ANIMATE_STALE, IMAGES, IMAGES_FAIL, DRIFT, FLAKY, ABORT, DRAW_ERROR };

static const tb_option options[] = {
	{ .name = "behaviour", .def = "pass",
	  .allowed = "pass|fail|crash|hang|error|unsupported|slow|validate_error|validate_fail|validate_warning|animate|"
		     "animate_stale|images|images_fail|drift|flaky|abort|draw_error",
	  .map = TB_MAP(PASS, FAIL, CRASH, HANG, ERROR, UNSUPPORTED, SLOW, VALIDATE_ERROR, VALIDATE_FAIL,
			VALIDATE_WARNING, ANIMATE, ANIMATE_STALE, IMAGES, IMAGES_FAIL, DRIFT, FLAKY, ABORT, DRAW_ERROR),
	  .help = "the fault to plant" },
	{ .name = "ms", .def = "1", .case_prefix = "ms", .omit_default = true, .min = 0, .max = 10000,
	  .help = "frame time in milliseconds for behaviour=slow" },
};

static const char *const cases[] = { "behaviour=pass", "behaviour=fail", NULL };

typedef struct state {
	int behaviour;
	double ms;
	tb_target second; /* images, images_fail */
	bool fail_now;    /* flaky: this is the first attempt */
} state;

enum { SECOND_SIZE = 16 };

static tb_result prepare(void **out, const tb_params *p, tb_case_env *env)
{
	state *s = calloc(1, sizeof *s);
	if (!s) {
		snprintf(env->reason, sizeof env->reason, "selftest: out of memory");
		return TB_ERROR;
	}
	s->behaviour = tb_param_enum(p, "behaviour");
	s->ms = tb_param_num(p, "ms");
	if (s->behaviour == IMAGES || s->behaviour == IMAGES_FAIL)
		env->image_count = 1;
	*out = s;
	return TB_OK;
}

static tb_result create(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	if (s->behaviour == ERROR) {
		snprintf(env->reason, sizeof env->reason, "selftest: planted create failure");
		return TB_ERROR;
	}
	if (s->behaviour == UNSUPPORTED) {
		snprintf(env->reason, sizeof env->reason, "selftest: planted missing feature");
		return TB_NOT_SUPPORTED;
	}
	if (s->behaviour == FLAKY) { /* each attempt is a new process: the file remembers the first */
		const char *marker = getenv("TB_TEST_FLAKY_MARKER");
		if (!marker || !marker[0]) {
			snprintf(env->reason, sizeof env->reason, "selftest: behaviour=flaky needs TB_TEST_FLAKY_MARKER "
				 "(a file path)");
			return TB_ERROR;
		}
		FILE *f = access(marker, F_OK) == 0 ? NULL : fopen(marker, "w");
		s->fail_now = f != NULL;
		if (f)
			fclose(f);
	}
	if (env->image_count) {
		s->second = tb_make_target(dev, &(tb_target_desc){ .width = SECOND_SIZE, .height = SECOND_SIZE });
		if (!s->second.id)
			return tb_case_device_failure(env, dev, "selftest: second target");
	}
	return TB_OK;
}

static const float pass_colour[4] = { 0.25f, 0.5f, 0.75f, 1.0f };
static const float fail_colour[4] = { 0.75f, 0.5f, 0.25f, 1.0f };

/* animate: the clear colour follows the frame's time, in draw and
 * reference alike; animate_stale: the reference ignores it (always frame
 * 0), a planted defect that fails once more than one frame is drawn. */
static void animated(double time_s, float out[4])
{
	int frame = (int)(time_s * TB_FRAME_HZ + 0.5);
	out[0] = (float)(frame % 8) / 8.0f;
	out[1] = 0.5f;
	out[2] = (float)((frame / 8) % 8) / 8.0f;
	out[3] = 1.0f;
}

static tb_result draw(void *sp, tb_device *dev, tb_target target, tb_case_env *env)
{
	state *s = sp;
	if (s->behaviour == CRASH) {
		const char *marker = getenv("TB_TEST_CRASH_MARKER");
		FILE *f = marker && marker[0] ? fopen(marker, "w") : NULL;
		if (f)
			fclose(f);
		raise(SIGSEGV);
	}
	if (s->behaviour == ABORT)
		abort();
	if (s->behaviour == DRAW_ERROR) {
		if (!tb_pass_begin(dev, target, pass_colour))
			return tb_case_device_failure(env, dev, NULL);
		snprintf(env->reason, sizeof env->reason, "selftest: behaviour=draw_error fails inside its pass");
		return TB_ERROR;
	}
	while (s->behaviour == HANG)
		nanosleep(&(struct timespec){ 1, 0 }, NULL);
	if (s->behaviour == SLOW || s->behaviour == DRIFT) {
		long ns = (long)(s->ms * 1e6 * (s->behaviour == DRIFT ? 1 + env->frame / 5.0 : 1));
		nanosleep(&(struct timespec){ ns / 1000000000L, ns % 1000000000L }, NULL);
	}
	float anim[4];
	animated(env->time_s, anim);
	const float *c = s->behaviour == FAIL || s->fail_now			   ? fail_colour
			 : s->behaviour == ANIMATE || s->behaviour == ANIMATE_STALE ? anim
										    : pass_colour;
	if (!tb_pass_begin(dev, target, c) || !tb_pass_end(dev))
		return tb_case_device_failure(env, dev, NULL);
	if (s->second.id && (!tb_pass_begin(dev, s->second, s->behaviour == IMAGES_FAIL ? fail_colour : pass_colour) ||
			     !tb_pass_end(dev)))
		return tb_case_device_failure(env, dev, "selftest: second pass");
	return TB_OK;
}

static tb_result image(void *sp, tb_device *dev, int index, tb_case_image *out, tb_case_env *env)
{
	state *s = sp;
	snprintf(out->name, sizeof out->name, "second%d", index);
	out->width = out->height = SECOND_SIZE;
	out->rendered = malloc(SECOND_SIZE * SECOND_SIZE * 4);
	out->ref = tb_ref_target_create(SECOND_SIZE, SECOND_SIZE);
	if (!out->rendered || !out->ref || !tb_target_read(dev, s->second, out->rendered))
		return tb_case_device_failure(env, dev, "selftest: second image");
	tb_ref_clear(out->ref, pass_colour);
	return TB_OK;
}

static tb_result reference(void *sp, tb_ref_target *ref, tb_case_env *env)
{
	state *s = sp;
	float anim[4];
	animated(s->behaviour == ANIMATE_STALE ? 0.0 : env->time_s, anim);
	tb_ref_clear(ref, s->behaviour == ANIMATE || s->behaviour == ANIMATE_STALE ? anim : pass_colour);
	return TB_OK;
}

static tb_status validate(void *sp, tb_device *dev, tb_case_env *env)
{
	state *s = sp;
	(void)dev;
	if (s->behaviour != VALIDATE_ERROR && s->behaviour != VALIDATE_FAIL && s->behaviour != VALIDATE_WARNING)
		return TB_STATUS_PASS;
	snprintf(env->reason, sizeof env->reason, "selftest: planted %s in validate", tb_status_name(s->behaviour));
	return (tb_status)s->behaviour;
}

static void destroy(void *sp, tb_device *dev)
{
	state *s = sp;
	tb_destroy_target(dev, s->second);
	s->second = (tb_target){ 0 };
}

static void release(void *sp)
{
	free(sp);
}

const tb_technique tb_technique_selftest = {
	.name = "selftest",
	.summary = "harness self-test: plants a failure, crash, hang or error on purpose",
	.options = options,
	.option_count = sizeof options / sizeof options[0],
	.cases = cases,
	.hidden = true,
	.prepare = prepare,
	.create = create,
	.draw = draw,
	.reference = reference,
	.validate = validate,
	.image = image,
	.destroy = destroy,
	.release = release,
};

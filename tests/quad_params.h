/* quad_params.h - the std140 twin of the uniform block of the
 * shaders/test_backend/quad and shaders/test_misuse shaders, shared by
 * the tests that draw them (test_backend.c, test_misuse.c). */
#ifndef TB_TEST_QUAD_PARAMS_H
#define TB_TEST_QUAD_PARAMS_H

typedef struct params {
	float color_mul[4];
	float color_add[4];
	float xform[4]; /* xy: scale, zw: offset of the quad's positions */
	float depth[4]; /* x: clip z */
} params;

#endif

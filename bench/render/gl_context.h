/* gl_context.h - headless OpenGL context providers for the GL backend.
 *
 * Two ways to get a current core-profile context without a window: OSMesa
 * (Mesa's off-screen library, going away upstream) and EGL (surfaceless
 * Mesa platform, else an enumerated EGL device). Both search core 4.5 down
 * to 3.3 and leave the context current; rendering goes into FBOs. A third,
 * OSMesa with the compatibility profile (4.5 down to 3.0), is there for the
 * fixed-function stage. The GL code in backend_gl.c is the same for all;
 * only this part differs.
 */
#ifndef TB_GL_CONTEXT_H
#define TB_GL_CONTEXT_H

#include <glad/gl.h>

#include <stdbool.h>
#include <stddef.h>

/* TB__GL_OSMESA_COMPAT: OSMesa, compatibility profile (fixed function). */
typedef enum { TB__GL_OSMESA, TB__GL_EGL, TB__GL_OSMESA_COMPAT } tb__gl_provider;

typedef struct tb__gl_context tb__gl_context;

/* Creates a context and makes it current. device (EGL only, may be NULL):
 * the index of the EGL device to use, which skips the surfaceless platform.
 * debug asks for a debug context where the provider has one. NULL on
 * failure with the reason in err. */
tb__gl_context *tb__gl_context_create(tb__gl_provider provider, const char *device, bool debug, char *err,
				      size_t errlen);

/* The function loader for gladLoadGLUserPtr (userptr = the context). */
GLADapiproc tb__gl_context_proc(void *ctx, const char *name);

/* A one-line description, e.g. "OSMesa 11.2.0" or "EGL 1.5, surfaceless". */
const char *tb__gl_context_describe(const tb__gl_context *ctx);

/* Releases and destroys the context; NULL is a no-op. */
void tb__gl_context_destroy(tb__gl_context *ctx);

#endif

/* gl_context.c - OSMesa and EGL headless context providers (gl_context.h).
 *
 * OSMesa: OSMesaCreateContextAttribs with the core profile (or, for
 * TB__GL_OSMESA_COMPAT, the compatibility profile), made current on a 1x1
 * dummy buffer (the backend never draws into it). EGL: the Mesa
 * surfaceless platform (eglGetDisplay(EGL_DEFAULT_DISPLAY) fails without
 * EGL_PLATFORM set, so the platform display is asked for explicitly), else
 * the devices of EGL_EXT_device_enumeration one by one; a configless
 * (EGL_KHR_no_config_context) context made current without a surface.
 * Both try core 4.5, 4.4, ... 3.3 and keep the first that works (Mesa returns
 * its highest version for any request; MESA_GL_VERSION_OVERRIDE lowers it);
 * the compatibility profile tries 4.5 ... 3.0 the same way.
 * glad's <glad/gl.h> must come before the platform headers.
 */
#include "bench/render/gl_context.h"

#include <GL/osmesa.h>
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct tb__gl_context {
	tb__gl_provider provider;
	char describe[128];
	/* OSMesa */
	OSMesaContext osmesa;
	unsigned char dummy[4 * 4];
	/* EGL */
	EGLDisplay display;
	EGLContext context;
};

/* Highest first; the compatibility list goes on below 3.3 (the backend
 * itself still needs 3.3 and says so). */
static const int gl_versions[][2] = { { 4, 5 }, { 4, 4 }, { 4, 3 }, { 4, 2 }, { 4, 1 }, { 4, 0 }, { 3, 3 } };
#define GL_VERSION_COUNT (int)(sizeof gl_versions / sizeof gl_versions[0])
static const int compat_versions[][2] = { { 4, 5 }, { 4, 4 }, { 4, 3 }, { 4, 2 }, { 4, 1 },
					  { 4, 0 }, { 3, 3 }, { 3, 2 }, { 3, 1 }, { 3, 0 } };
#define COMPAT_VERSION_COUNT (int)(sizeof compat_versions / sizeof compat_versions[0])

/* --- OSMesa --------------------------------------------------------------- */

static bool osmesa_create(tb__gl_context *c, bool compat, char *err, size_t errlen)
{
	const int(*versions)[2] = compat ? compat_versions : gl_versions;
	int count = compat ? COMPAT_VERSION_COUNT : GL_VERSION_COUNT;
	for (int i = 0; i < count && !c->osmesa; i++) {
		const int attribs[] = {
			OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
			OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, compat ? OSMESA_COMPAT_PROFILE : OSMESA_CORE_PROFILE,
			OSMESA_CONTEXT_MAJOR_VERSION, versions[i][0],
			OSMESA_CONTEXT_MINOR_VERSION, versions[i][1], 0,
		};
		c->osmesa = OSMesaCreateContextAttribs(attribs, NULL);
	}
	if (!c->osmesa) {
		snprintf(err, errlen, "OSMesa: no %s profile context between 4.5 and %s", compat ? "compatibility" : "core",
			 compat ? "3.0" : "3.3");
		return false;
	}
	if (!OSMesaMakeCurrent(c->osmesa, c->dummy, GL_UNSIGNED_BYTE, 1, 1)) {
		snprintf(err, errlen, "OSMesa: OSMesaMakeCurrent on a 1x1 buffer failed");
		return false;
	}
	snprintf(c->describe, sizeof c->describe, "OSMesa %d.%d.%d%s", OSMESA_MAJOR_VERSION, OSMESA_MINOR_VERSION,
		 OSMESA_PATCH_VERSION, compat ? ", compatibility profile" : "");
	return true;
}

/* --- EGL ------------------------------------------------------------------ */

static const char *egl_error_name(EGLint e)
{
	switch (e) {
	case EGL_SUCCESS: return "EGL_SUCCESS";
	case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
	case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
	case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
	case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
	case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
	case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
	case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
	case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
	case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
	case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
	case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
	case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
	case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
	case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
	default: return "unknown EGL error";
	}
}

/* Whole-word search in a space-separated extension string. */
static bool has_word(const char *list, const char *word)
{
	size_t n = strlen(word);
	for (const char *p = list; p && (p = strstr(p, word)) != NULL; p += n)
		if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == 0))
			return true;
	return false;
}

/* Initialises dpy and creates a current core context on it; on failure the
 * display is terminated and the reason appended to why. */
static bool egl_try_display(tb__gl_context *c, EGLDisplay dpy, bool debug, char *why, size_t whylen)
{
	size_t used = strlen(why);
	EGLint major = 0, minor = 0;
	if (dpy == EGL_NO_DISPLAY) {
		snprintf(why + used, whylen - used, "; no display (%s)", egl_error_name(eglGetError()));
		return false;
	}
	if (!eglInitialize(dpy, &major, &minor)) {
		snprintf(why + used, whylen - used, "; eglInitialize failed (%s)", egl_error_name(eglGetError()));
		return false;
	}
	const char *exts = eglQueryString(dpy, EGL_EXTENSIONS);
	if (!has_word(exts, "EGL_KHR_surfaceless_context")) {
		snprintf(why + used, whylen - used, "; display lacks EGL_KHR_surfaceless_context");
		eglTerminate(dpy);
		return false;
	}
	bool create_ctx = major > 1 || minor >= 5 || has_word(exts, "EGL_KHR_create_context");
	if (!create_ctx) {
		snprintf(why + used, whylen - used, "; EGL %d.%d without EGL_KHR_create_context", major, minor);
		eglTerminate(dpy);
		return false;
	}
	EGLConfig config = EGL_NO_CONFIG_KHR;
	if (!has_word(exts, "EGL_KHR_no_config_context") && !has_word(exts, "EGL_MESA_configless_context")) {
		const EGLint want[] = { EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE };
		EGLint n = 0;
		if (!eglChooseConfig(dpy, want, &config, 1, &n) || n < 1) {
			snprintf(why + used, whylen - used, "; no configless contexts and no OpenGL config");
			eglTerminate(dpy);
			return false;
		}
	}
	if (!eglBindAPI(EGL_OPENGL_API)) {
		snprintf(why + used, whylen - used, "; eglBindAPI(EGL_OPENGL_API) failed (%s)",
			 egl_error_name(eglGetError()));
		eglTerminate(dpy);
		return false;
	}
	EGLContext ctx = EGL_NO_CONTEXT;
	EGLint last = EGL_SUCCESS;
	for (int i = 0; i < GL_VERSION_COUNT && ctx == EGL_NO_CONTEXT; i++) {
		EGLint attribs[16], k = 0;
		attribs[k++] = EGL_CONTEXT_MAJOR_VERSION_KHR;
		attribs[k++] = gl_versions[i][0];
		attribs[k++] = EGL_CONTEXT_MINOR_VERSION_KHR;
		attribs[k++] = gl_versions[i][1];
		attribs[k++] = EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR;
		attribs[k++] = EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR;
		if (debug) {
			attribs[k++] = EGL_CONTEXT_FLAGS_KHR;
			attribs[k++] = EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR;
		}
		attribs[k++] = EGL_NONE;
		ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attribs);
		if (ctx == EGL_NO_CONTEXT)
			last = eglGetError();
	}
	if (ctx == EGL_NO_CONTEXT) {
		snprintf(why + used, whylen - used, "; no core profile context between 4.5 and 3.3 (%s)",
			 egl_error_name(last));
		eglTerminate(dpy);
		return false;
	}
	if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
		snprintf(why + used, whylen - used, "; eglMakeCurrent without a surface failed (%s)",
			 egl_error_name(eglGetError()));
		eglDestroyContext(dpy, ctx);
		eglTerminate(dpy);
		return false;
	}
	c->display = dpy;
	c->context = ctx;
	return true;
}

static bool egl_create(tb__gl_context *c, const char *device, bool debug, char *err, size_t errlen)
{
	const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
	if (!client) {
		snprintf(err, errlen, "EGL: no client extensions (EGL_EXT_client_extensions missing)");
		return false;
	}
	PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
		(PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
	if (!has_word(client, "EGL_EXT_platform_base") || !get_display) {
		snprintf(err, errlen, "EGL: EGL_EXT_platform_base is missing");
		return false;
	}
	char why[400] = "";
	if (!device && has_word(client, "EGL_MESA_platform_surfaceless")) {
		snprintf(why, sizeof why, "surfaceless platform");
		EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
		if (egl_try_display(c, dpy, debug, why, sizeof why)) {
			snprintf(c->describe, sizeof c->describe, "EGL %s, surfaceless platform",
				 eglQueryString(dpy, EGL_VERSION));
			return true;
		}
	} else if (!device) {
		snprintf(why, sizeof why, "no EGL_MESA_platform_surfaceless");
	}
	PFNEGLQUERYDEVICESEXTPROC query_devices = (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress("eglQueryDevicesEXT");
	if (!has_word(client, "EGL_EXT_platform_device") || !query_devices) {
		snprintf(err, errlen, "EGL: %s%sno EGL_EXT_platform_device / eglQueryDevicesEXT", why,
			 why[0] ? "; " : "");
		return false;
	}
	EGLDeviceEXT devices[16];
	EGLint count = 0;
	if (!query_devices(16, devices, &count) || count < 1) {
		snprintf(err, errlen, "EGL: %s%sno EGL devices (%s)", why, why[0] ? "; " : "",
			 egl_error_name(eglGetError()));
		return false;
	}
	int only = -1;
	if (device) {
		char *end = NULL;
		long v = strtol(device, &end, 10);
		if (!end || *end || v < 0 || v >= count) {
			snprintf(err, errlen, "EGL: device '%s' is not an index 0..%d", device, count - 1);
			return false;
		}
		only = (int)v;
	}
	for (int i = 0; i < count; i++) {
		if (only >= 0 && i != only)
			continue;
		size_t used = strlen(why);
		snprintf(why + used, sizeof why - used, "%sdevice %d", used ? "; " : "", i);
		EGLDisplay dpy = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], NULL);
		if (egl_try_display(c, dpy, debug, why, sizeof why)) {
			snprintf(c->describe, sizeof c->describe, "EGL %s, device %d of %d",
				 eglQueryString(dpy, EGL_VERSION), i, count);
			return true;
		}
	}
	snprintf(err, errlen, "EGL: %s", why);
	return false;
}

/* --- common --------------------------------------------------------------- */

tb__gl_context *tb__gl_context_create(tb__gl_provider provider, const char *device, bool debug, char *err,
				      size_t errlen)
{
	tb__gl_context *c = calloc(1, sizeof *c);
	if (!c) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	c->provider = provider;
	c->display = EGL_NO_DISPLAY;
	c->context = EGL_NO_CONTEXT;
	bool ok;
	if (provider == TB__GL_OSMESA || provider == TB__GL_OSMESA_COMPAT) {
		if (device) {
			snprintf(err, errlen, "OSMesa has no devices to choose from (device '%s')", device);
			ok = false;
		} else {
			ok = osmesa_create(c, provider == TB__GL_OSMESA_COMPAT, err, errlen);
		}
	} else {
		ok = egl_create(c, device, debug, err, errlen);
	}
	if (!ok) {
		tb__gl_context_destroy(c);
		return NULL;
	}
	return c;
}

GLADapiproc tb__gl_context_proc(void *ctx, const char *name)
{
	const tb__gl_context *c = ctx;
	if (c->provider == TB__GL_OSMESA || c->provider == TB__GL_OSMESA_COMPAT)
		return (GLADapiproc)OSMesaGetProcAddress(name);
	return (GLADapiproc)eglGetProcAddress(name);
}

const char *tb__gl_context_describe(const tb__gl_context *ctx)
{
	return ctx->describe;
}

void tb__gl_context_destroy(tb__gl_context *c)
{
	if (!c)
		return;
	if (c->osmesa) {
		OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
		OSMesaDestroyContext(c->osmesa);
	}
	if (c->display != EGL_NO_DISPLAY) {
		eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
		if (c->context != EGL_NO_CONTEXT)
			eglDestroyContext(c->display, c->context);
		eglTerminate(c->display);
	}
	free(c);
}

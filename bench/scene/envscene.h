/* envscene.h - the scene the environment-mapping techniques share (issue 9):
 * the environment as a function of direction, the six cube faces and the
 * sphere map made from it, the reflector (a sphere or a torus) as a ray
 * target, and the ray-traced ideal image the techniques are judged against.
 *
 * What: the environment is defined once, here, in C: a sky gradient above
 * the horizon and a ground gradient below, a sun, latitude/longitude lines
 * every 30 degrees, and each cube face's ID tint with a square marker near
 * each of its four corners, one colour per corner, so that a wrong face, a
 * flipped or rotated face or a wrong seam shows in an image. The cube faces
 * and the sphere map are images of that function; the ideal evaluates it
 * directly along the reflected rays. Pure C: no device, no image files.
 *
 *   float rgb[3];
 *   tb_env_color((const float[3]){ 0, 1, 0 }, rgb);          // the zenith
 *
 *   uint8_t *faces[6];                                         // +X,-X,+Y,-Y,+Z,-Z
 *   for (int f = 0; f < 6; f++)
 *   	faces[f] = malloc((size_t)n * n * 4);
 *   tb_env_cube_faces(n, faces);
 *
 *   tb_env_reflector torus = { .shape = TB_ENV_TORUS, .radius = 1, .minor_radius = 0.35f };
 *   tb_camera cam = tb_camera_make(&(tb_camera_desc){ .eye = { 0, 1.5f, 3 } });
 *   uint8_t *img = malloc((size_t)w * h * 4);
 *   char err[128];
 *   if (!tb_env_ideal(&(tb_env_ideal_desc){ .reflector = &torus, .view_proj = cam.view_proj,
 *   		.eye = { 0, 1.5f, 3 }, .width = w, .height = h, .mix = 0.7f }, img, err, sizeof err))
 *   	... err says why ...
 *
 * Images are RGBA8, alpha 255, rows packed (4 bytes a texel, no padding).
 * Cube faces and the sphere map: texel (i, j) at (j * n + i) * 4, j = 0 the
 * row at t = 0. Ideal images: row 0 the bottom (NDC y = -1), as the
 * reference's images. Every texel of a cube face or the sphere map is the
 * mean of TB_ENV_SUPERSAMPLE x TB_ENV_SUPERSAMPLE directions at the centres
 * of a regular grid of sub-texels, so that small maps are not aliased.
 *
 * Ownership: nothing here allocates; the caller owns every buffer passed in.
 * All functions are pure (no state between calls), safe to call from
 * several threads at once.
 */
#ifndef TB_ENVSCENE_H
#define TB_ENVSCENE_H

#include "bench/ref/mathx.h"
#include "bench/ref/sample.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Sub-texels per axis of a cube-face or sphere-map texel. */
#define TB_ENV_SUPERSAMPLE 4
/* The largest cube face or sphere map, and the largest ideal, per axis. */
#define TB_ENV_MAX_SIZE 16384

/* Each cube face's ID colour (face order +X,-X,+Y,-Y,+Z,-Z: red, cyan,
 * green, magenta, blue, yellow) and its weight: the environment's final
 * colour is (1 - TB_ENV_TINT_WEIGHT) * colour + TB_ENV_TINT_WEIGHT * tint of
 * the face that the direction selects (Table 8.19, ties as
 * tb_ref_cube_face: z over y over x). A verifier can take the tint back
 * out to compare colours across a seam. */
#define TB_ENV_TINT_WEIGHT 0.3f
extern const float tb_env_face_tint[6][3];

/* The corner markers: on every face, the square [TB_ENV_MARK_LO,
 * TB_ENV_MARK_HI]^2 of face coordinates measured from each corner inward
 * takes the corner's colour before the tint: tb_env_mark_color[c] with c =
 * (s > 1/2) + 2 (t > 1/2), so white at (s, t) = (0, 0), black at (1, 0),
 * orange at (0, 1), violet at (1, 1). */
#define TB_ENV_MARK_LO 0.06f
#define TB_ENV_MARK_HI 0.16f
extern const float tb_env_mark_color[4][3];

/* The sun: a disc of full brightness within TB_ENV_SUN_CORE_DEG of
 * tb_env_sun_dir (unit; 40 degrees above the horizon, 20 degrees from +z
 * towards +x), fading smoothly into the sky out to TB_ENV_SUN_EDGE_DEG. */
#define TB_ENV_SUN_CORE_DEG 2.5
#define TB_ENV_SUN_EDGE_DEG 4.0
extern const float tb_env_sun_dir[3];

/* The environment seen along world-space direction dir (any length; the
 * zero vector or a non-finite one gives black). rgb in [0, 1]: the sky
 * (y > 0: horizon pale blue to zenith deep blue, linear in y) or the
 * ground (y < 0: brown to dark brown, linear in -y), the sun over it, lines
 * of latitude at -60, -30, 0, 30 and 60 degrees and of longitude every 30
 * degrees from +x (up to 80 degrees of latitude) 1 degree wide and dark
 * (the colour times 0.25), the corner markers, then the face tint. The
 * horizon, the lines, the markers and the tint change abruptly by design. */
void tb_env_color(const float dir[3], float rgb[3]);

/* Fills the six caller-allocated n x n RGBA8 images faces[0..5] (order
 * +X,-X,+Y,-Y,+Z,-Z): texel (i, j) is the mean of tb_env_color over the
 * TB_ENV_SUPERSAMPLE^2 directions tb_ref_cube_face_dir(f, (i + (a + 1/2) / S) /
 * n, (j + (b + 1/2) / S) / n), a, b in 0..S-1, S = TB_ENV_SUPERSAMPLE,
 * rounded to 8 bits. False (nothing written) when n is outside 1 ..
 * TB_ENV_MAX_SIZE or a pointer is NULL. Cost: 6 n^2 S^2 evaluations of
 * tb_env_color. */
bool tb_env_cube_faces(int n, uint8_t *faces[6]);

/* The inverse of the sphere map (SPEC.md "Sphere map", tb_ref_sphere_map_st)
 * for the front view (eye space = world space): the unit reflection vector
 * r whose sphere-map coordinates are st. With x = 2s - 1, y = 2t - 1 and
 * z = sqrt(1 - x^2 - y^2) (the normal of the mirror sphere the map shows),
 * r = (2zx, 2zy, 2z^2 - 1). Outside the unit disc of (x, y) (the map's
 * corners) returns false and r = (0, 0, -1), the limit at the rim. */
bool tb_env_sphere_dir(const float st[2], float r[3]);

/* Fills the caller-allocated n x n RGBA8 sphere map out: texel (i, j) is
 * the mean of tb_env_color over tb_env_sphere_dir of the
 * TB_ENV_SUPERSAMPLE^2 sub-texel centres, as for the cube faces; a
 * sub-texel outside the disc takes the colour of r = (0, 0, -1), the rim's
 * limit (so filtering at the rim does not blend in black). False (nothing
 * written) when n is outside 1 .. TB_ENV_MAX_SIZE or out is NULL. */
bool tb_env_sphere_map(int n, uint8_t *out);

/* The reflector: a sphere, or a torus whose ring lies in the x-z plane
 * around the y axis (as tb_mesh_torus), at center, not rotated. */
typedef enum { TB_ENV_SPHERE, TB_ENV_TORUS } tb_env_shape;

typedef struct tb_env_reflector {
	tb_env_shape shape;
	float radius;        /* the sphere's radius, or the torus's ring radius */
	float minor_radius;  /* the torus's tube, 0 < minor_radius < radius */
	float center[3];     /* world position */
} tb_env_reflector;

/* The nearest hit t > 0 of the ray o + t d (d any non-zero length; t in
 * units of d) with the reflector, the unit outward normal there and the
 * texture coordinate (s, t) the mesh builders give that point
 * (tb_mesh_sphere, tb_mesh_torus, repeat 1): s in [0, 1) once around the y
 * axis from +x towards -z; on the sphere t in [0, 1] from the south pole,
 * on the torus t in [0, 1) around the tube from the outer equator, then
 * up. n and st may be NULL. False when the ray misses, d is zero or the
 * reflector is invalid (a size not > 0, a torus tube not less than its
 * ring). Computed in double: the sphere by its quadratic, the torus by its
 * quartic on the part of the ray inside the torus's bounding sphere, the
 * real roots isolated between the roots of its derivatives (themselves
 * found the same way) and each refined by bracketed Newton steps; only a
 * ray that exactly grazes the surface (a double root) can be missed. */
bool tb_env_hit(const tb_env_reflector *r, const float o[3], const float d[3], float *t, float n[3], float st[2]);

/* Objects near the reflector (cem_dynamic's moving balls): spheres of a
 * plain colour lit by the sun, rgb * (A + (1 - A) max(n . sun, 0)) at unit
 * normal n, A = TB_ENV_BALL_AMBIENT (tb_env_ball_shade; the GLSL of
 * shaders/cem_dynamic/ball.frag is its twin). */
#define TB_ENV_BALL_AMBIENT 0.35f
#define TB_ENV_MAX_BALLS 16
typedef struct tb_env_ball {
	float center[3];
	float radius;
	float rgb[3];
} tb_env_ball;

void tb_env_ball_shade(const float rgb[3], const float n[3], float out[3]);

/* The ideal image of the reflector in the environment at infinity.
 * For each pixel of a width x height image (row 0 the bottom, NDC y = -1),
 * ss x ss rays at the centres of an ss x ss grid of sub-pixels: the NDC
 * point (x, y) of a sub-pixel is unprojected at z = -1 and z = 1 through the
 * inverse of view_proj, the ray starts at eye and runs along far - near (d,
 * unit). A ray that hits the reflector at a point of normal n and texture
 * coordinate st takes mix * env(R) + (1 - mix) * base(st), R = reflect(d,
 * n), env = tb_env_color, base the caller's function (NULL: black); a ray
 * that misses takes background (RGB), or env(d) where background is NULL.
 * The pixel is the mean of its rays (coverage per ray: antialiased edges),
 * rounded to 8 bits, alpha 255.
 * The torus's concave inner side reflects rays onto the torus itself: the
 * true reflection there shows the torus, which environment mapping at
 * infinity cannot give. The ideal ignores that (one bounce to the
 * environment, what the techniques approximate) unless second_bounce: then
 * a reflected ray that hits the reflector again takes that point's colour,
 * mix * env(R2) + (1 - mix) * base(st2), R2 the second reflection, which
 * goes to the environment whatever it meets (at most two bounces).
 * Near objects (balls): a primary ray or a first reflected ray that meets
 * a ball before anything else takes its colour (tb_env_ball_shade with the
 * exact normal); that is what a dynamic cube map, rendered from the
 * reflector's centre rather than from each surface point, approximates.
 * Zero means default: ss 0 is 4. */
typedef struct tb_env_ideal_desc {
	const tb_env_reflector *reflector;
	tb_mat4 view_proj;       /* projection * view (tb_camera.view_proj) */
	float eye[3];            /* the camera's position: on the ray of every pixel (checked at the centre) */
	int width, height;       /* 1 .. TB_ENV_MAX_SIZE */
	int ss;                  /* rays per pixel axis, 1 .. 16; 0: 4 */
	float mix;               /* reflection factor, 0 .. 1 */
	void (*base)(const void *ctx, const float st[2], float rgb[3]); /* the base texture, or NULL: black */
	const void *base_ctx;    /* passed to base */
	const float *background; /* RGB of the rays that miss, or NULL: the environment */
	bool second_bounce;      /* reflections of the reflector in itself (see above) */
	const tb_ref_texture *env_cube; /* the environment as six faces (a user's set) looked up at level 0,
					 * bilinear, seamless; NULL: the environment function */
	const tb_env_ball *balls; /* near objects, ball_count of them (0 .. TB_ENV_MAX_BALLS) */
	int ball_count;
} tb_env_ideal_desc;

/* Fills out (width * height RGBA8) with the ideal of d. False, out
 * untouched and a short reason in err (errlen bytes; err may be NULL when
 * errlen is 0), for a NULL pointer, a value out of range, an invalid
 * reflector, a singular view_proj, or an eye that is not on the centre
 * pixel's ray (view_proj and eye from different cameras). */
bool tb_env_ideal(const tb_env_ideal_desc *d, uint8_t *out, char *err, size_t errlen);

#endif

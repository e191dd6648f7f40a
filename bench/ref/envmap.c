/* envmap.c - reflection vector and sphere-map coordinates (envmap.h,
 * ../shared/SPEC.md "Sphere map"). Computed in double and rounded to float
 * once (the reflection by mathx.h's tb_vec3_reflect), so the float inputs'
 * own precision is all that limits the result.
 */
#include "bench/ref/envmap.h"

#include "bench/ref/mathx.h"

#include <math.h>

/* The one reflect of the reference: tb_vec3_reflect, on arrays. */
void tb_ref_reflect(const float i[3], const float n[3], float r[3])
{
	tb_vec3_store(tb_vec3_reflect(tb_vec3_load(i), tb_vec3_load(n)), r);
}

void tb_ref_sphere_map_st(const float r[3], float st[2])
{
	double z = (double)r[2] + 1.0;
	double m = 2.0 * sqrt((double)r[0] * r[0] + (double)r[1] * r[1] + z * z);
	if (!(m > 0.0)) { /* r = (0, 0, -1): the rim point approached from +x */
		st[0] = 1.0f;
		st[1] = 0.5f;
		return;
	}
	st[0] = (float)(r[0] / m + 0.5);
	st[1] = (float)(r[1] / m + 0.5);
}

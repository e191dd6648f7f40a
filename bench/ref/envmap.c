/* envmap.c - reflection vector and sphere-map coordinates (envmap.h,
 * ../shared/SPEC.md "Sphere map"). Computed in double and rounded to float
 * once, so the float inputs' own precision is all that limits the result.
 */
#include "envmap.h"

#include <math.h>

void tb_ref_reflect(const float i[3], const float n[3], float r[3])
{
	double d = (double)n[0] * i[0] + (double)n[1] * i[1] + (double)n[2] * i[2];
	for (int k = 0; k < 3; k++)
		r[k] = (float)(i[k] - 2.0 * d * n[k]);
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

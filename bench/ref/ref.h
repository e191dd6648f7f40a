/* ref.h - the one header of bench/ref/ that other rooms include:
 * the CPU reference: sampling rules, rasterizer, interval arithmetic, meshes, camera and math, mip chains, environment maps. */
#ifndef TB_REF_ROOM_H
#define TB_REF_ROOM_H

#include "bench/ref/sample.h"
#include "bench/ref/raster.h"
#include "bench/ref/interval.h"
#include "bench/ref/mathx.h"
#include "bench/ref/mesh.h"
#include "bench/ref/mipgen.h"
#include "bench/ref/envmap.h"
#include "bench/ref/ideal.h"
#include "bench/ref/bc.h"

#endif

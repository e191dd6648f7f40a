/* io.h - the one header of bench/io/ that other rooms include:
 * images in and out, and user inputs. */
#ifndef TB_IO_ROOM_H
#define TB_IO_ROOM_H

#include "bench/io/image.h"
#include "bench/io/inputs.h"

#endif

// squish_shim.cpp - libsquish's decoder (C++) for the C differential test
// of the reference's block decoders (tests/test_bc.c). Not part of
// texbench: the reference must not lean on the decoder it is checked against.
#include <squish.h>
#include <stdint.h>

extern "C" {
// format: 1 BC1 (DXT1), 2 BC2 (DXT3), 3 BC3 (DXT5); out: 16 RGBA8 texels.
void tb_test_squish_decode(const uint8_t *block, int format, uint8_t out[64])
{
	int flags = format == 1 ? squish::kDxt1 : format == 2 ? squish::kDxt3 : squish::kDxt5;
	squish::Decompress(out, block, flags);
}
}

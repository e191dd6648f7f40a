/* bc.h - the reference's decoders of block-compressed texels (issue 24):
 * BC1 to BC5 (S3TC and RGTC), written from the Khronos Data Format
 * Specification 1.3, chapters 18 "S3TC Compressed Texture Image Formats"
 * and 19 "RGTC Compressed Texture Image Formats".
 *
 * Each decodes one 4x4 block into its 16 texels, row by row (texel
 * x + 4 y), RGBA in [0, 1] as the specification defines them: endpoints
 * as unsigned normalized values (a 5-bit red r stands for r / 31), the
 * interpolated palette entries as exact real mixes of them ((2 c0 + c1) /
 * 3, ...). A device stores and filters those with some rounding of its
 * own: the specification leaves the interpolation's precision to the
 * implementation, so a verifier compares a device's decoding within a
 * tolerance, never bit for bit. tests/test_bc.c checks these against
 * libsquish's decoder (8-bit, truncating its interpolation) on random
 * blocks.
 *
 *   float texels[16][4];
 *   tb_bc1_decode(block8, true, texels);   // BC1 with its one-bit alpha
 *   tb_bc3_decode(block16, texels);
 *
 * Blocks are little-endian bytes as stored (8 bytes for BC1 and BC4, 16
 * for BC2, BC3 and BC5). Pure functions, no state.
 */
#ifndef TB_REF_BC_H
#define TB_REF_BC_H

#include <stdbool.h>
#include <stdint.h>

/* BC1 (DXT1): colour0 and colour1 RGB565, then 2-bit codes. When colour0
 * > colour1 (as 16-bit integers) four colours: c0, c1, (2 c0 + c1) / 3,
 * (c0 + 2 c1) / 3; otherwise three and black: c0, c1, (c0 + c1) / 2, and
 * code 3 black, transparent (alpha 0) in BC1 RGBA (with_alpha), opaque in
 * BC1 RGB. (DFS 18.1) */
void tb_bc1_decode(const uint8_t block[8], bool with_alpha, float out[16][4]);
/* BC2 (DXT3): 4-bit explicit alpha per texel (a / 15), then a BC1 colour
 * block always in four-colour mode. (DFS 18.2) */
void tb_bc2_decode(const uint8_t block[16], float out[16][4]);
/* BC3 (DXT5): a BC4-like alpha block, then a four-colour BC1 block. (DFS 18.3) */
void tb_bc3_decode(const uint8_t block[16], float out[16][4]);
/* BC4 unsigned (RGTC1): red from two 8-bit endpoints and 3-bit codes;
 * red0 > red1: eight values, red0, red1 and six mixes ((6 r0 + r1) / 7 ...);
 * otherwise six, red0, red1, four mixes ((4 r0 + r1) / 5 ...), 0 and 1.
 * Green and blue 0, alpha 1. (DFS 19.1) */
void tb_bc4_decode(const uint8_t block[8], float out[16][4]);
/* BC5 unsigned (RGTC2): two BC4 blocks, red then green; blue 0, alpha 1. (DFS 19.3) */
void tb_bc5_decode(const uint8_t block[16], float out[16][4]);

#endif

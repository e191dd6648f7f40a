/* bc.c - BC1 to BC5 block decoders (bench/ref/bc.h). */
#include "bench/ref/bc.h"

static unsigned u16_at(const uint8_t *p)
{
	return (unsigned)p[0] | (unsigned)p[1] << 8;
}

/* An RGB565 value as unsigned normalized red, green, blue. */
static void rgb565(unsigned v, float c[3])
{
	c[0] = (float)(v >> 11) / 31.0f;
	c[1] = (float)(v >> 5 & 63) / 63.0f;
	c[2] = (float)(v & 31) / 31.0f;
}

/* A BC1 colour block; four_always: BC2's and BC3's, whose colour0 <=
 * colour1 still means four colours. */
static void colour_block(const uint8_t b[8], bool four_always, bool with_alpha, float out[16][4])
{
	unsigned v0 = u16_at(b), v1 = u16_at(b + 2);
	float pal[4][4];
	rgb565(v0, pal[0]);
	rgb565(v1, pal[1]);
	bool four = four_always || v0 > v1;
	for (int c = 0; c < 3; c++) {
		if (four) {
			pal[2][c] = (2 * pal[0][c] + pal[1][c]) / 3;
			pal[3][c] = (pal[0][c] + 2 * pal[1][c]) / 3;
		} else {
			pal[2][c] = (pal[0][c] + pal[1][c]) / 2;
			pal[3][c] = 0;
		}
	}
	pal[0][3] = pal[1][3] = pal[2][3] = 1;
	pal[3][3] = !four && with_alpha ? 0 : 1;
	uint32_t codes = (uint32_t)b[4] | (uint32_t)b[5] << 8 | (uint32_t)b[6] << 16 | (uint32_t)b[7] << 24;
	for (int i = 0; i < 16; i++)
		for (int c = 0; c < 4; c++)
			out[i][c] = pal[codes >> (2 * i) & 3][c];
}

/* A BC4 block's 16 values (BC3's alpha, BC4's red, BC5's red and green). */
static void value_block(const uint8_t b[8], float v[16])
{
	float e0 = b[0] / 255.0f, e1 = b[1] / 255.0f, pal[8] = { e0, e1 };
	if (b[0] > b[1]) {
		for (int k = 1; k <= 6; k++)
			pal[k + 1] = ((7 - k) * e0 + k * e1) / 7;
	} else {
		for (int k = 1; k <= 4; k++)
			pal[k + 1] = ((5 - k) * e0 + k * e1) / 5;
		pal[6] = 0;
		pal[7] = 1;
	}
	uint64_t codes = 0;
	for (int k = 0; k < 6; k++)
		codes |= (uint64_t)b[2 + k] << (8 * k);
	for (int i = 0; i < 16; i++)
		v[i] = pal[codes >> (3 * i) & 7];
}

void tb_bc1_decode(const uint8_t block[8], bool with_alpha, float out[16][4])
{
	colour_block(block, false, with_alpha, out);
}

void tb_bc2_decode(const uint8_t block[16], float out[16][4])
{
	colour_block(block + 8, true, false, out);
	for (int i = 0; i < 16; i++)
		out[i][3] = (float)(block[i / 2] >> (4 * (i & 1)) & 15) / 15.0f;
}

void tb_bc3_decode(const uint8_t block[16], float out[16][4])
{
	float a[16];
	colour_block(block + 8, true, false, out);
	value_block(block, a);
	for (int i = 0; i < 16; i++)
		out[i][3] = a[i];
}

void tb_bc4_decode(const uint8_t block[8], float out[16][4])
{
	float r[16];
	value_block(block, r);
	for (int i = 0; i < 16; i++) {
		out[i][0] = r[i];
		out[i][1] = out[i][2] = 0;
		out[i][3] = 1;
	}
}

void tb_bc5_decode(const uint8_t block[16], float out[16][4])
{
	float r[16], g[16];
	value_block(block, r);
	value_block(block + 8, g);
	for (int i = 0; i < 16; i++) {
		out[i][0] = r[i];
		out[i][1] = g[i];
		out[i][2] = 0;
		out[i][3] = 1;
	}
}

/* test_bc.c [BLOCKS] - the reference's BC1 to BC5 decoders (bench/ref/bc.h)
 * against libsquish's, on random blocks (default a million of each format;
 * scripts/bc_differential.sh asks for 50 million).
 *
 * libsquish expands RGB565 endpoints by replicating their high bits into
 * 8 bits and mixes them in integers, truncating ((2 c0 + c1) / 3); the
 * reference keeps the specification's exact values (DFS 18.1: r / 31,
 * exact mixes). The two agree to within 1.5 of 255 on a colour (half a
 * step from the replication, under one from the truncation) and 1 on an
 * alpha or RGTC value (8-bit endpoints, truncation alone), and exactly on
 * which palette entry a texel takes: a decoder that reads a block wrongly
 * (codes in the wrong order, BC1's three-colour mode ignored, an
 * endpoint's byte order swapped) is off by far more, which the planted
 * decoders below show. BC4 and BC5 are checked against squish's BC3 alpha
 * decoder (the same block layout: DFS 19.1 is 18.3's alpha). Whole blocks
 * of extremes are added to the random ones: equal endpoints (three-colour
 * mode's edge), 0 and 0xFFFF, and every code.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/ref/ref.h"
#include "check.h"

void tb_test_squish_decode(const uint8_t *block, int format, uint8_t out[64]);

static uint64_t rng = 0x9E3779B97F4A7C15ull;

static uint8_t next_byte(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return (uint8_t)(rng >> 24);
}

/* The largest difference (of 255) between a decoding and squish's 8-bit
 * one over the channels in [c0, c1). */
static double worst(const float ref[16][4], const uint8_t sq[64], int c0, int c1)
{
	double w = 0;
	for (int i = 0; i < 16; i++)
		for (int c = c0; c < c1; c++)
			w = fmax(w, fabs(ref[i][c] * 255.0 - sq[i * 4 + c]));
	return w;
}

/* BC4 as squish's BC3 alpha: the block in the alpha half, colour zero. */
static void squish_bc4(const uint8_t b[8], uint8_t out[64])
{
	uint8_t dxt5[16] = { 0 };
	memcpy(dxt5, b, 8);
	tb_test_squish_decode(dxt5, 3, out);
}

/* Planted decoders that a differential test must catch. */
static void bc1_four_always(const uint8_t b[8], float out[16][4])
{
	uint8_t swapped[16] = { 0 };
	memcpy(swapped + 8, b, 8);
	tb_bc2_decode(swapped, out); /* BC2's colour: four colours whatever the endpoints say */
	for (int i = 0; i < 16; i++)
		out[i][3] = 1;
}

static void bc1_codes_reversed(const uint8_t b[8], float out[16][4])
{
	uint8_t r[8];
	memcpy(r, b, 4);
	for (int k = 0; k < 4; k++)
		r[4 + k] = b[7 - k];
	tb_bc1_decode(r, true, out);
}

int main(int argc, char **argv)
{
	long n = argc > 1 ? atol(argv[1]) : 1000000;
	double w1 = 0, w2c = 0, w2a = 0, w3c = 0, w3a = 0, w4 = 0, w5 = 0;
	long planted_four = 0, planted_codes = 0, three_colour = 0;
	for (long k = 0; k < n + 64; k++) {
		uint8_t b[16];
		for (int i = 0; i < 16; i++)
			b[i] = next_byte();
		if (k >= n) { /* the edges: equal endpoints, all zero, all ones, each code everywhere */
			int e = (int)(k - n);
			memset(b, (e & 1) ? 0xFF : 0x00, 16);
			if (e & 2)
				b[2] = b[0], b[3] = b[1], b[10] = b[8], b[11] = b[9]; /* colour0 == colour1 */
			memset(b + 4, (uint8_t)(0x55 * (e >> 2 & 3)), 4);
			memset(b + 12, (uint8_t)(0x55 * (e >> 4 & 3)), 4);
		}
		float ref[16][4], bad[16][4];
		uint8_t sq[64], sq2[64];
		/* BC1 with its alpha (squish decodes DXT1 with the one-bit alpha) */
		tb_bc1_decode(b, true, ref);
		tb_test_squish_decode(b, 1, sq);
		w1 = fmax(w1, worst(ref, sq, 0, 4));
		three_colour += (b[0] | b[1] << 8) <= (b[2] | b[3] << 8);
		bc1_four_always(b, bad);
		planted_four += worst(bad, sq, 0, 4) > 1.5;
		bc1_codes_reversed(b, bad);
		planted_codes += worst(bad, sq, 0, 4) > 1.5;
		/* BC2, BC3 */
		tb_bc2_decode(b, ref);
		tb_test_squish_decode(b, 2, sq);
		w2c = fmax(w2c, worst(ref, sq, 0, 3));
		w2a = fmax(w2a, worst(ref, sq, 3, 4));
		tb_bc3_decode(b, ref);
		tb_test_squish_decode(b, 3, sq);
		w3c = fmax(w3c, worst(ref, sq, 0, 3));
		w3a = fmax(w3a, worst(ref, sq, 3, 4));
		/* BC4, BC5 through squish's BC3 alpha */
		tb_bc4_decode(b, ref);
		squish_bc4(b, sq);
		for (int i = 0; i < 16; i++)
			w4 = fmax(w4, fabs(ref[i][0] * 255.0 - sq[i * 4 + 3]));
		tb_bc5_decode(b, ref);
		squish_bc4(b + 8, sq2);
		for (int i = 0; i < 16; i++)
			w5 = fmax(w5, fmax(fabs(ref[i][0] * 255.0 - sq[i * 4 + 3]), fabs(ref[i][1] * 255.0 - sq2[i * 4 + 3])));
	}
	printf("%ld random blocks of each format and 64 edge blocks; the largest differences from libsquish (of 255): "
	       "BC1 %.3f, BC2 colour %.3f alpha %.3f, BC3 colour %.3f alpha %.3f, BC4 %.3f, BC5 %.3f\n", n, w1, w2c, w2a,
	       w3c, w3a, w4, w5);
	CHECK(w1 <= 1.5 && w2c <= 1.5 && w3c <= 1.5, "colours within 1.5 of 255 (half a step of 5-bit replication and "
	      "one of truncation): BC1 %.3f, BC2 %.3f, BC3 %.3f", w1, w2c, w3c);
	CHECK(w2a <= 0.5, "BC2's 4-bit alpha: %.3f (a / 15, exact in 8 bits by replication)", w2a);
	CHECK(w3a < 1 && w4 < 1 && w5 < 1, "alpha and RGTC values within the truncation's 1: BC3 %.3f, BC4 %.3f, BC5 %.3f",
	      w3a, w4, w5);
	CHECK(three_colour > n / 3, "random blocks exercise BC1's three-colour mode (%ld of %ld)", three_colour, n);
	/* each planted fault is found in the blocks where it matters */
	CHECK(planted_four > n / 4, "BC1's three-colour mode ignored: caught in %ld blocks", planted_four);
	CHECK(planted_codes > n * 9 / 10, "BC1's codes in reverse order: caught in %ld blocks", planted_codes);
	return check_summary();
}

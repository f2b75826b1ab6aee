/* AVX-512 helpers shared by the pair kernel (pairs.c), the list build (neighbor.c) and the
 * grains' records (grains.c).
 * Included only where __AVX512F__ is defined. */
#ifndef TUMBLE_ENGINE_AVX512_H
#define TUMBLE_ENGINE_AVX512_H

#include <immintrin.h>
#include <stddef.h>
#include <stdint.h>

/* The 8 x 8 transpose of doubles: out[c] lane k = in[k] lane c (pairs of rows interleaved, then
 * quads, then halves). Grains' records to columns (the pair pass) or rows to records (the copy). */
static inline void tb_transpose8_pd(const __m512d in[8], __m512d out[8]) {
  const __m512d a0 = _mm512_unpacklo_pd(in[0], in[1]), a1 = _mm512_unpackhi_pd(in[0], in[1]);
  const __m512d a2 = _mm512_unpacklo_pd(in[2], in[3]), a3 = _mm512_unpackhi_pd(in[2], in[3]);
  const __m512d a4 = _mm512_unpacklo_pd(in[4], in[5]), a5 = _mm512_unpackhi_pd(in[4], in[5]);
  const __m512d a6 = _mm512_unpacklo_pd(in[6], in[7]), a7 = _mm512_unpackhi_pd(in[6], in[7]);
  const __m512i ia = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i ib = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  /* b0: columns 0 (low half) and 4 (high half) of rows 0-3; b1: 2 and 6; b2: 1 and 5; b3: 3, 7 */
  const __m512d b0 = _mm512_permutex2var_pd(a0, ia, a2), b1 = _mm512_permutex2var_pd(a0, ib, a2);
  const __m512d b2 = _mm512_permutex2var_pd(a1, ia, a3), b3 = _mm512_permutex2var_pd(a1, ib, a3);
  const __m512d c0 = _mm512_permutex2var_pd(a4, ia, a6), c1 = _mm512_permutex2var_pd(a4, ib, a6);
  const __m512d c2 = _mm512_permutex2var_pd(a5, ia, a7), c3 = _mm512_permutex2var_pd(a5, ib, a7);
  out[0] = _mm512_shuffle_f64x2(b0, c0, 0x44), out[4] = _mm512_shuffle_f64x2(b0, c0, 0xEE);
  out[2] = _mm512_shuffle_f64x2(b1, c1, 0x44), out[6] = _mm512_shuffle_f64x2(b1, c1, 0xEE);
  out[1] = _mm512_shuffle_f64x2(b2, c2, 0x44), out[5] = _mm512_shuffle_f64x2(b2, c2, 0xEE);
  out[3] = _mm512_shuffle_f64x2(b3, c3, 0x44), out[7] = _mm512_shuffle_f64x2(b3, c3, 0xEE);
}

/* 8 grains' x, y, z, R in 8 lanes (the pair pass's partners, the list build's candidates) from their records (tb_grains xr: 32 bytes each): 8 loads
 * and a transpose where the arrays take 4 gathers (3x faster on this machine). Lanes of index 0
 * (the dead lanes of a masked load) read grain 0's record, a valid one. */
static inline void tb_load_xr8(const double *restrict xr, __m256i vj, __m512d *x, __m512d *y,
                               __m512d *z, __m512d *r) {
  int32_t j[8];
  _mm256_storeu_si256((__m256i *)j, vj);
#define REC(k) _mm256_loadu_pd(xr + 4 * (size_t)j[k])
#define ROWS(a, b) _mm512_insertf64x4(_mm512_castpd256_pd512(REC(a)), REC(b), 1)
  const __m512d m04 = ROWS(0, 4), m15 = ROWS(1, 5), m26 = ROWS(2, 6), m37 = ROWS(3, 7);
#undef ROWS
#undef REC
  const __m512d t0 = _mm512_unpacklo_pd(m04, m15), t1 = _mm512_unpackhi_pd(m04, m15);
  const __m512d t2 = _mm512_unpacklo_pd(m26, m37), t3 = _mm512_unpackhi_pd(m26, m37);
  const __m512i ia = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i ib = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  *x = _mm512_permutex2var_pd(t0, ia, t2), *z = _mm512_permutex2var_pd(t0, ib, t2);
  *y = _mm512_permutex2var_pd(t1, ia, t3), *r = _mm512_permutex2var_pd(t1, ib, t3);
}

#endif

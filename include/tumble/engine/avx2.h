/* AVX2 helpers shared by the pair kernel (pairs.c) and the list build (neighbor.c): AVX2 (4
 * doubles per vector) has no compress and no cross-lane double permute, so both go through
 * vpermps/vpermd on 32-bit words with index tables. Included only where __AVX2__ is defined and
 * __AVX512F__ is not (the AVX-512 build has its own compress). */
#ifndef TUMBLE_ENGINE_AVX2_H
#define TUMBLE_ENGINE_AVX2_H

#include <immintrin.h>
#include <stdint.h>

/* LEFT_PD[mask]: the double lanes of mask, in order, as 8 word indices (lane l: words 2l, 2l + 1),
 * packed to the left; LEFT_PI[mask] the same for 32-bit lanes. Filled once (tb_avx2_tables). */
extern int32_t tb_avx2_left_pd[16][8], tb_avx2_left_pi[16][8];
void tb_avx2_tables(void);

static inline __m256d tb_compress4_pd(int mask, __m256d v) {
  const __m256i ix = _mm256_loadu_si256((const __m256i *)tb_avx2_left_pd[mask]);
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), ix));
}
static inline __m128i tb_compress4_epi32(int mask, __m128i v) {
  const __m256i ix = _mm256_loadu_si256((const __m256i *)tb_avx2_left_pi[mask]);
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castsi128_si256(v), ix));
}
/* the word offsets 2 d, 2 d + 1 of 64-bit lanes at index distance d = vi - base, for a permute
 * of 4 doubles loaded at base */
static inline __m256i tb_word_offsets(__m128i vi, uint32_t base) {
  const __m256i d = _mm256_cvtepu32_epi64(_mm_sub_epi32(vi, _mm_set1_epi32((int)base)));
  const __m256i lo = _mm256_slli_epi64(d, 1);
  return _mm256_or_si256(lo, _mm256_slli_epi64(_mm256_add_epi64(lo, _mm256_set1_epi64x(1)), 32));
}
/* a[i] of 4 lanes' first grains (non-decreasing): one load and a permute when they span fewer
 * than 4 indices (win), else a gather */
static inline __m256d tb_take_first4(const double *restrict a, uint32_t base, int win, __m256i off,
                                     __m128i vi, __m256d live) {
  return win ? _mm256_castps_pd(
                   _mm256_permutevar8x32_ps(_mm256_castpd_ps(_mm256_loadu_pd(a + base)), off))
             : _mm256_mask_i32gather_pd(_mm256_setzero_pd(), a, vi, live, 8);
}
/* the first nl of 4 lanes as a double mask (all bits set), and as a 32-bit lane mask */
static inline __m256d tb_live4(int nl) {
  return _mm256_castsi256_pd(
      _mm256_cmpgt_epi64(_mm256_set1_epi64x(nl), _mm256_setr_epi64x(0, 1, 2, 3)));
}
static inline __m128i tb_live4_epi32(int nl) {
  return _mm_cmpgt_epi32(_mm_set1_epi32(nl), _mm_setr_epi32(0, 1, 2, 3));
}

/* The 4 x 4 transpose: rows a, b, c, d to columns (a0 b0 c0 d0), ... */
static inline void tb_transpose4(__m256d a, __m256d b, __m256d c, __m256d d, __m256d *c0,
                                 __m256d *c1, __m256d *c2, __m256d *c3) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  *c0 = _mm256_permute2f128_pd(t0, t2, 0x20), *c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  *c1 = _mm256_permute2f128_pd(t1, t3, 0x20), *c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}
/* 4 partners' x, y, z, R from their records (tb_grains xr: 32 bytes each), for 4 gathers; lanes
 * of index 0 (dead lanes of a masked load) read grain 0's, a valid record */
static inline void tb_load_xr4(const double *restrict xr, __m128i vj, __m256d *x, __m256d *y,
                               __m256d *z, __m256d *r) {
  int32_t j[4];
  _mm_storeu_si128((__m128i *)j, vj);
  tb_transpose4(_mm256_loadu_pd(xr + 4 * (size_t)j[0]), _mm256_loadu_pd(xr + 4 * (size_t)j[1]),
                _mm256_loadu_pd(xr + 4 * (size_t)j[2]), _mm256_loadu_pd(xr + 4 * (size_t)j[3]),
                x, y, z, r);
}
/* 4 partners' predicted velocities and spins from their records (tb_grains pq: 64 bytes each,
 * px py pz qx | qy qz 0 0), for 6 gathers */
static inline void tb_load_pq4(const double *restrict pq, __m128i vj, __m256d *px, __m256d *py,
                               __m256d *pz, __m256d *qx, __m256d *qy, __m256d *qz) {
  int32_t j[4];
  _mm_storeu_si128((__m128i *)j, vj);
  const double *r0 = pq + 8 * (size_t)j[0], *r1 = pq + 8 * (size_t)j[1];
  const double *r2 = pq + 8 * (size_t)j[2], *r3 = pq + 8 * (size_t)j[3];
  tb_transpose4(_mm256_loadu_pd(r0), _mm256_loadu_pd(r1), _mm256_loadu_pd(r2),
                _mm256_loadu_pd(r3), px, py, pz, qx);
  __m256d z0, z1;
  tb_transpose4(_mm256_loadu_pd(r0 + 4), _mm256_loadu_pd(r1 + 4), _mm256_loadu_pd(r2 + 4),
                _mm256_loadu_pd(r3 + 4), qy, qz, &z0, &z1);
  (void)z0, (void)z1;
}

#endif

/* Velocity Verlet for translation and rotation (spheres: no orientation is needed), with a velocity
 * predictor for the dissipative forces: the forces at t+dt need v(t+dt), which velocity Verlet only
 * knows after them; using the half-step velocity would make the damping first order in dt. The
 * prediction v(t) + dt a(t) is second order, so the scheme stays second order (tests/test_impact).
 *   v <- v + dt/2 a(t);  x <- x + dt v;  v_pred = v + dt/2 a(t);  a(t+dt) = F(x, v_pred)/m;
 *   v <- v + dt/2 a(t+dt)
 * Inside tb_sim_run the second kick of a step and the first kick and drift of the next are one
 * sweep (tb_integrate_range, TB_SWEEP_FUSED), with the same operations in the same order as the two
 * separate kicks, so the result is the same bit for bit; the same sweep zeroes the forces and adds
 * the wall forces (walls need only the grain's own new position and predicted velocities). The
 * pair pass (pairs.c) calls it on each cell layer as soon as that layer's forces are final, so a
 * step reads and writes each layer's arrays while they are still in cache.
 * The sweep also checks every grain in release builds: a NaN or a centre outside the drum stops
 * the run with the grain, the step and what to change. */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <string.h>

#include "tumble/engine/kernels.h"
#if defined(__AVX512F__)
#include "tumble/engine/avx512.h"
#elif defined(__AVX2__)
#include "tumble/engine/avx2.h"
#endif

#define TB_SWEEP_CHUNK 256 /* grains per chunk of the sweep */

/* The forces and torques of grains [i0, i0 + n) from their records into the columns
 * out[TB_FX..TB_TZ][0..n), the records zeroed: each step's forces start from 0 (then the walls').
 * The records' transposes, 8 or 4 grains at a time; values only move. */
static void take_forces(tb_grains *g, size_t i0, int n, double (*restrict out)[TB_SWEEP_CHUNK]) {
  double *restrict f = tb_grains_force(g, i0);
  int k = 0;
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd();
  for (; k + 8 <= n; k += 8) {
    __m512d r[8], c[8];
    for (int e = 0; e < 8; e++) {
      r[e] = _mm512_load_pd(f + TB_FORCE_RECORD * (size_t)(k + e));
      _mm512_store_pd(f + TB_FORCE_RECORD * (size_t)(k + e), zero);
    }
    tb_transpose8_pd(r, c);
    for (int a = 0; a < 6; a++)
      _mm512_storeu_pd(out[a] + k, c[a]);
  }
#elif defined(__AVX2__)
  const __m256d zero = _mm256_setzero_pd();
  for (; k + 4 <= n; k += 4) {
    double *r = f + TB_FORCE_RECORD * (size_t)k;
    __m256d c[4];
    tb_transpose4(_mm256_load_pd(r), _mm256_load_pd(r + 8), _mm256_load_pd(r + 16),
                  _mm256_load_pd(r + 24), &c[0], &c[1], &c[2], &c[3]);
    for (int a = 0; a < 4; a++)
      _mm256_storeu_pd(out[a] + k, c[a]);
    tb_transpose4(_mm256_load_pd(r + 4), _mm256_load_pd(r + 12), _mm256_load_pd(r + 20),
                  _mm256_load_pd(r + 28), &c[0], &c[1], &c[2], &c[3]);
    _mm256_storeu_pd(out[TB_TY] + k, c[0]);
    _mm256_storeu_pd(out[TB_TZ] + k, c[1]);
    for (int e = 0; e < 4; e++)
      _mm256_store_pd(r + 8 * e, zero), _mm256_store_pd(r + 8 * e + 4, zero);
  }
#endif
  for (; k < n; k++) {
    double *r = f + TB_FORCE_RECORD * (size_t)k;
    for (int a = 0; a < 6; a++)
      out[a][k] = r[a];
    for (int a = 0; a < TB_FORCE_RECORD; a++)
      r[a] = 0.0;
  }
}

/* The sweep over grains [i0, i1). poly: each grain's own 1/m, 1/I and R (grains.polydispersity),
 * else its species' (a byte per grain instead of 24: the sweep is limited by memory traffic).
 * Always inlined with poly a constant, so the paper's scenes keep their loop. */
static inline __attribute__((always_inline)) void sweep(const tb_sweep *s, tb_grains *g, size_t i0,
                                                        size_t i1, int mode, tb_thread_diag *acc,
                                                        const int poly) {
  const double dt = s->dt, h = 0.5 * dt, gz = s->gz;
  double *restrict vx = g->vx, *restrict vy = g->vy, *restrict vz = g->vz;
  double *restrict wx = g->wx, *restrict wy = g->wy, *restrict wz = g->wz;
  /* 1/m, 1/I and R by species (the values tb_grains holds per grain: 1/mass, 1/inertia and
   * radius of the species, which tb_sim_start checks, so the bits are the same) */
  const uint8_t *restrict sp = g->species;
  const double *restrict gim = g->inv_mass, *restrict gii = g->inv_inertia, *restrict grad = g->rad;
  const double im0 = s->inv_mass[0], im1 = s->inv_mass[1];
  const double ii0 = s->inv_inertia[0], ii1 = s->inv_inertia[1];
  if (mode == TB_SWEEP_SECOND) { /* the second kick alone: the end of a run */
    for (size_t i = i0; i < i1; i++) {
      const double im = poly ? gim[i] : sp[i] ? im1 : im0, ii = poly ? gii[i] : sp[i] ? ii1 : ii0;
      const double *f = tb_grains_force(g, i);
      vx[i] += h * f[TB_FX] * im;
      vy[i] += h * f[TB_FY] * im;
      vz[i] += h * (f[TB_FZ] * im + gz);
      wx[i] += h * f[TB_TX] * ii;
      wy[i] += h * f[TB_TY] * ii;
      wz[i] += h * f[TB_TZ] * ii;
    }
    return;
  }
  const int fused = mode == TB_SWEEP_FUSED;
  const tb_drum drum = s->drum;
  double md2 = acc->md2, md2b = acc->md2b, wall_worst = acc->wall_ratio;
  size_t bad = acc->bad, wall_i = acc->wall_i;
  double *restrict x = g->x, *restrict y = g->y, *restrict z = g->z;
  double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
  const double r0 = s->radius[0], r1 = s->radius[1];
  const double *restrict xb = g->xb, *restrict yb = g->yb, *restrict zb = g->zb;
  /* in chunks: a vector loop for the kinematics, then a short scalar pass for the displacement's
   * top two, the guard and the walls of the grains that need them */
  enum { CH = TB_SWEEP_CHUNK };
  double d2c[CH];
  double ft[6][CH]; /* the chunk's forces and torques, taken from their records */
  /* the chunk's 1/m, 1/I and R by species, and its flags (1: outside or NaN, 2: near a wall),
   * all 8 bytes wide: a byte in the vector loop would make gcc's vector factor 64 grains (32 on
   * AVX2), leaving most of a layer of 64-127 grains to its scalar epilogue */
  double imc[CH], iic[CH], rc[CH];
  int64_t flag[CH];
  uint32_t wall[CH];      /* the grains near a wall */
  double wall_r[CH];      /* their largest wall overlaps over their diameters */
  _Static_assert(CH <= TB_WALLS_BATCH, "a chunk's walls are one batch");
#if !defined(__AVX512F__) && defined(__AVX2__)
  tb_avx2_tables(); /* tb_compress4_epi32's (neighbor.c) */
#endif
  for (size_t c0 = i0; c0 < i1; c0 += CH) {
    const int n = i1 - c0 < CH ? (int)(i1 - c0) : CH;
    double *restrict d2o = d2c;
    int64_t *restrict fo = flag;
    take_forces(g, c0, n, ft);
    const double *restrict imk = imc, *restrict iik = iic, *restrict rk = rc;
    if (poly) {
      imk = gim + c0, iik = gii + c0, rk = grad + c0;
    } else {
      double *restrict im_o = imc, *restrict ii_o = iic, *restrict r_o = rc;
      const uint8_t *restrict spc = sp + c0;
      int k = 0; /* by vectors of species (gcc's own loop would take 64 bytes at a time) */
#if defined(__AVX512F__)
      const __m512d m0 = _mm512_set1_pd(im0), m1 = _mm512_set1_pd(im1);
      const __m512d j0 = _mm512_set1_pd(ii0), j1 = _mm512_set1_pd(ii1);
      const __m512d s0 = _mm512_set1_pd(r0), s1 = _mm512_set1_pd(r1);
      for (; k + 8 <= n; k += 8) { /* a lane whose species is not 0 takes species 1's */
        const __mmask8 one = (__mmask8)_mm_test_epi8_mask(
            _mm_loadl_epi64((const __m128i *)(spc + k)), _mm_set1_epi8(-1));
        _mm512_storeu_pd(im_o + k, _mm512_mask_blend_pd(one, m0, m1));
        _mm512_storeu_pd(ii_o + k, _mm512_mask_blend_pd(one, j0, j1));
        _mm512_storeu_pd(r_o + k, _mm512_mask_blend_pd(one, s0, s1));
      }
#elif defined(__AVX2__)
      const __m256d m0 = _mm256_set1_pd(im0), m1 = _mm256_set1_pd(im1);
      const __m256d j0 = _mm256_set1_pd(ii0), j1 = _mm256_set1_pd(ii1);
      const __m256d s0 = _mm256_set1_pd(r0), s1 = _mm256_set1_pd(r1);
      for (; k + 4 <= n; k += 4) { /* a lane whose species is 0 takes species 0's */
        int32_t w;
        memcpy(&w, spc + k, sizeof w);
        const __m256d zero = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
            _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(w)), _mm256_setzero_si256()));
        _mm256_storeu_pd(im_o + k, _mm256_blendv_pd(m1, m0, zero));
        _mm256_storeu_pd(ii_o + k, _mm256_blendv_pd(j1, j0, zero));
        _mm256_storeu_pd(r_o + k, _mm256_blendv_pd(s1, s0, zero));
      }
#endif
      for (; k < n; k++)
        im_o[k] = spc[k] ? im1 : im0, ii_o[k] = spc[k] ? ii1 : ii0, r_o[k] = spc[k] ? r1 : r0;
    }
    const double *restrict fx = ft[TB_FX], *restrict fy = ft[TB_FY], *restrict fz = ft[TB_FZ];
    const double *restrict tx = ft[TB_TX], *restrict ty = ft[TB_TY], *restrict tz = ft[TB_TZ];
#pragma omp simd
    for (int k = 0; k < n; k++) {
      const size_t i = c0 + (size_t)k;
      const double im = imk[k], ii = iik[k];
      double ux = vx[i], uy = vy[i], uz = vz[i], ox = wx[i], oy = wy[i], oz = wz[i];
      if (fused) { /* second kick of the step whose forces are now final */
        ux += h * fx[k] * im, uy += h * fy[k] * im, uz += h * (fz[k] * im + gz);
        ox += h * tx[k] * ii, oy += h * ty[k] * ii, oz += h * tz[k] * ii;
      }
      const double ax = fx[k] * im, ay = fy[k] * im, az = fz[k] * im + gz;
      const double ux1 = ux + h * ax, uy1 = uy + h * ay, uz1 = uz + h * az;
      vx[i] = ux1, vy[i] = uy1, vz[i] = uz1;
      px[i] = ux1 + h * ax, py[i] = uy1 + h * ay, pz[i] = uz1 + h * az;
      const double xi = x[i] + dt * ux1, yi = y[i] + dt * uy1, zi = z[i] + dt * uz1;
      x[i] = xi, y[i] = yi, z[i] = zi;
      const double bx = tx[k] * ii, by = ty[k] * ii, bz = tz[k] * ii;
      const double ox1 = ox + h * bx, oy1 = oy + h * by, oz1 = oz + h * bz;
      wx[i] = ox1, wy[i] = oy1, wz[i] = oz1;
      qx[i] = ox1 + h * bx, qy[i] = oy1 + h * by, qz[i] = oz1 + h * bz;
      const double dx = xi - xb[i], dy = yi - yb[i], dz = zi - zb[i];
      d2o[k] = dx * dx + dy * dy + dz * dz;
      /* NaN fails every comparison, so test for "inside" rather than "outside" */
      const double rho2 = yi * yi + zi * zi, ri = rk[k];
      /* & and |, not && and ||: no branch in the loop, so that it vectorises without masks */
      const int inside = tb_drum_inside(&drum, xi, rho2) & (ox1 == ox1) & (oy1 == oy1) &
                         (oz1 == oz1) & (ux1 == ux1) & (uy1 == uy1) & (uz1 == uz1);
      const int wall = tb_drum_near(&drum, xi, rho2, ri);
      fo[k] = (inside ? 0 : 1) | (wall ? 2 : 0);
    }
    tb_grains_mirror(g, c0, c0 + (size_t)n); /* the pair pass's copies of what just moved */
    /* the displacements' top two: a running top two per lane of 8 (the top two of a union is
     * the top two of its parts' top twos, neighbor.h), so that the loop vectorises */
    double a1[8] = {0}, a2[8] = {0};
    int k = 0;
#if defined(__AVX512F__) /* min and max return their second operand on a NaN, as the ternaries */
    __m512d v1 = _mm512_setzero_pd(), v2 = v1;
    for (; k + 8 <= n; k += 8) {
      const __m512d d = _mm512_loadu_pd(d2c + k), lo = _mm512_min_pd(d, v1);
      v2 = _mm512_max_pd(lo, v2), v1 = _mm512_max_pd(d, v1);
    }
    _mm512_storeu_pd(a1, v1), _mm512_storeu_pd(a2, v2);
#elif defined(__AVX2__)
    __m256d v1 = _mm256_setzero_pd(), v2 = v1, w1 = v1, w2 = v1;
    for (; k + 8 <= n; k += 8) {
      const __m256d d = _mm256_loadu_pd(d2c + k), e = _mm256_loadu_pd(d2c + k + 4);
      const __m256d lo = _mm256_min_pd(d, v1), le = _mm256_min_pd(e, w1);
      v2 = _mm256_max_pd(lo, v2), v1 = _mm256_max_pd(d, v1);
      w2 = _mm256_max_pd(le, w2), w1 = _mm256_max_pd(e, w1);
    }
    _mm256_storeu_pd(a1, v1), _mm256_storeu_pd(a1 + 4, w1);
    _mm256_storeu_pd(a2, v2), _mm256_storeu_pd(a2 + 4, w2);
#else
    for (; k + 8 <= n; k += 8)
      for (int l = 0; l < 8; l++) {
        const double d = d2c[k + l], lo = d < a1[l] ? d : a1[l];
        a2[l] = lo > a2[l] ? lo : a2[l];
        a1[l] = d > a1[l] ? d : a1[l];
      }
#endif
    for (; k < n; k++)
      tb_top2_add(d2c[k], &md2, &md2b);
    for (int l = 0; l < 8; l++)
      tb_top2_add(a1[l], &md2, &md2b), tb_top2_add(a2[l], &md2, &md2b);
    int nw = 0; /* the grains near a wall, in order, their walls in one batch; no branch on the
                 * flags, which a drum's wall grains make unpredictable */
    k = 0;
#if defined(__AVX512F__) /* a vector of flags: its wall grains' indices compressed (wall has room
                          * for 8 past nw <= k), its first bad grain the lowest set bit */
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (; k + 8 <= n; k += 8) {
      const __m512i f = _mm512_loadu_si512(flag + k);
      const __mmask8 wm = _mm512_test_epi64_mask(f, _mm512_set1_epi64(2));
      const __mmask8 bm = _mm512_test_epi64_mask(f, _mm512_set1_epi64(1));
      const size_t ib = c0 + (size_t)k + (size_t)__builtin_ctz(bm | 0x100u);
      bad = bm && ib < bad ? ib : bad;
      const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32((int)(c0 + (size_t)k)), lane);
      _mm256_storeu_si256((__m256i *)(wall + nw), _mm256_maskz_compress_epi32(wm, idx));
      nw += __builtin_popcount(wm);
    }
#elif defined(__AVX2__)
    const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
    for (; k + 4 <= n; k += 4) {
      const __m256i f = _mm256_loadu_si256((const __m256i *)(flag + k));
      const int wm = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_slli_epi64(f, 62)));
      const int bm = _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_slli_epi64(f, 63)));
      const size_t ib = c0 + (size_t)k + (size_t)__builtin_ctz((unsigned)bm | 0x10u);
      bad = bm && ib < bad ? ib : bad;
      const __m128i idx = _mm_add_epi32(_mm_set1_epi32((int)(c0 + (size_t)k)), lane);
      _mm_storeu_si128((__m128i *)(wall + nw), tb_compress4_epi32(wm, idx));
      nw += __builtin_popcount((unsigned)wm);
    }
#endif
    for (; k < n; k++) {
      const size_t i = c0 + (size_t)k;
      bad = (flag[k] & 1) && i < bad ? i : bad;
      wall[nw] = (uint32_t)i;
      nw += (int)(flag[k] >> 1);
    }
    tb_walls_grains(s->walls, g, wall, nw, wall_r);
    for (int e = 0; e < nw; e++) { /* ties: the smaller index, on any partition */
      const double ratio = wall_r[e];
      if (ratio > wall_worst || (ratio == wall_worst && ratio > 0 && wall[e] < wall_i))
        wall_worst = ratio, wall_i = wall[e];
    }
  }
  acc->md2 = md2, acc->md2b = md2b, acc->bad = bad, acc->wall_ratio = wall_worst,
  acc->wall_i = wall_i;
}

void tb_sweep_range(const tb_sweep *k, tb_grains *g, size_t i0, size_t i1, int mode,
                    tb_thread_diag *acc) {
  /* mode and poly constants in each copy: no branch inside the vector loop */
  if (mode == TB_SWEEP_FUSED) {
    if (k->poly)
      sweep(k, g, i0, i1, TB_SWEEP_FUSED, acc, 1);
    else
      sweep(k, g, i0, i1, TB_SWEEP_FUSED, acc, 0);
  } else if (k->poly)
    sweep(k, g, i0, i1, mode, acc, 1);
  else
    sweep(k, g, i0, i1, mode, acc, 0);
}

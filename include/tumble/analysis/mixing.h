/* Axial mixing of a two-species bed from its per-slice counts (sample.c's profiles): Lacey's
 * index and the axial bands, over bins of `bin` slices (output.band_bin, in d_S: the slices are
 * d_S wide). With p the small grains' share of the bed, n_k the grains of bin k and phi_k its
 * small share:
 *   Lacey: M = (s0^2 - s^2) / (s0^2 - sR^2), s^2 = sum_k n_k (phi_k - p)^2 / sum_k n_k over the
 *     bins holding grains, s0^2 = p (1 - p) (fully segregated: every bin pure), sR^2 = s0^2 / n
 *     with n the mean grains per bin (a random mixture): 0 segregated, about 1 random, slightly
 *     above 1 for a bed mixed more evenly than chance;
 *   bands: a bin is small-rich where phi_k - p > 3 sqrt(p (1 - p) / n_k) (beyond what a random
 *     mixture's counting noise gives), large-rich below -3 sqrt(...), neither between; a small
 *     band is a run of small-rich bins, and two runs are one band unless a large-rich bin parts
 *     them; the wavelength is the drum length over the small bands (NaN without a band).
 * All NaN (bands too) where the bed holds one species only or no grain. */
#ifndef TUMBLE_ANALYSIS_MIXING_H
#define TUMBLE_ANALYSIS_MIXING_H

#include <stdint.h>

typedef struct tb_axial_mix {
  double lacey;      /* 1 */
  double bands;      /* small-rich bands (a count, NaN where not defined) */
  double wavelength; /* m, drum length / bands */
} tb_axial_mix;

/* nslices slices (small and large grains of each), grouped by bin; length: m, the drum's */
void tb_axial_mix_measure(const int32_t *small, const int32_t *large, int nslices, int bin,
                          double length, tb_axial_mix *out);

#endif

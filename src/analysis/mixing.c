/* Lacey's index and the axial bands from the per-slice counts (mixing.h). */
#include "tumble/analysis/mixing.h"

#include <math.h>

void tb_axial_mix_measure(const int32_t *small, const int32_t *large, int nslices, int bin,
                          double length, tb_axial_mix *out) {
  out->lacey = out->bands = out->wavelength = NAN;
  if (bin < 1) bin = 1;
  double ns = 0, nall = 0;
  for (int k = 0; k < nslices; k++)
    ns += small[k], nall += small[k] + large[k];
  if (!(nall > 0) || ns <= 0 || ns >= nall) return;
  const double p = ns / nall, s0 = p * (1 - p);
  double s2 = 0, used = 0;
  int nbins = 0, bands = 0, in_band = 0;
  for (int b0 = 0; b0 < nslices; b0 += bin) {
    double cs = 0, ct = 0;
    for (int k = b0; k < b0 + bin && k < nslices; k++)
      cs += small[k], ct += small[k] + large[k];
    if (ct <= 0) continue;
    const double phi = cs / ct, d = phi - p, noise = 3 * sqrt(s0 / ct);
    s2 += ct * d * d, used += ct, nbins++;
    if (d > noise) {
      if (!in_band) bands++;
      in_band = 1;
    } else if (d < -noise) {
      in_band = 0;
    }
  }
  s2 /= used;
  const double sr = s0 / (used / nbins);
  out->lacey = s0 > sr ? (s0 - s2) / (s0 - sr) : NAN;
  out->bands = bands;
  out->wavelength = bands > 0 ? length / bands : NAN;
}

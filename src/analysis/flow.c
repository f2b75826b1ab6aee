/* The flowing layer's thickness and surface velocity (flow.h). */
#include "tumble/analysis/flow.h"

#include <math.h>
#include <string.h>

void tb_flow_layer_measure(size_t n, const double *dep, const double *vt, double bin,
                           double max_depth, double *scratch, int nbins, tb_flow_layer *out) {
  out->thickness = out->surface_velocity = NAN;
  for (int k = 0; k < TB_FLOW_PROFILE_BINS; k++)
    out->profile[k] = NAN;
  if (nbins < 1 || !(bin > 0)) return;
  double *cnt = scratch, *sd = scratch + nbins, *sv = scratch + 2 * nbins;
  memset(scratch, 0, 3 * (size_t)nbins * sizeof *scratch);
  for (size_t i = 0; i < n; i++) {
    if (!(dep[i] >= 0) || dep[i] > max_depth) continue;
    int k = (int)(dep[i] / bin);
    if (k >= nbins) k = nbins - 1;
    cnt[k] += 1, sd[k] += dep[i], sv[k] += vt[i];
  }
  for (int k = 0; k < nbins && k < TB_FLOW_PROFILE_BINS; k++)
    if (cnt[k] > 0) out->profile[k] = sv[k] / cnt[k];
  int prev = -1;
  for (int k = 0; k < nbins; k++) {
    if (cnt[k] == 0) continue;
    const double d = sd[k] / cnt[k], v = sv[k] / cnt[k];
    if (prev < 0) {
      out->surface_velocity = v;
      if (v >= 0) {
        out->thickness = 0;
        return;
      }
    } else if (v >= 0) {
      const double d0 = sd[prev] / cnt[prev], v0 = sv[prev] / cnt[prev];
      out->thickness = d0 + (d - d0) * (0 - v0) / (v - v0);
      return;
    }
    prev = k;
  }
}

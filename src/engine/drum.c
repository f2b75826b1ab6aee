/* The drum's outline (drum.h); the contact geometry is inline in the header. */
#include "tumble/engine/drum.h"

#include "tumble/sys/consts.h"

size_t tb_drum_outline(const tb_drum *d, size_t m, double *xyz, unsigned *seg) {
  for (size_t e = 0; e < 2; e++)
    for (size_t k = 0; k < m; k++) {
      const double a = 2 * TB_PI * (double)k / (double)m;
      double *p = xyz + 3 * (e * m + k);
      p[0] = e ? d->hl : -d->hl, p[1] = d->R * cos(a), p[2] = d->R * sin(a);
    }
  size_t ns = 0;
  for (size_t e = 0; e < 2; e++)
    for (size_t k = 0; k < m; k++, ns++)
      seg[2 * ns] = (unsigned)(e * m + k), seg[2 * ns + 1] = (unsigned)(e * m + (k + 1) % m);
  for (size_t k = 0; k < 4; k++, ns++)
    seg[2 * ns] = (unsigned)(k * m / 4), seg[2 * ns + 1] = (unsigned)(m + k * m / 4);
  return ns;
}

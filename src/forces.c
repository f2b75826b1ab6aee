/* Pair forces over the half neighbour list, in parallel without atomics.
 * The cell grid is cut along the drum axis into blocks of block_width (>= 2) cell layers. A pair is
 * handled by the block of its first grain and writes only to grains in that block or one layer
 * beside it, so the even blocks never touch each other, nor do the odd ones: two phases (even,
 * odd), each a parallel loop over its blocks. The blocks do not depend on the thread count and a
 * block is done by one thread in a fixed order, so every grain's force is summed in the same order
 * on any number of threads: results are identical bit for bit (docs/architecture.md). */
#include <stdint.h>

#include "tumble/contact.h"
#include "tumble/sim.h"

static void block_pairs(tb_sim *s, int b) {
  tb_grains *g = &s->g;
  const tb_cells *c = &s->cells;
  const tb_nlist *nl = &s->nl;
  const tb_contact_model *m = &s->model;
  tb_block_diag d = {0};
  const int x0 = b * s->block_width;
  int x1 = x0 + s->block_width;
  if (x1 > c->n[0]) x1 = c->n[0];
  for (int iz = 0; iz < c->n[2]; iz++)
    for (int iy = 0; iy < c->n[1]; iy++)
      for (int ix = x0; ix < x1; ix++) {
        const uint32_t r = c->rank_of_cell[ix + c->n[0] * (iy + c->n[1] * iz)];
        for (uint32_t i = c->start[r]; i < c->start[r + 1]; i++) {
          const double xi = g->x[i], yi = g->y[i], zi = g->z[i], ri = g->rad[i];
          const double vxi = g->px[i], vyi = g->py[i], vzi = g->pz[i];
          const double wxi = ri * g->qx[i], wyi = ri * g->qy[i], wzi = ri * g->qz[i];
          const tb_pair_law *row = m->pair[g->species[i]];
          double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
          for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++) {
            const uint32_t j = nl->j[k];
            const double dx = xi - g->x[j], dy = yi - g->y[j], dz = zi - g->z[j];
            const double rj = g->rad[j], rs = ri + rj;
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= rs * rs) continue;
            const double dist = sqrt(r2), inv = 1.0 / dist, delta = rs - dist;
            double f[3], t[3];
            tb_contact_kernel(&row[g->species[j]], dx * inv, dy * inv, dz * inv, delta,
                              vxi - g->px[j], vyi - g->py[j], vzi - g->pz[j],
                              wxi + rj * g->qx[j], wyi + rj * g->qy[j], wzi + rj * g->qz[j], f, t);
            fxi += f[0], fyi += f[1], fzi += f[2];
            txi += t[0], tyi += t[1], tzi += t[2];
            g->fx[j] -= f[0], g->fy[j] -= f[1], g->fz[j] -= f[2];
            g->tx[j] += rj * t[0], g->ty[j] += rj * t[1], g->tz[j] += rj * t[2];
            const double ratio = delta / rs; /* overlap over the pair's mean diameter */
            if (ratio > d.max_ratio) d.max_ratio = ratio, d.i = i, d.j = j;
            d.contacts++;
          }
          g->fx[i] += fxi, g->fy[i] += fyi, g->fz[i] += fzi;
          g->tx[i] += ri * txi, g->ty[i] += ri * tyi, g->tz[i] += ri * tzi;
        }
      }
  s->blocks[b] = d;
}

void tb_forces_pairs(tb_sim *s) {
  for (int phase = 0; phase < 2; phase++) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = phase; b < s->nblocks; b += 2) block_pairs(s, b);
  }
}

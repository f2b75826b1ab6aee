/* Drum walls of SPEC §2: the cylinder (radius R about the x axis) and the two end plates at
 * x = +-L/2, each a particle of infinite mass and radius that turns with the drum, so the wall's
 * velocity at the contact point r_c is Omega x r_c = omega (0, -z_c, y_c). Each grain touches the
 * walls independently of all others: a plain parallel loop. */
#include "tumble/contact.h"
#include "tumble/sim.h"

static inline double wall_contact(const tb_pair_law *law, double nx, double ny, double nz,
                                  double delta, double vwx, double vwy, double vwz,
                                  const tb_grains *g, size_t i, double f[3], double t[3]) {
  const double ri = g->rad[i];
  return tb_contact_kernel(law, nx, ny, nz, delta, g->px[i] - vwx, g->py[i] - vwy, g->pz[i] - vwz,
                           ri * g->qx[i], ri * g->qy[i], ri * g->qz[i], f, t);
}

void tb_forces_walls(tb_sim *s) {
  tb_grains *g = &s->g;
  const double R = s->radius, hl = s->half_len, om = s->omega;
  double worst = 0.0;
  uint32_t worst_i = UINT32_MAX;
#pragma omp parallel
  {
    double my_worst = 0.0;
    uint32_t my_i = UINT32_MAX;
#pragma omp for schedule(static)
    for (size_t i = 0; i < g->n; i++) {
      const double ri = g->rad[i], x = g->x[i], y = g->y[i], z = g->z[i];
      const tb_pair_law *law = &s->model.wall[g->species[i]];
      double f[3], t[3], fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, dmax = 0;
      const double rho2 = y * y + z * z;
      if (rho2 > (R - ri) * (R - ri)) { /* cylinder */
        const double rho = sqrt(rho2), delta = rho + ri - R;
        if (delta > 0 && rho > 0) {
          const double ny = -y / rho, nz = -z / rho, sc = R / rho;
          wall_contact(law, 0, ny, nz, delta, 0, -om * z * sc, om * y * sc, g, i, f, t);
          fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
          dmax = delta;
        }
      }
      if (x + ri > hl) { /* plate at +L/2, normal -x */
        const double delta = x + ri - hl;
        wall_contact(law, -1, 0, 0, delta, 0, -om * z, om * y, g, i, f, t);
        fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
        dmax = delta > dmax ? delta : dmax;
      }
      if (x - ri < -hl) { /* plate at -L/2, normal +x */
        const double delta = -hl - (x - ri);
        wall_contact(law, 1, 0, 0, delta, 0, -om * z, om * y, g, i, f, t);
        fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
        dmax = delta > dmax ? delta : dmax;
      }
      g->fx[i] += fx, g->fy[i] += fy, g->fz[i] += fz;
      g->tx[i] += ri * tx, g->ty[i] += ri * ty, g->tz[i] += ri * tz;
      const double ratio = dmax / (2.0 * ri);
      if (ratio > my_worst) my_worst = ratio, my_i = (uint32_t)i;
    }
#pragma omp critical
    if (my_worst > worst || (my_worst == worst && my_i < worst_i)) worst = my_worst, worst_i = my_i;
  }
  if (worst > s->max_overlap_ratio) { /* checked by tb_sim_forces after this returns */
    s->max_overlap_ratio = worst;
    s->max_overlap_id[0] = g->id[worst_i];
    s->max_overlap_id[1] = UINT32_MAX;
  }
}

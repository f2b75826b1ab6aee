/* Velocity Verlet for translation and rotation (spheres: no orientation is needed), with a velocity
 * predictor for the dissipative forces: the forces at t+dt need v(t+dt), which velocity Verlet only
 * knows after them; using the half-step velocity would make the damping first order in dt. The
 * prediction v(t) + dt a(t) is second order, so the scheme stays second order (tests/test_impact).
 *   v <- v + dt/2 a(t);  x <- x + dt v;  v_pred = v + dt/2 a(t);  a(t+dt) = F(x, v_pred)/m;
 *   v <- v + dt/2 a(t+dt)
 * The first half also checks every grain in release builds: a NaN or a centre outside the drum
 * stops the run with the grain, the step and what to change. */
#include <math.h>
#include <stdint.h>

#include "tumble/sim.h"

int tb_integrate_first_half(tb_sim *s, double *max_disp2, tb_err *err) {
  tb_grains *g = &s->g;
  const double dt = s->dt, h = 0.5 * dt, gz = s->gz;
  const double R2 = s->radius * s->radius, hl = s->half_len;
  double md2 = 0.0;
  size_t bad = SIZE_MAX;
#pragma omp parallel for schedule(static) reduction(max : md2) reduction(min : bad)
  for (size_t i = 0; i < g->n; i++) {
    const double im = g->inv_mass[i], ii = g->inv_inertia[i];
    const double ax = g->fx[i] * im, ay = g->fy[i] * im, az = g->fz[i] * im + gz;
    const double vx = g->vx[i] + h * ax, vy = g->vy[i] + h * ay, vz = g->vz[i] + h * az;
    g->vx[i] = vx, g->vy[i] = vy, g->vz[i] = vz;
    g->px[i] = vx + h * ax, g->py[i] = vy + h * ay, g->pz[i] = vz + h * az;
    const double x = g->x[i] + dt * vx, y = g->y[i] + dt * vy, z = g->z[i] + dt * vz;
    g->x[i] = x, g->y[i] = y, g->z[i] = z;
    const double bx = g->tx[i] * ii, by = g->ty[i] * ii, bz = g->tz[i] * ii;
    const double wx = g->wx[i] + h * bx, wy = g->wy[i] + h * by, wz = g->wz[i] + h * bz;
    g->wx[i] = wx, g->wy[i] = wy, g->wz[i] = wz;
    g->qx[i] = wx + h * bx, g->qy[i] = wy + h * by, g->qz[i] = wz + h * bz;
    const double dx = x - g->xb[i], dy = y - g->yb[i], dz = z - g->zb[i];
    const double d2 = dx * dx + dy * dy + dz * dz;
    md2 = d2 > md2 ? d2 : md2;
    /* NaN fails every comparison, so test for "inside" rather than "outside" */
    const int inside = y * y + z * z <= R2 && x <= hl && x >= -hl && wx == wx && wy == wy &&
                       wz == wz && vx == vx && vy == vy && vz == vz;
    if (!inside && i < bad) bad = i;
  }
  *max_disp2 = md2;
  if (bad != SIZE_MAX) {
    const size_t i = bad;
    const int nan = !(isfinite(g->x[i]) && isfinite(g->y[i]) && isfinite(g->z[i]) &&
                      isfinite(g->vx[i]) && isfinite(g->wx[i]));
    tb_err_add(err, TB_EXIT_GUARD,
               "step %ld (t = %.6g s): grain %u (species %s) %s at (%.6g, %.6g, %.6g) m, velocity "
               "(%.4g, %.4g, %.4g) m/s. The explicit step is unstable here: raise "
               "time.steps_per_contact (dt = %.4g s now)%s",
               s->step, s->step * s->dt, g->id[i], g->species[i] ? "large" : "small",
               nan ? "has a non-finite position or velocity" : "has left the drum", g->x[i],
               g->y[i], g->z[i], g->vx[i], g->vy[i], g->vz[i], s->dt,
               s->p.tangential == TB_TANG_EXPLICIT
                   ? ", or use contact.tangential = implicit (the explicit tangential dashpot is "
                     "unstable at this dt)"
                   : "");
    return -1;
  }
  return 0;
}

void tb_integrate_second_half(tb_sim *s) {
  tb_grains *g = &s->g;
  const double h = 0.5 * s->dt, gz = s->gz;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < g->n; i++) {
    const double im = g->inv_mass[i], ii = g->inv_inertia[i];
    g->vx[i] += h * g->fx[i] * im;
    g->vy[i] += h * g->fy[i] * im;
    g->vz[i] += h * (g->fz[i] * im + gz);
    g->wx[i] += h * g->tx[i] * ii;
    g->wy[i] += h * g->ty[i] * ii;
    g->wz[i] += h * g->tz[i] * ii;
  }
}

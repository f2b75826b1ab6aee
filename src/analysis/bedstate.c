/* Bed measurements. The free-surface angle comes from the bed's centre of mass in the y-z plane:
 * for a bed whose surface is a plane (a circular segment in cross-section) the line from the drum
 * axis to the centre of mass is perpendicular to the surface, so the surface is tilted by
 * atan2(y_c, -z_c) from the horizontal. It is positive when the bed is carried up on the +y side,
 * which is where a rotation about +x carries the bottom of the drum. */
#include "tumble/analysis/bedstate.h"

#include <math.h>
#include <string.h>

void tb_bedstate_measure(const tb_grains *g, const tb_drum *d, tb_bed_state *out) {
  memset(out, 0, sizeof *out);
  double mt = 0, cx = 0, cy = 0, cz = 0, ket = 0, ker = 0, vmax = 0, orb = 0;
  size_t inside = 0;
  for (size_t i = 0; i < g->n; i++) {
    const double m = 1.0 / g->inv_mass[i], I = 1.0 / g->inv_inertia[i];
    const double v2 = g->vx[i] * g->vx[i] + g->vy[i] * g->vy[i] + g->vz[i] * g->vz[i];
    const double w2 = g->wx[i] * g->wx[i] + g->wy[i] * g->wy[i] + g->wz[i] * g->wz[i];
    ket += 0.5 * m * v2;
    ker += 0.5 * I * w2;
    vmax = v2 > vmax ? v2 : vmax;
    mt += m, cx += m * g->x[i], cy += m * g->y[i], cz += m * g->z[i];
    const double r2 = g->y[i] * g->y[i] + g->z[i] * g->z[i];
    if (r2 > 0) orb += (g->y[i] * g->vz[i] - g->z[i] * g->vy[i]) / r2;
    if (tb_drum_inside(d, g->x[i], r2)) inside++;
  }
  out->ke_trans = ket;
  out->ke_rot = ker;
  out->max_speed = sqrt(vmax);
  out->inside = inside;
  out->omega_orbit = g->n ? orb / (double)g->n : 0.0;
  if (mt > 0) {
    out->com[0] = cx / mt, out->com[1] = cy / mt, out->com[2] = cz / mt;
    out->angle_deg = atan2(out->com[1], -out->com[2]) * 180.0 / 3.14159265358979323846;
  }
}

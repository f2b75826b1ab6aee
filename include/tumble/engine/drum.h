/* The drum's geometry, in one place: a cylinder of radius R about the x axis, turning at omega,
 * closed by two plates at x = +-hl turning at omega_plates (omega, or 0 when they rest). Every
 * module that needs the walls asks here: the wall kernel (walls.c) for a grain's contacts, the
 * sweep (sweep.c) for which grains may touch a wall and which have left, the cells for the bounds,
 * the scenes, the sampling, the bed's state, the output's outline and the checkpoint's checks.
 *
 * The contact functions are the walls' arithmetic, operation for operation (the same bits as
 * before they moved here: tests/test_golden.c); tb_drum_distance is the general form (the nearest
 * surface, any point), checked against brute force by tests/test_drum.c. A new wall shape is a new
 * set of these functions and its test. */
#ifndef TUMBLE_ENGINE_DRUM_H
#define TUMBLE_ENGINE_DRUM_H

#include <math.h>
#include <stddef.h>

#include "tumble/model/params.h"
#include "tumble/sys/consts.h"

typedef struct tb_drum {
  double R;                   /* m, the cylinder's inner radius */
  double hl;                  /* m, the plates at x = +-hl (half the drum's length) */
  double omega, omega_plates; /* rad/s about +x: the cylinder's, the plates' */
} tb_drum;

/* The profile's drum: drum.radius, drum.length, drum.rotation_rate, drum.plates (fixed: at rest). */
static inline tb_drum tb_drum_of(const tb_params *p) {
  const double omega = 2.0 * TB_PI * p->rotation_rate;
  return (tb_drum){.R = p->drum_radius,
                   .hl = 0.5 * p->drum_length,
                   .omega = omega,
                   .omega_plates = p->plates == TB_PLATES_FIXED ? 0.0 : omega};
}

/* A grain's contact with one surface: overlap, unit normal from the wall into the grain, and the
 * wall's velocity at the contact point (Omega x r_c). */
typedef struct tb_drum_contact {
  double delta;
  double nx, ny, nz;
  double vx, vy, vz;
} tb_drum_contact;

/* May a grain of radius r at (x, rho2 = y^2 + z^2) touch a wall? (no branch: the sweep's vector
 * loop) */
static inline int tb_drum_near(const tb_drum *d, double x, double rho2, double r) {
  return (rho2 > (d->R - r) * (d->R - r)) | (x + r > d->hl) | (x - r < -d->hl);
}

/* Is the centre inside the drum? (false for NaN: the guard tests "inside", never "outside") */
static inline int tb_drum_inside(const tb_drum *d, double x, double rho2) {
  return (rho2 <= d->R * d->R) & (x <= d->hl) & (x >= -d->hl);
}

/* The cylinder: 1 and c filled when the grain (radius r, centre at y, z) overlaps it. The wall's
 * velocity is taken at the contact point on the surface, R / rho times the centre's radius. */
static inline int tb_drum_cylinder(const tb_drum *d, double y, double z, double r,
                                   tb_drum_contact *c) {
  const double R = d->R, rho2 = y * y + z * z;
  if (!(rho2 > (R - r) * (R - r))) return 0;
  const double rho = sqrt(rho2), delta = rho + r - R;
  if (!(delta > 0 && rho > 0)) return 0;
  const double sc = R / rho;
  *c = (tb_drum_contact){delta, 0, -y / rho, -z / rho, 0, -d->omega * z * sc, d->omega * y * sc};
  return 1;
}

/* Plate side (+1: x = +hl, -1: x = -hl): 1 and c filled when the grain overlaps it. */
static inline int tb_drum_plate(const tb_drum *d, int side, double x, double y, double z, double r,
                                tb_drum_contact *c) {
  const double delta = side > 0 ? x + r - d->hl : -d->hl - (x - r);
  if (!(delta > 0)) return 0;
  *c = (tb_drum_contact){delta, -side, 0, 0, 0, -d->omega_plates * z, d->omega_plates * y};
  return 1;
}

/* The nearest wall surface from a point inside the drum: returns its distance (negative outside)
 * and sets n to the unit normal pointing into the drum there (on the axis the cylinder's normal
 * is taken as -z; at equal distances the cylinder is the nearest). */
static inline double tb_drum_distance(const tb_drum *d, double x, double y, double z,
                                      double n[3]) {
  const double rho = sqrt(y * y + z * z), dc = d->R - rho;
  const double dp = d->hl - fabs(x);
  if (dc <= dp) {
    n[0] = 0;
    n[1] = rho > 0 ? -y / rho : 0;
    n[2] = rho > 0 ? -z / rho : -1;
    return dc;
  }
  n[0] = x > 0 ? -1 : 1, n[1] = 0, n[2] = 0;
  return dp;
}

/* The outline for a picture (the XDMF's drum block): the two rims, m points each (m a multiple
 * of 4), and 4 generators joining them: 2 m points (x, y, z) into xyz and 2 m + 4 segments (point
 * index pairs) into seg; returns the segment count. */
size_t tb_drum_outline(const tb_drum *d, size_t m, double *xyz, unsigned *seg);

#endif

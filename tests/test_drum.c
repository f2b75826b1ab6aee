/* The drum's geometry (engine/drum.h) against brute force and against the walls' own formulas:
 *  1. tb_drum_distance at random points inside the pulse-L60 drum: the distance to the nearest
 *     wall surface equals the minimum over a dense sampling of the surfaces (cylinder and both
 *     plates), within the sampling's resolution, and the normal points from that nearest sample
 *     towards the point;
 *  2. the contacts: a grain overlapping the cylinder or a plate gets delta = r - distance, the
 *     normal of (1), and the wall's velocity Omega x r_c at the contact point on the surface;
 *     tb_drum_near says yes exactly when some surface is nearer than r (away from ties);
 *  3. tb_drum_inside is false outside and for NaN; the outline's points lie on the rims. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/engine/drum.h"
#include "tumble/sys/consts.h"

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static double uni(void) { /* xorshift64*, [0, 1) */
  rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
  return (double)((rng * 0x2545f4914f6cdd1dULL) >> 11) / 9007199254740992.0;
}

/* the nearest sampled surface point: its distance, and the point */
static double brute(const tb_drum *d, double x, double y, double z, double q[3]) {
  enum { NA = 720, NX = 400, NR = 200 };
  double best = INFINITY;
  for (int a = 0; a < NA; a++) {
    const double t = 2 * TB_PI * a / NA, cy = d->R * cos(t), cz = d->R * sin(t);
    for (int k = 0; k <= NX; k++) { /* the cylinder */
      const double cx = -d->hl + 2 * d->hl * k / NX;
      const double e = sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
      if (e < best) best = e, q[0] = cx, q[1] = cy, q[2] = cz;
    }
    for (int side = -1; side <= 1; side += 2) /* the plates */
      for (int k = 0; k <= NR; k++) {
        const double rr = d->R * k / NR, px = side * d->hl, py = rr * cos(t), pz = rr * sin(t);
        const double e = sqrt((x - px) * (x - px) + (y - py) * (y - py) + (z - pz) * (z - pz));
        if (e < best) best = e, q[0] = px, q[1] = py, q[2] = pz;
      }
  }
  return best;
}

int main(void) {
  /* a small drum (R = 15 mm, L = 90 mm, a turn in 5 s) whose plates turn at another rate */
  const double dS = 1.5e-3;
  const tb_drum d = {.R = 10 * dS, .hl = 30 * dS, .omega = 2 * TB_PI / 5, .omega_plates = 0.3};
  /* the sampling's resolution: the largest gap between neighbouring samples */
  const double res = fmax(2 * TB_PI * d.R / 720, fmax(2 * d.hl / 400, d.R / 200));
  int tested = 0, near_tested = 0;
  double worst = 0, worst_n = 0;
  for (int it = 0; it < 300; it++) {
    /* points everywhere inside, more of them near the walls */
    const double u = uni();
    const double rho = d.R * (it % 3 == 0 ? sqrt(u) : 1 - 0.2 * u);
    const double t = 2 * TB_PI * uni();
    const double x = (it % 5 == 0 ? (uni() < 0.5 ? -1 : 1) * (1 - 0.1 * uni()) : 2 * uni() - 1) *
                     d.hl;
    const double y = rho * cos(t), z = rho * sin(t);
    double n[3], q[3] = {0, 0, 0};
    const double dist = tb_drum_distance(&d, x, y, z, n);
    const double bd = brute(&d, x, y, z, q);
    CHECK(fabs(dist - bd) <= res, "point (%g, %g, %g): distance %.6g, brute force %.6g", x, y, z,
          dist, bd);
    worst = fmax(worst, fabs(dist - bd));
    CHECK(fabs(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1) < 1e-12, "normal not unit");
    if (bd > 20 * res) { /* the direction from the nearest sample to the point */
      const double e[3] = {(x - q[0]) / bd, (y - q[1]) / bd, (z - q[2]) / bd};
      const double dot = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
      CHECK(dot > 1 - 2 * res / bd, "point (%g, %g, %g): normal . brute direction %.6f", x, y, z,
            dot);
      worst_n = fmax(worst_n, 1 - dot);
    }
    tested++;
    /* a grain of radius r here: the contacts and the near test */
    const double r = (it % 2 ? 0.75 : 1.5) * dS * (0.5 + uni());
    tb_drum_contact c;
    const int cyl = tb_drum_cylinder(&d, y, z, r, &c);
    const double dc = d.R - sqrt(y * y + z * z);
    CHECK(cyl == (dc < r && dc > -r), "cylinder contact %d at distance %g, radius %g", cyl, dc, r);
    if (cyl) {
      CHECK(fabs(c.delta - (r - dc)) < 1e-15, "cylinder delta %g, want %g", c.delta, r - dc);
      const double rr = sqrt(y * y + z * z), cy = d.R * y / rr, cz = d.R * z / rr;
      CHECK(fabs(c.ny + y / rr) < 1e-15 && fabs(c.nz + z / rr) < 1e-15 && c.nx == 0,
            "cylinder normal");
      CHECK(fabs(c.vy + d.omega * cz) < 1e-15 && fabs(c.vz - d.omega * cy) < 1e-15 && c.vx == 0,
            "cylinder velocity (%g, %g), want Omega x r_c = (%g, %g)", c.vy, c.vz,
            -d.omega * cz, d.omega * cy);
    }
    for (int side = -1; side <= 1; side += 2) {
      const int pl = tb_drum_plate(&d, side, x, y, z, r, &c);
      const double dp = d.hl - side * x;
      CHECK(pl == (dp < r), "plate %+d contact %d at distance %g, radius %g", side, pl, dp, r);
      if (pl) {
        CHECK(fabs(c.delta - (r - dp)) < 1e-15, "plate delta %g, want %g", c.delta, r - dp);
        CHECK(c.nx == -side && c.ny == 0 && c.nz == 0, "plate normal");
        CHECK(c.vx == 0 && c.vy == -d.omega_plates * z && c.vz == d.omega_plates * y,
              "plate velocity");
      }
    }
    if (fabs(dist - r) > 1e-12) {
      const int near = tb_drum_near(&d, x, y * y + z * z, r);
      CHECK(near == (dist < r), "near %d at distance %g, radius %g", near, dist, r);
      near_tested += near;
    }
  }
  printf("%d points: distance within %.3g m of brute force (resolution %.3g m), normals within "
         "%.2g of it; %d grains near a wall\n", tested, worst, res, worst_n, near_tested);
  CHECK(near_tested > 30, "too few grains near a wall (%d) to test the contacts", near_tested);
  /* inside: the bounds, and NaN */
  CHECK(tb_drum_inside(&d, 0, 0.99 * d.R * d.R), "a centre inside");
  CHECK(!tb_drum_inside(&d, 0, 1.01 * d.R * d.R), "past the cylinder");
  CHECK(!tb_drum_inside(&d, 1.01 * d.hl, 0), "past a plate");
  CHECK(!tb_drum_inside(&d, NAN, 0) && !tb_drum_inside(&d, 0, NAN), "NaN is not inside");
  /* the outline */
  enum { M = 64 };
  double xyz[3 * 2 * M];
  unsigned seg[2 * (2 * M + 4)];
  const size_t ns = tb_drum_outline(&d, M, xyz, seg);
  CHECK(ns == 2 * M + 4, "outline segments %zu", ns);
  for (int k = 0; k < 2 * M; k++) {
    const double *p = xyz + 3 * k;
    double n[3];
    CHECK(fabs(tb_drum_distance(&d, p[0], p[1], p[2], n)) < 1e-15 &&
              fabs(fabs(p[0]) - d.hl) < 1e-15,
          "outline point %d (%g, %g, %g) is not on a rim", k, p[0], p[1], p[2]);
  }
  for (size_t s = 0; s < ns; s++)
    CHECK(seg[2 * s] < 2 * M && seg[2 * s + 1] < 2 * M, "segment %zu out of range", s);
  TEST_DONE();
}

/* Grain storage as a structure of arrays. Hot fields (touched by the pair loop every step) are
 * separate aligned arrays; cold fields (id, species, initial position) sit beside them and are
 * permuted with them whenever grains are reordered (tb_grains_permute). The one exception is the
 * force and torque: one record of 8 doubles (a cache line) per grain, because the pair pass adds
 * to them at scattered grains, 2 vector adds per contact into records where 12 scalar
 * read-modify-writes would go into 6 arrays (docs/architecture.md). */
#ifndef TUMBLE_GRAINS_H
#define TUMBLE_GRAINS_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/sys/error.h"

/* A force record the sort moves (grains.c): its new index and its six values. */
typedef struct tb_moved_force {
  uint32_t k;
  double f[6];
} tb_moved_force;

typedef struct tb_grains {
  size_t n, cap;
  /* hot */
  double *x, *y, *z;    /* m, position */
  double *vx, *vy, *vz; /* m/s, velocity (at the half step between the two kicks) */
  double *wx, *wy, *wz; /* rad/s, angular velocity */
  double *px, *py, *pz; /* m/s, predicted velocity at the force evaluation (second order) */
  double *qx, *qy, *qz; /* rad/s, predicted angular velocity at the force evaluation */
  double *f;            /* per grain fx, fy, fz (N), tx, ty, tz (N m), 0, 0: tb_grains_force */
  double *rad;          /* m, radius */
  double *inv_mass;     /* 1/kg */
  double *inv_inertia;  /* 1/(kg m^2) */
  uint8_t *species;     /* tb_species */
  /* the pair pass's copies, derived from the fields above and rewritten wherever they change
   * (tb_grains_mirror: the sweep, the list build, the forces at a run's start): per grain
   * x, y, z, rad (xr, 4 doubles) and px, py, pz, qx, qy, qz, 0, 0 (pq, 8 doubles: one cache
   * line), so that the pass reads a partner's data with one or two vector loads where the
   * arrays would take a gather each (4 and 6 per vector of pairs); not permuted, not saved */
  double *xr, *pq;
  /* cold */
  uint32_t *id;         /* permanent id: index at creation */
  double *x0, *y0, *z0; /* m, initial position */
  double *xb, *yb, *zb; /* m, position at the last neighbour-list build */
  /* wall contact history of the tangential spring (tb_grains_alloc_history; NULL otherwise): the
   * spring displacement (m) of the grain's contact with the cylinder (hc*) and with an end plate
   * (hp*; a grain is shorter than the drum, so it touches one plate at a time), and the step of
   * its last update (hcs, hps: a contact not updated in the previous step has ended) */
  double *hcx, *hcy, *hcz, *hcs, *hpx, *hpy, *hpz, *hps;
  /* scratch for permutations (one spare array of each element type) */
  double *spare_d;
  uint32_t *spare_u32;
  uint8_t *spare_u8;
  double **spare_t; /* one more spare double array per thread beyond the first (permute) */
  int nspare_t;
  tb_moved_force *moved; /* the sort's list of the force records it moves (tb_grains_permute) */
  size_t nmoved_cap;
  void **raw; /* every buffer allocated (grains.c), for free: permutations swap the fields' */
  int nraw, capraw;
} tb_grains;

/* The force record's columns (tb_grains f: TB_FORCE_RECORD doubles per grain, the last 2 zero) */
enum { TB_FX, TB_FY, TB_FZ, TB_TX, TB_TY, TB_TZ, TB_FORCE_RECORD = 8 };

/* Grain i's force record: fx, fy, fz, tx, ty, tz (tb_grains_force(g, i)[TB_FY] ...). */
static inline double *tb_grains_force(const tb_grains *g, size_t i) {
  return g->f + (size_t)TB_FORCE_RECORD * i;
}

/* Every double array of tb_grains, in one list so that alloc, free, permute and the checkpoint
 * (checkpoint.c) cannot miss one: X(name) an array, F(name, column) a column of the force
 * records (written to a checkpoint as an array of that name, in this order). */
#define TB_GRAINS_STATE_FIELDS(X, F)                                                               \
  X(x)                                                                                             \
  X(y)                                                                                             \
  X(z)                                                                                             \
  X(vx) X(vy) X(vz) X(wx) X(wy) X(wz) X(px) X(py) X(pz) X(qx) X(qy) X(qz) F(fx, TB_FX)            \
      F(fy, TB_FY) F(fz, TB_FZ) F(tx, TB_TX) F(ty, TB_TY) F(tz, TB_TZ) X(rad) X(inv_mass)           \
          X(inv_inertia) X(x0) X(y0) X(z0) X(xb) X(yb) X(zb)
#define TB_GRAINS_NO_FORCE(name, column)
/* the double arrays alone */
#define TB_GRAINS_DOUBLE_FIELDS(X) TB_GRAINS_STATE_FIELDS(X, TB_GRAINS_NO_FORCE)

#define TB_GRAINS_HISTORY_FIELDS(X) X(hcx) X(hcy) X(hcz) X(hcs) X(hpx) X(hpy) X(hpz) X(hps)

int tb_grains_alloc(tb_grains *g, size_t cap, tb_err *err);
/* Add the wall-history arrays (zero), permuted with the rest from then on. */
int tb_grains_alloc_history(tb_grains *g, tb_err *err);
void tb_grains_free(tb_grains *g);
/* Reorder every per-grain array: new index k takes old index perm[k]. */
void tb_grains_permute(tb_grains *g, const uint32_t *perm);
/* Rewrite the pair pass's copies xr and pq of grains [i0, i1) from the fields. */
void tb_grains_mirror(tb_grains *g, size_t i0, size_t i1);
/* Copy every per-grain array of src into dst (allocated for at least src->n grains). */
void tb_grains_copy(tb_grains *dst, const tb_grains *src);
/* Bytes held per grain by this storage (for the memory estimate). */
size_t tb_grains_bytes_per_grain(void);

#endif

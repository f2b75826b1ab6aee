/* Measurements of the bed from the grain arrays (a live state or a snapshot): energy, grains inside
 * the drum, and the angle of the free surface. */
#ifndef TUMBLE_MEASURE_H
#define TUMBLE_MEASURE_H

#include <stddef.h>

#include "tumble/engine/drum.h"
#include "tumble/engine/grains.h"

typedef struct tb_bed_state {
  double ke_trans, ke_rot; /* J */
  double com[3];           /* m, centre of mass */
  double angle_deg;        /* free-surface angle to the horizontal, degrees (see bedstate.c) */
  double max_speed;        /* m/s */
  double omega_orbit;      /* rad/s, mean over grains of (y v_z - z v_y) / (y^2 + z^2) */
  size_t inside;           /* grains whose centre is inside the drum */
} tb_bed_state;

/* inside: tb_drum_inside (engine/drum.h) */
void tb_bedstate_measure(const tb_grains *g, const tb_drum *d, tb_bed_state *out);

#endif

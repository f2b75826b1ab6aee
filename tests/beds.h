/* Scenes shared by several tests. */
#ifndef TUMBLE_TEST_BEDS_H
#define TUMBLE_TEST_BEDS_H

#include "tumble/params.h"

/* The bidisperse bed of test_neighbor and test_sort: a 25 mm slab of small grains (filled to 8 cm)
 * between layers of large ones in a 5 cm drum, 2 404 grains, rotating at 1 rev/s. Each test stirs
 * it with its own random velocities, so that grains cross the skin every few tens of steps. */
static inline void bidisperse_bed(tb_params *p) {
  p->drum_length = 0.05;
  p->scene_kind = TB_SCENE_PULSE;
  p->pulse_length = 0.025;
  p->pulse_count = 0;
  p->rotation_rate = 1.0;
}

#endif

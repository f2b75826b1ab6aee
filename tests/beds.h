/* Scenes shared by several tests. */
#ifndef TUMBLE_TEST_BEDS_H
#define TUMBLE_TEST_BEDS_H

#include "tumble/model/params.h"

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

/* profiles/demo.ini: 2 464 grains (1 648 small in a 2 cm pulse, large ones beside it) in a 10 cm
 * drum, over the defaults. */
static inline void demo_bed(tb_profile *prof) {
  tb_params_defaults(prof);
  prof->p.drum_length = 0.1;
  prof->p.pulse_length = 0.02;
  prof->p.pulse_count = 1648;
}

/* One grain on a flat track (test_sliding, test_rolling): the still drum's cylinder is straight
 * along x, so its bottom line is flat for a grain moving along x; a 2 cm radius keeps the cell
 * grid small. mode: a contact.tangential treatment, or TB_TANG_SPRING + 1 for Hertz-Mindlin. */
static inline void flat_track(tb_profile *prof, int mode) {
  tb_params_defaults(prof);
  prof->p.drum_radius = 0.02;
  prof->p.drum_length = 0.3;
  prof->p.rotation_rate = 0;
  prof->p.gravity = 9.81;
  prof->p.tangential = mode > TB_TANG_SPRING ? TB_TANG_SPRING : mode;
  if (mode > TB_TANG_SPRING) prof->p.normal = TB_NORMAL_HERTZ;
}

#endif

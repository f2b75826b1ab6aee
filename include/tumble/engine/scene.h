/* Scene builder of SPEC §1: grains on cubic grids filled from the bottom of the drum.
 *   pulse: small grains in the slab |x| < pulse_length/2 (pulse_count of them, spread evenly over
 *          the slab's layers, each layer filled row by row from the bottom), large grains on their
 *          own grid between the pulse and the end plates, filled to fill_height;
 *   mono:  one species everywhere, filled to fill_height;
 *   mixed: sites of the large grid, each small with probability small_fraction.
 * A grid site (y, z) = ((j + 1/2) d, -R + d/2 + k d) is used when the grain lies inside the
 * cylinder and its top is at most fill_height above the bottom. With the paper's values this gives
 * 440 small or 102 large grains per layer at fill_height = 0.08 m (16 rows of small grains), and
 * 412 small grains per layer for the pulse of 10 300 in 25 layers. */
#ifndef TUMBLE_SCENE_H
#define TUMBLE_SCENE_H

#include <stddef.h>

#include "tumble/contact/laws.h"
#include "tumble/sys/error.h"
#include "tumble/engine/grains.h"
#include "tumble/model/params.h"

/* Count the grains of the scene (per species). Returns 0, or -1 with an error in err. */
int tb_scene_count(const tb_params *p, size_t count[TB_NSPECIES], tb_err *err);
/* Place the grains into g (allocated for at least the count), with radius, mass and inertia from
 * the model; ids are 0..n-1 in creation order and x0 the initial position. */
int tb_scene_build(const tb_params *p, const tb_contact_model *m, tb_grains *g, tb_err *err);
/* The height z of the scene's highest grain centre as built (before any jitter), NAN if the
 * scene cannot be built: where its fall starts (tb_derived_warn_fall). */
double tb_scene_top(const tb_params *p);

#endif

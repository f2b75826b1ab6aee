/* The flowing layer across the free surface, from one snapshot (sample.c): each bed grain's depth
 * below the surface chord and its streamwise velocity v_t, the component along the chord in the
 * drum's turning direction at the bed's bottom, t = (-n_z, n_y) in (y, z) with n the unit vector
 * from the axis to the bed's centre of mass. In solid-body rotation v_t = omega (a + depth) > 0
 * (a: the chord's distance from the axis); the flowing layer runs back down the slope, v_t < 0.
 * The grains are binned by depth (bins of `bin` m from the surface down); in each bin the mean
 * depth and the mean v_t:
 *   thickness: the depth where the bins' mean v_t first crosses from < 0 to >= 0, linear between
 *     the two bins' (mean depth, mean v_t); 0 where the top bin already moves with the drum, NaN
 *     where v_t never turns positive (the whole bed flows, or no bed);
 *   surface velocity: the mean v_t of the top bin that holds grains (m/s; < 0: the surface
 *     flows).
 * The velocity profile itself: the bins' mean v_t from the surface down (NaN in a bin without a
 * grain), of which the first TB_FLOW_PROFILE_BINS go to the output (series/flow_profile). */
#ifndef TUMBLE_ANALYSIS_FLOW_H
#define TUMBLE_ANALYSIS_FLOW_H

#include <stddef.h>

enum { TB_FLOW_PROFILE_BINS = 24 }; /* bins of d_S / 2: the profile down to 12 d_S */

typedef struct tb_flow_layer {
  double thickness;        /* m */
  double surface_velocity; /* m/s */
  double profile[TB_FLOW_PROFILE_BINS]; /* m/s, the mean v_t of bins 0, 1, ... (NaN: empty) */
} tb_flow_layer;

/* n grains of depth dep[i] (m, > 0 below the chord; grains above it are skipped) and streamwise
 * velocity vt[i] (m/s); scratch: 3 * nbins doubles, nbins = the bins reaching max_depth. */
void tb_flow_layer_measure(size_t n, const double *dep, const double *vt, double bin,
                           double max_depth, double *scratch, int nbins, tb_flow_layer *out);

#endif

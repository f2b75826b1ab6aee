/* One sample of a simulation's current state, measured as the analysis thread measures it (a
 * snapshot through a ring of buffers, then the sampler): for tests that build a bed by hand and
 * check the series the output would write (test_mixing, test_flow). */
#ifndef TUMBLE_TEST_MEASURE_H
#define TUMBLE_TEST_MEASURE_H

#include "tumble/analysis/sample.h"
#include "tumble/analysis/snapring.h"

/* a and q set up here (free them with tb_sampler_free and tb_sample_free); 0 or -1 with err */
static inline int measure_now(const tb_sim *s, tb_sampler *a, tb_sample *q, tb_err *err) {
  tb_snap_ring ring;
  if (tb_sampler_init(a, s, err) || tb_sample_alloc(a, q, err) ||
      tb_snap_ring_init(&ring, 2, s->g.n, err))
    return -1;
  tb_snap_ring_push(&ring, s, TB_SNAP_SAMPLE);
  tb_snapshot *snap = tb_snap_ring_take(&ring);
  tb_sampler_load(a, snap);
  tb_sampler_measure(a, snap, q);
  tb_snap_ring_release(&ring);
  tb_snap_ring_free(&ring);
  return 0;
}

#endif

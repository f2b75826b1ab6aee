/* A small ring of grain snapshots handed from the integrator to the analysis thread. The integrator
 * copies the fields the analysis needs into a free buffer and publishes it; the analysis thread
 * takes the oldest, works on it and releases it. The integrator waits only when every buffer is
 * still in use (the wait is timed and reported), so no sample is ever dropped. pthreads (mutex +
 * condition variables): the analysis thread is a plain pthread, not an OpenMP thread. */
#ifndef TUMBLE_SNAPSHOT_H
#define TUMBLE_SNAPSHOT_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#include "tumble/sys/error.h"
#include "tumble/engine/sim.h"

enum { TB_SNAP_SAMPLE = 1, TB_SNAP_GRAINS = 2 }; /* what the analysis does with a snapshot */

typedef struct tb_snapshot {
  size_t n;
  int what;           /* TB_SNAP_SAMPLE and/or TB_SNAP_GRAINS */
  long step;          /* steps done */
  double time;        /* s */
  double max_overlap; /* overlap / mean pair diameter, last force evaluation */
  size_t contacts;    /* grain-grain contacts, last force evaluation */
  long builds;        /* neighbour-list builds so far */
  double wait_s;      /* s, integrator time spent waiting for a free buffer so far */
  /* in the integrator's current (sorted) order; id says which grain */
  uint32_t *id;
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
} tb_snapshot;

typedef struct tb_snap_ring {
  int nbuf;
  tb_snapshot *buf;
  int head, tail; /* next buffer to fill; oldest published */
  long published, taken, released;
  int closed;
  double wait_s; /* s, producer time waiting for a free buffer */
  long waits;    /* times the producer had to wait */
  double copy_s; /* s, producer time copying grains into buffers */
  pthread_mutex_t mu;
  pthread_cond_t cv_filled; /* a buffer was published or the ring closed */
  pthread_cond_t cv_free;   /* a buffer was released */
} tb_snap_ring;

int tb_snap_ring_init(tb_snap_ring *r, int nbuf, size_t n, tb_err *err);
void tb_snap_ring_free(tb_snap_ring *r);
/* Producer: copy the grains of s into a free buffer (waiting if none) and publish it. */
void tb_snap_ring_push(tb_snap_ring *r, const tb_sim *s, int what);
/* Producer: wait until the consumer has released every published snapshot; returns the wait (s). */
double tb_snap_ring_drain(tb_snap_ring *r);
/* Producer: no more snapshots; the consumer's take returns NULL once the ring is empty. */
void tb_snap_ring_close(tb_snap_ring *r);
/* Consumer: the oldest published snapshot (blocking), or NULL when closed and empty. */
tb_snapshot *tb_snap_ring_take(tb_snap_ring *r);
/* Consumer: done with the snapshot returned by the last take. */
void tb_snap_ring_release(tb_snap_ring *r);

#endif

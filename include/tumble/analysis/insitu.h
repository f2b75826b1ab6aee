/* The in-situ pipeline: a ring of snapshots (snapring.h) drained by one analysis thread that
 * measures each sample (sample.h) and appends it, and each grain snapshot, to the output
 * (output.h), flushing after each. The integrator's only cost is the copy into the ring. */
#ifndef TUMBLE_INSITU_H
#define TUMBLE_INSITU_H

#include <pthread.h>

#include "tumble/analysis/sample.h"
#include "tumble/io/output.h"
#include "tumble/analysis/snapring.h"

typedef struct tb_insitu {
  tb_sampler an;
  tb_snap_ring ring;
  tb_output *out;
  tb_sample sample;
  pthread_t thread;
  int running;
  int core;                /* core the analysis thread pins itself to, or -1 (set before start) */
  tb_err err;              /* the analysis thread's first error (read after drain or stop) */
  long samples, snapshots; /* pushed by the integrator */
  double drain_s;          /* s, integrator time spent draining the ring (checkpoints, end) */
  double cpu_s;            /* s, CPU time of the analysis thread (after stop) */
} tb_insitu;

/* The analysis by id from s, and a ring of nbuf snapshots. */
int tb_insitu_init(tb_insitu *p, const tb_sim *s, int nbuf, tb_err *err);
/* Start the analysis thread writing to out (SIGINT and SIGTERM blocked in it). */
int tb_insitu_start(tb_insitu *p, tb_output *out, tb_err *err);
/* Hand the current state over (what: TB_SNAP_SAMPLE | TB_SNAP_GRAINS). */
void tb_insitu_push(tb_insitu *p, const tb_sim *s, int what);
/* Wait until everything handed over is measured, written and flushed. Returns -1 if the analysis
 * thread failed (its message in err). */
int tb_insitu_drain(tb_insitu *p, tb_err *err);
/* Drain, stop and join the thread. */
int tb_insitu_stop(tb_insitu *p, tb_err *err);
void tb_insitu_free(tb_insitu *p);

#endif

/* The driver of one run (the layer above engine, io and analysis): step a simulation to its end,
 * hand samples and grain snapshots to the in-situ analysis thread on the way, write checkpoints
 * (on a step interval and on wall-clock time) and stop early, at a checkpoint, once a stop flag is
 * raised. tumble run sets up the simulation, the output and the analysis thread, installs its
 * signal handlers over the flag and prints the messages; tests call the driver directly. */
#ifndef TUMBLE_RUN_DRIVE_H
#define TUMBLE_RUN_DRIVE_H

#include <signal.h>

#include "tumble/analysis/insitu.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"
#include "tumble/sys/error.h"

/* Where a run stands, handed to the progress callback after every chunk of steps. */
typedef struct tb_drive_progress {
  const tb_sim *sim;
  long step_start; /* the step the drive started at */
  long total;      /* the step it ends at */
  double elapsed;  /* s of wall time since the drive started */
} tb_drive_progress;

typedef void (*tb_drive_progress_fn)(const tb_drive_progress *p, void *ctx);

typedef struct tb_drive {
  tb_sim *sim;
  /* initialised, its output open (created, or reopened at the checkpoint's rows with samples and
   * snapshots set to them); its thread started when analysis is on */
  tb_insitu *insitu;
  int analysis;            /* hand samples and snapshots to the analysis thread (0: none) */
  const char *output_path; /* the output, recorded in every checkpoint for --restart */
  const char *ckpt_path;   /* the checkpoint, rewritten atomically each time */
  long total;              /* the step to end at */
  long sample_every, snap_every, ckpt_every; /* steps between them, LONG_MAX: never */
  long next_sample, next_snap; /* the first sample and snapshot at or after the start */
  double ckpt_wall;            /* s of wall time between checkpoints as well, 0: none */
  /* read after every chunk of steps (at most 500): once nonzero the run ends there, with a
   * checkpoint; NULL: never stopped (tumble run's signal handler sets it) */
  volatile sig_atomic_t *stop;
  tb_drive_progress_fn progress; /* called after every chunk (NULL: none), with progress_ctx */
  void *progress_ctx;
} tb_drive;

typedef struct tb_drive_summary {
  long step_start;        /* the step the drive started at (it ended at sim->step) */
  double wall_s;          /* s of stepping, from the start to the last chunk's end */
  int stopped;            /* ended by *stop before total */
  int checkpoint_written; /* the end's checkpoint (none after a failed step) */
  /* what went wrong at the end (the checkpoint); the caller adds the analysis thread's stop and
   * the output's close */
  tb_err end_err;
} tb_drive_summary;

/* d's schedule from s's profile: the sample, snapshot and checkpoint intervals in steps, the
 * checkpoints' wall-clock interval, the analysis on or off, and the first sample and snapshot: a
 * new run's at step 0 (resume NULL), a continued one's where its checkpoint's run stood. Sets
 * d->total to resume's total (or the profile's rotations for a new run); the caller may change
 * it. Leaves the other fields alone. */
void tb_drive_schedule(tb_drive *d, const tb_sim *s, const tb_checkpoint_run *resume);
/* Steps of `rotations` turns of s's drum (a drum at rest: rotations seconds). */
long tb_drive_rotation_steps(const tb_sim *s, double rotations);

/* Step d->sim to d->total, or to a stop, handing samples and snapshots over at their steps and
 * writing checkpoints on the way; at the end (reached or stopped) write a checkpoint with the
 * rows the output holds, then hand the last state over as an extra sample and snapshot (a restart
 * cuts them off again). The caller then stops the analysis thread and closes the output. Returns
 * 0, or -1 when a step or a checkpoint on the way failed (a guard: its message in err; the run's
 * state at the failure is still handed over, no checkpoint written at the end). sum is always
 * filled. */
int tb_run_drive(const tb_drive *d, tb_drive_summary *sum, tb_err *err);

#endif

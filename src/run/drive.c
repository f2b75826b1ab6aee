/* The run loop (drive.h): chunks of steps between the points where something is due (a sample, a
 * snapshot, a checkpoint, the end), so that tb_sim_run's last pass always leaves full-step
 * velocities where a snapshot or a checkpoint reads them. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/run/drive.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "tumble/analysis/snapring.h"
#include "tumble/sys/fault.h"

/* At most this many steps between two looks at the stop flag, the wall clock and the progress. */
enum { TB_MAX_CHUNK = 500 };

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double period_of(const tb_sim *s) { /* s per rotation */
  return s->p.rotation_rate > 0 ? 1.0 / s->p.rotation_rate : 1.0;
}

static long every(double rotations, double period, double dt) {
  if (!(rotations > 0)) return LONG_MAX;
  long e = (long)llround(rotations * period / dt);
  return e < 1 ? 1 : e;
}

long tb_drive_rotation_steps(const tb_sim *s, double rotations) {
  return (long)llround(rotations * period_of(s) / s->dt);
}

void tb_drive_schedule(tb_drive *d, const tb_sim *s, const tb_checkpoint_run *resume) {
  const tb_params *p = &s->p;
  const double period = period_of(s);
  d->total = resume ? resume->total_steps : tb_drive_rotation_steps(s, p->rotations);
  d->sample_every = every(p->sample_interval, period, s->dt);
  d->snap_every = every(p->snapshot_interval, period, s->dt);
  d->ckpt_every = every(p->checkpoint_interval, period, s->dt);
  d->ckpt_wall = p->checkpoint_wall;
  d->analysis = resume ? resume->analysis : p->analysis;
  if (resume) {
    d->next_sample = resume->next_sample;
    d->next_snap = resume->next_snapshot;
  } else {
    d->next_sample = 0;
    d->next_snap = d->snap_every == LONG_MAX ? LONG_MAX : 0;
  }
}

/* The loop's own position; what a checkpoint records of it is in run. */
typedef struct loop {
  const tb_drive *d;
  tb_checkpoint_run run;
  long next_sample, next_snap, next_ckpt;
  long early_ckpt;             /* a new run's second checkpoint (one rotation in), 0: none left */
  long last_sample, last_snap; /* steps of the last regular sample and snapshot, -1 none */
  double t_start, t_ckpt;      /* s, wall clock at the start and at the last checkpoint */
  long fault_step, fault_id;   /* TUMBLE_FAULT_NAN, fault_step -1: none (left) */
} loop;

static void loop_init(loop *L, const tb_drive *d) {
  memset(L, 0, sizeof *L);
  L->d = d;
  L->run.total_steps = d->total;
  L->run.analysis = d->analysis;
  snprintf(L->run.output, sizeof L->run.output, "%s", d->output_path ? d->output_path : "");
  L->next_sample = d->next_sample;
  L->next_snap = d->next_snap;
  L->last_sample = d->next_sample - d->sample_every;
  L->last_snap = d->snap_every == LONG_MAX ? -1 : d->next_snap - d->snap_every;
  const long step = d->sim->step;
  L->next_ckpt = d->ckpt_every == LONG_MAX ? LONG_MAX : (step / d->ckpt_every + 1) * d->ckpt_every;
  /* a new run checkpoints at once (its initial state, so a run killed in its first seconds can
   * be continued, and every hint names a file that exists) and again one rotation in (or at the
   * interval if that comes first); then at the interval */
  if (step == 0 && d->ckpt_every != LONG_MAX) {
    const long rot = tb_drive_rotation_steps(d->sim, 1.0);
    L->next_ckpt = 0;
    L->early_ckpt = rot > 0 && rot < d->ckpt_every ? rot : 0;
  }
  /* fault injection for the tests (tests/cli_faults.sh): TUMBLE_FAULT_NAN=STEP:ID sets grain ID's
   * velocity to NaN once the run reaches STEP; the guards must catch it within a step */
  tb_fault_nan(&L->fault_step, &L->fault_id);
}

/* Drain the analysis (so the output holds every sample handed over), then write the state with
 * the rows the output has. */
static int checkpoint(loop *L, tb_err *err) {
  tb_insitu *ins = L->d->insitu;
  if (tb_insitu_drain(ins, err)) return -1;
  L->run.samples = ins->samples;
  L->run.snapshots = ins->snapshots;
  L->run.next_sample = L->next_sample;
  L->run.next_snapshot = L->next_snap;
  return tb_checkpoint_write_run(L->d->sim, &L->run, L->d->ckpt_path, err);
}

/* Hand over the sample and the snapshot due at this step, if any. */
static void hand_over(loop *L) {
  const tb_drive *d = L->d;
  const tb_sim *s = d->sim;
  int what = 0;
  if (s->step >= L->next_sample) {
    what |= TB_SNAP_SAMPLE;
    L->last_sample = s->step;
    L->next_sample += d->sample_every;
  }
  if (s->step >= L->next_snap) {
    what |= TB_SNAP_GRAINS;
    L->last_snap = s->step;
    L->next_snap = d->snap_every == LONG_MAX ? LONG_MAX : L->next_snap + d->snap_every;
  }
  if (what && d->analysis) tb_insitu_push(d->insitu, s, what);
}

/* A checkpoint if one is due, by step or by wall clock. */
static int checkpoint_if_due(loop *L, tb_err *err) {
  const tb_drive *d = L->d;
  const double t = now_s();
  if (d->sim->step < L->next_ckpt && !(d->ckpt_wall > 0 && t - L->t_ckpt >= d->ckpt_wall)) return 0;
  if (checkpoint(L, err)) return -1;
  L->t_ckpt = now_s();
  if (L->early_ckpt > d->sim->step) {
    L->next_ckpt = L->early_ckpt;
    L->early_ckpt = 0;
    return 0;
  }
  L->early_ckpt = 0;
  if (L->next_ckpt <= d->sim->step) L->next_ckpt = (d->sim->step / d->ckpt_every + 1) * d->ckpt_every;
  return 0;
}

/* The step the next chunk ends at: the first of the end, the next sample and snapshot (when they
 * are handed over), the next checkpoint and the injected fault; the fault is injected here once
 * its step is reached. */
static long chunk_end(loop *L) {
  const tb_drive *d = L->d;
  tb_sim *s = d->sim;
  long stop_at = d->total;
  if (d->analysis && L->next_sample < stop_at) stop_at = L->next_sample;
  if (d->analysis && L->next_snap < stop_at) stop_at = L->next_snap;
  if (L->next_ckpt < stop_at) stop_at = L->next_ckpt;
  if (L->fault_step >= s->step && L->fault_step < stop_at) stop_at = L->fault_step;
  if (L->fault_step >= 0 && s->step == L->fault_step) {
    for (size_t i = 0; i < s->g.n; i++)
      if ((long)s->g.id[i] == L->fault_id) s->g.vx[i] = NAN;
    fprintf(stderr, "tumble run: TUMBLE_FAULT_NAN: grain %ld's velocity set to NaN at step %ld\n",
            L->fault_id, L->fault_step);
    L->fault_step = -1;
    if (stop_at == s->step) stop_at = s->step + 1;
  }
  return stop_at;
}

/* Step to d->total or until *d->stop is set; samples, snapshots and checkpoints on the way. */
static int steps(loop *L, tb_drive_summary *sum, tb_err *err) {
  const tb_drive *d = L->d;
  tb_sim *s = d->sim;
  while (1) {
    hand_over(L);
    if (s->step >= d->total) return 0;
    if (d->stop && *d->stop) {
      sum->stopped = 1;
      return 0;
    }
    if (checkpoint_if_due(L, err)) return -1;
    long chunk = chunk_end(L) - s->step;
    if (chunk > TB_MAX_CHUNK) chunk = TB_MAX_CHUNK;
    if (chunk < 1) chunk = 1;
    if (tb_sim_run(s, chunk, err)) return -1;
    if (d->progress) {
      const tb_drive_progress pr = {s, sum->step_start, d->total, now_s() - L->t_start};
      d->progress(&pr, d->progress_ctx);
    }
  }
}

int tb_run_drive(const tb_drive *d, tb_drive_summary *sum, tb_err *err) {
  memset(sum, 0, sizeof *sum);
  tb_err_clear(&sum->end_err);
  loop L;
  loop_init(&L, d);
  tb_sim *s = d->sim;
  sum->step_start = s->step;
  L.t_start = L.t_ckpt = now_s();
  const int rc = steps(&L, sum, err);
  sum->wall_s = now_s() - L.t_start;
  /* the end: checkpoint (with the rows the output holds), then the last state as an extra sample
   * and snapshot, which a restart cuts off again */
  if (rc == 0) sum->checkpoint_written = checkpoint(&L, &sum->end_err) == 0;
  if (d->analysis) {
    int what = (L.last_sample != s->step ? TB_SNAP_SAMPLE : 0) |
               (L.last_snap != s->step ? TB_SNAP_GRAINS : 0);
    if (what) tb_insitu_push(d->insitu, s, what);
  }
  return rc;
}

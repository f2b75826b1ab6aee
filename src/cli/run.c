/* tumble run: build the scene (or continue a checkpoint), integrate, hand snapshots to the analysis
 * thread that writes OUTPUT.h5 (+ OUTPUT.xmf), write checkpoints, and stop cleanly on SIGINT or
 * SIGTERM (finish the current chunk of steps, checkpoint, flush and close the output). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/io/bed.h"
#include "tumble/analysis/insitu.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/io/output.h"
#include "tumble/model/params.h"
#include "tumble/model/derived.h"
#include "tumble/model/scene.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"
#include "tumble/sys/topology.h"

enum { TB_RING_BUFFERS = 3, TB_MAX_CHUNK = 500 };

/* The one piece of state a signal handler can reach; the loop reads it through a pointer. */
static volatile sig_atomic_t stop_signal = 0;
static void on_signal(int sig) {
  stop_signal = sig;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void fmt_hms(double s, char *buf, size_t len) {
  if (!(s >= 0) || s > 1e8) {
    snprintf(buf, len, "--:--");
    return;
  }
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static long every(double rotations, double period, double dt) {
  if (!(rotations > 0)) return LONG_MAX;
  long e = (long)llround(rotations * period / dt);
  return e < 1 ? 1 : e;
}

/* Drain the analysis (so the output holds every sample handed over), then write the state with
 * the rows the output has. */
static int checkpoint(const tb_sim *s, tb_insitu *ins, tb_state_run *run, long next_sample,
                      long next_snap, const char *path, tb_err *err) {
  if (tb_insitu_drain(ins, err)) return -1;
  run->samples = ins->samples;
  run->snapshots = ins->snapshots;
  run->next_sample = next_sample;
  run->next_snapshot = next_snap;
  return tb_state_write_run(s, run, path, err);
}

typedef struct run_loop {
  long total, sample_every, snap_every, ckpt_every;
  long next_sample, next_snap, next_ckpt;
  long last_sample, last_snap; /* steps of the last regular sample and snapshot, -1 none */
  double ckpt_wall;
  const char *ckpt_path;
  int analysis;
} run_loop;

/* Step to L->total or until *stop is set; samples, snapshots and checkpoints on the way. */
static int run_steps(tb_sim *s, tb_insitu *ins, tb_state_run *run, run_loop *L,
                     volatile sig_atomic_t *stop, double period, tb_err *err) {
  const int tty = isatty(fileno(stderr));
  const double t_start = now_s();
  const long step_start = s->step;
  double t_last = t_start, t_ckpt = t_start;
  tb_bed_state bed;
  /* fault injection for the tests (tests/cli_faults.sh): TUMBLE_FAULT_NAN=STEP:ID sets grain ID's
   * velocity to NaN once the run reaches STEP; the guards must catch it within a step */
  long fault_step = -1, fault_id = -1;
  const char *fault = getenv("TUMBLE_FAULT_NAN");
  if (fault && sscanf(fault, "%ld:%ld", &fault_step, &fault_id) != 2) fault_step = -1;
  while (1) {
    int what = 0;
    if (s->step >= L->next_sample) {
      what |= TB_SNAP_SAMPLE;
      L->last_sample = s->step;
      L->next_sample += L->sample_every;
    }
    if (s->step >= L->next_snap) {
      what |= TB_SNAP_GRAINS;
      L->last_snap = s->step;
      L->next_snap = L->snap_every == LONG_MAX ? LONG_MAX : L->next_snap + L->snap_every;
    }
    if (what && L->analysis) tb_insitu_push(ins, s, what);
    if (s->step >= L->total || *stop) break;
    const double t = now_s();
    if (s->step >= L->next_ckpt || (L->ckpt_wall > 0 && t - t_ckpt >= L->ckpt_wall)) {
      if (checkpoint(s, ins, run, L->next_sample, L->next_snap, L->ckpt_path, err)) return -1;
      t_ckpt = now_s();
      while (L->next_ckpt <= s->step)
        L->next_ckpt += L->ckpt_every;
    }
    long stop_at = L->total;
    if (L->analysis && L->next_sample < stop_at) stop_at = L->next_sample;
    if (L->analysis && L->next_snap < stop_at) stop_at = L->next_snap;
    if (L->next_ckpt < stop_at) stop_at = L->next_ckpt;
    if (fault_step >= s->step && fault_step < stop_at) stop_at = fault_step;
    if (fault_step >= 0 && s->step == fault_step) {
      for (size_t i = 0; i < s->g.n; i++)
        if ((long)s->g.id[i] == fault_id) s->g.vx[i] = NAN;
      fprintf(stderr, "tumble run: TUMBLE_FAULT_NAN: grain %ld's velocity set to NaN at step %ld\n",
              fault_id, fault_step);
      fault_step = -1;
      if (stop_at == s->step) stop_at = s->step + 1;
    }
    long chunk = stop_at - s->step;
    if (chunk > TB_MAX_CHUNK) chunk = TB_MAX_CHUNK;
    if (chunk < 1) chunk = 1;
    if (tb_sim_run(s, chunk, err)) return -1;
    const double t2 = now_s();
    if (t2 - t_last >= (tty ? 0.5 : s->p.progress_interval)) {
      t_last = t2;
      const double sps = (double)(s->step - step_start) / (t2 - t_start);
      char eta[32];
      fmt_hms((double)(L->total - s->step) / sps, eta, sizeof eta);
      tb_measure_bed(&s->g, s->radius, s->half_len, &bed);
      fprintf(stderr,
              "%srotation %.2f/%.2f  %.0f steps/s  %.3g particle-steps/s  ETA %s  "
              "overlap %.2f%%  KE %.3g J%s",
              tty ? "\r" : "", tb_sim_time(s) / period, L->total * s->dt / period, sps,
              sps * (double)s->g.n, eta, 100 * s->max_overlap_ratio, bed.ke_trans + bed.ke_rot,
              tty ? "   " : "\n");
    }
  }
  if (tty) fprintf(stderr, "\n");
  return 0;
}

static char *text_of_params(const tb_params *p) {
  char *t = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&t, &n);
  if (!m) return NULL;
  tb_params_write(p, m);
  fclose(m);
  return t;
}

static char *text_of_report(const tb_params *p, const tb_contact_model *model,
                            const size_t count[TB_NSPECIES]) {
  char *t = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&t, &n);
  if (!m) return NULL;
  tb_report_print(p, model, count, m);
  fclose(m);
  return t;
}

int tb_cmd_run(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  cli c;
  tb_profile prof;
  tb_state_run run;
  memset(&run, 0, sizeof run);
  if (tb_cli_parse(argc, argv, 1, &c, &err)) return tb_cli_fail(&err, "run");
  if (c.restart) {
    tb_cli_watchdog(TB_CLI_READ_LIMIT_S, c.restart);
    if (tb_state_read_params(c.restart, &prof, &err) || tb_state_read_run(c.restart, &run, &err))
      return tb_cli_fail(&err, "run");
    tb_cli_watchdog(0, NULL);
  } else if (tb_cli_load_profile(&c, &prof, &err)) {
    return tb_cli_fail(&err, "run");
  }
  const tb_params *p = &prof.p;
  /* output OUTPUT.h5 (default: the profile's stem + .h5 here), OUTPUT.xmf, OUTPUT.ckpt */
  char out_path[1024], ckpt_path[1100];
  if (c.out)
    snprintf(out_path, sizeof out_path, "%s", c.out);
  else if (c.restart)
    snprintf(out_path, sizeof out_path, "%s", run.output);
  else {
    const char *b = strrchr(c.profile, '/');
    b = b ? b + 1 : c.profile;
    snprintf(out_path, sizeof out_path, "%s", b);
    char *dot = strrchr(out_path, '.');
    if (dot && dot != out_path) *dot = '\0';
    strncat(out_path, ".h5", sizeof out_path - strlen(out_path) - 1);
  }
  snprintf(ckpt_path, sizeof ckpt_path, "%s", out_path);
  {
    char *dot = strrchr(ckpt_path, '.'), *slash = strrchr(ckpt_path, '/');
    if (dot && (!slash || dot > slash) && strcmp(dot, ".h5") == 0) *dot = '\0';
    strncat(ckpt_path, ".ckpt", sizeof ckpt_path - strlen(ckpt_path) - 1);
  }
  if ((!c.restart || c.record) && !c.force && exists(out_path)) {
    tb_err_add(&err, TB_EXIT_INPUT,
               "%s exists: refusing to overwrite it; give --force, another "
               "-o, or continue it with --restart %s",
               out_path, ckpt_path);
    return tb_cli_fail(&err, "run");
  }
  if (c.record && !exists(c.record)) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s: no such record (--record)", c.record);
    return tb_cli_fail(&err, "run");
  }
  if (c.record && strcmp(c.record, out_path) == 0) {
    tb_err_add(&err, TB_EXIT_INPUT,
               "-o %s is the record itself: give the continued run a new output", out_path);
    return tb_cli_fail(&err, "run");
  }
  if (c.restart && !c.record && !exists(out_path)) {
    tb_err_add(&err, TB_EXIT_INPUT,
               "%s: the output of the checkpoint's run is missing (give -o if it moved, or "
               "--record RECORD.h5 -o NEW.h5 to continue from its compact record)",
               out_path);
    return tb_cli_fail(&err, "run");
  }
  if (c.threads > 0) omp_set_num_threads(c.threads);
  char pinning[1024];
  int analysis_core = -1;
  tb_topology_bind_threads(omp_get_max_threads(), c.bind, pinning, sizeof pinning, &analysis_core);
  size_t count[TB_NSPECIES] = {0, 0};
  tb_bed bed0; /* the grains of --from or of the checkpoint */
  memset(&bed0, 0, sizeof bed0);
  /* a new run from a bed: the profile's settings, the bed's grains (bed.h); a restart sets up
   * from its checkpoint's grains too (the bed of a --from run need not be the profile's scene) */
  const char *bed_path = c.from ? c.from : c.restart;
  if (bed_path) {
    tb_cli_watchdog(TB_CLI_READ_LIMIT_S, bed_path);
    if (tb_bed_read(&bed0, bed_path, c.snapshot, &err)) return tb_cli_fail(&err, "run");
    tb_cli_watchdog(0, NULL);
    for (size_t i = 0; i < bed0.n; i++)
      count[bed0.species[i] < TB_NSPECIES ? bed0.species[i] : 0]++;
  } else if (tb_scene_count(p, count, &err)) {
    return tb_cli_fail(&err, "run");
  }
  tb_sim *s = malloc(sizeof *s);
  tb_insitu *ins = malloc(sizeof *ins);
  tb_output *out = malloc(sizeof *out);
  if (!s || !ins || !out) return fprintf(stderr, "tumble run: out of memory\n"), TB_EXIT_INPUT;
  fprintf(stderr, "tumble run: %s%s\n", c.restart ? "continuing " : "",
          c.restart ? c.restart : c.profile);
  if (c.from)
    fprintf(stderr, "tumble run: starting from the bed in %s (%s, %zu grains, its t = %.6g s; time "
            "and x0 start anew)\n", c.from, bed0.kind, bed0.n, bed0.time);
  int rc = 0;
  const int init = bed_path ? tb_sim_init_bed(s, p, &bed0, &err) : tb_sim_init(s, p, &err);
  tb_bed_free(&bed0);
  if (init || (c.restart && tb_state_read(s, c.restart, &err)) ||
      tb_report_check_dt(p, &s->model, &err)) {
    rc = tb_cli_fail(&err, "run");
    if (!init) tb_sim_free(s);
    free(s), free(ins), free(out);
    return rc;
  }
  tb_report_print(p, &s->model, count, stderr);
  const double period = p->rotation_rate > 0 ? 1.0 / p->rotation_rate : 1.0; /* s per rotation */
  run_loop L = {0};
  if (c.steps > 0)
    L.total = c.steps;
  else if (c.rotations > 0)
    L.total = (long)llround(c.rotations * period / s->dt);
  else if (c.restart)
    L.total = run.total_steps;
  else
    L.total = (long)llround(p->rotations * period / s->dt);
  L.sample_every = every(p->sample_interval, period, s->dt);
  L.snap_every = every(p->snapshot_interval, period, s->dt);
  L.ckpt_every = every(p->checkpoint_interval, period, s->dt);
  L.ckpt_wall = p->checkpoint_wall;
  L.ckpt_path = ckpt_path;
  L.analysis = c.restart ? run.analysis : p->analysis;
  if (c.restart) {
    L.next_sample = run.next_sample;
    L.next_snap = run.next_snapshot;
  } else {
    L.next_sample = 0;
    L.next_snap = L.snap_every == LONG_MAX ? LONG_MAX : 0;
  }
  L.last_sample = L.next_sample - L.sample_every;
  L.last_snap = L.snap_every == LONG_MAX ? -1 : L.next_snap - L.snap_every;
  L.next_ckpt = L.ckpt_every == LONG_MAX ? LONG_MAX : (s->step / L.ckpt_every + 1) * L.ckpt_every;
  run.total_steps = L.total;
  run.analysis = L.analysis;
  snprintf(run.output, sizeof run.output, "%s", out_path);
  fprintf(stderr,
          "run:     steps %ld to %ld (%.3g rotations), %d threads, output %s (analysis %s, "
          "sample every %ld steps, snapshot every %ld), checkpoints %s\n",
          s->step, L.total, L.total * s->dt / period, omp_get_max_threads(), out_path,
          L.analysis ? "on its own thread" : "off", L.sample_every,
          L.snap_every == LONG_MAX ? 0 : L.snap_every, ckpt_path);
  fprintf(stderr, "pinning: %s\n", pinning);
  fprintf(stderr, "waiting: OMP_WAIT_POLICY=%s GOMP_SPINCOUNT=%s%s\n",
          getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "unset",
          getenv("GOMP_SPINCOUNT") ? getenv("GOMP_SPINCOUNT") : "unset (libgomp: 300000)",
          getenv("TUMBLE_OMP_WAIT") ? "" : " (tumble sets 1000 unless you choose: main.c)");
  /* output and analysis thread */
  if (tb_insitu_init(ins, s, TB_RING_BUFFERS, &err)) {
    rc = tb_cli_fail(&err, "run");
    goto done_sim;
  }
  if (c.record) { /* a new output holding the record's rows up to the checkpoint, no snapshots */
    char *ptext = text_of_params(p), *dtext = text_of_report(p, &s->model, count);
    tb_output_meta meta = {c.restart, ptext, dtext, omp_get_max_threads(), c.restart};
    int orc = tb_output_create(out, out_path, s, &ins->an, &meta, &err) ||
              tb_output_seed(out, c.record, run.samples, &err);
    free(ptext), free(dtext);
    if (orc) {
      rc = tb_cli_fail(&err, "run");
      goto done_ins;
    }
    ins->samples = run.samples, ins->snapshots = 0;
    run.snapshots = 0;
  } else if (c.restart) {
    ins->samples = run.samples, ins->snapshots = run.snapshots;
    if (tb_output_open_append(out, out_path, s, &ins->an, run.samples, run.snapshots, &err)) {
      rc = tb_cli_fail(&err, "run");
      goto done_ins;
    }
  } else {
    char *ptext = text_of_params(p), *dtext = text_of_report(p, &s->model, count);
    tb_output_meta meta = {c.profile, ptext, dtext, omp_get_max_threads(), c.from};
    int orc = tb_output_create(out, out_path, s, &ins->an, &meta, &err);
    free(ptext), free(dtext);
    if (orc) {
      rc = tb_cli_fail(&err, "run");
      goto done_ins;
    }
  }
  ins->core = analysis_core;
  if (L.analysis && tb_insitu_start(ins, out, &err)) {
    rc = tb_cli_fail(&err, "run");
    tb_output_close(out, &err);
    goto done_ins;
  }
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  const double t_start = now_s();
  const long step_start = s->step;
  const int run_rc = run_steps(s, ins, &run, &L, &stop_signal, period, &err);
  const double el = now_s() - t_start;
  /* the end: checkpoint (with the rows the output holds), then the last state as an extra sample
   * and snapshot, which a restart cuts off again */
  tb_err cerr;
  tb_err_clear(&cerr);
  int ckpt_ok = 0;
  if (run_rc == 0)
    ckpt_ok = checkpoint(s, ins, &run, L.next_sample, L.next_snap, ckpt_path, &cerr) == 0;
  if (L.analysis) {
    int what = (L.last_sample != s->step ? TB_SNAP_SAMPLE : 0) |
               (L.last_snap != s->step ? TB_SNAP_GRAINS : 0);
    if (what) tb_insitu_push(ins, s, what);
  }
  tb_insitu_stop(ins, &cerr);
  tb_output_close(out, &cerr);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  if (cerr.count) fprintf(stderr, "tumble run: %s\n", cerr.msg);
  if (run_rc) {
    rc = err.code ? err.code : TB_EXIT_GUARD;
    fprintf(stderr, "tumble run: stopped: %s\n", err.msg);
    if (strstr(err.msg, "HDF5 error") || cerr.count) {
      struct stat st;
      const int have_ckpt = stat(ckpt_path, &st) == 0;
      fprintf(stderr,
              "tumble run: the output could not be written (a full disk or a file-size limit?): "
              "%s holds the samples up to its last flush; %s. Once there is space: tumble run "
              "--restart %s (it repairs the output and continues; tumble repair %s makes it "
              "readable by h5dump meanwhile)\n",
              out_path,
              have_ckpt ? "the last checkpoint is intact" : "no checkpoint was written yet",
              ckpt_path, out_path);
    } else {
      fprintf(stderr, "tumble run: the time series and the state at the stop are in %s\n",
              out_path);
    }
  } else if (stop_signal) {
    fprintf(stderr,
            "tumble run: stopped by signal %d at step %ld; %s; continue with: tumble run "
            "--restart %s\n",
            (int)stop_signal, s->step, ckpt_ok ? "checkpoint written" : "NO CHECKPOINT", ckpt_path);
  }
  if (cerr.count && !rc) rc = TB_EXIT_INPUT;
  tb_bed_state bed;
  tb_measure_bed(&s->g, s->radius, s->half_len, &bed);
  const double steps_done = (double)(s->step - step_start);
  fprintf(stderr,
          "summary: %ld steps, t = %.4g s (%.3g rotations) in %.1f s: %.4g steps/s, %.4g "
          "particle-steps/s (%.4g per thread on %d threads)\n",
          s->step, tb_sim_time(s), tb_sim_time(s) / period, el, steps_done / el,
          steps_done * (double)s->g.n / el,
          steps_done * (double)s->g.n / el / omp_get_max_threads(), omp_get_max_threads());
  fprintf(stderr, "summary: grains inside the drum: %zu of %zu%s\n", bed.inside, s->g.n,
          bed.inside == s->g.n ? " (none lost)" : " (LOST GRAINS)");
  fprintf(stderr,
          "summary: free-surface angle %.1f degrees (bed centre of mass at y = %.4g m, "
          "z = %.4g m)\n",
          bed.angle_deg, bed.com[1], bed.com[2]);
  fprintf(stderr,
          "summary: kinetic energy %.4g J (rotation %.4g J), largest overlap %.2f%% of a "
          "mean pair diameter (over the run), %zu contacts, %ld neighbour builds\n",
          bed.ke_trans + bed.ke_rot, bed.ke_rot, 100 * s->run_max_overlap, s->contacts,
          s->nl.builds);
  const double tt = s->timer[TB_TIMER_PAIRS] + s->timer[TB_TIMER_WALLS] +
                    s->timer[TB_TIMER_NEIGHBOR] + s->timer[TB_TIMER_INTEGRATE];
  fprintf(stderr,
          "summary: time per phase: pairs %.1f%%, neighbours+sort %.1f%%, integration "
          "with walls and zeroing %.1f%% (pairs and integration share one pass per step, split "
          "by thread 0's share)\n",
          100 * s->timer[TB_TIMER_PAIRS] / tt, 100 * s->timer[TB_TIMER_NEIGHBOR] / tt,
          100 * (s->timer[TB_TIMER_INTEGRATE] + s->timer[TB_TIMER_WALLS]) / tt);
  fprintf(stderr,
          "summary: output %s: %lld samples, %lld snapshots (analysis %s); the integrator "
          "spent %.3g s (%.2f%% of the run) copying snapshots, waited %.3g s for a free "
          "buffer (%ld times) and %.3g s for checkpoints; analysis thread CPU %.3g s; "
          "checkpoint %s\n",
          out_path, (long long)out->nsamples, (long long)out->nsnaps, L.analysis ? "thread" : "off",
          ins->ring.copy_s, 100 * ins->ring.copy_s / el, ins->ring.wait_s, ins->ring.waits,
          ins->drain_s, ins->cpu_s, ckpt_ok ? ckpt_path : "not written");
done_ins:
  tb_insitu_free(ins);
done_sim:
  tb_sim_free(s);
  free(s), free(ins), free(out);
  return rc;
}

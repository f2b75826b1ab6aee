/* tumble run: build the scene (or continue a checkpoint), integrate, hand snapshots to the analysis
 * thread that writes OUTPUT.h5 (+ OUTPUT.xmf), write checkpoints, and stop cleanly on SIGINT or
 * SIGTERM (finish the current chunk of steps, checkpoint, flush and close the output). The loop
 * itself is the driver's (tumble/run/drive.h); this file parses, sets up and says what happened. */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/io/bed.h"
#include "tumble/analysis/insitu.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/io/output.h"
#include "tumble/model/params.h"
#include "tumble/run/derived.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"
#include "tumble/run/drive.h"
#include "tumble/sys/topology.h"

enum { TB_RING_BUFFERS = 3 };

/* The one piece of state a signal handler can reach; the driver reads it through a pointer. */
static volatile sig_atomic_t stop_signal = 0;
static void on_signal(int sig) {
  stop_signal = sig;
}

/* What the command line and the files it names ask for, before the simulation exists. */
typedef struct run_setup {
  cli c;
  tb_profile prof;
  tb_checkpoint_run resume; /* the checkpoint's run (--restart) */
  tb_checkpoint st;         /* the checkpoint, read once (--restart): its bed, then its state */
  char out_path[1024], ckpt_path[1100];
  char pinning[1024];
  int analysis_core;
  size_t count[TB_NSPECIES]; /* grains per species */
} run_setup;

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

static char *text_of_report(const tb_params *p, const tb_contact_model *model,
                            const size_t count[TB_NSPECIES]) {
  char *t = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&t, &n);
  if (!m) return NULL;
  tb_derived_print(p, model, count, m);
  fclose(m);
  return t;
}

/* The options, then the profile: a checkpoint's own (--restart, with its run's position) or the
 * profile file with the --set assignments. */
static int read_inputs(run_setup *r, int argc, char **argv, tb_err *err) {
  if (tb_cli_parse(argc, argv, 1, &r->c, err)) return -1;
  if (r->c.restart) {
    if (!exists(r->c.restart))
      return tb_err_add(err, TB_EXIT_INPUT,
                        "--restart %s: no such checkpoint (a run writes OUTPUT.ckpt beside its "
                        "output at its start, one rotation in, every output.checkpoint_interval "
                        "rotations and at its end)",
                        r->c.restart),
             -1;
    tb_cli_watchdog(TB_CLI_READ_LIMIT_S, r->c.restart);
    if (tb_checkpoint_read_params(r->c.restart, &r->prof, err) ||
        tb_checkpoint_read_run(r->c.restart, &r->resume, err))
      return -1;
    tb_cli_watchdog(0, NULL);
    return 0;
  }
  return tb_cli_load_profile(&r->c, &r->prof, err);
}

/* OUTPUT.h5 (default: the profile's stem + .h5 here; a restart's: its run's), OUTPUT.ckpt */
static void name_outputs(run_setup *r) {
  const cli *c = &r->c;
  char *out = r->out_path, *ckpt = r->ckpt_path;
  const size_t nout = sizeof r->out_path, nckpt = sizeof r->ckpt_path;
  if (c->out)
    snprintf(out, nout, "%s", c->out);
  else if (c->restart)
    snprintf(out, nout, "%s", r->resume.output);
  else {
    const char *b = strrchr(c->profile, '/');
    b = b ? b + 1 : c->profile;
    snprintf(out, nout, "%s", b);
    char *dot = strrchr(out, '.');
    if (dot && dot != out) *dot = '\0';
    strncat(out, ".h5", nout - strlen(out) - 1);
  }
  snprintf(ckpt, nckpt, "%s", out);
  char *dot = strrchr(ckpt, '.'), *slash = strrchr(ckpt, '/');
  if (dot && (!slash || dot > slash) && strcmp(dot, ".h5") == 0) *dot = '\0';
  strncat(ckpt, ".ckpt", nckpt - strlen(ckpt) - 1);
}

/* An output that would be overwritten, a record that is missing or is the output, a restart
 * whose output is gone: refused before anything is set up. */
static int refuse_paths(const run_setup *r, tb_err *err) {
  const cli *c = &r->c;
  const char *out_path = r->out_path;
  if ((!c->restart || c->record) && !c->force && exists(out_path)) {
    if (exists(r->ckpt_path))
      return tb_err_add(err, TB_EXIT_INPUT,
                        "%s exists: refusing to overwrite it; give --force, another -o, or "
                        "continue it with --restart %s",
                        out_path, r->ckpt_path),
             -1;
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s exists: refusing to overwrite it; give --force or another -o (its "
                      "checkpoint %s does not exist, so it cannot be continued)",
                      out_path, r->ckpt_path),
           -1;
  }
  /* a run writing this output now: a second writer (the same checkpoint continued twice, or a
   * --force over a live run) interleaves its rows with the first's and damages the file */
  const long live = tb_output_writer_alive(out_path); /* 0 for a file that is not there */
  if (live)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s is being written by a running tumble (pid %ld on this host): two runs "
                      "writing one output damage it; stop that run first (SIGTERM checkpoints it "
                      "and closes the output), then continue with --restart %s; nothing was "
                      "written",
                      out_path, live, r->ckpt_path),
           -1;
  if (c->record && !exists(c->record))
    return tb_err_add(err, TB_EXIT_INPUT, "%s: no such record (--record)", c->record), -1;
  if (c->record && strcmp(c->record, out_path) == 0)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "-o %s is the record itself: give the continued run a new output", out_path),
           -1;
  if (c->restart && !c->record && !exists(out_path))
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: the output of the checkpoint's run is missing (give -o if it moved, or "
                      "--record RECORD.h5 -o NEW.h5 to continue from its compact record)",
                      out_path),
           -1;
  return 0;
}

/* The grains of --from or of the checkpoint into bed (a restart sets up from its checkpoint's
 * grains too: the bed of a --from run need not be the profile's scene), or the profile's scene's
 * counts; either way r->count. */
static int read_bed(run_setup *r, tb_bed *bed, tb_err *err) {
  const char *bed_path = r->c.from ? r->c.from : r->c.restart;
  if (!bed_path) return tb_scene_count(&r->prof.p, r->count, err);
  tb_cli_watchdog(TB_CLI_READ_LIMIT_S, bed_path);
  if (r->c.restart) { /* the checkpoint read once, with every check: its bed now, its state later */
    if (tb_checkpoint_load(&r->st, bed_path, err)) return -1;
    if (tb_bed_from_state(bed, &r->st, err)) {
      tb_checkpoint_free(&r->st);
      return -1;
    }
  } else if (tb_bed_read(bed, bed_path, r->c.snapshot, err)) {
    return -1;
  }
  tb_cli_watchdog(0, NULL);
  for (size_t i = 0; i < bed->n; i++)
    r->count[bed->species[i] < TB_NSPECIES ? bed->species[i] : 0]++;
  return 0;
}

/* The simulation from the bed (a new run from it: the profile's settings, the bed's grains;
 * bed.h) or the profile's scene, then the checkpoint's state over it; the bed is freed. On
 * failure nothing is left to free in s. */
static int set_up_sim(run_setup *r, tb_sim *s, tb_bed *bed, tb_err *err) {
  const tb_params *p = &r->prof.p;
  const int init =
      r->c.from || r->c.restart ? tb_sim_init_bed(s, p, bed, err) : tb_sim_init(s, p, err);
  tb_bed_free(bed);
  int rc = init ? -1 : 0;
  if (!rc && r->c.restart && tb_checkpoint_apply(s, &r->st, r->c.restart, err)) rc = -1;
  if (r->c.restart) tb_checkpoint_free(&r->st);
  if (!rc && tb_derived_check_dt(p, &s->model, err)) rc = -1;
  if (rc && !init) tb_sim_free(s);
  return rc;
}

/* The driver's schedule: the profile's (or the checkpoint's run's), to --steps, --rotations, the
 * checkpoint's end or the profile's rotations. */
static void plan_drive(run_setup *r, tb_sim *s, tb_insitu *ins, tb_drive *d) {
  const cli *c = &r->c;
  memset(d, 0, sizeof *d);
  tb_drive_schedule(d, s, c->restart ? &r->resume : NULL);
  if (c->steps > 0)
    d->total = c->steps;
  else if (c->rotations > 0)
    d->total = tb_drive_rotation_steps(s, c->rotations);
  d->sim = s;
  d->insitu = ins;
  d->output_path = r->out_path;
  d->ckpt_path = r->ckpt_path;
  d->stop = &stop_signal;
}

static void print_plan(const run_setup *r, const tb_drive *d, double period) {
  const tb_sim *s = d->sim;
  fprintf(stderr,
          "run:     steps %ld to %ld (%.3g rotations), %d threads, output %s (analysis %s, "
          "sample every %ld steps, snapshot every %ld), checkpoints %s\n",
          s->step, d->total, d->total * s->dt / period, omp_get_max_threads(), r->out_path,
          d->analysis ? "on its own thread" : "off", d->sample_every,
          d->snap_every == LONG_MAX ? 0 : d->snap_every, r->ckpt_path);
  fprintf(stderr, "pinning: %s\n", r->pinning);
  fprintf(stderr, "waiting: OMP_WAIT_POLICY=%s GOMP_SPINCOUNT=%s%s\n",
          getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "unset",
          getenv("GOMP_SPINCOUNT") ? getenv("GOMP_SPINCOUNT") : "unset (libgomp: 300000)",
          getenv("TUMBLE_OMP_WAIT") ? "" : " (tumble sets 1000 unless you choose: main.c)");
}

/* A new output with the profile and the derived table as attributes (meta's paths: where the
 * profile and the bed came from). */
static int create_output(const run_setup *r, const tb_sim *s, tb_insitu *ins, tb_output *out,
                         const char *profile_path, const char *bed_path, tb_err *err) {
  const tb_params *p = &r->prof.p;
  char *ptext = tb_params_text(p), *dtext = text_of_report(p, &s->model, r->count);
  tb_output_meta meta = {profile_path, ptext, dtext, omp_get_max_threads(), bed_path,
                         r->c.restart ? r->c.record : NULL};
  tb_output_layout lay;
  tb_sampler_layout(&ins->an, &lay);
  const int rc = tb_output_create(out, r->out_path, s, &lay, &meta, err);
  free(ptext), free(dtext);
  return rc;
}

/* The output the analysis thread writes: a new one; for --restart the run's own, cut back to the
 * checkpoint's rows; for --restart --record a new one holding the record's rows up to the
 * checkpoint, no snapshots. Sets the rows the analysis starts from. */
static int open_output(const run_setup *r, const tb_sim *s, tb_insitu *ins, tb_output *out,
                       tb_err *err) {
  const cli *c = &r->c;
  const tb_checkpoint_run *run = &r->resume;
  if (c->record) {
    if (create_output(r, s, ins, out, c->restart, c->restart, err) ||
        tb_output_seed(out, c->record, run->samples, err))
      return -1;
    ins->samples = run->samples, ins->snapshots = 0;
  } else if (c->restart) {
    ins->samples = run->samples, ins->snapshots = run->snapshots;
    tb_output_layout lay;
    tb_sampler_layout(&ins->an, &lay);
    if (tb_output_open_append(out, r->out_path, s, &lay, run->samples, run->snapshots, err))
      return -1;
  } else if (create_output(r, s, ins, out, c->profile, c->from, err)) {
    return -1;
  }
  return 0;
}

/* The progress line: on a terminal rewritten in place twice a second, otherwise one line every
 * run.progress_interval seconds. */
typedef struct progress {
  int tty;
  double interval, last; /* s, between lines and of the last one (since the drive's start) */
  double period;         /* s per rotation */
} progress;

static void progress_line(const tb_drive_progress *pr, void *ctx) {
  progress *g = ctx;
  const tb_sim *s = pr->sim;
  if (!(pr->elapsed - g->last >= g->interval)) return;
  g->last = pr->elapsed;
  const double sps = (double)(s->step - pr->step_start) / pr->elapsed;
  char eta[32];
  fmt_hms((double)(pr->total - s->step) / sps, eta, sizeof eta);
  tb_bed_state bed;
  tb_bedstate_measure(&s->g, &s->drum, &bed);
  fprintf(stderr,
          "%srotation %.2f/%.2f  %.0f steps/s  %.3g particle-steps/s  ETA %s  "
          "overlap %.2f%%  KE %.3g J%s",
          g->tty ? "\r" : "", tb_sim_time(s) / g->period, pr->total * s->dt / g->period, sps,
          sps * (double)s->g.n, eta, 100 * s->max_overlap_ratio, bed.ke_trans + bed.ke_rot,
          g->tty ? "   " : "\n");
}

/* The drive under SIGINT and SIGTERM handlers that raise its stop flag; then the analysis
 * thread stopped and the output closed (their errors into sum->end_err). */
static int drive(tb_drive *d, progress *g, tb_insitu *ins, tb_output *out, tb_drive_summary *sum,
                 tb_err *err) {
  d->progress = progress_line;
  d->progress_ctx = g;
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  const int rc = tb_run_drive(d, sum, err);
  if (g->tty && rc == 0) fprintf(stderr, "\n");
  tb_insitu_stop(ins, &sum->end_err);
  tb_output_close(out, &sum->end_err);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  return rc;
}

/* Why the run stopped, if it did, and what to do next; returns the exit code. */
static int report_stop(const run_setup *r, const tb_sim *s, int drive_rc,
                       const tb_drive_summary *sum, const tb_err *err) {
  const tb_err *cerr = &sum->end_err;
  int rc = 0;
  if (cerr->count) fprintf(stderr, "tumble run: %s\n", cerr->msg);
  if (drive_rc) {
    rc = err->code ? err->code : TB_EXIT_GUARD;
    fprintf(stderr, "tumble run: stopped: %s\n", err->msg);
    if (strstr(err->msg, "HDF5 error") || cerr->count) {
      fprintf(stderr,
              "tumble run: the output could not be written (a full disk or a file-size limit?): "
              "%s holds the samples up to its last flush; %s. Once there is space: tumble run "
              "--restart %s (it repairs the output and continues; tumble repair %s makes it "
              "readable by h5dump meanwhile)\n",
              r->out_path,
              exists(r->ckpt_path) ? "the last checkpoint is intact"
                                   : "no checkpoint was written yet",
              r->ckpt_path, r->out_path);
    } else if (exists(r->ckpt_path)) {
      fprintf(stderr,
              "tumble run: the time series and the state at the stop are in %s; the last "
              "checkpoint before the stop is %s (tumble run --restart %s goes on from there, "
              "with the same settings, to the same stop)\n",
              r->out_path, r->ckpt_path, r->ckpt_path);
    } else {
      fprintf(stderr,
              "tumble run: the time series and the state at the stop are in %s (no checkpoint "
              "was written)\n",
              r->out_path);
    }
  } else if (stop_signal) {
    fprintf(stderr,
            "tumble run: stopped by signal %d at step %ld; %s; continue with: tumble run "
            "--restart %s\n",
            (int)stop_signal, s->step,
            sum->checkpoint_written ? "checkpoint written" : "NO CHECKPOINT", r->ckpt_path);
  }
  if (cerr->count && !rc) rc = TB_EXIT_INPUT;
  return rc;
}

/* The run's results on stdout (progress and diagnostics go to stderr): run > log keeps them. */
static void print_summary(const run_setup *r, const tb_sim *s, const tb_insitu *ins,
                          const tb_output *out, int analysis, double period,
                          const tb_drive_summary *sum) {
  tb_bed_state bed;
  tb_bedstate_measure(&s->g, &s->drum, &bed);
  const double el = sum->wall_s;
  const double steps_done = (double)(s->step - sum->step_start);
  fprintf(stdout,
          "summary: %ld steps, t = %.4g s (%.3g rotations) in %.1f s: %.4g steps/s, %.4g "
          "particle-steps/s (%.4g per thread on %d threads)\n",
          s->step, tb_sim_time(s), tb_sim_time(s) / period, el, steps_done / el,
          steps_done * (double)s->g.n / el,
          steps_done * (double)s->g.n / el / omp_get_max_threads(), omp_get_max_threads());
  fprintf(stdout, "summary: grains inside the drum: %zu of %zu%s\n", bed.inside, s->g.n,
          bed.inside == s->g.n ? " (none lost)" : " (LOST GRAINS)");
  fprintf(stdout,
          "summary: free-surface angle %.1f degrees (bed centre of mass at y = %.4g m, "
          "z = %.4g m)\n",
          bed.angle_deg, bed.com[1], bed.com[2]);
  fprintf(stdout,
          "summary: kinetic energy %.4g J (rotation %.4g J), largest overlap %.2f%% of a "
          "mean pair diameter (over the run), %zu contacts, %ld neighbour builds\n",
          bed.ke_trans + bed.ke_rot, bed.ke_rot, 100 * s->run_max_overlap, s->contacts,
          s->nl.builds);
  const double tt = s->timer[TB_TIMER_PAIRS] + s->timer[TB_TIMER_WALLS] +
                    s->timer[TB_TIMER_NEIGHBOR] + s->timer[TB_TIMER_INTEGRATE];
  fprintf(stdout,
          "summary: time per phase: pairs %.1f%%, neighbours+sort %.1f%%, integration "
          "with walls and zeroing %.1f%% (pairs and integration share one pass per step, split "
          "by thread 0's share)\n",
          100 * s->timer[TB_TIMER_PAIRS] / tt, 100 * s->timer[TB_TIMER_NEIGHBOR] / tt,
          100 * (s->timer[TB_TIMER_INTEGRATE] + s->timer[TB_TIMER_WALLS]) / tt);
  char share[48] = ""; /* the copies' share of the stepping, when there was stepping to share */
  if (steps_done > 0 && el > 0.01)
    snprintf(share, sizeof share, " (%.2f%% of the run)", 100 * ins->ring.copy_s / el);
  fprintf(stdout,
          "summary: output %s: %lld samples, %lld snapshots (analysis %s); the integrator "
          "spent %.3g s%s copying snapshots, waited %.3g s for a free "
          "buffer (%ld times) and %.3g s for checkpoints; analysis thread CPU %.3g s; "
          "checkpoint %s\n",
          r->out_path, (long long)out->nsamples, (long long)out->nsnaps,
          analysis ? "thread" : "off", ins->ring.copy_s, share,
          ins->ring.wait_s, ins->ring.waits, ins->drain_s, ins->cpu_s,
          sum->checkpoint_written ? r->ckpt_path : "not written");
  fflush(stdout);
}

/* Set up the output and the analysis thread over the simulation, drive the run, say how it went;
 * returns the exit code. */
static int run_sim(run_setup *r, tb_sim *s, tb_insitu *ins, tb_output *out) {
  tb_err err;
  tb_err_clear(&err);
  const tb_params *p = &r->prof.p;
  tb_derived_print(p, &s->model, r->count, stderr);
  if (!r->c.from && !r->c.restart)
    tb_derived_warn_fall(p, &s->model, r->count, tb_scene_top(p), stderr);
  const double period = p->rotation_rate > 0 ? 1.0 / p->rotation_rate : 1.0; /* s per rotation */
  tb_drive d;
  plan_drive(r, s, ins, &d);
  print_plan(r, &d, period);
  if (!r->c.restart && p->settle > 0) { /* the drum at rest first: a packed bed */
    fprintf(stderr, "settle:  %g s with the drum at rest (scene.settle) before t = 0\n", p->settle);
    if (tb_sim_settle(s, p->settle, &err)) return tb_cli_fail(&err, "run");
  }
  if (tb_insitu_init(ins, s, TB_RING_BUFFERS, &err)) return tb_cli_fail(&err, "run");
  int rc = 0;
  if (open_output(r, s, ins, out, &err)) {
    rc = tb_cli_fail(&err, "run");
  } else {
    ins->core = r->analysis_core;
    if (d.analysis && tb_insitu_start(ins, out, &err)) {
      rc = tb_cli_fail(&err, "run");
      tb_output_close(out, &err);
    } else {
      tb_drive_summary sum;
      progress g = {isatty(fileno(stderr)), 0, 0, period}; /* lives as long as d */
      g.interval = g.tty ? 0.5 : s->p.progress_interval;
      const int drive_rc = drive(&d, &g, ins, out, &sum, &err);
      rc = report_stop(r, s, drive_rc, &sum, &err);
      print_summary(r, s, ins, out, d.analysis, period, &sum);
    }
  }
  tb_insitu_free(ins);
  return rc;
}

/* Everything that can be refused before a simulation is built: the options, the profile, the
 * paths, the bed; the threads are set and pinned. */
static int prepare(run_setup *r, tb_bed *bed, int argc, char **argv, tb_err *err) {
  if (read_inputs(r, argc, argv, err)) return -1;
  name_outputs(r);
  if (refuse_paths(r, err)) return -1;
  if (r->c.threads > 0) omp_set_num_threads(r->c.threads);
  r->analysis_core = -1;
  tb_topology_bind_threads(omp_get_max_threads(), r->c.bind, r->pinning, sizeof r->pinning,
                           &r->analysis_core);
  if (read_bed(r, bed, err)) return -1;
  /* a restart writes into its output, or seeds a new one from its record: either must be this
   * run's (the same resolved profile and grain count), or another run's data would be cut and
   * mixed with this one's */
  if (r->c.restart) {
    const char *target = r->c.record ? r->c.record : r->out_path;
    if (tb_output_check_same_run(target, r->c.record ? "--record" : "-o", &r->prof.p,
                                 r->count[0] + r->count[1], err)) {
      tb_bed_free(bed);
      tb_checkpoint_free(&r->st); /* the checkpoint read_bed loaded */
      return -1;
    }
  }
  return 0;
}

/* The simulation from the bed or the profile, then the run; returns the exit code. */
static int simulate(run_setup *r, tb_bed *bed) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  tb_insitu *ins = malloc(sizeof *ins);
  tb_output *out = malloc(sizeof *out);
  if (!s || !ins || !out) return fprintf(stderr, "tumble run: out of memory\n"), TB_EXIT_INPUT;
  fprintf(stderr, "tumble run: %s%s\n", r->c.restart ? "continuing " : "",
          r->c.restart ? r->c.restart : r->c.profile);
  if (r->c.from)
    fprintf(stderr,
            "tumble run: starting from the bed in %s (%s, %zu grains, its t = %.6g s; time "
            "and x0 start anew)\n",
            r->c.from, bed->kind, bed->n, bed->time);
  int rc;
  if (set_up_sim(r, s, bed, &err)) {
    rc = tb_cli_fail(&err, "run");
  } else {
    rc = run_sim(r, s, ins, out);
    tb_sim_free(s);
  }
  free(s), free(ins), free(out);
  return rc;
}

int tb_cmd_run(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  run_setup *r = calloc(1, sizeof *r);
  if (!r) return fprintf(stderr, "tumble run: out of memory\n"), TB_EXIT_INPUT;
  tb_bed bed0; /* the grains of --from or of the checkpoint */
  memset(&bed0, 0, sizeof bed0);
  const int rc =
      prepare(r, &bed0, argc, argv, &err) ? tb_cli_fail(&err, "run") : simulate(r, &bed0);
  free(r);
  return rc;
}

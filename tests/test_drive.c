/* The run driver (run/drive.h) on the demo bed, with a real output and checkpoints in a temporary
 * folder: an uninterrupted run of TOTAL steps has a sample every SAMPLE steps and a snapshot every
 * SNAP (and the end's extra ones), and leaves a checkpoint at its end; a run whose stop flag is
 * raised after STOP_AFTER steps ends at the next chunk's end with a checkpoint of that step, and
 * continued from it through the driver ends with every grain bit-identical to the uninterrupted
 * run (compared by id) and the same series in its output. */
#define _POSIX_C_SOURCE 200809L
#include <hdf5.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "beds.h"
#include "check.h"
#include "tumble/analysis/insitu.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"
#include "tumble/io/output.h"
#include "tumble/run/drive.h"

/* steps; a stop after 250 falls between two checkpoints (at 200 and 400), past a snapshot */
enum { TOTAL = 600, SAMPLE = 45, SNAP = 250, CKPT = 200, STOP_AFTER = 250 };

typedef struct run {
  tb_sim s;
  tb_insitu ins;
  tb_output out;
  char out_path[300], ckpt_path[300];
} run;

/* A new run of the profile into dir/name.h5 (checkpoint dir/name.ckpt), its analysis thread
 * started. */
static int start_new(run *r, const tb_params *p, const char *dir, const char *name, tb_err *err) {
  snprintf(r->out_path, sizeof r->out_path, "%s/%s.h5", dir, name);
  snprintf(r->ckpt_path, sizeof r->ckpt_path, "%s/%s.ckpt", dir, name);
  if (tb_sim_init(&r->s, p, err)) return -1;
  const tb_output_meta meta = {"tests/beds.h: demo_bed", NULL, NULL, omp_get_max_threads(), NULL,
                               NULL};
  if (tb_insitu_init(&r->ins, &r->s, 3, err)) return -1;
  tb_output_layout lay;
  tb_sampler_layout(&r->ins.an, &lay);
  if (tb_output_create(&r->out, r->out_path, &r->s, &lay, &meta, err)) return -1;
  return tb_insitu_start(&r->ins, &r->out, err);
}

/* A run continued from the checkpoint of `from` (its profile, its state, its run's position),
 * into from's output cut back to the checkpoint's rows, as tumble run --restart does. */
static int start_restart(run *r, const run *from, tb_checkpoint_run *resume, tb_err *err) {
  snprintf(r->out_path, sizeof r->out_path, "%s", from->out_path);
  snprintf(r->ckpt_path, sizeof r->ckpt_path, "%s", from->ckpt_path);
  tb_profile prof;
  if (tb_checkpoint_read_params(r->ckpt_path, &prof, err) ||
      tb_checkpoint_read_run(r->ckpt_path, resume, err) || tb_sim_init(&r->s, &prof.p, err))
    return -1;
  if (tb_checkpoint_read(&r->s, r->ckpt_path, err) || tb_insitu_init(&r->ins, &r->s, 3, err)) return -1;
  r->ins.samples = resume->samples, r->ins.snapshots = resume->snapshots;
  tb_output_layout lay;
  tb_sampler_layout(&r->ins.an, &lay);
  if (tb_output_open_append(&r->out, r->out_path, &r->s, &lay, resume->samples, resume->snapshots,
                            err))
    return -1;
  return tb_insitu_start(&r->ins, &r->out, err);
}

/* The analysis thread stopped, the output closed (the caller's part after tb_run_drive). */
static int finish(run *r, tb_err *err) {
  const int rc = tb_insitu_stop(&r->ins, err);
  return tb_output_close(&r->out, err) || rc;
}

static void release(run *r) {
  tb_insitu_free(&r->ins);
  tb_sim_free(&r->s);
}

/* The test's schedule in steps over the profile's (resume: where its checkpoint stood). */
static void schedule(tb_drive *d, run *r, const tb_checkpoint_run *resume) {
  memset(d, 0, sizeof *d);
  tb_drive_schedule(d, &r->s, resume);
  d->sim = &r->s;
  d->insitu = &r->ins;
  d->output_path = r->out_path;
  d->ckpt_path = r->ckpt_path;
  d->analysis = 1;
  d->sample_every = SAMPLE, d->snap_every = SNAP, d->ckpt_every = CKPT;
  d->ckpt_wall = 0;
  if (!resume) d->total = TOTAL, d->next_sample = 0, d->next_snap = 0;
}

/* Raises the stop flag once the run has done `after` steps, as a signal handler would. */
typedef struct stopper {
  volatile sig_atomic_t flag;
  long after, raised_at, calls;
} stopper;

static void stop_later(const tb_drive_progress *pr, void *ctx) {
  stopper *st = ctx;
  st->calls++;
  if (!st->flag && pr->sim->step - pr->step_start >= st->after)
    st->flag = 1, st->raised_at = pr->sim->step;
}

/* Rows of dataset name in the output (-1 if absent), and up to cap values as doubles. */
static long rows(const char *path, const char *name, double *v, size_t cap) {
  hid_t f = tb_output_open_read(path);
  if (f < 0) return -1;
  long n = -1;
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d >= 0) {
    hid_t sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(sp, dims, NULL);
    n = (long)dims[0];
    if (v && (size_t)n <= cap &&
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      n = -1;
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Fclose(f);
  return n;
}

/* Every dataset of group "series" in a and b read as doubles and compared bit for bit (wait_s,
 * the integrator's wait for a free buffer, is a timing). Returns the number that differ. */
typedef struct series_cmp {
  hid_t a, b;
  int differ, compared;
} series_cmp;

static herr_t compare_one(hid_t g, const char *name, const H5L_info_t *info, void *ctx) {
  (void)g, (void)info;
  series_cmp *c = ctx;
  if (strcmp(name, "wait_s") == 0) return 0;
  hid_t da = H5Dopen2(c->a, name, H5P_DEFAULT), db = H5Dopen2(c->b, name, H5P_DEFAULT);
  int same = 0;
  if (da >= 0 && db >= 0) {
    hid_t sa = H5Dget_space(da), sb = H5Dget_space(db);
    const hssize_t na = H5Sget_simple_extent_npoints(sa), nb = H5Sget_simple_extent_npoints(sb);
    if (na == nb && na > 0) {
      double *va = malloc((size_t)na * sizeof *va), *vb = malloc((size_t)na * sizeof *vb);
      same = H5Dread(da, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, va) >= 0 &&
             H5Dread(db, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vb) >= 0 &&
             memcmp(va, vb, (size_t)na * sizeof *va) == 0;
      free(va), free(vb);
    }
    H5Sclose(sa), H5Sclose(sb);
  }
  if (da >= 0) H5Dclose(da);
  if (db >= 0) H5Dclose(db);
  if (!same) fprintf(stderr, "series/%s differs\n", name);
  c->differ += !same;
  c->compared++;
  return 0;
}

static int same_series(const char *pa, const char *pb, int *compared) {
  hid_t fa = tb_output_open_read(pa), fb = tb_output_open_read(pb);
  series_cmp c = {-1, -1, 0, 0};
  if (fa >= 0 && fb >= 0) {
    c.a = H5Gopen2(fa, "series", H5P_DEFAULT), c.b = H5Gopen2(fb, "series", H5P_DEFAULT);
    hsize_t idx = 0;
    H5Literate(c.a, H5_INDEX_NAME, H5_ITER_INC, &idx, compare_one, &c);
    H5Gclose(c.a), H5Gclose(c.b);
  } else {
    c.differ = 1;
  }
  if (fa >= 0) H5Fclose(fa);
  if (fb >= 0) H5Fclose(fb);
  *compared = c.compared;
  return c.differ;
}

/* Grains of a and b compared by id, every field of the state bit for bit; the number that
 * differ. */
static size_t differing_grains(const tb_sim *a, const tb_sim *b) {
  const size_t n = a->g.n;
  size_t *at = malloc(n * sizeof *at), bad = 0;
  for (size_t i = 0; i < n; i++)
    at[b->g.id[i] < n ? b->g.id[i] : 0] = i;
  for (size_t i = 0; i < n; i++) {
    const size_t j = at[a->g.id[i] < n ? a->g.id[i] : 0];
    int same = a->g.id[i] == b->g.id[j] && a->g.species[i] == b->g.species[j];
#define SAME(f) same = same && memcmp(&a->g.f[i], &b->g.f[j], sizeof a->g.f[i]) == 0;
    SAME(x)
    SAME(y)
    SAME(z) SAME(vx) SAME(vy) SAME(vz) SAME(wx) SAME(wy) SAME(wz) SAME(x0) SAME(y0) SAME(z0)
#undef SAME
        same = same && memcmp(tb_grains_force(&a->g, i), tb_grains_force(&b->g, j),
                              TB_FORCE_RECORD * sizeof(double)) == 0;
            bad += !same;
  }
  free(at);
  return bad;
}

/* Samples of a run from step 0 to TOTAL: every SAMPLE steps, and the end's state as an extra one
 * unless the end is a sample step. */
static long expected_samples(void) {
  return TOTAL / SAMPLE + 1 + (TOTAL % SAMPLE != 0);
}

/* A new run's schedule from the profile: samples from step 0 on the profile's interval, to the
 * profile's rotations. */
static void check_schedule(const tb_profile *prof) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  CHECK(tb_sim_init(s, &prof->p, &err) == 0, "init: %s", err.msg);
  tb_drive d;
  memset(&d, 0, sizeof d);
  tb_drive_schedule(&d, s, NULL);
  CHECK(d.next_sample == 0 && d.sample_every == tb_drive_rotation_steps(s, prof->p.sample_interval),
        "schedule: sample every %ld steps from %ld", d.sample_every, d.next_sample);
  CHECK(d.total == tb_drive_rotation_steps(s, prof->p.rotations), "schedule: %ld steps", d.total);
  tb_sim_free(s);
  free(s);
}

/* A: uninterrupted, to TOTAL: its samples and snapshots at their steps, its end's checkpoint. */
static void straight(run *a, const tb_profile *prof, const char *dir) {
  tb_err err;
  tb_err_clear(&err);
  tb_drive d;
  tb_drive_summary sum;
  CHECK(start_new(a, &prof->p, dir, "a", &err) == 0, "start a: %s", err.msg);
  schedule(&d, a, NULL);
  CHECK(tb_run_drive(&d, &sum, &err) == 0, "drive a: %s", err.msg);
  CHECK(finish(a, &sum.end_err) == 0 && sum.end_err.count == 0, "a's end: %s", sum.end_err.msg);
  CHECK(a->s.step == TOTAL && !sum.stopped && sum.step_start == 0, "a ran to %ld (stopped %d)",
        a->s.step, sum.stopped);
  CHECK(sum.checkpoint_written && access(a->ckpt_path, F_OK) == 0, "a's checkpoint %s",
        a->ckpt_path);
  CHECK(sum.wall_s > 0, "a's wall time %g s", sum.wall_s);
  double steps[64];
  const long ns = rows(a->out_path, "series/step", steps, 64);
  CHECK(ns == expected_samples(), "a's samples: %ld rows, want %ld", ns, expected_samples());
  for (long k = 0; k + 1 < ns && k < 64; k++)
    CHECK(steps[k] == (double)(k * SAMPLE), "a's sample %ld at step %g", k, steps[k]);
  if (ns > 0 && ns <= 64)
    CHECK(steps[ns - 1] == TOTAL, "a's last sample at step %g", steps[ns - 1]);
  const long nsnap = rows(a->out_path, "snapshots/step", steps, 64);
  CHECK(nsnap == TOTAL / SNAP + 1 + (TOTAL % SNAP != 0), "a's snapshots: %ld rows", nsnap);
  tb_checkpoint_run ra;
  CHECK(tb_checkpoint_read_run(a->ckpt_path, &ra, &err) == 0, "a's checkpoint run: %s", err.msg);
  CHECK(ra.total_steps == TOTAL && ra.samples == ns - 1 && ra.analysis == 1 &&
            strcmp(ra.output, a->out_path) == 0,
        "a's checkpoint: total %ld, %ld samples (the end's extra one not yet), output %s",
        ra.total_steps, ra.samples, ra.output);
}

/* B: its stop flag raised after STOP_AFTER steps; it ends there, at a checkpoint. Returns the
 * step it stopped at. */
static long stopped(run *b, const tb_profile *prof, const char *dir) {
  tb_err err;
  tb_err_clear(&err);
  tb_drive d;
  tb_drive_summary sum;
  stopper st = {0, STOP_AFTER, -1, 0};
  CHECK(start_new(b, &prof->p, dir, "b", &err) == 0, "start b: %s", err.msg);
  schedule(&d, b, NULL);
  d.stop = &st.flag;
  d.progress = stop_later, d.progress_ctx = &st;
  CHECK(tb_run_drive(&d, &sum, &err) == 0, "drive b: %s", err.msg);
  CHECK(finish(b, &sum.end_err) == 0, "b's end: %s", sum.end_err.msg);
  CHECK(st.calls > 0 && st.raised_at >= STOP_AFTER, "stop raised at %ld", st.raised_at);
  CHECK(sum.stopped && b->s.step == st.raised_at && b->s.step < TOTAL,
        "b stopped at %ld (flag raised at %ld)", b->s.step, st.raised_at);
  CHECK(sum.checkpoint_written, "b's checkpoint written");
  return b->s.step;
}

/* C: b continued from its checkpoint to TOTAL, against a: every grain and every series. */
static void continued(run *c, const run *b, const run *a, long stopped_at) {
  tb_err err;
  tb_err_clear(&err);
  tb_drive d;
  tb_drive_summary sum;
  tb_checkpoint_run resume;
  CHECK(start_restart(c, b, &resume, &err) == 0, "restart: %s", err.msg);
  CHECK(c->s.step == stopped_at, "the checkpoint holds step %ld, the stop's %ld", c->s.step,
        stopped_at);
  CHECK(resume.total_steps == TOTAL && resume.samples == stopped_at / SAMPLE + 1 &&
            resume.next_sample > stopped_at && resume.next_sample <= stopped_at + SAMPLE,
        "the checkpoint's run: total %ld, %ld samples, next sample at %ld", resume.total_steps,
        resume.samples, resume.next_sample);
  schedule(&d, c, &resume);
  CHECK(d.total == TOTAL && d.next_sample == resume.next_sample, "the resumed schedule");
  CHECK(tb_run_drive(&d, &sum, &err) == 0, "drive c: %s", err.msg);
  CHECK(finish(c, &sum.end_err) == 0, "c's end: %s", sum.end_err.msg);
  CHECK(sum.step_start == stopped_at && c->s.step == TOTAL, "c ran %ld to %ld", sum.step_start,
        c->s.step);
  CHECK(c->s.g.n == a->s.g.n, "grain counts");
  const size_t bad = differing_grains(&a->s, &c->s);
  CHECK(bad == 0, "%zu of %zu grains differ between the straight and the continued run", bad,
        a->s.g.n);
  CHECK(a->s.nl.builds == c->s.nl.builds && a->s.run_max_overlap == c->s.run_max_overlap,
        "builds %ld/%ld, largest overlap", a->s.nl.builds, c->s.nl.builds);
  CHECK(rows(c->out_path, "series/step", NULL, 0) == expected_samples(), "the continued samples");
  int compared = 0;
  CHECK(same_series(a->out_path, c->out_path, &compared) == 0 && compared > 10,
        "the continued output's %d series are the straight run's, bit for bit", compared);
}

int main(void) {
  tb_profile prof;
  demo_bed(&prof);
  char dir[] = "/tmp/test_drive_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "temporary folder");
  check_schedule(&prof);
  run *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b), *c = calloc(1, sizeof *c);
  straight(a, &prof, dir);
  const long stopped_at = stopped(b, &prof, dir);
  continued(c, b, a, stopped_at);
  release(a), release(b), release(c);
  free(a), free(b), free(c);
  static const char *files[] = {"a.h5", "a.xmf", "a.drum.xmf", "a.ckpt",
                                "b.h5", "b.xmf", "b.drum.xmf", "b.ckpt"};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
    char p[300];
    snprintf(p, sizeof p, "%s/%s", dir, files[k]);
    unlink(p);
  }
  CHECK(rmdir(dir) == 0, "nothing else left in %s", dir);
  TEST_DONE();
}

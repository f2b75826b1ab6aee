/* tumble run: build the scene, integrate, write the time series and the final state. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/measure.h"
#include "tumble/params.h"
#include "tumble/report.h"
#include "tumble/scene.h"
#include "tumble/sim.h"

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
  if (t >= 3600) snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

static void write_final_csv(const tb_sim *s, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "tumble run: cannot write %s: %s\n", path, strerror(errno));
    return;
  }
  const tb_grains *g = &s->g;
  fprintf(f, "id,species,x,y,z,vx,vy,vz,wx,wy,wz,radius,x0,y0,z0\n");
  /* in id order, so that two runs compare line by line */
  uint32_t *at = malloc(g->n * sizeof(uint32_t));
  if (!at) {
    fclose(f);
    return;
  }
  for (size_t i = 0; i < g->n; i++) at[g->id[i]] = (uint32_t)i;
  for (size_t k = 0; k < g->n; k++) {
    size_t i = at[k];
    fprintf(f, "%u,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
            g->id[i], g->species[i], g->x[i], g->y[i], g->z[i], g->vx[i], g->vy[i], g->vz[i],
            g->wx[i], g->wy[i], g->wz[i], g->rad[i], g->x0[i], g->y0[i], g->z0[i]);
  }
  free(at);
  fclose(f);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

int tb_cmd_run(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  cli c;
  tb_profile prof;
  if (tb_cli_parse(argc, argv, 1, &c, &err) || tb_cli_load_profile(&c, &prof, &err)) return tb_cli_fail(&err, "run");
  const tb_params *p = &prof.p;
  /* output names: PREFIX.series.csv and PREFIX.final.csv; default PREFIX = profile stem */
  char prefix[512], series_path[600], final_path[600];
  if (c.out) snprintf(prefix, sizeof prefix, "%s", c.out);
  else {
    const char *b = strrchr(c.profile, '/');
    b = b ? b + 1 : c.profile;
    snprintf(prefix, sizeof prefix, "%s", b);
    char *dot = strrchr(prefix, '.');
    if (dot && dot != prefix) *dot = '\0';
  }
  snprintf(series_path, sizeof series_path, "%s.series.csv", prefix);
  snprintf(final_path, sizeof final_path, "%s.final.csv", prefix);
  if (!c.force && (exists(series_path) || exists(final_path))) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s exists: refusing to overwrite; give --force or another -o",
               exists(series_path) ? series_path : final_path);
    return tb_cli_fail(&err, "run");
  }
  if (c.threads > 0) omp_set_num_threads(c.threads);
  size_t count[TB_NSPECIES];
  if (tb_scene_count(p, count, &err)) return tb_cli_fail(&err, "run");
  tb_sim *s = malloc(sizeof *s);
  if (!s) return fprintf(stderr, "tumble run: out of memory\n"), TB_EXIT_INPUT;
  fprintf(stderr, "tumble run: %s\n", c.profile);
  if (tb_sim_init(s, p, &err)) {
    int rc = tb_cli_fail(&err, "run");
    free(s);
    return rc;
  }
  tb_report_print(p, &s->model, count, stderr);
  const double period = p->rotation_rate > 0 ? 1.0 / p->rotation_rate : 1.0; /* s per rotation */
  const double rotations = c.rotations > 0 ? c.rotations : p->rotations;
  const long total = c.steps > 0 ? c.steps : (long)llround(rotations * period / s->dt);
  long sample_every = (long)llround(p->sample_interval * period / s->dt);
  if (sample_every < 1) sample_every = 1;
  fprintf(stderr, "run:     %ld steps (%.3g rotations), %d threads, output %s.{series,final}.csv\n",
          total, total * s->dt / period, omp_get_max_threads(), prefix);
  FILE *series = fopen(series_path, "w");
  if (!series) {
    fprintf(stderr, "tumble run: cannot write %s: %s\n", series_path, strerror(errno));
    tb_sim_free(s);
    free(s);
    return TB_EXIT_INPUT;
  }
  fprintf(series, "step,time_s,rotations,ke_trans_J,ke_rot_J,angle_deg,com_y_m,com_z_m,"
                  "max_overlap_pct,inside,contacts\n");
  const int tty = isatty(fileno(stderr));
  const double t_start = now_s();
  double t_last = t_start;
  long next_sample = 0;
  int rc = 0;
  tb_bed_state bed;
  while (1) {
    if (s->step >= next_sample || s->step >= total) {
      tb_measure_bed(&s->g, s->radius, s->half_len, &bed);
      fprintf(series, "%ld,%.9g,%.6g,%.6g,%.6g,%.4f,%.6g,%.6g,%.4f,%zu,%zu\n", s->step,
              tb_sim_time(s), tb_sim_time(s) / period, bed.ke_trans, bed.ke_rot, bed.angle_deg,
              bed.com[1], bed.com[2], 100 * s->max_overlap_ratio, bed.inside, s->contacts);
      fflush(series);
      next_sample += sample_every;
    }
    if (s->step >= total) break;
    long chunk = next_sample - s->step;
    if (chunk > total - s->step) chunk = total - s->step;
    if (chunk > 500) chunk = 500;
    if (tb_sim_run(s, chunk, &err)) {
      rc = err.code;
      break;
    }
    const double t = now_s();
    if (t - t_last >= (tty ? 0.5 : p->progress_interval)) {
      t_last = t;
      const double el = t - t_start, sps = s->step / el;
      char eta[32];
      fmt_hms((total - s->step) / sps, eta, sizeof eta);
      tb_measure_bed(&s->g, s->radius, s->half_len, &bed);
      fprintf(stderr, "%srotation %.2f/%.2f  %.0f steps/s  %.3g particle-steps/s  ETA %s  "
                      "overlap %.2f%%  KE %.3g J%s",
              tty ? "\r" : "", tb_sim_time(s) / period, total * s->dt / period, sps,
              sps * (double)s->g.n, eta, 100 * s->max_overlap_ratio, bed.ke_trans + bed.ke_rot,
              tty ? "   " : "\n");
    }
  }
  fclose(series);
  if (tty) fprintf(stderr, "\n");
  const double el = now_s() - t_start;
  write_final_csv(s, final_path);
  if (rc) {
    fprintf(stderr, "tumble run: stopped: %s\n", err.msg);
    fprintf(stderr, "tumble run: the state at the stop is in %s, the time series in %s\n",
            final_path, series_path);
  }
  tb_measure_bed(&s->g, s->radius, s->half_len, &bed);
  const double steps_done = (double)s->step;
  fprintf(stderr,
          "summary: %ld steps, t = %.4g s (%.3g rotations) in %.1f s: %.4g steps/s, %.4g "
          "particle-steps/s (%.4g per thread on %d threads)\n",
          s->step, tb_sim_time(s), tb_sim_time(s) / period, el, steps_done / el,
          steps_done * (double)s->g.n / el, steps_done * (double)s->g.n / el / omp_get_max_threads(),
          omp_get_max_threads());
  fprintf(stderr, "summary: grains inside the drum: %zu of %zu%s\n", bed.inside, s->g.n,
          bed.inside == s->g.n ? " (none lost)" : " (LOST GRAINS)");
  fprintf(stderr, "summary: free-surface angle %.1f degrees (bed centre of mass at y = %.4g m, "
                  "z = %.4g m)\n",
          bed.angle_deg, bed.com[1], bed.com[2]);
  fprintf(stderr, "summary: kinetic energy %.4g J (rotation %.4g J), largest overlap %.2f%% of a "
                  "mean pair diameter (over the run), %zu contacts, %ld neighbour builds\n",
          bed.ke_trans + bed.ke_rot, bed.ke_rot, 100 * s->run_max_overlap, s->contacts, s->nl.builds);
  const double tt = s->timer[0] + s->timer[1] + s->timer[2] + s->timer[3];
  fprintf(stderr, "summary: time per phase: pairs %.1f%%, walls %.1f%%, neighbours+sort %.1f%%, "
                  "integration %.1f%%\n",
          100 * s->timer[0] / tt, 100 * s->timer[1] / tt, 100 * s->timer[2] / tt,
          100 * s->timer[3] / tt);
  tb_sim_free(s);
  free(s);
  return rc;
}


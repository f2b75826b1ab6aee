/* tumble bench: particle-steps per second on a settled, rotating bed, per thread count, with the
 * time per phase, neighbours and contacts per grain, bytes per grain, the machine and the pinning.
 * The bed is built from the profile and run for --settle rotations (deterministic: the same bed on
 * any thread count), then every timed run starts from a copy of that bed. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cli.h"
#include "tumble/io/bed.h"
#include "tumble/model/scene.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"
#include "tumble/sys/topology.h"

typedef struct run_stat {
  double pss;                /* particle-steps/s */
  double phase[5];           /* s per step: forces, walls, neighbours, sort, integration */
  double npair, ncontact;    /* per grain */
  double busy[64], wait[64]; /* s per step, per thread: working in the step's pass, waiting */
  double speed[64];          /* per thread: relative speed the partition used at the end */
  int part[65];              /* the thread ranges of x-blocks at the end */
} run_stat;

static int cmp_d(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double bytes_per_grain(const tb_sim *s) {
  const double n = (double)s->g.n;
  const double grains = (double)tb_grains_bytes_per_grain() + sizeof(double) + sizeof(uint32_t) + 1;
  return grains + (double)tb_nlist_bytes_per_grain(&s->nl) + (double)tb_cells_bytes(&s->cells) / n +
         (double)s->nblocks * sizeof(tb_block_diag) / n;
}

/* LAMMPS data file of the current bed (bed.h), for bench/lammps_compare.sh. */
static int write_lammps(const tb_sim *s, const char *path) {
  tb_err err;
  tb_err_clear(&err);
  tb_bed b;
  int rc = tb_bed_from_sim(&b, s, &err);
  if (rc == 0) rc = tb_bed_write_lammps(&b, s, path, &err), tb_bed_free(&b);
  if (rc) fprintf(stderr, "%s\n", err.msg);
  return rc;
}

/* Cache of the settled bed: a state file (tb_state_write, the checkpoint format), named by a hash
 * of the resolved profile and the settle length. */
static uint64_t fnv1a(const char *s, size_t n, uint64_t h) {
  for (size_t i = 0; i < n; i++)
    h = (h ^ (unsigned char)s[i]) * 1099511628211ULL;
  return h;
}
static uint64_t bed_key(const tb_params *p, long settle_steps, size_t n) {
  char *buf = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&buf, &len);
  if (!m) return 0;
  tb_params_write(p, m);
  fprintf(m, "settle_steps=%ld n=%zu\n", settle_steps, n);
  fclose(m);
  uint64_t h = fnv1a(buf, len, 1469598103934665603ULL);
  free(buf);
  return h;
}

static void usage_bench(void) {
  fprintf(stderr, "usage: tumble bench PROFILE [--threads LIST] [--steps N] [--repeat K] "
                  "[--json FILE] [--settle ROTATIONS] [--bind cores|none] [--write-lammps FILE] "
                  "[--set section.key=value]...\n");
}

int tb_cmd_bench(int argc, char **argv) {
  const char *profile = NULL, *json = NULL, *lammps = NULL, *sets[64];
  int nsets = 0, threads[64], nthr = 0, repeat = 3, bind = TB_BIND_CORES;
  long steps = 2000;
  double settle = 1.0;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (a[0] == '-' && !v) {
      fprintf(stderr, "tumble bench: option %s needs a value\n", a);
      return TB_EXIT_INPUT;
    }
    if (strcmp(a, "--threads") == 0) {
      char buf[256];
      snprintf(buf, sizeof buf, "%s", v);
      for (char *tok = strtok(buf, ","); tok && nthr < 64; tok = strtok(NULL, ",")) {
        char *end;
        long t = strtol(tok, &end, 10);
        if (*end || t < 1 || t > 4096) {
          fprintf(stderr, "tumble bench: --threads '%s': expected a list like 1,2,4\n", v);
          return TB_EXIT_INPUT;
        }
        threads[nthr++] = (int)t;
      }
      i++;
    } else if (strcmp(a, "--steps") == 0) {
      steps = strtol(v, NULL, 10), i++;
      if (steps < 1) return fprintf(stderr, "tumble bench: --steps must be >= 1\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--repeat") == 0) {
      repeat = (int)strtol(v, NULL, 10), i++;
      if (repeat < 1 || repeat > 1000)
        return fprintf(stderr, "tumble bench: --repeat must be in [1, 1000]\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--settle") == 0) {
      settle = strtod(v, NULL), i++;
      if (!(settle >= 0))
        return fprintf(stderr, "tumble bench: --settle must be >= 0\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--json") == 0) {
      json = v, i++;
    } else if (strcmp(a, "--write-lammps") == 0) {
      lammps = v, i++;
    } else if (strcmp(a, "--bind") == 0) {
      bind = tb_bind_parse(v), i++;
      if (bind < 0) return fprintf(stderr, "tumble bench: --bind cores|none\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--set") == 0) {
      if (nsets < 64) sets[nsets++] = v;
      i++;
    } else if (a[0] == '-') {
      fprintf(stderr, "tumble bench: unknown option '%s'\n", a);
      usage_bench();
      return TB_EXIT_INPUT;
    } else {
      profile = a;
    }
  }
  if (!profile) return usage_bench(), TB_EXIT_INPUT;
  if (nthr == 0) {
    threads[nthr++] = 1;
    if (omp_get_num_procs() > 1) threads[nthr++] = omp_get_num_procs();
  }
  tb_err err;
  tb_err_clear(&err);
  cli c;
  memset(&c, 0, sizeof c);
  c.profile = profile;
  c.nsets = nsets;
  for (int k = 0; k < nsets; k++)
    c.sets[k] = sets[k];
  tb_profile prof;
  if (tb_cli_load_profile(&c, &prof, &err)) return tb_cli_fail(&err, "bench");
  tb_topology_summary topo;
  tb_topology_summary_get(&topo);
  tb_sim *s = malloc(sizeof *s);
  tb_grains bed;
  if (!s || tb_sim_init(s, &prof.p, &err)) return tb_cli_fail(&err, "bench");
  /* settle: on the largest thread count (the bed is the same on any count) */
  int tmax = 1;
  for (int k = 0; k < nthr; k++)
    tmax = threads[k] > tmax ? threads[k] : tmax;
  char pin[2048];
  tb_topology_bind_threads(tmax, bind, pin, sizeof pin, NULL);
  omp_set_num_threads(tmax);
  const long settle_steps = (long)llround(settle / prof.p.rotation_rate / s->dt);
  fprintf(stderr,
          "bench: %s, %zu grains, dt %.4g s; settled bed: %.3g rotations (%ld steps, "
          "deterministic on any thread count) on %d threads\n",
          profile, s->g.n, s->dt, settle, settle_steps, tmax);
  const uint64_t key = bed_key(&prof.p, settle_steps, s->g.n);
  char cache[600] = "";
  const char *home = getenv("HOME");
  if (home) {
    char dir[520];
    snprintf(dir, sizeof dir, "%s/.cache", home);
    mkdir(dir, 0755);
    snprintf(dir, sizeof dir, "%s/.cache/tumble", home);
    mkdir(dir, 0755);
    snprintf(cache, sizeof cache, "%s/bed-%016llx.state.h5", dir, (unsigned long long)key);
  }
  tb_err cerr;
  tb_err_clear(&cerr);
  struct stat st_cache;
  const int cached = cache[0] && stat(cache, &st_cache) == 0;
  if (cached && tb_state_read(s, cache, &cerr) == 0 && s->step == settle_steps) {
    fprintf(stderr, "bench: settled bed read from the cache %s\n", cache);
  } else {
    if (cached) { /* a damaged or foreign file: start from the profile again */
      fprintf(stderr, "bench: cache %s not used (%s); settling again\n", cache,
              cerr.count ? cerr.msg : "another step");
      tb_sim_free(s);
      if (tb_sim_init(s, &prof.p, &err)) return tb_cli_fail(&err, "bench");
    }
    double t0 = omp_get_wtime();
    if (tb_sim_run(s, settle_steps, &err)) return tb_cli_fail(&err, "bench");
    fprintf(stderr, "bench: settled in %.1f s\n", omp_get_wtime() - t0);
    tb_err_clear(&cerr);
    if (cache[0] && tb_state_write(s, cache, &cerr) == 0)
      fprintf(stderr, "bench: cached as %s\n", cache);
    else if (cache[0])
      fprintf(stderr, "bench: cannot cache the bed: %s\n", cerr.msg);
  }
  if (lammps && write_lammps(s, lammps))
    return fprintf(stderr, "tumble bench: cannot write %s\n", lammps), TB_EXIT_INPUT;
  if (tb_grains_alloc(&bed, s->g.n, &err)) return tb_cli_fail(&err, "bench");
  tb_grains_copy(&bed, &s->g);
  const long bed_step = s->step;
  run_stat *rs = calloc((size_t)nthr * repeat, sizeof *rs);
  char pins[64][512];
  double bpg = 0;
  for (int k = 0; k < nthr; k++) {
    tb_topology_bind_threads(threads[k], bind, pins[k], sizeof pins[k], NULL);
    omp_set_num_threads(threads[k]);
    for (int r = 0; r < repeat; r++) {
      tb_grains_copy(&s->g, &bed);
      s->step = bed_step;
      if (tb_sim_start(s, &err)) return tb_cli_fail(&err, "bench");
      memset(s->timer, 0, sizeof s->timer);
      for (int t = 0; t < s->nthread_diag; t++)
        s->tstat[t].busy = s->tstat[t].wait = 0;
      s->nl.time_sort = 0;
      double npair = 0, ncont = 0;
      const long builds0 = s->nl.builds;
      const double a = omp_get_wtime();
      for (long done = 0; done < steps;) { /* sample the list and contacts every 100 steps */
        const long chunk = steps - done < 100 ? steps - done : 100;
        if (tb_sim_run(s, chunk, &err)) return tb_cli_fail(&err, "bench");
        npair += (double)s->nl.npairs * chunk, ncont += (double)s->contacts * chunk;
        done += chunk;
      }
      const double el = omp_get_wtime() - a;
      run_stat *st = &rs[k * repeat + r];
      st->pss = (double)steps * (double)s->g.n / el;
      st->phase[0] = s->timer[TB_TIMER_PAIRS] / steps;
      st->phase[1] = s->timer[TB_TIMER_WALLS] / steps;
      st->phase[2] = (s->timer[TB_TIMER_NEIGHBOR] - s->nl.time_sort) / steps;
      st->phase[3] = s->nl.time_sort / steps;
      st->phase[4] = s->timer[TB_TIMER_INTEGRATE] / steps;
      st->npair = npair / steps / (double)s->g.n;
      for (int t = 0; t < threads[k] && t < 64; t++) {
        st->busy[t] = s->tstat[t].busy / steps, st->wait[t] = s->tstat[t].wait / steps;
        st->speed[t] = s->part_nt == threads[k] ? s->tstat[t].speed : 1.0;
        st->part[t] = s->part_nt == threads[k] ? s->part[t] : -1;
        st->part[t + 1] = s->part_nt == threads[k] ? s->part[t + 1] : -1;
      }
      st->ncontact = ncont / steps / (double)s->g.n;
      fprintf(stderr,
              "bench: %d threads, run %d/%d: %.4g particle-steps/s, %.1f steps per list build\n",
              threads[k], r + 1, repeat, st->pss, (double)steps / (double)(s->nl.builds - builds0));
    }
    bpg = bytes_per_grain(s);
  }
  /* summary */
  double med1 = 0;
  double *v = malloc((size_t)repeat * sizeof *v);
  FILE *js = json ? fopen(json, "w") : NULL;
  if (json && !js) fprintf(stderr, "tumble bench: cannot write %s\n", json);
  time_t now = time(NULL);
  char when[64];
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", localtime(&now));
  printf("# tumble bench %s: %zu grains, %ld steps x %d repeats per thread count, dt %.4g s, skin "
         "%.3g m, bed settled %.3g rotations (step %ld)\n",
         profile, s->g.n, steps, repeat, s->dt, prof.p.skin, settle, bed_step);
  printf(
      "# machine: %s, %d package(s), %d cores, %d hardware threads, %d NUMA node(s), L2 %ld KiB, "
      "L3 %ld KiB\n",
      topo.cpu_model, topo.packages, topo.cores, topo.pus, topo.numa_nodes, topo.l2_kib,
      topo.l3_kib);
  printf("%7s %12s %12s %12s %12s %6s %8s %8s %8s %8s %8s %6s %6s %6s\n", "threads", "Mps/s med",
         "min", "max", "per core", "eff%", "forces", "walls", "neigh", "sort", "integ", "nb/g",
         "ct/g", "B/g");
  if (js)
    fprintf(js,
            "{\n  \"profile\": \"%s\", \"grains\": %zu, \"steps\": %ld, \"repeat\": %d, "
            "\"dt\": %.6g, \"skin\": %.6g, \"settle_rotations\": %.3g, \"date\": \"%s\",\n"
            "  \"machine\": {\"cpu\": \"%s\", \"packages\": %d, \"cores\": %d, \"pus\": %d, "
            "\"numa\": %d, \"l2_kib\": %ld, \"l3_kib\": %ld},\n  \"bytes_per_grain\": %.1f,\n"
            "  \"runs\": [\n",
            profile, s->g.n, steps, repeat, s->dt, prof.p.skin, settle, when, topo.cpu_model,
            topo.packages, topo.cores, topo.pus, topo.numa_nodes, topo.l2_kib, topo.l3_kib, bpg);
  for (int k = 0; k < nthr; k++) {
    run_stat *st = &rs[k * repeat];
    for (int r = 0; r < repeat; r++)
      v[r] = st[r].pss;
    qsort(v, (size_t)repeat, sizeof *v, cmp_d);
    const double med = repeat % 2 ? v[repeat / 2] : 0.5 * (v[repeat / 2 - 1] + v[repeat / 2]);
    int mi = 0; /* the run closest to the median gives the phase times */
    for (int r = 1; r < repeat; r++)
      if (fabs(st[r].pss - med) < fabs(st[mi].pss - med)) mi = r;
    if (threads[k] == 1) med1 = med;
    const int cores = threads[k] < topo.cores || topo.cores <= 0 ? threads[k] : topo.cores;
    const double eff = med1 > 0 ? med / (med1 * threads[k]) : NAN;
    const double *ph = st[mi].phase;
    printf("%7d %12.4g %12.4g %12.4g %12.4g %6.1f %7.2fus %7.2fus %7.2fus %7.2fus %7.2fus %6.2f "
           "%6.2f %6.0f\n",
           threads[k], med / 1e6, v[0] / 1e6, v[repeat - 1] / 1e6, med / cores / 1e6, 100 * eff,
           1e6 * ph[0], 1e6 * ph[1], 1e6 * ph[2], 1e6 * ph[3], 1e6 * ph[4], st[mi].npair,
           st[mi].ncontact, bpg);
    printf("#   pinning (%d threads): %s; waiting: GOMP_SPINCOUNT=%s OMP_WAIT_POLICY=%s\n", threads[k],
           pins[k], getenv("GOMP_SPINCOUNT") ? getenv("GOMP_SPINCOUNT") : "unset (libgomp: 300000)",
           getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "unset");
    if (threads[k] >
        1) { /* where the parallel time goes: each thread's pass, its waits, its part */
      printf("#   per thread (us/step in the pass: working + waiting for a neighbour; x-blocks; "
             "relative speed):");
      for (int t = 0; t < threads[k] && t < 64; t++)
        printf("%s t%d %.1f + %.1f [%d,%d) %.2f", t ? "," : "", t, 1e6 * st[mi].busy[t],
               1e6 * st[mi].wait[t], st[mi].part[t], st[mi].part[t + 1], st[mi].speed[t]);
      printf("\n");
    }
    if (js) {
      fprintf(js,
              "    {\"threads\": %d, \"pss_median\": %.6g, \"pss_min\": %.6g, \"pss_max\": %.6g, "
              "\"pss_per_core_median\": %.6g, \"efficiency\": %.4f, \"phase_s_per_step\": "
              "{\"forces\": %.6g, \"walls\": %.6g, \"neighbours\": %.6g, \"sort\": %.6g, "
              "\"integration\": %.6g}, \"neighbours_per_grain\": %.4g, "
              "\"contacts_per_grain\": %.4g, \"pinning\": \"%s\", \"per_thread\": [",
              threads[k], med, v[0], v[repeat - 1], med / cores, isnan(eff) ? -1.0 : eff, ph[0],
              ph[1], ph[2], ph[3], ph[4], st[mi].npair, st[mi].ncontact, pins[k]);
      for (int t = 0; t < threads[k] && t < 64; t++) /* the run nearest the median */
        fprintf(js,
                "%s{\"busy_s_per_step\": %.6g, \"wait_s_per_step\": %.6g, \"blocks\": [%d, %d], "
                "\"speed\": %.4f}",
                t ? ", " : "", st[mi].busy[t], st[mi].wait[t], st[mi].part[t], st[mi].part[t + 1],
                st[mi].speed[t]);
      fprintf(js, "]}%s\n", k + 1 < nthr ? "," : "");
    }
  }
  printf(
      "# Mps/s: million particle-steps/s; per core: median / min(threads, cores); eff: median / "
      "(threads x 1-thread median); phases: wall time per step (forces + integ = the step's "
      "one pass: pair forces, and each layer's integration incl. zeroing and wall forces as "
      "soon as its forces are final, split by thread 0's share; walls = only evaluations "
      "outside a step); nb/g: half-list pairs per grain; ct/g: grain-grain contacts per grain\n");
  if (js) {
    fprintf(js, "  ]\n}\n");
    fclose(js);
  }
  free(v);
  free(rs);
  tb_grains_free(&bed);
  tb_sim_free(s);
  free(s);
  return 0;
}

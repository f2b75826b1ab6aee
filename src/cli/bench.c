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
#include "tumble/engine/isa.h"
#include "tumble/engine/scene.h"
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
  int tiled, tiled_units;    /* the schedule at the end: tiled (its units) or ranges */
  long builds;               /* list builds during the run */
  double bpart[TB_NLIST_PARTS]; /* s per step in each part of the list's build (TB_NLIST_PART_*) */
} run_stat;

/* The command line of tumble bench. */
typedef struct bench_opts {
  const char *profile, *json, *lammps, *sets[64];
  int nsets, threads[64], nthr, repeat, bind;
  long steps;
  double settle; /* rotations */
} bench_opts;

/* One thread count's runs summed up: the median run's numbers. */
typedef struct bench_row {
  double med, min, max; /* particle-steps/s */
  double per_core, eff;
  const run_stat *mid; /* the run closest to the median: its phase times */
} bench_row;

static int cmp_d(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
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

/* Cache of the settled bed: a state file (tb_checkpoint_write, the checkpoint format), named by a hash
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

/* --threads 1,2,4 into o->threads; 0 or the exit code */
static int parse_threads(bench_opts *o, const char *v) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", v);
  for (char *tok = strtok(buf, ","); tok && o->nthr < 64; tok = strtok(NULL, ",")) {
    char *end;
    long t = strtol(tok, &end, 10);
    if (*end || t < 1 || t > 4096) {
      fprintf(stderr, "tumble bench: --threads '%s': expected a list like 1,2,4\n", v);
      return TB_EXIT_INPUT;
    }
    o->threads[o->nthr++] = (int)t;
  }
  return 0;
}

/* The options (every one takes a value) and the profile; 0 or the exit code. Without --threads:
 * 1 and every processor. */
static int parse_bench(int argc, char **argv, bench_opts *o) {
  memset(o, 0, sizeof *o);
  o->repeat = 3, o->bind = TB_BIND_CORES, o->steps = 2000, o->settle = 1.0;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (a[0] == '-' && !v) {
      fprintf(stderr, "tumble bench: option %s needs a value\n", a);
      return TB_EXIT_INPUT;
    }
    if (strcmp(a, "--threads") == 0) {
      if (parse_threads(o, v)) return TB_EXIT_INPUT;
      i++;
    } else if (strcmp(a, "--steps") == 0) {
      o->steps = strtol(v, NULL, 10), i++;
      if (o->steps < 1)
        return fprintf(stderr, "tumble bench: --steps must be >= 1\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--repeat") == 0) {
      o->repeat = (int)strtol(v, NULL, 10), i++;
      if (o->repeat < 1 || o->repeat > 1000)
        return fprintf(stderr, "tumble bench: --repeat must be in [1, 1000]\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--settle") == 0) {
      o->settle = strtod(v, NULL), i++;
      if (!(o->settle >= 0))
        return fprintf(stderr, "tumble bench: --settle must be >= 0\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--json") == 0) {
      o->json = v, i++;
    } else if (strcmp(a, "--write-lammps") == 0) {
      o->lammps = v, i++;
    } else if (strcmp(a, "--bind") == 0) {
      o->bind = tb_bind_parse(v), i++;
      if (o->bind < 0) return fprintf(stderr, "tumble bench: --bind cores|none\n"), TB_EXIT_INPUT;
    } else if (strcmp(a, "--set") == 0) {
      if (o->nsets < 64) o->sets[o->nsets++] = v;
      i++;
    } else if (a[0] == '-') {
      fprintf(stderr, "tumble bench: unknown option '%s'\n", a);
      usage_bench();
      return TB_EXIT_INPUT;
    } else {
      o->profile = a;
    }
  }
  if (!o->profile) return usage_bench(), TB_EXIT_INPUT;
  if (o->nthr == 0) {
    o->threads[o->nthr++] = 1;
    if (omp_get_num_procs() > 1) o->threads[o->nthr++] = omp_get_num_procs();
  }
  return 0;
}

/* ~/.cache/tumble/bed-KEY.state.h5 into cache ("" without a home) */
static void cache_path(uint64_t key, char *cache, size_t len) {
  cache[0] = '\0';
  const char *home = getenv("HOME");
  if (!home) return;
  char dir[520];
  snprintf(dir, sizeof dir, "%s/.cache", home);
  mkdir(dir, 0755);
  snprintf(dir, sizeof dir, "%s/.cache/tumble", home);
  mkdir(dir, 0755);
  snprintf(cache, len, "%s/bed-%016llx.state.h5", dir, (unsigned long long)key);
}

/* s (just set up from the profile) settled for settle_steps, or read from the cache of an earlier
 * settle (a damaged or foreign file: settled again); the result cached. 0 or the exit code. */
static int settle_bed(tb_sim *s, const tb_params *p, long settle_steps) {
  tb_err err, cerr;
  tb_err_clear(&err);
  tb_err_clear(&cerr);
  char cache[600];
  cache_path(bed_key(p, settle_steps, tb_sim_grain_count(s)), cache, sizeof cache);
  struct stat st_cache;
  const int cached = cache[0] && stat(cache, &st_cache) == 0;
  if (cached && tb_checkpoint_read(s, cache, &cerr) == 0 && tb_sim_step(s) == settle_steps) {
    fprintf(stderr, "bench: settled bed read from the cache %s\n", cache);
    return 0;
  }
  if (cached) { /* a damaged or foreign file: start from the profile again */
    fprintf(stderr, "bench: cache %s not used (%s); settling again\n", cache,
            cerr.count ? cerr.msg : "another step");
    tb_sim_free(s);
    if (tb_sim_init(s, p, &err)) return tb_cli_fail(&err, "bench");
  }
  double t0 = omp_get_wtime();
  if (tb_sim_run(s, settle_steps, &err)) return tb_cli_fail(&err, "bench");
  fprintf(stderr, "bench: settled in %.1f s\n", omp_get_wtime() - t0);
  tb_err_clear(&cerr);
  if (cache[0] && tb_checkpoint_write(s, cache, &cerr) == 0)
    fprintf(stderr, "bench: cached as %s\n", cache);
  else if (cache[0])
    fprintf(stderr, "bench: cannot cache the bed: %s\n", cerr.msg);
  return 0;
}

/* One timed run of steps from the bed on the current thread count into st; the list and the
 * contacts sampled every 100 steps. 0 or the exit code. */
static int time_run(tb_sim *s, const tb_grains *bed, long bed_step, long steps, int nt,
                    run_stat *st) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim_set_bed(s, bed, bed_step);
  if (tb_sim_start(s, &err)) return tb_cli_fail(&err, "bench");
  tb_sim_counters_reset(s);
  double npair = 0, ncont = 0;
  tb_sim_counters c;
  tb_sim_counters_get(s, &c);
  const long builds0 = c.builds;
  const double a = omp_get_wtime();
  for (long done = 0; done < steps;) {
    const long chunk = steps - done < 100 ? steps - done : 100;
    if (tb_sim_run(s, chunk, &err)) return tb_cli_fail(&err, "bench");
    tb_sim_counters_get(s, &c);
    npair += (double)c.npairs * chunk, ncont += (double)c.contacts * chunk;
    done += chunk;
  }
  const double el = omp_get_wtime() - a;
  const double n = (double)tb_sim_grain_count(s);
  st->pss = (double)steps * n / el;
  st->phase[0] = c.pairs_s / steps;
  st->phase[1] = c.walls_s / steps;
  st->phase[2] = c.neighbor_s / steps;
  st->phase[3] = c.sort_s / steps;
  st->phase[4] = c.integrate_s / steps;
  st->npair = npair / steps / n;
  for (int t = 0; t < nt && t < TB_SIM_MAX_COUNTED_THREADS; t++) {
    st->busy[t] = c.busy_s[t] / steps, st->wait[t] = c.wait_s[t] / steps;
    st->speed[t] = c.threads == nt ? c.speed[t] : 1.0;
    st->part[t] = c.threads == nt ? c.part[t] : -1;
    st->part[t + 1] = c.threads == nt ? c.part[t + 1] : -1;
  }
  st->ncontact = ncont / steps / n;
  st->tiled = c.tiled, st->tiled_units = c.tiled_units;
  st->builds = c.builds - builds0;
  for (int k = 0; k < TB_NLIST_PARTS; k++)
    st->bpart[k] = c.build_part_s[k] / steps;
  return 0;
}

/* --repeat runs on every thread count into rs (repeat per count), each count's pinning into
 * pins; *bpg: bytes per grain. 0 or the exit code. */
static int time_runs(tb_sim *s, const tb_grains *bed, const bench_opts *o, run_stat *rs,
                     char pins[][512], double *bpg) {
  const long bed_step = tb_sim_step(s);
  for (int k = 0; k < o->nthr; k++) {
    tb_topology_bind_threads(o->threads[k], o->bind, pins[k], sizeof pins[k], NULL);
    omp_set_num_threads(o->threads[k]);
    for (int r = 0; r < o->repeat; r++) {
      run_stat *st = &rs[k * o->repeat + r];
      const int rc = time_run(s, bed, bed_step, o->steps, o->threads[k], st);
      if (rc) return rc;
      fprintf(stderr,
              "bench: %d threads, run %d/%d: %.4g particle-steps/s, %.1f steps per list build\n",
              o->threads[k], r + 1, o->repeat, st->pss, (double)o->steps / (double)st->builds);
    }
    *bpg = tb_sim_bytes_per_grain(s);
  }
  return 0;
}

/* The median, range and efficiency of one thread count's runs (*med1: the 1-thread median, 0 if
 * not yet known; set here on 1 thread); v: scratch of repeat values, left sorted. */
static bench_row summarise(const run_stat *st, int repeat, int threads, int cores, double *med1,
                           double *v) {
  for (int r = 0; r < repeat; r++)
    v[r] = st[r].pss;
  qsort(v, (size_t)repeat, sizeof *v, cmp_d);
  bench_row w;
  w.med = repeat % 2 ? v[repeat / 2] : 0.5 * (v[repeat / 2 - 1] + v[repeat / 2]);
  w.min = v[0], w.max = v[repeat - 1];
  int mi = 0; /* the run closest to the median gives the phase times */
  for (int r = 1; r < repeat; r++)
    if (fabs(st[r].pss - w.med) < fabs(st[mi].pss - w.med)) mi = r;
  w.mid = &st[mi];
  if (threads == 1) *med1 = w.med;
  const int c = threads < cores || cores <= 0 ? threads : cores;
  w.per_core = w.med / c;
  w.eff = *med1 > 0 ? w.med / (*med1 * threads) : NAN;
  return w;
}

static void print_header(const bench_opts *o, const tb_sim *s, const tb_params *p, long bed_step,
                         const tb_topology_summary *topo) {
  printf("# tumble bench %s: %zu grains, %ld steps x %d repeats per thread count, dt %.4g s, skin "
         "%.3g m, bed settled %.3g rotations (step %ld)\n",
         o->profile, tb_sim_grain_count(s), o->steps, o->repeat, tb_sim_dt(s), p->skin, o->settle, bed_step);
  printf("# pair blocks prefetch their layers' force lines: %s (on from %d grains)\n",
         tb_sim_prefetch_layers(s) ? "yes" : "no", TB_PREFETCH_LAYERS_MIN);
  printf(
      "# machine: %s, %d package(s), %d cores, %d hardware threads, %d NUMA node(s), L2 %ld KiB, "
      "L3 %ld KiB\n",
      topo->cpu_model, topo->packages, topo->cores, topo->pus, topo->numa_nodes, topo->l2_kib,
      topo->l3_kib);
  printf("# vector path: %s, %s (TUMBLE_ISA chooses; tumble info lists them)\n", tb_isa_name(),
         tb_isa_what());
  printf("%7s %12s %12s %12s %12s %6s %8s %8s %8s %8s %8s %6s %6s %6s\n", "threads", "Mps/s med",
         "min", "max", "per core", "eff%", "forces", "walls", "neigh", "sort", "integ", "nb/g",
         "ct/g", "B/g");
}

/* One thread count's line, its pinning and, on several threads, where their time went. */
static void print_row(const bench_row *w, int threads, const char *pins, double bpg) {
  const run_stat *m = w->mid;
  const double *ph = m->phase;
  printf("%7d %12.4g %12.4g %12.4g %12.4g %6.1f %7.2fus %7.2fus %7.2fus %7.2fus %7.2fus %6.2f "
         "%6.2f %6.0f\n",
         threads, w->med / 1e6, w->min / 1e6, w->max / 1e6, w->per_core / 1e6, 100 * w->eff,
         1e6 * ph[0], 1e6 * ph[1], 1e6 * ph[2], 1e6 * ph[3], 1e6 * ph[4], m->npair, m->ncontact,
         bpg);
  printf("#   pinning (%d threads): %s; waiting: GOMP_SPINCOUNT=%s OMP_WAIT_POLICY=%s\n", threads,
         pins, getenv("GOMP_SPINCOUNT") ? getenv("GOMP_SPINCOUNT") : "unset (libgomp: 300000)",
         getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "unset");
  if (threads > 1) { /* where the parallel time goes: each thread's pass, its waits, its part */
    if (m->tiled)
      printf("#   schedule: tiled, %d units (engine/tiles.h; x-blocks below: the walls' ranges)\n",
             m->tiled_units);
    else
      printf("#   schedule: ranges of x-blocks (engine/schedule.h)\n");
    printf("#   per thread (us/step in the pass: working + waiting for a neighbour; x-blocks; "
           "relative speed):");
    for (int t = 0; t < threads && t < 64; t++)
      printf("%s t%d %.1f + %.1f [%d,%d) %.2f", t ? "," : "", t, 1e6 * m->busy[t], 1e6 * m->wait[t],
             m->part[t], m->part[t + 1], m->speed[t]);
    printf("\n");
  }
}

static void json_header(FILE *js, const bench_opts *o, const tb_sim *s, const tb_params *p,
                        const tb_topology_summary *topo, double bpg) {
  time_t now = time(NULL);
  char when[64];
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", localtime(&now));
  fprintf(js,
          "{\n  \"profile\": \"%s\", \"grains\": %zu, \"steps\": %ld, \"repeat\": %d, "
          "\"dt\": %.6g, \"skin\": %.6g, \"settle_rotations\": %.3g, \"date\": \"%s\",\n"
          "  \"machine\": {\"cpu\": \"%s\", \"packages\": %d, \"cores\": %d, \"pus\": %d, "
          "\"numa\": %d, \"l2_kib\": %ld, \"l3_kib\": %ld},\n  \"bytes_per_grain\": %.1f, "
          "\"vector_path\": \"%s\",\n",
          o->profile, tb_sim_grain_count(s), o->steps, o->repeat, tb_sim_dt(s), p->skin, o->settle, when, topo->cpu_model,
          topo->packages, topo->cores, topo->pus, topo->numa_nodes, topo->l2_kib, topo->l3_kib,
          bpg, tb_isa_name());
  /* the settled bed's blocks, for the scaling model (bench/scaling_model.py): each block's listed
   * pairs, the grains it sweeps, and the work the partition balances (tb_sim_block_work) */
  const char *names[3] = {"pairs", "sweep_grains", "work"};
  fprintf(js, "  \"blocks\": {");
  for (int q = 0; q < 3; q++) {
    fprintf(js, "%s\"%s\": [", q ? ", " : "", names[q]);
    for (int b = 0; b < tb_sim_nblocks(s); b++) {
      const unsigned long long pairs = tb_sim_block_pairs(s, b);
      const unsigned long long work = tb_sim_block_work(s, b);
      const unsigned long long v = q == 0 ? pairs : q == 1 ? (work - 3 * pairs) / 4 : work;
      fprintf(js, "%s%llu", b ? "," : "", v);
    }
    fprintf(js, "]");
  }
  /* both schedules' pass on n equal threads, simulated on this bed (tb_sim_schedule_model) */
  static const int NT[] = {1, 2, 4, 8, 16, 32, 64};
  double rg[7], tl[7];
  int un[7];
  for (int k = 0; k < 7; k++)
    if (tb_sim_schedule_model(s, NT[k], &rg[k], &tl[k], &un[k])) rg[k] = tl[k] = -1, un[k] = 0;
  fprintf(js, "},\n  \"schedule_model\": {\"threads\": [1, 2, 4, 8, 16, 32, 64], "
              "\"ranges_makespan\": [");
  for (int k = 0; k < 7; k++)
    fprintf(js, "%s%.6g", k ? ", " : "", rg[k]);
  fprintf(js, "], \"tiles_makespan\": [");
  for (int k = 0; k < 7; k++)
    fprintf(js, "%s%.6g", k ? ", " : "", tl[k]);
  fprintf(js, "], \"tiles_units\": [");
  for (int k = 0; k < 7; k++)
    fprintf(js, "%s%d", k ? ", " : "", un[k]);
  fprintf(js, "]},\n  \"runs\": [\n");
}

static void json_row(FILE *js, const bench_row *w, int threads, long steps, const char *pins,
                     int last) {
  const run_stat *m = w->mid;
  const double *ph = m->phase;
  fprintf(js,
          "    {\"threads\": %d, \"pss_median\": %.6g, \"pss_min\": %.6g, \"pss_max\": %.6g, "
          "\"pss_per_core_median\": %.6g, \"efficiency\": %.4f, \"phase_s_per_step\": "
          "{\"forces\": %.6g, \"walls\": %.6g, \"neighbours\": %.6g, \"sort\": %.6g, "
          "\"integration\": %.6g}, \"neighbours_per_grain\": %.4g, "
          "\"contacts_per_grain\": %.4g, \"steps_per_build\": %.4g, \"pinning\": \"%s\", "
          "\"schedule\": \"%s\", \"tiled_units\": %d, \"per_thread\": [",
          threads, w->med, w->min, w->max, w->per_core, isnan(w->eff) ? -1.0 : w->eff, ph[0], ph[1],
          ph[2], ph[3], ph[4], m->npair, m->ncontact,
          m->builds > 0 ? (double)steps / (double)m->builds : -1.0, pins,
          m->tiled ? "tiles" : "ranges", m->tiled_units);
  for (int t = 0; t < threads && t < 64; t++) /* the run nearest the median */
    fprintf(js,
            "%s{\"busy_s_per_step\": %.6g, \"wait_s_per_step\": %.6g, \"blocks\": [%d, %d], "
            "\"speed\": %.4f}",
            t ? ", " : "", m->busy[t], m->wait[t], m->part[t], m->part[t + 1], m->speed[t]);
  static const char *const part_names[TB_NLIST_PARTS] = TB_NLIST_PART_NAMES;
  fprintf(js, "], \"build_parts_s_per_step\": {");
  for (int k = 0; k < TB_NLIST_PARTS; k++)
    fprintf(js, "%s\"%s\": %.6g", k ? ", " : "", part_names[k], m->bpart[k]);
  fprintf(js, "}}%s\n", last ? "" : ",");
}

/* The table on stdout and, with --json, the same numbers in a file. */
static void report(const bench_opts *o, const tb_sim *s, const tb_params *p, long bed_step,
                   const tb_topology_summary *topo, const run_stat *rs, char pins[][512],
                   double bpg) {
  double med1 = 0;
  double *v = malloc((size_t)o->repeat * sizeof *v);
  FILE *js = o->json ? fopen(o->json, "w") : NULL;
  if (o->json && !js) fprintf(stderr, "tumble bench: cannot write %s\n", o->json);
  print_header(o, s, p, bed_step, topo);
  if (js) json_header(js, o, s, p, topo, bpg);
  for (int k = 0; k < o->nthr; k++) {
    const bench_row w =
        summarise(&rs[k * o->repeat], o->repeat, o->threads[k], topo->cores, &med1, v);
    print_row(&w, o->threads[k], pins[k], bpg);
    if (js) json_row(js, &w, o->threads[k], o->steps, pins[k], k + 1 == o->nthr);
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
}

/* The settled bed (on the largest thread count: the bed is the same on any count), the LAMMPS
 * file of it, the timed runs from copies of it and the report. 0 or the exit code. */
static int bench(const bench_opts *o, tb_sim *s, const tb_profile *prof) {
  tb_err err;
  tb_err_clear(&err);
  tb_topology_summary topo;
  tb_topology_summary_get(&topo);
  int tmax = 1;
  for (int k = 0; k < o->nthr; k++)
    tmax = o->threads[k] > tmax ? o->threads[k] : tmax;
  char pin[2048];
  tb_topology_bind_threads(tmax, o->bind, pin, sizeof pin, NULL);
  omp_set_num_threads(tmax);
  const long settle_steps = (long)llround(o->settle / prof->p.rotation_rate / tb_sim_dt(s));
  fprintf(stderr,
          "bench: %s, %zu grains, dt %.4g s; settled bed: %.3g rotations (%ld steps, "
          "deterministic on any thread count) on %d threads\n",
          o->profile, tb_sim_grain_count(s), tb_sim_dt(s), o->settle, settle_steps, tmax);
  int rc = settle_bed(s, &prof->p, settle_steps);
  if (rc) return rc;
  if (o->lammps && write_lammps(s, o->lammps))
    return fprintf(stderr, "tumble bench: cannot write %s\n", o->lammps), TB_EXIT_INPUT;
  tb_grains bed;
  if (tb_grains_alloc(&bed, tb_sim_grain_count(s), &err)) return tb_cli_fail(&err, "bench");
  tb_sim_copy_grains(s, &bed);
  const long bed_step = tb_sim_step(s);
  run_stat *rs = calloc((size_t)o->nthr * o->repeat, sizeof *rs);
  char pins[64][512];
  double bpg = 0;
  rc = time_runs(s, &bed, o, rs, pins, &bpg);
  if (rc == 0) report(o, s, &prof->p, bed_step, &topo, rs, pins, bpg);
  free(rs);
  tb_grains_free(&bed);
  return rc;
}

int tb_cmd_bench(int argc, char **argv) {
  bench_opts o;
  int rc = parse_bench(argc, argv, &o);
  if (rc) return rc;
  tb_err err;
  tb_err_clear(&err);
  cli c;
  memset(&c, 0, sizeof c);
  c.profile = o.profile;
  c.nsets = o.nsets;
  for (int k = 0; k < o.nsets; k++)
    c.sets[k] = o.sets[k];
  tb_profile prof;
  if (tb_cli_load_profile(&c, &prof, &err)) return tb_cli_fail(&err, "bench");
  tb_sim *s = malloc(sizeof *s);
  if (!s || tb_sim_init(s, &prof.p, &err)) return tb_cli_fail(&err, "bench");
  rc = bench(&o, s, &prof);
  if (rc == 0) tb_sim_free(s), free(s);
  return rc;
}

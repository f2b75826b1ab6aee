/* tumble ensemble PROFILE -o DIR --realisations K: K realisations of one scene (scene.seed = S,
 * S + 1, ...; SPEC §1: the same grid, counts and pulse, another microstate), run as child
 * `tumble run` processes, at most J at a time on T threads each (J x T: the free cores), each
 * with its own output, checkpoint and log in DIR. Resumable: a realisation that reached the
 * rotations asked for is skipped (DIR/sSEED.done holds them), one with a checkpoint continues
 * from it, the others start. SIGINT/SIGTERM are passed on (each run checkpoints and stops) and
 * the same command continues later. --only I runs realisation I alone (1-based), so that a
 * scheduler's job array spreads the ensemble (README: Slurm). `tumble analyze DIR/s*.h5` pools
 * them. */
#define _POSIX_C_SOURCE 200809L
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include <errno.h>
#include <sched.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

static volatile sig_atomic_t stop_signal = 0;
static void on_signal(int sig) {
  stop_signal = sig;
}

typedef struct real {
  long long seed;
  pid_t pid; /* 0: not running */
  int state; /* 0 waiting, 1 running, 2 done, 3 failed, 4 stopped */
  double t0;
} real;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int file_exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* the rotations a realisation reached (its .done file), 0 if none */
static double done_rotations(const char *dir, long long seed) {
  char p[1200];
  snprintf(p, sizeof p, "%s/s%lld.done", dir, seed);
  FILE *f = fopen(p, "r");
  double r = 0;
  if (f) {
    if (fscanf(f, "%lf", &r) != 1) r = 0;
    fclose(f);
  }
  return r;
}

static void usage(FILE *f) {
  fputs(
      "usage: tumble ensemble PROFILE -o DIR --realisations K [--rotations R] [--first-seed S]\n"
      "                       [--threads-per-run T] [--jobs J] [--only I] [--set key=value]...\n"
      "  K realisations of PROFILE (scene.seed = S .. S+K-1, default S = 1: the same grid, grain\n"
      "  counts and pulse, each grain given a random velocity; seed 0 is the grid at rest), as\n"
      "  tumble run processes, at most J at a time on T threads each (default T = 1 and J = the\n"
      "  cores / T: give only the free cores). Each writes DIR/sSEED.h5, .ckpt and .log. Run the\n"
      "  same command again to continue: finished realisations are skipped, stopped ones go on\n"
      "  from their checkpoints. SIGINT/SIGTERM stop every run at a checkpoint. --only I runs\n"
      "  realisation I (1..K) alone, e.g. I = $SLURM_ARRAY_TASK_ID in a job array (README).\n"
      "  Afterwards: tumble analyze DIR/s*.h5 pools them.\n",
      f);
}

static pid_t launch(const char *self, const cli *c, const char *dir, long long seed, int threads,
                    double rotations, int resume) {
  char out[1200], ckpt[1200], logp[1200], seedset[64], rot[64], thr[16];
  snprintf(out, sizeof out, "%s/s%lld.h5", dir, seed);
  snprintf(ckpt, sizeof ckpt, "%s/s%lld.ckpt", dir, seed);
  snprintf(logp, sizeof logp, "%s/s%lld.log", dir, seed);
  snprintf(seedset, sizeof seedset, "scene.seed=%lld", seed);
  snprintf(rot, sizeof rot, "%.17g", rotations);
  snprintf(thr, sizeof thr, "%d", threads);
  const char *argv[160];
  int n = 0;
  argv[n++] = "tumble";
  argv[n++] = "run";
  if (resume) {
    argv[n++] = "--restart", argv[n++] = ckpt;
  } else {
    argv[n++] = c->profile;
    for (int k = 0; k < c->nsets; k++)
      argv[n++] = "--set", argv[n++] = c->sets[k];
    argv[n++] = "--set", argv[n++] = seedset;
    argv[n++] = "-o", argv[n++] = out;
    argv[n++] = "--force"; /* an output without a checkpoint: a run killed before its first */
  }
  argv[n++] = "--rotations", argv[n++] = rot;
  argv[n++] = "--threads", argv[n++] = thr;
  argv[n] = NULL;
  fflush(stdout), fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(logp, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2), close(fd);
    signal(SIGINT, SIG_IGN); /* a terminal's ^C reaches the ensemble, which passes on SIGTERM */
    execv(self, (char *const *)argv);
    fprintf(stderr, "tumble ensemble: cannot execute %s: %s\n", self, strerror(errno));
    _exit(127);
  }
  return pid;
}

/* What the command line asks for, checked before any run starts. */
typedef struct ensemble {
  long K, first, only; /* realisations, the first seed, --only I (0: all) */
  int T, J;            /* threads per run, runs at a time (0: the cores / T) */
  cli c;               /* the options passed on to tumble run */
  tb_profile prof;
  double R; /* rotations per realisation */
} ensemble;

/* The ensemble's own options out of argv (their values into e), the rest (PROFILE, --set,
 * --rotations, -o) into rest for tb_cli_parse; run's options the ensemble sets itself refused. */
static int split_options(int argc, char **argv, ensemble *e, char **rest, tb_err *err) {
  int nr = 0;
  rest[nr++] = argv[0], rest[nr++] = argv[1];
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    long *lp = strcmp(a, "--realisations") == 0 ? &e->K
               : strcmp(a, "--first-seed") == 0 ? &e->first
               : strcmp(a, "--only") == 0       ? &e->only
                                                : NULL;
    int *ip = strcmp(a, "--threads-per-run") == 0 ? &e->T : strcmp(a, "--jobs") == 0 ? &e->J : NULL;
    if (lp || ip) {
      char *end = NULL;
      const long x = v ? strtol(v, &end, 10) : 0;
      if (!v || *end || end == v || x < (lp == &e->first ? 1 : 1) || x > 100000) {
        tb_err_add(err, TB_EXIT_INPUT, "%s '%s': expected an integer >= 1", a, v ? v : "");
      } else if (lp) {
        *lp = x;
      } else {
        *ip = (int)x;
      }
      i++;
      continue;
    }
    if (strcmp(a, "--threads") == 0 || strcmp(a, "--restart") == 0 || strcmp(a, "--from") == 0 ||
        strcmp(a, "--steps") == 0 || strcmp(a, "--force") == 0 || strcmp(a, "--record") == 0) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s is not an ensemble option (see --help: --threads-per-run; the ensemble "
                 "restarts and forces by itself)",
                 a);
      continue;
    }
    rest[nr++] = argv[i];
  }
  return nr;
}

/* The options, the profile and the folder; -1 on bad input (in err). */
static int parse_ensemble(int argc, char **argv, ensemble *e, tb_err *err) {
  memset(e, 0, sizeof *e);
  e->first = 1, e->T = 1;
  char **rest = calloc((size_t)argc + 1, sizeof *rest);
  const int nr = split_options(argc, argv, e, rest, err);
  cli *c = &e->c;
  if (!err->count) tb_cli_parse(nr, rest, 1, c, err);
  free(rest); /* c points into argv's strings, not into rest */
  if (!err->count && !c->profile) tb_err_add(err, TB_EXIT_INPUT, "no PROFILE given (see --help)");
  if (!err->count && !c->out)
    tb_err_add(err, TB_EXIT_INPUT, "no -o DIR given: the folder of the realisations' files");
  if (!err->count && e->K < 1)
    tb_err_add(err, TB_EXIT_INPUT, "--realisations K is required (K >= 1)");
  if (!err->count && e->only > e->K)
    tb_err_add(err, TB_EXIT_INPUT, "--only %ld: there are %ld realisations", e->only, e->K);
  for (int k = 0; !err->count && k < c->nsets; k++)
    if (strncmp(c->sets[k], "scene.seed", 10) == 0)
      tb_err_add(err, TB_EXIT_INPUT,
                 "--set %s: the ensemble chooses the seeds (--first-seed S gives S .. S+K-1)",
                 c->sets[k]);
  if (!err->count) tb_cli_load_profile(c, &e->prof, err); /* bad input: refused before any run */
  if (!err->count && !(e->prof.p.agitation > 0))
    tb_err_add(err, TB_EXIT_INPUT,
               "scene.agitation = 0: every seed would give the same microstate (the grid at rest)");
  if (err->count) return -1;
  if (mkdir(c->out, 0777) != 0 && errno != EEXIST)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot create the folder: %s", c->out,
                      strerror(errno)),
           -1;
  e->R = c->rotations > 0 ? c->rotations : e->prof.p.rotations;
  return 0;
}

/* Every realisation's seed and state (done: it reached the rotations asked for; not ours under
 * --only); the number done and waiting. */
static real *plan_realisations(const ensemble *e, int *ndone, int *waiting) {
  real *rs = calloc((size_t)e->K, sizeof *rs);
  *ndone = *waiting = 0;
  for (long i = 0; i < e->K; i++) {
    rs[i].seed = e->first + i;
    if (e->only && i + 1 != e->only) {
      rs[i].state = 2;
      continue;
    }
    if (done_rotations(e->c.out, rs[i].seed) >= e->R)
      rs[i].state = 2, (*ndone)++;
    else
      (*waiting)++;
  }
  return rs;
}

/* The runs of the ensemble and what became of them. */
typedef struct progress {
  int running, failed, ndone;
} progress;

/* Start waiting realisations (from their checkpoints where they have one) up to J at a time. */
static void start_waiting(const ensemble *e, const char *self, real *rs, progress *g) {
  const char *dir = e->c.out;
  for (long i = 0; i < e->K && !stop_signal && g->running < e->J; i++) {
    if (rs[i].state != 0) continue;
    char ckpt[1200];
    snprintf(ckpt, sizeof ckpt, "%s/s%lld.ckpt", dir, rs[i].seed);
    const int resume = file_exists(ckpt);
    rs[i].pid = launch(self, &e->c, dir, rs[i].seed, e->T, e->R, resume);
    if (rs[i].pid < 0) {
      fprintf(stderr, "tumble ensemble: fork failed: %s\n", strerror(errno));
      rs[i].state = 3, g->failed++;
      continue;
    }
    rs[i].state = 1, rs[i].t0 = now_s(), g->running++;
    printf("ensemble: s%lld %s (pid %d; log %s/s%lld.log)\n", rs[i].seed,
           resume ? "continues from its checkpoint" : "starts", (int)rs[i].pid, dir, rs[i].seed);
    fflush(stdout);
  }
}

/* The run pid ended with status: done (its .done file written), stopped at a checkpoint, or
 * failed. */
static void reap(const ensemble *e, real *rs, pid_t pid, int status, progress *g) {
  for (long i = 0; i < e->K; i++) {
    if (rs[i].state != 1 || rs[i].pid != pid) continue;
    g->running--;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double el = now_s() - rs[i].t0;
    if (code == 0 && !stop_signal) {
      char p[1200];
      snprintf(p, sizeof p, "%s/s%lld.done", e->c.out, rs[i].seed);
      FILE *f = fopen(p, "w");
      if (f) fprintf(f, "%.17g\n", e->R), fclose(f);
      rs[i].state = 2, g->ndone++;
    } else {
      rs[i].state = code == 0 ? 4 : 3;
      g->failed += code != 0;
    }
    printf("ensemble: s%lld %s after %.0f s (exit %d)%s\n", rs[i].seed,
           rs[i].state == 2   ? "done"
           : rs[i].state == 4 ? "stopped at a checkpoint"
                              : "FAILED",
           el, code, rs[i].state == 3 ? "; see its log" : "");
    fflush(stdout);
  }
}

/* Run the waiting realisations to their ends, J at a time, until none runs; a signal is passed
 * on once as SIGTERM (each run checkpoints and stops) and nothing more is started. */
static void run_all(const ensemble *e, const char *self, real *rs, progress *g) {
  int forwarded = 0;
  for (;;) {
    if (stop_signal && !forwarded) {
      for (long i = 0; i < e->K; i++)
        if (rs[i].state == 1) kill(rs[i].pid, SIGTERM);
      forwarded = 1;
      printf("ensemble: signal %d: every run checkpoints and stops; the same command continues\n",
             (int)stop_signal);
      fflush(stdout);
    }
    start_waiting(e, self, rs, g);
    if (!g->running) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    reap(e, rs, pid, status, g);
  }
}

/* The CPUs this process may use: Slurm's SLURM_CPUS_PER_TASK where set (the job's share), else
 * the affinity mask (taskset, cgroups, a batch system's binding), else the online CPUs; what says
 * which into from. */
static long cpus_given(char *from, size_t n) {
  const char *slurm = getenv("SLURM_CPUS_PER_TASK");
  if (slurm && atol(slurm) > 0) {
    snprintf(from, n, "given by SLURM_CPUS_PER_TASK");
    return atol(slurm);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) {
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    snprintf(from, n, CPU_COUNT(&set) < online ? "in this process's affinity mask, of %ld here"
                                                 : "here", online);
    return CPU_COUNT(&set);
  }
  snprintf(from, n, "here");
  return sysconf(_SC_NPROCESSORS_ONLN);
}

int tb_cmd_ensemble(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    }
  ensemble e;
  if (parse_ensemble(argc, argv, &e, &err)) return tb_cli_fail(&err, "ensemble");
  const char *dir = e.c.out;
  char given[96];
  const long ncores = cpus_given(given, sizeof given);
  if (e.J < 1) e.J = (int)(ncores / e.T > 0 ? ncores / e.T : 1);
  char self[1024];
  const ssize_t ls = readlink("/proc/self/exe", self, sizeof self - 1);
  if (ls <= 0)
    snprintf(self, sizeof self, "%s", argv[0]);
  else
    self[ls] = 0;
  progress g = {0, 0, 0};
  int waiting;
  real *rs = plan_realisations(&e, &g.ndone, &waiting);
  printf("ensemble: %s, %ld realisation%s (seeds %ld to %ld)%s, %.4g rotations each, %d at a time "
         "on %d thread%s each (%ld cores %s); %d already done, %d to run; files in %s/\n",
         e.c.profile, e.K, e.K > 1 ? "s" : "", e.first, e.first + e.K - 1,
         e.only ? " [--only]" : "", e.R, e.J, e.T, e.T > 1 ? "s" : "", ncores, given, g.ndone,
         waiting,
         dir);
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  const double t_start = now_s();
  run_all(&e, self, rs, &g);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  printf("ensemble: %d of %ld done, %d failed, in %.0f s%s\n", g.ndone, e.only ? 1 : e.K, g.failed,
         now_s() - t_start, stop_signal ? "; stopped: run the same command to continue" : "");
  if (g.ndone) printf("ensemble: pool them with: tumble analyze %s/s*.h5\n", dir);
  free(rs);
  return g.failed ? TB_EXIT_GUARD : 0;
}

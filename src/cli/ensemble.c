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
#include <errno.h>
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
static void on_signal(int sig) { stop_signal = sig; }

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
  fputs("usage: tumble ensemble PROFILE -o DIR --realisations K [--rotations R] [--first-seed S]\n"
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

int tb_cmd_ensemble(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    }
  /* our own options out, the rest (PROFILE, --set, --rotations, -o) for tb_cli_parse */
  long K = 0, first = 1, only = 0;
  int T = 1, J = 0;
  char **rest = calloc((size_t)argc + 1, sizeof *rest);
  int nr = 0;
  rest[nr++] = argv[0], rest[nr++] = argv[1];
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    long *lp = strcmp(a, "--realisations") == 0 ? &K
               : strcmp(a, "--first-seed") == 0 ? &first
               : strcmp(a, "--only") == 0       ? &only
                                                : NULL;
    int *ip = strcmp(a, "--threads-per-run") == 0 ? &T : strcmp(a, "--jobs") == 0 ? &J : NULL;
    if (lp || ip) {
      char *end = NULL;
      const long x = v ? strtol(v, &end, 10) : 0;
      if (!v || *end || end == v || x < (lp == &first ? 1 : 1) || x > 100000) {
        tb_err_add(&err, TB_EXIT_INPUT, "%s '%s': expected an integer >= 1", a, v ? v : "");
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
      tb_err_add(&err, TB_EXIT_INPUT,
                 "%s is not an ensemble option (see --help: --threads-per-run; the ensemble "
                 "restarts and forces by itself)",
                 a);
      continue;
    }
    rest[nr++] = argv[i];
  }
  cli c;
  if (!err.count) tb_cli_parse(nr, rest, 1, &c, &err);
  if (!err.count && !c.profile) tb_err_add(&err, TB_EXIT_INPUT, "no PROFILE given (see --help)");
  if (!err.count && !c.out)
    tb_err_add(&err, TB_EXIT_INPUT, "no -o DIR given: the folder of the realisations' files");
  if (!err.count && K < 1) tb_err_add(&err, TB_EXIT_INPUT, "--realisations K is required (K >= 1)");
  if (!err.count && only > K)
    tb_err_add(&err, TB_EXIT_INPUT, "--only %ld: there are %ld realisations", only, K);
  for (int k = 0; !err.count && k < c.nsets; k++)
    if (strncmp(c.sets[k], "scene.seed", 10) == 0)
      tb_err_add(&err, TB_EXIT_INPUT,
                 "--set %s: the ensemble chooses the seeds (--first-seed S gives S .. S+K-1)",
                 c.sets[k]);
  tb_profile prof;
  if (!err.count) tb_cli_load_profile(&c, &prof, &err); /* bad input: refused before any run */
  if (!err.count && !(prof.p.agitation > 0))
    tb_err_add(&err, TB_EXIT_INPUT,
               "scene.agitation = 0: every seed would give the same microstate (the grid at rest)");
  if (err.count) {
    free(rest);
    return tb_cli_fail(&err, "ensemble");
  }
  const char *dir = c.out;
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s: cannot create the folder: %s", dir, strerror(errno));
    free(rest);
    return tb_cli_fail(&err, "ensemble");
  }
  const double period = prof.p.rotation_rate > 0 ? 1 / prof.p.rotation_rate : 1;
  (void)period;
  const double R = c.rotations > 0 ? c.rotations : prof.p.rotations;
  const long ncores = sysconf(_SC_NPROCESSORS_ONLN);
  if (J < 1) J = (int)(ncores / T > 0 ? ncores / T : 1);
  char self[1024];
  const ssize_t ls = readlink("/proc/self/exe", self, sizeof self - 1);
  if (ls <= 0) snprintf(self, sizeof self, "%s", argv[0]);
  else self[ls] = 0;
  real *rs = calloc((size_t)K, sizeof *rs);
  int waiting = 0, ndone = 0;
  for (long i = 0; i < K; i++) {
    rs[i].seed = first + i;
    if (only && i + 1 != only) {
      rs[i].state = 2;
      continue;
    }
    if (done_rotations(dir, rs[i].seed) >= R) rs[i].state = 2, ndone++;
    else waiting++;
  }
  printf("ensemble: %s, %ld realisation%s (seeds %ld to %ld)%s, %.4g rotations each, %d at a time "
         "on %d thread%s each (%ld cores here); %d already done, %d to run; files in %s/\n",
         c.profile, K, K > 1 ? "s" : "", first, first + K - 1, only ? " [--only]" : "", R, J, T,
         T > 1 ? "s" : "", ncores, ndone, waiting, dir);
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int running = 0, failed = 0, forwarded = 0;
  const double t_start = now_s();
  for (;;) {
    if (stop_signal && !forwarded) {
      for (long i = 0; i < K; i++)
        if (rs[i].state == 1) kill(rs[i].pid, SIGTERM);
      forwarded = 1;
      printf("ensemble: signal %d: every run checkpoints and stops; the same command continues\n",
             (int)stop_signal);
      fflush(stdout);
    }
    for (long i = 0; i < K && !stop_signal && running < J; i++) {
      if (rs[i].state != 0) continue;
      char ckpt[1200];
      snprintf(ckpt, sizeof ckpt, "%s/s%lld.ckpt", dir, rs[i].seed);
      const int resume = file_exists(ckpt);
      rs[i].pid = launch(self, &c, dir, rs[i].seed, T, R, resume);
      if (rs[i].pid < 0) {
        fprintf(stderr, "tumble ensemble: fork failed: %s\n", strerror(errno));
        rs[i].state = 3, failed++;
        continue;
      }
      rs[i].state = 1, rs[i].t0 = now_s(), running++;
      printf("ensemble: s%lld %s (pid %d; log %s/s%lld.log)\n", rs[i].seed,
             resume ? "continues from its checkpoint" : "starts", (int)rs[i].pid, dir, rs[i].seed);
      fflush(stdout);
    }
    if (!running) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (long i = 0; i < K; i++) {
      if (rs[i].state != 1 || rs[i].pid != pid) continue;
      running--;
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const double el = now_s() - rs[i].t0;
      if (code == 0 && !stop_signal) {
        char p[1200];
        snprintf(p, sizeof p, "%s/s%lld.done", dir, rs[i].seed);
        FILE *f = fopen(p, "w");
        if (f) fprintf(f, "%.17g\n", R), fclose(f);
        rs[i].state = 2, ndone++;
      } else {
        rs[i].state = code == 0 ? 4 : 3;
        failed += code != 0;
      }
      printf("ensemble: s%lld %s after %.0f s (exit %d)%s\n", rs[i].seed,
             rs[i].state == 2 ? "done" : rs[i].state == 4 ? "stopped at a checkpoint" : "FAILED",
             el, code, rs[i].state == 3 ? "; see its log" : "");
      fflush(stdout);
    }
  }
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  printf("ensemble: %d of %ld done, %d failed, in %.0f s%s\n", ndone, only ? 1 : K, failed,
         now_s() - t_start, stop_signal ? "; stopped: run the same command to continue" : "");
  if (ndone) printf("ensemble: pool them with: tumble analyze %s/s*.h5\n", dir);
  free(rs), free(rest);
  return failed ? TB_EXIT_GUARD : 0;
}

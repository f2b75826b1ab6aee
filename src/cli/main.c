/* Command line: tumble check | run | version. See README.md for the commands and exit codes
 * (0 success, 2 bad input: nothing was run or written, 3 a run-time guard stopped the run). */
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
#include "tumble/io/output.h"

#include <hdf5.h>

#ifndef TUMBLE_VERSION
#define TUMBLE_VERSION "0.1.0"
#endif

static void usage(FILE *out) {
  fprintf(
      out,
      "tumble %s - DEM of grains in a horizontal rotating drum\n"
      "usage:\n"
      "  tumble init NEW.ini [--from PROFILE] [--set section.key=value]... [--force]\n"
      "             (a commented profile for a new study: every key, its unit and meaning)\n"
      "  tumble check PROFILE [--set section.key=value]...\n"
      "  tumble run PROFILE [--set section.key=value]... [--rotations R | --steps N]\n"
      "             [--threads N] [--bind cores|none] [-o OUTPUT.h5] [--force]\n"
      "             [--from BED [--snapshot K]]   (start from a state, output snapshot or LAMMPS file)\n"
      "  tumble run --restart CHECKPOINT [--rotations R | --steps N] [--threads N] [-o OUTPUT.h5]\n"
      "  tumble export SOURCE -o FILE.data [--snapshot K] [--set ...]   (LAMMPS data file + model)\n"
      "  tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE]   (the paper's analysis)\n"
      "  tumble ensemble PROFILE -o DIR --realisations K [--rotations R] [--threads-per-run T]\n"
      "             [--jobs J] [--only I] [--set ...]   (K realisations, resumable; Slurm arrays)\n"
      "  tumble repair OUTPUT.h5           (an output left by a killed run, for h5dump/ParaView)\n"
      "  tumble info                       (topology, build)\n"
      "  tumble bench PROFILE [--threads LIST] [--steps N] [--repeat K] [--json FILE]\n"
      "             [--settle R] [--bind cores|none] [--write-lammps FILE]\n"
      "  tumble version\n"
      "exit codes: 0 ok, 2 bad input (nothing run or written), 3 a run-time guard stopped the "
      "run\n"
      "environment: TUMBLE_ISA=x86-64|x86-64-v3|x86-64-v4 chooses the engine's vector path (the\n"
      "  best this CPU runs by default; tumble info says which; the bits are the same on each)\n",
      TUMBLE_VERSION);
}

/* tumble CMD --help for the commands without their own (export and analyze print theirs) */
static const struct {
  const char *cmd, *text;
} HELP[] = {
    {"init", "usage: tumble init NEW.ini [--from PROFILE] [--set section.key=value]... [--force]\n"
             "  Writes a profile for a new study: every key with its value, unit and meaning (the\n"
             "  defaults, the paper's L = 60 d_S drum, or PROFILE's values, with --set on top),\n"
             "  checked as tumble check checks it. Refuses an existing file without --force.\n"
             "  Exit 0, or 2 on bad input (nothing written).\n"},
    {"check", "usage: tumble check PROFILE [--set section.key=value]...\n"
              "       tumble check --keys [--tsv]   (every key: default, range, unit, what it is; --tsv: key,\n"
              "                                     type, low, high, default, unit for scripts)\n"
              "  Validates PROFILE and prints the derived table (grains per species; per pair k,\n"
              "  gamma_n, restitution, contact time; dt, steps per rotation, memory) and every\n"
              "  stability warning. Exit 0 if it can run, 2 on bad input.\n"},
    {"run", "usage: tumble run PROFILE [--set section.key=value]... [--rotations R | --steps N]\n"
            "                  [--threads N] [--bind cores|none] [-o OUTPUT.h5] [--force]\n"
            "                  [--from BED [--snapshot K]]\n"
            "       tumble run --restart CHECKPOINT [--rotations R | --steps N] [--threads N]\n"
            "                  [-o OUTPUT.h5] [--record RECORD.h5 -o NEW.h5]\n"
            "  Runs the scene (or continues a checkpoint; --record continues it into a new output\n"
            "  from its compact record when the full output is gone), writing OUTPUT.h5, .xmf,\n"
            "  .drum.xmf and .ckpt (docs/output.md). SIGINT/SIGTERM checkpoint and exit 0. Exit 2\n"
            "  bad input, 3 a run-time guard stopped the run.\n"},
    {"bench", "usage: tumble bench PROFILE [--threads LIST] [--steps N] [--repeat K] [--json FILE]\n"
              "                    [--settle R] [--bind cores|none] [--write-lammps FILE]\n"
              "  Times a settled bed of PROFILE on each thread count: particle-steps/s in total and\n"
              "  per core, efficiency, the phase split and each thread's work and wait.\n"},
    {"info", "usage: tumble info\n  The machine's topology (hwloc) and the build.\n"},
    {"repair", "usage: tumble repair OUTPUT.h5 [MORE.h5 ...]\n"
               "  After a SIGKILL (or a crash) the output is readable with h5py and by tumble (which\n"
               "  continues it with --restart); plain HDF5 tools (h5dump, h5ls, ParaView) refuse it\n"
               "  until its SWMR status flags are cleared: this does that (as h5clear -s). A file\n"
               "  that a running tumble still writes is refused (its lock).\n"},
};

/* How OpenMP threads wait. libgomp spins 300 000 times at every barrier before it sleeps, and it
 * reads its settings when it is loaded, before main: two 2-thread runs on 2 cores then took 56
 * times as long as one alone (bench/oversubscribe.sh). Unless the user chose (OMP_WAIT_POLICY or
 * GOMP_SPINCOUNT in the environment, or TUMBLE_OMP_WAIT=libgomp for libgomp's own default),
 * tumble sets GOMP_SPINCOUNT = 1000 and executes itself again, once, so that the runtime sees it:
 * measured, the pair then takes 2.3 times one run alone (2 is the fair share), and a run alone is
 * as fast as with 3000 spins (300 spins: pair 1.7x, but a run alone 15 % slower; 3000: pair 3.5x).
 * A pinned 2-thread `tumble bench` without an analysis thread loses 10-35 % against libgomp's
 * spinning on this VM: TUMBLE_OMP_WAIT=libgomp for dedicated cores (docs/robustness.md). */
static void set_wait_policy(char **argv) {
  if (getenv("OMP_WAIT_POLICY") || getenv("GOMP_SPINCOUNT")) return;
  const char *w = getenv("TUMBLE_OMP_WAIT");
  if (w && strcmp(w, "libgomp") == 0) return;
  if (setenv("GOMP_SPINCOUNT", "1000", 1) != 0) return;
  execv("/proc/self/exe", argv); /* returns only on failure: then go on as we are */
}

int main(int argc, char **argv) {
  set_wait_policy(argv);
  /* no HDF5 clean-up at exit: after a failed close (a full disk) the library's atexit handler
   * closes the file again and crashes; every file is closed explicitly before exit anyway */
  H5dont_atexit();
  if (argc < 2) {
    usage(stderr);
    return TB_EXIT_INPUT;
  }
  const char *cmd = argv[1];
  for (size_t h = 0; h < sizeof HELP / sizeof HELP[0]; h++)
    if (strcmp(cmd, HELP[h].cmd) == 0)
      for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
          fputs(HELP[h].text, stdout);
          return 0;
        }
  if (strcmp(cmd, "check") == 0) return tb_cmd_check(argc, argv);
  if (strcmp(cmd, "init") == 0) return tb_cmd_init(argc, argv);
  if (strcmp(cmd, "run") == 0) return tb_cmd_run(argc, argv);
  if (strcmp(cmd, "info") == 0) return tb_cmd_info(argc, argv);
  if (strcmp(cmd, "bench") == 0) return tb_cmd_bench(argc, argv);
  if (strcmp(cmd, "export") == 0) return tb_cmd_export(argc, argv);
  if (strcmp(cmd, "analyze") == 0) return tb_cmd_analyze(argc, argv);
  if (strcmp(cmd, "ensemble") == 0) return tb_cmd_ensemble(argc, argv);
  if (strcmp(cmd, "repair") == 0) {
    tb_err err;
    tb_err_clear(&err);
    if (argc < 3) {
      fputs("usage: tumble repair OUTPUT.h5 [MORE.h5 ...]\n", stderr);
      return TB_EXIT_INPUT;
    }
    for (int i = 2; i < argc; i++) {
      const int rc = tb_output_repair(argv[i], &err);
      if (rc >= 0)
        printf("%s: %s\n", argv[i],
               rc == 2   ? "extended to the end its last flush recorded (a write had failed for "
                           "lack of space; rows past the last checkpoint may read as zeros) and "
                           "its status flags cleared: h5dump, h5ls and ParaView open it"
               : rc == 1 ? "status flags of a killed writer cleared: h5dump, h5ls and ParaView "
                           "open it"
                         : "closed cleanly, nothing to do");
    }
    return err.count ? tb_cli_fail(&err, "repair") : 0;
  }
  if (strcmp(cmd, "version") == 0 || strcmp(cmd, "--version") == 0) {
    printf("tumble %s\n", TUMBLE_VERSION);
    return 0;
  }
  if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
    usage(stdout);
    return 0;
  }
  fprintf(stderr, "tumble: unknown command '%s'\n", cmd);
  usage(stderr);
  return TB_EXIT_INPUT;
}

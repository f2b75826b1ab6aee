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

#ifndef TUMBLE_VERSION
#define TUMBLE_VERSION "0.1.0"
#endif

static void usage(FILE *out) {
  fprintf(
      out,
      "tumble %s - DEM of grains in a horizontal rotating drum\n"
      "usage:\n"
      "  tumble check PROFILE [--set section.key=value]...\n"
      "  tumble run PROFILE [--set section.key=value]... [--rotations R | --steps N]\n"
      "             [--threads N] [--bind cores|none] [-o OUTPUT.h5] [--force]\n"
      "             [--from BED [--snapshot K]]   (start from a state, output snapshot or LAMMPS file)\n"
      "  tumble run --restart CHECKPOINT [--rotations R | --steps N] [--threads N] [-o OUTPUT.h5]\n"
      "  tumble export SOURCE -o FILE.data [--snapshot K] [--set ...]   (LAMMPS data file + model)\n"
      "  tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE]   (the paper's analysis)\n"
      "  tumble info                       (topology, build)\n"
      "  tumble bench PROFILE [--threads LIST] [--steps N] [--repeat K] [--json FILE]\n"
      "             [--settle R] [--bind cores|none] [--write-lammps FILE]\n"
      "  tumble version\n"
      "exit codes: 0 ok, 2 bad input (nothing run or written), 3 a run-time guard stopped the "
      "run\n",
      TUMBLE_VERSION);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return TB_EXIT_INPUT;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "check") == 0) return tb_cmd_check(argc, argv);
  if (strcmp(cmd, "run") == 0) return tb_cmd_run(argc, argv);
  if (strcmp(cmd, "info") == 0) return tb_cmd_info(argc, argv);
  if (strcmp(cmd, "bench") == 0) return tb_cmd_bench(argc, argv);
  if (strcmp(cmd, "export") == 0) return tb_cmd_export(argc, argv);
  if (strcmp(cmd, "analyze") == 0) return tb_cmd_analyze(argc, argv);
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

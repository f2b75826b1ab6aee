/* Shared pieces of the command line (option parsing, profile loading, error printing). */
#ifndef TUMBLE_CLI_H
#define TUMBLE_CLI_H

#include "tumble/sys/error.h"
#include "tumble/model/params.h"

typedef struct cli {
  const char *profile;
  const char *sets[64];
  int nsets;
  double rotations; /* < 0: not given */
  long steps;       /* < 0: not given */
  int threads;
  const char *out;
  int force;
  int bind;            /* tb_bind_mode (tumble/sys/topology.h): --bind cores|none, default none */
  const char *restart; /* checkpoint to continue from (tumble run --restart) */
  const char *from;    /* bed to start a new run from (tumble run --from; bed.h) */
  const char *record;  /* a compact record of the checkpoint's run: restart into a new output */
  long snapshot;       /* --snapshot K: row of an output file's /snapshots, -1 the last */
} cli;

int tb_cli_parse(int argc, char **argv, int allow_run, cli *c, tb_err *err);
int tb_cli_load_profile(const cli *c, tb_profile *prof, tb_err *err);
/* Print the collected messages; returns the exit code. */
int tb_cli_fail(const tb_err *err, const char *cmd);
int tb_cmd_check(int argc, char **argv);
int tb_cmd_run(int argc, char **argv);
int tb_cmd_info(int argc, char **argv);  /* cli/info.c */
int tb_cmd_bench(int argc, char **argv); /* cli/bench.c */
int tb_cmd_export(int argc, char **argv); /* cli/export.c */
int tb_cmd_analyze(int argc, char **argv); /* cli/analyze.c */
int tb_cmd_ensemble(int argc, char **argv); /* cli/ensemble.c */
int tb_cmd_init(int argc, char **argv);     /* cli/init.c */

/* A watchdog over reading an input file: if it takes longer than seconds, print why and exit 2.
 * libhdf5 1.10 can loop forever on some damaged files (found by tests/fuzz/fuzz_bed: a corrupt
 * global heap under a string attribute); no input may hang tumble. seconds = 0 disarms it. */
void tb_cli_watchdog(unsigned seconds, const char *path);
/* s: the limit on reading a bed or a checkpoint (a 10^6-grain checkpoint reads in about 2 s) */
#define TB_CLI_READ_LIMIT_S 120

#endif

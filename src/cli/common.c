/* Option parsing and profile loading shared by the commands. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/model/params.h"
#include "tumble/run/derived.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"
#include "tumble/sys/fault.h"

int tb_cli_parse(int argc, char **argv, int allow_run, cli *c, tb_err *err) {
  memset(c, 0, sizeof *c);
  c->rotations = -1;
  c->steps = -1;
  c->snapshot = -1;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_VALUE()                                                                               \
  if (!v) {                                                                                        \
    tb_err_add(err, TB_EXIT_INPUT, "option %s needs a value", a);                                  \
    return -1;                                                                                     \
  }                                                                                                \
  i++;
    if (strcmp(a, "--set") == 0) {
      NEED_VALUE();
      if (c->nsets == 64) return tb_err_add(err, TB_EXIT_INPUT, "too many --set options"), -1;
      c->sets[c->nsets++] = v;
    } else if (strncmp(a, "--set=", 6) == 0) {
      if (c->nsets == 64) return tb_err_add(err, TB_EXIT_INPUT, "too many --set options"), -1;
      c->sets[c->nsets++] = a + 6;
    } else if (allow_run && strcmp(a, "--rotations") == 0) {
      NEED_VALUE();
      char *end;
      c->rotations = strtod(v, &end);
      if (*end || !(c->rotations > 0) || !isfinite(c->rotations))
        return tb_err_add(err, TB_EXIT_INPUT, "--rotations '%s': expected a number > 0", v), -1;
    } else if (allow_run && strcmp(a, "--steps") == 0) {
      NEED_VALUE();
      char *end;
      c->steps = strtol(v, &end, 10);
      if (*end || c->steps <= 0)
        return tb_err_add(err, TB_EXIT_INPUT, "--steps '%s': expected an integer > 0", v), -1;
    } else if (allow_run && strcmp(a, "--threads") == 0) {
      NEED_VALUE();
      char *end;
      long t = strtol(v, &end, 10);
      if (*end || t < 1 || t > 4096)
        return tb_err_add(err, TB_EXIT_INPUT, "--threads '%s': expected an integer in [1, 4096]",
                          v),
               -1;
      c->threads = (int)t;
    } else if (allow_run && (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0)) {
      NEED_VALUE();
      c->out = v;
    } else if (allow_run && strcmp(a, "--bind") == 0) {
      NEED_VALUE();
      if (strcmp(v, "cores") == 0)
        c->bind = 1;
      else if (strcmp(v, "none") == 0)
        c->bind = 0;
      else
        return tb_err_add(err, TB_EXIT_INPUT, "--bind '%s': expected cores or none", v), -1;
    } else if (allow_run && strcmp(a, "--force") == 0) {
      c->force = 1;
    } else if (allow_run && strcmp(a, "--restart") == 0) {
      NEED_VALUE();
      c->restart = v;
    } else if (allow_run && strcmp(a, "--record") == 0) {
      NEED_VALUE();
      c->record = v;
    } else if (allow_run && strcmp(a, "--from") == 0) {
      NEED_VALUE();
      c->from = v;
    } else if (allow_run && strcmp(a, "--snapshot") == 0) {
      NEED_VALUE();
      char *end = NULL;
      errno = 0;
      const long k = strtol(v, &end, 10);
      if (errno || !end || *end || k < -1)
        return tb_err_add(err, TB_EXIT_INPUT, "--snapshot '%s': expected a row >= 0 (-1: last)", v),
               -1;
      c->snapshot = k;
    } else if (a[0] == '-') {
      tb_err_add(err, TB_EXIT_INPUT, "unknown option '%s' (see tumble --help)", a);
      return -1;
    } else if (!c->profile) {
      c->profile = a;
    } else {
      tb_err_add(err, TB_EXIT_INPUT, "unexpected argument '%s': one profile only", a);
      return -1;
    }
#undef NEED_VALUE
  }
  if (c->restart && c->profile)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "--restart takes the profile from the checkpoint: give "
                      "--restart CHECKPOINT or PROFILE, not both"),
           -1;
  if (c->record && !c->restart)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "--record RECORD.h5 goes with --restart CHECKPOINT (it continues a run whose "
                      "full output is gone into a new output)"),
           -1;
  if (c->restart && c->from)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "--from starts a new run from a bed; --restart continues one: not both"),
           -1;
  if (c->restart && c->nsets)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "--set cannot change a restarted run (it would no longer "
                      "continue the same run)"),
           -1;
  if (!c->profile && !c->restart)
    return tb_err_add(err, TB_EXIT_INPUT, "missing PROFILE (an .ini file)"), -1;
  if (c->rotations > 0 && c->steps > 0)
    return tb_err_add(err, TB_EXIT_INPUT, "give --rotations or --steps, not both"), -1;
  return 0;
}

/* Profile + overrides + cross-key validation; prints every problem. */
int tb_cli_load_profile(const cli *c, tb_profile *prof, tb_err *err) {
  tb_params_defaults(prof);
  if (c->profile) tb_params_read_file(prof, c->profile, err); /* NULL: the defaults (init) */
  for (int i = 0; i < c->nsets; i++)
    tb_params_set(prof, c->sets[i], err);
  if (err->count == 0) tb_params_validate(prof, err);
  if (err->count == 0) { /* what only the scene builder can tell (a pulse that does not fit) */
    size_t count[TB_NSPECIES];
    tb_err scene;
    tb_err_clear(&scene);
    if (tb_scene_count(&prof->p, count, &scene)) {
      char o[600]; /* the place of the key the builder names */
      const char *key = strstr(scene.msg, "scene.large_per_layer")   ? "large_per_layer"
                        : strstr(scene.msg, "scene.small_per_layer") ? "small_per_layer"
                                                                     : "pulse_count";
      tb_err_add(err, scene.code, "%s: %s", tb_params_origin(prof, "scene", key, o, sizeof o),
                 scene.msg);
    }
  }
  return err->count ? -1 : 0;
}

int tb_cli_fail(const tb_err *err, const char *cmd) {
  fprintf(stderr, "tumble %s: %s\n", cmd, err->msg);
  if (err->count > 1) fprintf(stderr, "tumble %s: %d problems\n", cmd, err->count);
  return err->code ? err->code : TB_EXIT_INPUT;
}

static char watchdog_msg[1400];

static void watchdog_fire(int sig) {
  (void)sig;
  /* async-signal-safe: write and _exit only */
  const ssize_t w = write(2, watchdog_msg, strlen(watchdog_msg));
  (void)w;
  _exit(TB_EXIT_INPUT);
}

void tb_cli_watchdog(unsigned seconds, const char *path) {
  if (seconds == 0) {
    alarm(0);
    return;
  }
  const char *env = getenv("TUMBLE_READ_LIMIT_S"); /* tests shorten it */
  if (env && atoi(env) > 0) seconds = (unsigned)atoi(env);
  snprintf(watchdog_msg, sizeof watchdog_msg,
           "tumble: reading %s took more than %u s: the file is damaged in a way that makes "
           "HDF5 loop (a known libhdf5 1.10 failure on corrupt metadata); not using it\n",
           path, seconds);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = watchdog_fire;
  sigaction(SIGALRM, &sa, NULL);
  alarm(seconds);
  /* fault injection for the test of the watchdog itself (tests/cli_checkpoint.sh): a read that
   * never returns, as libhdf5's on tests/fuzz/known/hdf5-vlen-hang.h5 */
  if (tb_fault_on("TUMBLE_FAULT_READ_HANG"))
    for (;;)
      pause();
}

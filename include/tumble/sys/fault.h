/* Fault injection for the tests: environment variables that make a path only a failure takes run
 * on demand. Every hook reads its variable through this header, so that the hooks and their
 * syntax are listed in one place:
 *   TUMBLE_FAULT_CUT=1        io/output.c: cutting a dataset back on a restart always takes the
 *                             rebuild path (as after a SIGKILL; tests/cli_kill.sh)
 *   TUMBLE_FAULT_READ_HANG=1  cli/common.c: a read under the watchdog never returns, as libhdf5's
 *                             on some damaged files (tests/cli_checkpoint.sh)
 *   TUMBLE_FAULT_NAN=STEP:ID  run/drive.c: grain ID's velocity set to NaN once the run reaches
 *                             STEP; the guards must catch it within a step (tests/cli_faults.sh)
 * A switch is on when its value begins with 1 (unset, empty or 0: off); a hook with arguments
 * has its own parser here. Nothing else reads TUMBLE_FAULT_*. */
#ifndef TUMBLE_FAULT_H
#define TUMBLE_FAULT_H

#include <stdio.h>
#include <stdlib.h>

/* Whether the switch var (a full name: "TUMBLE_FAULT_CUT") is on. */
static inline int tb_fault_on(const char *var) {
  const char *v = getenv(var);
  return v && v[0] == '1';
}

/* TUMBLE_FAULT_NAN=STEP:ID: 1 with *step and *id set; 0 with both -1 when it is unset or does not
 * parse as two integers. */
static inline int tb_fault_nan(long *step, long *id) {
  const char *v = getenv("TUMBLE_FAULT_NAN");
  if (v && sscanf(v, "%ld:%ld", step, id) == 2) return 1;
  *step = *id = -1;
  return 0;
}

#endif

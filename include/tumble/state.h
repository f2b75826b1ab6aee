/* The complete dynamic state of a simulation in one file, for checkpoints, restarts and the
 * settled beds that the benchmarks start from. Reading it back and stepping on gives results
 * identical bit for bit to a run that never stopped. Writes are atomic (temporary file, then
 * rename), so a crash never leaves a half-written state under the final name. */
#ifndef TUMBLE_STATE_H
#define TUMBLE_STATE_H

#include "tumble/error.h"
#include "tumble/sim.h"

/* Write s to path (atomically). */
int tb_state_write(const tb_sim *s, const char *path, tb_err *err);
/* Replace the state of s (initialised from the same profile with tb_sim_init) by the one in path.
 * Fails with a clear message if the file is not a tumble state or holds another grain count. */
int tb_state_read(tb_sim *s, const char *path, tb_err *err);

#endif

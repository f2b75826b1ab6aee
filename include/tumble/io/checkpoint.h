/* The complete dynamic state of a simulation in one file, for checkpoints, restarts and the
 * settled beds that the benchmarks start from. Reading it back and stepping on gives results
 * identical bit for bit to a run that never stopped. Writes are atomic (temporary file, then
 * rename), so a crash never leaves a half-written state under the final name. */
#ifndef TUMBLE_STATE_H
#define TUMBLE_STATE_H

#include <hdf5.h>

#include "tumble/sys/error.h"
#include "tumble/engine/sim.h"

/* Check a state file without a simulation: its format version, its checksum (format 2) and its
 * values (ids a permutation, known species, finite arrays, positive radii and masses). */
int tb_state_verify(const char *path, tb_err *err);
/* Elements of dataset name in the open HDF5 file f, -1 if it has none. */
long long tb_state_array_len(hid_t f, const char *name);
/* Write s to path (atomically). */
int tb_state_write(const tb_sim *s, const char *path, tb_err *err);
/* Replace the state of s (initialised from the same profile with tb_sim_init) by the one in path.
 * Fails with a clear message if the file is not a tumble state or holds another grain count. */
int tb_state_read(tb_sim *s, const char *path, tb_err *err);

/* Where a run stood at a checkpoint, beside the simulation state (for tumble run --restart). */
typedef struct tb_state_run {
  long total_steps;                /* the run's target length, in steps */
  long samples, snapshots;         /* rows in the output file at the checkpoint */
  long next_sample, next_snapshot; /* steps of the next sample and grain snapshot */
  int analysis;                    /* in-situ analysis on (1) or off (0) */
  char output[1024];               /* the run's output file */
} tb_state_run;

/* tb_state_write with the run's position (run may be NULL). */
int tb_state_write_run(const tb_sim *s, const tb_state_run *run, const char *path, tb_err *err);
/* The run's position from a checkpoint (fails if it holds none). */
int tb_state_read_run(const char *path, tb_state_run *run, tb_err *err);
/* The fully resolved profile stored in a state file, over the defaults (prof->path = path). */
int tb_state_read_params(const char *path, tb_profile *prof, tb_err *err);
/* Apply a profile written by tb_params_write (text is modified) over prof. */
int tb_state_params_from_text(tb_profile *prof, char *text, tb_err *err);

#endif

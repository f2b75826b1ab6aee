/* The complete dynamic state of a simulation in one file, for checkpoints, restarts and the
 * settled beds that the benchmarks start from. Reading it back and stepping on gives results
 * identical bit for bit to a run that never stopped. Writes are atomic (temporary file, then
 * rename), so a crash never leaves a half-written state under the final name. */
#ifndef TUMBLE_STATE_H
#define TUMBLE_STATE_H

#include <hdf5.h>

#include "tumble/sys/error.h"
#include "tumble/engine/sim.h"
#include "tumble/io/h5.h"

/* A state file read once and verified (tb_checkpoint_load): the one reader of a state's grains, for
 * the checks (tb_checkpoint_verify), the beds (tb_bed_from_state, tb_bed_read), and the restarts
 * (tb_checkpoint_apply, tb_checkpoint_read). Read in the saved order, with the attributes a restart sets. */
typedef struct tb_checkpoint {
  tb_grains g;            /* g.n grains, every array; with the wall arrays where the file holds
                           * a contact history */
  long long step, builds; /* steps done, list builds */
  double dt;              /* s, 0 if the file has none */
  int have_run_attrs;     /* 1 if the attributes below were all there (a restart needs them) */
  long long contacts;     /* the simulation's running values at the checkpoint */
  double max_overlap_ratio, run_max_overlap, timer[TB_NTIMERS];
  uint32_t max_overlap_id[2];
  int history;        /* 1 if the file holds a contact history (format 3, the spring) */
  size_t npairs;      /* contacts with a spring displacement */
  uint32_t *pair_ids; /* 2 npairs: the ids of each one's grains */
  double *pair_xi;    /* 3 npairs: its displacement (m), for pair_ids' order */
} tb_checkpoint;

/* Read and check path: its format and version, its checksum (format 2 and later; the stored
 * profile is part of it) and its values (ids a permutation, known species, finite arrays,
 * positive radii and masses; the contact history's own checksum, ids and values). Every refusal
 * is one message naming path; st holds nothing then. */
int tb_checkpoint_load(tb_checkpoint *st, const char *path, tb_err *err);
void tb_checkpoint_free(tb_checkpoint *st);
/* Continue s (set up from the state's profile and grains, tb_sim_init_bed, or from the same
 * profile, tb_sim_init) from st, read from path: the same grain count and dt, every centre inside
 * s's drum; the grains in their saved order, the list of the last build and the contacts'
 * displacements by id. */
int tb_checkpoint_apply(tb_sim *s, const tb_checkpoint *st, const char *path, tb_err *err);
/* Check a state file without a simulation (tb_checkpoint_load, then free). */
int tb_checkpoint_verify(const char *path, tb_err *err);
/* Elements of dataset name in the open HDF5 file f, -1 if it has none (the h5 module's). */
static inline long long tb_checkpoint_array_len(hid_t f, const char *name) {
  return tb_h5_len(f, name);
}
/* Write s to path (atomically). */
int tb_checkpoint_write(const tb_sim *s, const char *path, tb_err *err);
/* Replace the state of s (initialised from the same profile with tb_sim_init) by the one in path,
 * read straight into s's grains (tb_checkpoint_load's checks, then tb_checkpoint_apply's). Fails with a
 * clear message if the file is not a tumble state or holds another grain count. */
int tb_checkpoint_read(tb_sim *s, const char *path, tb_err *err);

/* Where a run stood at a checkpoint, beside the simulation state (for tumble run --restart). */
typedef struct tb_checkpoint_run {
  long total_steps;                /* the run's target length, in steps */
  long samples, snapshots;         /* rows in the output file at the checkpoint */
  long next_sample, next_snapshot; /* steps of the next sample and grain snapshot */
  int analysis;                    /* in-situ analysis on (1) or off (0) */
  char output[1024];               /* the run's output file */
} tb_checkpoint_run;

/* tb_checkpoint_write with the run's position (run may be NULL). */
int tb_checkpoint_write_run(const tb_sim *s, const tb_checkpoint_run *run, const char *path, tb_err *err);
/* The run's position from a checkpoint (fails if it holds none). */
int tb_checkpoint_read_run(const char *path, tb_checkpoint_run *run, tb_err *err);
/* The fully resolved profile stored in a state file, over the defaults (prof->path = path). */
int tb_checkpoint_read_params(const char *path, tb_profile *prof, tb_err *err);
/* Apply a profile written by tb_params_write (text is modified) over prof. */
int tb_checkpoint_params_from_text(tb_profile *prof, char *text, tb_err *err);

#endif

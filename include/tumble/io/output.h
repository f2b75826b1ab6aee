/* The run's output file (HDF5, layout in docs/output.md): time series of the measurements, the
 * concentration profiles (time x slice), snapshots of all grains in id order, and as attributes the
 * resolved profile, the derived table, the code version, compiler, threads and topology. Written
 * in SWMR mode (single writer, multiple readers): every dataset exists before H5Fstart_swmr_write
 * and grows by appends, each followed by a flush, so h5py (swmr=True) and h5dump read the file
 * while the run goes on, and a killed run leaves a file readable up to its last flush. An XDMF file
 * beside it (OUTPUT.xmf) lets ParaView open the snapshots as points with radius and species. */
#ifndef TUMBLE_OUTPUT_H
#define TUMBLE_OUTPUT_H

#include <hdf5.h>
#include <stddef.h>

#include <stdint.h>

#include "tumble/io/h5.h"
#include "tumble/io/schema.h"
#include "tumble/sys/error.h"
#include "tumble/engine/sim.h"

/* What the writer needs of the measuring side, which it does not otherwise know: the schema of
 * its samples (/series and /profiles, schema.h) and the constant per-grain arrays by id. */
typedef struct tb_output_layout {
  tb_schema schema;
  int nslices;
  const double *edges; /* nslices + 1, m */
  const uint8_t *species;
  const double *rad, *x0, *y0, *z0; /* by id */
} tb_output_layout;

typedef struct tb_output {
  hid_t file;
  char path[1024], xmf_path[1040];
  size_t n;
  int nslices;
  hsize_t nsamples, nsnaps; /* rows written */
  tb_schema schema;
  hid_t *field; /* schema.n datasets, in the schema's order */
  hid_t snap_step, snap_time, snap_pos, snap_vel, snap_omega;
  double *buf;        /* 3 n scratch */
  double *snap_times; /* s, per snapshot (for the XDMF file) */
  size_t snap_cap;
  tb_drum drum; /* for the drum outline in the XDMF file */
} tb_output;

typedef struct tb_output_meta {
  const char *profile_path; /* where the profile came from */
  const char *profile_text; /* fully resolved profile (tb_params_write) */
  const char *derived_text; /* derived table and warnings (tb_derived_print) */
  int threads;              /* OpenMP threads */
  const char *bed_path;     /* the bed the run started from (run --from), NULL: the profile's */
  const char *history;      /* run --restart --record: the record the new output continues; its
                             * restarts (+ 1) and its history (record_* as history_record_*,
                             * history_*, created as history_created, its path as history_of)
                             * are carried; NULL otherwise */
} tb_output_meta;

/* Create path (truncating it), write the attributes and the constant datasets, create every
 * growing dataset, then start SWMR writing. */
int tb_output_create(tb_output *o, const char *path, const tb_sim *s,
                     const tb_output_layout *lay, const tb_output_meta *meta, tb_err *err);
/* Reopen an existing output to continue a run: cut every time series back to nsamples rows and the
 * snapshots to nsnaps (what the checkpoint had), then start SWMR writing. Works on a file left
 * by a killed writer (its status flags are cleared). */
int tb_output_open_append(tb_output *o, const char *path, const tb_sim *s,
                          const tb_output_layout *lay, long nsamples, long nsnaps, tb_err *err);
/* Copy rows [0, nsamples) of every series and profile of record (an output or its compact
 * record, tools/compact_record.py) into o, just created: a run continued from its checkpoint
 * after its full output is gone (tumble run --restart CKPT --record RECORD.h5 -o NEW.h5). */
int tb_output_seed(tb_output *o, const char *record, long nsamples, tb_err *err);
/* Whether the output or compact record at path is this run's, before a restart writes into it or
 * seeds a new output from it: its resolved profile (the attribute "profile", read over the
 * defaults, so a record written before a key existed still matches) must be p, written by the same
 * writer, and its grain count n. 0 if so; -1 with err (TB_EXIT_INPUT) naming the first setting that
 * differs, or the counts, if not, or if the file cannot be read. what: "-o" or "--record". */
int tb_output_check_same_run(const char *path, const char *what, const tb_params *p, size_t n,
                             tb_err *err);
/* The pid of a running tumble on this host that writes the output at path (its "writer"
 * attribute names a live tumble process, which holds the file open where /proc says), else 0:
 * a second writer would damage it (two runs continued from one checkpoint, 21 December 2026). */
long tb_output_writer_alive(const char *path);
/* One row of every field of the schema, read from record (the struct the schema describes). */
int tb_output_append_sample(tb_output *o, const void *record, tb_err *err);
/* A snapshot in id order: v = x, y, z, vx, vy, vz, wx, wy, wz (n each). Rewrites OUTPUT.xmf
 * (atomically). */
int tb_output_append_snapshot(tb_output *o, const double *const v[9], long step, double time,
                              tb_err *err);
int tb_output_flush(tb_output *o, tb_err *err);
int tb_output_close(tb_output *o, tb_err *err);

/* Make an output that a killed writer left behind readable by every HDF5 tool (h5dump, h5ls,
 * ParaView): clear the SWMR status flags, as h5clear -s does. Returns 1 if flags were cleared, 0
 * if the file was already closed cleanly, -1 if it cannot be opened for writing (a live writer
 * holds its lock). */
int tb_output_repair(const char *path, tb_err *err);
/* The readers and writers that other files knew by these names, now the h5 module's (h5.h). */
/* Open an HDF5 file for reading: SWMR (a file a run still writes) where it can, plain otherwise
 * (a compact record, a state file); quiet, < 0 if it cannot be opened. */
static inline hid_t tb_output_open_read(const char *path) {
  return tb_h5_open_read(path, TB_H5_SWMR | TB_H5_PLAIN);
}
/* Write a UTF-8 string attribute (NULL writes ""). */
static inline void tb_output_attr_str(hid_t obj, const char *name, const char *value) {
  tb_h5_put_str(obj, name, value);
}
/* A string attribute (malloc'd copy), NULL if absent. */
static inline char *tb_output_attr_get_str(hid_t obj, const char *name) {
  return tb_h5_attr_str(obj, name);
}
/* A numeric attribute into v (-1 if absent or unreadable). */
static inline int tb_output_attr_get_num(hid_t obj, const char *name, hid_t type, void *v) {
  return tb_h5_attr_num(obj, name, type, v);
}
/* A whole dataset of exactly n elements into d (-1 if absent, of another size or unreadable). */
static inline int tb_output_read_array(hid_t loc, const char *name, hid_t mtype, size_t n,
                                       void *d) {
  return tb_h5_read_array(loc, name, mtype, n, d);
}

#endif

/* The small HDF5 helpers of the io layer and of tumble analyze, written once: opening a file for
 * reading, whole named arrays, rows of a dataset, growing datasets by a row, attributes. Readers
 * are quiet (no HDF5 error stack printed) where an absent object is an answer, and return -1 (or
 * NULL) for anything absent, of another shape or unreadable: each caller says what that means for
 * its file. Writers return -1 when HDF5 refuses; a caller that checks once at the end (the
 * output's creation) may ignore them. */
#ifndef TUMBLE_H5_H
#define TUMBLE_H5_H

#include <hdf5.h>
#include <stddef.h>

/* How tb_h5_open_read opens a file (either or both). */
enum {
  TB_H5_SWMR = 1, /* as a SWMR reader: a file a run still writes */
  TB_H5_PLAIN = 2 /* plainly read-only: a closed file, a compact record, a state file */
};
/* Open path read-only, quietly: SWMR first where how has it, then plainly where how has it.
 * < 0 if it cannot be opened so. */
hid_t tb_h5_open_read(const char *path, int how);

/* Datasets of up to this rank are read by shape (ours have 3 at most). */
#define TB_H5_MAX_RANK 4
/* Rank of dataset name in loc, its dimensions into dims (TB_H5_MAX_RANK entries); -1 if it has
 * none or a higher rank. */
int tb_h5_shape(hid_t loc, const char *name, hsize_t *dims);
/* Elements of dataset name in loc (any rank), -1 if it has none. */
long long tb_h5_len(hid_t loc, const char *name);

/* The whole dataset name of exactly n elements into d as mtype. */
int tb_h5_read_array(hid_t loc, const char *name, hid_t mtype, size_t n, void *d);
/* Rows [first, first + count) of dataset name into out as mtype: the dataset has rank dimensions,
 * those after the first equal to inner[0 .. rank - 2], and at least first + count rows. */
int tb_h5_read_rows(hid_t loc, const char *name, hsize_t first, hsize_t count, int rank,
                    const hsize_t *inner, hid_t mtype, void *out);
/* A dataset of rank 1 (cols 1) or rank 2 (cols columns) as doubles (malloc'd), *rows its rows;
 * NULL (*rows 0) if absent or of another shape. */
double *tb_h5_read_table(hid_t loc, const char *name, int cols, int *rows);

/* Create dataset name (rank, dims, ftype in the file) and write data (mtype) into it. With out,
 * *out is the dataset left open (for its attributes; < 0 if it could not be created), else it is
 * closed. */
int tb_h5_put_array(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                    const hsize_t *dims, const void *data, hid_t *out);
/* Write one row at index row of a growing dataset (extending it to row + 1 rows). */
int tb_h5_append_row(hid_t d, hsize_t row, hid_t mtype, const void *data);

/* A numeric attribute of len values of type (len 1: a scalar). */
void tb_h5_put_num(hid_t obj, const char *name, hid_t type, int len, const void *v);
/* A UTF-8 string attribute (variable length; NULL writes ""). */
void tb_h5_put_str(hid_t obj, const char *name, const char *value);
/* A numeric attribute into v as type; -1 if absent or unreadable. */
int tb_h5_attr_num(hid_t obj, const char *name, hid_t type, void *v);
/* A string attribute, variable or fixed length (malloc'd copy); NULL if absent or not a string. */
char *tb_h5_attr_str(hid_t obj, const char *name);

#endif

/* HDF5 helpers shared by the output, the checkpoints, the beds and tumble analyze (see h5.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/io/h5.h"

#include <stdlib.h>
#include <string.h>

hid_t tb_h5_open_read(const char *path, int how) {
  hid_t f = -1;
  H5E_BEGIN_TRY {
    if (how & TB_H5_SWMR) f = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
    if (f < 0 && (how & TB_H5_PLAIN)) f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  H5E_END_TRY;
  return f;
}

/* dataset name in loc, quietly: an absent one is an answer, not an error */
static hid_t open_quiet(hid_t loc, const char *name) {
  hid_t d;
  H5E_BEGIN_TRY {
    d = H5Dopen2(loc, name, H5P_DEFAULT);
  }
  H5E_END_TRY;
  return d;
}

int tb_h5_shape(hid_t loc, const char *name, hsize_t *dims) {
  hid_t d = open_quiet(loc, name);
  if (d < 0) return -1;
  hid_t sp = H5Dget_space(d);
  int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
  if (rank > TB_H5_MAX_RANK) rank = -1; /* dims has room for TB_H5_MAX_RANK only */
  if (rank >= 0 && H5Sget_simple_extent_dims(sp, dims, NULL) < 0) rank = -1;
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(d);
  return rank;
}

long long tb_h5_len(hid_t loc, const char *name) {
  long long len = -1;
  hid_t d = open_quiet(loc, name);
  if (d >= 0) {
    hid_t sp = H5Dget_space(d);
    if (sp >= 0) len = (long long)H5Sget_simple_extent_npoints(sp), H5Sclose(sp);
    H5Dclose(d);
  }
  return len;
}

int tb_h5_read_array(hid_t loc, const char *name, hid_t mtype, size_t n, void *d) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  hid_t sp = H5Dget_space(ds);
  hssize_t np = H5Sget_simple_extent_npoints(sp);
  herr_t rc = np == (hssize_t)n ? H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, d) : -1;
  H5Sclose(sp), H5Dclose(ds);
  return rc < 0 ? -1 : 0;
}

int tb_h5_read_rows(hid_t loc, const char *name, hsize_t first, hsize_t count, int rank,
                    const hsize_t *inner, hid_t mtype, void *out) {
  if (rank < 1 || rank > TB_H5_MAX_RANK) return -1;
  hid_t d = open_quiet(loc, name);
  if (d < 0) return -1;
  hid_t fs = H5Dget_space(d);
  hsize_t dims[TB_H5_MAX_RANK], start[TB_H5_MAX_RANK] = {first}, cnt[TB_H5_MAX_RANK] = {count};
  int ok = H5Sget_simple_extent_ndims(fs) == rank && H5Sget_simple_extent_dims(fs, dims, NULL) >= 0;
  ok = ok && first <= dims[0] && count <= dims[0] - first;
  for (int r = 1; ok && r < rank; r++)
    ok = dims[r] == inner[r - 1], cnt[r] = inner[r - 1];
  int rc = ok ? 0 : -1;
  if (ok && count > 0) { /* an empty selection reads nothing: there is nothing to read */
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL);
    hid_t ms = H5Screate_simple(rank, cnt, NULL);
    rc = H5Dread(d, mtype, ms, fs, H5P_DEFAULT, out) < 0 ? -1 : 0;
    H5Sclose(ms);
  }
  H5Sclose(fs), H5Dclose(d);
  return rc;
}

double *tb_h5_read_table(hid_t loc, const char *name, int cols, int *rows) {
  *rows = 0;
  hsize_t dims[TB_H5_MAX_RANK] = {0};
  const int rank = tb_h5_shape(loc, name, dims);
  if (!((rank == 1 && cols == 1) || (rank == 2 && (int)dims[1] == cols))) return NULL;
  const hsize_t inner[1] = {(hsize_t)cols};
  double *v = malloc((dims[0] ? dims[0] : 1) * (size_t)cols * sizeof *v);
  if (v && tb_h5_read_rows(loc, name, 0, dims[0], rank, inner, H5T_NATIVE_DOUBLE, v) < 0) {
    free(v);
    v = NULL;
  }
  if (v) *rows = (int)dims[0];
  return v;
}

int tb_h5_put_array(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                    const hsize_t *dims, const void *data, hid_t *out) {
  hid_t sp = H5Screate_simple(rank, dims, NULL);
  hid_t d = H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = d < 0 ? -1 : H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Sclose(sp);
  if (out)
    *out = d;
  else if (d >= 0)
    H5Dclose(d);
  return rc < 0 ? -1 : 0;
}

int tb_h5_append_row(hid_t d, hsize_t row, hid_t mtype, const void *data) {
  hid_t fs = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(fs);
  if (rank < 1 || rank > TB_H5_MAX_RANK) return H5Sclose(fs), -1;
  hsize_t dims[TB_H5_MAX_RANK], start[TB_H5_MAX_RANK] = {0}, count[TB_H5_MAX_RANK];
  H5Sget_simple_extent_dims(fs, dims, NULL);
  H5Sclose(fs);
  dims[0] = row + 1;
  if (H5Dset_extent(d, dims) < 0) return -1;
  fs = H5Dget_space(d);
  start[0] = row;
  count[0] = 1;
  for (int r = 1; r < rank; r++)
    count[r] = dims[r];
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
  hid_t ms = H5Screate_simple(rank, count, NULL);
  herr_t rc = H5Dwrite(d, mtype, ms, fs, H5P_DEFAULT, data);
  H5Sclose(ms), H5Sclose(fs);
  return rc < 0 ? -1 : 0;
}

void tb_h5_put_num(hid_t obj, const char *name, hid_t type, int len, const void *v) {
  hsize_t d = (hsize_t)len;
  hid_t sp = len == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &d, NULL);
  hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, v);
  H5Aclose(a), H5Sclose(sp);
}

void tb_h5_put_str(hid_t obj, const char *name, const char *value) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const char *v = value ? value : "";
  H5Awrite(a, t, &v);
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
}

int tb_h5_attr_num(hid_t obj, const char *name, hid_t type, void *v) {
  if (H5Aexists(obj, name) <= 0) return -1;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  herr_t rc = H5Aread(a, type, v);
  H5Aclose(a);
  return rc < 0 ? -1 : 0;
}

char *tb_h5_attr_str(hid_t obj, const char *name) {
  if (H5Aexists(obj, name) <= 0) return NULL;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return NULL;
  hid_t ft = H5Aget_type(a);
  char *out = NULL;
  if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5Tget_cset(ft));
    char *v = NULL;
    if (H5Aread(a, t, &v) >= 0 && v) {
      out = strdup(v);
      H5free_memory(v);
    }
    H5Tclose(t);
  } else if (ft >= 0 && H5Tget_class(ft) == H5T_STRING) {
    /* a fixed-length string (as other tools write them, e.g. numpy's bytes_ from h5py) */
    const size_t len = H5Tget_size(ft);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, len + 1);
    H5Tset_cset(t, H5Tget_cset(ft));
    char *v = len < (1u << 28) ? calloc(len + 2, 1) : NULL;
    if (v && H5Aread(a, t, v) >= 0)
      out = v;
    else
      free(v);
    H5Tclose(t);
  }
  if (ft >= 0) H5Tclose(ft);
  H5Aclose(a);
  return out;
}

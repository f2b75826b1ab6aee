/* HDF5 output of a run (see output.h and docs/output.md) and its XDMF companion. Flush discipline:
 * SWMR. Each append extends the datasets by one row and calls H5Fflush, after which a SWMR reader
 * sees the new row; the library orders its metadata writes so that the file on disk is always a
 * consistent (if possibly slightly older) view, which is what lets a file survive SIGKILL. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* gethostname */
#include "tumble/io/output.h"
#include "tumble/io/checkpoint.h"
#include "tumble/engine/isa.h"
#include "tumble/io/h5.h"
#include "tumble/sys/consts.h"
#include "tumble/sys/fault.h"
#include "tumble/sys/topology.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <signal.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>
#include <dirent.h>
#include <limits.h>

/* A field's type in the file and in memory (schema.h). */
static hid_t field_ftype(const tb_field *f) {
  switch (f->kind) {
  case TB_FIELD_LONG: return H5T_STD_I64LE;
  case TB_FIELD_SLICES_I32: return H5T_STD_I32LE;
  default: return H5T_IEEE_F64LE;
  }
}
static hid_t field_mtype(const tb_field *f) {
  switch (f->kind) {
  case TB_FIELD_LONG: return H5T_NATIVE_LONG;
  case TB_FIELD_SLICES_I32: return H5T_NATIVE_INT32;
  default: return H5T_NATIVE_DOUBLE;
  }
}

static int h5fail(tb_err *err, const char *what, const char *path) {
  tb_err_add(err, TB_EXIT_INPUT, "%s: HDF5 error while %s", path, what);
  return -1;
}

/* A growing dataset: (0, w...) now, unlimited along the first axis. */
static hid_t make_growing(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *inner,
                          hsize_t chunk_rows, int level) {
  hsize_t dims[3] = {0}, maxd[3] = {H5S_UNLIMITED}, chunk[3] = {chunk_rows};
  for (int r = 1; r < rank; r++)
    dims[r] = maxd[r] = chunk[r] = inner[r - 1];
  hid_t sp = H5Screate_simple(rank, dims, maxd);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, rank, chunk);
  H5Pset_shuffle(dcpl);
  H5Pset_deflate(dcpl, (unsigned)level);
  hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl), H5Sclose(sp);
  return d;
}

/* H5Aiterate2 callback: copy attribute name of loc to the dataset *(hid_t *)to. */
static herr_t copy_attr(hid_t loc, const char *name, const H5A_info_t *info, void *to) {
  (void)info;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a), sp = H5Aget_space(a);
  const size_t n = (size_t)H5Sget_simple_extent_npoints(sp) * H5Tget_size(t);
  void *buf = malloc(n + 1);
  herr_t rc = -1;
  if (buf && H5Aread(a, t, buf) >= 0) {
    hid_t b = H5Acreate2(*(hid_t *)to, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    rc = b >= 0 && H5Awrite(b, t, buf) >= 0 ? 0 : -1;
    if (b >= 0) H5Aclose(b);
  }
  free(buf);
  H5Sclose(sp), H5Tclose(t), H5Aclose(a);
  return rc;
}

/* Cut dataset *d back to its first rows. Shrinking rewrites the chunk that holds the new last row,
 * which HDF5 must read first; after a SIGKILL the chunks written after the checkpoint can lie past
 * the end of the file (the chunk index reached the disk, the data did not: seen once on a fresh
 * machine, "addr overflow ... eoa"), and the shrink fails. Then the dataset is rebuilt from its
 * kept rows: created beside it with the same type, creation properties and attributes, filled, and
 * moved to its name over the old one; *d is the new handle. TUMBLE_FAULT_CUT=1 takes that path
 * always (tests/cli_kill.sh). */
static int cut_rows(hid_t *d, hsize_t rows) {
  hid_t fs = H5Dget_space(*d);
  hsize_t dims[3], maxd[3];
  const int rank = H5Sget_simple_extent_ndims(fs);
  H5Sget_simple_extent_dims(fs, dims, maxd);
  H5Sclose(fs);
  if (dims[0] < rows) return -1; /* the file has fewer rows than the checkpoint says */
  dims[0] = rows;
  if (!tb_fault_on("TUMBLE_FAULT_CUT")) {
    herr_t rc;
    H5E_BEGIN_TRY {
      rc = H5Dset_extent(*d, dims);
    }
    H5E_END_TRY;
    if (rc >= 0) return 0;
  }
  hid_t type = H5Dget_type(*d), dcpl = H5Dget_create_plist(*d), file = H5Iget_file_id(*d);
  char name[256], tmp[270];
  size_t row = H5Tget_size(type);
  for (int r = 1; r < rank; r++)
    row *= (size_t)dims[r];
  void *buf = malloc(rows * row + 1);
  int rc = buf && H5Iget_name(*d, name, sizeof name) > 0 ? 0 : -1;
  snprintf(tmp, sizeof tmp, "%s~cut", name);
  if (!rc && rows > 0) {
    hid_t src = H5Dget_space(*d), ms = H5Screate_simple(rank, dims, NULL);
    const hsize_t start[3] = {0, 0, 0};
    H5Sselect_hyperslab(src, H5S_SELECT_SET, start, NULL, dims, NULL);
    rc = H5Dread(*d, type, ms, src, H5P_DEFAULT, buf) < 0 ? -1 : 0;
    H5Sclose(ms), H5Sclose(src);
  }
  hid_t nd = -1;
  if (!rc) {
    hid_t sp = H5Screate_simple(rank, dims, maxd);
    nd = H5Dcreate2(file, tmp, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Sclose(sp);
    rc = nd < 0 || (rows > 0 && H5Dwrite(nd, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) ||
                 H5Aiterate2(*d, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, copy_attr, &nd) < 0
             ? -1
             : 0;
  }
  if (!rc) {
    H5Dclose(*d);
    *d = nd;
    rc = H5Ldelete(file, name, H5P_DEFAULT) < 0 ||
                 H5Lmove(file, tmp, file, name, H5P_DEFAULT, H5P_DEFAULT) < 0
             ? -1
             : 0;
  } else if (nd >= 0) {
    H5Dclose(nd);
  }
  free(buf);
  H5Tclose(type), H5Pclose(dcpl), H5Fclose(file);
  return rc;
}

static void topology_text(char *buf, size_t len) {
  tb_topology_summary t;
  const char *bind = getenv("OMP_PROC_BIND"), *places = getenv("OMP_PLACES");
  if (tb_topology_summary_get(&t)) {
    snprintf(buf, len, "unknown (hwloc failed)");
    return;
  }
  snprintf(buf, len,
           "%d package(s), %d NUMA node(s), %d core(s), %d PU(s); L3 %ld KiB x %d; CPU %s; "
           "OMP_PROC_BIND=%s OMP_PLACES=%s",
           t.packages, t.numa_nodes, t.cores, t.pus, t.l3_kib, t.l3_count, t.cpu_model,
           bind ? bind : "(unset)", places ? places : "(unset)");
}

static hid_t fapl_latest(int clear_flags) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  if (clear_flags) { /* what h5clear -s does: the flags a killed SWMR writer leaves behind */
    hbool_t clear = 1;
    H5Pset(fapl, "clear_status_flags", &clear);
  }
  return fapl;
}

/* "host pid" of the process writing the file, for tb_output_repair's liveness check */
static void write_writer(hid_t f) {
  char host[256] = "", w[300];
  gethostname(host, sizeof host - 1);
  snprintf(w, sizeof w, "%s %ld", host, (long)getpid());
  if (H5Aexists(f, "writer") > 0) H5Adelete(f, "writer");
  tb_h5_put_str(f, "writer", w);
}

/* Whether process pid holds path open (one of its /proc/PID/fd links resolves to it): 1 yes, 0
 * no, -1 if that cannot be read (no /proc, or another user's process). */
static int holds_open(long pid, const char *path) {
  char real[PATH_MAX], dir[64];
  if (!realpath(path, real)) return -1;
  snprintf(dir, sizeof dir, "/proc/%ld/fd", pid);
  DIR *d = opendir(dir);
  if (!d) return -1;
  int held = 0;
  for (struct dirent *e; !held && (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    char link[320], to[PATH_MAX];
    snprintf(link, sizeof link, "%s/%s", dir, e->d_name);
    const ssize_t n = readlink(link, to, sizeof to - 1);
    if (n > 0) to[n] = 0, held = strcmp(to, real) == 0;
  }
  closedir(d);
  return held;
}

long tb_output_writer_alive(const char *path) {
  hid_t f = tb_h5_open_read(path, TB_H5_SWMR);
  if (f < 0) return 0;
  char *w = tb_h5_attr_str(f, "writer");
  H5Fclose(f);
  if (!w) return 0;
  char host[256] = "", whost[256] = "";
  long pid = 0;
  gethostname(host, sizeof host - 1);
  long alive = 0;
  if (sscanf(w, "%255s %ld", whost, &pid) == 2 && strcmp(host, whost) == 0 && pid > 0 &&
      pid != (long)getpid() && kill((pid_t)pid, 0) == 0) {
    char proc[64], cmd[256] = "";
    snprintf(proc, sizeof proc, "/proc/%ld/cmdline", pid);
    FILE *c = fopen(proc, "r");
    if (c) {
      size_t n = fread(cmd, 1, sizeof cmd - 1, c);
      cmd[n] = 0;
      fclose(c);
      /* a tumble of that pid that holds the file open; where its open files cannot be read, a
       * tumble of that pid is taken for the writer */
      alive = strstr(cmd, "tumble") != NULL && holds_open(pid, path) != 0 ? pid : 0;
    } else {
      alive = pid; /* no /proc: a live process of that pid, assume it is the writer */
    }
  }
  free(w);
  return alive;
}

/* A write that failed for lack of space leaves the superblock's end-of-file beyond the file's
 * end: HDF5 then refuses the file as truncated. Extend it with zeros to that end (the rows whose
 * data never reached the disk read as zeros; a restart cuts them off). Superblock version 2/3:
 * signature (8), version, sizes of offsets and lengths, flags, base, extension, EOF, root. */
static int extend_to_stored_eof(const char *path) {
  FILE *f = fopen(path, "r+b");
  if (!f) return -1;
  unsigned char sb[48];
  int rc = 0;
  if (fread(sb, 1, sizeof sb, f) == sizeof sb && memcmp(sb, "\x89HDF\r\n\x1a\n", 8) == 0 &&
      (sb[8] == 2 || sb[8] == 3) && sb[9] == 8) {
    unsigned long long eof = 0;
    for (int i = 7; i >= 0; i--)
      eof = eof << 8 | sb[28 + i];
    fseek(f, 0, SEEK_END);
    const long size = ftell(f);
    if (size >= 0 && (unsigned long long)size < eof && eof < (1ULL << 50))
      rc = ftruncate(fileno(f), (off_t)eof) == 0 ? 1 : -1;
  }
  fclose(f);
  return rc;
}

/* Open for writing an output a killed writer left: extended to the end its last flush recorded (a
 * full disk), its status flags cleared (h5clear -s), and its end-of-allocation moved up to the
 * file's end (h5clear --increment=0): a SWMR writer does not rewrite the superblock at each flush,
 * so after a SIGKILL the stored end can lie before chunks the flushed index points at, rows the
 * checkpoint counts ("addr overflow"); the rows past the checkpoint are cut off by the restart.
 * *extended: 1 if the file had to be extended. A negative id if it cannot be opened. */
static hid_t open_killed_rw(const char *path, int *extended) {
  const int ext = extend_to_stored_eof(path);
  if (extended) *extended = ext > 0;
  hid_t fapl = fapl_latest(1), f;
  H5E_BEGIN_TRY {
    f = H5Fopen(path, H5F_ACC_RDWR, fapl);
    if (f >= 0) H5Fincrement_filesize(f, 0);
  }
  H5E_END_TRY;
  H5Pclose(fapl);
  return f;
}

int tb_output_repair(const char *path, tb_err *err) {
  if (tb_output_writer_alive(path))
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: a running tumble is still writing it (its writer attribute names a live "
                      "process): read it with h5py (swmr=True) or tumble analyze, or stop the run "
                      "(SIGTERM checkpoints and closes it cleanly)",
                      path),
           -1;
  hid_t f;
  H5E_BEGIN_TRY {
    f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  }
  H5E_END_TRY;
  if (f >= 0) {
    H5Fclose(f);
    return 0;
  }
  int extended = 0;
  f = open_killed_rw(path, &extended);
  if (f < 0)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: cannot be opened for writing (not HDF5, not writable, or still held by "
                      "a running tumble: its file lock)",
                      path),
           -1;
  H5Fclose(f);
  return extended ? 2 : 1;
}

/* The history of the record a new output continues (tb_output_meta.history): the restarts so far
 * plus this one, and what the record says of its making (tools/compact_record.py's record_*
 * attributes, and the history_* of an earlier seeding), so that a record made from the new output
 * still says how its first rows were run. Before SWMR writing (no attribute can be added then). */
typedef struct history {
  hid_t to;
  int pass; /* 0: the record's own record_* and created; 1: an earlier seeding's history_* */
} history;

static herr_t carry_attr(hid_t r, const char *name, const H5A_info_t *info, void *data) {
  (void)info;
  const history *h = data;
  const hid_t f = h->to;
  char to[160];
  if (h->pass == 0 && (strncmp(name, "record_", 7) == 0 || strcmp(name, "created") == 0))
    snprintf(to, sizeof to, "history_%s", name);
  else if (h->pass == 1 && strncmp(name, "history_", 8) == 0 && strcmp(name, "history_of") != 0)
    snprintf(to, sizeof to, "%s", name);
  else
    return 0;
  if (H5Aexists(f, to) > 0) return 0; /* history_record_x from the record's record_x (the newer,
                                       * carried first) and from an earlier seeding's */
  char *text = tb_h5_attr_str(r, name);
  if (text) {
    tb_h5_put_str(f, to, text);
    free(text);
    return 0;
  }
  /* a number: only a scalar integer or float (an array would not fit one double) */
  const hid_t a = H5Aopen(r, name, H5P_DEFAULT), sp = a >= 0 ? H5Aget_space(a) : -1,
              ty = a >= 0 ? H5Aget_type(a) : -1;
  const H5T_class_t cl = ty >= 0 ? H5Tget_class(ty) : H5T_NO_CLASS;
  double v = 0;
  if (sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1 && (cl == H5T_INTEGER || cl == H5T_FLOAT) &&
      H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0)
    tb_h5_put_num(f, to, H5T_NATIVE_DOUBLE, 1, &v);
  if (ty >= 0) H5Tclose(ty);
  if (sp >= 0) H5Sclose(sp);
  if (a >= 0) H5Aclose(a);
  return 0;
}

/* f's "restarts": one more than src's (0 where src has none) */
static void count_restart(hid_t f, hid_t src) {
  long restarts = 0;
  tb_h5_attr_num(src, "restarts", H5T_NATIVE_LONG, &restarts);
  restarts++;
  if (H5Aexists(f, "restarts") > 0) H5Adelete(f, "restarts");
  tb_h5_put_num(f, "restarts", H5T_NATIVE_LONG, 1, &restarts);
}

/* A continued output whose rows so far were computed by other engine bits (TB_ENGINE_BITS, or
 * none recorded: before 21 December 2026) says so: "bits_changed" gains "from sample N: OLD ->
 * NEW" (one clause per change), "engine_bits" becomes the new one, and stderr is told. */
static void note_bits(hid_t f, const char *path, long nsamples) {
  char *old = tb_h5_attr_str(f, "engine_bits");
  if (old && strcmp(old, TB_ENGINE_BITS) == 0) {
    free(old);
    return;
  }
  const char *was = old ? old : "not recorded (before 2026-12-21)";
  char *prev = tb_h5_attr_str(f, "bits_changed");
  const size_t len = strlen(was) + strlen(TB_ENGINE_BITS) + (prev ? strlen(prev) : 0) + 96;
  char *text = malloc(len);
  if (text) {
    snprintf(text, len, "%s%sfrom sample %ld: %s -> %s", prev ? prev : "", prev ? "; " : "",
             nsamples, was, TB_ENGINE_BITS);
    if (H5Aexists(f, "bits_changed") > 0) H5Adelete(f, "bits_changed");
    tb_h5_put_str(f, "bits_changed", text);
    free(text);
  }
  if (H5Aexists(f, "engine_bits") > 0) H5Adelete(f, "engine_bits");
  tb_h5_put_str(f, "engine_bits", TB_ENGINE_BITS);
  fprintf(stderr,
          "tumble: note: %s was begun by other engine bits (%s); its rows from sample %ld on are "
          "this binary's (%s), recorded in its attribute bits_changed: the run is not the same "
          "bits as one run straight through\n",
          path, was, nsamples, TB_ENGINE_BITS);
  free(old), free(prev);
}

static void carry_history(hid_t f, const char *record) {
  hid_t r = tb_h5_open_read(record, TB_H5_SWMR | TB_H5_PLAIN);
  if (r < 0) return; /* the seeding reports it */
  count_restart(f, r);
  tb_h5_put_str(f, "history_of", record);
  char *bits = tb_h5_attr_str(r, "engine_bits");
  if (!bits || strcmp(bits, TB_ENGINE_BITS) != 0) {
    char text[512];
    snprintf(text, sizeof text, "the record continued (%s) by other bits: %s -> %s", record,
             bits ? bits : "not recorded (before 2026-12-21)", TB_ENGINE_BITS);
    tb_h5_put_str(f, "bits_changed", text);
  }
  free(bits);
  for (int pass = 0; pass < 2; pass++) {
    history h = {f, pass};
    hsize_t idx = 0;
    H5Aiterate2(r, H5_INDEX_NAME, H5_ITER_INC, &idx, carry_attr, &h);
  }
  H5Fclose(r);
}

static void set_paths(tb_output *o, const char *path, const tb_sim *s,
                      const tb_output_layout *lay) {
  memset(o, 0, sizeof *o);
  o->file = -1;
  snprintf(o->path, sizeof o->path, "%s", path);
  snprintf(o->xmf_path, sizeof o->xmf_path, "%s", path);
  char *dot = strrchr(o->xmf_path, '.'), *slash = strrchr(o->xmf_path, '/');
  if (dot && (!slash || dot > slash)) *dot = '\0';
  strncat(o->xmf_path, ".xmf", sizeof o->xmf_path - strlen(o->xmf_path) - 1);
  o->n = s->g.n;
  o->nslices = lay->nslices;
  o->schema = lay->schema;
  o->drum = s->drum;
}

static int alloc_scratch(tb_output *o, tb_err *err) {
  char why[200];
  if (tb_schema_check(&o->schema, why, sizeof why))
    return tb_err_add(err, TB_EXIT_INPUT, "the output's schema: %s", why), -1;
  o->field = malloc((size_t)(o->schema.n > 0 ? o->schema.n : 1) * sizeof *o->field);
  if (!o->field) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  for (int k = 0; k < o->schema.n; k++)
    o->field[k] = -1;
  /* one row of a snapshot (3 per grain) or the slice centres (fewer grains than slices: a bed of
   * one grain overflowed it, found by tests/cli_hard.sh under AddressSanitizer) */
  size_t nb = 3 * o->n;
  if (nb < (size_t)o->nslices + 1) nb = (size_t)o->nslices + 1;
  o->buf = malloc(nb * sizeof(double));
  if (!o->buf) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  return 0;
}

int tb_output_create(tb_output *o, const char *path, const tb_sim *s,
                     const tb_output_layout *lay, const tb_output_meta *meta, tb_err *err) {
  set_paths(o, path, s, lay);
  if (alloc_scratch(o, err)) return -1;
  hid_t fapl = fapl_latest(0);
  o->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (o->file < 0) {
    free(o->buf), free(o->field);
    o->buf = NULL, o->field = NULL;
    return h5fail(err, "creating the output file (does the folder exist?)", path);
  }
  hid_t f = o->file;
  /* attributes of the run */
  tb_h5_put_str(f, "code", "tumble " TUMBLE_VERSION);
  tb_h5_put_str(f, "engine_bits", TB_ENGINE_BITS);
  tb_h5_put_str(f, "compiler",
#ifdef __VERSION__
                "cc " __VERSION__
#else
                "unknown"
#endif
  );
  tb_h5_put_num(f, "threads", H5T_NATIVE_INT, 1, &meta->threads);
  tb_h5_put_str(f, "vector_path", tb_isa_name()); /* engine/isa.h: speed only, the same bits */
  char topo[512];
  topology_text(topo, sizeof topo);
  tb_h5_put_str(f, "topology", topo);
  tb_h5_put_str(f, "profile_path", meta->profile_path);
  tb_h5_put_str(f, "initial_bed", meta->bed_path ? meta->bed_path : "the profile's scene");
  tb_h5_put_str(f, "profile", meta->profile_text);
  tb_h5_put_str(f, "derived", meta->derived_text);
  char when[64];
  time_t now = time(NULL);
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S%z", localtime(&now));
  tb_h5_put_str(f, "created", when);
  tb_h5_put_num(f, "dt", H5T_NATIVE_DOUBLE, 1, &s->dt);
  const long long n = (long long)s->g.n;
  tb_h5_put_num(f, "grains", H5T_NATIVE_LLONG, 1, &n);
  tb_h5_put_str(f, "layout",
                "see docs/output.md; grains of /snapshots are in id order (row k = id k)");
  /* the schema's fields: time series, then the profiles' constant edges and centres */
  hid_t gs = H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t gp = H5Gcreate2(f, "profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t ne = (hsize_t)lay->nslices + 1, nsl = (hsize_t)lay->nslices;
  for (int k = 0; k < o->schema.n; k++) {
    const tb_field *fd = &o->schema.fields[k];
    const hsize_t inner[1] = {tb_field_per_slice(fd) ? nsl : (hsize_t)fd->width};
    o->field[k] = tb_field_per_slice(fd)
                      ? make_growing(gp, fd->name, field_ftype(fd), 2, inner, 64, 4)
                      : make_growing(gs, fd->name, field_ftype(fd), fd->width > 1 ? 2 : 1,
                                     inner, 256, 4);
    if (o->field[k] < 0) {
      H5Gclose(gs), H5Gclose(gp);
      return h5fail(err, "creating the datasets", path);
    }
    tb_h5_put_str(o->field[k], "unit", fd->unit);
    tb_h5_put_str(o->field[k], "description", fd->description);
  }
  H5Gclose(gs);
  hid_t d;
  tb_h5_put_array(gp, "edges", H5T_IEEE_F64LE, H5T_IEEE_F64LE, 1, &ne, lay->edges, &d);
  tb_h5_put_str(d, "unit", "m");
  tb_h5_put_str(d, "description", "the slices' boundaries along the axis x (nslices + 1)");
  H5Dclose(d);
  for (int k = 0; k < lay->nslices; k++)
    o->buf[k] = 0.5 * (lay->edges[k] + lay->edges[k + 1]);
  tb_h5_put_array(gp, "centers", H5T_IEEE_F64LE, H5T_IEEE_F64LE, 1, &nsl, o->buf, &d);
  tb_h5_put_str(d, "unit", "m");
  tb_h5_put_str(d, "description", "the slices' centres along the axis x");
  H5Dclose(d);
  H5Gclose(gp);
  /* snapshots */
  hid_t gn = H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t nn = (hsize_t)s->g.n, n3[2] = {nn, 3};
  uint32_t *ids = malloc(nn * sizeof *ids);
  if (!ids) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  for (hsize_t i = 0; i < nn; i++)
    ids[i] = (uint32_t)i;
  tb_h5_put_array(gn, "id", H5T_STD_U32LE, H5T_STD_U32LE, 1, &nn, ids, &d);
  free(ids);
  tb_h5_put_str(d, "unit", "1");
  tb_h5_put_str(d, "description", "grain id: row k of every snapshot dataset is grain k");
  H5Dclose(d);
  tb_h5_put_array(gn, "species", H5T_STD_U8LE, H5T_STD_U8LE, 1, &nn, lay->species, &d);
  tb_h5_put_str(d, "unit", "1");
  tb_h5_put_str(d, "description", "species code of each grain: 0 small, 1 large (/species)");
  H5Dclose(d);
  tb_h5_put_array(gn, "radius", H5T_IEEE_F64LE, H5T_IEEE_F64LE, 1, &nn, lay->rad, &d);
  tb_h5_put_str(d, "unit", "m");
  tb_h5_put_str(d, "description", "radius of each grain");
  H5Dclose(d);
  for (size_t i = 0; i < o->n; i++)
    o->buf[3 * i] = lay->x0[i], o->buf[3 * i + 1] = lay->y0[i], o->buf[3 * i + 2] = lay->z0[i];
  tb_h5_put_array(gn, "initial_position", H5T_IEEE_F64LE, H5T_IEEE_F64LE, 2, n3, o->buf, &d);
  tb_h5_put_str(d, "unit", "m");
  tb_h5_put_str(d, "description", "each grain's position at the run's start (x0, y0, z0)");
  H5Dclose(d);
  hsize_t one[1] = {1};
  o->snap_step = make_growing(gn, "step", H5T_STD_I64LE, 1, one, 256, 4);
  o->snap_time = make_growing(gn, "time", H5T_IEEE_F64LE, 1, one, 256, 4);
  tb_h5_put_str(o->snap_step, "unit", "steps");
  tb_h5_put_str(o->snap_step, "description", "the step of each snapshot");
  tb_h5_put_str(o->snap_time, "unit", "s");
  tb_h5_put_str(o->snap_time, "description", "the simulated time of each snapshot");
  /* one chunk per snapshot (up to 65536 grains per chunk) */
  hsize_t inner[2] = {nn, 3};
  o->snap_pos = make_growing(gn, "position", H5T_IEEE_F64LE, 3, inner, 1, 3);
  o->snap_vel = make_growing(gn, "velocity", H5T_IEEE_F64LE, 3, inner, 1, 3);
  o->snap_omega = make_growing(gn, "angular_velocity", H5T_IEEE_F64LE, 3, inner, 1, 3);
  tb_h5_put_str(o->snap_pos, "unit", "m");
  tb_h5_put_str(o->snap_vel, "unit", "m/s");
  tb_h5_put_str(o->snap_omega, "unit", "rad/s");
  tb_h5_put_str(o->snap_pos, "description", "grain positions (snapshot, grain id, x y z)");
  tb_h5_put_str(o->snap_vel, "description", "grain velocities (snapshot, grain id, x y z)");
  tb_h5_put_str(o->snap_omega, "description", "grain angular velocities (snapshot, grain id, x y z)");
  H5Gclose(gn);
  /* the species table: code (the snapshots' species), name, diameter, density, count */
  {
    hid_t gsp = H5Gcreate2(f, "species", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const uint8_t code[2] = {0, 1};
    const double dia[2] = {s->p.d_small, s->p.d_large}, rho[2] = {s->p.density, s->p.density};
    long long cnt[2] = {0, 0};
    for (size_t i = 0; i < o->n; i++)
      cnt[lay->species[i] ? 1 : 0]++;
    hsize_t two = 2;
    tb_h5_put_array(gsp, "code", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, &two, code, &d);
    tb_h5_put_str(d, "unit", "1");
    tb_h5_put_str(d, "description", "species code as in /snapshots/species: 0 small, 1 large");
    tb_h5_put_str(d, "names", "small, large");
    H5Dclose(d);
    tb_h5_put_array(gsp, "diameter", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &two, dia, &d);
    tb_h5_put_str(d, "unit", "m");
    tb_h5_put_str(d, "description", "nominal diameter of each species (grains.d_small, "
                                    "grains.d_large; with grains.polydispersity each grain's own "
                                    "is /snapshots/radius x 2)");
    H5Dclose(d);
    tb_h5_put_array(gsp, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &two, rho, &d);
    tb_h5_put_str(d, "unit", "kg/m^3");
    tb_h5_put_str(d, "description", "grain material density of each species");
    H5Dclose(d);
    tb_h5_put_array(gsp, "count", H5T_STD_I64LE, H5T_NATIVE_LLONG, 1, &two, cnt, &d);
    tb_h5_put_str(d, "unit", "grains");
    tb_h5_put_str(d, "description", "grains of each species in the run");
    H5Dclose(d);
    H5Gclose(gsp);
  }
  hid_t gd = H5Gcreate2(f, "drum", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  tb_h5_put_num(gd, "radius", H5T_NATIVE_DOUBLE, 1, &s->drum.R);
  const double len = 2 * s->drum.hl;
  tb_h5_put_num(gd, "length", H5T_NATIVE_DOUBLE, 1, &len);
  tb_h5_put_num(gd, "omega", H5T_NATIVE_DOUBLE, 1, &s->drum.omega);
  tb_h5_put_str(gd, "units", "radius: m (inner radius of the cylinder); length: m (between the "
                             "end plates, at x = +-length/2); omega: rad/s (about +x)");
  tb_h5_put_str(gd, "description", "the drum's geometry and rotation");
  H5Gclose(gd);
  if (o->snap_pos < 0 || o->snap_omega < 0)
    return h5fail(err, "creating the datasets", path);
  o->snap_cap = 64;
  o->snap_times = malloc(o->snap_cap * sizeof(double));
  if (!o->snap_times) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  if (meta->history) carry_history(f, meta->history);
  write_writer(f);
  if (H5Fstart_swmr_write(f) < 0) return h5fail(err, "starting SWMR writing", path);
  return 0;
}

/* The first line where a and b differ, into line (without its comment). */
static void first_difference(const char *a, const char *b, char *la, char *lb, size_t n) {
  const char *section = "";
  while (*a || *b) {
    const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
    const size_t na = ea ? (size_t)(ea - a) : strlen(a), nb = eb ? (size_t)(eb - b) : strlen(b);
    if (na > 0 && a[0] == '[') section = a;
    if (na != nb || memcmp(a, b, na) != 0) {
      const char *ca = memchr(a, ';', na), *cb = memchr(b, ';', nb);
      const size_t ka = ca ? (size_t)(ca - a) : na, kb = cb ? (size_t)(cb - b) : nb;
      const char *se = strchr(section, ']');
      const int ns = se ? (int)(se - section + 1) : 0;
      snprintf(la, n, "%.*s %.*s", ns, section, (int)ka, a);
      snprintf(lb, n, "%.*s %.*s", ns, section, (int)kb, b);
      for (char *q = la + strlen(la); q > la && q[-1] == ' '; q--) q[-1] = 0;
      for (char *q = lb + strlen(lb); q > lb && q[-1] == ' '; q--) q[-1] = 0;
      return;
    }
    a += na + (ea != NULL), b += nb + (eb != NULL);
  }
  snprintf(la, n, "(none)"), snprintf(lb, n, "(none)");
}

int tb_output_check_same_run(const char *path, const char *what, const tb_params *p, size_t n,
                             tb_err *err) {
  hid_t f = tb_h5_open_read(path, TB_H5_SWMR | TB_H5_PLAIN);
  if (f < 0)
    return tb_err_add(err, TB_EXIT_INPUT, "%s %s: not a tumble output or record (HDF5 could not "
                      "open it); nothing was written", what, path), -1;
  char *text = tb_h5_attr_str(f, "profile");
  long long grains = -1;
  const int have_n = tb_h5_attr_num(f, "grains", H5T_NATIVE_LLONG, &grains) == 0;
  H5Fclose(f);
  if (!text || !have_n) {
    free(text);
    return tb_err_add(err, TB_EXIT_INPUT, "%s %s: no \"profile\" or \"grains\" attribute, so "
                      "not a tumble output or record; nothing was written", what, path), -1;
  }
  tb_profile theirs;
  tb_params_defaults(&theirs);
  tb_err perr;
  tb_err_clear(&perr);
  const int bad = tb_checkpoint_params_from_text(&theirs, text, &perr);
  free(text);
  if (bad)
    return tb_err_add(err, TB_EXIT_INPUT, "%s %s: its profile attribute does not read (%s); "
                      "nothing was written", what, path, perr.msg), -1;
  char *a = tb_params_text(&theirs.p), *b = tb_params_text(p);
  int rc = 0;
  if (!a || !b) {
    tb_err_add(err, TB_EXIT_INPUT, "out of memory comparing %s with the checkpoint", path);
    rc = -1;
  } else if (strcmp(a, b) != 0) {
    char la[300], lb[300];
    first_difference(a, b, la, lb, sizeof la);
    tb_err_add(err, TB_EXIT_INPUT,
               "%s %s is another run's: its profile has %s where the checkpoint's has %s; "
               "refusing to write into it (nothing was written). Continue a run with its own "
               "output, or give --record RUN.h5 -o NEW.h5 with RUN.h5 its record",
               what, path, la, lb);
    rc = -1;
  } else if ((size_t)grains != n) {
    tb_err_add(err, TB_EXIT_INPUT,
               "%s %s is another run's: %lld grains where the checkpoint has %zu; refusing to "
               "write into it (nothing was written)", what, path, grains, n);
    rc = -1;
  }
  free(a), free(b);
  return rc;
}

int tb_output_open_append(tb_output *o, const char *path, const tb_sim *s,
                          const tb_output_layout *lay, long nsamples, long nsnaps, tb_err *err) {
  set_paths(o, path, s, lay);
  if (alloc_scratch(o, err)) return -1;
  hid_t fapl = fapl_latest(0);
  H5E_BEGIN_TRY {
    o->file = H5Fopen(path, H5F_ACC_RDWR, fapl);
  }
  H5E_END_TRY;
  H5Pclose(fapl);
  if (o->file < 0) o->file = open_killed_rw(path, NULL); /* left by a killed writer */
  if (o->file < 0) {
    free(o->buf), free(o->field);
    o->buf = NULL, o->field = NULL;
    return h5fail(err, "opening the output to continue it", path);
  }
  hid_t f = o->file;
  char name[96];
  int missing = 0;
  for (int k = 0; k < o->schema.n; k++) {
    tb_field_path(&o->schema.fields[k], name, sizeof name);
    H5E_BEGIN_TRY {
      o->field[k] = H5Dopen2(f, name, H5P_DEFAULT);
    }
    H5E_END_TRY;
    if (o->field[k] < 0 && !missing) {
      missing = 1;
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s has no /%s: written by an older tumble, it cannot be continued (start the run "
                 "again, or continue it into a new file with --record %s -o NEW.h5)",
                 path, name, path);
    }
  }
  if (missing) return -1;
  o->snap_step = H5Dopen2(f, "snapshots/step", H5P_DEFAULT);
  o->snap_time = H5Dopen2(f, "snapshots/time", H5P_DEFAULT);
  o->snap_pos = H5Dopen2(f, "snapshots/position", H5P_DEFAULT);
  o->snap_vel = H5Dopen2(f, "snapshots/velocity", H5P_DEFAULT);
  o->snap_omega = H5Dopen2(f, "snapshots/angular_velocity", H5P_DEFAULT);
  const int bad = o->snap_step < 0 || o->snap_time < 0 || o->snap_pos < 0 || o->snap_vel < 0 ||
                  o->snap_omega < 0;
  if (bad) return h5fail(err, "opening its datasets (is it a tumble output?)", path);
  /* the rows past the checkpoint were written by the run that stopped; they are recomputed */
  int cut = 0;
  for (int k = 0; k < o->schema.n; k++)
    cut |= cut_rows(&o->field[k], (hsize_t)nsamples);
  cut |= cut_rows(&o->snap_step, (hsize_t)nsnaps) | cut_rows(&o->snap_time, (hsize_t)nsnaps);
  cut |= cut_rows(&o->snap_pos, (hsize_t)nsnaps) | cut_rows(&o->snap_vel, (hsize_t)nsnaps);
  cut |= cut_rows(&o->snap_omega, (hsize_t)nsnaps);
  if (cut) {
    tb_err_add(err, TB_EXIT_INPUT,
               "%s holds fewer samples or snapshots than the checkpoint (%ld, %ld): not the "
               "output of this checkpoint's run",
               path, nsamples, nsnaps);
    return -1;
  }
  o->nsamples = (hsize_t)nsamples;
  o->nsnaps = (hsize_t)nsnaps;
  o->snap_cap = (size_t)nsnaps + 64;
  o->snap_times = malloc(o->snap_cap * sizeof(double));
  if (!o->snap_times) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  if (nsnaps > 0 &&
      H5Dread(o->snap_time, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, o->snap_times) < 0)
    return h5fail(err, "reading the snapshot times", path);
  count_restart(f, f);
  write_writer(f);
  note_bits(f, path, nsamples);
  if (H5Fstart_swmr_write(f) < 0) return h5fail(err, "starting SWMR writing", path);
  return 0;
}

/* rows [0, n) of dataset name in src into dst (of the same inner shape) */
static int seed_rows(hid_t src, const char *name, hid_t dst, hsize_t n, hid_t mtype, size_t esize) {
  hid_t ts = H5Dget_space(dst);
  hsize_t tdims[TB_H5_MAX_RANK] = {0, 1, 1};
  const int rank = H5Sget_simple_extent_ndims(ts);
  if (rank >= 1 && rank <= TB_H5_MAX_RANK) H5Sget_simple_extent_dims(ts, tdims, NULL);
  H5Sclose(ts);
  if (rank < 1 || rank > TB_H5_MAX_RANK) return -1;
  size_t inner = 1;
  for (int r = 1; r < rank; r++)
    inner *= (size_t)tdims[r];
  void *buf = malloc((n ? n : 1) * inner * esize);
  int rc = buf && tb_h5_read_rows(src, name, 0, n, rank, tdims + 1, mtype, buf) == 0 ? 0 : -1;
  tdims[0] = n;
  if (!rc && (H5Dset_extent(dst, tdims) < 0 ||
              (n > 0 && H5Dwrite(dst, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)))
    rc = -1;
  free(buf);
  return rc;
}

int tb_output_seed(tb_output *o, const char *record, long nsamples, tb_err *err) {
  hid_t f = tb_h5_open_read(record, TB_H5_SWMR | TB_H5_PLAIN);
  if (f < 0) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot be opened as HDF5", record), -1;
  char name[96];
  int bad = 0;
  H5E_BEGIN_TRY {
    for (int k = 0; k < o->schema.n && !bad; k++) {
      const tb_field *fd = &o->schema.fields[k];
      tb_field_path(fd, name, sizeof name);
      if (H5Lexists(f, name, H5P_DEFAULT) <= 0 && fd->kind == TB_FIELD_F64) {
        /* a series that a later tumble added: NaN for the record's rows */
        const size_t w = (size_t)fd->width, m = (size_t)nsamples * w;
        double *nan = malloc((m ? m : 1) * sizeof *nan);
        for (size_t i = 0; nan && i < m; i++)
          nan[i] = NAN;
        hsize_t dims[2] = {(hsize_t)nsamples, (hsize_t)w};
        bad = !nan || H5Dset_extent(o->field[k], dims) < 0 ||
              (m &&
               H5Dwrite(o->field[k], H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, nan) < 0);
        free(nan);
        continue;
      }
      bad = seed_rows(f, name, o->field[k], (hsize_t)nsamples,
                      fd->kind == TB_FIELD_LONG ? H5T_NATIVE_LLONG
                      : fd->kind == TB_FIELD_SLICES_I32 ? H5T_NATIVE_INT32
                                                         : H5T_NATIVE_DOUBLE,
                      8);
    }
  }
  H5E_END_TRY;
  H5Fclose(f);
  if (bad)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: /%s is missing or holds fewer than the checkpoint's %ld samples: not "
                      "the record of this checkpoint's run",
                      record, name, nsamples),
           -1;
  o->nsamples = (hsize_t)nsamples;
  return 0;
}

int tb_output_append_sample(tb_output *o, const void *record, tb_err *err) {
  const char *base = record;
  int rc = 0;
  for (int k = 0; k < o->schema.n; k++) {
    const tb_field *fd = &o->schema.fields[k];
    const void *row = base + fd->offset;
    if (tb_field_per_slice(fd)) memcpy(&row, base + fd->offset, sizeof row); /* the pointer */
    rc |= tb_h5_append_row(o->field[k], o->nsamples, field_mtype(fd), row);
  }
  if (rc) return h5fail(err, "appending a sample", o->path);
  o->nsamples++;
  return 0;
}

/* The XDMF sidecars (docs/paraview.md), written for ParaView's default .xmf reader, Xdmf3ReaderS
 * (what OpenDataFile and File > Open pick):
 * - OUTPUT.xmf holds the grains alone, one temporal collection (a grid beside it is dropped by that
 *   reader; the drum outline is OUTPUT.drum.xmf): the reader gives one unstructured grid of N
 *   points, all arrays on all of them, and a Glyph, Threshold or colour map applies to it as it is;
 * - each snapshot's rows of /snapshots/position, velocity and angular_velocity are selected in the
 *   heavy-data path itself, "FILE:/DATASET|START:STRIDE:COUNT:DATASPACE" (the XDMF 3 form). An
 *   XDMF 2 HyperSlab DataItem, written before, reaches that reader as an array of no number type
 *   ("Skipping unrecognized array type [None]"): no geometry, no vectors, 0 points. The legacy
 *   XDMFReader (XDMF 2) does not read this form;
 * - the Polyvertex has its connectivity, /snapshots/id (= row index): one vertex cell per grain,
 *   without which the points are read but nothing is drawn;
 * - OUTPUT.drum.xmf: the outline (two end circles, four generators), static, radius 0 at its
 *   points (a Glyph by radius over it draws nothing). */
static void write_drum_xdmf(const tb_output *o) {
  char path[1100], tmp[1110];
  snprintf(path, sizeof path, "%s", o->xmf_path);
  const size_t len = strlen(path);
  if (len >= 4 && strcmp(path + len - 4, ".xmf") == 0) path[len - 4] = '\0';
  strncat(path, ".drum.xmf", sizeof path - strlen(path) - 1);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return;
  enum { NC = 64 }; /* points per end circle */
  double xyz[3 * 2 * NC];
  unsigned seg[2 * (2 * NC + 4)];
  const size_t ns = tb_drum_outline(&o->drum, NC, xyz, seg);
  fprintf(f,
          "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
          "  <Grid Name=\"drum\" GridType=\"Uniform\">\n"
          "   <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"%d\">\n"
          "    <DataItem Dimensions=\"%d 2\" NumberType=\"Int\" Format=\"XML\">\n",
          (int)ns, (int)ns);
  for (size_t k = 0; k < ns; k++)
    fprintf(f, "%u %u%c", seg[2 * k], seg[2 * k + 1], k % 8 == 7 || k + 1 == ns ? '\n' : ' ');
  fprintf(
      f,
      "    </DataItem>\n   </Topology>\n   <Geometry GeometryType=\"XYZ\">\n"
      "    <DataItem Dimensions=\"%d 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">\n",
      2 * NC);
  for (int k = 0; k < 2 * NC; k++)
    fprintf(f, "%.6g %.6g %.6g\n", xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
  fprintf(f,
          "    </DataItem>\n   </Geometry>\n"
          "   <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          "    <DataItem Dimensions=\"%d\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">\n",
          2 * NC);
  for (int k = 0; k < 2 * NC; k++)
    fprintf(f, "%s", k % 32 == 31 ? "0\n" : "0 ");
  fprintf(f, "    </DataItem>\n   </Attribute>\n  </Grid>\n </Domain>\n</Xdmf>\n");
  if (fclose(f) == 0) rename(tmp, path);
}

static void write_xdmf(const tb_output *o) {
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", o->xmf_path);
  FILE *f = fopen(tmp, "w");
  if (!f) return;
  const char *h5 = strrchr(o->path, '/');
  h5 = h5 ? h5 + 1 : o->path;
  const size_t n = o->n;
  const unsigned long long nf = (unsigned long long)o->nsnaps;
  fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
             "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (hsize_t k = 0; k < o->nsnaps; k++) {
    fprintf(f,
            "   <Grid Name=\"snapshot %llu\" GridType=\"Uniform\">\n"
            "    <Time Value=\"%.9g\"/>\n"
            "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
            "NodesPerElement=\"1\">\n"
            "     <DataItem Dimensions=\"%zu\" NumberType=\"UInt\" Precision=\"4\" "
            "Format=\"HDF\">%s:/snapshots/id</DataItem>\n    </Topology>\n",
            (unsigned long long)k, o->snap_times[k], n, n, h5);
    static const char *VEC[3] = {"position", "velocity", "angular_velocity"};
    for (int v = 0; v < 3; v++) {
      if (v == 0)
        fprintf(f, "    <Geometry GeometryType=\"XYZ\">\n");
      else
        fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"Vector\" Center=\"Node\">\n",
                VEC[v]);
      fprintf(f,
              "     <DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" "
              "Format=\"HDF\">%s:/snapshots/%s|%llu 0 0:1 1 1:1 %zu 3:%llu %zu 3</DataItem>\n",
              n, h5, VEC[v], (unsigned long long)k, n, nf, n);
      fprintf(f, v == 0 ? "    </Geometry>\n" : "    </Attribute>\n");
    }
    static const char *SCAL[3][3] = {
        {"radius", "Float", "8"}, {"species", "UChar", "1"}, {"id", "UInt", "4"}};
    for (int v = 0; v < 3; v++)
      fprintf(f,
              "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
              "     <DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"%s\" "
              "Format=\"HDF\">%s:/snapshots/%s</DataItem>\n    </Attribute>\n",
              SCAL[v][0], n, SCAL[v][1], SCAL[v][2], h5, SCAL[v][0]);
    fprintf(f, "   </Grid>\n");
  }
  fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
  if (fclose(f) == 0) rename(tmp, o->xmf_path);
  write_drum_xdmf(o);
}

int tb_output_append_snapshot(tb_output *o, const double *const v9[9], long step, double time,
                              tb_err *err) {
  const size_t n = o->n;
  int rc = 0;
  const long long st = step;
  rc |= tb_h5_append_row(o->snap_step, o->nsnaps, H5T_NATIVE_LLONG, &st);
  rc |= tb_h5_append_row(o->snap_time, o->nsnaps, H5T_NATIVE_DOUBLE, &time);
  const double *const F[3][3] = {{v9[0], v9[1], v9[2]}, {v9[3], v9[4], v9[5]}, {v9[6], v9[7], v9[8]}};
  const hid_t D[3] = {o->snap_pos, o->snap_vel, o->snap_omega};
  for (int v = 0; v < 3; v++) {
    for (size_t i = 0; i < n; i++)
      o->buf[3 * i] = F[v][0][i], o->buf[3 * i + 1] = F[v][1][i], o->buf[3 * i + 2] = F[v][2][i];
    rc |= tb_h5_append_row(D[v], o->nsnaps, H5T_NATIVE_DOUBLE, o->buf);
  }
  if (rc) return h5fail(err, "appending a snapshot", o->path);
  if ((size_t)o->nsnaps + 1 > o->snap_cap) {
    size_t cap = 2 * o->snap_cap + 16;
    double *t = realloc(o->snap_times, cap * sizeof(double));
    if (!t) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
    o->snap_times = t, o->snap_cap = cap;
  }
  o->snap_times[o->nsnaps++] = time;
  write_xdmf(o);
  return 0;
}

int tb_output_flush(tb_output *o, tb_err *err) {
  if (H5Fflush(o->file, H5F_SCOPE_LOCAL) < 0) return h5fail(err, "flushing", o->path);
  return 0;
}

int tb_output_close(tb_output *o, tb_err *err) {
  if (o->file < 0) { /* never opened, or a failed open: only the scratch to free */
    free(o->buf), free(o->snap_times), free(o->field);
    o->buf = o->snap_times = NULL;
    o->field = NULL;
    return 0;
  }
  for (int k = 0; k < o->schema.n; k++)
    if (o->field[k] >= 0) H5Dclose(o->field[k]);
  H5Dclose(o->snap_step), H5Dclose(o->snap_time);
  H5Dclose(o->snap_pos), H5Dclose(o->snap_vel), H5Dclose(o->snap_omega);
  write_xdmf(o);
  herr_t rc = H5Fclose(o->file);
  o->file = -1;
  free(o->buf), free(o->snap_times), free(o->field);
  o->buf = o->snap_times = NULL;
  o->field = NULL;
  if (rc < 0) return h5fail(err, "closing", o->path);
  return 0;
}


/* Checkpoints: the complete dynamic state in one HDF5 file (see checkpoint.h). Bit-identical restart
 * needs the same grain order, the same neighbour list and the forces of the last evaluation (the
 * first half-kick uses them): every grain array is saved in its current order, with xb, yb, zb
 * (positions at the last list build), and on reading the list is rebuilt from those positions:
 * sorting grains that are already sorted by that key is the identity (stable counting sort), so the
 * list is the one the uninterrupted run holds. Forces are not recomputed. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/io/checkpoint.h"

#include "tumble/engine/neighbor.h"
#include "tumble/io/h5.h"
#include "tumble/sys/consts.h"

#include <fcntl.h>
#include <hdf5.h>
#include <libgen.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TB_STATE_FORMAT "tumble-state"
/* 1: the first format; 2: adds "checksum" (state_checksum below); 3: adds the group "history"
 * when the tangential spring is on (its wall displacements per grain, and the displacement of
 * every contact by the ids of its two grains, with a checksum of its own). This tumble writes 3
 * and reads 1 to 3; any other version is refused, naming them. */
#define TB_STATE_VERSION     3
#define TB_STATE_VERSION_MIN 1

/* FNV-1a over 64-bit values (so the same on any byte order): the checksums of a state and of its
 * contact history. */
#define FNV_BASIS 14695981039346656037ull
static inline uint64_t fnv(uint64_t h, uint64_t v) {
  return (h ^ v) * 1099511628211ull;
}
/* a double by its bits */
static inline uint64_t fnv_d(uint64_t h, double v) {
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  return fnv(h, u);
}

/* 64-bit checksum of the grain count, the step and every grain array in the order written, then
 * the stored profile's characters: a damaged checkpoint is refused instead of being read as
 * garbage. */
static uint64_t state_checksum(const tb_grains *g, long long step, const char *profile) {
  uint64_t h = fnv(fnv(FNV_BASIS, (uint64_t)g->n), (uint64_t)step);
#define HASH(name)                                                                                 \
  for (size_t i = 0; i < g->n; i++)                                                                \
    h = fnv_d(h, g->name[i]);
#define HASH_F(name, col)                                                                          \
  for (size_t i = 0; i < g->n; i++)                                                                \
    h = fnv_d(h, tb_grains_force(g, i)[col]);
  TB_GRAINS_STATE_FIELDS(HASH, HASH_F)
#undef HASH_F
#undef HASH
  for (size_t i = 0; i < g->n; i++)
    h = fnv(h, ((uint64_t)g->id[i] << 8) | g->species[i]);
  /* and the stored profile, which sets the physics of a restart */
  for (const char *c = profile ? profile : ""; *c; c++)
    h = fnv(h, (uint64_t)(unsigned char)*c);
  return h;
}

/* every array of a state is one-dimensional */
static int put_array(hid_t g, const char *name, hid_t ftype, hid_t mtype, size_t n, const void *d) {
  const hsize_t dims = (hsize_t)n;
  return tb_h5_put_array(g, name, ftype, mtype, 1, &dims, d, NULL);
}

static int fsync_path(const char *path, int dir) {
  int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return -1;
  int rc = fsync(fd);
  close(fd);
  return rc;
}

/* The history group's checksum: its wall arrays, the pair count, the ids, the displacements. */
static uint64_t history_checksum(const tb_grains *g, const uint32_t *pid, const double *xi,
                                 size_t m) {
  uint64_t h = FNV_BASIS;
#define HASH(name)                                                                                 \
  for (size_t i = 0; i < g->n; i++)                                                                \
    h = fnv_d(h, g->name[i]);
  TB_GRAINS_HISTORY_FIELDS(HASH)
#undef HASH
  h = fnv(h, (uint64_t)m);
  for (size_t k = 0; k < 2 * m; k++)
    h = fnv(h, pid[k]);
  for (size_t k = 0; k < 3 * m; k++)
    h = fnv_d(h, xi[k]);
  return h;
}

/* The contacts of the list with a spring displacement, as (id_i, id_j) and xi: they are found
 * again by id whatever list a restart builds. */
static size_t history_pairs(const tb_sim *s, uint32_t **pid, double **xi) {
  const tb_nlist *nl = &s->nl;
  size_t m = 0;
  for (size_t k = 0; k < nl->npairs; k++)
    m += nl->state[3 * k] != 0 || nl->state[3 * k + 1] != 0 || nl->state[3 * k + 2] != 0;
  *pid = malloc((2 * m + 1) * sizeof **pid);
  *xi = malloc((3 * m + 1) * sizeof **xi);
  if (!*pid || !*xi) return (size_t)-1;
  size_t q = 0;
  for (size_t k = 0; k < nl->npairs; k++) {
    const double *x = nl->state + 3 * k;
    if (x[0] == 0 && x[1] == 0 && x[2] == 0) continue;
    (*pid)[2 * q] = s->g.id[nl->i[k]], (*pid)[2 * q + 1] = s->g.id[nl->j[k]];
    memcpy(*xi + 3 * q, x, 3 * sizeof(double));
    q++;
  }
  return m;
}

static int write_history(hid_t f, const tb_sim *s) {
  uint32_t *pid = NULL;
  double *xi = NULL;
  const size_t m = history_pairs(s, &pid, &xi);
  int rc = m == (size_t)-1 ? -1 : 0;
  hid_t gh = rc ? -1 : H5Gcreate2(f, "history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (gh < 0) rc = -1;
  if (!rc) {
    const tb_grains *g = &s->g;
#define PUT(name) rc |= put_array(gh, #name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, g->n, g->name);
    TB_GRAINS_HISTORY_FIELDS(PUT)
#undef PUT
    rc |= put_array(gh, "pair_ids", H5T_STD_U32LE, H5T_NATIVE_UINT32, 2 * m, pid);
    rc |= put_array(gh, "pair_xi", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3 * m, xi);
    const long long mm = (long long)m;
    tb_h5_put_num(gh, "pairs", H5T_NATIVE_LLONG, 1, &mm);
    const unsigned long long sum = history_checksum(g, pid, xi, m);
    tb_h5_put_num(gh, "checksum", H5T_NATIVE_ULLONG, 1, &sum);
    H5Gclose(gh);
  }
  free(pid), free(xi);
  return rc;
}

/* The history group of f into g's wall arrays (if g has them) and *pid, *xi (m pairs), checked:
 * its checksum, finite values, ids below n. Returns 1 if f has no history group. */
static int read_history(hid_t f, const char *path, tb_grains *g, uint32_t **pid, double **xi,
                        size_t *m, tb_err *err) {
  *pid = NULL, *xi = NULL, *m = 0;
  if (H5Lexists(f, "history", H5P_DEFAULT) <= 0) return 1;
  hid_t gh = H5Gopen2(f, "history", H5P_DEFAULT);
  long long mm = -1;
  unsigned long long stored = 0;
  int rc = gh < 0 ? -1 : 0;
  if (!rc)
    rc |= tb_h5_attr_num(gh, "pairs", H5T_NATIVE_LLONG, &mm) |
          tb_h5_attr_num(gh, "checksum", H5T_NATIVE_ULLONG, &stored);
  const long long held = gh < 0 ? -1 : tb_h5_len(gh, "pair_xi");
  if (!rc && (mm < 0 || held != 3 * mm || mm > 64LL * (long long)g->n)) rc = -1;
  if (!rc) {
    *pid = malloc((2 * (size_t)mm + 1) * sizeof **pid);
    *xi = malloc((3 * (size_t)mm + 1) * sizeof **xi);
    rc = *pid && *xi ? 0 : -1;
  }
  tb_grains tmp;
  memset(&tmp, 0, sizeof tmp);
  tb_grains *h = g;
  if (!rc && !g->hcx) { /* a reader without wall arrays (tb_checkpoint_verify): its own */
    tmp.cap = g->n, tmp.n = g->n;
    rc = tb_grains_alloc_history(&tmp, err);
    h = &tmp;
  }
#define GET(name) rc |= rc ? -1 : tb_h5_read_array(gh, #name, H5T_NATIVE_DOUBLE, g->n, h->name);
  TB_GRAINS_HISTORY_FIELDS(GET)
#undef GET
  if (!rc) {
    rc |= tb_h5_read_array(gh, "pair_ids", H5T_NATIVE_UINT32, 2 * (size_t)mm, *pid);
    rc |= tb_h5_read_array(gh, "pair_xi", H5T_NATIVE_DOUBLE, 3 * (size_t)mm, *xi);
  }
  if (gh >= 0) H5Gclose(gh);
  const char *bad = rc ? "incomplete" : NULL;
  if (!bad) {
    h->n = g->n;
    if (history_checksum(h, *pid, *xi, (size_t)mm) != stored)
      bad = "its checksum does not match its contents";
    for (size_t k = 0; !bad && k < 2 * (size_t)mm; k++)
      if ((*pid)[k] >= g->n) bad = "a contact with an id beyond the grain count";
    for (size_t k = 0; !bad && k < 3 * (size_t)mm; k++)
      if (!isfinite((*xi)[k])) bad = "a non-finite spring displacement";
#define FIN(name)                                                                                  \
  for (size_t i = 0; !bad && i < g->n; i++)                                                        \
    if (!isfinite(h->name[i])) bad = "a non-finite wall history (" #name ")";
    TB_GRAINS_HISTORY_FIELDS(FIN)
#undef FIN
  }
  if (h == &tmp) tb_grains_free(&tmp);
  if (bad) {
    free(*pid), free(*xi);
    *pid = NULL, *xi = NULL;
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: damaged state: its contact history has %s; refusing to continue from it",
                      path, bad),
           -1;
  }
  *m = (size_t)mm;
  return 0;
}

int tb_checkpoint_write_run(const tb_sim *s, const tb_checkpoint_run *run, const char *path, tb_err *err) {
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: cannot create the checkpoint", tmp);
    return -1;
  }
  const tb_grains *g = &s->g;
  const long long n = (long long)g->n, step = s->step, builds = s->nl.builds;
  const long long contacts = (long long)s->contacts;
  const int version = TB_STATE_VERSION;
  tb_h5_put_str(f, "format", TB_STATE_FORMAT);
  tb_h5_put_num(f, "format_version", H5T_NATIVE_INT, 1, &version);
  tb_h5_put_str(f, "code", "tumble " TUMBLE_VERSION);
  tb_h5_put_num(f, "grains", H5T_NATIVE_LLONG, 1, &n);
  tb_h5_put_num(f, "step", H5T_NATIVE_LLONG, 1, &step);
  tb_h5_put_num(f, "neighbor_builds", H5T_NATIVE_LLONG, 1, &builds);
  tb_h5_put_num(f, "dt", H5T_NATIVE_DOUBLE, 1, &s->dt);
  tb_h5_put_num(f, "time", H5T_NATIVE_DOUBLE, 1, &(double){tb_sim_time(s)});
  tb_h5_put_num(f, "max_overlap_ratio", H5T_NATIVE_DOUBLE, 1, &s->max_overlap_ratio);
  tb_h5_put_num(f, "run_max_overlap", H5T_NATIVE_DOUBLE, 1, &s->run_max_overlap);
  tb_h5_put_num(f, "max_overlap_id", H5T_NATIVE_UINT32, 2, s->max_overlap_id);
  tb_h5_put_num(f, "contacts", H5T_NATIVE_LLONG, 1, &contacts);
  tb_h5_put_num(f, "timer", H5T_NATIVE_DOUBLE, TB_NTIMERS, s->timer);
  /* the fully resolved profile: a restart needs only this file */
  char *text = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&text, &len);
  if (mem) {
    tb_params_write(&s->p, mem);
    fclose(mem);
  }
  tb_h5_put_str(f, "profile", text ? text : "");
  const unsigned long long sum = state_checksum(g, step, text);
  free(text);
  tb_h5_put_num(f, "checksum", H5T_NATIVE_ULLONG, 1, &sum);
  hid_t gg = H5Gcreate2(f, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = 0;
  double *column = malloc((g->n ? g->n : 1) * sizeof *column); /* a force record's column */
  rc |= column == NULL;
#define PUT(name) rc |= put_array(gg, #name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, g->n, g->name);
#define PUT_F(name, col)                                                                           \
  if (column) {                                                                                    \
    for (size_t i = 0; i < g->n; i++)                                                              \
      column[i] = tb_grains_force(g, i)[col];                                                      \
    rc |= put_array(gg, #name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, g->n, column);                   \
  }
  TB_GRAINS_STATE_FIELDS(PUT, PUT_F)
#undef PUT_F
#undef PUT
  free(column);
  rc |= put_array(gg, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, g->n, g->id);
  rc |= put_array(gg, "species", H5T_STD_U8LE, H5T_NATIVE_UINT8, g->n, g->species);
  H5Gclose(gg);
  if (s->model.history) rc |= write_history(f, s);
  if (run) {
    hid_t gr = H5Gcreate2(f, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const long long v[5] = {run->total_steps, run->samples, run->snapshots, run->next_sample,
                            run->next_snapshot};
    tb_h5_put_num(gr, "total_steps", H5T_NATIVE_LLONG, 1, &v[0]);
    tb_h5_put_num(gr, "samples", H5T_NATIVE_LLONG, 1, &v[1]);
    tb_h5_put_num(gr, "snapshots", H5T_NATIVE_LLONG, 1, &v[2]);
    tb_h5_put_num(gr, "next_sample", H5T_NATIVE_LLONG, 1, &v[3]);
    tb_h5_put_num(gr, "next_snapshot", H5T_NATIVE_LLONG, 1, &v[4]);
    tb_h5_put_num(gr, "analysis", H5T_NATIVE_INT, 1, &run->analysis);
    tb_h5_put_str(gr, "output", run->output);
    H5Gclose(gr);
  }
  if (H5Fclose(f) < 0) rc = -1;
  /* durable before it takes the final name: a crash leaves the old checkpoint or the new one */
  if (rc || fsync_path(tmp, 0) || rename(tmp, path)) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: cannot write the checkpoint", path);
    unlink(tmp);
    return -1;
  }
  char dir[1100];
  snprintf(dir, sizeof dir, "%s", path);
  fsync_path(dirname(dir), 1);
  return 0;
}

int tb_checkpoint_write(const tb_sim *s, const char *path, tb_err *err) {
  return tb_checkpoint_write_run(s, NULL, path, err);
}

static hid_t open_state(const char *path, tb_err *err) {
  hid_t f = tb_h5_open_read(path, TB_H5_PLAIN);
  if (f < 0) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: cannot open (not an HDF5 file?)", path);
    return -1;
  }
  char *fmt = tb_h5_attr_str(f, "format");
  const int ok = fmt && strcmp(fmt, TB_STATE_FORMAT) == 0;
  free(fmt);
  if (!ok) {
    H5Fclose(f);
    tb_err_add(err, TB_EXIT_INPUT, "%s: not a tumble state file (no format = \"%s\")", path,
               TB_STATE_FORMAT);
    return -1;
  }
  int version = -1;
  if (tb_h5_attr_num(f, "format_version", H5T_NATIVE_INT, &version) ||
      version < TB_STATE_VERSION_MIN || version > TB_STATE_VERSION) {
    char *code = tb_h5_attr_str(f, "code");
    H5Fclose(f);
    if (version < 0)
      tb_err_add(err, TB_EXIT_INPUT, "%s: a tumble state without a format version (damaged?)",
                 path);
    else
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: checkpoint format version %d (written by %s); this tumble (%s) reads "
                 "versions %d to %d: continue it with the tumble that wrote it",
                 path, version, code ? code : "an unknown tumble", "tumble " TUMBLE_VERSION,
                 TB_STATE_VERSION_MIN, TB_STATE_VERSION);
    free(code);
    return -1;
  }
  return f;
}

/* Values a state can hold: ids a permutation of 0..n-1, known species, finite arrays, positive
 * radii and masses, every centre inside the drum (d; NULL skips it), a step and a build count
 * >= 0. */
static int validate_state(const tb_grains *g, const tb_drum *d, const char *path, long long step,
                          long long builds, tb_err *err) {
  const size_t n = g->n;
  /* where the grains were at the last list build: inside, within a skin of 1 % of the radius */
  const tb_drum wide = d ? (tb_drum){.R = 1.01 * d->R, .hl = d->hl + 0.01 * d->R} : (tb_drum){0};
  if (step < 0 || builds < 0)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: damaged state: step %lld, %lld list builds", path,
                      step, builds),
           -1;
  unsigned char *seen = calloc(n ? n : 1, 1);
  if (!seen) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  int rc = 0;
  for (size_t i = 0; i < n && !rc; i++) {
    const char *bad = NULL;
    if (g->id[i] >= n)
      bad = "an id beyond the grain count";
    else if (seen[g->id[i]]++)
      bad = "an id that another grain has too";
    else if (g->species[i] >= TB_NSPECIES)
      bad = "an unknown species";
#define FIN(name) else if (!isfinite(g->name[i])) bad = "a non-finite " #name;
#define FIN_F(name, col) else if (!isfinite(tb_grains_force(g, i)[col])) bad = "a non-finite " #name;
    TB_GRAINS_STATE_FIELDS(FIN, FIN_F)
#undef FIN_F
#undef FIN
    else if (!(g->rad[i] > 0 && g->inv_mass[i] > 0 && g->inv_inertia[i] > 0)) bad =
        "a radius, mass or inertia that is not positive";
    else if (d && !tb_drum_inside(d, g->x[i], g->y[i] * g->y[i] + g->z[i] * g->z[i])) bad =
        "its centre outside the drum";
    /* where it was at the last list build: inside too, within a skin (the list is rebuilt from
     * these; found by tests/fuzz/fuzz_state) */
    else if (d && !tb_drum_inside(&wide, g->xb[i], g->yb[i] * g->yb[i] + g->zb[i] * g->zb[i]))
      bad =
        "its position at the last list build outside the drum";
    if (bad) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: damaged state: grain %zu (id %u) has %s; refusing to continue from it", path,
                 i, g->id[i], bad);
      rc = -1;
    }
  }
  free(seen);
  return rc;
}

/* The step, the build count and every grain array of g (g->n grains) from f; for format 2 also
 * the checksum, verified. */
static int load_grains(hid_t f, const char *path, tb_grains *g, long long *step, long long *builds,
                       tb_err *err) {
  int rc = tb_h5_attr_num(f, "step", H5T_NATIVE_LLONG, step) |
           tb_h5_attr_num(f, "neighbor_builds", H5T_NATIVE_LLONG, builds);
  hid_t gg = H5Gopen2(f, "grains", H5P_DEFAULT);
  if (gg < 0) rc = -1;
  double *column = malloc((g->n ? g->n : 1) * sizeof *column); /* a force record's column */
  if (!column) rc = -1;
#define GET(name) rc |= gg < 0 ? -1 : tb_h5_read_array(gg, #name, H5T_NATIVE_DOUBLE, g->n, g->name);
#define GET_F(name, col)                                                                           \
  if (gg >= 0 && column && tb_h5_read_array(gg, #name, H5T_NATIVE_DOUBLE, g->n, column) == 0)      \
    for (size_t i = 0; i < g->n; i++)                                                              \
      tb_grains_force(g, i)[col] = column[i];                                                      \
  else                                                                                             \
    rc = -1;
  TB_GRAINS_STATE_FIELDS(GET, GET_F)
#undef GET_F
#undef GET
  free(column);
  if (gg >= 0) {
    rc |= tb_h5_read_array(gg, "id", H5T_NATIVE_UINT32, g->n, g->id);
    rc |= tb_h5_read_array(gg, "species", H5T_NATIVE_UINT8, g->n, g->species);
    H5Gclose(gg);
  }
  if (rc) return tb_err_add(err, TB_EXIT_INPUT, "%s: incomplete or damaged state", path), -1;
  int version = 1;
  unsigned long long stored = 0;
  tb_h5_attr_num(f, "format_version", H5T_NATIVE_INT, &version);
  if (version >= 2) {
    const int have_sum = tb_h5_attr_num(f, "checksum", H5T_NATIVE_ULLONG, &stored) == 0;
    char *profile = tb_h5_attr_str(f, "profile");
    const unsigned long long sum = state_checksum(g, *step, profile);
    free(profile);
    if (!have_sum || sum != stored)
      return tb_err_add(err, TB_EXIT_INPUT,
                        "%s: damaged state: %s (stored %016llx, computed %016llx); refusing to "
                        "continue from it",
                        path, have_sum ? "its checksum does not match its contents" : "no checksum",
                        stored, sum),
             -1;
  }
  return 0;
}

/* The header's grain count (and dt, 0 if absent), checked against the arrays before anything is
 * allocated: a header may claim any count (found by tests/fuzz/fuzz_state). */
static int read_head(hid_t f, const char *path, long long *n, double *dt, tb_err *err) {
  *n = -1, *dt = 0;
  tb_h5_attr_num(f, "grains", H5T_NATIVE_LLONG, n);
  tb_h5_attr_num(f, "dt", H5T_NATIVE_DOUBLE, dt);
  const long long held = tb_h5_len(f, "grains/x");
  if (*n < 1 || *n > (long long)UINT32_MAX || held != *n)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: damaged state: its header says %lld grains, its arrays hold %lld", path,
                      *n, held),
           -1;
  return 0;
}

/* The one reader of a state's grains (see tb_checkpoint): every grain array of g (g->n grains: the
 * header's count) with the checksum, the contact history (into g's wall arrays where it has them)
 * and the attributes of a run, into st (st->g is not touched). The values are checked after,
 * by validate_state. */
static int read_grains(hid_t f, const char *path, tb_grains *g, tb_checkpoint *st, tb_err *err) {
  if (load_grains(f, path, g, &st->step, &st->builds, err)) return -1;
  const int h = read_history(f, path, g, &st->pair_ids, &st->pair_xi, &st->npairs, err);
  if (h < 0) return -1;
  st->history = h == 0;
  st->have_run_attrs =
      !(tb_h5_attr_num(f, "max_overlap_ratio", H5T_NATIVE_DOUBLE, &st->max_overlap_ratio) |
        tb_h5_attr_num(f, "run_max_overlap", H5T_NATIVE_DOUBLE, &st->run_max_overlap) |
        tb_h5_attr_num(f, "max_overlap_id", H5T_NATIVE_UINT32, st->max_overlap_id) |
        tb_h5_attr_num(f, "contacts", H5T_NATIVE_LLONG, &st->contacts) |
        tb_h5_attr_num(f, "timer", H5T_NATIVE_DOUBLE, st->timer));
  return 0;
}

void tb_checkpoint_free(tb_checkpoint *st) {
  tb_grains_free(&st->g);
  free(st->pair_ids), free(st->pair_xi);
  memset(st, 0, sizeof *st);
}

int tb_checkpoint_load(tb_checkpoint *st, const char *path, tb_err *err) {
  memset(st, 0, sizeof *st);
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  long long n;
  int rc = read_head(f, path, &n, &st->dt, err);
  if (!rc) rc = tb_grains_alloc(&st->g, (size_t)n, err);
  /* the wall arrays too where the file has them, so that a restart finds them here */
  if (!rc && H5Lexists(f, "history", H5P_DEFAULT) > 0) rc = tb_grains_alloc_history(&st->g, err);
  if (!rc) {
    st->g.n = (size_t)n;
    rc = read_grains(f, path, &st->g, st, err);
  }
  H5Fclose(f);
  if (!rc) rc = validate_state(&st->g, NULL, path, st->step, st->builds, err);
  if (rc) tb_checkpoint_free(st);
  return rc ? -1 : 0;
}

int tb_checkpoint_verify(const char *path, tb_err *err) {
  tb_checkpoint st;
  const int rc = tb_checkpoint_load(&st, path, err);
  tb_checkpoint_free(&st);
  return rc;
}

int tb_checkpoint_read_params(const char *path, tb_profile *prof, tb_err *err) {
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  char *text = tb_h5_attr_str(f, "profile");
  char *code = tb_h5_attr_str(f, "code");
  H5Fclose(f);
  tb_params_defaults(prof);
  snprintf(prof->path, sizeof prof->path, "%s", path);
  if (!text) {
    free(code);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: holds no profile", path), -1;
  }
  /* the stored profile must still be a valid one: each key (tb_params_set) and across keys */
  int rc = tb_checkpoint_params_from_text(prof, text, err);
  if (!rc) rc = tb_params_validate(prof, err);
  if (rc)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: the profile stored in this checkpoint (written by %s) does not validate with "
               "this tumble (%s): the lines above say what differs",
               path, code ? code : "an unknown tumble", "tumble " TUMBLE_VERSION);
  free(text);
  free(code);
  return rc;
}

int tb_checkpoint_params_from_text(tb_profile *prof, char *text, tb_err *err) {
  /* lines of tb_params_write: "[section]" or "key = value   ; unit, help" */
  char section[64] = "";
  int before = err->count;
  char *save = NULL;
  for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    if (line[0] == '[') {
      char *e = strchr(line, ']');
      if (e) *e = '\0';
      snprintf(section, sizeof section, "%s", line + 1);
      continue;
    }
    char key[64], value[128], set[300];
    if (sscanf(line, "%63s = %127s", key, value) != 2) continue;
    snprintf(set, sizeof set, "%s.%s=%s", section, key, value);
    tb_params_set(prof, set, err);
  }
  return err->count > before ? -1 : 0;
}

int tb_checkpoint_read_run(const char *path, tb_checkpoint_run *run, tb_err *err) {
  memset(run, 0, sizeof *run);
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  int rc = -1;
  if (H5Lexists(f, "run", H5P_DEFAULT) > 0) {
    hid_t gr = H5Gopen2(f, "run", H5P_DEFAULT);
    long long v[5];
    rc = tb_h5_attr_num(gr, "total_steps", H5T_NATIVE_LLONG, &v[0]) |
         tb_h5_attr_num(gr, "samples", H5T_NATIVE_LLONG, &v[1]) |
         tb_h5_attr_num(gr, "snapshots", H5T_NATIVE_LLONG, &v[2]) |
         tb_h5_attr_num(gr, "next_sample", H5T_NATIVE_LLONG, &v[3]) |
         tb_h5_attr_num(gr, "next_snapshot", H5T_NATIVE_LLONG, &v[4]) |
         tb_h5_attr_num(gr, "analysis", H5T_NATIVE_INT, &run->analysis);
    run->total_steps = (long)v[0], run->samples = (long)v[1], run->snapshots = (long)v[2];
    run->next_sample = (long)v[3], run->next_snapshot = (long)v[4];
    char *o = tb_h5_attr_str(gr, "output");
    if (o)
      snprintf(run->output, sizeof run->output, "%s", o);
    else
      rc = -1;
    free(o);
    H5Gclose(gr);
  }
  H5Fclose(f);
  if (rc)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: holds no run position (written by tb_checkpoint_write, "
               "not by tumble run)",
               path);
  return rc ? -1 : 0;
}

/* Each stored contact's displacement into the rebuilt list, found by its grains' ids (in either
 * order: the vector changes sign with it). */
static int restore_pairs(tb_sim *s, const uint32_t *pid, const double *xi, size_t m,
                         const char *path, tb_err *err) {
  tb_nlist *nl = &s->nl;
  const size_t n = s->g.n;
  uint32_t *at = malloc((n + 1) * sizeof *at); /* index of each id */
  if (!at) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  for (size_t i = 0; i < n; i++)
    at[s->g.id[i]] = (uint32_t)i;
  memset(nl->state, 0, nl->npairs * 3 * sizeof(double));
  int rc = 0;
  for (size_t q = 0; q < m && !rc; q++) {
    int swapped = 0;
    const long k = tb_nlist_find(nl, 0, at[pid[2 * q]], at[pid[2 * q + 1]], &swapped);
    const double sign = swapped ? -1.0 : 1.0;
    if (k < 0) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: damaged state: a contact between grains %u and %u is not a neighbour "
                 "pair of the restored positions",
                 path, pid[2 * q], pid[2 * q + 1]);
      rc = -1;
      break;
    }
    for (int c = 0; c < 3; c++)
      nl->state[3 * (size_t)k + c] = sign * xi[3 * q + c];
  }
  free(at);
  return rc ? -1 : 0;
}

/* s continued from st (its grains already in s->g, in the saved order): the attributes of the
 * run, the values inside s's drum, the list of the last build, the contacts' displacements. */
static int continue_from(tb_sim *s, const tb_checkpoint *st, const char *path, tb_err *err) {
  tb_grains *g = &s->g;
  if (!st->have_run_attrs)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: incomplete or damaged state", path), -1;
  if (!st->history && s->model.history) /* cannot happen with the profile stored beside it */
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: holds no contact history, but its profile has the tangential spring",
                      path),
           -1;
  if (validate_state(g, &s->drum, path, st->step, st->builds, err)) return -1;
  s->max_overlap_ratio = st->max_overlap_ratio;
  s->run_max_overlap = st->run_max_overlap;
  s->max_overlap_id[0] = st->max_overlap_id[0], s->max_overlap_id[1] = st->max_overlap_id[1];
  memcpy(s->timer, st->timer, sizeof s->timer);
  s->step = (long)st->step;
  s->contacts = (size_t)st->contacts;
  /* the list of the last build: from the positions then (xb), in the saved order */
  const size_t nn = g->n;
  double *cur = malloc(3 * nn * sizeof(double));
  if (!cur) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  memcpy(cur, g->x, nn * sizeof(double));
  memcpy(cur + nn, g->y, nn * sizeof(double));
  memcpy(cur + 2 * nn, g->z, nn * sizeof(double));
  memcpy(g->x, g->xb, nn * sizeof(double));
  memcpy(g->y, g->yb, nn * sizeof(double));
  memcpy(g->z, g->zb, nn * sizeof(double));
  s->nl.builds = (long)st->builds - 1;
  if (tb_nlist_build(&s->nl, &s->cells, g, s->step, err) ||
      (s->model.history && restore_pairs(s, st->pair_ids, st->pair_xi, st->npairs, path, err))) {
    free(cur);
    return -1;
  }
  size_t moved = 0;
  for (size_t k = 0; k < nn; k++) {
    const uint32_t o = s->cells.perm[k];
    moved += o != k;
    g->x[k] = cur[o], g->y[k] = cur[nn + o], g->z[k] = cur[2 * nn + o];
  }
  free(cur);
  if (moved) /* cannot happen with a stable sort; the run goes on, but not bit for bit */
    fprintf(stderr,
            "tb_checkpoint_read: warning: %zu grains reordered on restore: the continued run "
            "will not be bit-identical\n",
            moved);
  return 0;
}

/* a state of this simulation: the same grain count and dt */
static int same_sim(const tb_sim *s, long long n, double dt, const char *path, tb_err *err) {
  if (n == (long long)s->g.n && dt == s->dt) return 0;
  return tb_err_add(err, TB_EXIT_INPUT,
                    "%s: holds %lld grains at dt = %.17g s; this simulation has %zu "
                    "at dt = %.17g s (another profile?)",
                    path, n, dt, s->g.n, s->dt),
         -1;
}

int tb_checkpoint_apply(tb_sim *s, const tb_checkpoint *st, const char *path, tb_err *err) {
  if (same_sim(s, (long long)st->g.n, st->dt, path, err)) return -1;
  tb_grains_copy(&s->g, &st->g); /* the wall arrays where both have them */
  return continue_from(s, st, path, err);
}

int tb_checkpoint_read(tb_sim *s, const char *path, tb_err *err) {
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  long long n;
  tb_checkpoint st; /* all but st.g: the grains go straight into s's */
  memset(&st, 0, sizeof st);
  int rc = read_head(f, path, &n, &st.dt, err) || same_sim(s, n, st.dt, path, err) ||
                   read_grains(f, path, &s->g, &st, err)
               ? -1
               : 0;
  H5Fclose(f);
  if (!rc) rc = continue_from(s, &st, path, err);
  tb_checkpoint_free(&st);
  return rc;
}

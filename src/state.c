/* Checkpoints: the complete dynamic state in one HDF5 file (see state.h). Bit-identical restart
 * needs the same grain order, the same neighbour list and the forces of the last evaluation (the
 * first half-kick uses them): every grain array is saved in its current order, with xb, yb, zb
 * (positions at the last list build), and on reading the list is rebuilt from those positions:
 * sorting grains that are already sorted by that key is the identity (stable counting sort), so the
 * list is the one the uninterrupted run holds. Forces are not recomputed. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/state.h"

#include "tumble/output.h"

#include <fcntl.h>
#include <hdf5.h>
#include <libgen.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef TUMBLE_VERSION
#define TUMBLE_VERSION "0.1.0"
#endif

#define TB_STATE_FORMAT  "tumble-state"
/* 1: the first format; 2: adds "checksum" (state_checksum below). This tumble writes 2 and reads
 * both; any other version is refused, naming the two. */
#define TB_STATE_VERSION     2
#define TB_STATE_VERSION_MIN 1

/* 64-bit checksum of the grain count, the step and every grain array in the order written
 * (FNV-1a over 64-bit values, so the same on any byte order), then the stored profile's
 * characters: a damaged checkpoint is refused instead of being read as garbage. */
static uint64_t state_checksum(const tb_grains *g, long long step, const char *profile) {
  const uint64_t prime = 1099511628211ull;
  uint64_t h = 14695981039346656037ull;
#define MIX(v)                                                                                     \
  do {                                                                                             \
    h ^= (v);                                                                                      \
    h *= prime;                                                                                    \
  } while (0)
  MIX((uint64_t)g->n);
  MIX((uint64_t)step);
#define HASH(name)                                                                                 \
  for (size_t i = 0; i < g->n; i++) {                                                              \
    uint64_t u;                                                                                    \
    memcpy(&u, &g->name[i], sizeof u);                                                             \
    MIX(u);                                                                                        \
  }
  TB_GRAINS_DOUBLE_FIELDS(HASH)
#undef HASH
  for (size_t i = 0; i < g->n; i++) MIX(((uint64_t)g->id[i] << 8) | g->species[i]);
  /* and the stored profile, which sets the physics of a restart */
  for (const char *c = profile ? profile : ""; *c; c++) MIX((uint64_t)(unsigned char)*c);
#undef MIX
  return h;
}

static void put_num(hid_t obj, const char *name, hid_t type, int len, const void *v) {
  hsize_t d = (hsize_t)len;
  hid_t sp = len == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &d, NULL);
  hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, v);
  H5Aclose(a), H5Sclose(sp);
}

static int put_array(hid_t g, const char *name, hid_t ftype, hid_t mtype, size_t n, const void *d) {
  hsize_t dims = (hsize_t)n;
  hid_t sp = H5Screate_simple(1, &dims, NULL);
  hid_t ds = H5Dcreate2(g, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = ds < 0 ? -1 : H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, d);
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(sp);
  return rc < 0 ? -1 : 0;
}

static int fsync_path(const char *path, int dir) {
  int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return -1;
  int rc = fsync(fd);
  close(fd);
  return rc;
}

int tb_state_write_run(const tb_sim *s, const tb_state_run *run, const char *path, tb_err *err) {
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
  tb_output_attr_str(f, "format", TB_STATE_FORMAT);
  put_num(f, "format_version", H5T_NATIVE_INT, 1, &version);
  tb_output_attr_str(f, "code", "tumble " TUMBLE_VERSION);
  put_num(f, "grains", H5T_NATIVE_LLONG, 1, &n);
  put_num(f, "step", H5T_NATIVE_LLONG, 1, &step);
  put_num(f, "neighbor_builds", H5T_NATIVE_LLONG, 1, &builds);
  put_num(f, "dt", H5T_NATIVE_DOUBLE, 1, &s->dt);
  put_num(f, "time", H5T_NATIVE_DOUBLE, 1, &(double){tb_sim_time(s)});
  put_num(f, "max_overlap_ratio", H5T_NATIVE_DOUBLE, 1, &s->max_overlap_ratio);
  put_num(f, "run_max_overlap", H5T_NATIVE_DOUBLE, 1, &s->run_max_overlap);
  put_num(f, "max_overlap_id", H5T_NATIVE_UINT32, 2, s->max_overlap_id);
  put_num(f, "contacts", H5T_NATIVE_LLONG, 1, &contacts);
  put_num(f, "timer", H5T_NATIVE_DOUBLE, TB_NTIMERS, s->timer);
  /* the fully resolved profile: a restart needs only this file */
  char *text = NULL;
  size_t len = 0;
  FILE *mem = open_memstream(&text, &len);
  if (mem) {
    tb_params_write(&s->p, mem);
    fclose(mem);
  }
  tb_output_attr_str(f, "profile", text ? text : "");
  const unsigned long long sum = state_checksum(g, step, text);
  free(text);
  put_num(f, "checksum", H5T_NATIVE_ULLONG, 1, &sum);
  hid_t gg = H5Gcreate2(f, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = 0;
#define PUT(name) rc |= put_array(gg, #name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, g->n, g->name);
  TB_GRAINS_DOUBLE_FIELDS(PUT)
#undef PUT
  rc |= put_array(gg, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, g->n, g->id);
  rc |= put_array(gg, "species", H5T_STD_U8LE, H5T_NATIVE_UINT8, g->n, g->species);
  H5Gclose(gg);
  if (run) {
    hid_t gr = H5Gcreate2(f, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const long long v[5] = {run->total_steps, run->samples, run->snapshots, run->next_sample,
                            run->next_snapshot};
    put_num(gr, "total_steps", H5T_NATIVE_LLONG, 1, &v[0]);
    put_num(gr, "samples", H5T_NATIVE_LLONG, 1, &v[1]);
    put_num(gr, "snapshots", H5T_NATIVE_LLONG, 1, &v[2]);
    put_num(gr, "next_sample", H5T_NATIVE_LLONG, 1, &v[3]);
    put_num(gr, "next_snapshot", H5T_NATIVE_LLONG, 1, &v[4]);
    put_num(gr, "analysis", H5T_NATIVE_INT, 1, &run->analysis);
    tb_output_attr_str(gr, "output", run->output);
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

int tb_state_write(const tb_sim *s, const char *path, tb_err *err) {
  return tb_state_write_run(s, NULL, path, err);
}

static hid_t open_state(const char *path, tb_err *err) {
  hid_t f;
  H5E_BEGIN_TRY {
    f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  H5E_END_TRY;
  if (f < 0) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: cannot open (not an HDF5 file?)", path);
    return -1;
  }
  char *fmt = tb_output_attr_get_str(f, "format");
  const int ok = fmt && strcmp(fmt, TB_STATE_FORMAT) == 0;
  free(fmt);
  if (!ok) {
    H5Fclose(f);
    tb_err_add(err, TB_EXIT_INPUT, "%s: not a tumble state file (no format = \"%s\")", path,
               TB_STATE_FORMAT);
    return -1;
  }
  int version = -1;
  if (tb_output_attr_get_num(f, "format_version", H5T_NATIVE_INT, &version) ||
      version < TB_STATE_VERSION_MIN || version > TB_STATE_VERSION) {
    char *code = tb_output_attr_get_str(f, "code");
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
 * radii and masses, every centre inside the drum (radius > 0; radius 0 skips it), a step and a
 * build count >= 0. */
static int validate_state(const tb_grains *g, double radius, double half_len, const char *path,
                          long long step, long long builds, tb_err *err) {
  const size_t n = g->n;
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
#define FIN(name)                                                                                  \
  else if (!isfinite(g->name[i])) bad = "a non-finite " #name;
    TB_GRAINS_DOUBLE_FIELDS(FIN)
#undef FIN
    else if (!(g->rad[i] > 0 && g->inv_mass[i] > 0 && g->inv_inertia[i] > 0))
      bad = "a radius, mass or inertia that is not positive";
    else if (radius > 0 && (hypot(g->y[i], g->z[i]) > radius || fabs(g->x[i]) > half_len))
      bad = "its centre outside the drum";
    /* where it was at the last list build: inside too, within a skin (the list is rebuilt from
     * these; found by tests/fuzz/fuzz_state) */
    else if (radius > 0 && (hypot(g->yb[i], g->zb[i]) > radius + 0.01 * radius ||
                            fabs(g->xb[i]) > half_len + 0.01 * radius))
      bad = "its position at the last list build outside the drum";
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
static int load_grains(hid_t f, const char *path, tb_grains *g, long long *step,
                       long long *builds, tb_err *err) {
  int rc = tb_output_attr_get_num(f, "step", H5T_NATIVE_LLONG, step) |
           tb_output_attr_get_num(f, "neighbor_builds", H5T_NATIVE_LLONG, builds);
  hid_t gg = H5Gopen2(f, "grains", H5P_DEFAULT);
  if (gg < 0) rc = -1;
#define GET(name)                                                                                  \
  rc |= gg < 0 ? -1 : tb_output_read_array(gg, #name, H5T_NATIVE_DOUBLE, g->n, g->name);
  TB_GRAINS_DOUBLE_FIELDS(GET)
#undef GET
  if (gg >= 0) {
    rc |= tb_output_read_array(gg, "id", H5T_NATIVE_UINT32, g->n, g->id);
    rc |= tb_output_read_array(gg, "species", H5T_NATIVE_UINT8, g->n, g->species);
    H5Gclose(gg);
  }
  if (rc) return tb_err_add(err, TB_EXIT_INPUT, "%s: incomplete or damaged state", path), -1;
  int version = 1;
  unsigned long long stored = 0;
  tb_output_attr_get_num(f, "format_version", H5T_NATIVE_INT, &version);
  if (version >= 2) {
    const int have_sum = tb_output_attr_get_num(f, "checksum", H5T_NATIVE_ULLONG, &stored) == 0;
    char *profile = tb_output_attr_get_str(f, "profile");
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

long long tb_state_array_len(hid_t f, const char *name) {
  long long len = -1;
  H5E_BEGIN_TRY {
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d >= 0) {
      hid_t sp = H5Dget_space(d);
      if (sp >= 0) len = (long long)H5Sget_simple_extent_npoints(sp), H5Sclose(sp);
      H5Dclose(d);
    }
  }
  H5E_END_TRY;
  return len;
}

int tb_state_verify(const char *path, tb_err *err) {
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  long long n = -1, step = 0, builds = 0;
  tb_output_attr_get_num(f, "grains", H5T_NATIVE_LLONG, &n);
  const long long held = tb_state_array_len(f, "grains/x");
  if (n < 1 || n > (long long)UINT32_MAX || held != n) {
    H5Fclose(f);
    /* checked before allocating: a header may claim any count (found by tests/fuzz/fuzz_state) */
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: damaged state: its header says %lld grains, its arrays hold %lld", path,
                      n, held),
           -1;
  }
  tb_grains g;
  memset(&g, 0, sizeof g);
  if (tb_grains_alloc(&g, (size_t)n, err)) {
    H5Fclose(f);
    return -1;
  }
  g.n = (size_t)n;
  int rc = load_grains(f, path, &g, &step, &builds, err);
  H5Fclose(f);
  if (!rc) rc = validate_state(&g, 0, 0, path, step, builds, err);
  tb_grains_free(&g);
  return rc;
}

int tb_state_read_params(const char *path, tb_profile *prof, tb_err *err) {
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  char *text = tb_output_attr_get_str(f, "profile");
  char *code = tb_output_attr_get_str(f, "code");
  H5Fclose(f);
  tb_params_defaults(prof);
  snprintf(prof->path, sizeof prof->path, "%s", path);
  if (!text) {
    free(code);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: holds no profile", path), -1;
  }
  /* the stored profile must still be a valid one: each key (tb_params_set) and across keys */
  int rc = tb_state_params_from_text(prof, text, err);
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

int tb_state_params_from_text(tb_profile *prof, char *text, tb_err *err) {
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

int tb_state_read_run(const char *path, tb_state_run *run, tb_err *err) {
  memset(run, 0, sizeof *run);
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  int rc = -1;
  if (H5Lexists(f, "run", H5P_DEFAULT) > 0) {
    hid_t gr = H5Gopen2(f, "run", H5P_DEFAULT);
    long long v[5];
    rc = tb_output_attr_get_num(gr, "total_steps", H5T_NATIVE_LLONG, &v[0]) |
         tb_output_attr_get_num(gr, "samples", H5T_NATIVE_LLONG, &v[1]) |
         tb_output_attr_get_num(gr, "snapshots", H5T_NATIVE_LLONG, &v[2]) |
         tb_output_attr_get_num(gr, "next_sample", H5T_NATIVE_LLONG, &v[3]) |
         tb_output_attr_get_num(gr, "next_snapshot", H5T_NATIVE_LLONG, &v[4]) |
         tb_output_attr_get_num(gr, "analysis", H5T_NATIVE_INT, &run->analysis);
    run->total_steps = (long)v[0], run->samples = (long)v[1], run->snapshots = (long)v[2];
    run->next_sample = (long)v[3], run->next_snapshot = (long)v[4];
    char *o = tb_output_attr_get_str(gr, "output");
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
               "%s: holds no run position (written by tb_state_write, "
               "not by tumble run)",
               path);
  return rc ? -1 : 0;
}

int tb_state_read(tb_sim *s, const char *path, tb_err *err) {
  hid_t f = open_state(path, err);
  if (f < 0) return -1;
  tb_grains *g = &s->g;
  long long n = -1, step = 0, builds = 0, contacts = 0;
  double dt = 0;
  tb_output_attr_get_num(f, "grains", H5T_NATIVE_LLONG, &n);
  tb_output_attr_get_num(f, "dt", H5T_NATIVE_DOUBLE, &dt);
  if (n != (long long)g->n || dt != s->dt) {
    H5Fclose(f);
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: holds %lld grains at dt = %.17g s; this simulation has %zu "
               "at dt = %.17g s (another profile?)",
               path, n, dt, g->n, s->dt);
    return -1;
  }
  int rc =
      tb_output_attr_get_num(f, "max_overlap_ratio", H5T_NATIVE_DOUBLE, &s->max_overlap_ratio) |
      tb_output_attr_get_num(f, "run_max_overlap", H5T_NATIVE_DOUBLE, &s->run_max_overlap) |
      tb_output_attr_get_num(f, "max_overlap_id", H5T_NATIVE_UINT32, s->max_overlap_id) |
      tb_output_attr_get_num(f, "contacts", H5T_NATIVE_LLONG, &contacts) |
      tb_output_attr_get_num(f, "timer", H5T_NATIVE_DOUBLE, s->timer);
  if (rc) {
    H5Fclose(f);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: incomplete or damaged state", path), -1;
  }
  rc = load_grains(f, path, g, &step, &builds, err);
  H5Fclose(f);
  if (rc) return -1;
  if (validate_state(g, s->radius, s->half_len, path, step, builds, err)) return -1;
  s->step = (long)step;
  s->contacts = (size_t)contacts;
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
  s->nl.builds = (long)builds - 1;
  if (tb_nlist_build(&s->nl, &s->cells, g, s->step, err)) {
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
            "tb_state_read: warning: %zu grains reordered on restore: the continued run "
            "will not be bit-identical\n",
            moved);
  return 0;
}

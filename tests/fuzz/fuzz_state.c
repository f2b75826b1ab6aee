/* libFuzzer target: the checkpoint readers on checkpoints that HDF5 can parse but that hold
 * damaged or hostile values. Raw-byte fuzzing of an HDF5 file mostly exercises libhdf5 (and finds
 * its own failures: tests/fuzz/known); this target instead takes a real checkpoint (the file named
 * by TUMBLE_FUZZ_SEED, made by scripts/fuzz.sh) and reads the fuzz input as a list of edits:
 *   byte 0: bit 0 set -> make it a format 1 file (no checksum), so that the value checks, not the
 *           checksum, must catch the damage;
 *   then records of 11 bytes: field (1 byte: a grain array, or an attribute), element (2 bytes,
 *   modulo the count), value (8 bytes, raw).
 * The edited file is read by tb_checkpoint_verify, tb_checkpoint_read_params, tb_checkpoint_read_run and, into a
 * simulation of the seed's profile, tb_checkpoint_read. Either a refusal with a message or a state that
 * passes every check; never a crash, a hang or undefined behaviour. */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "tumble/io/bed.h"
#include "tumble/io/checkpoint.h"

static const char *const DFIELDS[] = {"x",  "y",  "z",  "vx", "vy", "vz",       "wx",
                                      "wy", "wz", "fx", "rad", "inv_mass", "xb"};
enum { NDF = sizeof DFIELDS / sizeof DFIELDS[0] };

static unsigned char *seed;
static size_t seed_len;
static tb_sim sim;
static int have_sim;

static int init_once(void) {
  if (seed) return 0;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  const char *path = getenv("TUMBLE_FUZZ_SEED");
  FILE *f = path ? fopen(path, "rb") : NULL;
  if (!f) {
    fprintf(stderr, "fuzz_state: set TUMBLE_FUZZ_SEED to a checkpoint (scripts/fuzz.sh)\n");
    abort();
  }
  fseek(f, 0, SEEK_END);
  seed_len = (size_t)ftell(f);
  rewind(f);
  seed = malloc(seed_len);
  if (fread(seed, 1, seed_len, f) != seed_len) abort();
  fclose(f);
  tb_profile prof;
  tb_err err;
  tb_err_clear(&err);
  tb_bed bed;
  if (tb_checkpoint_read_params(path, &prof, &err) || tb_bed_read(&bed, path, -1, &err) ||
      tb_sim_init_bed(&sim, &prof.p, &bed, &err)) {
    fprintf(stderr, "fuzz_state: the seed does not load: %s\n", err.msg);
    abort();
  }
  tb_bed_free(&bed);
  have_sim = 1;
  return 0;
}

static void edit(hid_t f, int field, unsigned elem, const unsigned char v[8]) {
  long long n = 0;
  hid_t a = H5Aopen(f, "grains", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, &n);
  H5Aclose(a);
  if (field < NDF || field == NDF || field == NDF + 1) { /* a grain array, id, species */
    const char *name = field < NDF ? DFIELDS[field] : field == NDF ? "id" : "species";
    char full[64];
    snprintf(full, sizeof full, "grains/%s", name);
    hid_t d = H5Dopen2(f, full, H5P_DEFAULT);
    if (d < 0) return;
    hid_t sp = H5Dget_space(d);
    hsize_t cnt = (hsize_t)H5Sget_simple_extent_npoints(sp);
    if (cnt > 0) {
      hsize_t at = elem % cnt, one = 1;
      H5Sselect_hyperslab(sp, H5S_SELECT_SET, &at, NULL, &one, NULL);
      hid_t ms = H5Screate_simple(1, &one, NULL);
      const hid_t t = field < NDF ? H5T_NATIVE_DOUBLE : field == NDF ? H5T_NATIVE_UINT32
                                                                     : H5T_NATIVE_UINT8;
      H5Dwrite(d, t, ms, sp, H5P_DEFAULT, v);
      H5Sclose(ms);
    }
    H5Sclose(sp);
    H5Dclose(d);
    return;
  }
  static const char *const ATTRS[] = {"grains", "step", "neighbor_builds", "dt", "format_version"};
  const unsigned k = (unsigned)(field - NDF - 2) % 5u; /* field >= NDF + 2 here */
  hid_t at = H5Aopen(f, ATTRS[k], H5P_DEFAULT);
  if (at < 0) return;
  long long ll;
  double dd;
  int ii;
  memcpy(&ll, v, 8), memcpy(&dd, v, 8), memcpy(&ii, v, 4);
  if (k == 3)
    H5Awrite(at, H5T_NATIVE_DOUBLE, &dd);
  else if (k == 4)
    H5Awrite(at, H5T_NATIVE_INT, &ii);
  else
    H5Awrite(at, H5T_NATIVE_LLONG, &ll);
  H5Aclose(at);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  init_once();
  char path[64];
  snprintf(path, sizeof path, "/dev/shm/tumble-fuzz-state-%d.ckpt", (int)getpid());
  FILE *out = fopen(path, "wb");
  if (!out) return 0;
  fwrite(seed, 1, seed_len, out);
  fclose(out);
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) abort();
  if (size > 0 && (data[0] & 1)) { /* format 1: no checksum */
    int one = 1;
    hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT, &one);
    H5Aclose(a);
    H5Adelete(f, "checksum");
  }
  for (size_t off = 1; off + 11 <= size; off += 11)
    edit(f, data[off] % (NDF + 7), (unsigned)data[off + 1] | (unsigned)data[off + 2] << 8,
         data + off + 3);
  H5Fclose(f);
  tb_err err;
  tb_err_clear(&err);
  const int rv = tb_checkpoint_verify(path, &err);
  if (rv != 0 && err.count == 0) abort(); /* refused without a message */
  tb_profile prof;
  tb_err_clear(&err);
  tb_checkpoint_read_params(path, &prof, &err);
  tb_checkpoint_run run;
  tb_err_clear(&err);
  tb_checkpoint_read_run(path, &run, &err);
  if (have_sim) {
    tb_err_clear(&err);
    if (tb_checkpoint_read(&sim, path, &err) == 0) {
      /* accepted: every grain finite and inside the drum */
      for (size_t i = 0; i < sim.g.n; i++)
        if (!isfinite(sim.g.x[i]) || !(hypot(sim.g.y[i], sim.g.z[i]) <= sim.drum.R)) abort();
    }
  }
  unlink(path);
  return 0;
}

/* libFuzzer target: the bed readers behind `tumble run --from` (LAMMPS data files of atom_style
 * sphere, and tumble's HDF5 states and outputs: the input is written to a file and read as a bed,
 * whatever it holds). A bed that is accepted must hold what a run can start from: at least one
 * grain, known species, finite positive diameters and finite positions. */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tumble/io/bed.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  /* raw HDF5 bytes mostly fuzz libhdf5, which loops forever on some (tests/fuzz/known): only with
   * TUMBLE_FUZZ_HDF5_BYTES=1 (by hand); fuzz_state covers tumble's checks of HDF5 states */
  static int hdf5_bytes = -1;
  if (hdf5_bytes < 0) hdf5_bytes = getenv("TUMBLE_FUZZ_HDF5_BYTES") != NULL;
  if (!hdf5_bytes && size >= 4 && memcmp(data, "\x89HDF", 4) == 0) return 0;
  char path[64];
  snprintf(path, sizeof path, "/dev/shm/tumble-fuzz-bed-%d", (int)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  tb_bed b;
  tb_err err;
  tb_err_clear(&err);
  if (tb_bed_read(&b, path, -1, &err) == 0) {
    if (b.n < 1) abort();
    for (size_t i = 0; i < b.n; i++)
      if (b.species[i] >= TB_NSPECIES || !(b.diam[i] > 0) || !isfinite(b.diam[i]) ||
          !isfinite(b.pos[3 * i]) || !isfinite(b.pos[3 * i + 1]) || !isfinite(b.pos[3 * i + 2])) {
        fprintf(stderr, "accepted bed grain %zu: species %d, diameter %g, position (%g, %g, %g)\n",
                i, b.species[i], b.diam[i], b.pos[3 * i], b.pos[3 * i + 1], b.pos[3 * i + 2]);
        abort();
      }
    tb_bed_free(&b);
  }
  unlink(path);
  return 0;
}

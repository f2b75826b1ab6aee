/* libFuzzer target: the profile reader (INI text over the defaults, every key's checks) and the
 * cross-key validation; and the reader of the profile text stored in checkpoints. Any input must
 * give either a valid profile or messages in err, never a crash, a leak or undefined behaviour.
 * An accepted profile must pass validation again after being written and read back. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/model/params.h"
#include "tumble/io/checkpoint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  tb_profile prof;
  tb_err err;
  tb_err_clear(&err);
  tb_params_defaults(&prof);
  FILE *f = fmemopen((void *)data, size, "r");
  if (!f) return 0;
  const int rc = tb_params_read_stream(&prof, f, "fuzz.ini", &err);
  fclose(f);
  if (rc == 0 && tb_params_validate(&prof, &err) == 0) {
    /* round trip: what tumble writes into a checkpoint must read back to the same parameters */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    tb_params_write(&prof.p, m);
    fclose(m);
    tb_profile back;
    tb_params_defaults(&back);
    tb_err e2;
    tb_err_clear(&e2);
    if (tb_checkpoint_params_from_text(&back, text, &e2) || tb_params_validate(&back, &e2) ||
        memcmp(&back.p, &prof.p, sizeof prof.p) != 0) {
      fprintf(stderr, "round trip of an accepted profile failed: %s\n", e2.msg);
      abort();
    }
    free(text);
  }
  /* the checkpoint's profile text reader on the raw bytes */
  char *copy = malloc(size + 1);
  if (!copy) return 0;
  memcpy(copy, data, size);
  copy[size] = '\0';
  tb_profile p2;
  tb_params_defaults(&p2);
  tb_err_clear(&err);
  tb_checkpoint_params_from_text(&p2, copy, &err);
  free(copy);
  return 0;
}

#define _POSIX_C_SOURCE 200809L
/* libFuzzer target: the --set parser. The input is split at newlines into assignments, applied in
 * order over the defaults, then validated across keys. Never a crash; every refusal has a message. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/model/params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *buf = malloc(size + 1);
  if (!buf) return 0;
  memcpy(buf, data, size);
  buf[size] = '\0';
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_err err;
  tb_err_clear(&err);
  char *save = NULL;
  for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    const int before = err.count;
    const int rc = tb_params_set(&prof, line, &err);
    if (rc != 0 && err.count == before) {
      fprintf(stderr, "--set '%s' refused without a message\n", line);
      abort();
    }
  }
  tb_params_validate(&prof, &err);
  free(buf);
  return 0;
}

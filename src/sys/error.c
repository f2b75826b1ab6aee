/* Collects error messages into a caller-owned buffer (see error.h). */
#include "tumble/sys/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void tb_err_clear(tb_err *e) {
  e->code = 0;
  e->count = 0;
  e->msg[0] = '\0';
}

void tb_err_add(tb_err *e, int code, const char *fmt, ...) {
  size_t len = strlen(e->msg);
  if (len + 2 < sizeof e->msg) {
    if (len > 0) e->msg[len++] = '\n', e->msg[len] = '\0';
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg + len, sizeof e->msg - len, fmt, ap);
    va_end(ap);
  }
  if (e->code == 0) e->code = code;
  e->count++;
}

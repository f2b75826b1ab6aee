/* Error reporting without global state: every fallible call takes a tb_err and fills its message.
 * Exit codes of the command line: 0 success, 2 bad input (nothing was run), 3 a run-time guard
 * stopped the simulation (NaN, escape, overlap, capacity). */
#ifndef TUMBLE_ERROR_H
#define TUMBLE_ERROR_H

#include <stddef.h>

enum { TB_OK = 0, TB_EXIT_INPUT = 2, TB_EXIT_GUARD = 3 };

typedef struct tb_err {
  int code;       /* 0 when no error; otherwise TB_EXIT_INPUT or TB_EXIT_GUARD */
  int count;      /* number of messages collected (input errors are collected, not stopped at) */
  char msg[4096]; /* newline-separated messages */
} tb_err;

void tb_err_clear(tb_err *e);
/* Append one formatted message and set the code (the first code set wins). */
void tb_err_add(tb_err *e, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif

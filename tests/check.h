/* Minimal assertions for the ctest executables: each CHECK prints what was expected and what was
 * found, and the test exits non-zero if any failed. */
#ifndef TUMBLE_TEST_CHECK_H
#define TUMBLE_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int tb_test_failures = 0;

#define CHECK(cond, ...)                                                                           \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      tb_test_failures++;                                                                          \
      fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                              \
      fprintf(stderr, __VA_ARGS__);                                                                \
      fprintf(stderr, "\n");                                                                       \
    }                                                                                              \
  } while (0)

/* |got - want| <= rel * |want| */
#define CHECK_REL(got, want, rel, what)                                                            \
  do {                                                                                             \
    double g_ = (got), w_ = (want);                                                                \
    CHECK(fabs(g_ - w_) <= (rel)*fabs(w_), "%s: got %.10g, want %.10g (rel. error %.3g > %.3g)",   \
          what, g_, w_, fabs(g_ - w_) / fabs(w_), (double)(rel));                                  \
  } while (0)

#define TEST_DONE()                                                                                \
  do {                                                                                             \
    if (tb_test_failures)                                                                          \
      fprintf(stderr, "%d check(s) failed\n", tb_test_failures);                                   \
    else                                                                                           \
      fprintf(stderr, "all checks passed\n");                                                      \
    return tb_test_failures ? 1 : 0;                                                               \
  } while (0)

#endif

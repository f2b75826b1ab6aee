/* The vector path's choice and the public names of the kernels (isa.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/isa.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/engine/kernels.h"

#ifdef TB_ISA_DISPATCH
/* the three copies of every kernel function (isa_rename.h's names) */
#define TB_DECL_X(ret, f, params, args) ret f##_x86_64 params; ret f##_v3 params; ret f##_v4 params;
#define TB_DECL_V(f, params, args) TB_DECL_X(void, f, params, args)
TB_ISA_FUNCS(TB_DECL_X, TB_DECL_V)

typedef struct isa_path {
  const char *name, *what;
#define TB_PTR_X(ret, f, params, args) ret(*f) params;
#define TB_PTR_V(f, params, args) TB_PTR_X(void, f, params, args)
  TB_ISA_FUNCS(TB_PTR_X, TB_PTR_V)
} isa_path;

static const isa_path PATHS[TB_ISA_MAX] = {
    {.name = "x86-64",
     .what = "SSE2 only: omp simd and scalar loops",
#define TB_F_X(ret, f, params, args) .f = f##_x86_64,
#define TB_F_V(f, params, args) .f = f##_x86_64,
     TB_ISA_FUNCS(TB_F_X, TB_F_V)},
#undef TB_F_X
#undef TB_F_V
    {.name = "x86-64-v3",
     .what = "AVX2 intrinsics for every law, 4 doubles per vector; the list build too",
#define TB_F_X(ret, f, params, args) .f = f##_v3,
#define TB_F_V(f, params, args) .f = f##_v3,
     TB_ISA_FUNCS(TB_F_X, TB_F_V)},
#undef TB_F_X
#undef TB_F_V
    {.name = "x86-64-v4",
     .what = "AVX-512 intrinsics for every law, 8 doubles per vector; the list build too",
#define TB_F_X(ret, f, params, args) .f = f##_v4,
#define TB_F_V(f, params, args) .f = f##_v4,
     TB_ISA_FUNCS(TB_F_X, TB_F_V)},
#undef TB_F_X
#undef TB_F_V
};

/* GCC 12 knows the levels by name (every flag of each, and that the OS saves the registers);
 * clang 14 (the sanitizer and fuzz builds) by their vector and bit-manipulation flags */
#if defined(__clang__) || __GNUC__ < 12
#define TB_CPU_V3                                                                                 \
  (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&                             \
   __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2"))
#define TB_CPU_V4                                                                                 \
  (TB_CPU_V3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&        \
   __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&                    \
   __builtin_cpu_supports("avx512cd"))
#else
#define TB_CPU_V3 (__builtin_cpu_supports("x86-64-v3") > 0)
#define TB_CPU_V4 (__builtin_cpu_supports("x86-64-v4") > 0)
#endif

static int cpu_runs(int k) {
  __builtin_cpu_init();
  switch (k) {
  case 0: return 1;
  case 1: return TB_CPU_V3 ? 1 : 0;
  default: return TB_CPU_V4 ? 1 : 0;
  }
}

static int best(void) {
  int k = TB_ISA_MAX - 1;
  while (k > 0 && !cpu_runs(k)) k--;
  return k;
}

/* set before main (and before any thread) runs by isa_choose: TUMBLE_ISA's path, else the best
 * the CPU runs; tb_isa_select changes it between runs */
static const isa_path *cur = &PATHS[0];


#define TB_WRAP_X(ret, f, params, args)                                                           \
  ret f params { return cur->f args; }
#define TB_WRAP_V(f, params, args)                                                                \
  void f params { cur->f args; }
TB_ISA_FUNCS(TB_WRAP_X, TB_WRAP_V)

const char *tb_isa_name(void) { return cur->name; }
const char *tb_isa_what(void) { return cur->what; }

int tb_isa_paths(const char *names[TB_ISA_MAX], int runs[TB_ISA_MAX]) {
  for (int k = 0; k < TB_ISA_MAX; k++) names[k] = PATHS[k].name, runs[k] = cpu_runs(k);
  return TB_ISA_MAX;
}

int tb_isa_select(const char *name, tb_err *err) {
  for (int k = 0; k < TB_ISA_MAX; k++) {
    if (strcmp(name, PATHS[k].name) != 0) continue;
    if (!cpu_runs(k)) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "vector path %s: this CPU cannot run it (it runs up to %s; tumble info lists "
                 "the paths)", name, PATHS[best()].name);
      return -1;
    }
    cur = &PATHS[k];
    return 0;
  }
  tb_err_add(err, TB_EXIT_INPUT, "vector path \"%s\": unknown (x86-64, x86-64-v3 or x86-64-v4)",
             name);
  return -1;
}

#else /* one path: the compiler's (-march=TB_ISA_ONE, or its default) */

#ifndef TB_ISA_ONE
#define TB_ISA_ONE "default"
#endif
const char *tb_isa_name(void) { return TB_ISA_ONE; }
const char *tb_isa_what(void) {
#if defined(__AVX512F__)
  return "one path, -march=" TB_ISA_ONE ": AVX-512 intrinsics for every law, 8 doubles per vector";
#elif defined(__AVX2__)
  return "one path, -march=" TB_ISA_ONE ": AVX2 intrinsics for every law, 4 doubles per vector";
#else
  return "one path, -march=" TB_ISA_ONE ": portable, omp simd and scalar loops";
#endif
}

int tb_isa_paths(const char *names[TB_ISA_MAX], int runs[TB_ISA_MAX]) {
  names[0] = TB_ISA_ONE, runs[0] = 1;
  return 1;
}

int tb_isa_select(const char *name, tb_err *err) {
  if (strcmp(name, TB_ISA_ONE) == 0) return 0;
  tb_err_add(err, TB_EXIT_INPUT,
             "vector path \"%s\": this build has one path, -march=%s (built with TUMBLE_ARCH "
             "set, or not for x86-64); unset TUMBLE_ISA", name, TB_ISA_ONE);
  return -1;
}
#endif

int tb_isa_select_env(tb_err *err) {
  const char *e = getenv("TUMBLE_ISA");
  if (e && *e) return tb_isa_select(e, err);
  return 0;
}

/* before main: the best path, then TUMBLE_ISA's, for every program of the library (tumble, the
 * tests); a name that cannot be taken stops the program as bad input does */
__attribute__((constructor)) static void isa_choose(void) {
#ifdef TB_ISA_DISPATCH
  cur = &PATHS[best()];
#endif
  tb_err err;
  tb_err_clear(&err);
  if (tb_isa_select_env(&err)) {
    fprintf(stderr, "tumble: TUMBLE_ISA: %s\n", err.msg);
    exit(TB_EXIT_INPUT);
  }
}

/* The engine's vector path, chosen at run time: one binary for every x86-64 level.
 *
 * The kernels that the vector unit decides the speed of (the pair block, the list build, the
 * grains' records, the sweep and the walls: pairs.c, neighbor.c, grains.c, sweep.c, walls.c) are
 * compiled three times, for x86-64 (SSE2: omp simd and scalar), x86-64-v3 (AVX2 intrinsics) and
 * x86-64-v4 (AVX-512 intrinsics), each copy's exported names suffixed by isa_rename.h; isa.c
 * defines the public names (tb_pairs_block, ...) as calls through the chosen path's table. Every
 * path computes the same IEEE operations in the same order (no FMA contraction), so the choice
 * changes the speed, never a bit (tests/test_golden.c runs every path the host has).
 *
 * The choice: the best the CPU runs (__builtin_cpu_supports, which also asks the OS whether it
 * saves the registers), or TUMBLE_ISA=x86-64|x86-64-v3|x86-64-v4 (main.c refuses a path this CPU
 * lacks). A build with -DTUMBLE_ARCH=native (or x86-64-v3, ...; or on a CPU that is not x86-64)
 * has one path, that -march's, and no choice. */
#ifndef TUMBLE_ENGINE_ISA_H
#define TUMBLE_ENGINE_ISA_H

#include "tumble/sys/error.h"

/* Every exported function of the five kernel files: X(return type, name, parameters, arguments)
 * for those that return a value, V(name, parameters, arguments) for void ones. A name here must
 * also be in isa_rename.h (else the three copies clash at link time, or the name is missing). */
#define TB_ISA_FUNCS(X, V)                                                                        \
  V(tb_pairs_tables, (tb_pairs * k, const tb_contact_model *m), (k, m))                           \
  V(tb_pairs_block,                                                                               \
    (const tb_pairs *k, tb_grains *g, int b, uint32_t i0, uint32_t i1, tb_block_diag *d),         \
    (k, g, b, i0, i1, d))                                                                         \
  X(int, tb_nlist_init,                                                                           \
    (tb_nlist * nl, size_t n, double skin, int max_per_grain, int state_width, tb_err *err),      \
    (nl, n, skin, max_per_grain, state_width, err))                                               \
  V(tb_nlist_free, (tb_nlist * nl), (nl))                                                         \
  X(int, tb_nlist_build, (tb_nlist * nl, tb_cells *c, tb_grains *g, long step, tb_err *err),      \
    (nl, c, g, step, err))                                                                        \
  X(long, tb_nlist_find, (const tb_nlist *nl, int old, uint32_t a, uint32_t b, int *swapped),     \
    (nl, old, a, b, swapped))                                                                     \
  V(tb_nlist_top2_disp2, (const tb_grains *g, double *m1, double *m2), (g, m1, m2))               \
  X(size_t, tb_nlist_bytes_per_grain, (const tb_nlist *nl), (nl))                                 \
  X(int, tb_grains_alloc, (tb_grains * g, size_t cap, tb_err *err), (g, cap, err))                \
  X(int, tb_grains_alloc_history, (tb_grains * g, tb_err *err), (g, err))                         \
  V(tb_grains_free, (tb_grains * g), (g))                                                         \
  V(tb_grains_permute, (tb_grains * g, const uint32_t *perm), (g, perm))                          \
  V(tb_grains_mirror, (tb_grains * g, size_t i0, size_t i1), (g, i0, i1))                         \
  V(tb_grains_copy, (tb_grains * dst, const tb_grains *src), (dst, src))                          \
  X(size_t, tb_grains_bytes_per_grain, (void), ())                                                \
  X(double, tb_walls_grain, (const tb_walls *w, tb_grains *g, size_t i), (w, g, i))               \
  V(tb_walls_grains,                                                                              \
    (const tb_walls *w, tb_grains *g, const uint32_t *idx, int n, double *ratio),                 \
    (w, g, idx, n, ratio))                                                                        \
  V(tb_walls_zero_range,                                                                          \
    (const tb_walls *w, tb_grains *g, size_t i0, size_t i1, tb_thread_diag *d),                   \
    (w, g, i0, i1, d))                                                                            \
  V(tb_sweep_range,                                                                               \
    (const tb_sweep *k, tb_grains *g, size_t i0, size_t i1, int mode, tb_thread_diag *d),         \
    (k, g, i0, i1, mode, d))

enum { TB_ISA_MAX = 3 };

/* The path in use: its name ("x86-64-v4", ...; the -march value in a one-path build) and what it
 * is. */
const char *tb_isa_name(void);
const char *tb_isa_what(void);
/* The paths this binary has (best last) and whether this CPU runs path k; returns the count. */
int tb_isa_paths(const char *names[TB_ISA_MAX], int runs[TB_ISA_MAX]);
/* Choose a path by name: 0, or -1 with err filled (TB_EXIT_INPUT: unknown, or this CPU lacks it).
 * Call it before any kernel runs (main.c does, from TUMBLE_ISA; tests between runs). */
int tb_isa_select(const char *name, tb_err *err);
/* TUMBLE_ISA from the environment if set (tb_isa_select), else the best path: 0 or -1. */
int tb_isa_select_env(tb_err *err);

#endif

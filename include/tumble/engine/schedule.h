/* The step's schedule as data (CoMD's timestep(), SWIFT's runner over a task list): at each list
 * build the step driver (sim.c) cuts the x-blocks into one contiguous range per thread and makes
 * each thread's list of operations, which it then executes every step until the next build:
 *   PAIRS b    the pair forces of block b (the pairs whose first grain is in layer b)
 *   SIGNAL     this thread's even blocks at the ends of its range are done
 *   WAIT u     until thread u has signalled (it owns an even block next to an odd one of ours)
 *   SWEEP L    layer L's forces are final: integrate its grains
 * Blocks b and b + 1 both write layer b + 1 (the half list reaches one layer forward), so of two
 * such blocks the even one goes first, and layer L is final after blocks L - 1 and L. Inside a
 * range the blocks go as a wavefront (even b, then odd b - 1, then layers b - 1 and b), so the
 * working set is three layers; across a range boundary only the two blocks there conflict, which
 * one SIGNAL / WAIT pair orders instead of a barrier. Every block is done by one thread in list
 * order, so every grain's force is summed in the same order on any thread count (bit-identical
 * results). tb_schedule_check verifies all of this on the data (tests/test_schedule.c). */
#ifndef TUMBLE_ENGINE_SCHEDULE_H
#define TUMBLE_ENGINE_SCHEDULE_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/sys/error.h"

enum { TB_OP_PAIRS = 0, TB_OP_SIGNAL = 1, TB_OP_WAIT = 2, TB_OP_SWEEP = 3 };

typedef struct tb_op {
  int32_t kind; /* TB_OP_* */
  int32_t arg;  /* the block, the awaited thread or the layer; -1 for SIGNAL */
} tb_op;

typedef struct tb_schedule {
  int nthreads, nblocks;
  int *part;  /* nthreads + 1 block boundaries: thread t owns [part[t], part[t + 1]) */
  int *start; /* nthreads + 1: thread t's operations are ops[start[t] .. start[t + 1]) */
  tb_op *ops;
  size_t cap;
} tb_schedule;

/* The operations of nthreads threads over nblocks blocks cut at part (nthreads + 1 boundaries,
 * non-decreasing, part[0] = 0, part[nthreads] = nblocks). */
int tb_schedule_build(tb_schedule *s, int nblocks, int nthreads, const int *part, tb_err *err);
void tb_schedule_free(tb_schedule *s);
/* Whether the schedule is valid: every block done exactly once, every layer swept exactly once
 * and only after the blocks that write it (L - 1 and L), of two blocks that share a layer the
 * even one first, every wait answered by a signal given before that thread waits itself (no
 * deadlock), and "before" across threads only through a signal and its wait. 0 if valid,
 * otherwise -1 with the first violation in why. */
int tb_schedule_check(const tb_schedule *s, char *why, size_t len);

/* The partition: boundaries part[0..nt] of nb blocks of work w[b], each thread's share of the
 * total work proportional to speed[t] (boundaries at the block start nearest to each cumulative
 * share). */
void tb_partition_cut(const uint64_t *w, int nb, const double *speed, int nt, int *part);

#endif

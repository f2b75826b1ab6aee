/* The tiled schedule (issue 34): the step's pass cut finer than whole x-blocks, for many threads.
 *
 * The range schedule (schedule.h) gives each thread whole x-blocks, so no thread count beats the
 * heaviest block (pulse-L60: 9.1 % of the work, 11 threads' worth). Here a block is cut along its
 * colour classes (cells.h: inside a layer the grains are ordered by the colour of their 2 x 2-cell
 * tile, and the tiles of one class never write the same grain), each class into chunks of whole
 * tiles, and each layer's sweep into chunks of grains. The units and what each waits for:
 *   pairs (b, q, chunk)  after every chunk of block b's previous non-empty class (the half list's
 *                        j > i: a tile writes the tiles of higher classes next to it, so of two
 *                        such tiles the lower class goes first, as the list's rows do); the
 *                        first class of an odd block after the last class of blocks b - 1 and
 *                        b + 1 (the range schedule's rule: of two blocks sharing a layer the even
 *                        one first)
 *   sweep (L, chunk)     after the last class of blocks L - 1 and L (the only ones that read or
 *                        write layer L)
 * so every grain's force is summed in the order of one thread's pass over the list: the same bits
 * as the range schedule on any thread count (tests/test_schedule.c checks the order against every
 * pair of units that write one grain, tests/test_golden.c the bits).
 *
 * The units are given to threads by list scheduling on the modelled work (3 per listed pair, 4 per
 * swept grain, divided by each thread's measured speed): each unit has a home thread (the range
 * partition's owner of its block), and whenever a thread is free it takes its own ready unit that
 * comes first in the range schedule's wavefront (its cache), or else steals the ready unit with
 * the longest path of work after it. Each thread's units are in the order of their
 * simulated start, one global topological order, so the waits cannot deadlock (tb_tiles_check
 * runs the schedule abstractly to prove it). The simulated makespan is the scaling model's pass.
 *
 * Operations per thread (schedule.h's kinds): PAIRS u, SWEEP u, SIGNAL u (unit u is done; another
 * thread's unit waits for it), WAIT u. */
#ifndef TUMBLE_ENGINE_TILES_H
#define TUMBLE_ENGINE_TILES_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/engine/cells.h"
#include "tumble/engine/schedule.h"
#include "tumble/sys/error.h"

/* Chunks per thread the work is cut into (the unit of balance): pulse-L60 on 16 threads, the
 * simulated pass 97 % balanced with 16 (279 units), 71 % with 8 (a class of a heavy block then
 * spans a few chunks and the nine stages of its chain set the pass), 99 % with 32 (426 units). */
#define TB_TILES_CHUNKS_PER_THREAD 16

typedef struct tb_unit {
  int32_t kind;    /* TB_OP_PAIRS or TB_OP_SWEEP */
  int32_t layer;   /* the block (pairs) or the layer (sweep) */
  int32_t cls;     /* pairs: the colour class 0..3; sweep: 4 */
  uint32_t i0, i1; /* its grains: first grains of its pairs, or the grains swept */
  uint64_t work;   /* 3 per listed pair, 4 per swept grain */
} tb_unit;

typedef struct tb_tiles {
  int nthreads, nunits;
  tb_unit *unit;
  int *pred_start, *pred; /* unit u waits for pred[pred_start[u] .. pred_start[u + 1]) */
  int *owner;             /* per unit: its thread */
  double makespan;        /* the simulated pass, work units of a speed-1 thread */
  double *thread_work;    /* per thread: its units' work */
  int *start;             /* nthreads + 1: thread t's operations are ops[start[t] .. start[t + 1]) */
  tb_op *ops;
  size_t ucap, pcap, ocap, pscap, oncap;
  int tcap;
  /* tb_tiles_check's vector clocks, for tb_tiles_before: per operation, how many operations of
   * each thread happen before it or are it; per unit, its operation */
  int *vc, *unit_op, *op_thread, *op_pos;
} tb_tiles;

/* The units of the bed (cells sorted, row_start: the half list's per-grain pair starts) and
 * their schedule on nt threads of relative speeds speed (NULL: all 1); part (nt + 1 block
 * boundaries, the range partition's) gives each unit a home thread, which takes it in the range
 * schedule's wavefront order unless it is not ready, when it steals. */
int tb_tiles_build(tb_tiles *s, const tb_cells *c, const uint32_t *row_start, int nt,
                   const double *speed, const int *part, tb_err *err);
void tb_tiles_free(tb_tiles *s);
/* Whether the schedule is valid (and its vector clocks kept in s for tb_tiles_before): every unit done once by its owner, every wait answered by a
 * signal after the awaited unit, no deadlock (the schedule run abstractly), each unit after
 * its predecessors, and the rules above (checked on the units, not on the predecessor lists):
 * each class of a block after the lower classes of that block, each unit of an odd block after
 * every unit of the even blocks beside it, each sweep of layer L after every unit of blocks
 * L - 1 and L. 0 if valid, otherwise -1 with the first violation in why. */
int tb_tiles_check(tb_tiles *s, char *why, size_t len);
/* After a valid tb_tiles_check: whether unit a happens before unit b (the same thread's order, or
 * a signal and its wait, transitively). Valid until the next tb_tiles_check or build. */
int tb_tiles_before(const tb_tiles *s, int a, int b);
/* The simulated makespan of the range schedule's partition part (nt + 1 block boundaries, each
 * thread's blocks' work w[b] / speed), for the same comparison. */
double tb_tiles_range_makespan(const uint64_t *w, const int *part, int nt, const double *speed);

#endif

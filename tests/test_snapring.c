/* The snapshot ring (analysis/snapring.c) on its own: a producer pushes NPUSH snapshots of a
 * changing state through a ring of 3 buffers to a slow consumer thread, which holds each for a
 * while. Checked: every snapshot arrives, once, in order (steps 0, 1, 2, ...; none dropped when
 * the ring is full: the producer waits, and counts its waits); each buffer holds the state as it
 * was at its push, although the producer changes the grains right after (the copy is the
 * buffer's own); drain returns only once everything published is released; after close the
 * consumer's take returns NULL; the counters agree. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "tumble/analysis/snapring.h"

enum { NG = 100, NPUSH = 60, NBUF = 3 };

typedef struct consumer {
  tb_snap_ring *r;
  int got, order_bad, content_bad, got_null;
} consumer;

static void nap(long us) {
  struct timespec t = {0, us * 1000};
  nanosleep(&t, NULL);
}

static void *consume(void *arg) {
  consumer *c = arg;
  for (;;) {
    tb_snapshot *q = tb_snap_ring_take(c->r);
    if (!q) {
      c->got_null = 1;
      break;
    }
    if (q->step != c->got) c->order_bad++;
    nap(2000); /* slow: the producer fills the ring and waits */
    for (size_t i = 0; i < q->n; i++) /* the state at its push, not the producer's later one */
      if (q->x[i] != 1000.0 * (double)q->step + (double)i || q->id[i] != (uint32_t)(NG - 1 - i) ||
          q->wz[i] != -(double)q->step)
        c->content_bad++;
    if (q->time != (double)q->step * 1e-3 || q->contacts != (size_t)(2 * q->step)) c->content_bad++;
    c->got++;
    tb_snap_ring_release(c->r);
  }
  return NULL;
}

int main(void) {
  static tb_sim s; /* only what a push reads: the grains, step, dt, contacts, builds */
  memset(&s, 0, sizeof s);
  tb_err err;
  tb_err_clear(&err);
  if (tb_grains_alloc(&s.g, NG, &err)) return fprintf(stderr, "%s\n", err.msg), 1;
  s.g.n = NG, s.dt = 1e-3;
  tb_snap_ring r;
  CHECK(tb_snap_ring_init(&r, NBUF, NG, &err) == 0, "init: %s", err.msg);
  consumer c = {.r = &r};
  pthread_t th;
  pthread_create(&th, NULL, consume, &c);
  for (long k = 0; k < NPUSH; k++) {
    s.step = k, s.contacts = (size_t)(2 * k);
    for (size_t i = 0; i < NG; i++)
      s.g.x[i] = 1000.0 * (double)k + (double)i, s.g.id[i] = (uint32_t)(NG - 1 - i),
      s.g.wz[i] = -(double)k;
    tb_snap_ring_push(&r, &s, TB_SNAP_SAMPLE);
    for (size_t i = 0; i < NG; i++) /* the producer moves on at once */
      s.g.x[i] = -1, s.g.wz[i] = 99;
  }
  tb_snap_ring_drain(&r);
  pthread_mutex_lock(&r.mu);
  const long pub = r.published, rel = r.released, waits = r.waits;
  pthread_mutex_unlock(&r.mu);
  CHECK(pub == NPUSH && rel == NPUSH, "after drain: %ld published, %ld released, want %d", pub,
        rel, NPUSH);
  CHECK(waits > 0, "a slow consumer never made the producer wait (%ld waits)", waits);
  tb_snap_ring_close(&r);
  pthread_join(th, NULL);
  CHECK(c.got == NPUSH, "the consumer got %d snapshots, want %d", c.got, NPUSH);
  CHECK(c.order_bad == 0, "%d out of order", c.order_bad);
  CHECK(c.content_bad == 0, "%d values not the state at the push", c.content_bad);
  CHECK(c.got_null, "take did not return NULL after close");
  printf("%d snapshots of %d grains through %d buffers: in order, each the state at its push; "
         "the producer waited %ld times (%.3f s)\n", c.got, NG, NBUF, waits, r.wait_s);
  tb_snap_ring_free(&r);
  tb_grains_free(&s.g);
  TEST_DONE();
}

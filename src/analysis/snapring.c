/* Ring of grain snapshots between the integrator and the analysis thread (see snapring.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/analysis/snapring.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

static double mono_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int tb_snap_ring_init(tb_snap_ring *r, int nbuf, size_t n, tb_err *err) {
  memset(r, 0, sizeof *r);
  r->nbuf = nbuf;
  r->buf = calloc((size_t)nbuf, sizeof *r->buf);
  int ok = r->buf != NULL;
  for (int b = 0; ok && b < nbuf; b++) {
    tb_snapshot *q = &r->buf[b];
    q->n = n;
    ok &= (q->id = malloc(n * sizeof *q->id)) != NULL;
    double **f[] = {&q->x, &q->y, &q->z, &q->vx, &q->vy, &q->vz, &q->wx, &q->wy, &q->wz};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
      ok &= (*f[k] = malloc(n * sizeof(double))) != NULL;
  }
  if (!ok) {
    tb_snap_ring_free(r);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for %d snapshot buffers of %zu grains", nbuf, n);
    return -1;
  }
  pthread_mutex_init(&r->mu, NULL);
  pthread_cond_init(&r->cv_filled, NULL);
  pthread_cond_init(&r->cv_free, NULL);
  return 0;
}

void tb_snap_ring_free(tb_snap_ring *r) {
  if (r->buf) {
    for (int b = 0; b < r->nbuf; b++) {
      tb_snapshot *q = &r->buf[b];
      free(q->id), free(q->x), free(q->y), free(q->z), free(q->vx), free(q->vy), free(q->vz);
      free(q->wx), free(q->wy), free(q->wz);
    }
    free(r->buf);
    pthread_mutex_destroy(&r->mu);
    pthread_cond_destroy(&r->cv_filled);
    pthread_cond_destroy(&r->cv_free);
  }
  memset(r, 0, sizeof *r);
}

void tb_snap_ring_push(tb_snap_ring *r, const tb_sim *s, int what) {
  pthread_mutex_lock(&r->mu);
  if (r->published - r->released == r->nbuf) { /* every buffer busy: wait, and say so */
    const double t0 = mono_s();
    while (r->published - r->released == r->nbuf)
      pthread_cond_wait(&r->cv_free, &r->mu);
    r->wait_s += mono_s() - t0;
    r->waits++;
  }
  tb_snapshot *q = &r->buf[r->head];
  const double wait_s = r->wait_s;
  pthread_mutex_unlock(&r->mu);
  const double t_copy = mono_s();
  /* the copy happens outside the lock: this buffer belongs to the producer until published */
  const tb_grains *g = &s->g;
  const size_t n = g->n;
  q->n = n;
  q->what = what;
  q->step = s->step;
  q->time = tb_sim_time(s);
  q->max_overlap = s->max_overlap_ratio;
  q->contacts = s->contacts;
  q->builds = s->nl.builds;
  q->wait_s = wait_s;
  memcpy(q->id, g->id, n * sizeof *q->id);
  memcpy(q->x, g->x, n * sizeof(double)), memcpy(q->y, g->y, n * sizeof(double));
  memcpy(q->z, g->z, n * sizeof(double)), memcpy(q->vx, g->vx, n * sizeof(double));
  memcpy(q->vy, g->vy, n * sizeof(double)), memcpy(q->vz, g->vz, n * sizeof(double));
  memcpy(q->wx, g->wx, n * sizeof(double)), memcpy(q->wy, g->wy, n * sizeof(double));
  memcpy(q->wz, g->wz, n * sizeof(double));
  const double copy_s = mono_s() - t_copy;
  pthread_mutex_lock(&r->mu);
  r->copy_s += copy_s;
  r->head = (r->head + 1) % r->nbuf;
  r->published++;
  pthread_cond_signal(&r->cv_filled);
  pthread_mutex_unlock(&r->mu);
}

double tb_snap_ring_drain(tb_snap_ring *r) {
  const double t0 = mono_s();
  pthread_mutex_lock(&r->mu);
  while (r->released < r->published)
    pthread_cond_wait(&r->cv_free, &r->mu);
  pthread_mutex_unlock(&r->mu);
  return mono_s() - t0;
}

void tb_snap_ring_close(tb_snap_ring *r) {
  pthread_mutex_lock(&r->mu);
  r->closed = 1;
  pthread_cond_broadcast(&r->cv_filled);
  pthread_mutex_unlock(&r->mu);
}

tb_snapshot *tb_snap_ring_take(tb_snap_ring *r) {
  pthread_mutex_lock(&r->mu);
  while (r->taken == r->published && !r->closed)
    pthread_cond_wait(&r->cv_filled, &r->mu);
  tb_snapshot *q = NULL;
  if (r->taken < r->published) {
    q = &r->buf[r->tail];
    r->taken++;
  }
  pthread_mutex_unlock(&r->mu);
  return q;
}

void tb_snap_ring_release(tb_snap_ring *r) {
  pthread_mutex_lock(&r->mu);
  r->tail = (r->tail + 1) % r->nbuf;
  r->released++;
  pthread_cond_broadcast(&r->cv_free);
  pthread_mutex_unlock(&r->mu);
}

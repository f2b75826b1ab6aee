/* The analysis thread: take a snapshot, measure, append, flush, release (see insitu.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/analysis/insitu.h"

#include "tumble/sys/topology.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int tb_insitu_init(tb_insitu *p, const tb_sim *s, int nbuf, tb_err *err) {
  memset(p, 0, sizeof *p);
  p->core = -1;
  if (tb_sampler_init(&p->an, s, err)) return -1;
  if (tb_sample_alloc(&p->an, &p->sample, err)) return -1;
  return tb_snap_ring_init(&p->ring, nbuf, s->g.n, err);
}

static void *analysis_main(void *arg) {
  tb_insitu *p = arg;
  tb_snapshot *q;
  if (p->core >= 0) tb_topology_bind_self_to_core(p->core);
  while ((q = tb_snap_ring_take(&p->ring)) != NULL) {
    if (p->err.code == 0) {
      tb_sampler_load(&p->an, q);
      int rc = 0;
      if (q->what & TB_SNAP_SAMPLE) {
        tb_sampler_measure(&p->an, q, &p->sample);
        rc = tb_output_append_sample(p->out, &p->sample, &p->err);
      }
      if (!rc && (q->what & TB_SNAP_GRAINS)) {
        const double *v[9];
        tb_sampler_snapshot_view(&p->an, v);
        rc = tb_output_append_snapshot(p->out, v, q->step, q->time, &p->err);
      }
      if (!rc) tb_output_flush(p->out, &p->err);
    }
    tb_snap_ring_release(&p->ring);
  }
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  p->cpu_s = (double)t.tv_sec + 1e-9 * (double)t.tv_nsec; /* read after the join */
  return NULL;
}

int tb_insitu_start(tb_insitu *p, tb_output *out, tb_err *err) {
  p->out = out;
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &old); /* the new thread inherits the mask */
  int rc = pthread_create(&p->thread, NULL, analysis_main, p);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (rc) return tb_err_add(err, TB_EXIT_INPUT, "cannot start the analysis thread"), -1;
  p->running = 1;
  return 0;
}

void tb_insitu_push(tb_insitu *p, const tb_sim *s, int what) {
  tb_snap_ring_push(&p->ring, s, what);
  if (what & TB_SNAP_SAMPLE) p->samples++;
  if (what & TB_SNAP_GRAINS) p->snapshots++;
}

int tb_insitu_drain(tb_insitu *p, tb_err *err) {
  if (!p->running) return 0;
  p->drain_s += tb_snap_ring_drain(&p->ring);
  if (p->err.code) {
    tb_err_add(err, p->err.code, "analysis thread: %s", p->err.msg);
    return -1;
  }
  return 0;
}

int tb_insitu_stop(tb_insitu *p, tb_err *err) {
  if (!p->running) return 0;
  int rc = tb_insitu_drain(p, err);
  tb_snap_ring_close(&p->ring);
  pthread_join(p->thread, NULL);
  p->running = 0;
  return rc;
}

void tb_insitu_free(tb_insitu *p) {
  tb_snap_ring_free(&p->ring);
  tb_sampler_free(&p->an);
  tb_sample_free(&p->sample);
  memset(p, 0, sizeof *p);
}

/* Checkpoint and restart (checkpoint.c): 2N steps straight against N steps, checkpoint, a fresh
 * simulation restored from the file, N steps. Every grain array must agree bit for bit, in the
 * same order, and the neighbour list must have been rebuilt in both halves (so the restore of the
 * list is exercised). Also: the profile stored in the file reads back identical, the write leaves
 * no temporary file, and a state of another scene is refused. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "beds.h"
#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"

enum { N = 300 }; /* the first list rebuild comes at about step 245, as the grid settles */

static int same_array(const double *a, const double *b, size_t n, const char *name) {
  if (memcmp(a, b, n * sizeof(double)) == 0) return 1;
  size_t k = 0;
  while (k < n && memcmp(a + k, b + k, sizeof(double)) == 0)
    k++;
  fprintf(stderr, "%s differs first at index %zu: %.17g vs %.17g\n", name, k, a[k], b[k]);
  return 0;
}

/* Arguments: --set assignments over the demo bed (ctest: the paper's law, and Hertz with the
 * tangential spring, whose contact history must come back from the checkpoint). */
int main(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  tb_profile prof;
  demo_bed(&prof);
  for (int k = 1; k < argc; k++)
    tb_params_set(&prof, argv[k], &err);
  CHECK(err.count == 0, "arguments: %s", err.msg);
  char path[64];
  snprintf(path, sizeof path, "test_restart_%d.ckpt", (int)getpid());

  tb_sim *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  CHECK(tb_sim_init(a, &prof.p, &err) == 0, "init: %s", err.msg);
  CHECK(tb_sim_run(a, 2 * N, &err) == 0, "straight run: %s", err.msg);

  CHECK(tb_sim_init(b, &prof.p, &err) == 0, "init: %s", err.msg);
  CHECK(tb_sim_run(b, N, &err) == 0, "first half: %s", err.msg);
  const long builds_half = b->nl.builds;
  CHECK(builds_half > 1, "the first half rebuilt the list (%ld builds)", builds_half);
  CHECK(tb_checkpoint_write(b, path, &err) == 0, "write: %s", err.msg);
  char tmp[80];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  CHECK(access(tmp, F_OK) != 0, "no temporary file left after the write");
  tb_sim_free(b);

  /* restore into a fresh simulation from the profile stored in the file */
  tb_profile back;
  CHECK(tb_checkpoint_read_params(path, &back, &err) == 0, "read params: %s", err.msg);
  char *t1 = NULL, *t2 = NULL;
  size_t l1 = 0, l2 = 0;
  FILE *m1 = open_memstream(&t1, &l1), *m2 = open_memstream(&t2, &l2);
  tb_params_write(&prof.p, m1), tb_params_write(&back.p, m2);
  fclose(m1), fclose(m2);
  CHECK(strcmp(t1, t2) == 0, "the stored profile reads back identical");
  free(t1), free(t2);
  CHECK(tb_sim_init(b, &back.p, &err) == 0, "init: %s", err.msg);
  CHECK(tb_checkpoint_read(b, path, &err) == 0, "read: %s", err.msg);
  CHECK(b->step == N, "step restored: %ld", b->step);
  CHECK(b->nl.builds == builds_half, "builds restored: %ld vs %ld", b->nl.builds, builds_half);
  CHECK(tb_sim_run(b, N, &err) == 0, "second half: %s", err.msg);
  CHECK(b->nl.builds > builds_half, "the second half rebuilt the list");

  CHECK(a->step == b->step && a->nl.builds == b->nl.builds, "steps %ld/%ld, builds %ld/%ld",
        a->step, b->step, a->nl.builds, b->nl.builds);
  CHECK(a->g.n == b->g.n, "grain count");
  const size_t n = a->g.n;
  CHECK(memcmp(a->g.id, b->g.id, n * sizeof(uint32_t)) == 0, "same grain order (ids)");
  CHECK(memcmp(a->g.species, b->g.species, n) == 0, "same species");
  CHECK(memcmp(a->g.f, b->g.f, n * TB_FORCE_RECORD * sizeof(double)) == 0,
        "grain forces and torques (their records) bit-identical");
#define SAME(f) CHECK(same_array(a->g.f, b->g.f, n, #f), "grain array %s bit-identical", #f);
  SAME(x)
  SAME(y)
  SAME(z) SAME(vx) SAME(vy) SAME(vz) SAME(wx) SAME(wy) SAME(wz) SAME(xb) SAME(yb) SAME(zb) SAME(x0) SAME(y0) SAME(
          z0) if (a->model
                      .history) { /* the wall history and every contact's spring, in list order */
    size_t wall_contacts = 0, springs = 0;
    for (size_t i = 0; i < n; i++)
      wall_contacts += a->g.hcs[i] >= (double)a->step - 1;
    TB_GRAINS_HISTORY_FIELDS(SAME)
    CHECK(a->nl.npairs == b->nl.npairs, "same list length");
    if (a->nl.npairs == b->nl.npairs) {
      CHECK(same_array(a->nl.state, b->nl.state, 3 * a->nl.npairs, "spring"),
            "every contact's spring displacement bit-identical");
      for (size_t k = 0; k < 3 * a->nl.npairs; k++)
        springs += a->nl.state[k] != 0;
    }
    printf("history: %zu grains on the cylinder, %zu nonzero spring components\n", wall_contacts,
           springs);
    CHECK(wall_contacts > 50 && springs > 1000, "the history was in use");
  }
#undef SAME
  CHECK(a->run_max_overlap == b->run_max_overlap, "largest overlap of the run");
  CHECK(a->contacts == b->contacts, "contacts %zu vs %zu", a->contacts, b->contacts);

  /* a state of another scene is refused with a message */
  tb_profile other;
  demo_bed(&other);
  other.p.pulse_count = 1236;
  tb_sim *c = malloc(sizeof *c);
  CHECK(tb_sim_init(c, &other.p, &err) == 0, "init: %s", err.msg);
  tb_err e2;
  tb_err_clear(&e2);
  CHECK(tb_checkpoint_read(c, path, &e2) != 0 && strstr(e2.msg, "grains"),
        "other grain count refused: "
        "'%s'",
        e2.msg);
  tb_err_clear(&e2);
  CHECK(tb_checkpoint_read(c, "/nonexistent/x.ckpt", &e2) != 0 && e2.count == 1, "missing file refused");
  tb_sim_free(c);
  free(c);

  unlink(path);
  tb_sim_free(a), tb_sim_free(b);
  free(a), free(b);
  TEST_DONE();
}

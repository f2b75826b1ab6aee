/* Beds in and out (bed.c): a stirred demo bed exported to a LAMMPS data file and read back must be
 * the same grains to the last bit (count, species, diameters, densities, positions, velocities,
 * angular velocities, in id order); a state file read as a bed gives the same grains; a simulation
 * set up from the bed holds them (positions equal, x0 = positions, time 0); the .vars file holds
 * the model's stiffness and dt; and bad LAMMPS files are refused with the line named. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "beds.h"
#include "check.h"
#include "tumble/io/bed.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"

static int same(const double *a, const double *b, size_t n, const char *what) {
  for (size_t k = 0; k < n; k++)
    if (memcmp(a + k, b + k, sizeof(double)) != 0) {
      fprintf(stderr, "%s differs first at %zu: %.17g vs %.17g\n", what, k, a[k], b[k]);
      return 0;
    }
  return 1;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

/* A bad file must be refused, with a message that names the file and holds `want`. */
static void refused(const char *path, const char *text, const char *want) {
  write_text(path, text);
  tb_err err;
  tb_err_clear(&err);
  tb_bed b;
  const int rc = tb_bed_read(&b, path, -1, &err);
  CHECK(rc != 0, "bad file accepted: %s", want);
  CHECK(rc == 0 || (strstr(err.msg, path) && strstr(err.msg, want)), "message '%s' lacks '%s'",
        err.msg, want);
  if (rc == 0) tb_bed_free(&b);
}

int main(void) {
  tb_err err;
  tb_err_clear(&err);
  tb_profile prof;
  demo_bed(&prof);
  char data[64], state[64], bad[64];
  snprintf(data, sizeof data, "test_bed_%d.data", (int)getpid());
  snprintf(state, sizeof state, "test_bed_%d.ckpt", (int)getpid());
  snprintf(bad, sizeof bad, "test_bed_%d.bad", (int)getpid());

  tb_sim *s = malloc(sizeof *s), *t = malloc(sizeof *t);
  CHECK(tb_sim_init(s, &prof.p, &err) == 0, "init: %s", err.msg);
  CHECK(tb_sim_run(s, 400, &err) == 0, "run: %s", err.msg); /* moving, spinning, re-sorted */
  tb_bed a, b, c;
  CHECK(tb_bed_from_sim(&a, s, &err) == 0, "from sim: %s", err.msg);
  size_t nl = 0, spinning = 0;
  for (size_t i = 0; i < a.n; i++)
    nl += a.species[i] == TB_LARGE, spinning += a.omega[3 * i] != 0;
  CHECK(a.n == 2464 && nl > 0 && nl < a.n, "a bidisperse bed of 2464 grains (%zu, %zu large)", a.n,
        nl);
  CHECK(spinning > a.n / 2, "most grains spin after 400 steps (%zu)", spinning);

  /* LAMMPS round trip */
  CHECK(tb_bed_write_lammps(&a, s, data, &err) == 0, "write: %s", err.msg);
  CHECK(tb_bed_read(&b, data, -1, &err) == 0, "read: %s", err.msg);
  CHECK(b.n == a.n, "count %zu vs %zu", b.n, a.n);
  CHECK(strcmp(b.kind, "lammps") == 0, "kind %s", b.kind);
  if (b.n == a.n) {
    CHECK(memcmp(a.species, b.species, a.n) == 0, "species equal");
    CHECK(same(a.diam, b.diam, a.n, "diameter"), "diameters equal");
    CHECK(same(a.density, b.density, a.n, "density"), "densities equal");
    CHECK(same(a.pos, b.pos, 3 * a.n, "position"), "positions equal");
    CHECK(same(a.vel, b.vel, 3 * a.n, "velocity"), "velocities equal");
    CHECK(same(a.omega, b.omega, 3 * a.n, "angular velocity"), "angular velocities equal");
  }
  /* the model beside it */
  char vars[96], line[256];
  snprintf(vars, sizeof vars, "%s.vars", data);
  FILE *f = fopen(vars, "r");
  double k11 = 0, dt = 0;
  while (f && fgets(line, sizeof line, f)) {
    sscanf(line, "variable k11 equal %lf", &k11);
    sscanf(line, "variable dt equal %lf", &dt);
  }
  if (f) fclose(f);
  CHECK(k11 == s->model.pair[0][0].k, "vars k11 %.17g = model %.17g", k11, s->model.pair[0][0].k);
  CHECK(dt == s->dt, "vars dt %.17g = %.17g", dt, s->dt);

  /* a state file read as a bed */
  CHECK(tb_checkpoint_write(s, state, &err) == 0, "state: %s", err.msg);
  CHECK(tb_bed_read(&c, state, -1, &err) == 0, "read state: %s", err.msg);
  CHECK(c.n == a.n && strcmp(c.kind, "state") == 0, "state bed: %zu, %s", c.n, c.kind);
  if (c.n == a.n) {
    CHECK(same(a.pos, c.pos, 3 * a.n, "state position"), "state positions equal");
    CHECK(same(a.omega, c.omega, 3 * a.n, "state omega"), "state angular velocities equal");
    CHECK(c.time == tb_sim_time(s), "state time %.17g vs %.17g", c.time, tb_sim_time(s));
  }

  /* a simulation from the bed */
  CHECK(tb_sim_init_bed(t, &prof.p, &b, &err) == 0, "init from bed: %s", err.msg);
  if (t->g.n == a.n) {
    size_t bad_pos = 0, bad_x0 = 0;
    for (size_t i = 0; i < t->g.n; i++) {
      const size_t k = t->g.id[i];
      bad_pos += t->g.x[i] != a.pos[3 * k] || t->g.y[i] != a.pos[3 * k + 1] ||
                 t->g.z[i] != a.pos[3 * k + 2] || t->g.wx[i] != a.omega[3 * k];
      bad_x0 += t->g.x0[i] != t->g.x[i];
    }
    CHECK(bad_pos == 0, "%zu grains differ from the bed", bad_pos);
    CHECK(bad_x0 == 0, "%zu grains with x0 != x", bad_x0);
    CHECK(t->step == 0, "time starts at 0 (step %ld)", t->step);
    CHECK(tb_sim_run(t, 50, &err) == 0, "the bed runs: %s", err.msg);
  }
  tb_sim_free(t);

  /* a grain of the wrong size is refused */
  b.diam[7] *= 1.5;
  tb_err e2;
  tb_err_clear(&e2);
  CHECK(tb_sim_init_bed(t, &prof.p, &b, &e2) != 0 && strstr(e2.msg, "bed grain 7"),
        "a grain of another size refused: %s", e2.msg);

  /* bad LAMMPS files */
  refused(bad, "title\n\n", "N atoms");
  refused(bad, "title\n2 atoms\n\nAtoms # sphere\n\n1 1 0.005 600 0 0 0\n", "1 Atoms rows");
  refused(bad, "title\n1 atoms\n\nAtoms # sphere\n\n1 3 0.005 600 0 0 0\n", ":6:");
  refused(bad, "title\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n", "atom_style");
  refused(bad, "title\n2 atoms\n\nAtoms # sphere\n\n1 1 0.005 600 0 0 0\n1 1 0.005 600 0 0 0\n",
          "twice");
  refused(bad, "title\n1 atoms\n\nAtoms # sphere\n\n1 1 0.005 600 0 0 nan\n", ":6:");
  refused(
      bad,
      "title\n1 atoms\n\nAtoms # sphere\n\n1 1 0.005 600 0 0 0\n\nVelocities\n\n2 0 0 0 0 0 0\n",
      "not in Atoms");

  tb_bed_free(&a), tb_bed_free(&b), tb_bed_free(&c);
  tb_sim_free(s);
  free(s), free(t);
  remove(data), remove(vars), remove(state), remove(bad);
  TEST_DONE();
}

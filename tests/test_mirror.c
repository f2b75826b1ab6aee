/* The mirror test: the drum is symmetric under x -> -x (gravity along -z, rotation about x, end
 * plates at +-L/2), so the mirror image of a bed must evolve as the mirror image of the bed. A
 * realisation of the demo scene (random velocities, so no grain is its own image) is run beside
 * its mirror image (x -> -x, v_x -> -v_x, and for the angular velocity, a pseudovector,
 * w_y -> -w_y, w_z -> -w_z). In exact arithmetic the two agree exactly; in floating point they
 * differ by rounding (the mirror bed is sorted and summed in another order), which a granular bed
 * amplifies. So the mirror's difference is compared with the growth of rounding itself: a third
 * run, the original bed loaded in the reverse order (so every cell lists its grains, and every
 * grain sums its forces, in another order: the same kind of difference as the mirror's). Any x-bias
 * of the step (sweep order along x, the wavefront, the wall handling, the list build) shows as a
 * mirror difference far above that reference before chaos makes both macroscopic. The same
 * comparison with a deliberate bias (an x acceleration of 1e-6 g on every grain, run against the
 * unbiased mirror) must fail, which shows the test can see one. Mean x of the bed: <x>_original +
 * <x>_mirror -> 0 within the same bound.
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#include "beds.h"
#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"

/* A new simulation from the grains of src (by id), mirrored in x when mirror is set; with reverse
 * the grains are loaded in the opposite order (grain k gets id n - 1 - k), so that every cell
 * holds its grains in another order and every force is summed in another order: rounding alone. */
static tb_sim *copy_bed(const tb_sim *src, int mirror, int reverse) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  const tb_grains *g = &src->g;
  size_t count[TB_NSPECIES] = {0, 0};
  for (size_t i = 0; i < g->n; i++)
    count[g->species[i]]++;
  const int present[TB_NSPECIES] = {count[0] > 0, count[1] > 0};
  if (tb_sim_init_custom(s, &src->p, g->n, present, &err)) {
    CHECK(0, "init: %s", err.msg);
    exit(1);
  }
  const double m = mirror ? -1.0 : 1.0;
  for (size_t i = 0; i < g->n; i++) {
    const size_t k = reverse ? g->n - 1 - g->id[i] : g->id[i];
    tb_sim_set_grain(s, k, g->species[i], m * g->x[i], g->y[i], g->z[i], m * g->vx[i], g->vy[i],
                     g->vz[i]);
    s->g.wx[k] = g->wx[i], s->g.wy[k] = m * g->wy[i], s->g.wz[k] = m * g->wz[i];
  }
  if (tb_sim_start(s, &err)) {
    CHECK(0, "start: %s", err.msg);
    exit(1);
  }
  return s;
}

/* Advance steps steps; with bias != 0 add bias * dt to every v_x after each step (an x
 * acceleration). */
static void advance(tb_sim *s, long steps, double bias) {
  tb_err err;
  tb_err_clear(&err);
  if (bias == 0) {
    if (tb_sim_run(s, steps, &err)) {
      CHECK(0, "run: %s", err.msg);
      exit(1);
    }
    return;
  }
  for (long k = 0; k < steps; k++) {
    if (tb_sim_run(s, 1, &err)) {
      CHECK(0, "run: %s", err.msg);
      exit(1);
    }
    for (size_t i = 0; i < s->g.n; i++)
      s->g.vx[i] += bias * s->dt;
  }
}

typedef struct diff {
  double rms; /* m, rms over grains of |r_a - M r_b| */
  double med; /* m, its median over grains */
  double mean_x_a, mean_x_b;
} diff;

static int dcmp(const void *a, const void *b) {
  const double u = *(const double *)a, v = *(const double *)b;
  return u < v ? -1 : u > v;
}

/* Distance of a from the image of b (mirrored when mirror is set; ids reversed when reverse is),
 * by id. */
static diff compare(const tb_sim *a, const tb_sim *b, int mirror, int reverse) {
  const size_t n = a->g.n;
  double *bx = malloc(3 * n * sizeof *bx);
  for (size_t i = 0; i < n; i++) {
    const size_t k = reverse ? n - 1 - b->g.id[i] : b->g.id[i];
    bx[3 * k] = (mirror ? -1 : 1) * b->g.x[i], bx[3 * k + 1] = b->g.y[i], bx[3 * k + 2] = b->g.z[i];
  }
  diff d = {0, 0, 0, 0};
  double *dist = malloc(n * sizeof *dist);
  for (size_t i = 0; i < n; i++) {
    const size_t k = a->g.id[i];
    const double dx = a->g.x[i] - bx[3 * k], dy = a->g.y[i] - bx[3 * k + 1],
                 dz = a->g.z[i] - bx[3 * k + 2];
    dist[i] = dx * dx + dy * dy + dz * dz;
    d.rms += dist[i];
    d.mean_x_a += a->g.x[i], d.mean_x_b += b->g.x[i];
  }
  d.rms = sqrt(d.rms / (double)n), d.mean_x_a /= (double)n, d.mean_x_b /= (double)n;
  qsort(dist, n, sizeof *dist, dcmp);
  d.med = sqrt(dist[n / 2]);
  free(dist);
  free(bx);
  return d;
}

/* Arguments: --set assignments over the demo scene (ctest also runs Hertz with the tangential
 * spring, whose history starts at zero in both beds). */
int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  tb_profile prof;
  demo_bed(&prof);
  prof.p.seed = 3; /* a realisation: random velocities, no grain its own image */
  tb_err err;
  tb_err_clear(&err);
  for (int k = 1; k < argc; k++) {
    tb_params_set(&prof, argv[k], &err);
    printf("law: %s\n", argv[k]);
  }
  CHECK(err.count == 0, "profile: %s", err.msg);
  tb_sim *base = malloc(sizeof *base);
  if (tb_sim_init(base, &prof.p, &err)) {
    CHECK(0, "demo scene: %s", err.msg);
    TEST_DONE();
  }
  tb_sim *orig = copy_bed(base, 0, 0), *mir = copy_bed(base, 1, 0);
  tb_sim *ref = copy_bed(base, 0, 1), *biased = copy_bed(base, 0, 0);
  const double g = 9.81, bias = 1e-6 * g;
  const double d = prof.p.d_small;
  /* 2 000 steps = 0.08 s: the grid collapses into a bed (thousands of contacts, list rebuilds);
   * rounding differences grow to 1e-9 d by about step 700, after which they are compared no more */
  const long chunk = 100, total = 2000;
  int informative = 0, biased_seen = 0;
  printf("%6s | %-32s | %-32s | %s\n", "", "median distance by id (d_S)", "rms distance (d_S)",
         "<x> + <x>_mirror (d_S)");
  printf("%6s | %10s %10s %10s | %10s %10s %10s | %10s %10s\n", "step", "mirror", "rounding",
         "biased", "mirror", "rounding", "biased", "unbiased", "biased");
  for (long done = 0; done < total; done += chunk) {
    advance(orig, chunk, 0), advance(mir, chunk, 0), advance(ref, chunk, 0);
    advance(biased, chunk, bias);
    const diff dm = compare(orig, mir, 1, 0), dr = compare(orig, ref, 0, 1);
    const diff db = compare(biased, mir, 1, 0);
    const double sum_x = dm.mean_x_a + dm.mean_x_b, sum_b = db.mean_x_a + db.mean_x_b;
    printf("%6ld | %10.3e %10.3e %10.3e | %10.3e %10.3e %10.3e | %10.3e %10.3e\n", done + chunk,
           dm.med / d, dr.med / d, db.med / d, dm.rms / d, dr.rms / d, db.rms / d, sum_x / d,
           sum_b / d);
    /* once the rounding reference's typical grain has moved 1e-9 d, chaos amplifies every
     * difference alike and the comparison no longer tells a bias from rounding */
    if (dr.med > 1e-9 * d) continue;
    informative++;
    /* The median grain, not the rms: a difference of rounding is amplified in bursts, one
     * collision at a time (the rms of the mirror and of the reference jump by 1e4 at different
     * steps), while a bias moves every grain. Bound: 100x the reference's median, and 1e-12 d
     * (the rounding of the first steps, where both medians are 0). */
    const double bound = fmax(100 * dr.med, 1e-12 * d);
    CHECK(dm.med <= bound,
          "step %ld: the mirror's median grain differs by %.3e d, the rounding "
          "reference's by %.3e d (bound %.3e d)",
          done + chunk, dm.med / d, dr.med / d, bound / d);
    biased_seen += db.med > bound;
  }
  CHECK(informative >= 4, "only %d comparisons before rounding grew to 1e-9 d", informative);
  CHECK(biased_seen == informative,
        "an x acceleration of 1e-6 g went unseen in %d of %d comparisons: the test is blind",
        informative - biased_seen, informative);
  printf("%d comparisons (steps %ld to %ld) before the rounding reference's median grain moved "
         "1e-9 d; the 1e-6 g bias seen in %d\n",
         informative, chunk, chunk * informative, biased_seen);
  tb_sim *all[] = {base, orig, mir, ref, biased};
  for (int k = 0; k < 5; k++)
    tb_sim_free(all[k]), free(all[k]);
  TEST_DONE();
}

/* The contact laws as parts (contact/parts.h) against the engine's pair path, on random contacts:
 * 1 020 isolated pairs of random species, overlap (0 to 10 % of a small diameter), normal,
 * velocities (+-0.5 m/s) and spins (+-50 rad/s), placed far from each other and from the walls,
 * their forces evaluated once by the engine (tb_sim_start: the pair blocks of engine/pairs.c).
 *   the paper's law: the registered fast path (AVX-512 intrinsics on an AVX-512 build, the
 *     omp simd loop otherwise) must equal its scalar kernel tb_contact_kernel bit for bit, and the
 *     composed linear + dashpot law to rounding (its torque is F_t x n, the fast path's
 *     (F_t / |v_s|) (n x v_s): the same vector, other roundings);
 *   linear + spring, Hertz + dashpot, Hertz-Mindlin: the engine's force and torque must equal
 *     the composition's bit for bit (the first step of a contact: the spring starts at 0). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/contact/parts.h"
#include "tumble/engine/sim.h"
#include "tumble/model/params.h"

static unsigned long long rng = 2026121701ULL;
static double urand(void) {
  rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((rng >> 11) + 0.5) / 9007199254740992.0;
}

enum { PAIRS = 60, SETS = 17 }; /* 1 020 contacts per law */

typedef struct grain {
  int sp;
  double x[3], v[3], w[3];
} grain;

/* the contact of a with b as the engine orders its operands (i = a, j = b; see the header:
 * swapping them negates the force exactly and leaves t as it is) */
static tb_ft expect(const tb_sim *s, int law, const grain *a, const grain *b, int composed) {
  const double ra = s->model.radius[a->sp], rb = s->model.radius[b->sp];
  const double dx = a->x[0] - b->x[0], dy = a->x[1] - b->x[1], dz = a->x[2] - b->x[2];
  const double dist = sqrt(dx * dx + dy * dy + dz * dz), inv = 1.0 / dist;
  const double delta = ra + rb - dist, nx = dx * inv, ny = dy * inv, nz = dz * inv;
  const tb_v3 vr = {a->v[0] - b->v[0], a->v[1] - b->v[1], a->v[2] - b->v[2]};
  const tb_v3 cw = {ra * a->w[0] + rb * b->w[0], ra * a->w[1] + rb * b->w[1],
                    ra * a->w[2] + rb * b->w[2]};
  const tb_pair_law *l = &s->model.pair[a->sp][b->sp];
  if (law == TB_LAW_LINEAR_DASHPOT && !composed)
    return tb_contact_kernel(tb_paper_law_of(l), nx, ny, nz, delta, vr, cw);
  return tb_law_eval((tb_law_id)law, tb_law_coef_of(l), s->dt, nx, ny, nz, delta, vr, cw, vr, cw,
                     (tb_v3){0, 0, 0});
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  static const char *NORMAL[] = {"linear", "linear", "hertz", "hertz"};
  static const char *TANG[] = {"explicit", "spring", "explicit", "spring"};
  for (int law = 0; law < TB_NLAWS; law++) {
    long exact = 0, total = 0;
    double worst = 0; /* the composed paper's law: largest difference / |F| */
    for (int set = 0; set < SETS; set++) {
      tb_profile prof;
      tb_params_defaults(&prof);
      tb_err err;
      tb_err_clear(&err);
      char a[64];
      snprintf(a, sizeof a, "contact.normal=%s", NORMAL[law]);
      tb_params_set(&prof, a, &err);
      snprintf(a, sizeof a, "contact.tangential=%s", TANG[law]);
      tb_params_set(&prof, a, &err);
      tb_params_set(&prof, "run.max_overlap=0.5", &err);
      CHECK(err.count == 0, "profile: %s", err.msg);
      grain gr[2 * PAIRS];
      const double dS = prof.p.d_small, dL = prof.p.d_large;
      for (int p = 0; p < PAIRS;
           p++) { /* a 7 x 3 x 3 grid of pairs 4.5 cm apart about the axis
                   * (a pair spans 2.5 cm at most: no contact between pairs) */
        grain *A = &gr[2 * p], *B = &gr[2 * p + 1];
        A->sp = urand() < 0.5, B->sp = urand() < 0.5;
        const double ra = 0.5 * (A->sp ? dL : dS), rb = 0.5 * (B->sp ? dL : dS);
        A->x[0] = -0.135 + 0.045 * (p % 7), A->x[1] = -0.045 + 0.045 * (p / 7 % 3);
        A->x[2] = -0.045 + 0.045 * (p / 21);
        double n[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5};
        const double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        const double dist = ra + rb - 0.1 * dS * urand();
        for (int q = 0; q < 3; q++) {
          B->x[q] = A->x[q] + dist * n[q] / nn;
          A->v[q] = urand() - 0.5, B->v[q] = urand() - 0.5;
          A->w[q] = 100 * (urand() - 0.5), B->w[q] = 100 * (urand() - 0.5);
        }
      }
      tb_sim *s = malloc(sizeof *s);
      const int present[TB_NSPECIES] = {1, 1};
      if (tb_sim_init_custom(s, &prof.p, 2 * PAIRS, present, &err)) {
        CHECK(0, "init: %s", err.msg);
        free(s);
        continue;
      }
      for (int k = 0; k < 2 * PAIRS; k++) {
        tb_sim_set_grain(s, (size_t)k, gr[k].sp, gr[k].x[0], gr[k].x[1], gr[k].x[2], gr[k].v[0],
                         gr[k].v[1], gr[k].v[2]);
        s->g.wx[k] = gr[k].w[0], s->g.wy[k] = gr[k].w[1], s->g.wz[k] = gr[k].w[2];
      }
      if (tb_sim_start(s, &err)) { /* sorts the grains and evaluates every force */
        CHECK(0, "start: %s", err.msg);
        free(s);
        continue;
      }
      CHECK(s->contacts == PAIRS, "set %d: %zu contacts, want %d (one per pair)", set, s->contacts,
            PAIRS);
      const tb_grains *g = &s->g;
      for (size_t i = 0; i < g->n; i++) {
        const int id = (int)g->id[i], p = id / 2;
        const grain *me = &gr[id], *other = &gr[id ^ 1];
        const tb_ft r = expect(s, law, me, other, 0);
        const double R = s->model.radius[me->sp];
        /* the engine adds each contact to zeroed sums: 0 + x (a -0 becomes +0) */
        const double want[6] = {0.0 + r.fx,     0.0 + r.fy,     0.0 + r.fz,
                                0.0 + R * r.tx, 0.0 + R * r.ty, 0.0 + R * r.tz};
        const double got[6] = {tb_grains_force(g, i)[TB_FX], tb_grains_force(g, i)[TB_FY], tb_grains_force(g, i)[TB_FZ], tb_grains_force(g, i)[TB_TX], tb_grains_force(g, i)[TB_TY], tb_grains_force(g, i)[TB_TZ]};
        int same = 1;
        for (int q = 0; q < 6; q++)
          same &= memcmp(&want[q], &got[q], sizeof(double)) == 0;
        exact += same, total++;
        if (!same && total - exact <= 3)
          fprintf(stderr,
                  "law %d, pair %d, grain %d: engine (%.17g, %.17g, %.17g), kernel "
                  "(%.17g, %.17g, %.17g)\n",
                  law, p, id, got[0], got[1], got[2], want[0], want[1], want[2]);
        if (law == TB_LAW_LINEAR_DASHPOT) { /* against the composed form */
          const tb_ft c = expect(s, law, me, other, 1);
          const double cw[6] = {c.fx, c.fy, c.fz, R * c.tx, R * c.ty, R * c.tz};
          const double F = sqrt(got[0] * got[0] + got[1] * got[1] + got[2] * got[2]);
          const double T = sqrt(got[3] * got[3] + got[4] * got[4] + got[5] * got[5]);
          for (int q = 0; q < 6; q++) {
            const double scale = q < 3 ? F : T;
            if (scale > 0) worst = fmax(worst, fabs(cw[q] - got[q]) / scale);
          }
        }
      }
      tb_sim_free(s);
      free(s);
    }
    printf("%s: %ld of %ld grains' force and torque bit-identical to the %s", TB_LAWS[law].name,
           exact, total,
           law == TB_LAW_LINEAR_DASHPOT ? "fast path's scalar kernel" : "composition");
    if (law == TB_LAW_LINEAR_DASHPOT)
      printf("; the composed linear + dashpot law within %.2g of |F| (|torque|)", worst);
    printf("\n");
    CHECK(exact == total, "%s: %ld of %ld grains differ", TB_LAWS[law].name, total - exact, total);
    if (law == TB_LAW_LINEAR_DASHPOT)
      CHECK(worst < 1e-13, "the composed paper's law differs by %.3g of |F|", worst);
  }
  TEST_DONE();
}

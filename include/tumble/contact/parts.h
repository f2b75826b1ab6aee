/* Contact laws as parts (as LAMMPS's granular sub-models and LIGGGHTS's contact-model templates):
 * a normal part (linear spring-dashpot, or Hertz with its damping ~ delta^(1/4)), a tangential
 * part (the paper's regularised Coulomb dashpot, a Cundall-Strack spring of constant stiffness, or
 * Mindlin's spring ~ sqrt(delta)) and a rolling part (none, or a torque against the relative
 * rolling), each a stateless kernel of its coefficients (tb_law_coef, derived once per pair by
 * contact/laws.c), with its history width and the LAMMPS sub-model it corresponds to
 * (tb_law_parts, for the export). A law is one (normal, tangential) composition, written once in
 * contact/law.inc over an arithmetic that its includer defines: here scalar doubles
 * (tb_law_compose, which pair blocks without a vector unit and the walls call), in
 * engine/pairs_general.inc the AVX-512 and AVX2 vectors. The rolling part is contact/rolling.inc,
 * the same way. So every part exists once, and every path computes the same bits
 * (tests/test_golden.c on every vector path; tests/test_contact_parts.c: the engine's pairs
 * against the scalar composition). The paper's law keeps its registered fast path
 * (tb_contact_kernel in laws.h and its vector twins in engine/pairs.c), which test_contact_parts
 * compares with the composed linear + dashpot law. How to add a part: docs/architecture.md. */
#ifndef TUMBLE_CONTACT_PARTS_H
#define TUMBLE_CONTACT_PARTS_H

#include <math.h>

/* Every part's coefficients of one pair, declared once: the struct (by value: simd lanes), the
 * index of each in the vector loops' tables (4 entries per coefficient, one per species pair:
 * engine/pairs.c builds them by this list) and the scalar loop's gathers. A new coefficient is
 * one entry here and its derivation in contact/laws.c (tb_law_coef_of). normal: k, gamma_n
 * (linear), kh, ch (Hertz); tangential: mu, g_t (dashpot), kt, gts (spring), kth, gth (Mindlin);
 * rolling: mu_r, g_r. */
#define TB_LAW_COEF_FIELDS(X)                                                                      \
  X(k) X(kh) X(gamma_n) X(ch) X(mu) X(g_t) X(kt) X(kth) X(gts) X(gth) X(mu_r) X(g_r)
typedef struct tb_law_coef {
#define TB_COEF_MEMBER(f) double f;
  TB_LAW_COEF_FIELDS(TB_COEF_MEMBER)
#undef TB_COEF_MEMBER
} tb_law_coef;
enum {
#define TB_COEF_INDEX(f) TB_COEF_##f,
  TB_LAW_COEF_FIELDS(TB_COEF_INDEX)
#undef TB_COEF_INDEX
  TB_NCOEF
};
/* table[4 * TB_COEF_f + a] = coef[a].f for the 4 species pairs a */
static inline void tb_law_coef_tables(const tb_law_coef coef[4], double table[4 * TB_NCOEF]) {
  for (int a = 0; a < 4; a++) {
#define TB_COEF_TABLE(f) table[4 * TB_COEF_##f + a] = coef[a].f;
    TB_LAW_COEF_FIELDS(TB_COEF_TABLE)
#undef TB_COEF_TABLE
  }
}
/* species pair a's coefficients from the tables (one gather per coefficient: a struct per lane
 * does not vectorise) */
static inline tb_law_coef tb_law_coef_at(const double *table, int a) {
  tb_law_coef c;
#define TB_COEF_GATHER(f) c.f = table[4 * TB_COEF_##f + a];
  TB_LAW_COEF_FIELDS(TB_COEF_GATHER)
#undef TB_COEF_GATHER
  return c;
}

typedef struct tb_v3 { /* a vector by value (the kernels keep no arrays: simd lanes) */
  double x, y, z;
} tb_v3;
typedef struct tb_ft { /* force on i, t (torque on i = R_i t), the spring's new displacement, */
  double fx, fy, fz, tx, ty, tz, xx, xy, xz;
  double fn; /* and the normal force (clamped), which the rolling part reads */
} tb_ft;

/* The scalar arithmetic of the shared bodies (law.inc, rolling.inc); undefined at the end of
 * this header, so a file that includes it defines its own (engine/pairs.c: the vectors'). */
#define MUL(a, b) ((a) * (b))
#define ADD(a, b) ((a) + (b))
#define SUB(a, b) ((a) - (b))
#define DIV(a, b) ((a) / (b))
#define SQRT(a) sqrt(a)
#define MAX(a, b) ((a) > (b) ? (a) : (b))
#define MIN(a, b) ((a) < (b) ? (a) : (b))
#define NEG(a) (-(a))
#define GT(a, b) ((a) > (b))
#define NEQ(a, b) ((a) != (b))
#define MAND(a, b) ((a) && (b))
#define BLEND(k, a, b) ((k) ? (b) : (a))
#define MASKZ_DIV(k, a, b) ((k) ? (a) / (b) : 0.0)

/* One contact of the composition (HERTZ, SPRING): n from j to i, overlap delta, the relative
 * velocity vr and R_i w_i + R_j w_j (cw) at the predicted velocities, ur, uw at the half-step ones
 * (the spring's increment), xi the spring's displacement. Constant flags: inlined, one copy per
 * law (TB_COMPOSE_LAW). */
static inline __attribute__((always_inline)) tb_ft
tb_law_compose(const int HERTZ, const int SPRING, tb_law_coef c, double dt, double nx, double ny,
               double nz, double delta, tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw, tb_v3 xi) {
  typedef double VD;
  typedef int VM;
  const double zero = 0.0, one = 1.0, vdt = dt;
  const double vrx = vr.x, vry = vr.y, vrz = vr.z, cwx = cw.x, cwy = cw.y, cwz = cw.z;
  const double CK = c.k, CKH = c.kh, CGN = c.gamma_n, CCH = c.ch, CMU = c.mu, CGT = c.g_t;
  const double CKT = c.kt, CKTH = c.kth, CGTS = c.gts, CGTH = c.gth;
#define LAW_SPRING_INPUTS                                                                          \
  const double hx = xi.x, hy = xi.y, hz = xi.z, urx = ur.x, ury = ur.y, urz = ur.z, uwx = uw.x,    \
               uwy = uw.y, uwz = uw.z;
#include "tumble/contact/law.inc"
#undef LAW_SPRING_INPUTS
  (void)xi, (void)ur, (void)uw, (void)vdt, (void)CK, (void)CKH, (void)CGN, (void)CCH, (void)CGT;
  (void)CKT, (void)CKTH, (void)CGTS, (void)CGTH;
  return (tb_ft){ADD(MUL(fn, nx), ftx), ADD(MUL(fn, ny), fty), ADD(MUL(fn, nz), ftz), tx, ty, tz,
                 ox, oy, oz, fn};
}

/* ---- rolling parts: a torque against the relative rolling (contact.rolling_friction) --------
 * none:    no torque (the default, and every shipped profile);
 * viscous: the torque on i (on j: minus it) of contact/rolling.inc: up to mu_r R* F_n against
 *          v_r = R* (w_i - w_j) x n, viscous (g_r v_r) below the limit. A part of its own,
 *          composed with any normal and tangential part by the caller (engine/pairs.c,
 *          engine/walls.c), which adds it to the two grains' torques only when the rolling part
 *          is on, so the shipped laws keep their bits. Its inputs: the coefficients, the clamped
 *          normal force, the normal, the relative rotation and R*. */
static inline tb_v3 tb_rolling_viscous(const tb_law_coef *c, double fn, double nx, double ny,
                                       double nz, tb_v3 dw, double rstar) {
  typedef double VD;
  typedef int VM;
  const double zero = 0.0, one = 1.0, RMU = c->mu_r, RGR = c->g_r;
  const double dwx = dw.x, dwy = dw.y, dwz = dw.z;
#include "tumble/contact/rolling.inc"
  return (tb_v3){trx, try_, trz};
}

#undef MUL
#undef ADD
#undef SUB
#undef DIV
#undef SQRT
#undef MAX
#undef MIN
#undef NEG
#undef GT
#undef NEQ
#undef MAND
#undef BLEND
#undef MASKZ_DIV

/* The four laws: one composition each. linear_dashpot is the paper's law in the composed form
 * (its fast path is tb_contact_kernel); the others run through the compositions everywhere. */
#define TB_COMPOSE_LAW(NAME, HERTZ, SPRING)                                                        \
  static inline tb_ft tb_law_##NAME(tb_law_coef c, double dt, double nx, double ny, double nz,     \
                                    double delta, tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw,          \
                                    tb_v3 xi) {                                                    \
    return tb_law_compose(HERTZ, SPRING, c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);            \
  }
TB_COMPOSE_LAW(linear_dashpot, 0, 0)
TB_COMPOSE_LAW(linear_spring, 0, 1)
TB_COMPOSE_LAW(hertz_dashpot, 1, 0)
TB_COMPOSE_LAW(hertz_mindlin, 1, 1)

/* The registry: a law's id from its parts (contact.normal, contact.tangential = spring or a
 * dashpot treatment), its name, its history width (doubles per contact) and its LAMMPS
 * pair_style granular sub-models. */
typedef enum {
  TB_LAW_LINEAR_DASHPOT = 0,
  TB_LAW_LINEAR_SPRING = 1,
  TB_LAW_HERTZ_DASHPOT = 2,
  TB_LAW_HERTZ_MINDLIN = 3,
  TB_NLAWS = 4
} tb_law_id;
typedef struct tb_law_parts {
  const char *name, *normal, *tangential;
  int history;        /* doubles of per-contact state */
  const char *lammps; /* pair_style granular sub-models, with tumble's coefficient names */
} tb_law_parts;
static const tb_law_parts TB_LAWS[TB_NLAWS] = {
    {"linear + dashpot (the paper's)", "linear", "dashpot", 0,
     "hooke k gamma_n damping velocity tangential linear_nohistory gamma_t/gamma_n mu"},
    {"linear + tangential spring", "linear", "spring", 3,
     "hooke k gamma_n damping velocity tangential linear_history kt gts/gamma_n mu"},
    {"Hertz + dashpot", "hertz", "dashpot", 0,
     "hertz/material E e nu damping tsuji tangential linear_nohistory gamma_t/gamma_n mu"},
    {"Hertz-Mindlin", "hertz", "mindlin", 3,
     "hertz/material E e nu damping tsuji tangential mindlin NULL gth/ch mu"},
};
/* normal: 1 for Hertz; spring: 1 for a tangential spring (Mindlin's with Hertz) */
static inline tb_law_id tb_law_of(int hertz, int spring) {
  return (tb_law_id)(2 * (hertz != 0) + (spring != 0));
}

/* The one dispatch on a law's id: a switch with one statement DO(LAWFN, HERTZ, SPRING) per
 * composition above (HERTZ, SPRING: its parts, constants), the paper's law (linear + dashpot) the
 * default. tb_law_eval, the pair pass's loops (engine/pairs.c) and the walls' batch
 * (engine/walls.c) all switch through it, once outside their loops over contacts, so a new
 * composition is one more case here. */
#define TB_LAW_SWITCH(id, DO)                                                                      \
  switch (id) {                                                                                    \
  case TB_LAW_LINEAR_SPRING:                                                                       \
    DO(tb_law_linear_spring, 0, 1) break;                                                          \
  case TB_LAW_HERTZ_MINDLIN:                                                                       \
    DO(tb_law_hertz_mindlin, 1, 1) break;                                                          \
  case TB_LAW_HERTZ_DASHPOT:                                                                       \
    DO(tb_law_hertz_dashpot, 1, 0) break;                                                          \
  default:                                                                                         \
    DO(tb_law_linear_dashpot, 0, 0) break;                                                         \
  }

/* One contact of law id (a switch: callers that loop over contacts switch once outside). */
static inline tb_ft tb_law_eval(tb_law_id id, tb_law_coef c, double dt, double nx, double ny,
                                double nz, double delta, tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw,
                                tb_v3 xi) {
#define TB_LAW_EVAL(LAWFN, HERTZ, SPRING) return LAWFN(c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
  TB_LAW_SWITCH(id, TB_LAW_EVAL)
#undef TB_LAW_EVAL
}

#endif

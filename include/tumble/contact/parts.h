/* Contact laws as parts (as LAMMPS's granular sub-models and LIGGGHTS's contact-model templates):
 * a normal part (linear spring-dashpot, or Hertz with its damping ~ delta^(1/4)), and a
 * tangential part (the paper's regularised Coulomb dashpot, a Cundall-Strack spring of constant
 * stiffness, or Mindlin's spring ~ sqrt(delta)), each a stateless inline kernel of its
 * coefficients (tb_law_coef, derived once per pair by contact/laws.c), with its history width
 * and the LAMMPS sub-model it corresponds to (tb_law_parts, for the export). A law is one
 * (normal, tangential) composition, generated once below (TB_COMPOSE_LAW); pair blocks and walls
 * call the same composition. The paper's law keeps its registered fast path (tb_contact_kernel
 * in laws.h and its AVX-512 twin in engine/pairs.c), which tests/test_contact_parts.c compares
 * with the composed linear + dashpot law on random contacts.
 *
 * Each part does the operations of the one general kernel it replaced, in the same order, so the
 * laws keep their bits (tests/test_golden.c): e.g. the linear part's k delta is what
 * (k + kh sqrt(delta)) delta gave with kh = 0. */
#ifndef TUMBLE_CONTACT_PARTS_H
#define TUMBLE_CONTACT_PARTS_H

#include <math.h>

typedef struct tb_law_coef { /* every part's coefficients of one pair, by value (simd lanes) */
  double k, kh, gamma_n, ch, mu, g_t, kt, kth, gts, gth;
  double mu_r, g_r; /* the rolling part's (contact.rolling_friction, rolling_gamma) */
} tb_law_coef;

typedef struct tb_v3 { /* a vector by value (the kernels keep no arrays: simd lanes) */
  double x, y, z;
} tb_v3;
typedef struct tb_ft { /* force on i, t (torque on i = R_i t), the spring's new displacement, */
  double fx, fy, fz, tx, ty, tz, xx, xy, xz;
  double fn; /* and the normal force (clamped), which the rolling part reads */
} tb_ft;

/* The contact's geometry and kinematics, what every part reads. n: unit normal from j to i;
 * delta > 0: overlap; sd = sqrt(delta), qd = sqrt(sd); s: the contact point's relative velocity
 * at the predicted velocities (v_i - v_j - (R_i w_i + R_j w_j) x n), vn = s.n, vs = s - vn n its
 * tangential part; u: the same at the half-step velocities (the drift's: the spring's increment).
 */
typedef struct tb_contact_kin {
  double nx, ny, nz, delta, sd, qd, vn, vsx, vsy, vsz, ux, uy, uz;
} tb_contact_kin;

/* ---- normal parts: the force before the clamp F_n >= 0 ---------------------------------------
 * linear: F_n = k delta - gamma_n vn          (LAMMPS granular: hooke k gamma_n, damping velocity)
 * hertz:  F_n = kh sqrt(d) d - ch d^(1/4) vn  (hertz/material E e nu, damping ~ Tsuji's; ch from
 *         the dimensionless impact so that the rebound is e exactly, contact/laws.c) */
static inline double tb_normal_linear(const tb_law_coef *c, const tb_contact_kin *k) {
  return c->k * k->delta - c->gamma_n * k->vn;
}
static inline double tb_normal_hertz(const tb_law_coef *c, const tb_contact_kin *k) {
  return c->kh * k->sd * k->delta - c->ch * k->qd * k->vn;
}

/* ---- tangential parts: the force F_t and the new spring displacement ------------------------
 * dashpot: F_t = -min(g_t |vs|, mu F_n) vs/|vs|   (the paper's; LAMMPS linear_nohistory; no
 * history) spring:  Cundall-Strack, F_t = -kt xi - gts vs    (linear_history kt gts/gamma_n mu; 3
 * doubles) mindlin: the same with kt = kth sqrt(d), damping gth d^(1/4) (mindlin NULL x mu; 3
 * doubles) The spring's displacement is first turned into the current tangent plane at its length,
 * then incremented by dt u_t, and set onto the Coulomb limit when it slides (xi = -(F_t + g
 * vs)/kt). */
static inline tb_v3 tb_tangential_dashpot(const tb_law_coef *c, const tb_contact_kin *k,
                                          double fn) {
  const double cap = c->mu * fn;
  const double vs = sqrt(k->vsx * k->vsx + k->vsy * k->vsy + k->vsz * k->vsz);
  const double visc = c->g_t * vs;
  const double ft_over_vs = vs > 0.0 ? (visc < cap ? visc : cap) / (vs > 0.0 ? vs : 1.0) : 0.0;
  return (tb_v3){-ft_over_vs * k->vsx, -ft_over_vs * k->vsy, -ft_over_vs * k->vsz};
}

/* The spring with stiffness kt and damping gt (the spring and Mindlin parts below); xi in, xo
 * out. */
static inline tb_v3 tb_tangential_spring_with(double kt, double gt, double mu, double fn,
                                              const tb_contact_kin *k, tb_v3 xi, double dt,
                                              tb_v3 *xo) {
  const double nx = k->nx, ny = k->ny, nz = k->nz;
  const double cap = mu * fn;
  /* the displacement in the current tangent plane, at its length */
  const double xn = xi.x * nx + xi.y * ny + xi.z * nz;
  const double old2 = xi.x * xi.x + xi.y * xi.y + xi.z * xi.z;
  double ex = xi.x - xn * nx, ey = xi.y - xn * ny, ez = xi.z - xn * nz;
  const double new2 = ex * ex + ey * ey + ez * ez;
  const double r = new2 > 0.0 && new2 != old2 ? sqrt(old2 / (new2 > 0.0 ? new2 : 1.0)) : 1.0;
  ex *= r, ey *= r, ez *= r;
  /* the contact point's tangential motion over the step, at the drift's velocities */
  const double un = k->ux * nx + k->uy * ny + k->uz * nz;
  ex += dt * (k->ux - un * nx), ey += dt * (k->uy - un * ny), ez += dt * (k->uz - un * nz);
  double ftx = -kt * ex - gt * k->vsx, fty = -kt * ey - gt * k->vsy, ftz = -kt * ez - gt * k->vsz;
  const double f2 = ftx * ftx + fty * fty + ftz * ftz;
  /* sliding: onto the Coulomb limit (f2 > cap^2 >= 0, so f2 > 0), the spring with it */
  const double c2 = cap * cap;
  const double q = f2 > c2 ? cap / sqrt(f2 > c2 ? f2 : 1.0) : 1.0;
  ftx *= q, fty *= q, ftz *= q;
  const double ik = kt > 0.0 ? 1.0 / (kt > 0.0 ? kt : 1.0) : 0.0;
  xo->x = f2 > c2 ? -(ftx + gt * k->vsx) * ik : ex;
  xo->y = f2 > c2 ? -(fty + gt * k->vsy) * ik : ey;
  xo->z = f2 > c2 ? -(ftz + gt * k->vsz) * ik : ez;
  return (tb_v3){ftx, fty, ftz};
}
static inline tb_v3 tb_tangential_spring(const tb_law_coef *c, const tb_contact_kin *k, double fn,
                                         tb_v3 xi, double dt, tb_v3 *xo) {
  return tb_tangential_spring_with(c->kt, c->gts, c->mu, fn, k, xi, dt, xo);
}
static inline tb_v3 tb_tangential_mindlin(const tb_law_coef *c, const tb_contact_kin *k, double fn,
                                          tb_v3 xi, double dt, tb_v3 *xo) {
  return tb_tangential_spring_with(c->kth * k->sd, c->gth * k->qd, c->mu, fn, k, xi, dt, xo);
}

/* ---- rolling parts: a torque against the relative rolling (contact.rolling_friction) --------
 * none:    no torque (the default, and every shipped profile);
 * viscous: the torque on i (on j: minus it) of contact/rolling.inc, the one body the scalar and
 *          vector paths share: up to mu_r R* F_n against v_r = R* (w_i - w_j) x n, viscous
 *          (g_r v_r) below the limit. A law part of its own, composed with any normal and
 *          tangential part by the caller (engine/pairs.c, engine/walls.c), which adds it to the
 *          two grains' torques only when the rolling part is on, so the shipped laws keep their
 *          bits. Each part's signature: the coefficients, the clamped normal force, the normal,
 *          the relative rotation and R*. */
static inline tb_v3 tb_rolling_viscous(const tb_law_coef *c, double fn, double nx, double ny,
                                       double nz, tb_v3 dw, double rstar) {
  typedef double VD;
  typedef int VM;
  const double zero = 0.0, one = 1.0, RMU = c->mu_r, RGR = c->g_r;
  const double dwx = dw.x, dwy = dw.y, dwz = dw.z;
#define MUL(a, b) ((a) * (b))
#define ADD(a, b) ((a) + (b))
#define SUB(a, b) ((a) - (b))
#define SQRT(a) sqrt(a)
#define MIN(a, b) ((a) < (b) ? (a) : (b))
#define NEG(a) (-(a))
#define GT(a, b) ((a) > (b))
#define BLEND(k, a, b) ((k) ? (b) : (a))
#define MASKZ_DIV(k, a, b) ((k) ? (a) / (b) : 0.0)
#include "tumble/contact/rolling.inc"
#undef MUL
#undef ADD
#undef SUB
#undef SQRT
#undef MIN
#undef NEG
#undef GT
#undef BLEND
#undef MASKZ_DIV
  return (tb_v3){trx, try_, trz};
}

/* The kinematics of one contact: n from the separation (dx, dy, dz) at distance dist, the
 * relative velocity vr and R_i w_i + R_j w_j (cw) at the predicted velocities, ur, uw at the
 * half-step ones. */
static inline tb_contact_kin tb_contact_kinematics(double nx, double ny, double nz, double delta,
                                                   tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw) {
  tb_contact_kin k;
  k.nx = nx, k.ny = ny, k.nz = nz, k.delta = delta;
  k.sd = sqrt(delta), k.qd = sqrt(k.sd);
  const double sx = vr.x - (cw.y * nz - cw.z * ny);
  const double sy = vr.y - (cw.z * nx - cw.x * nz);
  const double sz = vr.z - (cw.x * ny - cw.y * nx);
  k.vn = sx * nx + sy * ny + sz * nz;
  k.vsx = sx - k.vn * nx, k.vsy = sy - k.vn * ny, k.vsz = sz - k.vn * nz;
  k.ux = ur.x - (uw.y * nz - uw.z * ny);
  k.uy = ur.y - (uw.z * nx - uw.x * nz);
  k.uz = ur.z - (uw.x * ny - uw.y * nx);
  return k;
}

/* A composition: the normal part's force clamped at 0, the tangential part's, and the torque
 * t = F_t x n (on i: R_i t, on j: R_j t). HIST: the tangential part keeps a displacement. */
#define TB_COMPOSE_LAW(NAME, NORMAL, TANGENTIAL, HIST)                                             \
  static inline tb_ft tb_law_##NAME(tb_law_coef c_, double dt, double nx, double ny, double nz,    \
                                    double delta, tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw,          \
                                    tb_v3 xi) {                                                    \
    const tb_law_coef *c = &c_;                                                                    \
    const tb_contact_kin k = tb_contact_kinematics(nx, ny, nz, delta, vr, cw, ur, uw);             \
    double fn = NORMAL(c, &k);                                                                     \
    fn = fn > 0.0 ? fn : 0.0;                                                                      \
    tb_v3 xo = {0.0, 0.0, 0.0};                                                                    \
    const tb_v3 ft = TB_TANGENTIAL_CALL_##HIST(TANGENTIAL, c, &k, fn, xi, dt, &xo);                \
    (void)xi, (void)dt;                                                                            \
    return (tb_ft){fn * nx + ft.x,                                                                 \
                   fn * ny + ft.y,                                                                 \
                   fn * nz + ft.z,                                                                 \
                   ft.y * nz - ft.z * ny,                                                          \
                   ft.z * nx - ft.x * nz,                                                          \
                   ft.x * ny - ft.y * nx,                                                          \
                   xo.x,                                                                           \
                   xo.y,                                                                           \
                   xo.z,                                                                           \
                   fn};                                                                            \
  }
#define TB_TANGENTIAL_CALL_0(T, c, k, fn, xi, dt, xo) T(c, k, fn)
#define TB_TANGENTIAL_CALL_1(T, c, k, fn, xi, dt, xo) T(c, k, fn, xi, dt, xo)

/* The four laws. linear_dashpot is the paper's law in the composed form (its fast path is
 * tb_contact_kernel); the others run through the compositions everywhere. */
TB_COMPOSE_LAW(linear_dashpot, tb_normal_linear, tb_tangential_dashpot, 0)
TB_COMPOSE_LAW(linear_spring, tb_normal_linear, tb_tangential_spring, 1)
TB_COMPOSE_LAW(hertz_dashpot, tb_normal_hertz, tb_tangential_dashpot, 0)
TB_COMPOSE_LAW(hertz_mindlin, tb_normal_hertz, tb_tangential_mindlin, 1)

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

/* One contact of law id (a switch: callers that loop over contacts switch once outside). */
static inline tb_ft tb_law_eval(tb_law_id id, tb_law_coef c, double dt, double nx, double ny,
                                double nz, double delta, tb_v3 vr, tb_v3 cw, tb_v3 ur, tb_v3 uw,
                                tb_v3 xi) {
  switch (id) {
  case TB_LAW_LINEAR_SPRING:
    return tb_law_linear_spring(c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
  case TB_LAW_HERTZ_DASHPOT:
    return tb_law_hertz_dashpot(c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
  case TB_LAW_HERTZ_MINDLIN:
    return tb_law_hertz_mindlin(c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
  default:
    return tb_law_linear_dashpot(c, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
  }
}

#endif

/* Contact laws of SPEC §2 as static inline kernels of plain values and a const parameter struct.
 *   normal:     F_n = k delta + gamma_n ddelta/dt, clamped F_n >= 0   (spring-dashpot, no
 * attraction) tangential: F_t = min(mu F_n, g |v_s|) opposite to the sliding velocity v_s of the
 * contact point where g is the tangential viscosity after the chosen treatment of the stiff dashpot
 * (one kernel for all three: the choice is made once, when the per-pair table is built): explicit
 * g = gamma_t                       (as printed, the default: chatters when gamma_t dt/m_t > 2,
 * bounded by mu F_n, and is the closest to the converged law on the bed, docs/accuracy.md) implicit
 * g = gamma_t / (1 + Z gamma_t dt/m_t) (backward-Euler update of linear damping) limited   g =
 * min(gamma_t, m_t/(Z dt))          (never more than stops sliding in Z steps) with m_t = 2/7 m_eff
 * the tangential effective mass of two solid spheres (I = m d^2/10) and Z = contact.coordination
 * (6). Z = 1 is exact for one contact, but a grain's spin is shared by all its contacts: with z
 * sticking contacts the step sees about z times the damping and chatters (a bed never comes to
 * rest; tests/test_rest.c); Z bounds the sum for z up to ~2.8 Z. Pair stiffness (Taberlet &
 * Richard, PRE, §II.B, with the correction of SPEC §2): corrected k = k0 Reff/R0 with gamma_n from
 * the wanted restitution; printed k = k0 R0/Reff, gamma_n = gamma0 Reff^2/R0^2. 1/Reff = 1/Ri +
 * 1/Rj, Reff = Ri against a wall. */
#ifndef TUMBLE_CONTACT_H
#define TUMBLE_CONTACT_H

#include <math.h>

#include "tumble/model/params.h"

typedef struct tb_pair_law {
  double k;       /* N/m, normal stiffness */
  double gamma_n; /* kg/s, normal damping */
  double mu;      /* friction coefficient */
  double g_t;     /* kg/s, tangential viscosity used by the kernel (after the stable treatment) */
  /* derived, for reports and tests */
  double r_eff;        /* m */
  double m_eff;        /* kg */
  double m_t;          /* kg, 2/7 m_eff */
  double zeta;         /* damping ratio gamma_n / (2 sqrt(k m_eff)) */
  double restitution;  /* e of this law with the clamp F_n >= 0: exp(-u (pi - 2 atan u)),
                          u = zeta / sqrt(1 - zeta^2) (Schwager & Poschel 2008) */
  double contact_time; /* s, pi / (omega0 sqrt(1 - zeta^2)) */
  double stiff_ratio;  /* gamma_t dt / m_t: explicit damping is unstable above 2 */
  int present;         /* this pair type can occur in the scene */
  /* the general laws (contact.normal = hertz, contact.tangential = spring): forces.c's general
   * kernel evaluates F_n = (k + kh sqrt(d)) d - (gamma_n + ch d^(1/4)) v_n, so the linear law has
   * kh = ch = 0 and Hertz k = gamma_n = 0; the spring's k_t = kt + kth sqrt(d) and its damping
   * gamma_t = gts + gth d^(1/4) likewise */
  double kh;           /* N/m^1.5, 4/3 E* sqrt(R*) (Hertz) */
  double ch;           /* kg/(s m^0.25), C of the Hertz damping C d^(1/4): c(e) sqrt(m* kh) */
  double kt;           /* N/m, tangential spring stiffness (linear normal law: kt_ratio k) */
  double kth;          /* N/m^1.5, Mindlin's 8 G* sqrt(R*) (Hertz) */
  double gts;          /* kg/s, the spring's damping (linear: gamma_n sqrt(kt/k)) */
  double gth;          /* kg/(s m^0.25), the same for Hertz: ch sqrt(kth / (1.5 kh)) */
  double impact_speed; /* m/s, the speed at which a Hertz law's contact time is given */
  double peak_overlap; /* m, the largest overlap of an impact at impact_speed (Hertz) */
  double linear_time;  /* s, the contact time the linear law of the profile would have */
} tb_pair_law;

typedef struct tb_contact_model {
  int tangential;              /* tb_tangential_mode */
  int normal;                  /* tb_normal_law */
  int history;                 /* 1: the tangential spring keeps a displacement per contact */
  int general;                 /* 1: forces.c uses the general kernel (any law but the paper's) */
  double hertz_c;              /* the dimensionless Hertz damping that gives the set e */
  double radius[TB_NSPECIES];  /* m, each species' nominal radius */
  double poly;                 /* grains.polydispersity: radii in radius (1 +- poly), each grain's
                                * mass and inertia its own; the pair and wall laws stay those of
                                * the nominal radii (k, gamma_n: e varies by about +-1 % at 5 %) */
  double mass[TB_NSPECIES];    /* kg */
  double inertia[TB_NSPECIES]; /* kg m^2, m d^2 / 10 */
  tb_pair_law pair[TB_NSPECIES][TB_NSPECIES];
  tb_pair_law wall[TB_NSPECIES];  /* the cylinder */
  tb_pair_law plate[TB_NSPECIES]; /* the end plates: the cylinder's law with drum.plate_mu */
  double dt; /* s */
} tb_contact_model;

/* Build the per-pair table and dt. present[s] says which species the scene holds. */
void tb_contact_model_init(tb_contact_model *m, const tb_params *p, const int present[TB_NSPECIES]);
/* The damped Hertz impact in units of its own scales (u = d / X, s = t / T with
 * X = (v^2 m/kh)^(2/5), T = sqrt(m/kh) X^(-1/4)): u'' = -(u^1.5 + c u^0.25 u'), u(0) = 0,
 * u'(0) = 1, to the instant the force returns to zero (F_n >= 0). Gives the restitution, the
 * contact time s_c, the peak overlap and the peak force (in units of kh X^1.5). */
void tb_hertz_impact(double c, double *e, double *s_c, double *u_max, double *f_max);
/* The c that gives restitution e (bisection on tb_hertz_impact); -1 if e cannot be reached. */
double tb_hertz_damping_for(double e);
/* Fill k, gamma_n and the derived values of one pair (g_t and stiff_ratio need dt: see init). */
void tb_pair_law_derive(tb_pair_law *law, const tb_params *p, double r_eff, double m_eff);

/* One contact. Inputs: n unit normal from j to i, delta > 0 overlap (m), vr = v_i - v_j (m/s),
 * cw = R_i w_i + R_j w_j (m/s; R_i w_i against a wall). Output: force on i (f, N; the force on j is
 * -f) and t (N) such that the torque on i is R_i t and on j is R_j t. Returns F_n. */
static inline double tb_contact_kernel(const tb_pair_law *law, double nx, double ny, double nz,
                                       double delta, double vrx, double vry, double vrz, double cwx,
                                       double cwy, double cwz, double f[3], double t[3]) {
  /* velocity of i's contact point relative to j's: vr - cw x n */
  const double sx = vrx - (cwy * nz - cwz * ny);
  const double sy = vry - (cwz * nx - cwx * nz);
  const double sz = vrz - (cwx * ny - cwy * nx);
  const double vn = sx * nx + sy * ny + sz * nz; /* < 0 while approaching: ddelta/dt = -vn */
  double fn = law->k * delta - law->gamma_n * vn;
  fn = fn > 0.0 ? fn : 0.0;
  const double vsx = sx - vn * nx, vsy = sy - vn * ny, vsz = sz - vn * nz;
  const double vs = sqrt(vsx * vsx + vsy * vsy + vsz * vsz);
  double ft_over_vs = 0.0; /* F_t / |v_s| */
  if (vs > 0.0) {
    const double cap = law->mu * fn;
    const double visc = law->g_t * vs;
    ft_over_vs = (visc < cap ? visc : cap) / vs;
  }
  f[0] = fn * nx - ft_over_vs * vsx;
  f[1] = fn * ny - ft_over_vs * vsy;
  f[2] = fn * nz - ft_over_vs * vsz;
  /* t = F_t (n x s_hat) */
  t[0] = ft_over_vs * (ny * vsz - nz * vsy);
  t[1] = ft_over_vs * (nz * vsx - nx * vsz);
  t[2] = ft_over_vs * (nx * vsy - ny * vsx);
  return fn;
}

/* One contact of the general laws (any but the paper's linear spring-dashpot with its dashpot
 * friction, which the vector kernel of forces.c evaluates): the same inputs as tb_contact_kernel,
 * the relative velocity of the contact point (vr, cw) at the predicted velocities of the force
 * evaluation (for the dashpots) and (ur, uw) at the half-step velocities (the ones the drift
 * moved the grains with, for the spring's displacement: its increment is then the motion of the
 * contact point over the step), dt, and xi, the contact's spring displacement (m; when
 * spring = 1 the new one is returned in xx, xy, xz).
 *   normal:  F_n = (k + kh sqrt(d)) d - (gamma_n + ch d^(1/4)) v_n, clamped F_n >= 0
 *   dashpot: F_t = -min(g_t |v_s|, mu F_n) v_s / |v_s|
 *   spring:  xi is first turned into the contact's tangent plane at its length (the contact has
 *            rotated since the last step: xi - (xi.n) n, rescaled), then xi += dt u_s,
 *            F_t = -k_t xi - gamma_t v_s with k_t = kt + kth sqrt(d), gamma_t = gts + gth d^(1/4);
 *            above mu F_n, F_t is scaled onto the Coulomb limit and xi set to the displacement
 *            that gives it (xi = -(F_t + gamma_t v_s) / k_t), as in Cundall & Strack and LAMMPS's
 *            granular pair style. */
typedef struct tb_law_coef { /* the coefficients tb_contact_general reads, by value */
  double k, kh, gamma_n, ch, mu, g_t, kt, kth, gts, gth;
} tb_law_coef;

static inline tb_law_coef tb_law_coef_of(const tb_pair_law *l) {
  return (tb_law_coef){l->k,   l->kh, l->gamma_n, l->ch,  l->mu,
                       l->g_t, l->kt, l->kth,     l->gts, l->gth};
}

/* spring = 1: xi is the contact's displacement (read and written); 0: the dashpot friction (xi is
 * not touched). Branch-free (selects), so that forces.c evaluates it 8 contacts per vector. */
typedef struct tb_v3 { /* a vector by value (the general kernel keeps no arrays: simd lanes) */
  double x, y, z;
} tb_v3;
typedef struct tb_ft { /* force on i, t (torque on i = R_i t), the spring's new displacement */
  double fx, fy, fz, tx, ty, tz, xx, xy, xz;
} tb_ft;

static inline tb_ft tb_contact_general(tb_law_coef law_, int spring, double dt, double nx,
                                       double ny, double nz, double delta, tb_v3 vr_, tb_v3 cw_,
                                       tb_v3 ur_, tb_v3 uw_, tb_v3 xi_) {
  const tb_law_coef *law = &law_;
  const double xi[3] = {xi_.x, xi_.y, xi_.z};
  double xo[3] = {0.0, 0.0, 0.0};
  const double vr[3] = {vr_.x, vr_.y, vr_.z}, cw[3] = {cw_.x, cw_.y, cw_.z};
  const double ur[3] = {ur_.x, ur_.y, ur_.z}, uw[3] = {uw_.x, uw_.y, uw_.z};
  const double sx = vr[0] - (cw[1] * nz - cw[2] * ny);
  const double sy = vr[1] - (cw[2] * nx - cw[0] * nz);
  const double sz = vr[2] - (cw[0] * ny - cw[1] * nx);
  const double vn = sx * nx + sy * ny + sz * nz;
  const double sd = sqrt(delta), qd = sqrt(sd);
  double fn = (law->k + law->kh * sd) * delta - (law->gamma_n + law->ch * qd) * vn;
  fn = fn > 0.0 ? fn : 0.0;
  const double vsx = sx - vn * nx, vsy = sy - vn * ny, vsz = sz - vn * nz;
  double ftx, fty, ftz;
  const double cap = law->mu * fn;
  if (spring) {
    /* the displacement in the current tangent plane, at its length */
    const double xn = xi[0] * nx + xi[1] * ny + xi[2] * nz;
    const double old2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    double ex = xi[0] - xn * nx, ey = xi[1] - xn * ny, ez = xi[2] - xn * nz;
    const double new2 = ex * ex + ey * ey + ez * ez;
    const double r = new2 > 0.0 && new2 != old2 ? sqrt(old2 / (new2 > 0.0 ? new2 : 1.0)) : 1.0;
    ex *= r, ey *= r, ez *= r;
    /* the contact point's tangential motion over the step, at the drift's velocities */
    const double ux = ur[0] - (uw[1] * nz - uw[2] * ny);
    const double uy = ur[1] - (uw[2] * nx - uw[0] * nz);
    const double uz = ur[2] - (uw[0] * ny - uw[1] * nx);
    const double un = ux * nx + uy * ny + uz * nz;
    ex += dt * (ux - un * nx), ey += dt * (uy - un * ny), ez += dt * (uz - un * nz);
    const double kt = law->kt + law->kth * sd, gt = law->gts + law->gth * qd;
    ftx = -kt * ex - gt * vsx, fty = -kt * ey - gt * vsy, ftz = -kt * ez - gt * vsz;
    const double f2 = ftx * ftx + fty * fty + ftz * ftz;
    /* sliding: onto the Coulomb limit (f2 > cap^2 >= 0, so f2 > 0), the spring with it */
    const double c2 = cap * cap;
    const double q = f2 > c2 ? cap / sqrt(f2 > c2 ? f2 : 1.0) : 1.0;
    ftx *= q, fty *= q, ftz *= q;
    const double ik = kt > 0.0 ? 1.0 / (kt > 0.0 ? kt : 1.0) : 0.0;
    xo[0] = f2 > c2 ? -(ftx + gt * vsx) * ik : ex;
    xo[1] = f2 > c2 ? -(fty + gt * vsy) * ik : ey;
    xo[2] = f2 > c2 ? -(ftz + gt * vsz) * ik : ez;
  } else {
    const double vs = sqrt(vsx * vsx + vsy * vsy + vsz * vsz);
    const double visc = law->g_t * vs;
    const double ft_over_vs = vs > 0.0 ? (visc < cap ? visc : cap) / (vs > 0.0 ? vs : 1.0) : 0.0;
    ftx = -ft_over_vs * vsx, fty = -ft_over_vs * vsy, ftz = -ft_over_vs * vsz;
  }
  /* t = F_t x n: the torque on i is R_i t, on j R_j t */
  return (tb_ft){fn * nx + ftx,
                 fn * ny + fty,
                 fn * nz + ftz,
                 fty * nz - ftz * ny,
                 ftz * nx - ftx * nz,
                 ftx * ny - fty * nx,
                 xo[0],
                 xo[1],
                 xo[2]};
}

#endif

/* Contact laws of SPEC §2 as static inline kernels of plain values and a const parameter struct.
 *   normal:     F_n = k delta + gamma_n ddelta/dt, clamped F_n >= 0   (spring-dashpot, no
 * attraction) tangential: F_t = min(mu F_n, g |v_s|) opposite to the sliding velocity v_s of the
 * contact point where g is the tangential viscosity after the chosen treatment of the stiff dashpot
 * (one kernel for all three: the choice is made once, when the per-pair table is built): explicit
 * g = gamma_t                       (as printed, the default: chatters when gamma_t dt/m_t > 2,
 * bounded by mu F_n, and is the closest to the converged law on the bed, docs/accuracy.md) implicit g =
 * gamma_t / (1 + Z gamma_t dt/m_t) (backward-Euler update of linear damping) limited   g =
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

#include "tumble/params.h"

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
} tb_pair_law;

typedef struct tb_contact_model {
  int tangential;              /* tb_tangential_mode */
  double radius[TB_NSPECIES];  /* m */
  double mass[TB_NSPECIES];    /* kg */
  double inertia[TB_NSPECIES]; /* kg m^2, m d^2 / 10 */
  tb_pair_law pair[TB_NSPECIES][TB_NSPECIES];
  tb_pair_law wall[TB_NSPECIES];
  double dt; /* s */
} tb_contact_model;

/* Build the per-pair table and dt. present[s] says which species the scene holds. */
void tb_contact_model_init(tb_contact_model *m, const tb_params *p, const int present[TB_NSPECIES]);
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

#endif

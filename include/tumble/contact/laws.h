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

#include "tumble/contact/parts.h"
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
  /* the general laws (contact.normal = hertz, contact.tangential = spring): pairs.c's general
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
  /* the rolling part (parts.h, contact/rolling.inc; 0: none) */
  double mu_r;         /* rolling friction: the torque's limit is mu_r R* F_n */
  double g_r;          /* kg/s, its viscosity below the limit: min(rolling_gamma,
                        * m_r / (coordination dt)), stable as explicit */
  double m_r;          /* kg, the rolling velocity's effective mass 1/(R*^2 (1/I_i + 1/I_j)) */
} tb_pair_law;

typedef struct tb_contact_model {
  int tangential;              /* tb_tangential_mode */
  int normal;                  /* tb_normal_law */
  int history;                 /* 1: the tangential spring keeps a displacement per contact */
  int history_width;           /* doubles of it per contact: the registry's (TB_LAWS[law]) */
  int general;                 /* 1: not the paper's law: pairs and walls use the composition */
  int rolling;                 /* 1: the rolling part is on (contact.rolling_friction > 0) */
  tb_law_id law;               /* the composition (parts.h) of contact.normal and .tangential */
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
  double dt;                      /* s */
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

/* The paper's law, its registered fast path (engine/pairs.c has the AVX-512 twin, the same
 * operations in the same order; tests/test_contact_parts.c checks them against each other and
 * against the composed linear + dashpot law of parts.h). One contact: n unit normal from j to i,
 * delta > 0 overlap (m), vr = v_i - v_j (m/s), cw = R_i w_i + R_j w_j (m/s; R_i w_i against a
 * wall), with the pair's k, gamma_n, mu and g_t. Returns the force on i (the force on j is -f)
 * and t such that the torque on i is R_i t and on j is R_j t: t = F_t (n x s_hat). */
typedef struct tb_paper_law { /* the four coefficients of the paper's law, by value */
  double k, gamma_n, mu, g_t;
} tb_paper_law;
static inline tb_ft tb_contact_kernel(tb_paper_law law, double nx, double ny, double nz,
                                      double delta, tb_v3 vr, tb_v3 cw) {
  /* velocity of i's contact point relative to j's: vr - cw x n */
  const double sx = vr.x - (cw.y * nz - cw.z * ny);
  const double sy = vr.y - (cw.z * nx - cw.x * nz);
  const double sz = vr.z - (cw.x * ny - cw.y * nx);
  const double vn = sx * nx + sy * ny + sz * nz; /* < 0 while approaching: ddelta/dt = -vn */
  double fn = law.k * delta - law.gamma_n * vn;
  fn = fn > 0.0 ? fn : 0.0;
  const double vsx = sx - vn * nx, vsy = sy - vn * ny, vsz = sz - vn * nz;
  const double vs = sqrt(vsx * vsx + vsy * vsy + vsz * vsz);
  const double cap = law.mu * fn, visc = law.g_t * vs;
  const double ft_over_vs = vs > 0.0 ? (visc < cap ? visc : cap) / (vs > 0.0 ? vs : 1.0) : 0.0;
  return (tb_ft){fn * nx - ft_over_vs * vsx,
                 fn * ny - ft_over_vs * vsy,
                 fn * nz - ft_over_vs * vsz,
                 ft_over_vs * (ny * vsz - nz * vsy),
                 ft_over_vs * (nz * vsx - nx * vsz),
                 ft_over_vs * (nx * vsy - ny * vsx),
                 0.0,
                 0.0,
                 0.0,
                 fn};
}
static inline tb_paper_law tb_paper_law_of(const tb_pair_law *l) {
  return (tb_paper_law){l->k, l->gamma_n, l->mu, l->g_t};
}

/* The coefficients every part reads (parts.h), of one pair law. */
static inline tb_law_coef tb_law_coef_of(const tb_pair_law *l) {
  return (tb_law_coef){l->k,   l->kh, l->gamma_n, l->ch,  l->mu,  l->g_t,
                       l->kt,  l->kth, l->gts,   l->gth, l->mu_r, l->g_r};
}

#endif

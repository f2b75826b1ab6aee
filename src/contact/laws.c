/* Per-pair contact table of SPEC §2: stiffness, damping from the restitution, contact time, dt, and
 * the stable treatment of the stiff tangential dashpot. */
#include "tumble/contact/laws.h"

#include <string.h>

#include "tumble/sys/consts.h"

/* u'' of the dimensionless damped Hertz impact (see laws.h) */
static double hertz_acc(double u, double v, double c) {
  if (u <= 0.0) return 0.0;
  const double q = sqrt(sqrt(u));
  return -(u * sqrt(u) + c * q * v);
}

void tb_hertz_impact(double c, double *e, double *s_c, double *u_max, double *f_max) {
  /* RK4 in s; h = 2e-4 gives e to ~1e-9 (the start u^(1/4) is smooth enough in s: u ~ s);
   * the end (force zero) located by linear interpolation between the last two steps */
  const double h = 2e-4;
  double u = 0.0, v = 1.0, t = 0.0, um = 0.0, fm = 0.0;
  double fprev = 0.0, vprev = v, tprev = 0.0;
  for (long it = 0; it < 10000000; it++) {
    const double k1u = v, k1v = hertz_acc(u, v, c);
    const double k2u = v + 0.5 * h * k1v, k2v = hertz_acc(u + 0.5 * h * k1u, v + 0.5 * h * k1v, c);
    const double k3u = v + 0.5 * h * k2v, k3v = hertz_acc(u + 0.5 * h * k2u, v + 0.5 * h * k2v, c);
    const double k4u = v + h * k3v, k4v = hertz_acc(u + h * k3u, v + h * k3v, c);
    u += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
    const double f = u > 0 ? u * sqrt(u) + c * sqrt(sqrt(u)) * v : -1.0; /* force / (kh X^1.5) */
    if (f <= 0.0) {
      const double w = fprev / (fprev - f); /* fraction of the step where the force reached 0 */
      *e = -(vprev + w * (v - vprev));
      *s_c = tprev + w * h;
      break;
    }
    if (u > um) um = u;
    if (f > fm) fm = f;
    fprev = f, vprev = v, tprev = t;
  }
  *u_max = um, *f_max = fm;
}

double tb_hertz_damping_for(double e) {
  double lo = 0.0, hi = 100.0, r, sc, um, fm;
  tb_hertz_impact(hi, &r, &sc, &um, &fm);
  if (r > e) return -1.0;
  if (e >= 1.0) return 0.0;
  for (int it = 0; it < 50; it++) { /* e falls with c */
    const double c = 0.5 * (lo + hi);
    tb_hertz_impact(c, &r, &sc, &um, &fm);
    if (r > e)
      lo = c;
    else
      hi = c;
  }
  return 0.5 * (lo + hi);
}

/* The general laws' coefficients of one pair (laws.h): Hertz with the damping c that keeps e
 * (its contact time and peak overlap at the impact speed v), the tangential spring. Grains and
 * walls are one material: E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)), G = E / (2 (1 + nu)). */
static void derive_general(tb_pair_law *law, const tb_params *p, double c, double v) {
  const double m = law->m_eff;
  law->impact_speed = v;
  law->linear_time = law->contact_time;
  if (p->normal == TB_NORMAL_HERTZ) {
    const double es = p->youngs / (2.0 * (1.0 - p->poisson * p->poisson));
    const double gs = p->youngs / (2.0 * (1.0 + p->poisson)) / (2.0 * (2.0 - p->poisson));
    law->kh = 4.0 / 3.0 * es * sqrt(law->r_eff);
    law->ch = c * sqrt(m * law->kh);
    law->k = 0.0, law->gamma_n = 0.0;
    law->kth = 8.0 * gs * sqrt(law->r_eff);
    law->gth = law->ch * sqrt(law->kth / (1.5 * law->kh)); /* sqrt(S_t / S_n) of the normal's */
    double e, sc, um, fm;
    tb_hertz_impact(c, &e, &sc, &um, &fm);
    const double X = pow(v * v * m / law->kh, 0.4), T = sqrt(m / law->kh) / sqrt(sqrt(X));
    law->restitution = e;
    law->contact_time = T * sc;
    law->peak_overlap = X * um;
    law->zeta = 0.0; /* not a damping ratio: c is the model's hertz_c */
  } else {
    law->kt = p->kt_ratio * law->k;
    law->gts = law->gamma_n * sqrt(p->kt_ratio);
  }
}

void tb_pair_law_derive(tb_pair_law *law, const tb_params *p, double r_eff, double m_eff) {
  memset(law, 0, sizeof *law);
  law->r_eff = r_eff;
  law->m_eff = m_eff;
  law->m_t = 2.0 / 7.0 * m_eff;
  law->mu = p->mu;
  if (p->stiffness_law == TB_STIFF_CORRECTED) {
    law->k = p->k0 * r_eff / p->r0;
    double zeta;
    if (p->damping == TB_DAMP_LINEAR) { /* SPEC §2: e = exp(-pi zeta / sqrt(1 - zeta^2)) */
      const double le = log(p->restitution);
      zeta = -le / sqrt(TB_PI * TB_PI + le * le);
    } else {
      /* With the clamp F_n >= 0 the grains separate when the force reaches zero, at omega t* =
       * pi - 2 atan(u), u = beta / omega, so e = exp(-u (pi - 2 atan u)) (Schwager & Poschel, PRE
       * 77, 2008): solve for u by bisection (increasing in u, bounded by 2: e >= exp(-2)). */
      const double target = -log(p->restitution);
      double lo = 0.0, hi = target > 0 ? 1e3 : 0.0;
      for (int it = 0; it < 200 && hi > 0; it++) {
        const double u = 0.5 * (lo + hi);
        if (u * (TB_PI - 2.0 * atan(u)) < target)
          lo = u;
        else
          hi = u;
      }
      const double u = 0.5 * (lo + hi);
      zeta = u / sqrt(1.0 + u * u);
    }
    law->gamma_n = 2.0 * zeta * sqrt(law->k * m_eff);
  } else {
    law->k = p->k0 * p->r0 / r_eff;
    law->gamma_n = p->gamma0 * r_eff * r_eff / (p->r0 * p->r0);
  }
  law->zeta = law->gamma_n / (2.0 * sqrt(law->k * m_eff));
  const double w0 = sqrt(law->k / m_eff);
  if (law->zeta < 1.0) {
    const double u = law->zeta / sqrt(1.0 - law->zeta * law->zeta);
    law->restitution = exp(-u * (TB_PI - 2.0 * atan(u))); /* the clamped law's e (see above) */
    law->contact_time = TB_PI / (w0 * sqrt(1.0 - law->zeta * law->zeta));
  } else { /* overdamped: no rebound; the time scale is the relaxation time */
    law->restitution = 0.0;
    law->contact_time = TB_PI / w0;
  }
}

void tb_contact_model_init(tb_contact_model *m, const tb_params *p,
                           const int present[TB_NSPECIES]) {
  memset(m, 0, sizeof *m);
  m->tangential = p->tangential;
  m->normal = p->normal;
  m->history = p->tangential == TB_TANG_SPRING;
  m->rolling = p->rolling_friction > 0;
  m->general = m->history || p->normal == TB_NORMAL_HERTZ || m->rolling;
  m->law = tb_law_of(p->normal == TB_NORMAL_HERTZ, m->history);
  m->history_width = TB_LAWS[m->law].history;
  m->hertz_c = p->normal == TB_NORMAL_HERTZ ? tb_hertz_damping_for(p->restitution) : 0.0;
  if (m->hertz_c < 0) m->hertz_c = 100.0; /* refused by tb_params_validate */
  double v_imp = p->impact_speed;
  if (v_imp <= 0) v_imp = 2.0 * TB_PI * p->rotation_rate * p->drum_radius;
  if (v_imp <= 0) v_imp = sqrt(2.0 * p->gravity * p->d_small); /* a fall of one diameter */
  if (v_imp <= 0) v_imp = 1.0;
  const double d[TB_NSPECIES] = {p->d_small, p->d_large};
  m->poly = p->polydispersity;
  for (int s = 0; s < TB_NSPECIES; s++) {
    m->radius[s] = 0.5 * d[s];
    m->mass[s] = p->density * TB_PI / 6.0 * d[s] * d[s] * d[s];
    m->inertia[s] = m->mass[s] * d[s] * d[s] / 10.0;
  }
  double tmin = INFINITY;
  for (int a = 0; a < TB_NSPECIES; a++) {
    for (int b = 0; b < TB_NSPECIES; b++) {
      const double ra = m->radius[a], rb = m->radius[b];
      const double ma = m->mass[a], mb = m->mass[b];
      tb_pair_law_derive(&m->pair[a][b], p, ra * rb / (ra + rb), ma * mb / (ma + mb));
      derive_general(&m->pair[a][b], p, m->hertz_c, v_imp);
      m->pair[a][b].present = present[a] && present[b];
      if (m->pair[a][b].present && m->pair[a][b].contact_time < tmin)
        tmin = m->pair[a][b].contact_time;
    }
    tb_pair_law_derive(&m->wall[a], p, m->radius[a], m->mass[a]);
    derive_general(&m->wall[a], p, m->hertz_c, v_imp);
    m->wall[a].present = present[a];
    if (present[a] && m->wall[a].contact_time < tmin) tmin = m->wall[a].contact_time;
  }
  m->dt = p->dt > 0 ? p->dt : tmin / p->steps_per_contact;
  tb_pair_law *laws[TB_NSPECIES * TB_NSPECIES + TB_NSPECIES];
  int nl = 0;
  for (int a = 0; a < TB_NSPECIES; a++) {
    for (int b = 0; b < TB_NSPECIES; b++)
      laws[nl++] = &m->pair[a][b];
    laws[nl++] = &m->wall[a];
  }
  for (int i = 0; i < nl; i++) {
    tb_pair_law *l = laws[i];
    l->stiff_ratio = p->gamma_t * m->dt / l->m_t;
    if (p->tangential == TB_TANG_SPRING) /* no dashpot: the spring's damping is gts/gth */
      l->g_t = 0.0, l->stiff_ratio = 0.0;
    else if (p->tangential == TB_TANG_EXPLICIT)
      l->g_t = p->gamma_t;
    else if (p->tangential == TB_TANG_IMPLICIT)
      l->g_t = p->gamma_t / (1.0 + p->coordination * l->stiff_ratio);
    else
      l->g_t = fmin(p->gamma_t, l->m_t / (p->coordination * m->dt));
  }
  /* the rolling part: mu_r, and its viscosity limited as the tangential "limited" treatment is,
   * g_r <= m_r / (coordination dt) with m_r = 1 / (R*^2 (1/I_i + 1/I_j)) the rolling velocity's
   * effective mass (I_i / R_i^2 against a wall): contact.rolling_gamma's default (6 kg/s) is
   * g_r dt / m_r ~ 15 for the paper's small grains, where an explicit viscosity diverges */
  for (int a = 0; a < TB_NSPECIES; a++) {
    for (int b = 0; b < TB_NSPECIES; b++) {
      tb_pair_law *l = &m->pair[a][b];
      const double rs = l->r_eff;
      l->m_r = 1.0 / (rs * rs * (1.0 / m->inertia[a] + 1.0 / m->inertia[b]));
    }
    m->wall[a].m_r = m->inertia[a] / (m->radius[a] * m->radius[a]);
  }
  for (int i = 0; i < nl; i++) {
    tb_pair_law *l = laws[i];
    l->mu_r = m->rolling ? p->rolling_friction : 0.0;
    l->g_r = m->rolling ? fmin(p->rolling_gamma, l->m_r / (p->coordination * m->dt)) : 0.0;
  }
  for (int a = 0; a < TB_NSPECIES; a++) { /* the plates: the cylinder's law, their own friction */
    m->plate[a] = m->wall[a];
    if (p->plate_mu >= 0) m->plate[a].mu = p->plate_mu;
  }
}

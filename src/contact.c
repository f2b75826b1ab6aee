/* Per-pair contact table of SPEC §2: stiffness, damping from the restitution, contact time, dt, and
 * the stable treatment of the stiff tangential dashpot. */
#include "tumble/contact.h"

#include <string.h>

#define TB_PI 3.14159265358979323846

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
  const double d[TB_NSPECIES] = {p->d_small, p->d_large};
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
      m->pair[a][b].present = present[a] && present[b];
      if (m->pair[a][b].present && m->pair[a][b].contact_time < tmin)
        tmin = m->pair[a][b].contact_time;
    }
    tb_pair_law_derive(&m->wall[a], p, m->radius[a], m->mass[a]);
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
    if (p->tangential == TB_TANG_EXPLICIT)
      l->g_t = p->gamma_t;
    else if (p->tangential == TB_TANG_IMPLICIT)
      l->g_t = p->gamma_t / (1.0 + p->coordination * l->stiff_ratio);
    else
      l->g_t = fmin(p->gamma_t, l->m_t / (p->coordination * m->dt));
  }
}

/* The derived table and the stability warnings of a profile, printed by `tumble check` and at the
 * start of `tumble run` (SPEC §2: the simulator must say when the tangential dashpot is too stiff
 * for the explicit step). */
#include "tumble/run/derived.h"

#include <math.h>
#include <stdio.h>

#include "tumble/engine/grains.h"
#include "tumble/sys/consts.h"

static const char *SPECIES[TB_NSPECIES] = {"small", "large"};
static const char *KIND[] = {"pulse", "mono", "mixed", "mixture"};
static const char *TANG[] = {"implicit", "explicit", "limited", "spring"};

double tb_derived_bytes_per_grain(void) {
  /* grain storage + half list (about 6 pairs per grain, two copies of the index arrays while
   * state is carried) + row starts + cell scratch */
  return (double)tb_grains_bytes_per_grain() + 6 * 4 + 2 * 4 + 3 * 4;
}

static void row(FILE *out, const char *name, const tb_pair_law *l, double dt) {
  fprintf(out, "  %-12s %8.4g %10.4g %9.4g %11.4g %7.4f %10.4g %8.1f %9.3g %10.4g\n", name,
          l->r_eff * 1e3, l->m_eff, l->k, l->gamma_n, l->restitution, l->contact_time,
          l->contact_time / dt, l->stiff_ratio, l->g_t);
}

/* The scene, its grains, the realisation, the plates when they are not the default, and jitter. */
static void print_scene(const tb_params *p, const tb_contact_model *m,
                        const size_t count[TB_NSPECIES], FILE *out) {
  const size_t n = count[0] + count[1];
  char fill[160];
  if (p->scene_kind == TB_SCENE_MIXTURE && p->fill_fraction > 0)
    snprintf(fill, sizeof fill,
             "fill %.4g %% of the drum's volume when settled at packing %.3g, %.3g of the grain "
             "volume small",
             100 * p->fill_fraction, p->packing, p->small_volume_fraction);
  else if (p->scene_kind == TB_SCENE_MIXTURE)
    snprintf(fill, sizeof fill, "the pulse scene's counts (fill height %g m)", p->fill_height);
  else
    snprintf(fill, sizeof fill, "fill height %g m", p->fill_height);
  fprintf(out,
          "scene:   %s, drum radius %g m, length %g m (%.4g d_small), %g rev/s, gravity %g "
          "m/s^2, %s\n",
          KIND[p->scene_kind], p->drum_radius, p->drum_length, p->drum_length / p->d_small,
          p->rotation_rate, p->gravity, fill);
  if (p->gravity > 0) {
    const double om = 2 * TB_PI * p->rotation_rate, fr = om * om * p->drum_radius / p->gravity;
    fprintf(out,
            "regime:  Froude number omega^2 R / g = %.3g (Mellmann 2001's ranges, which overlap "
            "and move with the fill and the friction: rolling 1e-4 to 1e-2, cascading 1e-3 to "
            "0.1, cataracting 0.1 to 1; the bed centrifuges from 1)\n",
            fr);
  }
  fprintf(out,
          "grains:  %zu in all: %zu small (d = %g m, m = %.4g kg), %zu large (d = %g m, m = "
          "%.4g kg)\n",
          n, count[0], p->d_small, m->mass[0], count[1], p->d_large, m->mass[1]);
  if (p->seed > 0 && p->agitation > 0)
    fprintf(out,
            "realisation: seed %lld: the grid's sites, each grain given a random velocity (rms "
            "%g m/s per component)\n",
            (long long)p->seed, p->agitation);
  else
    fprintf(out, "realisation: the grid at rest (scene.seed = 0)%s\n",
            p->seed > 0 ? "; scene.agitation = 0 leaves the seed unused" : "");
  if (p->plates != TB_PLATES_TURNING || p->plate_mu >= 0)
    fprintf(out, "plates:  %s, friction %g%s\n",
            p->plates == TB_PLATES_FIXED ? "fixed (at rest while the cylinder turns)"
                                         : "turning with the drum",
            p->plate_mu >= 0 ? p->plate_mu : p->mu,
            p->plate_mu == 0 ? " (frictionless: no tangential force)" : "");
  if (p->jitter > 0)
    fprintf(out,
            "note:    scene.jitter = %g widens the grid by %g %% of a diameter: another scene "
            "(other grain counts), not a realisation of the grid; use scene.seed for those\n",
            p->jitter, 100 * p->jitter);
  fprintf(out,
          "contact: stiffness %s (%s), restitution %g, mu %g, gamma_t %g kg/s, tangential "
          "%s\n",
          p->stiffness_law == TB_STIFF_CORRECTED ? "corrected" : "printed",
          p->stiffness_law == TB_STIFF_CORRECTED ? "k = k0 Reff/R0, gamma_n from e"
                                                 : "k = k0 R0/Reff, gamma_n = gamma0 Reff^2/R0^2",
          p->restitution, p->mu, p->gamma_t, TANG[p->tangential]);
  if (p->rolling_friction > 0)
    fprintf(out,
            "rolling: mu_r %g: a torque up to mu_r R* F_n against the relative rolling, viscous "
            "below at min(%g kg/s, m_r / (coordination dt)); off in the paper's model\n",
            p->rolling_friction, p->rolling_gamma);
}

/* The linear law's table: one row per pair of species present and per species against the wall. */
static void print_linear_table(const tb_params *p, const tb_contact_model *m, FILE *out) {
  fprintf(out, "  %-12s %8s %10s %9s %11s %7s %10s %8s %9s %10s\n", "pair", "Reff(mm)", "m_eff(kg)",
          "k(N/m)", "gamma_n", "e_eff", "t_c(s)", "steps/tc", "gt*dt/mt", "g_t(kg/s)");
  fprintf(out,
          "  (e_eff: the rebound of this law with the clamp F_n >= 0; gamma_n from e by the %s "
          "rule%s)\n",
          p->damping == TB_DAMP_LINEAR ? "linear" : "clamped",
          p->damping == TB_DAMP_LINEAR ? " of SPEC §2, which ignores the clamp; contact.damping = "
                                         "clamped makes e_eff equal the set e"
                                       : "");
  for (int a = 0; a < TB_NSPECIES; a++)
    for (int b = a; b < TB_NSPECIES; b++)
      if (m->pair[a][b].present) {
        char name[32];
        snprintf(name, sizeof name, "%s-%s", SPECIES[a], SPECIES[b]);
        row(out, name, &m->pair[a][b], m->dt);
      }
  for (int a = 0; a < TB_NSPECIES; a++)
    if (m->wall[a].present) {
      char name[32];
      snprintf(name, sizeof name, "%s-wall", SPECIES[a]);
      row(out, name, &m->wall[a], m->dt);
    }
}

/* One pair's row of the general laws' table; returns 1 if it warned that the tangential spring
 * oscillates too fast for dt. */
static int general_row(const tb_params *p, const tb_pair_law *l, const char *name, double dt,
                       FILE *out) {
  const double dpk = l->kh > 0 ? l->peak_overlap : l->impact_speed * sqrt(l->m_eff / l->k);
  /* k_t at the impact's peak overlap (Mindlin) or the constant spring; its period with
   * the tangential mass of solid spheres m_t = 2/7 m_eff */
  const double kt = l->kt + l->kth * sqrt(dpk);
  const double Tt = kt > 0 ? 2 * TB_PI * sqrt(l->m_t / kt) : 0;
  /* t_c of Hertz goes as E*^(-2/5): the E whose t_c at the impact speed is the linear law's
   */
  const double em = l->kh > 0 ? p->youngs * pow(l->contact_time / l->linear_time, 2.5) : 0.0;
  const int spring = p->tangential == TB_TANG_SPRING;
  fprintf(out, "  %-12s %10.4g %10.1f %10.3g %9.4g %10.4g %10.1f %9.3g\n", name, l->contact_time,
          l->contact_time / dt, 100 * dpk / (2 * l->r_eff), spring ? kt : 0.0, spring ? Tt : 0.0,
          spring ? Tt / dt : 0.0, em);
  if (!(spring && Tt > 0 && Tt / dt < 10)) return 0;
  fprintf(out,
          "WARNING: the tangential spring of %s contacts oscillates in %.1f steps (fewer "
          "than 10): lower contact.kt_ratio or raise time.steps_per_contact\n",
          name, Tt / dt);
  return 1;
}

/* Hertz and the tangential spring: their own table; returns the number of warnings. */
static int print_general_table(const tb_params *p, const tb_contact_model *m, FILE *out) {
  int warnings = 0;
  fprintf(out, "laws:    normal %s, tangential %s%s\n",
          p->normal == TB_NORMAL_HERTZ ? "hertz" : "linear",
          p->tangential == TB_TANG_SPRING ? "spring (per-contact history)" : "dashpot ",
          p->tangential == TB_TANG_SPRING ? "" : TANG[p->tangential]);
  if (p->normal == TB_NORMAL_HERTZ)
    fprintf(out,
            "  Hertz: E = %g Pa, nu = %g, damping c = %.5g (gives e = %g exactly with F_n >= 0), "
            "impact speed %.3g m/s (%s)\n",
            p->youngs, p->poisson, m->hertz_c, p->restitution, m->pair[0][0].impact_speed,
            p->impact_speed > 0 ? "contact.impact_speed" : "the drum wall's speed");
  fprintf(out, "  %-12s %10s %10s %10s %9s %10s %10s %9s\n", "pair", "t_c(s)", "steps/tc",
          "overlap%", "k_t(N/m)", "T_t(s)", "steps/T_t", "E_match");
  for (int a = 0; a < TB_NSPECIES; a++)
    for (int b = a; b < TB_NSPECIES + 1; b++) {
      const tb_pair_law *l = b < TB_NSPECIES ? &m->pair[a][b] : &m->wall[a];
      if (!l->present) continue;
      char name[32];
      snprintf(name, sizeof name, "%s-%s", SPECIES[a], b < TB_NSPECIES ? SPECIES[b] : "wall");
      warnings += general_row(p, l, name, m->dt, out);
    }
  fprintf(out,
          "  (t_c, overlap: a head-on impact at the impact speed; overlap%%: of the pair's mean "
          "diameter%s; k_t at that overlap%s; E_match: the Young's modulus whose Hertz t_c at "
          "that speed equals the linear law's of contact.k0)\n",
          p->normal == TB_NORMAL_HERTZ ? "; slower impacts last longer, t_c ~ v^(-1/5)" : "",
          p->normal == TB_NORMAL_HERTZ ? " (Mindlin: 8 G* sqrt(R* d))" : " (kt_ratio k)");
  return warnings;
}

static void print_time_memory(const tb_params *p, double dt, size_t n, FILE *out) {
  const double rot_period = p->rotation_rate > 0 ? 1.0 / p->rotation_rate : 0;
  fprintf(out, "time:    dt = %.6g s (%s), %.0f steps per rotation\n", dt,
          p->dt > 0 ? "set by time.dt" : "shortest contact time / time.steps_per_contact",
          rot_period > 0 ? rot_period / dt : 0.0);
  const double bpg = tb_derived_bytes_per_grain();
  fprintf(out, "memory:  about %.1f MB (%.0f bytes per grain)\n", bpg * (double)n / 1e6, bpg);
}

/* Every law the scene holds (pairs of species present, then each species against the wall), with
 * its name and the smaller diameter of its pair. */
typedef struct laws {
  const tb_pair_law *law[6];
  const char *name[6];
  double dmin[6];  /* m */
  double dmean[6]; /* m, the pair's mean diameter (the overlap guard's unit; a wall: the grain's) */
  int n;
} laws;

static void collect_laws(const tb_contact_model *m, laws *L) {
  static const char *PAIRN[2][2] = {{"small-small", "small-large"}, {"small-large", "large-large"}};
  L->n = 0;
  for (int a = 0; a < TB_NSPECIES; a++)
    for (int b = a; b < TB_NSPECIES; b++)
      if (m->pair[a][b].present)
        L->dmin[L->n] = 2 * m->radius[a], L->dmean[L->n] = m->radius[a] + m->radius[b],
        L->law[L->n] = &m->pair[a][b], L->name[L->n++] = PAIRN[a][b];
  for (int a = 0; a < TB_NSPECIES; a++)
    if (m->wall[a].present)
      L->dmin[L->n] = L->dmean[L->n] = 2 * m->radius[a], L->law[L->n] = &m->wall[a],
      L->name[L->n++] = a ? "large-wall" : "small-wall";
}

/* The tangential dashpot too stiff for an explicit step (gamma_t dt/m_t > 2 for the stiffest
 * law): what the chosen treatment does about it; returns the number of warnings. */
static int warn_dashpot(const tb_params *p, const laws *L, FILE *out) {
  double worst = 0;
  const char *worst_name = "";
  for (int i = 0; i < L->n; i++)
    if (L->law[i]->stiff_ratio > worst) worst = L->law[i]->stiff_ratio, worst_name = L->name[i];
  if (!(worst > 2 && p->gamma_t > 0)) return 0;
  if (p->tangential == TB_TANG_EXPLICIT)
    fprintf(out,
            "WARNING: the tangential dashpot is too stiff for the explicit step: gamma_t "
            "dt/m_t = %.3g for %s (explicit damping is stable only below 2). Near sticking "
            "the friction force flips sign every step, bounded by mu F_n. This is the paper's "
            "law as printed and, measured against the law converged in dt, the closest to it "
            "at this dt: the chatter leaves a bed at rest moving at a few mm/s and creeping "
            "(a grain 0.85 d in 8 s, 40 times the converged law; tests/test_hard), but the mean "
            "friction force is right: a scene at rest is better run implicit. The stable "
            "treatments (contact.tangential = implicit or "
            "limited) let sticking contacts creep at F/g_t and change the bed's motion "
            "(docs/accuracy.md).\n",
            worst, worst_name);
  else
    fprintf(out,
            "WARNING: the tangential dashpot is too stiff for an explicit step: gamma_t "
            "dt/m_t = %.3g for %s (explicit damping is stable only below 2). Using the "
            "%s treatment: %s with Z = contact.coordination = %g contacts per grain; see g_t above "
            "for the viscosity in effect. Stable, but a sticking contact that carries a force F "
            "creeps at F/g_t: measured, this changes the bed's motion and its D "
            "(docs/accuracy.md); contact.tangential = explicit is closer to the converged law.\n",
            worst, worst_name, TANG[p->tangential],
            p->tangential == TB_TANG_IMPLICIT
                ? "F_t = min(mu F_n, gamma_t |v_s| / (1 + Z gamma_t dt/m_t))"
                : "F_t = min(mu F_n, gamma_t |v_s|, m_t |v_s| / (Z dt))",
            p->coordination);
  return 1;
}

/* The corrected law gives every pair the same zeta, hence the same rebound: one warning if the
 * linear rule's rebound is not the set e. */
static int warn_restitution(const tb_params *p, const laws *L, FILE *out) {
  if (!(L->n > 0 && p->stiffness_law == TB_STIFF_CORRECTED && p->damping == TB_DAMP_LINEAR &&
        fabs(L->law[0]->restitution - p->restitution) > 0.05 * p->restitution))
    return 0;
  fprintf(out,
          "WARNING: the contacts rebound at e = %.3g, not the set %.3g: gamma_n follows from e by "
          "the linear rule of SPEC §2, which ignores the clamp F_n >= 0 (it matters at low e); "
          "contact.damping = clamped makes the rebound the set e (for e >= 0.1353)\n",
          L->law[0]->restitution, p->restitution);
  return 1;
}

/* Law i: too few steps per contact, overdamped, or overlapping too much at the wall's speed;
 * returns the number of warnings. */
static int warn_law(const tb_params *p, const laws *L, int i, double dt, FILE *out) {
  const tb_pair_law *l = L->law[i];
  int warnings = 0;
  if (l->contact_time / dt < 10) {
    warnings++;
    fprintf(out,
            "WARNING: only %.1f steps per %s contact (dt = %.4g s): restitution and "
            "contact forces will be inaccurate; raise time.steps_per_contact to 30 or more\n",
            l->contact_time / dt, L->name[i], dt);
  }
  if (l->kh == 0 && l->zeta >= 1) {
    warnings++;
    fprintf(out, "WARNING: %s contacts are overdamped (damping ratio %.3g): no rebound\n",
            L->name[i], l->zeta);
  }
  /* overlap of a head-on impact at the drum's wall speed, undamped estimate v sqrt(m_eff/k),
   * against the pair's smaller diameter */
  const double v = 2 * TB_PI * p->rotation_rate * p->drum_radius;
  const double ov =
      (l->kh > 0 ? l->peak_overlap * pow(v / l->impact_speed, 0.8) : v * sqrt(l->m_eff / l->k)) /
      L->dmin[i];
  if (ov > 0.5 * p->max_overlap) {
    warnings++;
    fprintf(out,
            "WARNING: %s impacts at the wall speed %.2g m/s would overlap by about %.1f%% of "
            "a diameter (run.max_overlap = %.0f%% stops the run): stiffen contact.k0\n",
            L->name[i], v, 100 * ov, 100 * p->max_overlap);
  }
  return warnings;
}

/* Every stability warning of the scene's laws and of the drum (centrifuging); returns their
 * number. */
static int print_warnings(const tb_params *p, const tb_contact_model *m, FILE *out) {
  laws L;
  collect_laws(m, &L);
  int warnings = warn_dashpot(p, &L, out);
  warnings += warn_restitution(p, &L, out);
  for (int i = 0; i < L.n; i++)
    warnings += warn_law(p, &L, i, m->dt, out);
  const double froude = pow(2 * TB_PI * p->rotation_rate, 2) * p->drum_radius / p->gravity;
  if (froude > 1) {
    warnings++;
    fprintf(out, "WARNING: Froude number %.3g > 1: the bed will centrifuge\n", froude);
  }
  return warnings;
}

int tb_derived_print(const tb_params *p, const tb_contact_model *m, const size_t count[TB_NSPECIES],
                    FILE *out) {
  print_scene(p, m, count, out);
  int warnings = 0;
  if (p->normal == TB_NORMAL_LINEAR) print_linear_table(p, m, out); /* Hertz: its own below */
  if (m->general) warnings += print_general_table(p, m, out);
  print_time_memory(p, m->dt, count[0] + count[1], out);
  warnings += print_warnings(p, m, out);
  if (p->stiffness_law == TB_STIFF_PRINTED)
    fprintf(out,
            "note:    printed law: the restitution differs per pair (column e); the corrected "
            "law keeps it at %g\n",
            p->restitution);
  return warnings;
}

/* The start's fall: the scene's grains start above the bed they settle into (a grid looser than
 * the packing, a poured bed), and the first impacts overlap most. The settled surface is the chord
 * below which the grains fill the drum at scene.packing; a grain whose centre starts ztop high
 * lands on it at v = sqrt(2 g H), H = ztop - the surface's height, and an undamped linear spring
 * (k, m_eff) hit at v overlaps by v sqrt(m_eff / k) (a Hertz law: its peak at its impact speed
 * scaled by v^0.8). A falling bed's grains land on each other: the peaks measured on poured
 * mixtures ran 1.4-1.8 times that one grain's (13.6 % for 9 %, 12.4 % for 7 %, 18.1 % for 13 %,
 * the paper's law, R = 0.05 and 0.1 m), so FALL_PILE = 1.6 times it is the expected peak. The
 * flow's own overlaps (about 10 % in the paper's drum) are warn_law's. */
#define FALL_PILE 1.6
int tb_derived_warn_fall(const tb_params *p, const tb_contact_model *m,
                         const size_t count[TB_NSPECIES], double ztop, FILE *out) {
  if (!(ztop == ztop) || !(p->gravity > 0)) return 0; /* no scene (a bed from a file) or no g */
  const double R = p->drum_radius, len = p->drum_length;
  double vg = 0;
  for (int a = 0; a < TB_NSPECIES; a++)
    vg += (double)count[a] * TB_PI / 6 * pow(2 * m->radius[a], 3);
  const double share = fmin(vg / (p->packing * TB_PI * R * R * len), 1.0);
  double lo = 0, hi = 2 * R; /* the settled surface's height above the drum's bottom */
  for (int it = 0; it < 80; it++) {
    const double h = 0.5 * (lo + hi), c = R - h;
    const double area = R * R * acos(c / R) - c * sqrt(fmax(2 * R * h - h * h, 0));
    if (area < share * TB_PI * R * R)
      lo = h;
    else
      hi = h;
  }
  const double fall = ztop - (-R + hi);
  if (!(fall > 0)) return 0;
  const double v = sqrt(2 * p->gravity * fall);
  laws L;
  collect_laws(m, &L);
  double worst = 0;
  const char *name = "";
  for (int i = 0; i < L.n; i++) {
    const tb_pair_law *l = L.law[i];
    const double ov =
        (l->kh > 0 ? l->peak_overlap * pow(v / l->impact_speed, 0.8) : v * sqrt(l->m_eff / l->k)) /
        L.dmean[i];
    if (ov > worst) worst = ov, name = L.name[i];
  }
  worst *= FALL_PILE;
  if (worst < 0.75 * p->max_overlap) return 0;
  fprintf(out,
          "WARNING: the start falls: its highest grains are %.3g m above the surface the bed "
          "settles to (fill %.3g of the drum at scene.packing %.3g) and land at about %.2g m/s; "
          "the %s overlaps of such a fall reach about %.0f%% of a mean diameter (%.1f times an "
          "undamped spring's, as measured on poured beds) against run.max_overlap = %.0f%%, "
          "which %s. Raise run.max_overlap, pour lower (a poured bed: a higher scene.pour_packing), "
          "or start from a settled bed (run --from)\n",
          fall, share, p->packing, v, name, 100 * worst, FALL_PILE, 100 * p->max_overlap,
          worst > p->max_overlap ? "is likely to stop the run in its first moments"
                                 : "it may reach");
  return 1;
}

int tb_derived_check_dt(const tb_params *p, const tb_contact_model *m, tb_err *err) {
  static const char *PAIRN[2][2] = {{"small-small", "small-large"}, {"small-large", "large-large"}};
  double worst = INFINITY, tc = 0;
  const char *name = "";
  for (int a = 0; a < TB_NSPECIES; a++) {
    for (int b = a; b < TB_NSPECIES; b++)
      if (m->pair[a][b].present && m->pair[a][b].contact_time / m->dt < worst)
        worst = m->pair[a][b].contact_time / m->dt, tc = m->pair[a][b].contact_time,
        name = PAIRN[a][b];
    if (m->wall[a].present && m->wall[a].contact_time / m->dt < worst)
      worst = m->wall[a].contact_time / m->dt, tc = m->wall[a].contact_time,
      name = a ? "large-wall" : "small-wall";
  }
  if (!(p->min_steps_per_contact > 0) || !(worst < p->min_steps_per_contact * (1 - 1e-9))) return 0;
  return tb_err_add(err, TB_EXIT_INPUT,
                    "dt = %.4g s is the %s contact time / %.2f (%.4g s / %.2f): fewer steps per "
                    "contact than time.min_steps_per_contact = %g. The largest safe dt is %.4g s "
                    "(contact time / %g: time.steps_per_contact = %g, or time.dt = %.4g). To run "
                    "it anyway, set time.min_steps_per_contact = 0; the run-time guards (NaN, "
                    "overlap, escape) then stop it if it fails",
                    m->dt, name, worst, tc, worst, p->min_steps_per_contact,
                    tc / p->min_steps_per_contact, p->min_steps_per_contact,
                    p->min_steps_per_contact, tc / p->min_steps_per_contact),
         -1;
}

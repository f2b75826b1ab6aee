/* The spreading exponent read over many windows, and the matched-law test (issue 30 (a), (b)).
 *
 * One window's exponent is a secant of a growth that may have stages (the L = 420 d_S runs:
 * 0.90 to 1.17 for 2 alpha by window, three times the quoted SE). So the exponent is read over a
 * grid of sub-windows of the analysed one, and a verdict stands only where they agree; and the
 * two laws are tested by what each predicts for var(t_b) / var(t_a) once matched to the data at
 * t_a, from every time origin t0 in [0, 0.9 t_a]. Both on the profile's variance about its own
 * mean (o->var), so the pulse's drift does not enter. The pooling over realisations (tb_pool, a
 * t interval) lives here too, below analyze.c, which uses both. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/analysis/record.h"
#include "tumble/analysis/diffusion.h"

/* ---- pooling over realisations (record.h) ---- */

void tb_mean_se(int n, const double *v, double *mean, double *se) {
  double m = 0;
  int k = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) m += v[i], k++;
  m = k ? m / k : NAN;
  double s = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) s += (v[i] - m) * (v[i] - m);
  *mean = m;
  *se = k > 1 ? sqrt(s / (k - 1) / k) : NAN;
}

tb_pooled tb_pool(int n, const double *v) {
  tb_pooled p = {NAN, NAN, NAN, NAN, NAN, 0, 0};
  int k = 0;
  for (int i = 0; i < n; i++)
    k += isfinite(v[i]);
  tb_mean_se(n, v, &p.mean, &p.se);
  p.n = k;
  if (k >= 2) {
    p.dof = k - 1;
    p.t95 = tb_t_quantile(0.975, p.dof);
    p.lo = p.mean - p.t95 * p.se, p.hi = p.mean + p.t95 * p.se;
  } else {
    p.se = NAN;
  }
  return p;
}

/* ---- the window grid and the matched law ---- */

static const double WG_F[TB_WG] = {0, 0.1, 0.2, 0.3};

/* the first sample at or after t (half a sample interval allowed: sample times are whole
 * steps); nt if none */
int tb_sample_at(const tb_record *r, double t) {
  const double eps = r->nt > 1 ? 0.5 * (r->t[1] - r->t[0]) : 0;
  int k = 0;
  while (k < r->nt && r->t[k] < t - eps)
    k++;
  return k;
}

/* half the least-squares slope of ln(var - var(0)) against ln t over the samples in [s, e] */
static double secant_alpha(const tb_record *r, const double *var, double s, double e) {
  double *x = malloc((size_t)r->nt * sizeof *x), *y = malloc((size_t)r->nt * sizeof *y);
  int m = 0;
  for (int k = 0; x && y && k < r->nt; k++) {
    if (r->t[k] < s - 1e-9 || r->t[k] > e + 1e-9 || !(r->t[k] > 0)) continue;
    const double g = var[k] - var[0];
    if (g > 0) x[m] = log(r->t[k]), y[m] = log(g), m++;
  }
  double a, b = NAN;
  const int ok = m >= 5 && tb_fit_line(m, x, y, &a, &b, NULL) == 0;
  free(x), free(y);
  return ok ? 0.5 * b : NAN;
}

void tb_window_measures(const tb_record *r, tb_record_result *o) {
  for (int i = 0; i < TB_WG; i++) {
    o->wg_s_rot[i] = o->wg_e_rot[i] = NAN;
    for (int j = 0; j < TB_WG; j++)
      o->wg_alpha[i][j] = NAN;
  }
  o->ml_obs = NAN;
  for (int q = 0; q < 2; q++)
    o->ml_lo[q] = o->ml_hi[q] = NAN;
  if (!o->var || o->k_b - o->k_a < 10) return;
  const double ta = r->t[o->k_a], tb = r->t[o->k_b - 1];
  if (!(ta > 0) || !(tb > ta)) return;
  /* (a) starts ta (tb/ta)^f, ends tb (ta/tb)^f, f in 0, 0.1, 0.2, 0.3: each sub-window spans at
   * least 0.4 of the window in log time */
  for (int i = 0; i < TB_WG; i++) {
    const double s = ta * pow(tb / ta, WG_F[i]);
    o->wg_s_rot[i] = s / r->period;
    for (int j = 0; j < TB_WG; j++) {
      const double e = tb * pow(ta / tb, WG_F[j]);
      if (i == 0) o->wg_e_rot[j] = e / r->period;
      o->wg_alpha[i][j] = secant_alpha(r, o->var, s, e);
    }
  }
  /* (b) matched at t_a from the origin t0 (the variance there as observed): var(t) = var(t0) +
   * A (t - t0)^(2 alpha) through var(t_a) predicts var(t_b) / var(t_a) =
   * r0 + (1 - r0) ((t_b - t0) / (t_a - t0))^(2 alpha), r0 = var(t0) / var(t_a) */
  const double va = o->var[o->k_a], vb = o->var[o->k_b - 1];
  if (!(va > 0)) return;
  o->ml_obs = vb / va;
  static const double LAW[2] = {0.5, 1.0 / 3.0};
  for (int q = 0; q < 2; q++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int f = 0; f <= 18; f++) {
      const int k0 = f ? tb_sample_at(r, 0.05 * f * ta) : 0; /* t0 < t_a: inside the run */
      const double t0 = r->t[k0];
      if (!(t0 < ta)) continue;
      const double r0 = o->var[k0] / va;
      const double R = r0 + (1 - r0) * pow((tb - t0) / (ta - t0), 2 * LAW[q]);
      if (R < lo) lo = R;
      if (R > hi) hi = R;
    }
    if (lo <= hi) o->ml_lo[q] = lo, o->ml_hi[q] = hi;
  }
}

int tb_law_kind(const tb_pooled *p) {
  if (p->n < 2 || !(p->se >= 0)) return TB_VERDICT_NOT_MEASURABLE;
  const int half = fabs(p->mean - 0.5) <= p->t95 * p->se;
  const int third = fabs(p->mean - 1.0 / 3.0) <= p->t95 * p->se;
  return half && !third ? TB_VERDICT_HALF
         : third && !half ? TB_VERDICT_THIRD
         : half           ? TB_VERDICT_BOTH
                          : TB_VERDICT_NEITHER;
}

const char *tb_verdict_name(int kind) {
  static const char *NAME[] = {"not measurable", "t^1/2", "t^1/3", "neither", "both",
                               "not one power law"};
  return kind >= 0 && kind <= TB_VERDICT_NOT_ONE_LAW ? NAME[kind] : "?";
}

/* The grid's reading. The windows agree where their pooled alphas spread by at most 1/12 (half
 * the gap between the two laws: no choice of window can move a reading from one law to the
 * other) and every cell's 95 % interval excludes the farther law; the grid then names the law
 * its mean alpha lies within 1/12 of, or "neither" when it lies farther from both, or "cannot
 * tell" where some cells' intervals hold both laws. A spread beyond 1/12: not one power law. */
void tb_window_grid_pool(int n, const tb_record_result *const *res, tb_window_grid *g) {
  memset(g, 0, sizeof *g);
  g->kind_all = TB_VERDICT_NOT_MEASURABLE;
  g->amin = INFINITY, g->amax = -INFINITY;
  if (n < 1) return;
  for (int i = 0; i < TB_WG; i++)
    g->s_rot[i] = res[0]->wg_s_rot[i], g->e_rot[i] = res[0]->wg_e_rot[i];
  int holds_half = 0, holds_third = 0;
  double sum = 0;
  for (int i = 0; i < TB_WG; i++)
    for (int j = 0; j < TB_WG; j++) {
      double v[256];
      int m = 0;
      for (int q = 0; q < n && m < 256; q++)
        v[m++] = res[q]->wg_alpha[i][j];
      g->a[i][j] = tb_pool(m, v);
      g->kind[i][j] = tb_law_kind(&g->a[i][j]);
      if (g->a[i][j].n < 2) continue;
      const tb_pooled *p = &g->a[i][j];
      g->cells++, g->count[g->kind[i][j]]++, sum += p->mean;
      holds_half += p->lo <= 0.5 && 0.5 <= p->hi;
      holds_third += p->lo <= 1.0 / 3.0 && 1.0 / 3.0 <= p->hi;
      if (p->mean < g->amin) g->amin = p->mean;
      if (p->mean > g->amax) g->amax = p->mean;
    }
  g->n = g->cells ? g->a[0][0].n : 0;
  if (g->cells < TB_WG * TB_WG) {
    snprintf(g->text, sizeof g->text, "the window grid: not measurable yet: %s",
             n < 2 ? "one realisation (each sub-window's interval needs two or more)"
                   : "a sub-window without an exponent (too few samples, or the variance not "
                     "above its initial value)");
    g->cells = 0;
    return;
  }
  const double gap = (0.5 - 1.0 / 3.0) / 2, mean = sum / g->cells;
  g->spread = g->amax - g->amin, g->mean = mean;
  g->agree = g->spread <= gap;
  g->kind_all = !g->agree                                                  ? TB_VERDICT_NOT_ONE_LAW
                : fabs(mean - 0.5) <= gap && !holds_third                  ? TB_VERDICT_HALF
                : fabs(mean - 1.0 / 3.0) <= gap && !holds_half             ? TB_VERDICT_THIRD
                : fabs(mean - 0.5) > gap && fabs(mean - 1.0 / 3.0) > gap ? TB_VERDICT_NEITHER
                                                                           : TB_VERDICT_BOTH;
  int k = snprintf(g->text, sizeof g->text,
                   "the window grid: over %d sub-windows (starts %.3g-%.3g, ends %.3g-%.3g "
                   "rotations) alpha (half the log-log slope of var - var(0), pooled over %d "
                   "realisations, %d dof each) runs from %.3f to %.3f",
                   g->cells, g->s_rot[0], g->s_rot[TB_WG - 1], g->e_rot[TB_WG - 1], g->e_rot[0],
                   g->n, g->n - 1, g->amin, g->amax);
  if (k < 0 || (size_t)k >= sizeof g->text) return;
  if (!g->agree)
    snprintf(g->text + k, sizeof g->text - (size_t)k,
             ", a spread of %.3f, more than half the gap between 1/2 and 1/3: the windows "
             "disagree, not one power law",
             g->spread);
  else
    snprintf(g->text + k, sizeof g->text - (size_t)k,
             " (spread %.3f): the windows agree; %d of %d intervals hold 1/2, %d hold 1/3: %s",
             g->spread, holds_half, g->cells, holds_third, tb_verdict_name(g->kind_all));
}

/* distance of ln y from [ln lo, ln hi], 0 inside */
static double log_miss(double y, double lo, double hi) {
  return y < lo ? log(lo / y) : y > hi ? log(y / hi) : 0;
}

/* Each run picks the law whose predicted range holds its observed ratio, to a tolerance of a
 * quarter of the gap between the two ranges in log (the observed ratio carries the variance's
 * noise at t_a and t_b, and the truth's own origin reproduces it only to that noise, so the truth
 * sits at its range's edge; ranges that meet get no tolerance), where the other law's range does
 * not: both ranges holding it cannot tell, neither holding it is neither law. The pooled kind is
 * the law every run picks; some runs unable to tell make it "cannot tell". */
void tb_matched_law_pool(int n, const tb_record_result *const *res, tb_matched_law *m) {
  memset(m, 0, sizeof *m);
  double v[256], lo[2][256], hi[2][256];
  int k = 0, pick[2] = {0, 0}, overlap = 0, none = 0;
  for (int i = 0; i < n && k < 256; i++) {
    const tb_record_result *o = res[i];
    if (!isfinite(o->ml_obs) || !isfinite(o->ml_lo[0]) || !isfinite(o->ml_lo[1])) continue;
    v[k] = o->ml_obs;
    for (int q = 0; q < 2; q++)
      lo[q][k] = o->ml_lo[q], hi[q][k] = o->ml_hi[q],
      m->inside[q] += o->ml_lo[q] <= v[k] && v[k] <= o->ml_hi[q];
    const double gap = o->ml_hi[1] < o->ml_lo[0] ? log(o->ml_lo[0] / o->ml_hi[1])
                       : o->ml_hi[0] < o->ml_lo[1] ? log(o->ml_lo[1] / o->ml_hi[0])
                                                  : 0;
    const double m0 = log_miss(v[k], o->ml_lo[0], o->ml_hi[0]);
    const double m1 = log_miss(v[k], o->ml_lo[1], o->ml_hi[1]);
    const double tol = gap > 0 ? 0.25 * gap : 0;
    if (m0 <= tol && m1 <= tol) overlap++;
    else if (m0 > tol && m1 > tol) none++;
    else pick[m1 <= tol]++;
    k++;
  }
  m->obs = tb_pool(k, v);
  m->runs = k;
  for (int q = 0; q < 2; q++)
    m->lo[q] = tb_pool(k, lo[q]).mean, m->hi[q] = tb_pool(k, hi[q]).mean, m->picks[q] = pick[q];
  m->kind = k < 2              ? TB_VERDICT_NOT_MEASURABLE
            : pick[0] == k     ? TB_VERDICT_HALF
            : pick[1] == k     ? TB_VERDICT_THIRD
            : none == k        ? TB_VERDICT_NEITHER
            : overlap          ? TB_VERDICT_BOTH
                               : TB_VERDICT_NOT_MEASURABLE;
  if (k == 0) {
    snprintf(m->text, sizeof m->text, "not measurable yet: no variance at the window's ends");
    return;
  }
  const int u = m->obs.n >= 2
                    ? snprintf(m->text, sizeof m->text,
                               "var(t_b)/var(t_a) observed %.3g +- %.2g (%d runs, %d dof; 95 %% "
                               "[%.3g, %.3g])",
                               m->obs.mean, m->obs.se, m->obs.n, m->obs.dof, m->obs.lo, m->obs.hi)
                    : snprintf(m->text, sizeof m->text,
                               "var(t_b)/var(t_a) observed %.3g (one run: no interval)",
                               m->obs.mean);
  if (u < 0 || (size_t)u >= sizeof m->text) return;
  snprintf(m->text + u, sizeof m->text - (size_t)u,
           "; matched at t_a from an origin t0 in [0, 0.9 t_a], t^1/2 predicts %.3g-%.3g, t^1/3 "
           "%.3g-%.3g (the runs' mean ends); the ratio in t^1/2's range alone in %d, t^1/3's alone "
           "in %d, in neither in %d, in both in %d of %d runs: %s",
           m->lo[0], m->hi[0], m->lo[1], m->hi[1], pick[0], pick[1], none, overlap, k,
           k < 2                             ? "not measurable yet (one realisation)"
           : m->kind == TB_VERDICT_HALF      ? "t^1/2"
           : m->kind == TB_VERDICT_THIRD     ? "t^1/3"
           : m->kind == TB_VERDICT_BOTH      ? "cannot tell (in both ranges in some runs)"
           : m->kind == TB_VERDICT_NEITHER   ? "neither law"
                                             : "the runs disagree");
}

#define _POSIX_C_SOURCE 200809L
/* tumble analyze: one run read and measured (see record.h). */
#include "tumble/analysis/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/analysis/diffusion.h"
#include "tumble/analysis/sample.h"
#include "tumble/analysis/theory.h"
#include "tumble/io/checkpoint.h"
#include "tumble/io/h5.h"
#include "tumble/model/params.h"
#include "tumble/sys/consts.h"

/* ---- reading ---- */

/* The model signature of a profile (tb_record.model): every line but the realisation's keys (seed
 * and agitation choose the microstate, rotations the run's length) and the output and run
 * sections, without comments and the padding before them, joined by '|'. Jitter is kept: it
 * changes the grid (another scene). */
static void model_signature(const char *text, char *model, size_t size) {
  size_t m = 0;
  int skip = 0;
  for (const char *line = text, *next; line && *line; line = next) {
    next = strchr(line, '\n');
    const size_t len = next ? (size_t)(next - line) : strlen(line);
    if (next) next++;
    if (line[0] == '[') skip = strncmp(line, "[output]", 8) == 0 || strncmp(line, "[run]", 5) == 0;
    if (skip || strncmp(line, "agitation", 9) == 0 || strncmp(line, "seed", 4) == 0 ||
        strncmp(line, "rotations", 9) == 0 || line[0] == ';' || line[0] == '#')
      continue;
    size_t keep = len; /* without the comment and the padding before it */
    const char *semi = memchr(line, ';', len);
    if (semi) keep = (size_t)(semi - line);
    while (keep > 0 && line[keep - 1] == ' ')
      keep--;
    if (m + keep + 1 < size) memcpy(model + m, line, keep), m += keep, model[m++] = '|';
  }
  model[m] = 0;
}

/* The scene of r from its profile. */
static void scene_from_params(tb_record *r, const tb_params *p) {
  snprintf(r->kind, sizeof r->kind, "%s",
           p->scene_kind == TB_SCENE_PULSE     ? "pulse"
           : p->scene_kind == TB_SCENE_MONO    ? "mono"
           : p->scene_kind == TB_SCENE_MIXTURE ? "mixture"
                                               : "mixed");
  r->species = p->scene_kind == TB_SCENE_MONO ? p->mono_species : TB_SMALL;
  r->d_small = p->d_small, r->d_large = p->d_large;
  r->radius = p->drum_radius;
  r->length = p->drum_length;
  r->omega = 2 * TB_PI * p->rotation_rate;
  r->period = p->rotation_rate > 0 ? 1 / p->rotation_rate : 1;
  r->pulse_length = p->pulse_length, r->track_halfwidth = p->track_halfwidth;
  r->jitter = p->jitter, r->seed = p->seed;
}

/* The profile stored in f: the model signature and the scene. */
static int read_profile(tb_record *r, hid_t f, const char *path, tb_err *err) {
  char *text = tb_h5_attr_str(f, "profile");
  tb_profile prof;
  tb_params_defaults(&prof);
  const int bad = !text || tb_checkpoint_params_from_text(&prof, text, err);
  free(text);
  if (bad)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: holds no tumble profile (not a tumble output?)",
                      path),
           -1;
  /* the signature of the resolved profile, as this tumble writes it: a key that an older
   * tumble's file does not hold takes its default, so the file's scene compares by value */
  char *resolved = NULL;
  size_t rlen = 0;
  FILE *ms = open_memstream(&resolved, &rlen);
  if (ms) {
    tb_params_write(&prof.p, ms);
    fclose(ms);
    model_signature(resolved, r->model, sizeof r->model);
  }
  free(resolved);
  scene_from_params(r, &prof.p);
  return 0;
}

/* A field of the sample's schema (sample.h: the writer's own declaration, so its group and width
 * are not restated here) as doubles, rows x (width, or ns per slice); NULL (*rows 0) if the file
 * lacks it. A name the schema does not declare is a programming error: NULL. */
static double *read_field(hid_t f, const char *name, int ns, int *rows) {
  const tb_field *fd = tb_schema_find(&tb_sample_schema, name);
  *rows = 0;
  if (!fd) return NULL;
  char path[96];
  tb_field_path(fd, path, sizeof path);
  return tb_h5_read_table(f, path, tb_field_per_slice(fd) ? ns : fd->width, rows);
}

/* The camera's profiles of the series' nt samples, if the file holds all of them. */
static const char *const CAM[5] = {"surface_small", "surface_large", "wall_small", "wall_large",
                                   "shadow"};

/* cam (CAM's rows, nc[c] each) into r->cam_small, cam_all and shadow when every one covers nt */
static void take_camera(tb_record *r, double *cam[5], const int nc[5]) {
  const int nt = r->nt;
  int have_cam = 1;
  for (int c = 0; c < 5; c++)
    have_cam &= cam[c] != NULL && nc[c] >= nt;
  if (have_cam) {
    const size_t m = (size_t)nt * (size_t)r->ns;
    r->cam_small = malloc(m * sizeof(double)), r->cam_all = malloc(m * sizeof(double));
    for (size_t i = 0; i < m; i++) {
      r->cam_small[i] = cam[0][i] + cam[2][i];
      r->cam_all[i] = cam[0][i] + cam[1][i] + cam[2][i] + cam[3][i];
    }
    r->shadow = cam[4], cam[4] = NULL;
  }
}

/* The tracked species' column of a two-column series (nt rows). */
static double *column(const double *two, int nt, int species) {
  double *v = malloc((size_t)nt * sizeof *v);
  for (int i = 0; v && i < nt; i++)
    v[i] = two[2 * i + species];
  return v;
}

int tb_record_read(tb_record *r, const char *path, tb_err *err) {
  memset(r, 0, sizeof *r);
  snprintf(r->path, sizeof r->path, "%s", path);
  hid_t f = tb_h5_open_read(path, TB_H5_SWMR | TB_H5_PLAIN);
  if (f < 0)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot be opened as HDF5 (not a tumble output?)",
                      path),
           -1;
  if (read_profile(r, f, path, err)) return H5Fclose(f), -1;
  r->wall_s = NAN;
  tb_h5_attr_num(f, "record_wall_s", H5T_NATIVE_DOUBLE, &r->wall_s);
  /* the series and profiles; a file being written may have one more row in some datasets */
  int n[16], k = 0;
  int ns = 0;
  r->xc = tb_h5_read_table(f, "profiles/centers", 1, &ns); /* constant, not a sample's field */
  r->ns = ns;
  double *msd2 = read_field(f, "msd", ns, &n[k++]);
  r->t = read_field(f, "time", ns, &n[k++]);
  r->rot = read_field(f, "rotations", ns, &n[k++]);
  r->seg = read_field(f, "segregation_mixed", ns, &n[k]);
  if (!r->seg) { /* older outputs */
    r->seg = read_field(f, "segregation", ns, &n[k]);
    r->seg_all = 1;
  }
  k++;
  r->fill = read_field(f, "fill_area", ns, &n[k++]);
  r->packing = read_field(f, "packing_fraction", ns, &n[k++]);
  r->angle = read_field(f, "angle_deg", ns, &n[k++]);
  double *tracked = read_field(f, "tracked_count", ns, &n[k++]);
  int nmdx = 0;
  double *mdx2 = read_field(f, "mean_dx", ns, &nmdx); /* optional: older files lack it */
  /* optional series, as mean_dx: files written before tumble measured them lack them */
  double **const opt_to[] = {&r->mix, &r->bands, &r->wavelength, &r->flow, &r->vsurf, &r->core};
  static const char *const opt_name[] = {"mixing_axial",   "bands",           "band_wavelength",
                                         "flow_thickness", "surface_velocity", "segregation_core"};
  enum { NOPT = sizeof opt_name / sizeof opt_name[0] };
  double *opt[NOPT];
  int nopt[NOPT];
  for (int q = 0; q < NOPT; q++)
    opt[q] = read_field(f, opt_name[q], ns, &nopt[q]);
  r->small = ns ? read_field(f, "small", ns, &n[k++]) : NULL;
  r->large = ns ? read_field(f, "large", ns, &n[k++]) : NULL;
  const int ncore = k;
  int nc[5];
  double *cam[5] = {NULL, NULL, NULL, NULL, NULL};
  for (int c = 0; c < 5 && ns; c++)
    cam[c] = read_field(f, CAM[c], ns, &nc[c]);
  H5Fclose(f);
  int bad = !msd2 || !r->t || !r->rot || !r->seg || !r->fill || !r->packing || !r->angle ||
            !tracked || !r->xc || !r->small || !r->large;
  int nt = bad ? 0 : n[0];
  for (int i = 0; i < ncore; i++)
    if (n[i] < nt) nt = n[i];
  r->nt = nt;
  if (!bad && nt >= 3) {
    r->msd = column(msd2, nt, r->species);
    if (mdx2 && nmdx >= nt) r->mdx = column(mdx2, nt, r->species);
    for (int q = 0; q < NOPT; q++)
      if (opt[q] && nopt[q] >= nt) *opt_to[q] = opt[q], opt[q] = NULL;
    r->tracked = (long)tracked[r->species];
    take_camera(r, cam, nc);
  }
  free(msd2), free(tracked), free(mdx2);
  for (int q = 0; q < NOPT; q++)
    free(opt[q]);
  for (int c = 0; c < 5; c++)
    free(cam[c]);
  if (bad || nt < 3) {
    tb_record_free(r);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: %s", path,
                      bad ? "lacks the series or profiles of a tumble output"
                          : "holds fewer than 3 samples: nothing to analyse yet"),
           -1;
  }
  return 0;
}

void tb_record_free(tb_record *r) {
  double **f[] = {&r->t,  &r->rot,   &r->msd,   &r->seg,       &r->fill,    &r->packing, &r->angle,
                  &r->xc, &r->small, &r->large, &r->cam_small, &r->cam_all, &r->shadow,  &r->mdx,
                  &r->mix, &r->bands, &r->wavelength, &r->flow, &r->vsurf, &r->core};
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
    free(*f[k]), *f[k] = NULL;
}

void tb_record_result_free(tb_record_result *out) {
  free(out->local_exp), free(out->var), free(out->msd_c), free(out->kurt), free(out->kurt_pred);
  out->local_exp = out->var = out->msd_c = out->kurt = out->kurt_pred = NULL;
}

/* ---- measuring ---- */

/* rows of counts -> normalised profiles (unit integral); rows with no grains stay 0 */
static double *normalised(const double *counts, const double *denom, int nt, int ns, double w) {
  double *c = malloc((size_t)nt * (size_t)ns * sizeof *c);
  if (!c) return NULL;
  for (int k = 0; k < nt; k++) {
    double s = 0;
    for (int j = 0; j < ns; j++) {
      const size_t i = (size_t)k * ns + j;
      const double v = denom ? (denom[i] > 0 ? counts[i] / denom[i] : 0) : counts[i];
      c[i] = v, s += v * w;
    }
    for (int j = 0; j < ns; j++)
      c[(size_t)k * ns + j] = s > 0 ? c[(size_t)k * ns + j] / s : 0;
  }
  return c;
}

/* fit MSD = 2 D t + b and ln MSD = beta ln t + c over samples [k0, k1) */
static void msd_fits(const tb_record *r, int k0, int k1, double *D, double *beta) {
  *D = *beta = NAN;
  const int n = k1 - k0;
  if (n < 3) return;
  double *lx = malloc((size_t)n * sizeof *lx), *ly = malloc((size_t)n * sizeof *ly);
  double b;
  if (tb_fit_line(n, r->t + k0, r->msd + k0, NULL, &b, NULL) == 0) *D = 0.5 * b;
  int m = 0;
  for (int i = k0; i < k1; i++)
    if (r->t[i] > 0 && r->msd[i] > 0) lx[m] = log(r->t[i]), ly[m] = log(r->msd[i]), m++;
  if (tb_fit_line(m, lx, ly, NULL, &b, NULL) == 0) *beta = b;
  free(lx), free(ly);
}

/* The log-log slope of y - y[k0] against t - t[k0] over samples (k0, k1), where y has grown:
 * the exponent of the growth after any transient. */
static double growth_exponent(const tb_record *r, const double *y, int k0, int k1) {
  const int n = k1 - k0;
  double b, *lx = malloc((size_t)n * sizeof *lx), *ly = malloc((size_t)n * sizeof *ly);
  const double t0 = r->t[k0], y0 = y[k0];
  int m = 0;
  for (int k = k0 + 1; k < k1; k++)
    if (y[k] > y0) lx[m] = log(r->t[k] - t0), ly[m] = log(y[k] - y0), m++;
  const double e = tb_fit_line(m, lx, ly, NULL, &b, NULL) == 0 ? b : NAN;
  free(lx), free(ly);
  return e;
}


/* t_a, the end of the transient (record.h): 2 rotations, or later where the pulse's segregation
 * index, averaged over +-1 rotation, has made 90 % of its change from its first finite value to
 * its median over the run's second half (o->seg_rot, in rotations; NAN if it never does). */
static double transient_end(const tb_record *r, int pulse, tb_record_result *o) {
  const int nt = r->nt;
  double t_a = 2 * r->period;
  o->seg_rot = NAN;
  if (!pulse) return t_a;
  const int h = nt / 2;
  double *tail = malloc((size_t)(nt - h) * sizeof *tail);
  int m = 0;
  double *sg = malloc((size_t)nt * sizeof *sg); /* smoothed over +-1 rotation of samples */
  const int hw = (int)(r->period / (r->t[1] - r->t[0]) + 0.5);
  for (int k = 0; k < nt; k++) {
    double a = 0;
    int q = 0;
    for (int i = k - hw; i <= k + hw; i++)
      if (i >= 0 && i < nt && isfinite(r->seg[i])) a += r->seg[i], q++;
    sg[k] = q ? a / q : NAN;
  }
  for (int k = h; k < nt; k++)
    if (isfinite(sg[k])) tail[m++] = sg[k];
  if (m > 0) {
    for (int i = 1; i < m; i++) /* insertion sort for the median */
      for (int j = i; j > 0 && tail[j - 1] > tail[j]; j--) {
        const double x = tail[j];
        tail[j] = tail[j - 1], tail[j - 1] = x;
      }
    double s0 = NAN; /* the first finite value: a mixed-zone index has none on the grid */
    for (int k = 0; k < nt && !isfinite(s0); k++)
      s0 = r->seg[k];
    const double plateau = tail[m / 2];
    for (int k = 0; k < nt && fabs(plateau - s0) > 1e-9; k++)
      if (isfinite(sg[k]) && (sg[k] - s0) / (plateau - s0) >= 0.9) {
        o->seg_rot = r->rot[k];
        break;
      }
    if (isfinite(o->seg_rot) && o->seg_rot * r->period > t_a) t_a = o->seg_rot * r->period;
  }
  free(tail), free(sg);
  return t_a;
}

/* The window [k_a, k_b) of the measurements (record.h), from the data or the user's; D_conf, the
 * confined law over the whole run after t_a, sets t_b. A run that ends before its transient does
 * gets its second half (short_run). */
static int choose_window(const tb_record *r, const tb_analyze_opts *opts, int pulse, tb_record_result *o,
                         tb_err *err) {
  const int nt = r->nt;
  o->t_a = transient_end(r, pulse, o);
  o->k_a = tb_sample_at(r, o->t_a);
  if (nt - o->k_a < 8) { /* a short run: the window is its second half, and the result says so */
    if (nt < 8)
      return tb_err_add(err, TB_EXIT_INPUT,
                        "%s: %d samples (%.1f rotations): too few to analyse yet (at least 8)",
                        r->path, nt, r->rot[nt - 1]),
             -1;
    o->short_run = 1;
    o->k_a = nt / 2 < nt - 8 ? nt / 2 : nt - 8; /* at least 8 samples in the window */
    o->t_a = r->t[o->k_a];
  }
  const int nfit = nt - o->k_a;
  o->D_conf = tb_fit_confined(nfit, r->t + o->k_a, r->msd + o->k_a, o->L_eff, o->l, 1e-9, 1e-2,
                              &o->conf_b, &o->conf_rms);
  double t_b = r->t[nt - 1];
  o->t_conf = NAN;
  for (int k = o->k_a; k < nt; k++) {
    const double tt = r->t[k], Dc = o->D_conf;
    const double fm = tb_confined_msd(tt, Dc, o->L_eff, o->l) / (2 * Dc * tt);
    const double fv = tb_confined_var(tt, Dc, o->L_eff, o->l) / (o->l * o->l / 12 + 2 * Dc * tt);
    if (fm < 0.95 || fv < 0.95) {
      t_b = o->t_conf = tt;
      break;
    }
  }
  if (opts && isfinite(opts->window_a)) { /* the user's window */
    o->k_a = tb_sample_at(r, opts->window_a * r->period);
    o->t_a = r->t[o->k_a < nt ? o->k_a : nt - 1];
    o->short_run = 0;
  }
  if (opts && isfinite(opts->window_b)) t_b = opts->window_b * r->period;
  if (o->k_a > nt - 8)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: the window starts at %.1f rotations, too close to "
                      "the run's end (%.1f rotations)",
                      r->path, r->rot[nt - 1 > o->k_a ? o->k_a : nt - 1], r->rot[nt - 1]),
           -1;
  o->t_b = t_b;
  o->k_b = tb_sample_at(r, t_b) + 1;
  if (o->k_b > nt) o->k_b = nt;
  if (o->k_b - o->k_a < 8) o->k_b = o->k_a + 8 <= nt ? o->k_a + 8 : nt;
  o->t_b = r->t[o->k_b - 1];
  return 0;
}

/* The MSD over the window: D and beta with their block errors (4 blocks of equal duration),
 * beta_a; and its local exponent over the run. */
static void msd_measures(const tb_record *r, tb_record_result *o) {
  const int nt = r->nt;
  msd_fits(r, o->k_a, o->k_b, &o->D, &o->beta);
  double Db[4], bb[4];
  const double T = r->t[o->k_b - 1] - r->t[o->k_a];
  for (int b = 0; b < 4; b++) {
    const int k0 = tb_sample_at(r, r->t[o->k_a] + T * b / 4),
              k1 = tb_sample_at(r, r->t[o->k_a] + T * (b + 1) / 4);
    msd_fits(r, k0, k1 > k0 + 3 ? k1 : k0 + 3 < nt ? k0 + 3 : nt, &Db[b], &bb[b]);
  }
  double m;
  tb_mean_se(4, Db, &m, &o->D_se);
  tb_mean_se(4, bb, &m, &o->beta_se);
  o->beta_a = growth_exponent(r, r->msd, o->k_a, o->k_b);
  /* on the MSD averaged over one rotation (it oscillates with the bed's circulation) */
  o->local_exp = malloc((size_t)nt * sizeof *o->local_exp);
  double *sm = malloc((size_t)nt * sizeof *sm);
  const int hw = nt > 1 ? (int)(0.5 * r->period / (r->t[1] - r->t[0]) + 0.5) : 0;
  for (int k = 0; k < nt; k++) {
    double a = 0;
    int q = 0;
    for (int i = k - hw; i <= k + hw; i++)
      if (i >= 0 && i < nt) a += r->msd[i], q++;
    sm[k] = a / q;
  }
  tb_local_exponent(nt, r->t, sm, 0.2, o->local_exp);
  free(sm);
}

/* The profile's variance at every sample (c: normalised profiles, slices of width w) and the
 * collapse's window [k_s, k_b): a finite pulse becomes self-similar only once its width
 * dominates the initial one, so the window starts where the variance has reached 4x the initial
 * profile's (for the paper's uniform pulse: 4 l^2/12). */
static void profile_variance(const tb_record *r, const double *c, double w, tb_record_result *o) {
  const int nt = r->nt, ns = r->ns;
  o->var = malloc((size_t)nt * sizeof *o->var);
  for (int k = 0; k < nt; k++) {
    double m1 = 0, m2 = 0;
    for (int j = 0; j < ns; j++) {
      const double v = c[(size_t)k * ns + j] * w;
      m1 += v * r->xc[j], m2 += v * r->xc[j] * r->xc[j];
    }
    o->var[k] = m2 - m1 * m1;
  }
  o->k_s = o->k_b;
  for (int k = o->k_a; k < o->k_b; k++)
    if (o->var[k] >= 4 * o->var[0]) {
      o->k_s = k;
      break;
    }
  o->t_s = o->k_s < nt ? r->t[o->k_s] : NAN;
  o->collapse_growth = o->k_b - o->k_s >= 3 ? o->var[o->k_b - 1] / o->var[o->k_s] : NAN;
}

/* The collapse of the profiles p over [k_s, k_b): alpha with its block error (3 blocks), with a
 * virtual time origin searched up to the window's end, and the quality at 1/2 and 1/3. */
static void collapse(const tb_record *r, const tb_profiles *p, tb_record_result *o) {
  const int cs = o->k_s, ce = o->k_b;
  o->alpha = o->alpha_q = o->alpha_t0 = o->t0 = o->alpha_se = NAN;
  o->q_lin[0] = o->q_lin[1] = o->q_log[0] = o->q_log[1] = NAN;
  if (ce - cs < 3) return;
  o->alpha = tb_collapse_alpha(p, cs, ce, 0, 0.05, 1.5, &o->alpha_q);
  o->alpha_t0 = tb_collapse_alpha_t0(p, cs, ce, 2 * r->t[ce - 1], &o->t0, NULL);
  double ab[3];
  const int nk = ce - cs;
  for (int b = 0; b < 3; b++)
    ab[b] = tb_collapse_alpha(p, cs + b * nk / 3, cs + (b + 1) * nk / 3, 0, 0.05, 1.5, NULL);
  double m;
  tb_mean_se(3, ab, &m, &o->alpha_se);
  for (int q = 0; q < 2; q++) {
    const double a = q == 0 ? 0.5 : 1.0 / 3.0;
    o->q_lin[q] = tb_collapse_quality(p, cs, ce, a, 0, 0);
    o->q_log[q] = tb_collapse_quality(p, cs, ce, a, 0, 1);
  }
}

/* The profile's variance over the window: var = var0 + 2 D_var t, alpha_var, var_growth. */
static void variance_fits(const tb_record *r, tb_record_result *o) {
  const int n = o->k_b - o->k_a;
  double b;
  o->D_var = tb_fit_line(n, r->t + o->k_a, o->var + o->k_a, NULL, &b, NULL) == 0 ? 0.5 * b : NAN;
  o->alpha_var = 0.5 * growth_exponent(r, o->var, o->k_a, o->k_b);
  o->var_growth = o->var[o->k_b - 1] / o->var[o->k_a];
}

int tb_drift_process(int n, const double *x, int bin, double *acf, int maxacf, double *rms,
                     double *memory, double *period) {
  *rms = *memory = *period = NAN;
  if (bin < 1) bin = 1;
  const int nb = n / bin;
  if (nb < 8) return nb;
  double *b = malloc((size_t)nb * sizeof *b), *rho = malloc((size_t)(nb / 2 + 1) * sizeof *rho);
  double mean = 0, s2 = 0;
  for (int i = 0; i < nb; i++) {
    double a = 0;
    for (int j = 0; j < bin; j++)
      a += x[i * bin + j];
    b[i] = a / bin, mean += b[i], s2 += b[i] * b[i];
  }
  mean /= nb;
  *rms = sqrt(s2 / nb);
  double c0 = 0;
  for (int i = 0; i < nb; i++)
    c0 += (b[i] - mean) * (b[i] - mean);
  const int maxlag = nb / 2;
  for (int j = 0; j <= maxlag; j++) {
    double c = 0;
    for (int i = 0; i + j < nb; i++)
      c += (b[i] - mean) * (b[i + j] - mean);
    rho[j] = c0 > 0 ? c / c0 : NAN;
    if (acf && j < maxacf) acf[j] = rho[j];
  }
  for (int j = 1; j <= maxlag; j++)
    if (rho[j] < exp(-1.0)) {
      const double r0 = rho[j - 1], r1 = rho[j];
      *memory = (j - 1) + (r0 - exp(-1.0)) / (r0 - r1);
      break;
    }
  int jmin = -1;
  for (int j = 1; j < maxlag; j++) {
    if (jmin < 0 && rho[j] < -0.3 && rho[j] <= rho[j - 1] && rho[j] <= rho[j + 1]) jmin = j;
    if (jmin >= 0 && j > jmin && rho[j] > 0.3 && rho[j] >= rho[j - 1] && rho[j] >= rho[j + 1]) {
      *period = j;
      break;
    }
  }
  free(b), free(rho);
  return nb;
}

int tb_drift_turns(int nt, const double *mdx, const double *msd_c, double tracked,
                   int smooth_half, int max, int *turn_k, double *turn_x, int *onset) {
  *onset = -1;
  if (nt < 2 || !(tracked > 0)) return 0;
  double *s = malloc((size_t)nt * sizeof *s), big = 0;
  int kbig = 0;
  for (int k = 0; k < nt; k++) { /* the running mean over +-smooth_half samples */
    const int a = k - smooth_half < 0 ? 0 : k - smooth_half;
    const int b = k + smooth_half >= nt ? nt - 1 : k + smooth_half;
    double sum = 0;
    for (int j = a; j <= b; j++)
      sum += mdx[j];
    s[k] = sum / (b - a + 1);
    if (fabs(s[k]) > big) big = fabs(s[k]), kbig = k;
  }
  /* a mean that never leaves the scale of pure diffusion has no onset and no turning point */
  if (!(big > 5 * sqrt(fmax(msd_c[kbig], 0) / tracked))) big = 0;
  const double h = 0.5 * big; /* the hysteresis: half the largest excursion */
  int n = 0, dir = 0, kext = 0;
  double ext = 0;
  for (int k = 0; k < nt && h > 0; k++) {
    const double x = s[k];
    if (dir == 0) { /* the first leg, out from x0 */
      if (fabs(x) >= h) dir = x > 0 ? 1 : -1, ext = x, kext = k, *onset = k;
      continue;
    }
    if (dir * (x - ext) > 0) { /* further out: the extreme moves on */
      ext = x, kext = k;
      continue;
    }
    if (dir * (ext - x) >= h) { /* back by h: ext was a turning point */
      const double sigma = sqrt(fmax(msd_c[kext], 0) / tracked);
      if (fabs(ext) > 5 * sigma) {
        if (n < max) turn_k[n] = kext, turn_x[n] = ext;
        n++;
      }
      dir = -dir, ext = x, kext = k;
    }
  }
  free(s);
  return n;
}

/* The drift <x - x0> and the spreading about the pulse's own mean (MSD_c = MSD - <x - x0>^2):
 * the drift at t_b, at the end, its largest, its share of the MSD and the scale of pure noise;
 * D_c, beta_c over the window, and alpha_v from the profile's variance. */
static void drift_measures(const tb_record *r, tb_record_result *o) {
  const int nt = r->nt;
  o->msd_c = malloc((size_t)nt * sizeof *o->msd_c);
  for (int k = 0; k < nt; k++)
    o->msd_c[k] = r->mdx ? r->msd[k] - r->mdx[k] * r->mdx[k] : r->msd[k];
  o->drift_b = o->drift_end = o->drift_max = o->drift_share = o->drift_diffusive = NAN;
  o->drift_onset = o->drift_turns = o->drift_half_period = o->drift_excursion = NAN;
  o->drift_rms = o->drift_memory = o->drift_period = NAN;
  o->drift_acf[0] = o->drift_acf[1] = o->drift_acf[2] = NAN;
  o->drift_nturn = 0;
  if (r->mdx) {
    const int kb = o->k_b - 1;
    o->drift_b = r->mdx[kb], o->drift_end = r->mdx[nt - 1];
    o->drift_max = 0;
    for (int k = 0; k < nt; k++)
      if (fabs(r->mdx[k]) > o->drift_max) o->drift_max = fabs(r->mdx[k]);
    o->drift_share = r->msd[kb] > 0 ? r->mdx[kb] * r->mdx[kb] / r->msd[kb] : NAN;
    o->drift_diffusive = r->tracked > 0 ? sqrt(fmax(o->msd_c[kb], 0) / (double)r->tracked) : NAN;
    /* its wandering over the whole run: samples of half a rotation each side for the mean */
    const double per = nt > 1 ? (r->rot[nt - 1] - r->rot[0]) / (nt - 1) : 1;
    const int half = per > 0 ? (int)lround(0.5 / per) : 0;
    int tk[TB_DRIFT_TURNS], onset;
    o->drift_nturn = tb_drift_turns(nt, r->mdx, o->msd_c, (double)r->tracked, half,
                                    TB_DRIFT_TURNS, tk, o->drift_turn_x, &onset);
    const int kept = o->drift_nturn < TB_DRIFT_TURNS ? o->drift_nturn : TB_DRIFT_TURNS;
    double ex = 0;
    for (int k = 0; k < kept; k++)
      o->drift_turn_rot[k] = r->rot[tk[k]], ex += fabs(o->drift_turn_x[k]);
    o->drift_turns = o->drift_nturn;
    o->drift_onset = onset >= 0 ? r->rot[onset] : NAN;
    o->drift_excursion = kept ? ex / kept : NAN;
    o->drift_half_period =
        kept >= 2 ? (o->drift_turn_rot[kept - 1] - o->drift_turn_rot[0]) / (kept - 1) : NAN;
    /* as a process over the window, in bins of a rotation */
    const int bin = per > 0 ? (int)lround(1.0 / per) : 1;
    const int nw = o->k_b - o->k_a;
    double acf[64];
    for (int j = 0; j < 64; j++)
      acf[j] = NAN;
    const int nb = tb_drift_process(nw, r->mdx + o->k_a, bin, acf, 64, &o->drift_rms,
                                    &o->drift_memory, &o->drift_period);
    for (int q = 0; q < 3; q++)
      o->drift_acf[q] = 10 * (q + 1) <= nb / 2 && 10 * (q + 1) < 64 ? acf[10 * (q + 1)] : NAN;
    (void)nb;
  }
  const int n = o->k_b - o->k_a;
  double b;
  o->D_c = tb_fit_line(n, r->t + o->k_a, o->msd_c + o->k_a, NULL, &b, NULL) == 0 ? 0.5 * b : NAN;
  o->beta_c =
      tb_fit_power_offset(n, r->t + o->k_a, o->msd_c + o->k_a, 0.05, 3, &o->beta_c_b, NULL, NULL);
  o->alpha_v =
      0.5 * tb_fit_power_offset(n, r->t + o->k_a, o->var + o->k_a, 0.05, 3, &o->var_b, NULL, NULL);
  /* the same over the window's halves in log time: does one exponent hold across it? */
  o->alpha_v1 = o->alpha_v2 = NAN;
  const int km = tb_sample_at(r, sqrt(fmax(r->t[o->k_a], 0) * r->t[o->k_b - 1]));
  if (km - o->k_a >= 8 && o->k_b - km >= 8) {
    double b1, b2;
    o->alpha_v1 = 0.5 * tb_fit_power_offset(km - o->k_a, r->t + o->k_a, o->var + o->k_a, 0.05, 3,
                                            &b1, NULL, NULL);
    o->alpha_v2 =
        0.5 * tb_fit_power_offset(o->k_b - km, r->t + km, o->var + km, 0.05, 3, &b2, NULL, NULL);
  }
  o->relax_time = o->D_c > 0 ? o->L_eff * o->L_eff / (TB_PI * TB_PI * o->D_c) : NAN;
  o->end_over_relax = r->t[nt - 1] / o->relax_time;
}

/* The collapse of the profiles p recentred on their own mean, over [k_s, k_b). */
/* The full width at half maximum of the profile rows [k0, k1] averaged (c: unit integral,
 * slices of width w at r->xc), interpolated linearly on both flanks of the peak. */
static double fwhm_rows(const tb_record *r, const double *c, int k0, int k1) {
  const int ns = r->ns, nt = r->nt;
  double *a = calloc((size_t)ns, sizeof *a);
  if (!a || ns < 3) return free(a), NAN;
  int q = 0;
  for (int i = k0; i <= k1; i++)
    if (i >= 0 && i < nt) {
      for (int j = 0; j < ns; j++)
        a[j] += c[(size_t)i * ns + j];
      q++;
    }
  int jm = 0;
  for (int j = 0; j < ns; j++)
    if (a[j] > a[jm]) jm = j;
  const double half = 0.5 * a[jm];
  double lo = NAN, hi = NAN;
  for (int j = jm; j > 0; j--)
    if (a[j - 1] < half) {
      lo = r->xc[j - 1] + (r->xc[j] - r->xc[j - 1]) * (half - a[j - 1]) / (a[j] - a[j - 1]);
      break;
    }
  for (int j = jm; j + 1 < ns; j++)
    if (a[j + 1] < half) {
      hi = r->xc[j] + (r->xc[j + 1] - r->xc[j]) * (a[j] - half) / (a[j] - a[j + 1]);
      break;
    }
  free(a);
  return q ? hi - lo : NAN;
}

/* The core's width (FWHM) at the window's ends: a diffusing pulse widens its core with its
 * variance, a band keeps its core and spreads, if at all, in its tails. Each end averages
 * the profiles of one rotation inside the window (its first rotation, its last), so that a
 * window's widths do not change when its record is continued past t_b: averaged about t_b
 * instead, a record that ends at t_b gets half the rows, all before it, and on the flat-topped
 * profiles of L = 420 d_S that moved one run's width at rotation 100 by 20 d_S. */
static void core_width(const tb_record *r, const double *c, tb_record_result *o) {
  /* rows per rotation - 1; 0 (one row) for a record sampled a rotation apart or more */
  const int per = r->nt > 1 ? (int)(r->period / (r->t[1] - r->t[0]) + 0.5) : 1;
  const int h = per > 1 ? per - 1 : 0;
  const int a0 = o->k_a, b1 = o->k_b - 1;
  o->fwhm_a = fwhm_rows(r, c, a0, a0 + h < b1 ? a0 + h : b1);
  o->fwhm_b = fwhm_rows(r, c, b1 - h > a0 ? b1 - h : a0, b1);
}

/* The second moment and fourth cumulant of rows [k0, k1] (each about its own mean), averaged. */
static void moments_rows(const tb_record *r, const double *c, int k0, int k1, double *m2,
                         double *k4) {
  const int ns = r->ns, nt = r->nt;
  double s2 = 0, s4 = 0;
  int q = 0;
  for (int i = k0; i <= k1; i++) {
    if (i < 0 || i >= nt) continue;
    const double *row = c + (size_t)i * ns;
    double w = 0, m1 = 0;
    for (int j = 0; j < ns; j++)
      w += row[j], m1 += row[j] * r->xc[j];
    if (!(w > 0)) continue;
    m1 /= w;
    double a2 = 0, a4 = 0;
    for (int j = 0; j < ns; j++) {
      const double d = r->xc[j] - m1, d2 = d * d;
      a2 += row[j] * d2, a4 += row[j] * d2 * d2;
    }
    s2 += a2 / w, s4 += a4 / w, q++;
  }
  *m2 = q ? s2 / q : NAN;
  *k4 = q ? s4 / q - 3 * (*m2) * (*m2) : NAN;
}

/* The profile's shape at the window's ends (the rows of core_width): its excess kurtosis, and
 * what constant-D diffusion from the t_a profile gives at t_b (kurt_pred_b). */
static void profile_shape(const tb_record *r, const double *c, tb_record_result *o) {
  const int per = r->nt > 1 ? (int)(r->period / (r->t[1] - r->t[0]) + 0.5) : 1;
  const int h = per > 1 ? per - 1 : 0;
  const int a0 = o->k_a, b1 = o->k_b - 1;
  double m2a, k4a, m2b, k4b;
  moments_rows(r, c, a0, a0 + h < b1 ? a0 + h : b1, &m2a, &k4a);
  moments_rows(r, c, b1 - h > a0 ? b1 - h : a0, b1, &m2b, &k4b);
  o->kurt_a = m2a > 0 ? k4a / (m2a * m2a) : NAN;
  o->kurt_b = m2b > 0 ? k4b / (m2b * m2b) : NAN;
  o->kurt_pred_b = m2b > 0 ? k4a / (m2b * m2b) : NAN;
  /* the same against time, over a rotation's rows ending at each sample, and constant D's from
   * the t_a profile where the window has begun */
  o->kurt = malloc((size_t)r->nt * sizeof *o->kurt);
  o->kurt_pred = malloc((size_t)r->nt * sizeof *o->kurt_pred);
  if (!o->kurt || !o->kurt_pred) return;
  for (int k = 0; k < r->nt; k++) {
    double m2, k4;
    moments_rows(r, c, k - h, k, &m2, &k4);
    o->kurt[k] = m2 > 0 ? k4 / (m2 * m2) : NAN;
    o->kurt_pred[k] = k >= a0 + h && m2 > 0 ? k4a / (m2 * m2) : NAN;
  }
}

static void collapse_recentred(const tb_record *r, const tb_profiles *p, tb_record_result *o) {
  const int cs = o->k_s, ce = o->k_b;
  double *crc = malloc((size_t)p->nt * p->nx * sizeof *crc);
  tb_profiles_recentre(p, crc, NULL);
  const tb_profiles prc = {p->nt, p->nx, p->t, p->x, crc};
  o->alpha_rc = o->alpha_rc_t0 = o->t0_rc = NAN;
  if (ce - cs >= 3) {
    o->alpha_rc = tb_collapse_alpha(&prc, cs, ce, 0, 0.05, 1.5, NULL);
    o->alpha_rc_t0 = tb_collapse_alpha_t0(&prc, cs, ce, 2 * r->t[ce - 1], &o->t0_rc, NULL);
  }
  free(crc);
}

/* The collapse of what a camera sees (surface and wall layers) and of the back-lit shadow. */
static void collapse_camera(const tb_record *r, int pulse, double w, tb_record_result *o) {
  const int nt = r->nt, ns = r->ns, cs = o->k_s, ce = o->k_b;
  o->alpha_cam = o->alpha_shadow = NAN;
  if (!(r->cam_small && pulse && ce - cs >= 3)) return;
  double *cc = normalised(r->cam_small, r->cam_all, nt, ns, w);
  const tb_profiles pc = {nt, ns, r->t, r->xc, cc};
  o->alpha_cam = tb_collapse_alpha(&pc, cs, ce, 0, 0.05, 1.5, NULL);
  free(cc);
  cc = normalised(r->shadow, NULL, nt, ns, w);
  const tb_profiles ps = {nt, ns, r->t, r->xc, cc};
  o->alpha_shadow = tb_collapse_alpha(&ps, cs, ce, 0, 0.05, 1.5, NULL);
  free(cc);
}

/* D(c) = D0 (c L)^m from the fluxes over the window, and binned in c L (0.05 to 20, geometric),
 * for a pulse: the profiles p smoothed over +-5 samples, differences over +-10, every row used
 * inside [k_a, k_b) (tb_flux_diffusivity: the integral form, the pulse's drift taken out). */
static void diffusivity_of_c(const tb_profiles *p, int pulse, tb_record_result *o) {
  const int nt = p->nt, ns = p->nx;
  o->dc_m = o->dc_D0 = o->dc_Dconst = o->dc_gain = NAN;
  for (int b = 0; b < TB_DC_BINS; b++)
    o->dc_bin[b] = NAN, o->dc_count[b] = 0;
  if (!pulse) return;
  double *sm = malloc((size_t)nt * ns * sizeof *sm);
  for (int k = 0; k < nt; k++)
    for (int j = 0; j < ns; j++) {
      double s = 0;
      int m = 0;
      for (int q = k - 5; q <= k + 5; q++)
        if (q >= 0 && q < nt) s += p->c[(size_t)q * ns + j], m++;
      sm[(size_t)k * ns + j] = s / m;
    }
  const tb_profiles psm = {nt, ns, p->t, p->x, sm};
  /* rows whose smoothed differences stay inside the window [k_a, k_b) (the window's end was once
   * ignored: every window from one t_a gave one D) */
  const int lag = 10, k0 = o->k_a + lag + 5, k1 = o->k_b - lag - 5;
  if (tb_flux_diffusivity(&psm, k0, k1, lag, 1 / o->L_eff, 0.05, &o->dc_D0, &o->dc_m,
                          &o->dc_Dconst, &o->dc_gain))
    o->dc_m = o->dc_D0 = o->dc_Dconst = o->dc_gain = NAN;
  for (int b = 0; b <= TB_DC_BINS; b++)
    o->dc_edges[b] = 0.05 * pow(400.0, (double)b / TB_DC_BINS);
  tb_flux_binned(&psm, k0, k1, lag, 1 / o->L_eff, TB_DC_BINS, o->dc_edges, o->dc_bin,
                 o->dc_count);
  free(sm);
}

/* The mean of v[k_end .. nt), NaN where the record lacks the series (v NULL). */
static double tail_mean(const double *v, int k_end, int nt) {
  if (!v) return NAN;
  double s = 0;
  for (int k = k_end; k < nt; k++)
    s += v[k];
  return s / (nt - k_end);
}

/* The end state, over the last 10 % of the run: the MSD, the bed, and the profile c near the
 * plates against the middle half. */
static void end_state(const tb_record *r, const double *c, tb_record_result *o) {
  const int nt = r->nt, ns = r->ns;
  const int k_end = nt - (nt / 10 > 1 ? nt / 10 : 1);
  o->msd_end = tail_mean(r->msd, k_end, nt);
  o->fill_end = r->fill[nt - 1], o->packing_end = r->packing[nt - 1];
  /* the axial mixing and the flowing layer: NaN where the file lacks them, where a sample has one
   * species, or (the wavelength) where a sample of the last 10 % had no band */
  o->mix_start = r->mix ? r->mix[0] : NAN;
  o->mix_end = tail_mean(r->mix, k_end, nt), o->bands_end = tail_mean(r->bands, k_end, nt);
  o->wavelength_end = tail_mean(r->wavelength, k_end, nt);
  o->flow_end = tail_mean(r->flow, k_end, nt), o->vsurf_end = tail_mean(r->vsurf, k_end, nt);
  o->core_end = tail_mean(r->core, k_end, nt);
  double mid = 0, end = 0;
  int nm = 0, ne = 0;
  for (int j = 0; j < ns; j++) {
    double v = 0;
    for (int k = k_end; k < nt; k++)
      v += c[(size_t)k * ns + j];
    v /= (nt - k_end);
    if (fabs(r->xc[j]) < 0.25 * r->length) mid += v, nm++;
    if (j < 3 || j >= ns - 3) end += v, ne++;
  }
  o->drop = o->plate_ratio_end = nm && ne && mid > 0 ? (end / ne) / (mid / nm) : NAN;
}

int tb_record_analyze(const tb_record *r, const tb_analyze_opts *opts, tb_record_result *o, tb_err *err) {
  memset(o, 0, sizeof *o);
  const int nt = r->nt, ns = r->ns;
  const double d = r->species == TB_SMALL ? r->d_small : r->d_large;
  const int pulse = strcmp(r->kind, "pulse") == 0;
  o->L_eff = r->length - d;
  o->l = pulse ? r->pulse_length : 2 * r->track_halfwidth;
  o->msd_inf = (o->L_eff * o->L_eff + o->l * o->l) / 12;
  if (choose_window(r, opts, pulse, o, err)) return -1;
  msd_measures(r, o);
  /* the tracked species' profiles, normalised */
  const double w = ns > 1 ? r->xc[1] - r->xc[0] : r->length;
  double *c = normalised(r->species == TB_SMALL ? r->small : r->large, NULL, nt, ns, w);
  const tb_profiles p = {nt, ns, r->t, r->xc, c};
  profile_variance(r, c, w, o);
  collapse(r, &p, o);
  variance_fits(r, o);
  drift_measures(r, o);
  core_width(r, c, o);
  collapse_recentred(r, &p, o);
  collapse_camera(r, pulse, w, o);
  diffusivity_of_c(&p, pulse, o);
  end_state(r, c, o);
  profile_shape(r, c, o);
  tb_window_measures(r, o);
  free(c);
  if (!pulse) /* the profile of a monodisperse drum is uniform: no collapse to test (the paper's
               * self-diffusion is measured by the tracked grains' MSD alone) */
    o->alpha = o->alpha_se = o->alpha_q = o->alpha_t0 = o->t0 = o->alpha_var = o->D_var =
        o->var_growth = o->q_lin[0] = o->q_lin[1] = o->q_log[0] = o->q_log[1] = o->alpha_v =
            o->var_b = o->alpha_v1 = o->alpha_v2 = o->alpha_rc = o->alpha_rc_t0 = o->t0_rc =
                o->plate_ratio_end =
                o->fwhm_a = o->fwhm_b = o->kurt_a = o->kurt_b = o->kurt_pred_b = NAN;
  if (!pulse) {
    free(o->kurt), free(o->kurt_pred);
    o->kurt = o->kurt_pred = NULL;
    o->ml_obs = o->ml_lo[0] = o->ml_lo[1] = o->ml_hi[0] = o->ml_hi[1] = NAN;
    for (int i = 0; i < TB_WG; i++)
      for (int j = 0; j < TB_WG; j++)
        o->wg_alpha[i][j] = NAN;
  }
  return 0;
}

int tb_window_confined(const tb_record_result *o) {
  return isfinite(o->t_conf) && o->t_b > o->t_conf + 1e-9 && o->plate_ratio_end >= 0.1;
}

int tb_alpha_v_at_bound(double a) { return isfinite(a) && (a <= 0.03 || a >= 1.49); }

/* The shape: diffusion with a constant D conserves the fourth cumulant, so it rounds a flat top
 * towards the Gaussian as the variance grows; a profile that keeps its flat top with fronts
 * (kurtosis at t_b well below the constant-D prediction, and below -0.3) spreads by another
 * process, whatever its exponent. Said after whatever the verdict says. */
static void append_shape(int n, const tb_record_result *const *res, tb_verdict *v) {
  double dk[256] = {0}, kb = 0, kp = 0;
  int nk = 0;
  for (int i = 0; i < n && nk < 256; i++)
    if (isfinite(res[i]->kurt_b) && isfinite(res[i]->kurt_pred_b))
      dk[nk++] = res[i]->kurt_b - res[i]->kurt_pred_b, kb += res[i]->kurt_b,
      kp += res[i]->kurt_pred_b;
  v->shape = tb_pool(nk, dk);
  v->flat = nk >= 2 && v->shape.hi < 0 && kb / nk < -0.3;
  const size_t u = strlen(v->text);
  if (v->flat && u < sizeof v->text)
    snprintf(v->text + u, sizeof v->text - u,
             "; caution: not the shape of constant-D diffusion: excess kurtosis %.2f at t_b, "
             "where constant-D diffusion from the t_a profile gives %.2f (difference %.2f +- "
             "%.2f, %d dof, 95 %% [%.2f, %.2f]): a flat top with fronts",
             kb / nk, kp / nk, v->shape.mean, v->shape.se, v->shape.dof, v->shape.lo,
             v->shape.hi);
}

void tb_spreading_verdict(int n, const tb_record_result *const *res, tb_verdict *v) {
  memset(v, 0, sizeof *v);
  double a[256] = {0}, growth = INFINITY;
  int m = 0;
  for (int i = 0; i < n && m < 256; i++) {
    a[m++] = res[i]->alpha_v;
    if (res[i]->var_growth < growth) growth = res[i]->var_growth;
  }
  v->alpha = tb_pool(m, a);
  v->from_half = fabs(v->alpha.mean - 0.5) / v->alpha.se;
  v->from_third = fabs(v->alpha.mean - 1.0 / 3.0) / v->alpha.se;
  v->kind = TB_VERDICT_NOT_MEASURABLE;
  if (!(growth >= 2)) {
    snprintf(v->text, sizeof v->text,
             "not measurable yet: the profile's variance grows only %.2fx over the window (at "
             "least 2x is needed; the pulse's initial width dominates)",
             growth);
    return;
  }
  for (int i = 0; i < n; i++)
    if (tb_window_confined(res[i])) {
      snprintf(v->text, sizeof v->text,
               "not measurable yet: the window runs past the onset of confinement (%.3g s, "
               "where the confined law falls 5 %% below free diffusion; the window ends at "
               "%.3g s): there the plates, not the spreading law, bend the variance's growth",
               res[i]->t_conf, res[i]->t_b);
      return;
    }
  int bound = 0;
  char which[160] = "";
  for (int i = 0; i < n; i++)
    if (tb_alpha_v_at_bound(res[i]->alpha_v)) {
      const size_t u = strlen(which);
      if (u < sizeof which - 40)
        snprintf(which + u, sizeof which - u, "%s%d: %.3f", bound ? ", " : "", i + 1,
                 res[i]->alpha_v);
      bound++;
    }
  if (bound) {
    snprintf(v->text, sizeof v->text,
             "not measurable yet: in %d of %d realisations (%s) the fit var = b + A t^(2 alpha) "
             "ends at its search's bound (alpha 0.025 or 1.5): over this window the offset takes "
             "the growth, and no exponent is determined",
             bound, n, which);
    append_shape(n, res, v);
    return;
  }
  if (v->alpha.n < 2) {
    snprintf(v->text, sizeof v->text,
             "not measurable yet: %s (alpha_v = %.3f); the spread between realisations is not "
             "known, and blocks of one smooth run are correlated and far too small to carry a "
             "verdict",
             v->alpha.n ? "one realisation" : "no finite alpha_v", v->alpha.mean);
    return;
  }
  v->kind = tb_law_kind(&v->alpha);
  static const char *NAME[] = {"", "t^1/2 (normal diffusion)", "t^1/3 (Khan et al.)",
                               "neither t^1/2 nor t^1/3", "cannot tell t^1/2 from t^1/3"};
  const int k = snprintf(v->text, sizeof v->text,
                         "%s: alpha_v = %.3f +- %.3f (SE between %d realisations, %d dof; 95 %% "
                         "interval [%.3f, %.3f] with t = %.2f): %.1f SE from 1/2, %.1f SE from 1/3",
                         NAME[v->kind], v->alpha.mean, v->alpha.se, v->alpha.n, v->alpha.dof,
                         v->alpha.lo, v->alpha.hi, v->alpha.t95, v->from_half, v->from_third);
  /* one power law over the window? alpha_v over its second half in log time against its first */
  /* (a half whose fit ends at its search's bound, where the whole window's does not, has no
   * power law of its own: that says the same) */
  double d[256] = {0}, a1 = 0, a2 = 0;
  int nd = 0, bound1 = 0, bound2 = 0;
  for (int i = 0; i < n && nd < 256; i++) {
    const double x1 = res[i]->alpha_v1, x2 = res[i]->alpha_v2;
    bound1 += tb_alpha_v_at_bound(x1), bound2 += tb_alpha_v_at_bound(x2);
    if (!isfinite(x1) || !isfinite(x2) || tb_alpha_v_at_bound(x1) || tb_alpha_v_at_bound(x2))
      continue;
    d[nd++] = x2 - x1, a1 += x1, a2 += x2;
  }
  v->stage = tb_pool(nd, d);
  const int differ = nd >= 2 && (v->stage.lo > 0 || v->stage.hi < 0);
  /* halves farther apart than the two laws the verdict tells apart (1/2 - 1/3), in a change that
   * these realisations cannot test (its 95 % interval holds 0): said too, since then the
   * window's alpha_v may be an average of two stages as far apart as the laws themselves */
  v->untested = nd >= 2 && !differ && fabs(v->stage.mean) > 0.5 - 1.0 / 3.0;
  v->stages = differ || bound1 || bound2 || v->untested;
  size_t u = k > 0 && (size_t)k < sizeof v->text ? (size_t)k : sizeof v->text;
  if (v->stages && u < sizeof v->text)
    u += (size_t)snprintf(v->text + u, sizeof v->text - u,
                          differ || bound1 || bound2
                              ? "; caution: not one power law over the window, so alpha_v "
                                "averages stages:"
                              : "; caution: perhaps not one power law over the window, so "
                                "alpha_v may average stages:");
  if (differ && u < sizeof v->text)
    u += (size_t)snprintf(v->text + u, sizeof v->text - u,
                          " the exponent changes within it (alpha_v over its first and second "
                          "half in log time %.2f and %.2f; difference %.2f +- %.2f, %d dof, 95 %% "
                          "[%.2f, %.2f])",
                          a1 / nd, a2 / nd, v->stage.mean, v->stage.se, v->stage.dof,
                          v->stage.lo, v->stage.hi);
  if (v->untested && u < sizeof v->text)
    u += (size_t)snprintf(v->text + u, sizeof v->text - u,
                          " alpha_v over its first and second half in log time %.2f and %.2f, "
                          "farther apart than 1/2 and 1/3, a change that %d realisations cannot "
                          "test (difference %.2f +- %.2f, %d dof, 95 %% [%.2f, %.2f])",
                          a1 / nd, a2 / nd, nd, v->stage.mean, v->stage.se, v->stage.dof,
                          v->stage.lo, v->stage.hi);
  if ((bound1 || bound2) && u < sizeof v->text)
    snprintf(v->text + u, sizeof v->text - u,
             "%s the fit over one half in log time ends at its search's bound in %d of %d "
             "realisations (first half %d, second %d): that half's growth follows no power law "
             "with an offset",
             differ || v->untested ? ";" : "", bound1 + bound2 > n ? n : bound1 + bound2, n,
             bound1, bound2);
  /* the window grid (issue 30 (a)): the verdict stands only where every sub-window says the
   * same as alpha_v over the whole window */
  tb_window_grid g;
  tb_window_grid_pool(n, res, &g);
  if (g.cells > 0) {
    char was[sizeof v->text];
    memcpy(was, v->text, sizeof was);
    if (g.kind_all == TB_VERDICT_NOT_ONE_LAW)
      v->kind = TB_VERDICT_NOT_ONE_LAW,
      snprintf(v->text, sizeof v->text, "not one power law over this window: %.760s; over the "
               "whole window, %.1100s", g.text, was);
    else if (g.kind_all != (int)v->kind)
      v->kind = TB_VERDICT_NOT_MEASURABLE,
      snprintf(v->text, sizeof v->text, "not measurable yet: the estimators disagree: %.760s; "
               "over the whole window, %.1100s", g.text, was);
    else
      snprintf(v->text, sizeof v->text, "%.1100s; %.760s", was, g.text);
  }
  append_shape(n, res, v);
}

void tb_drift_summary(int n, const tb_record_result *const *res, tb_drift *d) {
  memset(d, 0, sizeof *d);
  double x[256] = {0}, s2 = 0, diff = 0, share = 0;
  int m = 0;
  for (int i = 0; i < n && m < 256; i++) {
    const tb_record_result *o = res[i];
    if (!isfinite(o->drift_b)) continue;
    x[m++] = o->drift_b;
    s2 += o->drift_b * o->drift_b, diff += o->drift_diffusive, share += o->drift_share;
    d->positive += o->drift_b > 0, d->negative += o->drift_b < 0;
    d->significant += fabs(o->drift_b) > 5 * o->drift_diffusive;
  }
  d->at_b = tb_pool(m, x);
  if (!m) {
    d->rms = d->diffusive = d->share = NAN;
    snprintf(d->text, sizeof d->text,
             "not measurable: the files hold no <x - x0> (series/mean_dx)");
    return;
  }
  d->rms = sqrt(s2 / m), d->diffusive = diff / m, d->share = share / m;
  int k = snprintf(d->text, sizeof d->text,
                   "<x - x0> at the window's end: rms %.3g m over %d realisation%s (%d to +x, %d "
                   "to -x; %d beyond 5x the %.2g m that independent diffusion of the tracked "
                   "grains would give); drift^2 is %.0f %% of the MSD there",
                   d->rms, m, m > 1 ? "s" : "", d->positive, d->negative, d->significant,
                   d->diffusive, 100 * d->share);
  if (m >= 2 && k > 0 && (size_t)k < sizeof d->text)
    k += snprintf(d->text + k, sizeof d->text - (size_t)k,
                  "; mean %.3g +- %.2g m (%d dof; 95 %% interval [%.3g, %.3g]%s)", d->at_b.mean,
                  d->at_b.se, d->at_b.dof, d->at_b.lo, d->at_b.hi,
                  d->at_b.lo <= 0 && d->at_b.hi >= 0 ? ": no preferred side"
                                                     : ": a preferred side");
  /* the drift as a process over the window: rms, autocorrelation, memory, and a period only
   * where the autocorrelation returns (issue 30 (d)) */
  double pr[256], pa[3][256], pm[256], pp[256];
  int npr = 0, na[3] = {0, 0, 0}, npm = 0, npp = 0;
  for (int i = 0; i < n && i < 256; i++) {
    const tb_record_result *o = res[i];
    if (isfinite(o->drift_rms)) pr[npr++] = o->drift_rms;
    for (int j = 0; j < 3; j++)
      if (isfinite(o->drift_acf[j])) pa[j][na[j]++] = o->drift_acf[j];
    if (isfinite(o->drift_memory)) pm[npm++] = o->drift_memory;
    if (isfinite(o->drift_period)) pp[npp++] = o->drift_period;
  }
  d->rms_process = tb_pool(npr, pr), d->memory = tb_pool(npm, pm), d->period = tb_pool(npp, pp);
  for (int j = 0; j < 3; j++)
    d->acf[j] = tb_pool(na[j], pa[j]);
  d->periodic = npp;
  if (npr && k > 0 && (size_t)k < sizeof d->text) {
    k += snprintf(d->text + k, sizeof d->text - (size_t)k,
                  "; as a process over the window (a rotation's means): rms %.3g m",
                  d->rms_process.mean);
    if (d->rms_process.n >= 2 && (size_t)k < sizeof d->text)
      k += snprintf(d->text + k, sizeof d->text - (size_t)k, " +- %.2g (%d dof)",
                    d->rms_process.se, d->rms_process.dof);
    for (int j = 0; j < 3 && (size_t)k < sizeof d->text; j++)
      if (d->acf[j].n)
        k += snprintf(d->text + k, sizeof d->text - (size_t)k, "%s %.2f at %d rotations",
                      j ? "," : ", autocorrelation", d->acf[j].mean, 10 * (j + 1));
    if ((size_t)k < sizeof d->text)
      k += d->memory.n >= 2
               ? snprintf(d->text + k, sizeof d->text - (size_t)k,
                          ", memory (1/e) %.3g +- %.2g rotations (%d dof; 95 %% [%.3g, %.3g])",
                          d->memory.mean, d->memory.se, d->memory.dof, d->memory.lo,
                          d->memory.hi)
           : d->memory.n == 1 ? snprintf(d->text + k, sizeof d->text - (size_t)k,
                                         ", memory (1/e) %.3g rotations (one run)",
                                         d->memory.mean)
                              : snprintf(d->text + k, sizeof d->text - (size_t)k,
                                         ", memory not measurable yet (longer than half the "
                                         "window)");
    if ((size_t)k < sizeof d->text)
      k += npp ? snprintf(d->text + k, sizeof d->text - (size_t)k,
                          "; a period in %d of %d runs' autocorrelation (%.3g rotations)", npp,
                          npr, d->period.mean)
               : snprintf(d->text + k, sizeof d->text - (size_t)k,
                          "; no run's autocorrelation returns (a minimum below -0.3, then a "
                          "maximum above +0.3): it reverts and forgets, no period");
  }
  /* the wandering over the whole runs: each run's mean half-period, excursion and onset */
  double hp[256], ex[256], on[256];
  int nh = 0, ne = 0, no = 0;
  for (int i = 0; i < n && i < 256; i++) {
    const tb_record_result *o = res[i];
    if (!isfinite(o->drift_b)) continue;
    d->turns += o->drift_nturn, d->turning += o->drift_nturn > 0;
    if (isfinite(o->drift_half_period)) hp[nh++] = o->drift_half_period;
    if (isfinite(o->drift_excursion)) ex[ne++] = o->drift_excursion;
    if (isfinite(o->drift_onset)) on[no++] = o->drift_onset;
  }
  d->half_period = tb_pool(nh, hp), d->excursion = tb_pool(ne, ex), d->onset = tb_pool(no, on);
  if (k <= 0 || (size_t)k >= sizeof d->text) return;
  if (!d->turns) {
    snprintf(d->text + k, sizeof d->text - (size_t)k,
             "; over the runs it never turns back beyond 5x that scale (no wandering)");
    return;
  }
  k += snprintf(d->text + k, sizeof d->text - (size_t)k,
                "; over the runs it wanders: %d turning point%s in %d of %d runs (back by half "
                "the run's largest excursion, beyond 5x the diffusive scale; reversals, not a "
                "period: a mean-reverting walk makes them too)",
                d->turns, d->turns > 1 ? "s" : "", d->turning, m);
  const tb_pooled *q[3] = {&d->half_period, &d->excursion, &d->onset};
  static const char *what[3] = {"half-period", "excursion at the turning points", "onset"};
  static const char *unit[3] = {"rotations", "m", "rotations"};
  for (int j = 0; j < 3 && k > 0 && (size_t)k < sizeof d->text; j++) {
    if (q[j]->n >= 2)
      k += snprintf(d->text + k, sizeof d->text - (size_t)k,
                    "; %s %.3g +- %.2g %s (n = %d, %d dof; 95 %% [%.3g, %.3g])", what[j],
                    q[j]->mean, q[j]->se, unit[j], q[j]->n, q[j]->dof, q[j]->lo, q[j]->hi);
    else if (q[j]->n == 1)
      k += snprintf(d->text + k, sizeof d->text - (size_t)k, "; %s %.3g %s (one run)", what[j],
                    q[j]->mean, unit[j]);
    else if (j == 0)
      k += snprintf(d->text + k, sizeof d->text - (size_t)k,
                    "; half-period not measurable yet: no run has two turning points");
  }
}

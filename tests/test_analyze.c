/* tumble analyze end to end on synthetic files written in tumble's own output layout (the
 * datasets and the profile attribute that tb_record_read reads), each with a known answer:
 *   gauss     a Gaussian pulse spreading normally in L = 420 d_S, counts with Poisson noise, MSD
 *             2 D t: D, beta = 1, alpha_var = alpha_t0 = 1/2, D(c) exponent 0;
 *   third     a pulse whose width grows as t^1/3 (MSD as t^2/3): alpha = 1/3, beta = 2/3;
 *   confined  the confined solution of a finite pulse in L = 60 d_S (theory.c): D from the
 *             confined fit, the MSD's saturation;
 *   nonlinear a pulse spreading by dc/dt = d/dx (D0 (c L) dc/dx) (finite volumes): D(c) exponent 1;
 *   flat      a flat-topped profile with sharp fronts whose variance grows as gauss's: excess
 *             kurtosis -1.2 where constant-D diffusion from its first profile predicts nearly 0.
 * Each value must come back within its stated uncertainty (the block standard error, 3 SE) and
 * within a fixed tolerance of the truth.
 * Then (issue 17) finite pulses as the paper's grid starts them (a uniform slab of l = 25 d_S),
 * four realisations each, spreading as t^1/2, as t^1/3, and as t^1/2 while drifting to 0.1 L:
 * every estimator of the spreading (alpha_v, beta_c, D_c, the recentred collapse where it is
 * measurable) must hold the truth in its t interval between realisations, the verdict must name
 * the truth (and refuse one realisation), the drift must be reported as itself, and constant-D
 * data must give no evidence for D(c). Student's t quantiles against tables. */
#define _POSIX_C_SOURCE 200809L
#include <hdf5.h>
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/analysis/record.h"
#include "tumble/analysis/diffusion.h"
#include "tumble/io/output.h"
#include "tumble/model/params.h"
#include "tumble/analysis/theory.h"

static unsigned long long rng = 987654321;
static double urand(void) {
  rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((rng >> 11) + 0.5) / 9007199254740992.0;
}
static double grand(void) { return sqrt(-2 * log(urand())) * cos(6.283185307179586 * urand()); }

static void put(hid_t g, const char *name, int rank, hsize_t n0, hsize_t n1, hid_t type,
                const void *v) {
  hsize_t dims[2] = {n0, n1};
  hid_t sp = H5Screate_simple(rank, dims, NULL);
  hid_t d = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  H5Dclose(d), H5Sclose(sp);
}

/* write a file: nt samples every dt_s, ns slices of width w over the drum, the small grains'
 * counts per slice (nt * ns) and the MSD */
static void write_file_dx(const char *path, double length, double pulse, int nt, double dt_s,
                          int ns, const double *counts, const double *msd, const double *mdx) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = length;
  prof.p.pulse_length = pulse;
  prof.p.scene_kind = TB_SCENE_PULSE;
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  tb_params_write(&prof.p, m);
  fclose(m);
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  tb_output_attr_str(f, "profile", text);
  free(text);
  hid_t gs = H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t gp = H5Gcreate2(f, "profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  double *t = malloc(nt * sizeof *t), *rot = malloc(nt * sizeof *rot), *one = malloc(nt * sizeof *one);
  double *m2 = malloc(2 * nt * sizeof *m2), *tr = malloc(2 * nt * sizeof *tr);
  for (int k = 0; k < nt; k++) {
    t[k] = k * dt_s, rot[k] = t[k] * prof.p.rotation_rate, one[k] = 1;
    m2[2 * k] = msd[k], m2[2 * k + 1] = NAN, tr[2 * k] = 10300, tr[2 * k + 1] = 0;
  }
  put(gs, "time", 1, nt, 0, H5T_NATIVE_DOUBLE, t);
  put(gs, "rotations", 1, nt, 0, H5T_NATIVE_DOUBLE, rot);
  put(gs, "segregation", 1, nt, 0, H5T_NATIVE_DOUBLE, one);
  put(gs, "fill_area", 1, nt, 0, H5T_NATIVE_DOUBLE, one);
  put(gs, "packing_fraction", 1, nt, 0, H5T_NATIVE_DOUBLE, one);
  put(gs, "angle_deg", 1, nt, 0, H5T_NATIVE_DOUBLE, one);
  put(gs, "msd", 2, nt, 2, H5T_NATIVE_DOUBLE, m2);
  put(gs, "tracked_count", 2, nt, 2, H5T_NATIVE_DOUBLE, tr);
  if (mdx) {
    for (int k = 0; k < nt; k++)
      m2[2 * k] = mdx[k], m2[2 * k + 1] = NAN;
    put(gs, "mean_dx", 2, nt, 2, H5T_NATIVE_DOUBLE, m2);
  }
  double *xc = malloc(ns * sizeof *xc), *zero = calloc((size_t)nt * ns, sizeof *zero);
  const double w = length / ns;
  for (int j = 0; j < ns; j++)
    xc[j] = -0.5 * length + (j + 0.5) * w;
  put(gp, "centers", 1, ns, 0, H5T_NATIVE_DOUBLE, xc);
  put(gp, "small", 2, nt, ns, H5T_NATIVE_DOUBLE, counts);
  put(gp, "large", 2, nt, ns, H5T_NATIVE_DOUBLE, zero);
  H5Gclose(gs), H5Gclose(gp), H5Fclose(f);
  free(t), free(rot), free(one), free(m2), free(tr), free(xc), free(zero);
}

static void write_file(const char *path, double length, double pulse, int nt, double dt_s, int ns,
                       const double *counts, const double *msd) {
  write_file_dx(path, length, pulse, nt, dt_s, ns, counts, msd, NULL);
}

static int analyse(const char *path, tb_record *r, tb_record_result *o) {
  tb_err err;
  tb_err_clear(&err);
  if (tb_record_read(r, path, &err) || tb_record_analyze(r, NULL, o, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return -1;
  }
  printf("%s: D %.4g +- %.2g, beta %.3f +- %.3f, D_conf %.4g, alpha %.3f +- %.3f, alpha_t0 %.3f, "
         "alpha_var %.3f, D_profile %.4g, m %.2f (gain %.3g), window %.0f-%.0f s\n",
         path, o->D, o->D_se, o->beta, o->beta_se, o->D_conf, o->alpha, o->alpha_se, o->alpha_t0,
         o->alpha_var, o->D_var, o->dc_m, o->dc_gain, o->t_a, o->t_b);
  return 0;
}

/* |got - want| within max(3 SE, tol) and within tol_hard */
#define WITHIN(got, se, want, tol, what)                                                           \
  CHECK(fabs((got) - (want)) <= fmax(3 * (isfinite(se) ? (se) : 0), (tol)), "%s: %.4g +- %.2g, want %.4g", \
        what, (double)(got), (double)(se), (double)(want))

/* Student's t against tables (two-sided 95 %: t_0.975), and the interval of two realisations */
static void test_t_quantiles(void) {
  const int dof[] = {1, 2, 3, 4, 9, 30, 1000};
  const double want[] = {12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.2621572, 2.0422725,
                         1.9623391};
  for (int i = 0; i < 7; i++)
    CHECK_REL(tb_t_quantile(0.975, dof[i]), want[i], 1e-6, "t_0.975");
  CHECK_REL(tb_t_quantile(0.95, 5), 2.0150484, 1e-6, "t_0.95, 5 dof");
  CHECK_REL(tb_t_cdf(2.2621572, 9), 0.975, 1e-7, "P(T <= t_0.975), 9 dof");
  const double two[2] = {0.48, 0.52};
  const tb_pooled p = tb_pool(2, two);
  CHECK(p.n == 2 && p.dof == 1, "two realisations: n %d, dof %d", p.n, p.dof);
  CHECK_REL(p.se, 0.02, 1e-12, "SE of two values");
  CHECK_REL(p.hi - p.mean, 12.7062047 * 0.02, 1e-6, "95 % half-width from two realisations");
  const tb_pooled one = tb_pool(1, two);
  CHECK(one.n == 1 && one.dof == 0 && isnan(one.lo) && isnan(one.se),
        "one realisation: no interval (n %d, dof %d, lo %g)", one.n, one.dof, one.lo);
  printf("t quantiles: 1 dof %.4f, 3 dof %.4f; two realisations 0.50 +- 0.02 -> [%.3f, %.3f]\n",
         tb_t_quantile(0.975, 1), tb_t_quantile(0.975, 3), p.lo, p.hi);
}

/* Finite pulses in tumble's layout (L = 420 d_S, 420 slices, the paper's l = 25 d_S uniform pulse,
 * 10 300 grains with Poisson noise), each realisation with its own D (+-5 %) and a wobble of its
 * spreading (+-2 % of the width over ~60 s, as the bed's collective motion gives):
 *   half    width^2 = 2 D t: the verdict must say t^1/2
 *   third   width^2 = A t^(2/3) (Khan et al.): the verdict must say t^1/3
 *   drift   half, with the whole pulse moving to 0.1 L (<x - x0> = 0.1 L (t/T)^1.5): the drift
 *           reported as itself, the spreading exponent and D about the pulse's mean true, the
 *           naive MSD about x0 biased (as the issue measured), and the verdict t^1/2
 *   flat    half again, for D(c): constant D, so no evidence for a concentration dependence
 * Every estimator of the spreading must return the truth within its interval. */
static double last_period; /* s: the wandering's period of finite_family's last file */
static void finite_family(const char *dir, const char *name, int fam, int real, char *path,
                          size_t plen) {
  const int ns = 420, nt = 451;
  const double L = 2.1, l = 0.125, D = 1.5e-5, T = 450, N = 10300;
  const double Dr = D * (1 + 0.05 * grand()), ph = 6.283185307179586 * urand();
  const double A = 2 * Dr * pow(60.0, 1.0 / 3.0); /* width^2 = 2 D t at 60 s for 'third' */
  const double Pw = fam >= 4 ? 150 * (1 + 0.05 * grand()) : 0; /* s: 75 rotations +- 5 % */
  last_period = Pw;
  double *cnt = malloc((size_t)nt * ns * sizeof *cnt), *msd = malloc(nt * sizeof *msd);
  double *mdx = malloc(nt * sizeof *mdx);
  for (int k = 0; k < nt; k++) {
    const double t = T * k / (nt - 1);
    const double wob = 1 + 0.02 * sin(6.283185307179586 * t / 60 + ph) * (t > 0);
    /* fam 3: two stages, 2 D t to tm = 42 s (the window's middle in log time), then growing as
     * t^1.6 (alpha 0.8) */
    const double tm = 42;
    const double s2 = (fam == 1   ? A * pow(t, 2.0 / 3.0)
                       : fam == 3 ? (t < tm ? 2 * Dr * t : 2 * Dr * tm * pow(t / tm, 1.6))
                                  : 2 * Dr * t) *
                      wob;
    /* fam 4, 5: the pulse's mean oscillating with a period Pw (the L = 420 d_S wandering), of
     * 0.03 m (6 d_S) and of 1 mm (about 2x the diffusive scale at 100 s: not a wandering) */
    const double X = fam == 2   ? 0.1 * L * pow(t / T, 1.5)
                     : fam >= 4 ? (fam == 4 ? 0.03 : 0.001) * sin(6.283185307179586 * t / Pw)
                                : 0;
    mdx[k] = X + sqrt(s2 / N) * grand();
    msd[k] = s2 * (1 + 0.005 * grand()) + mdx[k] * mdx[k];
    const double s = sqrt(fmax(s2, 1e-14)) * 1.4142135623730951;
    for (int j = 0; j < ns; j++) {
      const double x = -0.5 * L + (j + 0.5) * L / ns - X;
      const double mean = N / l * (L / ns) * 0.5 * (erf((x + 0.5 * l) / s) - erf((x - 0.5 * l) / s));
      const double v = round(mean + sqrt(fmax(mean, 0)) * grand());
      cnt[(size_t)k * ns + j] = v > 0 ? v : 0;
    }
  }
  snprintf(path, plen, "%s/%s-%d.h5", dir, name, real);
  write_file_dx(path, L, l, nt, T / (nt - 1), ns, cnt, msd, mdx);
  free(cnt), free(msd), free(mdx);
}

/* The pulse's mean wandering as in L = 420 d_S: <x - x0> = 0.03 m sin(2 pi t / P), P = 75
 * rotations +- 5 % per realisation, over 225 rotations: six turning points each, half-period
 * P / 2, excursion 0.03 m, onset (half the largest) at P / 12; the spreading about the pulse's
 * mean still t^1/2. The same oscillation at 1 mm, about twice the mean's diffusive scale
 * sqrt(MSD_c / N) at 100 s, is no wandering: no turning points. */
static void test_wander(const char *dir) {
  enum { R = 4 };
  tb_record run[R];
  tb_record_result res[R];
  const tb_record_result *pr[R];
  char path[300];
  for (int fam = 4; fam <= 5; fam++) {
    int ok = 1;
    double want[R], mean_want = 0; /* each run's half-period, rotations (0.5 rev/s) */
    for (int i = 0; i < R; i++) {
      finite_family(dir, fam == 4 ? "wander" : "wobble", fam, i, path, sizeof path);
      want[i] = 0.5 * last_period * 0.5, mean_want += want[i] / R;
      ok &= analyse(path, &run[i], &res[i]) == 0;
      pr[i] = &res[i];
      if (ok)
        printf("%s %d: %d turning points, half-period %.2f rotations, excursion %.4f m, onset "
               "%.2f rotations\n",
               fam == 4 ? "wander" : "wobble", i, res[i].drift_nturn, res[i].drift_half_period,
               res[i].drift_excursion, res[i].drift_onset);
    }
    if (!ok) {
      CHECK(0, "wander: analysis failed");
      return;
    }
    tb_drift d;
    tb_drift_summary(R, pr, &d);
    printf("  drift: %s\n", d.text);
    if (fam == 4) {
      /* a turning point is the extreme of a noisy, flat-topped sine: the noise of the mean
       * (~3e-4 m after the rotation's average) moves it by ~1.7 rotations, so the half-period,
       * the mean of 5 intervals, is within 1 rotation of the run's own (3 %); the onset, on a
       * steep part, within two samples (1 rotation) of P / 12 (its threshold, half the largest
       * |X|, is raised by the noise at the top) */
      for (int i = 0; i < R; i++) {
        CHECK(res[i].drift_nturn == 6, "wander %d: %d turning points, want 6", i,
              res[i].drift_nturn);
        WITHIN(res[i].drift_half_period, NAN, want[i], 1.0, "wander: a run's half-period");
        WITHIN(res[i].drift_onset, NAN, want[i] / 6, 1.0, "wander: a run's onset");
        /* as a process: the autocorrelation returns, so a period, the sine's own */
        WITHIN(res[i].drift_period, NAN, 2 * want[i], 0.08 * 2 * want[i], "wander: its period");
        WITHIN(res[i].drift_rms, NAN, 0.03 / sqrt(2.0), 0.1 * 0.03 / sqrt(2.0), "wander: its rms");
      }
      CHECK(d.half_period.n == R && d.half_period.dof == R - 1 &&
                d.half_period.lo <= mean_want && mean_want <= d.half_period.hi,
            "wander: half-period %.2f +- %.2f rotations (n %d), 95 %% [%.2f, %.2f], want %.2f",
            d.half_period.mean, d.half_period.se, d.half_period.n, d.half_period.lo,
            d.half_period.hi, mean_want);
      WITHIN(d.excursion.mean, NAN, 0.03, 0.02 * 0.03, "wander: excursion at the turning points");
      CHECK(strstr(d.text, "wanders: 24 turning points in 4 of 4 runs") != NULL,
            "wander: the drift's text says %s", d.text);
      tb_verdict v;
      tb_spreading_verdict(R, pr, &v);
      CHECK(v.kind == TB_VERDICT_HALF, "wander: the spreading about the mean is t^1/2: %s",
            v.text);
    } else {
      CHECK(d.turns == 0 && !isfinite(d.half_period.mean) && d.onset.n == 0 &&
                strstr(d.text, "never turns back"),
            "wobble: a 1 mm oscillation (2x the diffusive scale) gave %d turning points: %s",
            d.turns, d.text);
    }
    for (int i = 0; i < R; i++)
      tb_record_result_free(&res[i]), tb_record_free(&run[i]);
  }
}

/* The drift as a process (issue 30 (d)): a mean-reverting random walk (Ornstein-Uhlenbeck, memory
 * tau = 25 rotations, rms 0.015 m) sampled 10 times a rotation, over 3 000 rotations: the
 * autocorrelation at lag j rotations is exp(-j / tau) (within its sampling error), the memory
 * (1/e) is tau, the rms is sigma, and there is no period in 20 such walks of 225 rotations (the
 * paper's run length) in at least 18 of them, where a sine of the same rms has one. */
static void test_drift_process(void) {
  const unsigned long long rng_before = rng;
  const double tau = 25, sig = 0.015, dt = 0.1;
  const double a = exp(-dt / tau), q = sig * sqrt(1 - a * a);
  enum { NL = 30000 };
  double *x = malloc(NL * sizeof *x), acf[64], rms, mem, per;
  x[0] = sig * grand();
  for (int k = 1; k < NL; k++)
    x[k] = a * x[k - 1] + q * grand();
  const int nb = tb_drift_process(NL, x, 10, acf, 64, &rms, &mem, &per);
  printf("OU walk, %d rotations: rms %.4f m (want %.4f), memory %.1f rotations (want %.0f), acf at "
         "10/20/30: %.3f %.3f %.3f (want %.3f %.3f %.3f), period %.1f\n", nb, rms, sig, mem, tau,
         acf[10], acf[20], acf[30], exp(-10 / tau), exp(-20 / tau), exp(-30 / tau), per);
  WITHIN(rms, NAN, sig, 0.15 * sig, "OU: rms");
  WITHIN(mem, NAN, tau, 0.2 * tau, "OU: memory time");
  for (int j = 10; j <= 30; j += 10)
    WITHIN(acf[j], NAN, exp(-j / tau), 0.1, "OU: autocorrelation");
  int periodic = 0, sine_periodic = 0;
  for (int w = 0; w < 20; w++) {
    x[0] = sig * grand();
    for (int k = 1; k < 2250; k++)
      x[k] = a * x[k - 1] + q * grand();
    tb_drift_process(2250, x, 10, NULL, 0, &rms, &mem, &per);
    periodic += isfinite(per);
    const double ph = 6.283185307179586 * urand();
    for (int k = 0; k < 2250; k++) /* a sine of period 60 rotations, the walk's rms, some noise */
      x[k] = sig * sqrt(2.0) * sin(6.283185307179586 * k * dt / 60 + ph) + 0.1 * sig * grand();
    tb_drift_process(2250, x, 10, NULL, 0, &rms, &mem, &per);
    sine_periodic += isfinite(per) && fabs(per - 60) <= 3;
  }
  printf("  225-rotation walks with a period: %d of 20; sines with their period found: %d of 20\n",
         periodic, sine_periodic);
  CHECK(periodic <= 2, "OU: %d of 20 mean-reverting walks called periodic", periodic);
  CHECK(sine_periodic == 20, "sine: its period found in %d of 20", sine_periodic);
  free(x);
  rng = rng_before;
}

/* A pulse whose variance grows as 2 D t to the window's middle (in log time), then as t^1.6: no
 * single exponent holds, and the verdict must say that its alpha_v averages two stages (the
 * L = 420 d_S pulse over rotations 3-100: a band, then fronts). */
static void test_stages(const char *dir) {
  enum { R = 4 };
  tb_record run[R];
  tb_record_result res[R];
  const tb_record_result *pr[R];
  char path[300];
  for (int i = 0; i < R; i++) {
    finite_family(dir, "stages", 3, i, path, sizeof path);
    if (analyse(path, &run[i], &res[i])) {
      CHECK(0, "stages: analysis failed");
      return;
    }
    pr[i] = &res[i];
    printf("stages %d: alpha_v %.3f, first half %.3f, second half %.3f (window %.0f-%.0f s)\n", i,
           res[i].alpha_v, res[i].alpha_v1, res[i].alpha_v2, res[i].t_a, res[i].t_b);
  }
  tb_verdict v;
  tb_spreading_verdict(R, pr, &v);
  printf("  verdict: %s\n", v.text);
  CHECK(v.stages && strstr(v.text, "caution: not one power law") &&
            strstr(v.text, "the exponent changes within it"),
        "stages: 2 D t then t^1.6, yet the verdict does not say the exponent changes: %s", v.text);
  /* the window grid (issue 30 (a)): its sub-windows read 1/2 early and 0.8 late, so no verdict
   * holds for the window as a whole */
  tb_window_grid g;
  tb_window_grid_pool(R, pr, &g);
  printf("  %s\n", g.text);
  CHECK(v.kind == TB_VERDICT_NOT_ONE_LAW && strstr(v.text, "not one power law over this window") &&
            g.kind_all == TB_VERDICT_NOT_ONE_LAW && g.spread > 0.1 && g.amin < 0.65 &&
            g.amax > 0.7,
        "stages: the window grid (alpha %.3f to %.3f) does not refuse the verdict: %s", g.amin,
        g.amax, v.text);
  CHECK(v.stage.lo > 0.15 && v.stage.hi < 0.45,
        "stages: the halves' difference %.3f, 95 %% [%.3f, %.3f], should hold 0.3", v.stage.mean,
        v.stage.lo, v.stage.hi);
  for (int i = 0; i < R; i++)
    tb_record_result_free(&res[i]), tb_record_free(&run[i]);
}

/* Three realisations whose halves in log time differ by more than 1/2 - 1/3 (1.10 and 0.41,
 * the L = 420 d_S runs over rotations 3-225) but too unevenly for 2 dof to call the change: the
 * verdict keeps its kind and must still say that its alpha_v may average stages; halves that
 * agree get no such caution. (tb_record_result filled by hand: the verdict reads only these.) */
static void test_stages_untested(void) {
  static const double A[3] = {0.46, 0.49, 0.48}, A1[2][3] = {{1.40, 0.80, 1.10}, {0.47, 0.52, 0.45}},
                      A2[3] = {0.40, 0.42, 0.40};
  for (int c = 0; c < 2; c++) {
    tb_record_result r[3];
    const tb_record_result *pr[3];
    for (int i = 0; i < 3; i++) {
      memset(&r[i], 0, sizeof r[i]);
      for (int a = 0; a < TB_WG; a++) /* no window grid: the verdict's halves alone */
        for (int b = 0; b < TB_WG; b++)
          r[i].wg_alpha[a][b] = NAN;
      r[i].alpha_v = A[i], r[i].alpha_v1 = A1[c][i], r[i].alpha_v2 = c ? A[i] : A2[i];
      r[i].var_growth = 50, r[i].t_conf = INFINITY, r[i].t_b = 450;
      pr[i] = &r[i];
    }
    tb_verdict v;
    tb_spreading_verdict(3, pr, &v);
    printf("stages, untested (%s): %s\n", c ? "halves agree" : "halves apart", v.text);
    CHECK(v.kind == TB_VERDICT_HALF, "stages untested: the verdict's kind changed: %s", v.text);
    if (c == 0)
      CHECK(v.untested && v.stages && v.stage.lo < 0 && v.stage.hi > 0 &&
                strstr(v.text, "cannot test") &&
                strstr(v.text, "caution: perhaps not one power law"),
            "stages untested: halves 1.10 and 0.41 at 2 dof without a caution: %s", v.text);
    else
      CHECK(!v.untested && !v.stages && !strstr(v.text, "caution"),
            "stages untested: halves that agree got a caution: %s", v.text);
  }
}

static void test_finite_pulses(const char *dir) {
  static const char *NAMES[] = {"half", "third", "drift"};
  const double D = 1.5e-5, L = 2.1;
  enum { R = 4 };
  for (int fam = 0; fam < 3; fam++) {
    tb_record run[R];
    tb_record_result res[R];
    memset(res, 0, sizeof res); /* (cppcheck cannot see that the loop below fills every one) */
    const tb_record_result *pr[R];
    char path[300];
    int ok = 1;
    double av[R], bc[R], dcv[R];
    for (int i = 0; i < R; i++) {
      finite_family(dir, NAMES[fam], fam, i, path, sizeof path);
      ok &= analyse(path, &run[i], &res[i]) == 0;
      pr[i] = &res[i];
      av[i] = res[i].alpha_v, bc[i] = res[i].beta_c, dcv[i] = res[i].D_c;
    }
    if (!ok) {
      CHECK(0, "%s: analysis failed", NAMES[fam]);
      continue;
    }
    const double want_a = fam == 1 ? 1.0 / 3.0 : 0.5;
    const tb_pooled pa = tb_pool(R, av), pb = tb_pool(R, bc), pd = tb_pool(R, dcv);
    printf("%s: alpha_v %.4f +- %.4f [%.4f, %.4f], beta_c %.4f +- %.4f, alpha_rc_t0 %.3f, "
           "alpha (about 0, from t = 0) %.3f, D_c %.4g, D %.4g, drift_b %.4g m\n",
           NAMES[fam], pa.mean, pa.se, pa.lo, pa.hi, pb.mean, pb.se, res[0].alpha_rc_t0,
           res[0].alpha, pd.mean, res[0].D, res[0].drift_b);
    CHECK(pa.lo <= want_a && want_a <= pa.hi, "%s: alpha_v interval [%.4f, %.4f] misses %.4f",
          NAMES[fam], pa.lo, pa.hi, want_a);
    CHECK(pb.lo <= 2 * want_a && 2 * want_a <= pb.hi,
          "%s: beta_c interval [%.4f, %.4f] misses %.4f", NAMES[fam], pb.lo, pb.hi, 2 * want_a);
    { /* the recentred collapse with a virtual origin, where the profiles are self-similar long
       * enough to tell (its alpha and t0 trade off: a wide spread between runs, so its interval) */
      double ac[R];
      int m = 0;
      for (int i = 0; i < R; i++)
        if (res[i].collapse_growth >= 2) ac[m++] = res[i].alpha_rc_t0;
      const tb_pooled pc = tb_pool(m, ac);
      printf("  collapse window from %.0f s, variance growth %.2fx there; alpha_rc_t0 %.3f +- "
             "%.3f [%.3f, %.3f] over %d runs%s\n",
             res[0].t_s, res[0].collapse_growth, pc.mean, pc.se, pc.lo, pc.hi, m,
             m >= 2 ? "" : ": not measurable");
      CHECK(m < 2 || (pc.lo <= want_a && want_a <= pc.hi),
            "%s: alpha_rc_t0 interval [%.3f, %.3f] misses %.4f", NAMES[fam], pc.lo, pc.hi, want_a);
    }
    { /* the core width: the exact profile's FWHM at t_b (the first run's own D is unknown
       * here, so: the width grows with the variance, by at least 1.5x over the window) */
      const double g = res[0].fwhm_b / res[0].fwhm_a;
      printf("  core width (FWHM) %.3f -> %.3f m (x%.2f) while the variance grows x%.2f\n",
             res[0].fwhm_a, res[0].fwhm_b, g, res[0].var_growth);
      CHECK(g > 1.5 && g < sqrt(res[0].var_growth) * 1.3,
            "%s: the core widens x%.2f for a variance growth x%.2f", NAMES[fam], g,
            res[0].var_growth);
    }
    tb_verdict v;
    tb_spreading_verdict(R, pr, &v);
    printf("  verdict: %s\n", v.text);
    CHECK(v.kind == (fam == 1 ? TB_VERDICT_THIRD : TB_VERDICT_HALF), "%s: the verdict says %s",
          NAMES[fam], v.text);
    { /* the matched-law test (issue 30 (b)): each law matched to the variance at t_a from
       * every origin t0 in [0, 0.9 t_a] predicts var(t_b)/var(t_a); every run picks the truth (its
       * own origin, t0 = 0, reproduces its ratio to the variance's noise), and none lies inside the
       * other law's range */
      tb_matched_law ml;
      tb_matched_law_pool(R, pr, &ml);
      printf("  matched law: %s\n", ml.text);
      const int truth = fam == 1;
      CHECK(ml.kind == (fam == 1 ? TB_VERDICT_THIRD : TB_VERDICT_HALF) &&
                ml.picks[truth] == R && ml.inside[!truth] == 0,
            "%s: the matched-law test says %s", NAMES[fam], ml.text);
      tb_matched_law_pool(1, pr, &ml);
      CHECK(ml.kind == TB_VERDICT_NOT_MEASURABLE && strstr(ml.text, "one realisation"),
            "%s, one run: the matched-law test says %s", NAMES[fam], ml.text);
    }
    for (int i = 0; i < R; i++)
      printf("  %s %d: alpha_v over the window's halves %.3f, %.3f\n", NAMES[fam], i,
             res[i].alpha_v1, res[i].alpha_v2);
    /* one power law over the whole window: its halves agree, so no caution (and constant D:
     * the shape's caution neither, even for the flat-topped slab these pulses start as) */
    CHECK(!v.flat, "%s: constant D, yet the verdict calls the shape flat: %s", NAMES[fam], v.text);
    CHECK(!v.stages && !strstr(v.text, "caution"),
          "%s: one power law, yet the verdict says its exponent changes: %s", NAMES[fam], v.text);
    { /* a half of the window whose fit ends at its bound (L = 420 d_S over rotations 3-100: the
       * band's stage) while the whole window's does not: the caution, the verdict kept */
      tb_record_result h = res[0];
      h.alpha_v1 = 0.025;
      const tb_record_result *ph[R] = {&h, pr[1], pr[2], pr[3]};
      tb_verdict vb;
      tb_spreading_verdict(R, ph, &vb);
      CHECK(vb.stages && vb.kind == v.kind && strstr(vb.text, "ends at its search's bound in 1"),
            "%s, one run's first half at its bound: the verdict says %s", NAMES[fam], vb.text);
    }
    /* one realisation is not enough for a verdict */
    tb_spreading_verdict(1, pr, &v);
    CHECK(v.kind == TB_VERDICT_NOT_MEASURABLE, "%s, one run: the verdict says %s", NAMES[fam],
          v.text);
    { /* a realisation whose fit ends at its search's bound is refused, not pooled as a value
       * (seen on pulse-L420 over rotations 30-60: 0.025 and 0.91 pooled to "0.47 +- 0.44") */
      tb_record_result lo = res[0], hi = res[0];
      lo.alpha_v = 0.025, hi.alpha_v = 1.5;
      const tb_record_result *pb[2] = {&lo, pr[1]}, *ph[2] = {pr[0], &hi};
      for (int k = 0; k < 2; k++) {
        tb_spreading_verdict(2, k ? ph : pb, &v);
        CHECK(v.kind == TB_VERDICT_NOT_MEASURABLE && strstr(v.text, "bound"),
              "%s, one run's alpha_v at the %s bound: the verdict says %s", NAMES[fam],
              k ? "upper" : "lower", v.text);
      }
    }
    tb_drift dr;
    tb_drift_summary(R, pr, &dr);
    printf("  drift: %s\n", dr.text);
    if (fam != 1) /* D about the pulse's mean, within 5 % per run's own D (+-5 %): 10 % */
      CHECK(fabs(pd.mean - D) <= fmax(pd.t95 * pd.se, 0.1 * D), "%s: D_c %.4g +- %.2g, want %.4g",
            NAMES[fam], pd.mean, pd.se, D);
    if (fam == 2) {
      const double want = 0.1 * L * pow(res[0].t_b / 450, 1.5);
      for (int i = 0; i < R; i++)
        WITHIN(res[i].drift_b, NAN, want, 0.02 * want, "drift: <x - x0> at t_b");
      CHECK(dr.significant == R && dr.positive == R, "drift: %d of %d runs seen drifting",
            dr.significant, R);
      CHECK(res[0].D > 1.3 * D && res[0].beta > 1.1,
            "drift: the MSD about x0 should be biased by the drift (D %.3g, beta %.3f)", res[0].D,
            res[0].beta);
      CHECK(dr.share > 0.2, "drift: its share of the MSD %.3f", dr.share);
      CHECK(dr.turns == 0, "drift: a drift one way, yet %d turning points", dr.turns);
    } else {
      CHECK(dr.significant == 0, "%s: %d runs seen drifting", NAMES[fam], dr.significant);
      CHECK(dr.turns == 0, "%s: no drift, yet %d turning points", NAMES[fam], dr.turns);
      CHECK(dr.at_b.lo <= 0 && dr.at_b.hi >= 0, "%s: mean drift interval [%g, %g] excludes 0",
            NAMES[fam], dr.at_b.lo, dr.at_b.hi);
    }
    { /* the fluxes' constant D (issue 30 (e): it read 40x low on the L = 420 d_S records, its
       * gradient's noise in the regressor): each family's width^2 grows as 2 D t at 60 s, so
       * for the t^1/2 families (with and without the drift) it must give D */
      double dcs[R];
      for (int i = 0; i < R; i++)
        dcs[i] = res[i].dc_Dconst;
      const tb_pooled pq = tb_pool(R, dcs);
      printf("  fluxes' constant D %.4g +- %.2g [%.4g, %.4g] (D %.4g)\n", pq.mean, pq.se, pq.lo,
             pq.hi, D);
      if (fam != 1)
        CHECK(fabs(pq.mean - D) <= fmax(pq.t95 * pq.se, 0.1 * D),
              "%s: the fluxes' constant D %.4g +- %.2g, want %.4g", NAMES[fam], pq.mean, pq.se, D);
    }
    if (fam == 0) { /* constant D: the flux fit must not claim a concentration dependence */
      double m[R];
      int weak = 0;
      for (int i = 0; i < R; i++)
        m[i] = res[i].dc_m, weak += res[i].dc_gain < 0.01;
      const tb_pooled pm = tb_pool(R, m);
      printf("  D(c) on constant D: m %.3f +- %.3f [%.3f, %.3f], gain %.3g (%d of %d under 1 %%)\n",
             pm.mean, pm.se, pm.lo, pm.hi, res[0].dc_gain, weak, R);
      CHECK(weak == R || (pm.lo <= 0 && pm.hi >= 0),
            "constant D: m = %.3f [%.3f, %.3f], gain %.3g: a concentration dependence claimed",
            pm.mean, pm.lo, pm.hi, res[0].dc_gain);
    }
    for (int i = 0; i < R; i++)
      tb_record_free(&run[i]), tb_record_result_free(&res[i]);
  }
}

int main(void) {
  char dir[] = "/tmp/tumble-analyze-XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char path[256];
  const double D = 1.5e-5, N = 10300;
  /* gauss and third in L = 420 d_S: 420 slices of 5 mm, 450 s every 0.2 s */
  const int ns = 420, nt = 2251;
  const double L = 2.1, sig0 = 0.125 / sqrt(12.0);
  double *cnt = malloc((size_t)nt * ns * sizeof *cnt), *msd = malloc(nt * sizeof *msd);
  for (int fam = 0; fam < 2; fam++) {
    for (int k = 0; k < nt; k++) {
      const double t = 0.2 * k;
      const double var = fam == 0 ? sig0 * sig0 + 2 * D * t : 2 * D * 60 * pow(t / 60, 2.0 / 3.0) + 1e-8;
      msd[k] = (fam == 0 ? 2 * D * t : 2 * D * 60 * pow(t / 60, 2.0 / 3.0)) * (1 + 0.01 * grand());
      for (int j = 0; j < ns; j++) {
        const double x = -0.5 * L + (j + 0.5) * L / ns;
        const double mean = N * (L / ns) * exp(-x * x / (2 * var)) / sqrt(2 * M_PI * var);
        const double v = round(mean + sqrt(mean) * grand());
        cnt[(size_t)k * ns + j] = v > 0 ? v : 0;
      }
    }
    snprintf(path, sizeof path, "%s/%s.h5", dir, fam ? "third" : "gauss");
    write_file(path, L, 0.125, nt, 0.2, ns, cnt, msd);
    tb_record r;
    tb_record_result o;
    if (analyse(path, &r, &o)) {
      CHECK(0, "analyse %s", path);
      continue;
    }
    if (fam == 0) {
      WITHIN(o.D, o.D_se, D, 0.03 * D, "gauss: D");
      WITHIN(o.beta, o.beta_se, 1.0, 0.03, "gauss: beta");
      WITHIN(o.beta_a, NAN, 1.0, 0.05, "gauss: beta after the transient");
      WITHIN(o.alpha_var, NAN, 0.5, 0.03, "gauss: alpha_var");
      WITHIN(o.alpha_t0, NAN, 0.5, 0.03, "gauss: alpha_t0");
      WITHIN(o.D_var, NAN, D, 0.03 * D, "gauss: D from the profile");
      WITHIN(o.dc_m, NAN, 0, 0.15, "gauss: D(c) exponent");
      CHECK(o.q_lin[0] < o.q_lin[1] || o.alpha_t0 > 0.45, "gauss: 1/2 beats 1/3");
      /* the profile's shape: a Gaussian's excess kurtosis is 0 at both ends, and constant-D
       * diffusion from it keeps it 0 (issue 30 (c)) */
      WITHIN(o.kurt_a, NAN, 0.0, 0.06, "gauss: excess kurtosis at t_a");
      WITHIN(o.kurt_b, NAN, 0.0, 0.06, "gauss: excess kurtosis at t_b");
      WITHIN(o.kurt_pred_b, NAN, 0.0, 0.06, "gauss: constant-D kurtosis at t_b");
      { /* and against time: 0 at every sample from t_a's rotation on, constant D's too */
        double worst = 0, worst_p = 0;
        for (int k = o.k_a + 5; k < r.nt; k++)
          worst = fmax(worst, fabs(o.kurt[k])), worst_p = fmax(worst_p, fabs(o.kurt_pred[k]));
        printf("  gauss: |excess kurtosis| at most %.3f from t_a on (constant D's %.3f)\n", worst,
               worst_p);
        CHECK(worst < 0.1 && worst_p < 0.1, "gauss: the kurtosis series reaches %.3f (%.3f)",
              worst, worst_p);
      }
      /* a window's core widths rest on its own rows: the same on the record that ends at t_b
       * and on the one that goes on past it, and the Gaussian's 2 sqrt(2 ln 2) sigma there
       * (less a little: the noisy peak raises the half maximum) */
      char cut[300];
      snprintf(cut, sizeof cut, "%s/gauss-cut.h5", dir);
      write_file(cut, L, 0.125, 1001, 0.2, ns, cnt, msd); /* 0 to 200 s */
      tb_record rc;
      tb_record_result ow, oc;
      tb_err err;
      tb_err_clear(&err);
      const tb_analyze_opts w = {60 / r.period, 200 / r.period};
      if (tb_record_analyze(&r, &w, &ow, &err) == 0) {
        const int rd = tb_record_read(&rc, cut, &err);
        if (rd == 0 && tb_record_analyze(&rc, &w, &oc, &err) == 0) {
          printf("  core width over 60-200 s: %.5f -> %.5f m (record to 450 s), %.5f -> %.5f m "
                 "(to 200 s)\n", ow.fwhm_a, ow.fwhm_b, oc.fwhm_a, oc.fwhm_b);
          CHECK(ow.fwhm_a == oc.fwhm_a && ow.fwhm_b == oc.fwhm_b,
                "gauss: the core widths change with the record past the window (%.6f, %.6f "
                "against %.6f, %.6f)", ow.fwhm_a, ow.fwhm_b, oc.fwhm_a, oc.fwhm_b);
          /* so does D(c) from the fluxes (it once read the rows to the record's end) */
          printf("  fluxes over 60-200 s: D %.6g, m %.2f (record to 450 s), D %.6g, m %.2f (to 200 "
                 "s)\n", ow.dc_Dconst, ow.dc_m, oc.dc_Dconst, oc.dc_m);
          CHECK(ow.dc_Dconst == oc.dc_Dconst && ow.dc_m == oc.dc_m && isfinite(ow.dc_Dconst),
                "gauss: D(c) changes with the record past the window (%.6g, %.2f against %.6g, "
                "%.2f)", ow.dc_Dconst, ow.dc_m, oc.dc_Dconst, oc.dc_m);
          WITHIN(oc.dc_Dconst, NAN, D, 0.1 * D, "gauss: the fluxes' D over 60-200 s");
          const double fb = 2 * sqrt(2 * log(2.0)) * sqrt(sig0 * sig0 + 2 * D * 199);
          WITHIN(oc.fwhm_b, NAN, fb, 0.05 * fb, "gauss: the core width at 200 s");
          tb_record_result_free(&oc);
        } else {
          CHECK(0, "analyse %s: %s", cut, err.msg);
        }
        if (rd == 0) tb_record_free(&rc);
        tb_record_result_free(&ow);
      } else {
        CHECK(0, "gauss, window 60-200 s: %s", err.msg);
      }
    } else {
      WITHIN(o.alpha, o.alpha_se, 1.0 / 3.0, 0.03, "third: alpha");
      WITHIN(o.beta, o.beta_se, 2.0 / 3.0, 0.03, "third: beta");
      CHECK(o.q_lin[1] < o.q_lin[0] && o.q_log[1] < o.q_log[0],
            "third: 1/3 collapses better than 1/2 (%.3g < %.3g, semilog %.3g < %.3g)", o.q_lin[1],
            o.q_lin[0], o.q_log[1], o.q_log[0]);
    }
    tb_record_free(&r), tb_record_result_free(&o);
  }
  free(cnt), free(msd);
  /* flat: a flat-topped profile with sharp fronts (uniform on |x| < sqrt(3 var), the variance
   * growing as gauss's), four realisations (their own noise): excess kurtosis -1.2 at both ends,
   * where constant-D diffusion from the t_a profile would have brought it towards 0 (k4(t_a) /
   * var(t_b)^2); the verdict keeps its exponent (1/2: the variance grows linearly) and adds the
   * caution that the shape is not constant-D diffusion's.
   * fronts: the same flat top, its variance growing as 2 D t to 60 s and then as t^0.7 (alpha
   * 0.35), as the L = 420 d_S pulse's flat top grows in stages: the window grid's sub-windows
   * disagree, so the verdict is "not one power law" (issue 30 (a)), with the shape's caution */
  for (int fr = 0; fr < 2; fr++) {
    const unsigned long long rng_before = rng; /* the later cases keep their own noise */
    enum { RF = 4 };
    double *cf = malloc((size_t)nt * ns * sizeof *cf), *mf = malloc(nt * sizeof *mf);
    tb_record rf[RF];
    tb_record_result of[RF];
    const tb_record_result *pf[RF];
    int ok = 1;
    for (int i = 0; i < RF; i++) {
      for (int k = 0; k < nt; k++) {
        const double t = 0.2 * k, tm = 60;
        const double g = fr && t > tm ? 2 * D * tm * pow(t / tm, 0.7) : 2 * D * t;
        const double var = sig0 * sig0 + g, a = sqrt(3 * var);
        mf[k] = g * (1 + 0.01 * grand());
        for (int j = 0; j < ns; j++) {
          const double x0 = -0.5 * L + j * L / ns, x1 = x0 + L / ns;
          const double in = fmax(0, fmin(x1, a) - fmax(x0, -a)); /* the slice's share */
          const double mean = N * in / (2 * a);
          const double v = round(mean + sqrt(mean) * grand());
          cf[(size_t)k * ns + j] = v > 0 ? v : 0;
        }
      }
      snprintf(path, sizeof path, "%s/%s-%d.h5", dir, fr ? "fronts" : "flat", i);
      write_file(path, L, 0.125, nt, 0.2, ns, cf, mf);
      ok &= analyse(path, &rf[i], &of[i]) == 0;
      pf[i] = &of[i];
    }
    if (ok && fr) {
      tb_verdict v;
      tb_spreading_verdict(RF, pf, &v);
      printf("  fronts verdict: %s\n", v.text);
      CHECK(v.kind == TB_VERDICT_NOT_ONE_LAW && strstr(v.text, "not one power law") && v.flat,
            "fronts: a flat top growing in stages, yet the verdict says %s", v.text);
      for (int i = 0; i < RF; i++)
        tb_record_free(&rf[i]), tb_record_result_free(&of[i]);
    } else if (ok) {
      const tb_record_result o = of[0];
      printf("  flat: excess kurtosis %.3f at t_a, %.3f at t_b; constant D from t_a: %.3f "
             "(variance x%.2f)\n", o.kurt_a, o.kurt_b, o.kurt_pred_b, o.var_growth);
      WITHIN(o.kurt_a, NAN, -1.2, 0.06, "flat: excess kurtosis at t_a");
      WITHIN(o.kurt_b, NAN, -1.2, 0.06, "flat: excess kurtosis at t_b");
      const double want = -1.2 / (o.var_growth * o.var_growth);
      WITHIN(o.kurt_pred_b, NAN, want, 0.05, "flat: constant-D kurtosis at t_b");
      { /* against time: -1.2 at every sample, where constant D from t_a's profile relaxes it as
         * var(t_a)^2 / var(t)^2 */
        double worst = 0, worst_p = 0;
        for (int k = o.k_a + 5; k < rf[0].nt; k++) {
          const double vr = o.var[o.k_a] / o.var[k];
          worst = fmax(worst, fabs(o.kurt[k] + 1.2));
          worst_p = fmax(worst_p, fabs(o.kurt_pred[k] + 1.2 * vr * vr));
        }
        printf("  flat: excess kurtosis within %.3f of -1.2 from t_a on; constant D's within %.3f "
               "of -1.2 var(t_a)^2/var(t)^2\n", worst, worst_p);
        /* (constant D's uses the rotation's mean variance, the reference one sample's: up to
         * 0.1 apart where the variance still doubles within a rotation, just after t_a) */
        CHECK(worst < 0.1 && worst_p < 0.15, "flat: the kurtosis series strays %.3f (%.3f)",
              worst, worst_p);
      }
      tb_verdict v;
      tb_spreading_verdict(RF, pf, &v);
      printf("  flat verdict: %s\n", v.text);
      CHECK(v.flat && strstr(v.text, "not the shape of constant-D diffusion"),
            "flat: the verdict does not say the shape is not constant-D diffusion's: %s", v.text);
      CHECK(v.kind == TB_VERDICT_HALF, "flat: its variance grows as 2 D t, yet the verdict says %s",
            v.text);
      for (int i = 0; i < RF; i++)
        tb_record_free(&rf[i]), tb_record_result_free(&of[i]);
    } else {
      CHECK(0, "analyse the flat family");
    }
    free(cf), free(mf);
    rng = rng_before;
  }
  /* confined: pulse-L60, 300 s every 0.2 s, exact profiles and MSD */
  {
    const int n2 = 1501, s2 = 60;
    const double L2 = 0.3, l = 0.125, Le = L2 - 0.005;
    double *c2 = malloc((size_t)n2 * s2 * sizeof *c2), *m2 = malloc(n2 * sizeof *m2);
    for (int k = 0; k < n2; k++) {
      const double t = 0.2 * k;
      m2[k] = tb_confined_msd(t, D, Le, l);
      for (int j = 0; j < s2; j++)
        c2[(size_t)k * s2 + j] = N * 0.005 * tb_confined_c(-0.1475 + j * 0.005, t, D, Le, l);
    }
    snprintf(path, sizeof path, "%s/confined.h5", dir);
    write_file(path, L2, l, n2, 0.2, s2, c2, m2);
    tb_record r;
    tb_record_result o;
    if (analyse(path, &r, &o) == 0) {
      WITHIN(o.D_conf, NAN, D, 0.01 * D, "confined: D from the confined law");
      WITHIN(o.D, NAN, D, 0.05 * D, "confined: D from the slope before t_b");
      WITHIN(o.alpha_var, NAN, 0.5, 0.05, "confined: alpha_var");
      CHECK(o.t_b > 60 && o.t_b < 120, "confined: window end %.0f s, where 2Dt errs by 5 %%",
            o.t_b);
      CHECK(!tb_window_confined(&o), "confined: its own window ends at the onset of confinement");
      /* a window fixed beyond that onset (the grains at the plates): no verdict, and why */
      tb_err err;
      tb_err_clear(&err);
      tb_record_result o2;
      const tb_analyze_opts w = {4 / r.period, 250 / r.period};
      if (tb_record_analyze(&r, &w, &o2, &err) == 0) {
        CHECK(tb_window_confined(&o2), "confined: a window to 250 s runs past the onset (%.0f s)",
              o.t_conf);
        const tb_record_result *pr2[2] = {&o2, &o2};
        tb_verdict v;
        tb_spreading_verdict(2, pr2, &v);
        CHECK(v.kind == TB_VERDICT_NOT_MEASURABLE && strstr(v.text, "confinement"),
              "confined: verdict past the onset: %s", v.text);
        tb_record_result_free(&o2);
      } else {
        CHECK(0, "confined, window 4-250 s: %s", err.msg);
      }
      tb_record_free(&r), tb_record_result_free(&o);
    } else {
      CHECK(0, "analyse %s", path);
    }
    free(c2), free(m2);
  }
  /* nonlinear: D(c) = D0 c L in L = 60 d_S from a Gaussian of 3 cm, 120 s */
  {
    const int s2 = 60, F = 8, nf = s2 * F, n2 = 601;
    const double L2 = 0.3, h = L2 / nf, D0 = 4e-6, Lr = L2 - 0.005;
    double *u = malloc(nf * sizeof *u), *fl = malloc((nf + 1) * sizeof *fl);
    double *c2 = malloc((size_t)n2 * s2 * sizeof *c2), *m2 = malloc(n2 * sizeof *m2);
    for (int i = 0; i < nf; i++) {
      const double x = -0.15 + (i + 0.5) * h;
      u[i] = exp(-x * x / (2 * 0.03 * 0.03)) / sqrt(2 * M_PI * 0.03 * 0.03);
    }
    const double dt = 0.2 * h * h / (D0 * 14 * Lr);
    double time = 0;
    for (int k = 0; k < n2; k++) {
      while (time < 0.2 * k - 1e-12) {
        fl[0] = fl[nf] = 0;
        for (int i = 1; i < nf; i++)
          fl[i] = -D0 * 0.5 * (u[i - 1] + u[i]) * Lr * (u[i] - u[i - 1]) / h;
        for (int i = 0; i < nf; i++)
          u[i] -= dt * (fl[i + 1] - fl[i]) / h;
        time += dt;
      }
      double v = 0;
      for (int j = 0; j < s2; j++) {
        double s = 0;
        for (int i = 0; i < F; i++)
          s += u[j * F + i] * h;
        c2[(size_t)k * s2 + j] = N * s;
        const double x = -0.1475 + j * 0.005;
        v += s * x * x;
      }
      m2[k] = v - 0.03 * 0.03 + 1e-12;
    }
    snprintf(path, sizeof path, "%s/nonlinear.h5", dir);
    write_file(path, L2, 0.125, n2, 0.2, s2, c2, m2);
    tb_record r;
    tb_record_result o;
    if (analyse(path, &r, &o) == 0) {
      WITHIN(o.dc_m, NAN, 1.0, 0.15, "nonlinear: D(c) exponent");
      WITHIN(o.dc_D0, NAN, D0, 0.15 * D0, "nonlinear: D0");
      CHECK(o.dc_gain > 0.02, "nonlinear: the exponent explains %.3g of the fluxes", o.dc_gain);
      tb_record_free(&r), tb_record_result_free(&o);
    } else {
      CHECK(0, "analyse %s", path);
    }
    free(u), free(fl), free(c2), free(m2);
  }
  test_t_quantiles();
  test_finite_pulses(dir);
  test_stages(dir);
  test_stages_untested();
  test_wander(dir);
  test_drift_process();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd)) fprintf(stderr, "could not remove %s\n", dir);
  TEST_DONE();
}

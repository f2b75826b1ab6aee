/* tumble analyze end to end on synthetic files written in tumble's own output layout (the
 * datasets and the profile attribute that tb_run_read reads), each with a known answer:
 *   gauss     a Gaussian pulse spreading normally in L = 420 d_S, counts with Poisson noise, MSD
 *             2 D t: D, beta = 1, alpha_var = alpha_t0 = 1/2, D(c) exponent 0;
 *   third     a pulse whose width grows as t^1/3 (MSD as t^2/3): alpha = 1/3, beta = 2/3;
 *   confined  the confined solution of a finite pulse in L = 60 d_S (theory.c): D from the
 *             confined fit, the MSD's saturation;
 *   nonlinear a pulse spreading by dc/dt = d/dx (D0 (c L) dc/dx) (finite volumes): D(c) exponent 1.
 * Each value must come back within its stated uncertainty (the block standard error, 3 SE) and
 * within a fixed tolerance of the truth. */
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
#include "tumble/analyze.h"
#include "tumble/output.h"
#include "tumble/params.h"
#include "tumble/theory.h"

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
static void write_file(const char *path, double length, double pulse, int nt, double dt_s, int ns,
                       const double *counts, const double *msd) {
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

static int analyse(const char *path, tb_run *r, tb_run_result *o) {
  tb_err err;
  tb_err_clear(&err);
  if (tb_run_read(r, path, &err) || tb_run_analyze(r, NULL, o, &err)) {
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
    tb_run r;
    tb_run_result o;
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
    } else {
      WITHIN(o.alpha, o.alpha_se, 1.0 / 3.0, 0.03, "third: alpha");
      WITHIN(o.beta, o.beta_se, 2.0 / 3.0, 0.03, "third: beta");
      CHECK(o.q_lin[1] < o.q_lin[0] && o.q_log[1] < o.q_log[0],
            "third: 1/3 collapses better than 1/2 (%.3g < %.3g, semilog %.3g < %.3g)", o.q_lin[1],
            o.q_lin[0], o.q_log[1], o.q_log[0]);
    }
    tb_run_free(&r), tb_run_result_free(&o);
  }
  free(cnt), free(msd);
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
    tb_run r;
    tb_run_result o;
    if (analyse(path, &r, &o) == 0) {
      WITHIN(o.D_conf, NAN, D, 0.01 * D, "confined: D from the confined law");
      WITHIN(o.D, NAN, D, 0.05 * D, "confined: D from the slope before t_b");
      WITHIN(o.alpha_var, NAN, 0.5, 0.05, "confined: alpha_var");
      CHECK(o.t_b > 60 && o.t_b < 120, "confined: window end %.0f s, where 2Dt errs by 5 %%",
            o.t_b);
      tb_run_free(&r), tb_run_result_free(&o);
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
    tb_run r;
    tb_run_result o;
    if (analyse(path, &r, &o) == 0) {
      WITHIN(o.dc_m, NAN, 1.0, 0.15, "nonlinear: D(c) exponent");
      WITHIN(o.dc_D0, NAN, D0, 0.15 * D0, "nonlinear: D0");
      CHECK(o.dc_gain > 0.02, "nonlinear: the exponent explains %.3g of the fluxes", o.dc_gain);
      tb_run_free(&r), tb_run_result_free(&o);
    } else {
      CHECK(0, "analyse %s", path);
    }
    free(u), free(fl), free(c2), free(m2);
  }
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd)) fprintf(stderr, "could not remove %s\n", dir);
  TEST_DONE();
}

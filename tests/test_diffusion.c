/* The numerics of tumble analyze (diffusion.c) on synthetic data with known answers:
 *  1. a Gaussian spreading as t^1/2 collapses at alpha = 1/2, a family spreading as t^1/3 at 1/3,
 *     exactly and with the Poisson noise of 10 300 grains in slices of d_S; the quality separates
 *     the right exponent from the wrong one on linear and semilog scales;
 *  2. the confined solution of a finite pulse (theory.c) collapses at 1/2 once a virtual time
 *     origin is allowed, and its MSD gives back D through tb_fit_confined;
 *  3. straight-line fit and local exponent of a power law;
 *  4. the flux estimate of D(c): a constant D gives m = 0; a pulse spreading by the nonlinear
 *     equation dc/dt = d/dx (D0 c^m dc/dx), m = 1 (integrated here by finite volumes), gives m = 1
 *     and the law's D0. */
#define _USE_MATH_DEFINES
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/analysis/diffusion.h"
#include "tumble/analysis/theory.h"

#define NX 60
#define NT 40

static double X[NX];

/* deterministic Poisson-like noise: counts N w c + sqrt(N w c) * gaussian (Box-Muller, LCG) */
static unsigned long long rng = 12345;
static double urand(void) {
  rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((rng >> 11) + 0.5) / 9007199254740992.0;
}
static double grand(void) { return sqrt(-2 * log(urand())) * cos(6.283185307179586 * urand()); }

static void noisy(double *c, int n, double N, double w) {
  for (int j = 0; j < n; j++) {
    const double mean = N * w * c[j];
    double k = round(mean + sqrt(mean) * grand());
    if (k < 0) k = 0;
    c[j] = k;
  }
  double s = 0;
  for (int j = 0; j < n; j++)
    s += c[j] * w;
  for (int j = 0; j < n; j++)
    c[j] /= s;
}

int main(void) {
  const double w = 0.005, D = 1.5e-5; /* slice width (m), m^2/s */
  for (int j = 0; j < NX; j++)
    X[j] = -0.1475 + j * w;
  static double c[NT * NX], t[NT];
  /* 1. Gaussian (alpha = 1/2) and t^1/3 families, over 10 to 60 s */
  for (int fam = 0; fam < 2; fam++) {
    for (int noise = 0; noise < 2; noise++) {
      for (int k = 0; k < NT; k++) {
        t[k] = 10 + 50.0 * k / (NT - 1);
        const double var = fam == 0 ? 2 * D * t[k] : 2 * D * 20 * pow(t[k] / 20, 2.0 / 3.0);
        for (int j = 0; j < NX; j++)
          c[k * NX + j] = exp(-X[j] * X[j] / (2 * var)) / sqrt(2 * M_PI * var);
        if (noise) noisy(c + k * NX, NX, 10300, w);
      }
      tb_profiles p = {NT, NX, t, X, c};
      double q;
      const double a = tb_collapse_alpha(&p, 0, NT, 0, 0.05, 1.5, &q);
      const double want = fam == 0 ? 0.5 : 1.0 / 3.0, tol = noise ? 0.03 : 0.005;
      CHECK(fabs(a - want) < tol, "family %s, noise %d: alpha %.4f, want %.4f +- %.3f",
            fam ? "t^1/3" : "t^1/2", noise, a, want, tol);
      const double qh = tb_collapse_quality(&p, 0, NT, 0.5, 0, 0),
                   qt = tb_collapse_quality(&p, 0, NT, 1.0 / 3.0, 0, 0);
      const double sh = tb_collapse_quality(&p, 0, NT, 0.5, 0, 1),
                   st = tb_collapse_quality(&p, 0, NT, 1.0 / 3.0, 0, 1);
      CHECK(fam == 0 ? qh < qt && sh < st : qt < qh && st < sh,
            "family %d noise %d: quality at 1/2 %.3g (semilog %.3g), at 1/3 %.3g (%.3g)", fam, noise,
            qh, sh, qt, st);
      if (!noise) CHECK(q < 1e-4, "exact family %d collapses to %.3g", fam, q);
      /* block estimates: three consecutive sub-windows agree within the tolerance */
      for (int b = 0; b < 3; b++) {
        const double ab = tb_collapse_alpha(&p, b * NT / 3, (b + 1) * NT / 3, 0, 0.05, 1.5, NULL);
        CHECK(fabs(ab - want) < 3 * tol, "family %d noise %d block %d: alpha %.4f", fam, noise, b,
              ab);
      }
    }
  }
  /* 2. the confined solution of the pulse (l = 25 d_S = 0.125 m) in L = 420 d_S, over 100 to
   * 450 s (225 rotations, as the paper's Fig. 5): from t = 0 the box's width biases alpha down;
   * with the virtual origin it is 1/2. On a grid of 2 d_S over the inner 1.2 m. */
  const double L = 0.295, l = 0.125;
  static double X2[NX];
  for (int j = 0; j < NX; j++)
    X2[j] = -0.59 + j * 0.02;
  for (int k = 0; k < NT; k++) {
    t[k] = 100 + 350.0 * k / (NT - 1);
    for (int j = 0; j < NX; j++)
      c[k * NX + j] = tb_confined_c(X2[j], t[k], D, 2.095, l);
  }
  {
    tb_profiles p = {NT, NX, t, X2, c};
    double q, t0;
    const double a0 = tb_collapse_alpha(&p, 0, NT, 0, 0.05, 1.5, NULL);
    const double a1 = tb_collapse_alpha_t0(&p, 0, NT, 200, &t0, &q);
    const double t0_want = l * l / 12 / (2 * D); /* the box's variance as diffusion time */
    printf("confined pulse: alpha from t = 0 %.3f; with origin %.1f s (box variance %.1f s) %.3f\n",
           a0, t0, t0_want, a1);
    CHECK(a0 < 0.45, "from t = 0 the finite pulse biases alpha down: %.3f", a0);
    CHECK(fabs(a1 - 0.5) < 0.03, "with a virtual origin alpha = %.3f, want 0.5", a1);
    CHECK(fabs(t0 - t0_want) < 0.35 * t0_want, "virtual origin %.1f s, want about %.1f s", t0,
          t0_want);
  }
  {
    double tm[200], msd[200];
    for (int i = 0; i < 200; i++)
      tm[i] = 10 + 3 * i, msd[i] = tb_confined_msd(tm[i], D, L, l) + 2e-4;
    double b, rms;
    const double Df = tb_fit_confined(200, tm, msd, L, l, 1e-7, 1e-3, &b, &rms);
    CHECK_REL(Df, D, 1e-3, "confined fit D");
    CHECK(fabs(b - 2e-4) < 1e-7, "confined fit offset %.4g, want 2e-4", b);
  }
  /* 3. line and local exponent */
  {
    double x[50], y[50], e[50];
    for (int i = 0; i < 50; i++)
      x[i] = exp(0.1 * i), y[i] = 3 * pow(x[i], 0.7);
    tb_local_exponent(50, x, y, 0.3, e);
    for (int i = 0; i < 50; i++)
      CHECK(fabs(e[i] - 0.7) < 1e-9, "local exponent at %d: %.12f", i, e[i]);
    for (int i = 0; i < 50; i++)
      x[i] = i, y[i] = 2 + 0.5 * i + (i % 2 ? 0.01 : -0.01);
    double a, b, se;
    CHECK(tb_fit_line(50, x, y, &a, &b, &se) == 0 && fabs(b - 0.5) < 1e-3 && fabs(a - 2) < 0.02 &&
              se > 0 && se < 1e-3,
          "line: a %.4f b %.5f se %.3g", a, b, se);
  }
  /* 4. D(c): constant D (the Gaussian) and D = D0 (c L)^1 by finite volumes */
  {
    for (int k = 0; k < NT; k++) {
      t[k] = 10 + 50.0 * k / (NT - 1);
      const double var = 2 * D * t[k];
      for (int j = 0; j < NX; j++)
        c[k * NX + j] = exp(-X[j] * X[j] / (2 * var)) / sqrt(2 * M_PI * var);
    }
    tb_profiles p = {NT, NX, t, X, c};
    double D0, m, Dc, chi;
    CHECK(tb_flux_diffusivity(&p, 0, NT, 2, 1 / 0.3, 0.05, &D0, &m, &Dc, &chi) == 0, "flux runs");
    CHECK(fabs(m) <= 0.05 && fabs(Dc - D) < 0.03 * D && chi < 1e-3,
          "constant D: m %.2f, D %.4g (want %.4g), gain %.3g", m, Dc, D, chi);
  }
  {
    /* nonlinear diffusion on a fine grid (cells of w/10), D(c) = D0 c L_ref, from a Gaussian */
    const int F = 10, nf = NX * F;
    const double h = w / F, D0 = 1.5e-5, cref = 1 / 0.3;
    double *u = malloc(nf * sizeof *u), *fl = malloc((nf + 1) * sizeof *fl);
    for (int i = 0; i < nf; i++) {
      const double xi = -0.15 + (i + 0.5) * h;
      u[i] = exp(-xi * xi / (2 * 0.03 * 0.03)) / sqrt(2 * M_PI * 0.03 * 0.03);
    }
    double time = 0;
    const double dt = 0.2 * h * h / (D0 * 12); /* D(c) <= D0 * 12 for c L_ref <= 12 */
    int k = 0;
    while (k < NT) {
      const double tk = 10 + 50.0 * k / (NT - 1);
      if (time >= tk - 1e-12) {
        t[k] = time;
        for (int j = 0; j < NX; j++) {
          double s = 0;
          for (int i = 0; i < F; i++)
            s += u[j * F + i];
          c[k * NX + j] = s / F;
        }
        k++;
        continue;
      }
      fl[0] = fl[nf] = 0;
      for (int i = 1; i < nf; i++) {
        const double cm = 0.5 * (u[i - 1] + u[i]) / cref;
        fl[i] = -D0 * cm * (u[i] - u[i - 1]) / h;
      }
      for (int i = 0; i < nf; i++)
        u[i] -= dt * (fl[i + 1] - fl[i]) / h;
      time += dt;
    }
    free(u), free(fl);
    tb_profiles p = {NT, NX, t, X, c};
    double D0f, m, Dc, chi;
    CHECK(tb_flux_diffusivity(&p, 0, NT, 2, cref, 0.05, &D0f, &m, &Dc, &chi) == 0, "flux runs");
    printf("D = D0 c/cref: fitted m %.2f, D0 %.4g (want %.4g), gain %.3g\n", m, D0f, D0,
           chi);
    CHECK(fabs(m - 1) < 0.1, "nonlinear case: m %.2f, want 1", m);
    CHECK(fabs(D0f - D0) < 0.1 * D0, "nonlinear case: D0 %.4g, want %.4g", D0f, D0);
    CHECK(chi > 0.05, "nonlinear case: m = 1 explains %.3f of the fluxes beyond constant D", chi);
    /* the model-free view: each bin's D is D0 c/cref at the bin's centre */
    double edges[7], Db[6];
    long nb[6];
    for (int b = 0; b <= 6; b++)
      edges[b] = 0.1 * pow(2.0, b);
    CHECK(tb_flux_binned(&p, 0, NT, 2, cref, 6, edges, Db, nb) == 0, "binned flux runs");
    for (int b = 0; b < 6; b++) {
      if (nb[b] < 20) continue;
      const double want = D0 * sqrt(edges[b] * edges[b + 1]);
      CHECK(fabs(Db[b] - want) < 0.2 * want, "bin %d (c/cref %.2g-%.2g, %ld points): D %.4g, want ~%.4g",
            b, edges[b], edges[b + 1], nb[b], Db[b], want);
    }
    /* its collapse exponent at intermediate times is below 1/2 (Christov & Stone) */
    const double a = tb_collapse_alpha(&p, 0, NT, 0, 0.05, 1.5, NULL);
    printf("nonlinear case: collapse alpha %.3f (porous-medium similarity 1/3)\n", a);
    CHECK(a < 0.45, "nonlinear case spreads anomalously: alpha %.3f", a);
  }
  TEST_DONE();
}

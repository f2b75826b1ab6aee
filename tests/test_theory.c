/* Confined 1D diffusion of a finite pulse (theory.c) against what it must satisfy: c normalised to
 * 1 at every time; at t = 0 the box; at short times the free solution (box convolved with a
 * Gaussian); the image sum and the cosine series agree where both converge; the profile's second
 * moment l^2/12 + 2 D t early and L^2/12 late; the mean squared displacement 2 D t early and
 * (L^2 + l^2)/12 late, and it matches a brute-force double integral of the Green's function at an
 * intermediate time (where neither limit holds). Scales of pulse-L60: L = 0.295 m, l = 0.125 m. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "tumble/analysis/theory.h"

static double integrate_c(double t, double D, double L, double l, int power) {
  const int n = 4000; /* Simpson over the drum */
  const double h = L / n;
  double s = 0;
  for (int i = 0; i <= n; i++) {
    const double x = -0.5 * L + i * h, w = i == 0 || i == n ? 1 : (i % 2 ? 4 : 2);
    s += w * tb_confined_c(x, t, D, L, l) * pow(x, power);
  }
  return s * h / 3.0;
}

int main(void) {
  const double L = 0.295, l = 0.125, D = 1.3e-5; /* m, m, m^2/s */
  const double tau = L * L / D;                  /* s, the time to cross the drum */
  /* 1. normalisation at every regime */
  const double ts[] = {1e-6 * tau, 1e-3 * tau, 0.01 * tau, 0.05 * tau, 0.2 * tau, 1 * tau};
  for (int k = 0; k < 6; k++) {
    const double m0 = integrate_c(ts[k], D, L, l, 0);
    CHECK(fabs(m0 - 1) < 1e-6, "t = %.3g s: integral of c = %.9f, want 1", ts[k], m0);
    const double m2 = integrate_c(ts[k], D, L, l, 2), v = tb_confined_var(ts[k], D, L, l);
    CHECK(fabs(m2 - v) < 1e-6 * L * L, "t = %.3g s: int x^2 c = %.6g, tb_confined_var %.6g", ts[k],
          m2, v);
  }
  /* 2. t = 0: the box; short times: the free box-Gaussian */
  CHECK(tb_confined_c(0.0, 0, D, L, l) == 1 / l && tb_confined_c(0.07, 0, D, L, l) == 0,
        "t = 0 is the box 1/l inside |x| < l/2");
  const double t1 = 0.002 * tau, s = sqrt(4 * D * t1);
  for (double x = -0.1; x <= 0.1; x += 0.01) { /* where the images are below 1e-12 */
    const double free = (erf((l / 2 - x) / s) + erf((l / 2 + x) / s)) / (2 * l);
    CHECK(fabs(tb_confined_c(x, t1, D, L, l) - free) < 1e-9 / l, "x = %.3f: c %.9g, free %.9g", x,
          tb_confined_c(x, t1, D, L, l), free);
  }
  /* 3. the two forms agree: the series at a time where the images are used, summed by hand */
  const double t2 = 0.02 * tau; /* sqrt(4 D t) = 0.28 L: images */
  for (double x = -0.147; x <= 0.147; x += 0.021) {
    double c = 1 / L;
    for (int n = 2; n <= 4000; n += 2) {
      const double kk = n * 3.14159265358979323846 / L;
      c += (2 / L) * 2 * ((n / 2) % 2 ? -1 : 1) * sin(kk * l / 2) / (kk * l) *
           cos(kk * (x + L / 2)) * exp(-D * kk * kk * t2);
    }
    CHECK(fabs(tb_confined_c(x, t2, D, L, l) - c) < 1e-9 / L,
          "x = %.3f: images %.10g, series %.10g", x, tb_confined_c(x, t2, D, L, l), c);
  }
  /* 4. moments: early and late limits */
  const double te = 1e-4 * tau, tl = 3 * tau;
  CHECK_REL(tb_confined_var(te, D, L, l), l * l / 12 + 2 * D * te, 1e-9, "var early");
  CHECK_REL(tb_confined_msd(te, D, L, l), 2 * D * te, 1e-9, "msd early");
  CHECK_REL(tb_confined_var(tl, D, L, l), L * L / 12, 1e-9, "var saturates at L^2/12");
  CHECK_REL(tb_confined_msd(tl, D, L, l), (L * L + l * l) / 12, 1e-9,
            "msd saturates at (L^2+l^2)/12");
  CHECK(fabs(tb_confined_msd(0, D, L, l)) < 1e-12, "msd(0) = %.3g", tb_confined_msd(0, D, L, l));
  /* just past the switch to the series, the series still gives the early forms (the walls are not
   * felt yet), so the two branches join */
  const double tsw = 1.0001 * pow((0.5 * L - 0.5 * l) / 8, 2) / (2 * D);
  CHECK_REL(tb_confined_msd(tsw, D, L, l), 2 * D * tsw, 1e-7, "msd series at the switch");
  CHECK_REL(tb_confined_var(tsw, D, L, l), l * l / 12 + 2 * D * tsw, 1e-9,
            "var series at the switch");
  /* 5. the msd at an intermediate time against a brute-force double integral of the Green's
   * function built from images (reflections of x0 about the walls) */
  const double tm = 0.08 * tau, sg = sqrt(2 * D * tm);
  double num = 0;
  const int nx = 600, n0 = 300;
  for (int a = 0; a < n0; a++) {
    const double x0 = -l / 2 + (a + 0.5) * l / n0;
    for (int b = 0; b < nx; b++) {
      const double x = -L / 2 + (b + 0.5) * L / nx;
      double G = 0;
      for (int j = -6; j <= 6; j++) {
        const double y1 = x - (x0 + 2 * j * L), y2 = x - (L - x0 + 2 * j * L);
        G += exp(-y1 * y1 / (2 * sg * sg)) + exp(-y2 * y2 / (2 * sg * sg));
      }
      G /= sqrt(2 * 3.14159265358979323846) * sg;
      num += G * (x - x0) * (x - x0) * (L / nx) / n0;
    }
  }
  CHECK_REL(tb_confined_msd(tm, D, L, l), num, 2e-4, "msd against the double integral");
  printf("msd at 0.08 L^2/D: %.6g m^2 (brute force %.6g; free 2Dt %.6g, saturation %.6g)\n",
         tb_confined_msd(tm, D, L, l), num, 2 * D * tm, (L * L + l * l) / 12);
  TEST_DONE();
}

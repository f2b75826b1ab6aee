/* Confined 1D diffusion of a finite pulse (theory.h). With reflecting walls at +-L/2 the Green's
 * function is G(x, x0, t) = 1/L + (2/L) sum_n cos(k_n u) cos(k_n u0) exp(-D k_n^2 t), k_n = n pi/L,
 * u = x + L/2. Integrated against the initial box c0 = 1/l on |x0| < l/2:
 *   c(x, t) = 1/L + sum_{n even} a_n cos(k_n u) e^{-D k_n^2 t},
 *     a_n = (2/L) 2 cos(n pi/2) sin(k_n l/2) / (k_n l)     (odd n vanish by symmetry),
 * and, equivalently for a symmetric pulse, the images of the free solution at every multiple of L:
 *   c(x, t) = sum_j f(x - j L, t),  f(y, t) = [erf((l/2 - y)/s) + erf((l/2 + y)/s)] / (2 l),
 *     s = sqrt(4 D t).
 * The images converge in a few terms while s is small against L, the series in a few terms once it
 * is not: each is used where it is cheap (and the tests check that they agree).
 * Moments, with int_{-L/2}^{L/2} x^2 cos(k_n u) dx = 2 L / k_n^2 for even n:
 *   <x^2>_c = L^2/12 + sum_{n even} a_n 2 L / k_n^2 e^{-D k_n^2 t};
 *   <(x - x0)^2> = <x^2>_c + l^2/12 - 2 <x x0>,
 *   <x x0> = sum_{n odd} (2/L) X_n Y_n e^{-D k_n^2 t},  X_n = int x cos(k_n u) dx = -2 / k_n^2,
 *     Y_n = (1/l) int x0 cos(k_n u0) dx0 = -(-1)^((n-1)/2) (2/l) [sin(k_n l/2)/k_n^2
 *           - (l/2) cos(k_n l/2)/k_n]. */
#include "tumble/analysis/theory.h"

#include <math.h>

#include "tumble/sys/consts.h"

static double box_gauss(double y, double t, double D, double l) {
  if (t <= 0 || D <= 0) return fabs(y) < 0.5 * l ? 1.0 / l : (fabs(y) == 0.5 * l ? 0.5 / l : 0.0);
  const double s = sqrt(4.0 * D * t);
  return (erf((0.5 * l - y) / s) + erf((0.5 * l + y) / s)) / (2.0 * l);
}

/* terms of the series until e^{-D k^2 t} and the coefficients are below 1e-17 of the leading one */
static int series_terms(double t, double D, double L) {
  const double a = D * t * TB_PI * TB_PI / (L * L); /* D k_1^2 t */
  int n = a > 0 ? (int)ceil(sqrt(40.0 / a)) + 4 : 200000;
  return n > 200000 ? 200000 : n;
}

double tb_confined_c(double x, double t, double D, double L, double l) {
  if (fabs(x) > 0.5 * L) return 0.0;
  const double s = sqrt(4.0 * D * (t > 0 ? t : 0));
  if (s < 0.5 * L) { /* images: terms beyond |j| L > l/2 + 8 s are below erfc(8) */
    const int J = (int)ceil((0.5 * l + 8.0 * s) / L) + 1;
    double c = 0;
    for (int j = -J; j <= J; j++)
      c += box_gauss(x - j * L, t, D, l);
    return c;
  }
  const int N = series_terms(t, D, L);
  double c = 1.0 / L;
  const double u = x + 0.5 * L;
  for (int n = 2; n <= N; n += 2) {
    const double k = n * TB_PI / L;
    const double a = (2.0 / L) * 2.0 * ((n / 2) % 2 ? -1.0 : 1.0) * sin(0.5 * k * l) / (k * l);
    c += a * cos(k * u) * exp(-D * k * k * t);
  }
  return c;
}

double tb_confined_var(double t, double D, double L, double l) {
  const double s2 = 2.0 * D * t;
  /* until the walls are felt (the pulse's edge 8 sigma from a wall) the free result is exact to
   * erfc(8); the series needs many terms there */
  if (0.5 * l + 8.0 * sqrt(s2) < 0.5 * L) return l * l / 12.0 + s2;
  const int N = series_terms(t, D, L);
  double v = L * L / 12.0;
  for (int n = 2; n <= N; n += 2) {
    const double k = n * TB_PI / L;
    const double sg = (n / 2) % 2 ? -1.0 : 1.0;
    const double a = (2.0 / L) * 2.0 * sg * sin(0.5 * k * l) / (k * l);
    v += a * 2.0 * L / (k * k) * exp(-D * k * k * t);
  }
  return v;
}

double tb_confined_msd(double t, double D, double L, double l) {
  const double s2 = 2.0 * D * t;
  if (0.5 * l + 8.0 * sqrt(s2) < 0.5 * L) return s2;
  const int N = series_terms(t, D, L);
  double xx0 = 0;
  for (int n = 1; n <= N; n += 2) {
    const double k = n * TB_PI / L;
    const double X = -2.0 / (k * k);
    const double sg = ((n - 1) / 2) % 2 ? -1.0 : 1.0;
    const double Y =
        -sg * (2.0 / l) * (sin(0.5 * k * l) / (k * k) - 0.5 * l * cos(0.5 * k * l) / k);
    xx0 += (2.0 / L) * X * Y * exp(-D * k * k * t);
  }
  return tb_confined_var(t, D, L, l) + l * l / 12.0 - 2.0 * xx0;
}

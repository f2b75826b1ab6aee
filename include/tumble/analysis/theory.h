/* One-dimensional diffusion of a pulse between two reflecting walls (Taberlet & Richard, PRE, §III):
 * the grains start uniformly in |x0| < l/2 inside a drum |x| < L/2 whose end plates reflect, and
 * diffuse with a constant D. Closed forms (theory.c) for what tumble measures:
 *   c(x, t)        concentration, normalised to 1 over the drum (the image sum of the free
 *                  solution, the box convolved with a Gaussian, at short times; its cosine series
 *                  at long times; both exact);
 *   <x^2>_c(t)     second moment of c: l^2/12 + 2 D t until the walls are felt, then L^2/12;
 *   <(x - x0)^2>(t) mean squared displacement of the grains (SPEC §3's <x^2>): 2 D t until the
 *                  walls are felt, then (L^2 + l^2)/12.
 * The data's L is the length the grains' centres can reach, L_drum - d (a grain of diameter d
 * touches a plate with its centre at L_drum/2 - d/2). Used by tumble analyze (issue 9). */
#ifndef TUMBLE_THEORY_H
#define TUMBLE_THEORY_H

/* c(x, t) in 1/m for |x| <= L/2 (0 outside); t = 0 gives the initial box 1/l inside |x| < l/2. */
double tb_confined_c(double x, double t, double D, double L, double l);
/* Second moment of c about the centre (m^2). */
double tb_confined_var(double t, double D, double L, double l);
/* Mean squared displacement <(x - x0)^2> (m^2). */
double tb_confined_msd(double t, double D, double L, double l);

#endif

/* tumble analyze (SPEC §4, issue 9): one output file (or its compact record) read into a tb_run,
 * measured into a tb_run_result, and several realisations of one scene pooled into a tb_group.
 * The numerics are in diffusion.h, the theory in theory.h; this layer chooses the windows from the
 * data and states how every uncertainty is estimated.
 *
 * Windows, from the data:
 *   t_a  end of the transient: the pulse's radial segregation (the first sample where the
 *        segregation index (series/segregation_mixed, the slices where both species meet; plain
 *        series/segregation in older outputs), averaged over a rotation, has made 90 % of its
 *        change from its first value to its median over the run's second half),
 *        at least 2 rotations (the bed's compaction); 2 rotations for a monodisperse scene.
 *   t_b  onset of confinement: where the confined law, with the D fitted to the whole run after
 *        t_a, falls 5 % below free diffusion (the MSD below 0.95 * 2 D t; the profile's variance
 *        below 0.95 (l^2/12 + 2 D t)), at most the run's end.
 * Uncertainties: over realisations (the standard error of the mean of the runs of a group) when a
 * group has two or more; otherwise a block analysis of the one run (the window cut into 4 blocks
 * of equal duration for D and the MSD exponent, 3 for alpha; the standard error of the block
 * values), and the result says which. */
#ifndef TUMBLE_ANALYZE_H
#define TUMBLE_ANALYZE_H

#include "tumble/error.h"

typedef struct tb_run {
  char path[1024];
  char kind[16]; /* pulse | mono | mixed */
  int species;   /* the tracked species of the MSD: 0 small, 1 large */
  double d_small, d_large, radius, length, omega, period; /* m, m, m, m, rad/s, s */
  double pulse_length, track_halfwidth, jitter;
  long long seed;
  double wall_s; /* wall time of the run (record_wall_s), NAN if unknown */
  int nt, ns;    /* samples, slices */
  double *t, *rot, *msd, *seg, *fill, *packing, *angle; /* nt each; msd of the tracked species */
  double *xc;                                            /* ns slice centres (m) */
  double *small, *large;                                 /* nt * ns grains per slice */
  double *cam_small, *cam_all, *shadow; /* nt * ns: camera layers (surface + wall), NULL if absent */
  long tracked;
  char model[2048]; /* the resolved profile without the realisation's keys (seed, agitation, run
                     * length, output): files with the same model are realisations of one scene */
} tb_run;

/* Read path (an output, possibly still being written, or a compact record). */
int tb_run_read(tb_run *r, const char *path, tb_err *err);
void tb_run_free(tb_run *r);

#define TB_DC_BINS 12

typedef struct tb_run_result {
  double L_eff, l;        /* m: lengths of the confined law (the centres' range, the pulse) */
  double t_a, t_b;        /* s: window (see above) */
  int k_a, k_b;           /* its samples [k_a, k_b) */
  int short_run;          /* the run ends before its transient does: the window is its second half */
  double D, D_se;         /* m^2/s: slope of MSD = 2 D t + b over the window; block SE */
  double beta, beta_se;   /* MSD exponent on log-log over the window; block SE */
  double beta_a;          /* log-log slope of MSD - MSD(t_a) against t - t_a over the window: 1 for
                           * normal diffusion after any transient (beta is biased low by the
                           * transient's offset) */
  double D_conf, conf_b, conf_rms; /* the confined law fitted to the MSD after t_a */
  double alpha, alpha_se, alpha_q; /* collapse of the small grains' profiles over the window */
  double alpha_t0, t0;             /* with a virtual time origin t0 (s) */
  double q_lin[2], q_log[2];       /* collapse quality at alpha = 1/2, 1/3 */
  double alpha_cam, alpha_shadow;  /* collapse of the camera's and the shadow's profiles */
  double D_var, alpha_var;         /* the profile's variance: var = var0 + 2 D_var t over the window;
                                    * alpha_var = half the log-log slope of var - var(t_a) against
                                    * t - t_a (exactly 1/2 for free diffusion from any profile) */
  double var_growth;               /* var(t_b) / var(t_a): below 2 the collapse cannot tell
                                    * exponents apart (the initial width dominates) */
  double dc_m, dc_D0, dc_Dconst, dc_gain; /* D(c) = D0 (c L)^m from the fluxes, after t_a */
  double dc_edges[TB_DC_BINS + 1], dc_bin[TB_DC_BINS]; /* the fluxes' D in bins of c L */
  long dc_count[TB_DC_BINS];
  double msd_end, msd_inf;          /* m^2: mean MSD over the last 10 % of the run; (L^2+l^2)/12 */
  double drop;                      /* steady profile: c near the plates / c in the middle half */
  double seg_rot;                   /* rotations to radial segregation (t_a's criterion) */
  double fill_end, packing_end;     /* bed segment / drum section; grains / segment, at the end */
  double *local_exp;                /* nt: d ln MSD / d ln t (MSD averaged over a rotation, +-0.2 in ln t) */
  double *var;                      /* nt: the small grains' profile variance (m^2) */
} tb_run_result;

/* Choices of the user (tumble analyze --window A:B): the window in rotations instead of the one
 * from the data (NAN: from the data). NULL: all from the data. */
typedef struct tb_analyze_opts {
  double window_a, window_b;
} tb_analyze_opts;

int tb_run_analyze(const tb_run *r, const tb_analyze_opts *opts, tb_run_result *out, tb_err *err);
void tb_run_result_free(tb_run_result *out);

/* Mean and standard error of the mean of n values (se NAN for n < 2). */
void tb_mean_se(int n, const double *v, double *mean, double *se);

#endif

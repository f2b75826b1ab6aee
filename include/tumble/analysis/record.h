/* tumble analyze (SPEC §4, issue 9): one output file (or its compact record) read into a tb_record,
 * measured into a tb_record_result, and several realisations of one scene pooled into a tb_group.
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
#ifndef TUMBLE_ANALYSIS_RECORD_H
#define TUMBLE_ANALYSIS_RECORD_H

#include "tumble/sys/error.h"

typedef struct tb_record {
  char path[1024];
  char kind[16]; /* pulse | mono | mixed */
  int species;   /* the tracked species of the MSD: 0 small, 1 large */
  double d_small, d_large, radius, length, omega, period; /* m, m, m, m, rad/s, s */
  double pulse_length, track_halfwidth, jitter;
  long long seed;
  double wall_s; /* wall time of the run (record_wall_s), NAN if unknown */
  int nt, ns;    /* samples, slices */
  double *t, *rot, *msd, *seg, *fill, *packing, *angle; /* nt each; msd of the tracked species */
  double *mdx; /* nt: <x - x0> of the tracked species (m; series/mean_dx), NULL if absent */
  double *mix, *bands, *wavelength; /* nt: series/mixing_axial, bands, band_wavelength (NULL if
                                     * the file lacks them: written before they existed) */
  double *flow, *vsurf;             /* nt: series/flow_thickness, surface_velocity (or NULL) */
  double *core;                     /* nt: series/segregation_core (or NULL) */
  double *xc;                                            /* ns slice centres (m) */
  double *small, *large;                                 /* nt * ns grains per slice */
  double *cam_small, *cam_all, *shadow; /* nt * ns: camera layers (surface + wall), NULL if absent */
  long tracked;
  int seg_all; /* the segregation index is the older one over all small grains (series/segregation):
                * on the grid's pure slab it shows only the compaction, not the radial segregation */
  char model[2048]; /* the resolved profile without the realisation's keys (seed, agitation, run
                     * length, output): files with the same model are realisations of one scene */
} tb_record;

/* Read path (an output, possibly still being written, or a compact record). */
int tb_record_read(tb_record *r, const char *path, tb_err *err);
void tb_record_free(tb_record *r);

#define TB_DC_BINS 12
#define TB_WG 4 /* the window grid's starts and ends (issue 30 (a)) */
#define TB_DRIFT_TURNS 64

typedef struct tb_record_result {
  double L_eff, l;        /* m: lengths of the confined law (the centres' range, the pulse) */
  double t_a, t_b;        /* s: window (see above) */
  int k_a, k_b;           /* its samples [k_a, k_b) */
  int short_run;          /* the run ends before its transient does: the window is its second half */
  double t_conf;          /* s: where the confined law (its D fitted after t_a) falls 5 % below free
                           * diffusion, NAN if not within the run: a --window beyond it mixes in the plates */
  double D, D_se;         /* m^2/s: slope of MSD = 2 D t + b over the window; block SE */
  double beta, beta_se;   /* MSD exponent on log-log over the window; block SE */
  double beta_a;          /* log-log slope of MSD - MSD(t_a) against t - t_a over the window: 1 for
                           * normal diffusion after any transient (beta is biased low by the
                           * transient's offset) */
  double D_conf, conf_b, conf_rms; /* the confined law fitted to the MSD after t_a */
  int k_s;                /* the collapse's window [k_s, k_b): from where the profile's variance
                           * reaches 4x the initial profile's (a finite pulse is self-similar only
                           * once its width dominates its initial one) */
  double t_s;             /* s: its start (NAN when it never does within the window) */
  double collapse_growth; /* var(t_b) / var(t_s): below 2 no collapse tells exponents apart */
  double alpha, alpha_se, alpha_q; /* collapse of the small grains' profiles over [t_s, t_b] */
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
  double mix_start, mix_end;        /* Lacey's axial index: the first sample, the last 10 % */
  double bands_end, wavelength_end; /* the axial bands (mean count), their wavelength (m) */
  double flow_end, vsurf_end;       /* the flowing layer (m), its surface velocity (m/s), last 10 % */
  double core_end;                  /* the radial core index over the last 10 % */
  /* the pulse's drift and its spreading about its own mean (issue 17) */
  double drift_b, drift_end;        /* m: <x - x0> at t_b and at the run's end */
  double drift_max;                 /* m: the largest |<x - x0>| over the run */
  double drift_share;               /* <x - x0>^2 / MSD at t_b: the part of the MSD that is drift */
  double drift_diffusive;           /* m: sqrt(MSD_c / N) at t_b, the drift that N independent
                                     * grains diffusing would show (the scale of pure noise) */
  /* the wandering of <x - x0> over the whole run (averaged over a rotation, tb_drift_turns):
   * where it first reaches half its largest excursion, and its turning points */
  double drift_onset;               /* rotations (NAN without <x - x0>, or where its largest is
                                     * within 5 sqrt(MSD_c / N): no drift beyond diffusion) */
  int drift_nturn;                  /* turning points found (the first TB_DRIFT_TURNS kept) */
  double drift_turn_rot[TB_DRIFT_TURNS], drift_turn_x[TB_DRIFT_TURNS]; /* rotations, m */
  double drift_turns;               /* drift_nturn as a number (the pooled table's) */
  double drift_half_period;         /* rotations: mean time between successive turning points
                                     * (NAN with fewer than two) */
  /* the drift as a process over the window (issue 30 (d), tb_drift_process): the series of
   * <x - x0> sampled every rotation, its rms about 0, its autocorrelation at lags of 10, 20 and
   * 30 rotations, its memory time (where the autocorrelation first falls below 1/e) and a period
   * only where the autocorrelation says so (a minimum below -0.3, then a maximum above +0.3) */
  double drift_rms;                 /* m */
  double drift_acf[3];              /* at 10, 20, 30 rotations (NAN past half the window) */
  double drift_memory;              /* rotations (NAN: not below 1/e within half the window) */
  double drift_period;              /* rotations (NAN: no period in the autocorrelation) */
  double drift_excursion;           /* m: mean |<x - x0>| at the turning points (NAN: none) */
  double D_c, beta_c, beta_c_b;     /* MSD_c = MSD - <x - x0>^2 over the window: D from its slope,
                                     * the exponent of MSD_c = b + A t^beta, and that b (m^2) */
  double alpha_v, var_b;            /* half the exponent of var = b + A t^(2 alpha) over the window
                                     * (the profile's variance about its own mean), and that b */
  double alpha_v1, alpha_v2;        /* the same fit over the window's halves in log time,
                                     * [t_a, sqrt(t_a t_b)) and [sqrt(t_a t_b), t_b): one power law
                                     * gives the same twice (NAN with under 8 samples in a half) */
  double alpha_rc, alpha_rc_t0, t0_rc; /* collapse of the profiles recentred on their mean: time
                                        * from the start; with a virtual origin t0_rc (s) */
  double fwhm_a, fwhm_b;            /* m: the profile's full width at half maximum at t_a and t_b
                                     * (averaged over a rotation): the core of the pulse */
  double kurt_a, kurt_b;   /* the profile's excess kurtosis m4/m2^2 - 3 at t_a and t_b (each row
                            * about its own mean, averaged over one rotation inside the window,
                            * as the core widths): 0 Gaussian, -1.2 a flat top with sharp fronts */
  double kurt_pred_b;      /* what diffusion with a constant D from the t_a profile gives at t_b:
                            * it conserves the fourth cumulant k4 = m4 - 3 m2^2, so
                            * k4(t_a) / m2(t_b)^2 with the observed m2(t_b) */
  double relax_time;                /* s: L_eff^2 / (pi^2 D_c), the confined law's slowest mode */
  double end_over_relax;            /* the run's end / relax_time: the steady state needs >= 3 */
  double plate_ratio_end;           /* c near the plates / c in the middle half over the last 10 %
                                     * of the run, whatever the state (a band has it << 1) */
  /* the exponent over a grid of sub-windows (tb_window_measures, windows.c): starts
   * t_a (t_b/t_a)^f and ends t_b (t_a/t_b)^f, f = 0, 0.1, 0.2, 0.3, and over each half the
   * least-squares log-log slope of var - var(0) against t (exactly 1/2 for constant-D diffusion
   * from any initial profile; 1/(2+m) for D ~ c^m from a narrow one) */
  double wg_s_rot[TB_WG], wg_e_rot[TB_WG];  /* rotations */
  double wg_alpha[TB_WG][TB_WG];            /* [start][end] */
  /* the matched-law test: var(t_b)/var(t_a) observed, and the range each law predicts once
   * matched to the variance at t_a from an origin t0 in [0, 0.9 t_a] (0: t^1/2, 1: t^1/3) */
  double ml_obs, ml_lo[2], ml_hi[2];
  double *kurt, *kurt_pred;         /* nt: the excess kurtosis over the rotation ending at each
                                     * sample, and constant D's from the t_a profile (NAN before
                                     * t_a's rotation ends); NULL for a mono scene */
  double *local_exp;                /* nt: d ln MSD / d ln t (MSD averaged over a rotation, +-0.2 in ln t) */
  double *var;                      /* nt: the small grains' profile variance (m^2) */
  double *msd_c;                    /* nt: MSD - <x - x0>^2 (m^2; the MSD where mdx is absent) */
} tb_record_result;

/* Choices of the user (tumble analyze --window A:B): the window in rotations instead of the one
 * from the data (NAN: from the data). NULL: all from the data. */
typedef struct tb_analyze_opts {
  double window_a, window_b;
} tb_analyze_opts;

int tb_record_analyze(const tb_record *r, const tb_analyze_opts *opts, tb_record_result *out, tb_err *err);
void tb_record_result_free(tb_record_result *out);

/* Mean and standard error of the mean of n values (se NAN for n < 2). */
void tb_mean_se(int n, const double *v, double *mean, double *se);

/* A value pooled over realisations: the mean of the finite values, its standard error between
 * them, the degrees of freedom (n - 1) and the two-sided 95 % interval from Student's t for
 * them (t_0.975 = 12.71 for 1 dof, 4.30 for 2, 3.18 for 3). n < 2: se, lo, hi NAN, dof 0. */
typedef struct tb_pooled {
  double mean, se, lo, hi, t95;
  int n, dof;
} tb_pooled;
tb_pooled tb_pool(int n, const double *v);

/* The verdict on the spreading law, from the estimator that holds for a finite pulse that may
 * drift: alpha_v, half the exponent of the profile's variance about its own mean,
 * var = b + A t^(2 alpha) over each run's window (b takes the pulse's initial width). Pooled over
 * the realisations with a t interval; "t^1/2" when 1/2 lies in the 95 % interval and 1/3 does not,
 * "t^1/3" the other way, "neither", or "both" (cannot tell them apart). Not measurable with one
 * realisation (blocks of one smooth run are correlated and far too small), where the variance
 * grows less than 2x over the window (the initial width dominates), or where a realisation's fit
 * ends at its search's bound (tb_alpha_v_at_bound). A verdict from a window where the exponent
 * changes (alpha_v over the window's second half in log time against its first: the 95 % interval
 * of the difference excludes 0) keeps its kind and adds a caution: one power law does not
 * describe that window (a band, then fronts), so alpha_v is an average over stages. Where the
 * halves differ by more than 1/2 - 1/3 and the realisations are too few to test the change, the
 * caution says that too (the L = 420 d_S runs over rotations 3-225, n = 3: 1.10 and 0.41). */
typedef enum {
  TB_VERDICT_NOT_MEASURABLE,
  TB_VERDICT_HALF,
  TB_VERDICT_THIRD,
  TB_VERDICT_NEITHER,
  TB_VERDICT_BOTH,
  TB_VERDICT_NOT_ONE_LAW /* the window grid's sub-windows disagree (tb_window_grid) */
} tb_verdict_kind;
const char *tb_verdict_name(int kind); /* "t^1/2", ..., "not one power law" */
/* The law an exponent's pooled value names: t^1/2 where 1/2 lies in its 95 % interval and 1/3
 * does not, t^1/3 the other way, both, neither; not measurable under two realisations. */
int tb_law_kind(const tb_pooled *alpha);
/* The first sample of r at or after t (half a sample interval allowed); r->nt if none. */
int tb_sample_at(const tb_record *r, double t);
typedef struct tb_verdict {
  tb_verdict_kind kind;
  tb_pooled alpha;          /* alpha_v pooled */
  double from_half, from_third; /* |alpha - 1/2| / se, |alpha - 1/3| / se */
  tb_pooled stage;          /* alpha_v2 - alpha_v1 pooled over the runs whose halves' fits are
                             * inside their bounds */
  int stages;               /* 1: stage's 95 % interval excludes 0: the exponent changes within the
                             * window, so alpha_v averages stages (said in text, after the verdict);
                             * also where a half's fit is at its bound, or where untested */
  int untested;             /* 1: the halves differ by more than 1/2 - 1/3, and the realisations
                             * cannot test it (stage's interval holds 0): said as a caution too */
  tb_pooled shape;          /* kurt_b - kurt_pred_b pooled: below 0, a top flatter than constant D
                             * leaves it */
  int flat;                 /* 1: shape's 95 % interval below 0 with kurt_b below -0.3 (a caution) */
  char text[2560];
} tb_verdict;
/* 1 where the window runs past the onset of confinement (t_conf) and the grains have reached the
 * plates (c near them at least 0.1 of the middle's at the end): there the plates bend the growth
 * of the variance and of MSD_c, so no spreading exponent can be read. (A band that never reaches
 * the plates also bends the confined fit; that is not confinement, and is said otherwise.) */
int tb_window_confined(const tb_record_result *o);
/* 1 where alpha_v sits at the bound of its fit's search (the exponent 2 alpha in [0.05, 3]):
 * over that window the offset b takes the growth and no exponent is determined. A verdict
 * refuses such a run rather than pool the bound as a value. */
int tb_alpha_v_at_bound(double alpha_v);
void tb_spreading_verdict(int n, const tb_record_result *const *res, tb_verdict *v);

/* Issue 30 (a), (b), windows.c. tb_window_measures fills a run's wg_* and ml_* (from o->var and
 * the window). tb_window_grid_pool pools each sub-window's alpha over the realisations (a t
 * interval each) and reads the grid (kind_all): the windows agree where the pooled alphas spread
 * by at most 1/12, half the gap between the laws, and then name a law where every interval
 * excludes the other; a wider spread is not one power law (windows.c says the rule in full).
 * tb_matched_law_pool: the observed ratio pooled, each law's predicted range (the runs' mean
 * ends), each run's pick (the range nearest its ratio in log, within a quarter of the ranges'
 * gap), the kind where every run picks one law. */
void tb_window_measures(const tb_record *r, tb_record_result *o);
typedef struct tb_window_grid {
  int n, cells;                         /* realisations; cells with a pooled value */
  double s_rot[TB_WG], e_rot[TB_WG];    /* the first run's starts and ends, rotations */
  tb_pooled a[TB_WG][TB_WG];
  int kind[TB_WG][TB_WG];
  int count[TB_VERDICT_NOT_ONE_LAW + 1];
  int agree, kind_all;                  /* the windows agree; the grid's reading (windows.c) */
  double amin, amax, spread, mean;      /* the pooled alphas' range, max - min, their mean */
  char text[768];
} tb_window_grid;
void tb_window_grid_pool(int n, const tb_record_result *const *res, tb_window_grid *g);
typedef struct tb_matched_law {
  tb_pooled obs;
  double lo[2], hi[2];    /* 0: t^1/2, 1: t^1/3 */
  int inside[2], picks[2], runs, kind; /* runs inside each range; runs that pick each law */
  char text[768];
} tb_matched_law;
void tb_matched_law_pool(int n, const tb_record_result *const *res, tb_matched_law *m);

/* The drift of the pulse across realisations: <x - x0> at each run's t_b, pooled (a symmetric
 * instability picks either side, so the mean should be 0 within its interval while the rms is
 * not), the rms over realisations, and the scale pure diffusion would give (sqrt(MSD_c / N)). */
typedef struct tb_drift {
  tb_pooled at_b;      /* m */
  /* the wandering (tb_drift_turns), each run's value pooled over the realisations: the mean
   * half-period (rotations) of the runs with two turning points or more, the mean excursion at
   * the turning points (m) of those with one or more, and the onset (rotations) */
  tb_pooled half_period, excursion, onset;
  int turning;         /* runs with at least one turning point */
  int turns;           /* turning points in all */
  double rms;          /* m, rms over realisations of <x - x0> at t_b */
  double diffusive;    /* m, mean of sqrt(MSD_c / N) at t_b */
  double share;        /* mean share of the MSD at t_b that is drift */
  int positive, negative, significant; /* runs that moved to +x, to -x; beyond 5x the diffusive */
  /* the drift as a process (drift_rms, drift_acf, drift_memory, drift_period pooled) */
  tb_pooled rms_process, acf[3], memory, period;
  int periodic;        /* runs whose autocorrelation has a period */
  char text[2048];
} tb_drift;
void tb_drift_summary(int n, const tb_record_result *const *res, tb_drift *d);

/* The turning points of a pulse's mean position X(t) = <x - x0> over a run: X averaged over
 * +-half a rotation (smooth_half samples each side), then a zigzag with a hysteresis h of half
 * the largest |X|: a turning point is an extreme of X with a swing of at least h on both sides
 * (the first one's from x0, where X starts: the zigzag starts once |X| reaches h), kept where
 * |X| there exceeds 5 sigma, sigma = sqrt(MSD_c / N) (the scale of the mean of
 * N independently diffusing grains: pure diffusion makes none). The onset is where |X| first
 * reaches half its largest; where the largest |X| is within 5 sigma there is neither. Writes up to max turning points (index of the sample, X there) and
 * returns how many were found; *onset: that sample's index (-1 if X is 0 throughout). */
int tb_drift_turns(int nt, const double *mdx, const double *msd_c, double tracked,
                   int smooth_half, int max, int *turn_k, double *turn_x, int *onset);

/* The drift as a process: x (n samples, dt apart, of <x - x0>) averaged in bins of `bin` samples
 * (a rotation's), then the autocorrelation of those bins about their own mean, rho(j) at lags of
 * j bins for j = 0..n_bins/2 (written to acf when it is not NULL, acf[0] = 1; maxacf entries at
 * most), the memory time (in the bins' unit: the first lag where rho < 1/e, interpolated
 * linearly; NAN if none within n_bins/2) and a period: the lag of rho's first maximum above +0.3
 * after its first minimum below -0.3 (NAN if none: a mean-reverting walk forgets, a period
 * returns). *rms: the bins' rms about 0. Returns the number of bins (< 8: nothing computed). */
int tb_drift_process(int n, const double *x, int bin, double *acf, int maxacf, double *rms,
                     double *memory, double *period);

#endif

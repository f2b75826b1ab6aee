/* tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE]: the paper's analysis
 * (analyze.h) of each file, the files grouped by scene (kind, tracked species, drum length) and the
 * realisations of a group pooled, a summary on stdout, a JSON file with every number and the
 * theory curves, and the figures drawn from the JSON and the files by scripts/analyze_plots.py. */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* realpath */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/analysis/analyze.h"
#include "tumble/analysis/theory.h"

#ifndef TUMBLE_SOURCE_DIR
#define TUMBLE_SOURCE_DIR "."
#endif

static void jnum(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.9g", v);
  else
    fputs("null", f);
}

static void jarr(FILE *f, const char *name, int n, const double *v, int stride) {
  fprintf(f, "\"%s\": [", name);
  for (int i = 0; i < n; i++) {
    if (i) fputc(',', f);
    jnum(f, v[(size_t)i * stride]);
  }
  fputs("]", f);
}

static void jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f);
    if ((unsigned char)*s >= 0x20) fputc(*s, f);
  }
  fputc('"', f);
}

/* the scene a run belongs to */
static int same_group(const tb_record *a, const tb_record *b) {
  return strcmp(a->model, b->model) == 0 && strcmp(a->kind, b->kind) == 0 &&
         a->species == b->species && fabs(a->length - b->length) < 1e-9 &&
         fabs(a->pulse_length - b->pulse_length) < 1e-9;
}

static const char *species_name(int s) {
  return s ? "large" : "small";
}

/* the quantities pooled over a group: name, offset in tb_record_result, the block SE's offset or -1 */
#define RES(f) offsetof(tb_record_result, f)
static const struct {
  const char *name;
  size_t off;
  long se;
  const char *unit, *what;
} POOLED[] = {
    {"D", RES(D), (long)RES(D_se), "m^2/s", "slope of MSD = 2 D t over [t_a, t_b] (MSD about x0)"},
    {"D_c", RES(D_c), -1, "m^2/s",
     "slope of MSD_c = MSD - <x - x0>^2 over [t_a, t_b] (spreading about the pulse's mean)"},
    {"beta", RES(beta), (long)RES(beta_se), "", "MSD exponent on log-log over [t_a, t_b]"},
    {"beta_c", RES(beta_c), -1, "", "exponent of MSD_c = b + A t^beta over [t_a, t_b]"},
    {"beta_a", RES(beta_a), -1, "",
     "log-log slope of MSD - MSD(t_a) vs t - t_a (compresses exponents towards 1)"},
    {"D_confined", RES(D_conf), -1, "m^2/s", "confined law fitted to the MSD after t_a"},
    {"alpha_v", RES(alpha_v), -1, "",
     "half the exponent of the profile's variance = b + A t^(2 alpha) (the verdict's estimator)"},
    {"alpha_v1", RES(alpha_v1), -1, "",
     "alpha_v over the window's first half in log time, [t_a, sqrt(t_a t_b))"},
    {"alpha_v2", RES(alpha_v2), -1, "",
     "alpha_v over its second half, [sqrt(t_a t_b), t_b): one power law gives alpha_v1"},
    {"alpha_rc_t0", RES(alpha_rc_t0), -1, "",
     "collapse of the profiles recentred on their mean, virtual time origin"},
    {"alpha_rc", RES(alpha_rc), -1, "", "collapse of the recentred profiles, time from the start"},
    {"alpha", RES(alpha), (long)RES(alpha_se), "",
     "collapse about x = 0, time from the start (biased low by a finite pulse)"},
    {"alpha_t0", RES(alpha_t0), -1, "", "collapse about x = 0 with a virtual time origin"},
    {"alpha_var", RES(alpha_var), -1, "",
     "half the log-log slope of var - var(t_a) vs t - t_a (compresses towards 1/2)"},
    {"D_profile", RES(D_var), -1, "m^2/s", "the profile's variance = var0 + 2 D t over the window"},
    {"var_growth", RES(var_growth), -1, "", "the profile's variance at t_b / at t_a"},
    {"fwhm_a", RES(fwhm_a), -1, "m", "the profile's core width (FWHM) at t_a"},
    {"fwhm_b", RES(fwhm_b), -1, "m",
     "its core width at t_b: a diffusing pulse widens it with the variance, a band keeps it"},
    {"kurtosis_a", RES(kurt_a), -1, "",
     "the profile's excess kurtosis at t_a (0 Gaussian, -1.2 a flat top with sharp fronts)"},
    {"kurtosis_b", RES(kurt_b), -1, "", "its excess kurtosis at t_b"},
    {"kurtosis_b_constant_D", RES(kurt_pred_b), -1, "",
     "what constant-D diffusion from the t_a profile gives at t_b (k4 conserved: k4(t_a)/var(t_b)^2)"},
    {"collapse_growth", RES(collapse_growth), -1, "",
     "the variance at t_b / at t_s, the collapse's window (from 4x the initial variance)"},
    {"t_s_rotations", RES(t_s), -1, "rotations", "the collapse's window start"},
    {"t0", RES(t0), -1, "s", "the virtual time origin"},
    {"drift_b", RES(drift_b), -1, "m", "<x - x0> of the tracked grains at t_b"},
    {"drift_end", RES(drift_end), -1, "m", "<x - x0> at the run's end"},
    {"drift_max", RES(drift_max), -1, "m", "largest |<x - x0>| over the run"},
    {"drift_share", RES(drift_share), -1, "", "<x - x0>^2 / MSD at t_b: the MSD's share of drift"},
    {"drift_onset", RES(drift_onset), -1, "rotations",
     "where |<x - x0>| (a rotation's mean) first reaches half its largest over the run"},
    {"drift_turns", RES(drift_turns), -1, "",
     "turning points of <x - x0> over the run: back by half its largest, beyond 5 sqrt(MSD_c/N)"},
    {"drift_half_period", RES(drift_half_period), -1, "rotations",
     "mean time between successive turning points"},
    {"drift_excursion", RES(drift_excursion), -1, "m", "mean |<x - x0>| at the turning points"},
    {"drift_rms", RES(drift_rms), -1, "m",
     "rms of <x - x0> over the window (a rotation's means): the drift's amplitude"},
    {"drift_acf_10", RES(drift_acf[0]), -1, "",
     "autocorrelation of <x - x0> (a rotation's means, about their mean) at a lag of 10 rotations"},
    {"drift_acf_20", RES(drift_acf[1]), -1, "", "its autocorrelation at 20 rotations"},
    {"drift_acf_30", RES(drift_acf[2]), -1, "", "its autocorrelation at 30 rotations"},
    {"drift_memory", RES(drift_memory), -1, "rotations",
     "the drift's memory: the lag where its autocorrelation first falls below 1/e"},
    {"drift_period", RES(drift_period), -1, "rotations",
     "a period of the drift, only where its autocorrelation says so (a minimum below -0.3, then a "
     "maximum above +0.3)"},
    {"alpha_camera", RES(alpha_cam), -1, "", "collapse of the camera's profile"},
    {"alpha_shadow", RES(alpha_shadow), -1, "", "collapse of the projection's shadow"},
    {"Dc_m", RES(dc_m), -1, "", "exponent m of D(c) = D0 (c L)^m from the fluxes"},
    {"Dc_gain", RES(dc_gain), -1, "", "flux variance explained by m beyond a constant D"},
    {"Dc_const", RES(dc_Dconst), -1, "m^2/s", "constant D from the fluxes"},
    {"end_over_relax", RES(end_over_relax), -1, "",
     "the run's end / L_eff^2/(pi^2 D_c), the confined law's slowest mode (steady state: >= 3)"},
    {"msd_end_over_inf", 0, -1, "", "MSD over the last 10 % / (L^2 + l^2)/12 (steady state)"},
    {"end_drop", RES(drop), -1, "", "steady profile near the plates / middle half"},
    {"plate_ratio_end", RES(plate_ratio_end), -1, "",
     "c near the plates / c in the middle half over the run's last 10 %, whatever its state"},
    {"segregation_rotations", RES(seg_rot), -1, "rotations", "radial segregation (90 %)"},
    {"filling", RES(fill_end), -1, "", "bed segment / drum cross-section at the end"},
    {"t_a_rotations", RES(t_a), -1, "rotations", "window start"},
    {"t_b_rotations", RES(t_b), -1, "rotations", "window end"},
};
#define NPOOLED ((int)(sizeof POOLED / sizeof POOLED[0]))

/* NULL where quantity q of run r measures what it says; otherwise why not (into buf) */
static const char *not_measurable(const tb_record *r, const tb_record_result *o, int q, char *buf,
                                  size_t len) {
  const char *name = POOLED[q].name;
  double v;
  memcpy(&v, (const char *)o + POOLED[q].off, sizeof v);
  /* alpha_v and its halves: the variance's fit (its own bound and growth rules) */
  const int fit_v = strcmp(name, "alpha_v") == 0 || strcmp(name, "alpha_v1") == 0 ||
                    strcmp(name, "alpha_v2") == 0;
  if (strncmp(name, "alpha", 5) == 0 && !fit_v && isfinite(v) &&
      (v <= 0.06 || v >= 1.49)) {
    snprintf(buf, len, "at the search's %s bound (%.2f): %s", v <= 0.06 ? "lower" : "upper", v,
             v <= 0.06 ? "the profiles do not widen over the window"
                       : "the profiles widen faster than any exponent up to 1.5 collapses "
                         "(fronts, or a drift the recentring misses)");
    return buf;
  }
  /* the window's two ends each average one rotation inside it: under two rotations they overlap */
  if ((strncmp(name, "fwhm_", 5) == 0 || strncmp(name, "kurtosis_", 9) == 0) &&
      o->t_b - o->t_a < 2 * r->period) {
    snprintf(buf, len,
             "the window is %.2f rotations long: its ends' rotations overlap (two at least)",
             (o->t_b - o->t_a) / r->period);
    return buf;
  }
  if (strncmp(name, "drift_acf_", 10) == 0 && !isfinite(v)) {
    snprintf(buf, len, "the lag is past half the window (%.0f rotations)",
             (o->t_b - o->t_a) / r->period);
    return buf;
  }
  if ((strcmp(name, "drift_memory") == 0 || strcmp(name, "drift_rms") == 0) && !isfinite(v)) {
    const double rot = (o->t_b - o->t_a) / r->period;
    if (strcmp(name, "drift_rms") == 0 || rot < 16)
      snprintf(buf, len, "the window holds %.1f rotations: at least 8 needed (16 for a memory)",
               rot);
    else
      snprintf(buf, len, "the autocorrelation stays above 1/e to half the window");
    return buf;
  }
  const int variance = fit_v || strcmp(name, "alpha_var") == 0;
  if (variance && isfinite(o->var_growth) && o->var_growth < 2) {
    snprintf(buf, len,
             "the profile's variance grows only %.2fx over the window (the pulse's "
             "initial width dominates; 2x at least)",
             o->var_growth);
    return buf;
  }
  if ((variance || strcmp(name, "beta_c") == 0) && tb_window_confined(o)) {
    snprintf(buf, len,
             "the window runs past the onset of confinement (%.1f rotations; it ends at %.1f): "
             "there the plates, not the spreading law, bend the growth",
             o->t_conf / r->period, o->t_b / r->period);
    return buf;
  }
  if ((strcmp(name, "beta_c") == 0 && isfinite(v) && (v <= 0.06 || v >= 2.99)) ||
      (fit_v && tb_alpha_v_at_bound(v))) {
    snprintf(buf, len,
             "the fit b + A t^beta ends at its search's bound (%.3g): over this window "
             "the offset takes the growth, and no exponent is determined",
             v);
    return buf;
  }
  if ((strncmp(name, "alpha", 5) == 0 || strcmp(name, "t0") == 0) && !variance &&
      strcmp(r->kind, "pulse") == 0) {
    if (!isfinite(o->t_s) || !isfinite(o->collapse_growth)) {
      snprintf(buf, len,
               "the profiles never reach 4x their initial variance within the window: "
               "not yet self-similar, so no collapse applies");
      return buf;
    }
    if (!(o->collapse_growth >= 2)) {
      snprintf(buf, len,
               "once self-similar (from %.1f rotations) the variance grows only %.2fx "
               "to the window's end (2x at least)",
               o->t_s / r->period, o->collapse_growth);
      return buf;
    }
    if ((strcmp(name, "alpha") == 0 || strcmp(name, "alpha_rc") == 0 ||
         strcmp(name, "alpha_camera") == 0 || strcmp(name, "alpha_shadow") == 0) &&
        isfinite(o->t0_rc) && o->t0_rc > 0.1 * o->t_s) {
      snprintf(buf, len,
               "timed from the start, a finite pulse's collapse is biased low: its "
               "virtual origin (%.3g s) is not small against the window's start (%.3g s); "
               "alpha_rc_t0 holds",
               o->t0_rc, o->t_s);
      return buf;
    }
  }
  if ((strcmp(name, "msd_end_over_inf") == 0 || strcmp(name, "end_drop") == 0) &&
      !(o->end_over_relax >= 3)) {
    snprintf(buf, len,
             "the run ends at %.2f of the confined law's relaxation time "
             "L_eff^2/(pi^2 D_c); the steady state needs 3",
             o->end_over_relax);
    return buf;
  }
  if (strcmp(name, "segregation_rotations") == 0 && r->seg_all) {
    snprintf(
        buf, len,
        "this record's segregation index (all small grains) shows only the "
        "compaction of the grid's pure slab; records with series/segregation_mixed measure it");
    return buf;
  }
  if (strcmp(name, "Dc_m") == 0 && isfinite(o->dc_gain) && o->dc_gain < 0.01) {
    snprintf(buf, len,
             "the exponent explains %.2g %% of the fluxes' variance beyond a constant "
             "D: no evidence for a concentration dependence",
             100 * o->dc_gain);
    return buf;
  }
  if (strncmp(name, "drift", 5) == 0 && !r->mdx) {
    snprintf(buf, len, "the file holds no <x - x0> (series/mean_dx)");
    return buf;
  }
  if ((strcmp(name, "drift_half_period") == 0 && o->drift_nturn < 2) ||
      (strcmp(name, "drift_excursion") == 0 && o->drift_nturn < 1)) {
    snprintf(buf, len,
             "%d turning point%s over the run (<x - x0> back by half its largest excursion, "
             "beyond 5x the diffusive scale); %s needs %d",
             o->drift_nturn, o->drift_nturn == 1 ? "" : "s",
             name[6] == 'h' ? "a half-period" : "an excursion", name[6] == 'h' ? 2 : 1);
    return buf;
  }
  return NULL;
}

static double pooled_value(const tb_record *r, const tb_record_result *o, int q) {
  if (strcmp(POOLED[q].name, "msd_end_over_inf") == 0) return o->msd_end / o->msd_inf;
  double v; /* the field at its offset (memcpy: no cast between pointer types) */
  memcpy(&v, (const char *)o + POOLED[q].off, sizeof v);
  if (strstr(POOLED[q].name, "_rotations") && strncmp(POOLED[q].name, "t_", 2) == 0) v /= r->period;
  return v;
}

static void plots_script(char *out, size_t n);

static void usage(FILE *f) {
  char script[1200];
  plots_script(script, sizeof script);
  fprintf(
      f,
      "usage: tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE] [--window A:B]\n"
      "                      [--quiet]\n"
      "  The paper's analysis of tumble outputs (or their compact records, or a file still\n"
      "  being written): the collapse exponent alpha of the small grains' profiles, the MSD's\n"
      "  local and fitted exponents, D with its uncertainty, the confined diffusion law fitted\n"
      "  to the MSD, D(c) from the fluxes, the steady profile's drop at the end plates and the\n"
      "  camera's view. Files of one scene (kind, species, length) are realisations: pooled,\n"
      "  with the standard error between them; a single run's errors come from blocks.\n"
      "  --json FILE   every number and the theory curves (default DIR/analysis.json)\n"
      "  --window A:B  fit over rotations A to B instead of the window chosen from the data\n"
      "                (a run that ends before B is left out of the pool, and named)\n"
      "  --plots DIR   PNG figures (python3 with matplotlib and h5py: %s)\n",
      script);
}

/* The command line: the files and the options; 0, 1 after --help (exit 0), -1 on an error (in
 * err). */
typedef struct analyze_opts {
  const char *plots, *json;
  int quiet, nf;
  tb_analyze_opts window;
  const char **files; /* argc entries, nf used */
} analyze_opts;

static int parse_analyze(int argc, char **argv, analyze_opts *o, tb_err *err) {
  memset(o, 0, sizeof *o);
  o->window = (tb_analyze_opts){NAN, NAN};
  o->files = calloc((size_t)argc, sizeof *o->files);
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 1;
    } else if (strcmp(argv[i], "--plots") == 0 && i + 1 < argc) {
      o->plots = argv[++i];
    } else if (strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
      o->json = argv[++i];
    } else if (strcmp(argv[i], "--window") == 0 && i + 1 < argc) {
      const char *v = argv[++i];
      char *end = NULL;
      o->window.window_a = strtod(v, &end);
      if (end == v || *end != ':' || !(o->window.window_a >= 0) ||
          !((o->window.window_b = strtod(end + 1, &end)) > o->window.window_a) || *end)
        tb_err_add(err, TB_EXIT_INPUT, "--window '%s': expected A:B in rotations, 0 <= A < B", v);
    } else if (strcmp(argv[i], "--quiet") == 0) {
      o->quiet = 1;
    } else if (argv[i][0] == '-') {
      tb_err_add(err, TB_EXIT_INPUT, "unknown or incomplete option %s (see --help)", argv[i]);
    } else {
      o->files[o->nf++] = argv[i];
    }
  }
  if (!o->nf && !err->count) tb_err_add(err, TB_EXIT_INPUT, "no output file given (see --help)");
  return err->count ? -1 : 0;
}

/* Every file read and analysed, grouped by scene; the JSON file open if asked for. */
typedef struct analysis {
  int nf, ng, quiet;
  tb_record *runs;
  tb_record_result *res;
  int *group; /* per file: its group, numbered in order of first appearance */
  FILE *jf;   /* NULL: no JSON */
  char jpath[1100];
} analysis;

static void free_analysis(analysis *A) {
  for (int i = 0; i < A->nf; i++)
    tb_record_free(&A->runs[i]), tb_record_result_free(&A->res[i]);
  free(A->runs), free(A->res), free(A->group);
}

/* Read and analyse each file (stopping at the first that fails), and give it its group. */
static int read_runs(analysis *A, const analyze_opts *o, tb_err *err) {
  A->quiet = o->quiet;
  A->runs = calloc((size_t)o->nf, sizeof *A->runs);
  A->res = calloc((size_t)o->nf, sizeof *A->res);
  A->group = calloc((size_t)o->nf, sizeof *A->group);
  const int want_b = isfinite(o->window.window_b);
  int left_out = 0;
  A->nf = 0;
  for (int f = 0; f < o->nf; f++) {
    const int i = A->nf++;
    if (tb_record_read(&A->runs[i], o->files[f], err)) break;
    /* --window A:B pools like with like: a run that ends before B (by more than a sample) would
     * pool a shorter window; it is left out, and said so, on stderr and in the report (checked
     * before the analysis, which refuses a window that starts past the run's end) */
    const tb_record *r = &A->runs[i];
    const double dts = r->nt > 1 ? r->t[r->nt - 1] - r->t[r->nt - 2] : 0;
    if (want_b && r->t[r->nt - 1] < o->window.window_b * r->period - 1.01 * dts) {
      for (int k = 0; k < 2; k++)
        fprintf(k ? stdout : stderr,
                "%s%s ends at %.1f rotations, before --window's end (%.4g): left out, so that "
                "every pooled run covers the same window\n",
                k ? "left out: " : "tumble analyze: ", r->path, r->rot[r->nt - 1],
                o->window.window_b);
      tb_record_free(&A->runs[i]);
      memset(&A->runs[i], 0, sizeof A->runs[i]), memset(&A->res[i], 0, sizeof A->res[i]);
      A->nf--, left_out++;
      continue;
    }
    if (tb_record_analyze(&A->runs[i], &o->window, &A->res[i], err)) break;
    A->group[i] = -1;
    for (int j = 0; j < i; j++)
      if (same_group(&A->runs[i], &A->runs[j])) A->group[i] = A->group[j];
    if (A->group[i] < 0) A->group[i] = A->ng++;
  }
  if (!err->count && A->nf == 0 && left_out)
    tb_err_add(err, TB_EXIT_INPUT, "every file ends before --window's end (%.4g rotations)",
               o->window.window_b);
  return err->count ? -1 : 0;
}

/* --json FILE, or DIR/analysis.json with --plots DIR (made here) */
static int open_json(analysis *A, const analyze_opts *o, tb_err *err) {
  A->jpath[0] = '\0';
  if (o->json)
    snprintf(A->jpath, sizeof A->jpath, "%s", o->json);
  else if (o->plots) {
    mkdir(o->plots, 0777);
    snprintf(A->jpath, sizeof A->jpath, "%s/analysis.json", o->plots);
  }
  A->jf = A->jpath[0] ? fopen(A->jpath, "w") : NULL;
  if (A->jpath[0] && !A->jf)
    return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot be written", A->jpath), -1;
  return 0;
}

/* The group's scene and files: the summary's heading and the JSON's first fields. */
static void group_head(const analysis *A, int g, int n, int first) {
  const tb_record *r0 = &A->runs[first];
  const tb_record_result *o0 = &A->res[first];
  FILE *jf = A->jf;
  if (!A->quiet) {
    printf("\n== %s, %s grains tracked, L = %.4g m (%.0f d_S), %d realisation%s ==\n", r0->kind,
           species_name(r0->species), r0->length, r0->length / r0->d_small, n, n > 1 ? "s" : "");
    for (int i = 0; i < A->nf; i++)
      if (A->group[i] == g)
        printf("  %s: %.1f rotations, %ld tracked, window %.1f-%.1f rotations\n", A->runs[i].path,
               A->runs[i].rot[A->runs[i].nt - 1], A->runs[i].tracked,
               A->res[i].t_a / A->runs[i].period, A->res[i].t_b / A->runs[i].period);
  }
  if (!jf) return;
  fprintf(jf, "%s{\"kind\": ", g ? ",\n" : "");
  jstr(jf, r0->kind);
  fprintf(jf,
          ", \"species\": \"%s\", \"length\": %.9g, \"d_small\": %.9g, \"L_eff\": %.9g, "
          "\"l\": %.9g, \"msd_inf\": %.9g, \"realisations\": %d, \"uncertainty\": \"%s\",\n",
          species_name(r0->species), r0->length, r0->d_small, o0->L_eff, o0->l, o0->msd_inf, n,
          n > 1 ? "realisations" : "blocks");
  fputs(" \"files\": [", jf);
  int c = 0;
  for (int i = 0; i < A->nf; i++)
    if (A->group[i] == g) fputs(c++ ? ", " : "", jf), jstr(jf, A->runs[i].path);
  fputs("],\n \"pooled\": {", jf);
}

static void json_pooled(FILE *jf, int q, const tb_pooled *pl, const char *how, const char *nm,
                        int m, const double *v) {
  fprintf(jf, "%s\n  \"%s\": {\"mean\": ", q ? "," : "", POOLED[q].name);
  jnum(jf, pl->mean);
  fputs(", \"se\": ", jf), jnum(jf, pl->se);
  fprintf(jf, ", \"n\": %d, \"dof\": %d, \"t95\": ", pl->n, pl->dof), jnum(jf, pl->t95);
  fputs(", \"ci95\": [", jf), jnum(jf, pl->lo), fputs(", ", jf), jnum(jf, pl->hi);
  fprintf(jf, "], \"se_from\": \"%s\", \"unit\": \"%s\", \"measurable\": %s, \"why\": ", how,
          POOLED[q].unit, nm ? "false" : "true");
  jstr(jf, nm ? nm : "");
  fputs(", \"values\": [", jf);
  for (int i = 0; i < m; i++)
    fputs(i ? "," : "", jf), jnum(jf, v[i]);
  fputs("]}", jf);
}

static void print_pooled(int q, const tb_pooled *pl, const char *nm, int m) {
  if (nm) {
    printf("  %-22s not measurable yet: %s\n", POOLED[q].name, nm);
    return;
  }
  if (!isfinite(pl->mean)) return;
  printf("  %-22s %11.4g", POOLED[q].name, pl->mean);
  if (m >= 2 && isfinite(pl->se))
    printf(" +- %-9.2g (%d runs, %d dof; 95 %% [%.4g, %.4g])", pl->se, pl->n, pl->dof, pl->lo,
           pl->hi);
  else if (isfinite(pl->se))
    printf(" +- %-9.2g (blocks of one run: correlated, a lower bound)", pl->se);
  printf("  %s%s%s\n", POOLED[q].what, POOLED[q].unit[0] ? ", " : "", POOLED[q].unit);
}

/* Quantity q pooled over group g's realisations (one run: its block SE where it has one), with
 * the first reason a run gives for it not to be measurable. */
static void pool_quantity(const analysis *A, int g, int first, int q) {
  double v[256];
  int m = 0;
  char why[300] = "";
  const char *nm = NULL;
  for (int i = 0; i < A->nf && m < 256; i++)
    if (A->group[i] == g) {
      v[m++] = pooled_value(&A->runs[i], &A->res[i], q);
      if (!nm) nm = not_measurable(&A->runs[i], &A->res[i], q, why, sizeof why);
    }
  tb_pooled pl = tb_pool(m, v);
  const char *how = "realisations";
  if (m < 2) {
    if (POOLED[q].se >= 0)
      memcpy(&pl.se, (const char *)&A->res[first] + POOLED[q].se, sizeof pl.se);
    how = POOLED[q].se >= 0 ? "blocks of one run" : "none";
  }
  if (A->jf) json_pooled(A->jf, q, &pl, how, nm, m, v);
  if (!A->quiet) print_pooled(q, &pl, nm, m);
}

static void json_verdict_drift(FILE *jf, const tb_verdict *verdict, const tb_drift *drift,
                               int n, const tb_record_result *const *res) {
  fprintf(jf, "},\n \"verdict\": {\"kind\": \"%s\", \"text\": ",
          tb_verdict_name(verdict->kind));
  jstr(jf, verdict->text);
  fprintf(jf, ", \"stages\": %d, \"stage_difference\": ", verdict->stages);
  jnum(jf, verdict->stage.mean);
  fputs(", \"stage_difference_se\": ", jf), jnum(jf, verdict->stage.se);
  fprintf(jf, ", \"stage_dof\": %d, \"stages_untested\": %d", verdict->stage.dof,
          verdict->untested);
  fputs("},\n \"drift\": {\"rms\": ", jf), jnum(jf, drift->rms);
  fputs(", \"diffusive\": ", jf), jnum(jf, drift->diffusive);
  fputs(", \"share\": ", jf), jnum(jf, drift->share);
  fprintf(jf,
          ", \"positive\": %d, \"negative\": %d, \"significant\": %d, \"text\": ", drift->positive,
          drift->negative, drift->significant);
  jstr(jf, drift->text);
  /* the turning points of each run, [rotation, <x - x0> in m], in the files' order */
  fprintf(jf, ", \"turns\": %d, \"turning_runs\": %d, \"turning_points\": [", drift->turns,
          drift->turning);
  for (int i = 0; i < n; i++) {
    const int kept = res[i]->drift_nturn < TB_DRIFT_TURNS ? res[i]->drift_nturn : TB_DRIFT_TURNS;
    fputs(i ? ", [" : "[", jf);
    for (int k = 0; k < kept; k++) {
      fputs(k ? ", [" : "[", jf), jnum(jf, res[i]->drift_turn_rot[k]);
      fputs(", ", jf), jnum(jf, res[i]->drift_turn_x[k]), fputs("]", jf);
    }
    fputs("]", jf);
  }
  fputs("]}", jf);
}

/* The collapse quality of the first file, and the group's runs too short or tracking too few
 * grains for the paper's numbers. */
static void print_cautions(const analysis *A, int g, const tb_record_result *o0) {
  if (isfinite(o0->q_lin[0]))
    printf("  collapse quality (0 = perfect): alpha = 1/2 linear %.3g, semilog %.3g; alpha = 1/3 "
           "linear %.3g, semilog %.3g (first file, about x = 0)\n",
           o0->q_lin[0], o0->q_log[0], o0->q_lin[1], o0->q_log[1]);
  for (int i = 0; i < A->nf; i++)
    if (A->group[i] == g && A->res[i].short_run)
      printf("  caution: %s ends (%.1f rotations) before its transient does: its window is "
             "its second half, and its numbers are not the paper's\n",
             A->runs[i].path, A->runs[i].rot[A->runs[i].nt - 1]);
  for (int i = 0; i < A->nf; i++)
    if (A->group[i] == g && A->runs[i].tracked < 100)
      printf("  caution: %s tracks only %ld grain%s: its MSD and profiles are not statistics "
             "(D and alpha need hundreds; the paper's pulse has 10 300)\n",
             A->runs[i].path, A->runs[i].tracked, A->runs[i].tracked == 1 ? "" : "s");
}

/* The drift across realisations, and the verdict on the spreading law (a pulse's only). */
static void print_drift_verdict(const tb_record *r0, const tb_verdict *verdict,
                                const tb_drift *drift) {
  printf("  drift: %s\n", drift->text);
  if (isfinite(drift->share) && drift->share > 0.1)
    printf("  caution: drift^2 is %.0f %% of the MSD at the window's end: the MSD about x0 "
           "(D, beta) measures the migration as much as the spreading; D_c, beta_c and "
           "alpha_v are about the pulse's own mean\n",
           100 * drift->share);
  if (strcmp(r0->kind, "pulse") == 0) printf("  verdict: %s\n", verdict->text);
}

/* beta_c pooled, against 1 (normal diffusion) and 2/3 (x ~ t^1/3) */
static void print_beta_c(const analysis *A, int g) {
  double bv[256];
  int nb = 0, q = 0;
  while (q < NPOOLED && strcmp(POOLED[q].name, "beta_c") != 0)
    q++;
  char why[300];
  for (int i = 0; i < A->nf && nb < 256; i++)
    if (A->group[i] == g) {
      /* one run's fit at its bound: the pooled exponent would mix a bound with values */
      if (q < NPOOLED && not_measurable(&A->runs[i], &A->res[i], q, why, sizeof why)) {
        printf("  MSD_c's exponent: not measurable yet: %s (%s)\n", why, A->runs[i].path);
        return;
      }
      bv[nb++] = A->res[i].beta_c;
    }
  const tb_pooled bc = tb_pool(nb, bv);
  if (bc.n >= 2 && bc.se > 0) {
    const double t = bc.t95;
    printf("  MSD_c's exponent: beta_c = %.3f +- %.3f (%d runs, %d dof; 95 %% [%.3f, %.3f]): "
           "1 (normal) %s, 2/3 (x ~ t^1/3) %s\n",
           bc.mean, bc.se, bc.n, bc.dof, bc.lo, bc.hi,
           fabs(bc.mean - 1) <= t * bc.se ? "inside" : "outside",
           fabs(bc.mean - 2.0 / 3.0) <= t * bc.se ? "inside" : "outside");
  } else if (bc.n == 1) {
    printf("  MSD_c's exponent: beta_c = %.3f from one run: its interval needs two "
           "realisations or more\n",
           bc.mean);
  }
}

/* D(c)'s exponent m pooled, or why there is no evidence for it */
static void print_dc(const analysis *A, int g) {
  double mv[256];
  int nm = 0, weak = 0;
  for (int i = 0; i < A->nf && nm < 256; i++)
    if (A->group[i] == g && isfinite(A->res[i].dc_m)) {
      mv[nm++] = A->res[i].dc_m;
      weak += A->res[i].dc_gain < 0.01;
    }
  const tb_pooled dm = tb_pool(nm, mv);
  if (nm && weak)
    printf("  D(c): no evidence for a concentration-dependent D: in %d of %d runs the "
           "exponent explains under 1 %% of the fluxes' variance beyond a constant D\n",
           weak, nm);
  else if (dm.n >= 2 && dm.se > 0)
    printf("  D(c) = D0 (c L)^m: m = %.2f +- %.2f (%d runs, %d dof; 95 %% [%.2f, %.2f]): "
           "%s\n",
           dm.mean, dm.se, dm.n, dm.dof, dm.lo, dm.hi,
           dm.lo > 0 || dm.hi < 0 ? "a concentration-dependent D (0 outside the interval)"
                                  : "consistent with a constant D");
  else if (nm == 1)
    printf("  D(c): m = %.2f from one run; its significance needs two realisations or more\n",
           dm.mean);
}

/* The window grid and the matched-law test (issue 30 (a), (b)) into the group's JSON. */
static void json_windows(FILE *jf, const tb_window_grid *g, const tb_matched_law *m) {
  fputs(",\n \"window_grid\": {", jf);
  jarr(jf, "starts_rot", TB_WG, g->s_rot, 1), fputs(", ", jf);
  jarr(jf, "ends_rot", TB_WG, g->e_rot, 1), fputs(", \"alpha\": [", jf);
  for (int i = 0; i < TB_WG; i++) {
    double a[TB_WG], se[TB_WG], lo[TB_WG], hi[TB_WG];
    for (int j = 0; j < TB_WG; j++)
      a[j] = g->a[i][j].mean, se[j] = g->a[i][j].se, lo[j] = g->a[i][j].lo, hi[j] = g->a[i][j].hi;
    fprintf(jf, "%s{", i ? ", " : "");
    jarr(jf, "mean", TB_WG, a, 1), fputs(", ", jf), jarr(jf, "se", TB_WG, se, 1), fputs(", ", jf);
    jarr(jf, "lo", TB_WG, lo, 1), fputs(", ", jf), jarr(jf, "hi", TB_WG, hi, 1), fputs("}", jf);
  }
  fprintf(jf, "], \"n\": %d, \"cells\": %d, \"agree\": %d, \"kind\": \"%s\", \"spread\": ",
          g->n, g->cells, g->agree,
          g->cells ? tb_verdict_name(g->kind_all) : tb_verdict_name(TB_VERDICT_NOT_MEASURABLE));
  jnum(jf, g->cells ? g->spread : NAN), fputs(", \"min\": ", jf);
  jnum(jf, g->cells ? g->amin : NAN), fputs(", \"max\": ", jf);
  jnum(jf, g->cells ? g->amax : NAN), fputs(", \"text\": ", jf), jstr(jf, g->text);
  fputs("},\n \"matched_law\": {\"observed\": ", jf), jnum(jf, m->obs.mean);
  fputs(", \"observed_se\": ", jf), jnum(jf, m->obs.se);
  fprintf(jf, ", \"runs\": %d, \"dof\": %d, \"observed_lo\": ", m->runs, m->obs.dof);
  jnum(jf, m->obs.lo), fputs(", \"observed_hi\": ", jf), jnum(jf, m->obs.hi);
  fputs(", \"half\": [", jf), jnum(jf, m->lo[0]), fputs(", ", jf), jnum(jf, m->hi[0]);
  fputs("], \"third\": [", jf), jnum(jf, m->lo[1]), fputs(", ", jf), jnum(jf, m->hi[1]);
  fprintf(jf, "], \"picks\": [%d, %d], \"kind\": \"%s\", \"text\": ", m->picks[0], m->picks[1],
          tb_verdict_name(m->kind));
  jstr(jf, m->text);
  fputs("}", jf);
}

/* Group g: its heading, every pooled quantity, the verdict, the drift and the notes. */
static void report_group(const analysis *A, int g) {
  int n = 0, first = -1;
  for (int i = 0; i < A->nf; i++)
    if (A->group[i] == g) n++, first = first < 0 ? i : first;
  group_head(A, g, n, first);
  const tb_record_result *gres[256];
  int ngr = 0;
  for (int i = 0; i < A->nf && ngr < 256; i++)
    if (A->group[i] == g) gres[ngr++] = &A->res[i];
  for (int q = 0; q < NPOOLED; q++)
    pool_quantity(A, g, first, q);
  tb_verdict verdict;
  tb_spreading_verdict(ngr, gres, &verdict);
  tb_drift drift;
  tb_drift_summary(ngr, gres, &drift);
  if (A->jf) json_verdict_drift(A->jf, &verdict, &drift, ngr, gres);
  tb_window_grid grid;
  tb_matched_law ml;
  tb_window_grid_pool(ngr, gres, &grid);
  tb_matched_law_pool(ngr, gres, &ml);
  if (A->jf) json_windows(A->jf, &grid, &ml);
  if (!A->quiet) {
    print_cautions(A, g, &A->res[first]);
    print_drift_verdict(&A->runs[first], &verdict, &drift);
    if (strcmp(A->runs[first].kind, "pulse") == 0)
      printf("  window grid: %s\n  matched law: %s\n", grid.text, ml.text);
    print_beta_c(A, g);
    print_dc(A, g);
  }
  if (A->jf) fputs("}", A->jf);
}

/* The confined law's MSD at the run's times, and its profile at six of them (the window's start,
 * then every fifth of the run), with the fitted D. */
static void json_theory(FILE *jf, const tb_record *r, const tb_record_result *o) {
  double *th = malloc((size_t)r->nt * sizeof *th);
  for (int k = 0; k < r->nt; k++)
    th[k] = tb_confined_msd(r->t[k], o->D_conf, o->L_eff, o->l) + o->conf_b;
  jarr(jf, "msd_theory", r->nt, th, 1), fputs(",\n ", jf);
  free(th);
  fputs("\"profile_theory\": [", jf);
  for (int q = 0; q < 6; q++) {
    const int k = q == 0 ? o->k_a : (int)((r->nt - 1) * (double)q / 5);
    double *cx = malloc((size_t)r->ns * sizeof *cx);
    for (int j = 0; j < r->ns; j++)
      cx[j] = tb_confined_c(r->xc[j], r->t[k], o->D_conf, o->L_eff, o->l);
    fprintf(jf, "%s{\"k\": %d, ", q ? ", " : "", k);
    jarr(jf, "c", r->ns, cx, 1);
    fputs("}", jf);
    free(cx);
  }
  fputs("]", jf);
}

/* Run i's numbers and the curves the figures need. */
static void json_run(FILE *jf, int i, int group, const tb_record *r, const tb_record_result *o) {
  fprintf(jf, "%s{\"path\": ", i ? ",\n" : "");
  jstr(jf, r->path);
  fprintf(jf,
          ", \"group\": %d, \"kind\": \"%s\", \"species\": \"%s\", \"length\": %.9g, "
          "\"jitter\": %.9g, \"seed\": %lld, \"period\": %.9g, \"rotations\": %.9g, ",
          group, r->kind, species_name(r->species), r->length, r->jitter, r->seed, r->period,
          r->rot[r->nt - 1]);
  fputs("\"wall_s\": ", jf), jnum(jf, r->wall_s);
  fprintf(jf, ", \"short_run\": %d", o->short_run);
  fprintf(jf, ", \"k_a\": %d, \"k_b\": %d, \"L_eff\": %.9g, \"l\": %.9g, \"msd_inf\": %.9g,\n ",
          o->k_a, o->k_b, o->L_eff, o->l, o->msd_inf);
  for (int q = 0; q < NPOOLED; q++)
    fprintf(jf, "\"%s\": ", POOLED[q].name), jnum(jf, pooled_value(r, o, q)), fputs(", ", jf);
  fputs("\"D_se\": ", jf), jnum(jf, o->D_se);
  fputs(", \"beta_se\": ", jf), jnum(jf, o->beta_se);
  fputs(", \"alpha_se\": ", jf), jnum(jf, o->alpha_se);
  fputs(", \"conf_offset\": ", jf), jnum(jf, o->conf_b);
  fputs(", \"conf_rms\": ", jf), jnum(jf, o->conf_rms);
  fputs(", \"Dc_D0\": ", jf), jnum(jf, o->dc_D0);
  fputs(", \"q_lin\": [", jf), jnum(jf, o->q_lin[0]), fputs(", ", jf), jnum(jf, o->q_lin[1]);
  fputs("], \"q_log\": [", jf), jnum(jf, o->q_log[0]), fputs(", ", jf), jnum(jf, o->q_log[1]);
  fputs("],\n ", jf);
  jarr(jf, "dc_edges", TB_DC_BINS + 1, o->dc_edges, 1), fputs(", ", jf);
  jarr(jf, "dc_bin", TB_DC_BINS, o->dc_bin, 1), fputs(", \"dc_count\": [", jf);
  for (int b = 0; b < TB_DC_BINS; b++)
    fprintf(jf, "%s%ld", b ? "," : "", o->dc_count[b]);
  fputs("],\n ", jf);
  jarr(jf, "t", r->nt, r->t, 1), fputs(",\n ", jf);
  jarr(jf, "msd", r->nt, r->msd, 1), fputs(",\n ", jf);
  jarr(jf, "local_exponent", r->nt, o->local_exp, 1), fputs(",\n ", jf);
  jarr(jf, "profile_var", r->nt, o->var, 1), fputs(",\n ", jf);
  jarr(jf, "msd_c", r->nt, o->msd_c, 1), fputs(",\n ", jf);
  if (o->kurt && o->kurt_pred) {
    jarr(jf, "kurtosis", r->nt, o->kurt, 1), fputs(",\n ", jf);
    jarr(jf, "kurtosis_constant_D", r->nt, o->kurt_pred, 1), fputs(",\n ", jf);
  }
  if (r->mdx) jarr(jf, "mean_dx", r->nt, r->mdx, 1), fputs(",\n ", jf);
  fprintf(jf, "\"k_s\": %d, \"tracked\": %ld, \"var_b\": ", o->k_s, r->tracked);
  jnum(jf, o->var_b), fputs(", \"beta_c_b\": ", jf), jnum(jf, o->beta_c_b);
  fputs(",\n ", jf);
  jarr(jf, "rot", r->nt, r->rot, 1), fputs(",\n ", jf);
  json_theory(jf, r, o);
  fputs("}", jf);
}

/* analyze_plots.py: $TUMBLE_SCRIPTS, else beside the installed binary (BINDIR/../share/tumble/
 * scripts, as `cmake --install` and the .deb lay it out), else the source tree's scripts/. */
static void plots_script(char *out, size_t n) {
  const char *dir = getenv("TUMBLE_SCRIPTS");
  if (dir) {
    snprintf(out, n, "%s/analyze_plots.py", dir);
    return;
  }
  char exe[1024];
  const ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (k > 0) {
    exe[k] = 0;
    char *slash = strrchr(exe, '/');
    if (slash) {
      *slash = 0;
      snprintf(out, n, "%s/../share/tumble/scripts/analyze_plots.py", exe);
      char real[4096];
      if (access(out, R_OK) == 0) {
        if (realpath(out, real) && strlen(real) < n) memcpy(out, real, strlen(real) + 1);
        return;
      }
    }
  }
  snprintf(out, n, "%s/scripts/analyze_plots.py", TUMBLE_SOURCE_DIR);
}

/* The figures, by scripts/analyze_plots.py from the JSON; 0, or 1 if they were not drawn. */
static int draw_plots(const analyze_opts *o, const char *jpath) {
  const char *py = getenv("TUMBLE_PYTHON");
  if (!py) py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  char script[1200];
  plots_script(script, sizeof script);
  size_t len = strlen(py) + strlen(script) + strlen(jpath) + strlen(o->plots) + 64;
  for (int i = 0; i < o->nf; i++)
    len += strlen(o->files[i]) + 4;
  char *cmd = malloc(len);
  snprintf(cmd, len, "'%s' '%s' --json '%s' --out '%s'", py, script, jpath, o->plots);
  fflush(stdout);
  const int rc = system(cmd);
  free(cmd);
  if (rc == 0) return 0;
  fprintf(stderr,
          "tumble analyze: the figures were not drawn (%s failed); the numbers above "
          "and %s stand\n",
          script, jpath);
  return 1;
}

int tb_cmd_analyze(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  analyze_opts o;
  const int parsed = parse_analyze(argc, argv, &o, &err);
  if (parsed) {
    free(o.files);
    return parsed > 0 ? 0 : tb_cli_fail(&err, "analyze");
  }
  analysis A;
  memset(&A, 0, sizeof A);
  if (read_runs(&A, &o, &err) || open_json(&A, &o, &err)) {
    free_analysis(&A), free(o.files);
    return tb_cli_fail(&err, "analyze");
  }
  FILE *jf = A.jf;
  /* per group: the pooled values */
  if (jf) fputs("{\n\"groups\": [\n", jf);
  for (int g = 0; g < A.ng; g++)
    report_group(&A, g);
  /* per run: its numbers and the curves the figures need */
  if (jf) {
    fputs("\n],\n\"runs\": [\n", jf);
    for (int i = 0; i < A.nf; i++)
      json_run(jf, i, A.group[i], &A.runs[i], &A.res[i]);
    fputs("\n]\n}\n", jf);
    fclose(jf);
    if (!o.quiet) printf("\njson: %s\n", A.jpath);
  }
  free_analysis(&A);
  const int rc = o.plots ? draw_plots(&o, A.jpath) : 0;
  free(o.files);
  return rc;
}

/* tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE]: the paper's analysis
 * (record.h) of each file, the files grouped by scene (kind, tracked species, drum length) and the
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
#include "tumble/analysis/record.h"
#include "tumble/analysis/quantities.h"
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

static const char *species_name(int s) {
  return s ? "large" : "small";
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
      if (tb_record_same_scene(&A->runs[i], &A->runs[j])) A->group[i] = A->group[j];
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
  fprintf(jf, "%s\n  \"%s\": {\"mean\": ", q ? "," : "", tb_quantities[q].name);
  jnum(jf, pl->mean);
  fputs(", \"se\": ", jf), jnum(jf, pl->se);
  fprintf(jf, ", \"n\": %d, \"dof\": %d, \"t95\": ", pl->n, pl->dof), jnum(jf, pl->t95);
  fputs(", \"ci95\": [", jf), jnum(jf, pl->lo), fputs(", ", jf), jnum(jf, pl->hi);
  fprintf(jf, "], \"se_from\": \"%s\", \"unit\": \"%s\", \"measurable\": %s, \"why\": ", how,
          tb_quantities[q].unit, nm ? "false" : "true");
  jstr(jf, nm ? nm : "");
  fputs(", \"values\": [", jf);
  for (int i = 0; i < m; i++)
    fputs(i ? "," : "", jf), jnum(jf, v[i]);
  fputs("]}", jf);
}

static void print_pooled(int q, const tb_pooled *pl, const char *nm, int m) {
  if (nm) {
    printf("  %-22s not measurable yet: %s\n", tb_quantities[q].name, nm);
    return;
  }
  if (!isfinite(pl->mean)) return;
  printf("  %-22s %11.4g", tb_quantities[q].name, pl->mean);
  if (m >= 2 && isfinite(pl->se))
    printf(" +- %-9.2g (%d runs, %d dof; 95 %% [%.4g, %.4g])", pl->se, pl->n, pl->dof, pl->lo,
           pl->hi);
  else if (isfinite(pl->se))
    printf(" +- %-9.2g (blocks of one run: correlated, a lower bound)", pl->se);
  printf("  %s%s%s\n", tb_quantities[q].what, tb_quantities[q].unit[0] ? ", " : "", tb_quantities[q].unit);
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
      v[m++] = tb_quantity_value(&A->runs[i], &A->res[i], q);
      if (!nm) nm = tb_quantity_not_measurable(&A->runs[i], &A->res[i], q, why, sizeof why);
    }
  tb_pooled pl = tb_pool(m, v);
  const char *how = "realisations";
  if (m < 2) {
    if (tb_quantities[q].se >= 0)
      memcpy(&pl.se, (const char *)&A->res[first] + tb_quantities[q].se, sizeof pl.se);
    how = tb_quantities[q].se >= 0 ? "blocks of one run" : "none";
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
  while (q < tb_nquantities && strcmp(tb_quantities[q].name, "beta_c") != 0)
    q++;
  char why[300];
  for (int i = 0; i < A->nf && nb < 256; i++)
    if (A->group[i] == g) {
      /* one run's fit at its bound: the pooled exponent would mix a bound with values */
      if (q < tb_nquantities && tb_quantity_not_measurable(&A->runs[i], &A->res[i], q, why, sizeof why)) {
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
  for (int q = 0; q < tb_nquantities; q++)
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
  for (int q = 0; q < tb_nquantities; q++)
    fprintf(jf, "\"%s\": ", tb_quantities[q].name), jnum(jf, tb_quantity_value(r, o, q)), fputs(", ", jf);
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

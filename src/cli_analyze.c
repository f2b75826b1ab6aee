/* tumble analyze OUTPUT.h5 [MORE.h5 ...] [--plots DIR] [--json FILE]: the paper's analysis
 * (analyze.h) of each file, the files grouped by scene (kind, tracked species, drum length) and the
 * realisations of a group pooled, a summary on stdout, a JSON file with every number and the
 * theory curves, and the figures drawn from the JSON and the files by scripts/analyze_plots.py. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/analyze.h"
#include "tumble/theory.h"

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
static int same_group(const tb_run *a, const tb_run *b) {
  return strcmp(a->model, b->model) == 0 && strcmp(a->kind, b->kind) == 0 && a->species == b->species &&
         fabs(a->length - b->length) < 1e-9 && fabs(a->pulse_length - b->pulse_length) < 1e-9;
}

static const char *species_name(int s) { return s ? "large" : "small"; }

/* the quantities pooled over a group: name, offset in tb_run_result, the block SE's offset or -1 */
#define RES(f) offsetof(tb_run_result, f)
static const struct {
  const char *name;
  size_t off;
  long se;
  const char *unit, *what;
} POOLED[] = {
    {"D", RES(D), (long)RES(D_se), "m^2/s", "slope of MSD = 2 D t over [t_a, t_b]"},
    {"beta", RES(beta), (long)RES(beta_se), "", "MSD exponent on log-log over [t_a, t_b]"},
    {"beta_a", RES(beta_a), -1, "", "log-log slope of MSD - MSD(t_a) vs t - t_a"},
    {"D_confined", RES(D_conf), -1, "m^2/s", "confined law fitted to the MSD after t_a"},
    {"alpha", RES(alpha), (long)RES(alpha_se), "", "collapse exponent, time from the start"},
    {"alpha_t0", RES(alpha_t0), -1, "", "collapse exponent with a virtual time origin"},
    {"alpha_var", RES(alpha_var), -1, "", "half the log-log slope of var - var(t_a) vs t - t_a"},
    {"D_profile", RES(D_var), -1, "m^2/s", "the profile's variance = var0 + 2 D t over the window"},
    {"var_growth", RES(var_growth), -1, "", "the profile's variance at t_b / at t_a"},
    {"t0", RES(t0), -1, "s", "the virtual time origin"},
    {"alpha_camera", RES(alpha_cam), -1, "", "collapse of the camera's profile"},
    {"alpha_shadow", RES(alpha_shadow), -1, "", "collapse of the projection's shadow"},
    {"Dc_m", RES(dc_m), -1, "", "exponent m of D(c) = D0 (c L)^m from the fluxes"},
    {"Dc_gain", RES(dc_gain), -1, "", "flux variance explained by m beyond a constant D"},
    {"Dc_const", RES(dc_Dconst), -1, "m^2/s", "constant D from the fluxes"},
    {"msd_end_over_inf", 0, -1, "", "MSD over the last 10 % / (L^2 + l^2)/12"},
    {"end_drop", RES(drop), -1, "", "steady profile near the plates / middle half"},
    {"segregation_rotations", RES(seg_rot), -1, "rotations", "radial segregation (90 %)"},
    {"filling", RES(fill_end), -1, "", "bed segment / drum cross-section at the end"},
    {"t_a_rotations", RES(t_a), -1, "rotations", "window start"},
    {"t_b_rotations", RES(t_b), -1, "rotations", "window end"},
};
#define NPOOLED ((int)(sizeof POOLED / sizeof POOLED[0]))

static double pooled_value(const tb_run *r, const tb_run_result *o, int q) {
  if (strcmp(POOLED[q].name, "msd_end_over_inf") == 0) return o->msd_end / o->msd_inf;
  double v; /* the field at its offset (memcpy: no cast between pointer types) */
  memcpy(&v, (const char *)o + POOLED[q].off, sizeof v);
  if (strstr(POOLED[q].name, "_rotations") && strncmp(POOLED[q].name, "t_", 2) == 0)
    v /= r->period;
  return v;
}

static void usage(FILE *f) {
  fprintf(f,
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
          "  --plots DIR   PNG figures (python3 with matplotlib and h5py: %s/scripts/analyze_plots.py)\n",
          TUMBLE_SOURCE_DIR);
}

int tb_cmd_analyze(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  const char *plots = NULL, *json = NULL;
  int quiet = 0, nf = 0;
  tb_analyze_opts opts = {NAN, NAN};
  const char **files = calloc((size_t)argc, sizeof *files);
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      free(files);
      return 0;
    } else if (strcmp(argv[i], "--plots") == 0 && i + 1 < argc) {
      plots = argv[++i];
    } else if (strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
      json = argv[++i];
    } else if (strcmp(argv[i], "--window") == 0 && i + 1 < argc) {
      const char *v = argv[++i];
      char *end = NULL;
      opts.window_a = strtod(v, &end);
      if (end == v || *end != ':' || !(opts.window_a >= 0) ||
          !((opts.window_b = strtod(end + 1, &end)) > opts.window_a) || *end)
        tb_err_add(&err, TB_EXIT_INPUT, "--window '%s': expected A:B in rotations, 0 <= A < B", v);
    } else if (strcmp(argv[i], "--quiet") == 0) {
      quiet = 1;
    } else if (argv[i][0] == '-') {
      tb_err_add(&err, TB_EXIT_INPUT, "unknown or incomplete option %s (see --help)", argv[i]);
    } else {
      files[nf++] = argv[i];
    }
  }
  if (!nf && !err.count) tb_err_add(&err, TB_EXIT_INPUT, "no output file given (see --help)");
  if (err.count) {
    free(files);
    return tb_cli_fail(&err, "analyze");
  }
  tb_run *runs = calloc((size_t)nf, sizeof *runs);
  tb_run_result *res = calloc((size_t)nf, sizeof *res);
  int *group = calloc((size_t)nf, sizeof *group), ng = 0;
  for (int i = 0; i < nf; i++) {
    if (tb_run_read(&runs[i], files[i], &err) || tb_run_analyze(&runs[i], &opts, &res[i], &err)) break;
    group[i] = -1;
    for (int j = 0; j < i; j++)
      if (same_group(&runs[i], &runs[j])) group[i] = group[j];
    if (group[i] < 0) group[i] = ng++;
  }
  if (err.count) {
    for (int i = 0; i < nf; i++)
      tb_run_free(&runs[i]), tb_run_result_free(&res[i]);
    free(runs), free(res), free(group), free(files);
    return tb_cli_fail(&err, "analyze");
  }
  char jpath[1100] = "";
  if (json)
    snprintf(jpath, sizeof jpath, "%s", json);
  else if (plots) {
    mkdir(plots, 0777);
    snprintf(jpath, sizeof jpath, "%s/analysis.json", plots);
  }
  FILE *jf = jpath[0] ? fopen(jpath, "w") : NULL;
  if (jpath[0] && !jf) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s: cannot be written", jpath);
    for (int i = 0; i < nf; i++)
      tb_run_free(&runs[i]), tb_run_result_free(&res[i]);
    free(runs), free(res), free(group), free(files);
    return tb_cli_fail(&err, "analyze");
  }
  /* per group: the pooled values */
  if (jf) fputs("{\n\"groups\": [\n", jf);
  for (int g = 0; g < ng; g++) {
    int n = 0, first = -1;
    for (int i = 0; i < nf; i++)
      if (group[i] == g) n++, first = first < 0 ? i : first;
    const tb_run *r0 = &runs[first];
    const tb_run_result *o0 = &res[first];
    if (!quiet) {
      printf("\n== %s, %s grains tracked, L = %.4g m (%.0f d_S), %d realisation%s ==\n", r0->kind,
             species_name(r0->species), r0->length, r0->length / r0->d_small, n, n > 1 ? "s" : "");
      for (int i = 0; i < nf; i++)
        if (group[i] == g)
          printf("  %s: %.1f rotations, %ld tracked, window %.1f-%.1f rotations\n", runs[i].path,
                 runs[i].rot[runs[i].nt - 1], runs[i].tracked, res[i].t_a / runs[i].period,
                 res[i].t_b / runs[i].period);
    }
    if (jf) {
      fprintf(jf, "%s{\"kind\": ", g ? ",\n" : "");
      jstr(jf, r0->kind);
      fprintf(jf, ", \"species\": \"%s\", \"length\": %.9g, \"d_small\": %.9g, \"L_eff\": %.9g, "
                  "\"l\": %.9g, \"msd_inf\": %.9g, \"realisations\": %d, \"uncertainty\": \"%s\",\n",
              species_name(r0->species), r0->length, r0->d_small, o0->L_eff, o0->l, o0->msd_inf, n,
              n > 1 ? "realisations" : "blocks");
      fputs(" \"files\": [", jf);
      int c = 0;
      for (int i = 0; i < nf; i++)
        if (group[i] == g) fputs(c++ ? ", " : "", jf), jstr(jf, runs[i].path);
      fputs("],\n \"pooled\": {", jf);
    }
    for (int q = 0; q < NPOOLED; q++) {
      double v[256], mean, se;
      int m = 0;
      for (int i = 0; i < nf && m < 256; i++)
        if (group[i] == g) v[m++] = pooled_value(&runs[i], &res[i], q);
      tb_mean_se(m, v, &mean, &se);
      const char *how = "realisations";
      if (m < 2) {
        se = NAN;
        if (POOLED[q].se >= 0) memcpy(&se, (const char *)o0 + POOLED[q].se, sizeof se);
        how = POOLED[q].se >= 0 ? "blocks" : "none";
      }
      if (jf) {
        fprintf(jf, "%s\n  \"%s\": {\"mean\": ", q ? "," : "", POOLED[q].name);
        jnum(jf, mean);
        fputs(", \"se\": ", jf);
        jnum(jf, se);
        fprintf(jf, ", \"se_from\": \"%s\", \"unit\": \"%s\", \"values\": [", how, POOLED[q].unit);
        for (int i = 0; i < m; i++)
          fputs(i ? "," : "", jf), jnum(jf, v[i]);
        fputs("]}", jf);
      }
      if (!quiet && isfinite(mean)) {
        printf("  %-22s %11.4g", POOLED[q].name, mean);
        if (isfinite(se))
          printf(" +- %-9.2g (%s)", se, how);
        else
          printf("    %-20s", "");
        printf("  %s%s%s\n", POOLED[q].what, POOLED[q].unit[0] ? ", " : "", POOLED[q].unit);
      }
    }
    if (!quiet) {
      if (isfinite(o0->q_lin[0]))
        printf("  collapse quality (0 = perfect): alpha = 1/2 linear %.3g, semilog %.3g; alpha = 1/3 "
             "linear %.3g, semilog %.3g (first file)\n",
             o0->q_lin[0], o0->q_log[0], o0->q_lin[1], o0->q_log[1]);
      double am = 0, ase = 0, v[256];
      int m = 0;
      for (int i = 0; i < nf && m < 256; i++)
        if (group[i] == g) v[m++] = res[i].alpha;
      tb_mean_se(m, v, &am, &ase);
      if (m < 2) ase = o0->alpha_se;
      for (int i = 0; i < nf; i++)
        if (group[i] == g && res[i].short_run)
          printf("  caution: %s ends (%.1f rotations) before its transient does: its window is "
                 "its second half, and its numbers are not the paper's\n",
                 runs[i].path, runs[i].rot[runs[i].nt - 1]);
      for (int i = 0; i < nf; i++)
        if (group[i] == g && runs[i].tracked < 100)
          printf("  caution: %s tracks only %ld grain%s: its MSD and profiles are not statistics "
                 "(D and alpha need hundreds; the paper's pulse has 10 300)\n",
                 runs[i].path, runs[i].tracked, runs[i].tracked == 1 ? "" : "s");
      if (isfinite(o0->var_growth) && o0->var_growth < 2)
        printf("  caution: the profiles' variance grows only %.2fx over the window: the collapse "
               "cannot tell exponents apart here (the initial pulse's width dominates; the paper "
               "used L = 420 d_S); alpha_var and beta are the tests that hold\n",
               o0->var_growth);
      {
        double bm, bse, bv[256];
        int nb = 0;
        for (int i = 0; i < nf && nb < 256; i++)
          if (group[i] == g) bv[nb++] = res[i].beta;
        tb_mean_se(nb, bv, &bm, &bse);
        if (nb < 2) bse = o0->beta_se;
        if (isfinite(bse) && bse > 0)
          printf("  verdict: the MSD's exponent beta = %.3f +- %.3f is %.1f SE from 1 (normal) and "
                 "%.1f SE from 2/3 (x ~ t^1/3); after the transient (beta_a) %.3f\n",
                 bm, bse, fabs(bm - 1) / bse, fabs(bm - 2.0 / 3.0) / bse, o0->beta_a);
      }
      {
        double mm, mse, mv[256];
        int nm = 0;
        for (int i = 0; i < nf && nm < 256; i++)
          if (group[i] == g && isfinite(res[i].dc_m)) mv[nm++] = res[i].dc_m;
        tb_mean_se(nm, mv, &mm, &mse);
        if (nm >= 2 && isfinite(mse) && mse > 0)
          printf("  verdict: D(c) = D0 (c L)^m with m = %.2f +- %.2f (%.1f SE from 0, realisations): "
                 "the data %s a concentration-dependent D\n",
                 mm, mse, fabs(mm) / mse, fabs(mm) > 2 * mse ? "need" : "do not need");
        else if (nm == 1)
          printf("  D(c): m = %.2f from one run; its significance needs two realisations or more\n",
                 mm);
      }
      if (isfinite(am) && am <= 0.06)
        printf("  verdict: alpha = %.3f is at the search's lower bound (0.05): the profiles do not "
               "widen over the window, so no exponent collapses them (see var_growth)\n",
               am);
      else if (isfinite(ase) && ase > 0)
        printf("  verdict: alpha = %.3f +- %.3f is %.1f SE from 1/2 and %.1f SE from 1/3 (time "
               "from the start; see alpha_t0 for a finite pulse)\n",
               am, ase, fabs(am - 0.5) / ase, fabs(am - 1.0 / 3.0) / ase);
    }
    if (jf) fputs("}}", jf);
  }
  /* per run: its numbers and the curves the figures need */
  if (jf) fputs("\n],\n\"runs\": [\n", jf);
  for (int i = 0; i < nf && jf; i++) {
    const tb_run *r = &runs[i];
    const tb_run_result *o = &res[i];
    fprintf(jf, "%s{\"path\": ", i ? ",\n" : "");
    jstr(jf, r->path);
    fprintf(jf, ", \"group\": %d, \"kind\": \"%s\", \"species\": \"%s\", \"length\": %.9g, "
                "\"jitter\": %.9g, \"seed\": %lld, \"period\": %.9g, \"rotations\": %.9g, ",
            group[i], r->kind, species_name(r->species), r->length, r->jitter, r->seed, r->period,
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
    jarr(jf, "rot", r->nt, r->rot, 1), fputs(",\n ", jf);
    double *th = malloc((size_t)r->nt * sizeof *th);
    for (int k = 0; k < r->nt; k++)
      th[k] = tb_confined_msd(r->t[k], o->D_conf, o->L_eff, o->l) + o->conf_b;
    jarr(jf, "msd_theory", r->nt, th, 1), fputs(",\n ", jf);
    free(th);
    /* the confined profile at six times of the run, with the fitted D */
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
    fputs("]}", jf);
  }
  if (jf) {
    fputs("\n]\n}\n", jf);
    fclose(jf);
    if (!quiet) printf("\njson: %s\n", jpath);
  }
  for (int i = 0; i < nf; i++)
    tb_run_free(&runs[i]), tb_run_result_free(&res[i]);
  free(runs), free(res), free(group);
  int rc = 0;
  if (plots) {
    const char *py = getenv("TUMBLE_PYTHON");
    if (!py) py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
    const char *dir = getenv("TUMBLE_SCRIPTS");
    char script[1200];
    snprintf(script, sizeof script, "%s/analyze_plots.py", dir ? dir : TUMBLE_SOURCE_DIR "/scripts");
    size_t len = strlen(py) + strlen(script) + strlen(jpath) + strlen(plots) + 64;
    for (int i = 0; i < nf; i++)
      len += strlen(files[i]) + 4;
    char *cmd = malloc(len);
    snprintf(cmd, len, "'%s' '%s' --json '%s' --out '%s'", py, script, jpath, plots);
    fflush(stdout);
    rc = system(cmd);
    free(cmd);
    if (rc != 0) {
      fprintf(stderr, "tumble analyze: the figures were not drawn (%s failed); the numbers above "
                      "and %s stand\n",
              script, jpath);
      rc = 1;
    }
  }
  free(files);
  return rc;
}

/* The pooled quantities and their measurability rules (quantities.h). */
#include "tumble/analysis/quantities.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* the scene a run belongs to */
int tb_record_same_scene(const tb_record *a, const tb_record *b) {
  return strcmp(a->model, b->model) == 0 && strcmp(a->kind, b->kind) == 0 &&
         a->species == b->species && fabs(a->length - b->length) < 1e-9 &&
         fabs(a->pulse_length - b->pulse_length) < 1e-9;
}

/* the quantities pooled over a group: name, offset in tb_record_result, the block SE's offset or -1 */
#define RES(f) offsetof(tb_record_result, f)
const tb_quantity tb_quantities[] = {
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
    {"t_conf_rotations", RES(t_conf), -1, "rotations",
     "the onset of confinement: where the confined law (its D fitted after the default window's "
     "start) falls 5 % below free spreading; an initial slope's window ends before it"},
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
    {"segregation_core_end", RES(core_end), -1, "",
     "small / large grains' mean distance from the bed's centre over the run's last 10 % (1 "
     "mixed, < 1 a core of small grains)"},
    {"mixing_start", RES(mix_start), -1, "",
     "Lacey's axial mixing index at the first sample (0 segregated, about 1 random)"},
    {"mixing_end", RES(mix_end), -1, "", "Lacey's axial mixing index over the run's last 10 %"},
    {"bands_end", RES(bands_end), -1, "",
     "small-rich axial bands over the run's last 10 % (mean count; output.band_bin's bins)"},
    {"band_wavelength_end", RES(wavelength_end), -1, "m",
     "drum length / bands over the run's last 10 %"},
    {"flow_thickness_end", RES(flow_end), -1, "m",
     "the flowing layer's thickness over the run's last 10 % (where the streamwise velocity turns)"},
    {"surface_velocity_end", RES(vsurf_end), -1, "m/s",
     "the free surface's mean streamwise velocity over the run's last 10 % (< 0: down-slope)"},
    {"filling", RES(fill_end), -1, "", "bed segment / drum cross-section at the end"},
    {"t_a_rotations", RES(t_a), -1, "rotations", "window start"},
    {"t_b_rotations", RES(t_b), -1, "rotations", "window end"},
};
const int tb_nquantities = (int)(sizeof tb_quantities / sizeof tb_quantities[0]);

/* NULL where quantity q of run r measures what it says; otherwise why not (into buf) */
const char *tb_quantity_not_measurable(const tb_record *r, const tb_record_result *o, int q,
                                       char *buf, size_t len) {
  const char *name = tb_quantities[q].name;
  double v;
  memcpy(&v, (const char *)o + tb_quantities[q].off, sizeof v);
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
  if (strcmp(name, "t_conf_rotations") == 0 && !isfinite(v)) {
    snprintf(buf, len, "the confined law stays within 5 %% of free spreading to the record's end");
    return buf;
  }
  if (strcmp(name, "Dc_m") == 0 && isfinite(o->dc_gain) && o->dc_gain < 0.01) {
    snprintf(buf, len,
             "the exponent explains %.2g %% of the fluxes' variance beyond a constant "
             "D: no evidence for a concentration dependence",
             100 * o->dc_gain);
    return buf;
  }
  if ((strncmp(name, "mixing_", 7) == 0 || strncmp(name, "band", 4) == 0) && !isfinite(v)) {
    const int old = !r->mix;
    snprintf(buf, len, "%s",
             old ? "the file holds no series/mixing_axial (written before tumble measured it)"
             : strncmp(name, "band_", 5) == 0 && isfinite(o->bands_end)
                 ? "no band in some sample of the run's last 10 %: no wavelength"
                 : "a sample holds one species only: neither mixing nor bands are defined");
    return buf;
  }
  if (strcmp(name, "segregation_core_end") == 0 && !isfinite(v)) {
    snprintf(buf, len, "%s",
             !r->core ? "the file holds no series/segregation_core (written before tumble "
                        "measured it)"
                      : "a sample holds one species only: no core is defined");
    return buf;
  }
  if ((strcmp(name, "flow_thickness_end") == 0 || strcmp(name, "surface_velocity_end") == 0) &&
      !isfinite(v)) {
    snprintf(buf, len, "%s",
             !r->flow ? "the file holds no series/flow_thickness (written before tumble measured it)"
                      : "the whole bed flows in some sample of the run's last 10 % (no depth where "
                        "the grains turn with the drum)");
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

double tb_quantity_value(const tb_record *r, const tb_record_result *o, int q) {
  if (strcmp(tb_quantities[q].name, "msd_end_over_inf") == 0) return o->msd_end / o->msd_inf;
  double v; /* the field at its offset (memcpy: no cast between pointer types) */
  memcpy(&v, (const char *)o + tb_quantities[q].off, sizeof v);
  if (strstr(tb_quantities[q].name, "_rotations") && strncmp(tb_quantities[q].name, "t_", 2) == 0) v /= r->period;
  return v;
}


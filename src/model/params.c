/* Parameter table, INI parsing (libinih, one handler call per key) and --set overrides.
 * Errors name the file, the line, the key, the value given and what is allowed (STYLE 7). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/model/params.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef enum { T_DOUBLE, T_INT, T_I64, T_ENUM } key_type;

typedef struct key_def {
  const char *section, *key;
  key_type type;
  size_t offset;
  double def, lo, hi;   /* default and allowed closed range (numbers) */
  const char *names[4]; /* enum spellings, index = value */
  const char *unit, *help;
} key_def;

#define OFF(f) offsetof(tb_params, f)
#define E4(a, b, c, d)                                                                             \
  { a, b, c, d }
static const key_def KEYS[] = {
    {"drum", "radius", T_DOUBLE, OFF(drum_radius), 0.1, 1e-3, 10, E4(0, 0, 0, 0), "m",
     "inner radius of the cylinder"},
    {"drum", "length", T_DOUBLE, OFF(drum_length), 0.3, 1e-3, 100, E4(0, 0, 0, 0), "m",
     "distance between the end plates"},
    {"drum", "rotation_rate", T_DOUBLE, OFF(rotation_rate), 0.5, 0, 100, E4(0, 0, 0, 0), "rev/s",
     "rotation about +x"},
    {"drum", "gravity", T_DOUBLE, OFF(gravity), 9.81, 0, 1000, E4(0, 0, 0, 0), "m/s^2", "along -z"},
    {"drum", "plates", T_ENUM, OFF(plates), TB_PLATES_TURNING, 0, 1, E4("turning", "fixed", 0, 0),
     "", "end plates: turning with the drum (paper) | fixed (at rest while the cylinder turns)"},
    {"drum", "plate_mu", T_DOUBLE, OFF(plate_mu), -1, -1, 10, E4(0, 0, 0, 0), "",
     "friction coefficient of the end plates (-1: contact.mu; 0: frictionless plates)"},
    {"grains", "d_small", T_DOUBLE, OFF(d_small), 0.005, 1e-5, 1, E4(0, 0, 0, 0), "m",
     "diameter of the small species"},
    {"grains", "d_large", T_DOUBLE, OFF(d_large), 0.010, 1e-5, 1, E4(0, 0, 0, 0), "m",
     "diameter of the large species"},
    {"grains", "density", T_DOUBLE, OFF(density), 600, 1, 1e5, E4(0, 0, 0, 0), "kg/m^3",
     "density of both species"},
    {"grains", "polydispersity", T_DOUBLE, OFF(polydispersity), 0, 0, 0.2, E4(0, 0, 0, 0), "",
     "each grain's diameter uniform in d (1 +- this), its mass from its own; the grid widens by "
     "as much (0: identical grains, the paper's)"},
    {"scene", "kind", T_ENUM, OFF(scene_kind), TB_SCENE_PULSE, 0, 3,
     E4("pulse", "mono", "mixed", "mixture"), "",
     "pulse | mono | mixed | mixture (the pulse's grains mixed at random over the drum)"},
    {"scene", "species", T_ENUM, OFF(mono_species), TB_SMALL, 0, 1, E4("small", "large", 0, 0), "",
     "species of a mono scene"},
    {"scene", "fill_height", T_DOUBLE, OFF(fill_height), 0.08, 0, 100, E4(0, 0, 0, 0), "m",
     "bed height above the lowest point of the drum"},
    {"scene", "pulse_length", T_DOUBLE, OFF(pulse_length), 0.125, 0, 100, E4(0, 0, 0, 0), "m",
     "length of the central slab of small grains"},
    {"scene", "pulse_count", T_INT, OFF(pulse_count), 10300, 0, 1e8, E4(0, 0, 0, 0), "",
     "small grains in the pulse (0 = fill to fill_height)"},
    {"scene", "large_per_layer", T_INT, OFF(large_per_layer), 0, 0, 1e7, E4(0, 0, 0, 0), "",
     "large grains in each layer (beside a pulse, or of a mono scene of large grains), bottom row "
     "first, each row from the middle outwards (0 = every site below fill_height; an even count "
     "keeps the bed symmetric in y)"},
    {"scene", "small_per_layer", T_INT, OFF(small_per_layer), 0, 0, 1e7, E4(0, 0, 0, 0), "",
     "small grains in each layer of a mono scene of small grains, as large_per_layer (a pulse's "
     "small grains: pulse_count)"},
    {"scene", "small_fraction", T_DOUBLE, OFF(small_fraction), 0.5, 0, 1, E4(0, 0, 0, 0), "",
     "number fraction of small grains in a mixed scene"},
    {"scene", "fill_fraction", T_DOUBLE, OFF(fill_fraction), 0, 0, 0.95, E4(0, 0, 0, 0), "",
     "mixture: the settled bed's share of the drum's volume, from which the counts follow "
     "(0 = the pulse scene's counts)"},
    {"scene", "small_volume_fraction", T_DOUBLE, OFF(small_volume_fraction), 0.5, 0, 1,
     E4(0, 0, 0, 0), "", "mixture with fill_fraction: the small grains' share of the grain volume"},
    {"scene", "packing", T_DOUBLE, OFF(packing), 0.6, 0.3, 0.74, E4(0, 0, 0, 0), "",
     "mixture with fill_fraction: the grain volume / bed volume the bed settles to (a first run's "
     "series/packing_fraction tells)"},
    {"scene", "start", T_ENUM, OFF(start), TB_START_RANDOM, 0, 2, E4("random", "end", "core", 0),
     "", "mixture: its small grains mixed at random | at the end x = -L/2 (axially segregated) | "
     "in the core of the bed's cross-section (radially segregated)"},
    {"scene", "bed", T_ENUM, OFF(bed), TB_BED_GRID, 0, 1, E4("grid", "poured", 0, 0), "",
     "mixture: how its grains start: on the large grains' grid | poured: at random places "
     "without overlap in the drum's lower part, at scene.pour_packing, falling from rest (settle "
     "it with drum.rotation_rate = 0 and run --from it for a packed random bed)"},
    {"scene", "pour_packing", T_DOUBLE, OFF(pour_packing), 0.25, 0.05, 0.34, E4(0, 0, 0, 0), "",
     "poured bed: the grain volume / volume of the drum's lower part the grains are placed in "
     "(random sequential addition jams near 0.38)"},
    {"scene", "settle", T_DOUBLE, OFF(settle), 0, 0, 1e4, E4(0, 0, 0, 0), "s",
     "time the bed settles with the drum at rest before the run's t = 0, from which the "
     "MSD's reference positions are taken (a poured bed so settled is a packed random one; "
     "0 = none)"},
    {"scene", "jitter", T_DOUBLE, OFF(jitter), 0.0, 0, 0.2, E4(0, 0, 0, 0), "",
     "widens the grid by this fraction of a diameter and offsets each grain: another scene "
     "(other grain counts), not a realisation"},
    {"scene", "track_halfwidth", T_DOUBLE, OFF(track_halfwidth), 0.05, 0, 100, E4(0, 0, 0, 0), "m",
     "tracked grains of mono/mixed scenes: |x0| below this"},
    {"scene", "seed", T_I64, OFF(seed), 0, 0, 9.0e15, E4(0, 0, 0, 0), "",
     "realisation: 0 = the grid at rest; k >= 1 = the same grid with random velocities "
     "(scene.agitation) drawn from k"},
    {"scene", "agitation", T_DOUBLE, OFF(agitation), 0.01, 0, 1, E4(0, 0, 0, 0), "m/s",
     "rms of each velocity component of a realisation (scene.seed >= 1)"},
    {"contact", "stiffness_law", T_ENUM, OFF(stiffness_law), TB_STIFF_CORRECTED, 0, 1,
     E4("corrected", "printed", 0, 0), "", "corrected: k=k0 Reff/R0; printed: k=k0 R0/Reff"},
    {"contact", "k0", T_DOUBLE, OFF(k0), 400, 1e-6, 1e12, E4(0, 0, 0, 0), "N/m",
     "reference stiffness"},
    {"contact", "r0", T_DOUBLE, OFF(r0), 0.004, 1e-6, 10, E4(0, 0, 0, 0), "m", "reference radius"},
    {"contact", "restitution", T_DOUBLE, OFF(restitution), 0.9, 0.01, 1, E4(0, 0, 0, 0), "",
     "normal restitution (corrected law)"},
    {"contact", "gamma0", T_DOUBLE, OFF(gamma0), 0.012, 0, 1e6, E4(0, 0, 0, 0), "kg/s",
     "reference normal damping (printed law only)"},
    {"contact", "mu", T_DOUBLE, OFF(mu), 0.3, 0, 10, E4(0, 0, 0, 0), "", "friction coefficient"},
    {"contact", "gamma_t", T_DOUBLE, OFF(gamma_t), 6, 0, 1e6, E4(0, 0, 0, 0), "kg/s",
     "tangential regularisation viscosity"},
    {"contact", "tangential", T_ENUM, OFF(tangential), TB_TANG_EXPLICIT, 0, 3,
     E4("implicit", "explicit", "limited", "spring"), "",
     "dashpot: explicit (as printed) | implicit | limited; spring: tangential spring with history"},
    {"contact", "coordination", T_DOUBLE, OFF(coordination), 6, 1, 64, E4(0, 0, 0, 0), "",
     "contacts per grain the implicit/limited tangential treatments are stable for"},
    {"contact", "normal", T_ENUM, OFF(normal), TB_NORMAL_LINEAR, 0, 1, E4("linear", "hertz", 0, 0),
     "", "normal law: linear (the paper's spring-dashpot) | hertz"},
    {"contact", "youngs_modulus", T_DOUBLE, OFF(youngs), 4.4e5, 1, 1e13, E4(0, 0, 0, 0), "Pa",
     "Young's modulus of grains and walls (normal = hertz)"},
    {"contact", "poisson", T_DOUBLE, OFF(poisson), 0.25, 0, 0.5, E4(0, 0, 0, 0), "",
     "Poisson ratio of grains and walls (hertz; Mindlin's k_t)"},
    {"contact", "kt_ratio", T_DOUBLE, OFF(kt_ratio), 2.0 / 7.0, 1e-3, 10, E4(0, 0, 0, 0), "",
     "k_t / k_n of the tangential spring with normal = linear"},
    {"contact", "impact_speed", T_DOUBLE, OFF(impact_speed), 0, 0, 1e3, E4(0, 0, 0, 0), "m/s",
     "typical impact speed: the Hertz contact time and dt; 0 = the drum wall's speed"},
    {"contact", "rolling_friction", T_DOUBLE, OFF(rolling_friction), 0, 0, 1, E4(0, 0, 0, 0), "",
     "rolling resistance: a torque up to mu_r R* F_n against the relative rolling (0 = none)"},
    {"contact", "rolling_gamma", T_DOUBLE, OFF(rolling_gamma), 6, 0, 1e6, E4(0, 0, 0, 0), "kg/s",
     "the rolling torque's viscosity below its limit (rolling_friction > 0), at most "
     "m_r / (coordination dt)"},
    {"contact", "damping", T_ENUM, OFF(damping), TB_DAMP_LINEAR, 0, 1,
     E4("linear", "clamped", 0, 0), "",
     "gamma_n from e: linear (SPEC formula) | clamped (exact with F_n >= 0)"},
    {"time", "steps_per_contact", T_DOUBLE, OFF(steps_per_contact), 30, 1, 1e6, E4(0, 0, 0, 0), "",
     "dt = shortest contact time / this"},
    {"time", "dt", T_DOUBLE, OFF(dt), 0, 0, 1, E4(0, 0, 0, 0), "s",
     "time step; 0 = from steps_per_contact"},
    {"time", "min_steps_per_contact", T_DOUBLE, OFF(min_steps_per_contact), 10, 0, 1e6,
     E4(0, 0, 0, 0), "", "check and run refuse a dt with fewer steps per contact; 0 = allow any"},
    {"time", "rotations", T_DOUBLE, OFF(rotations), 10, 0, 1e7, E4(0, 0, 0, 0), "",
     "default run length in rotations"},
    {"neighbor", "skin", T_DOUBLE, OFF(skin), 0.001, 0, 1, E4(0, 0, 0, 0), "m", "Verlet skin"},
    {"neighbor", "max_neighbors", T_INT, OFF(max_neighbors), 48, 4, 4096, E4(0, 0, 0, 0), "",
     "capacity guard: neighbours per grain (half list)"},
    {"run", "sample_interval", T_DOUBLE, OFF(sample_interval), 0.1, 1e-6, 1e6, E4(0, 0, 0, 0),
     "rotations", "interval of the time series"},
    {"run", "progress_interval", T_DOUBLE, OFF(progress_interval), 10, 0.1, 1e6, E4(0, 0, 0, 0),
     "s", "wall-clock interval of plain progress lines"},
    {"run", "max_overlap", T_DOUBLE, OFF(max_overlap), 0.10, 1e-4, 1, E4(0, 0, 0, 0), "",
     "overlap / mean diameter of the pair that stops the run"},
    {"output", "analysis", T_ENUM, OFF(analysis), 1, 0, 1, E4("off", "on", 0, 0), "",
     "in-situ analysis thread (samples and snapshots): on | off"},
    {"output", "snapshot_interval", T_DOUBLE, OFF(snapshot_interval), 1, 0, 1e6, E4(0, 0, 0, 0),
     "rotations", "interval of snapshots of all grains; 0 = only the last"},
    {"output", "band_bin", T_DOUBLE, OFF(band_bin), 4, 1, 1e4, E4(0, 0, 0, 0), "d_small",
     "axial bin of the mixing index and the bands (whole slices of d_small)"},
    {"output", "checkpoint_interval", T_DOUBLE, OFF(checkpoint_interval), 10, 0, 1e6,
     E4(0, 0, 0, 0), "rotations", "interval of checkpoints; 0 = only at the end"},
    {"output", "checkpoint_wall", T_DOUBLE, OFF(checkpoint_wall), 1800, 0, 1e9, E4(0, 0, 0, 0), "s",
     "wall-clock interval of checkpoints; 0 = off"},
};
#define NKEYS ((int)(sizeof KEYS / sizeof KEYS[0]))
_Static_assert(sizeof KEYS / sizeof KEYS[0] <= 64, "tb_profile.line holds 64 keys");

static int find_key(const char *section, const char *key) {
  for (int i = 0; i < NKEYS; i++)
    if (strcmp(KEYS[i].section, section) == 0 && strcmp(KEYS[i].key, key) == 0) return i;
  return -1;
}

/* Edit distance (insertions, deletions, substitutions), for did-you-mean; capped at 32 chars. */
static int edit_distance(const char *a, const char *b) {
  int la = (int)strlen(a), lb = (int)strlen(b);
  if (la > 32) la = 32;
  if (lb > 32) lb = 32;
  int d[33][33];
  for (int i = 0; i <= la; i++)
    d[i][0] = i;
  for (int j = 0; j <= lb; j++)
    d[0][j] = j;
  for (int i = 1; i <= la; i++)
    for (int j = 1; j <= lb; j++) {
      int v = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
      if (d[i - 1][j] + 1 < v) v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      d[i][j] = v;
    }
  return d[la][lb];
}

/* The closest known "section.key" to the one given (a typo in the key or in the section), or
 * NULL when nothing is close (distance above a third of the length, at least 2); ties are all
 * named ("a or b"). */
static const char *did_you_mean(const char *section, const char *key, char *buf, size_t len) {
  int dist[64], best = 1 << 30;
  char given[256], cand[256];
  snprintf(given, sizeof given, "%s.%s", section, key);
  for (int i = 0; i < NKEYS; i++) {
    snprintf(cand, sizeof cand, "%s.%s", KEYS[i].section, KEYS[i].key);
    dist[i] = edit_distance(given, cand);
    if (strcmp(KEYS[i].key, key) == 0) dist[i] = 1; /* the right key in the wrong section */
    if (dist[i] < best) best = dist[i];
  }
  const int n = (int)strlen(given), tol = n / 3 > 2 ? n / 3 : 2;
  if (best > tol) return NULL;
  size_t o = 0;
  buf[0] = '\0';
  for (int i = 0; i < NKEYS && o < len; i++)
    if (dist[i] == best)
      o += (size_t)snprintf(buf + o, len - o, "%s%s.%s", o ? " or " : "", KEYS[i].section,
                            KEYS[i].key);
  return buf;
}

/* The shortest decimal that reads back as the same double (0.1, not 0.10000000000000001). */
static void shortest(double v, char *buf, size_t n) {
  char t[40];
  buf[0] = 0;
  for (int prec = 1; prec <= 17; prec++) { /* the shortest text of any precision that reads back */
    snprintf(t, sizeof t, "%.*g", prec, v);
    if (strtod(t, NULL) == v && (!buf[0] || strlen(t) < strlen(buf))) snprintf(buf, n, "%s", t);
  }
  if (!buf[0]) snprintf(buf, n, "%.17g", v);
}

char *tb_params_text(const tb_params *p) {
  char *t = NULL;
  size_t n = 0;
  FILE *m = open_memstream(&t, &n);
  if (!m) return NULL;
  tb_params_write(p, m);
  fclose(m);
  return t;
}

void tb_params_list(FILE *out) {
  static const char *TN[] = {"number", "integer", "integer", "enum"};
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &KEYS[i];
    char lo[32], hi[32], def[32];
    shortest(k->lo, lo, sizeof lo), shortest(k->hi, hi, sizeof hi), shortest(k->def, def, sizeof def);
    fprintf(out, "%s.%s\t%s\t%s\t%s\t", k->section, k->key, TN[k->type], lo, hi);
    if (k->type == T_ENUM) {
      for (int j = 0; j < 4 && k->names[j]; j++)
        fprintf(out, "%s%s", j ? "|" : "", k->names[j]);
    } else {
      fprintf(out, "%s", def);
    }
    fprintf(out, "\t%s\n", k->unit);
  }
}

void tb_params_table(FILE *out) {
  fprintf(out, "Every key of a profile ([section] key = value; --set section.key=value overrides "
               "it). SI units.\n");
  const char *section = "";
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &KEYS[i];
    if (strcmp(section, k->section) != 0) {
      section = k->section;
      fprintf(out, "\n[%s]\n  %-22s %-14s %-24s %-10s %s\n", section, "key", "default",
              "allowed", "unit", "what it is");
    }
    char def[64], range[96], lo[32], hi[32];
    if (k->type == T_ENUM) {
      snprintf(def, sizeof def, "%s", k->names[(int)k->def]);
      size_t o = 0;
      range[0] = 0;
      for (int j = 0; j < 4 && k->names[j]; j++)
        o += (size_t)snprintf(range + o, sizeof range - o, "%s%s", j ? " | " : "", k->names[j]);
    } else {
      shortest(k->def, def, sizeof def), shortest(k->lo, lo, sizeof lo);
      shortest(k->hi, hi, sizeof hi);
      snprintf(range, sizeof range, "%s [%s, %s]", k->type == T_DOUBLE ? "number" : "integer", lo,
               hi);
    }
    fprintf(out, "  %-22s %-14s %-24s %-10s %s\n", k->key, def, range, *k->unit ? k->unit : "-",
            k->help);
  }
}

static int section_known(const char *section) {
  for (int i = 0; i < NKEYS; i++)
    if (strcmp(KEYS[i].section, section) == 0) return 1;
  return 0;
}

static void allowed_text(const key_def *k, char *buf, size_t len) {
  if (k->type == T_ENUM) {
    size_t o = 0;
    buf[0] = '\0';
    for (int i = 0; i < 4 && k->names[i]; i++)
      o += (size_t)snprintf(buf + o, len - o, "%s%s", i ? " | " : "one of ", k->names[i]);
  } else if (k->type == T_DOUBLE) {
    snprintf(buf, len, "a number in [%g, %g]%s%s", k->lo, k->hi, *k->unit ? " " : "", k->unit);
  } else {
    snprintf(buf, len, "an integer in [%.0f, %.0f]", k->lo, k->hi);
  }
}

void tb_params_defaults(tb_profile *prof) {
  memset(prof, 0, sizeof *prof);
  char *base = (char *)&prof->p;
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &KEYS[i];
    if (k->type == T_DOUBLE)
      memcpy(base + k->offset, &k->def, sizeof(double));
    else if (k->type == T_I64)
      *(int64_t *)(base + k->offset) = (int64_t)k->def;
    else
      *(int *)(base + k->offset) = (int)k->def;
  }
}

/* Parse one value; where: "FILE:LINE" or "--set". Returns 0 on success. */
static int assign(tb_profile *prof, const char *where, int line, const char *section,
                  const char *key, const char *value, tb_err *err) {
  int idx = find_key(section, key);
  if (idx < 0) {
    char sug[256];
    const char *dym = did_you_mean(section, key, sug, sizeof sug);
    if (dym)
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: unknown key '%s' in section [%s] (= '%s'); did you mean %s?", where, key,
                 section, value, dym);
    else if (!section_known(section))
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: unknown section [%s] (key '%s'); known sections: drum, "
                 "grains, scene, contact, time, neighbor, run, output",
                 where, section, key);
    else {
      char known[512];
      size_t o = 0;
      known[0] = '\0';
      for (int i = 0; i < NKEYS && o < sizeof known; i++)
        if (strcmp(KEYS[i].section, section) == 0)
          o += (size_t)snprintf(known + o, sizeof known - o, "%s%s", o ? ", " : "", KEYS[i].key);
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: unknown key '%s' (= '%s') in section [%s]; known keys: %s", where, key, value,
                 section, known);
    }
    return -1;
  }
  const key_def *k = &KEYS[idx];
  if (line > 0 && prof->line[idx] > 0) {
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: %s.%s given twice (first on line %d); a profile sets each key once", where,
               section, key, prof->line[idx]);
    return -1;
  }
  char allowed[160];
  allowed_text(k, allowed, sizeof allowed);
  char *base = (char *)&prof->p;
  if (k->type == T_ENUM) {
    for (int i = 0; i < 4 && k->names[i]; i++)
      if (strcasecmp(value, k->names[i]) == 0) {
        *(int *)(base + k->offset) = i;
        prof->line[idx] = line;
        return 0;
      }
    tb_err_add(err, TB_EXIT_INPUT, "%s: %s.%s = '%s': not allowed; expected %s", where, section,
               key, value, allowed);
    return -1;
  }
  char *end = NULL;
  errno = 0;
  double v = strtod(value, &end);
  if (end == value || *end != '\0' || errno == ERANGE || !isfinite(v)) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: %s.%s = '%s': not a number; expected %s", where, section,
               key, value, allowed);
    return -1;
  }
  if ((k->type == T_INT || k->type == T_I64) && v != floor(v)) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: %s.%s = '%s': not an integer; expected %s", where, section,
               key, value, allowed);
    return -1;
  }
  if (v < k->lo || v > k->hi) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: %s.%s = %s: out of range; expected %s", where, section, key,
               value, allowed);
    return -1;
  }
  if (k->type == T_DOUBLE)
    memcpy(base + k->offset, &v, sizeof v);
  else if (k->type == T_I64)
    *(int64_t *)(base + k->offset) = (int64_t)v;
  else
    *(int *)(base + k->offset) = (int)v;
  prof->line[idx] = line;
  return 0;
}

typedef struct reader_ctx {
  FILE *f;
  int line;
  tb_profile *prof;
  tb_err *err;
} reader_ctx;

/* inih calls the reader once per line, then the handler for that line: counting here gives the
 * line number of every key (Debian's libinih is built without INI_HANDLER_LINENO). */
/* One line for libinih, which reads at most num - 1 characters of a line and would take the rest
 * of a longer one for a line of its own (a key set twice, or a syntax error, on the wrong line
 * number). The rest of a long line is dropped where it lies in an inline comment (" ;", as
 * tb_params_write's and tumble check's long help texts), else the line is refused. */
static char *count_lines(char *str, int num, void *stream) {
  reader_ctx *c = stream;
  char *s = fgets(str, num, c->f);
  if (!s) return s;
  c->line++;
  const size_t len = strlen(s);
  if (len > 0 && s[len - 1] != '\n' && !feof(c->f)) {
    int ch;
    while ((ch = fgetc(c->f)) != EOF && ch != '\n') {
    }
    if (!strstr(s, " ;") && !strstr(s, "\t;") && s[strspn(s, " \t")] != ';' &&
        s[strspn(s, " \t")] != '#')
      tb_err_add(c->err, TB_EXIT_INPUT,
                 "%s:%d: line longer than %d characters before any comment: shorten it",
                 c->prof->path, c->line, num - 1);
  }
  return s;
}

static int on_key(void *user, const char *section, const char *name, const char *value) {
  reader_ctx *c = user;
  char where[600];
  snprintf(where, sizeof where, "%s:%d", c->prof->path, c->line);
  if (!value) {
    tb_err_add(c->err, TB_EXIT_INPUT, "%s: key '%s' has no value", where, name);
    return 1;
  }
  assign(c->prof, where, c->line, section, name, value, c->err);
  return 1; /* keep going: collect every problem */
}

int tb_params_read_stream(tb_profile *prof, FILE *f, const char *name, tb_err *err) {
  snprintf(prof->path, sizeof prof->path, "%s", name);
  reader_ctx c = {f, 0, prof, err};
  int before = err->count;
  int rc = ini_parse_stream(count_lines, &c, on_key, &c);
  if (rc > 0 && err->count == before)
    tb_err_add(err, TB_EXIT_INPUT, "%s:%d: syntax error (expected [section] or key = value)", name,
               rc);
  return err->count > before ? -1 : 0;
}

int tb_params_read_file(tb_profile *prof, const char *path, tb_err *err) {
  snprintf(prof->path, sizeof prof->path, "%s", path);
  FILE *f = fopen(path, "r");
  if (!f) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: cannot open profile: %s", path, strerror(errno));
    return -1;
  }
  const int rc = tb_params_read_stream(prof, f, path, err);
  fclose(f);
  return rc;
}

int tb_params_set(tb_profile *prof, const char *assignment, tb_err *err) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", assignment);
  char *eq = strchr(buf, '=');
  char *dot = strchr(buf, '.');
  if (!eq || !dot || dot > eq) {
    tb_err_add(err, TB_EXIT_INPUT, "--set '%s': expected section.key=value", assignment);
    return -1;
  }
  *eq = '\0';
  *dot = '\0';
  char where[600];
  snprintf(where, sizeof where, "--set %s", assignment);
  return assign(prof, where, -1, buf, dot + 1, eq + 1, err);
}

const char *tb_params_origin(const tb_profile *prof, const char *section, const char *key,
                             char *buf, size_t len) {
  int idx = find_key(section, key);
  int line = idx >= 0 ? prof->line[idx] : 0;
  if (line > 0)
    snprintf(buf, len, "%s:%d", prof->path, line);
  else if (line < 0)
    snprintf(buf, len, "--set");
  else
    snprintf(buf, len, "%s (default)", prof->path[0] ? prof->path : "profile");
  return buf;
}

int tb_params_validate(const tb_profile *prof, tb_err *err) {
  const tb_params *p = &prof->p;
  char o1[600], o2[600];
  int before = err->count;
  if (p->scene_kind == TB_SCENE_MIXTURE && p->polydispersity > 0)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: grains.polydispersity = %g with scene.kind = mixture: its blocks of small "
               "grains are built for identical grains only; use a pulse or mono scene",
               tb_params_origin(prof, "grains", "polydispersity", o1, sizeof o1),
               p->polydispersity);
  if (p->bed == TB_BED_POURED &&
      (p->scene_kind != TB_SCENE_MIXTURE || p->start != TB_START_RANDOM || p->jitter > 0))
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: scene.bed = poured is built for scene.kind = mixture with scene.start = "
               "random and no scene.jitter (a poured bed of one species: "
               "small_volume_fraction = 0 or 1)",
               tb_params_origin(prof, "scene", "bed", o1, sizeof o1));
  if (p->d_large < p->d_small)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: grains.d_large = %g is smaller than grains.d_small = %g; allowed: d_large >= "
               "d_small",
               tb_params_origin(prof, "grains", "d_large", o1, sizeof o1), p->d_large, p->d_small);
  double dmax = p->scene_kind == TB_SCENE_MONO
                    ? (p->mono_species == TB_SMALL ? p->d_small : p->d_large)
                    : p->d_large;
  if (dmax > p->drum_radius)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: a grain of diameter %g m does not fit a drum of radius %g m",
               tb_params_origin(prof, "drum", "radius", o1, sizeof o1), dmax, p->drum_radius);
  if (dmax > p->drum_length)
    tb_err_add(err, TB_EXIT_INPUT, "%s: drum.length = %g m is shorter than a grain (%g m)",
               tb_params_origin(prof, "drum", "length", o1, sizeof o1), p->drum_length, dmax);
  if (p->fill_height > 2 * p->drum_radius)
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: scene.fill_height = %g m is beyond the drum; allowed: (0, %g] (the diameter)",
               tb_params_origin(prof, "scene", "fill_height", o1, sizeof o1), p->fill_height,
               2 * p->drum_radius);
  if (p->fill_height < dmax)
    tb_err_add(
        err, TB_EXIT_INPUT,
        "%s: scene.fill_height = %g m holds no row of grains; allowed: at least one diameter "
        "(%g m)",
        tb_params_origin(prof, "scene", "fill_height", o1, sizeof o1), p->fill_height, dmax);
  if (p->stiffness_law == TB_STIFF_CORRECTED && p->damping == TB_DAMP_CLAMPED &&
      p->restitution < exp(-2.0))
    tb_err_add(
        err, TB_EXIT_INPUT,
        "%s: contact.restitution = %g cannot be reached with contact.damping = clamped "
        "(a spring-dashpot that never attracts rebounds with e >= exp(-2) = 0.1353); allowed: "
        "[0.1354, 1]",
        tb_params_origin(prof, "contact", "restitution", o1, sizeof o1), p->restitution);
  if (p->scene_kind == TB_SCENE_PULSE) {
    if (p->pulse_length < p->d_small || p->pulse_length > p->drum_length)
      tb_err_add(err, TB_EXIT_INPUT,
                 "%s: scene.pulse_length = %g m; allowed: [%g, %g] m (one small diameter to the "
                 "drum length, %s)",
                 tb_params_origin(prof, "scene", "pulse_length", o1, sizeof o1), p->pulse_length,
                 p->d_small, p->drum_length,
                 tb_params_origin(prof, "drum", "length", o2, sizeof o2));
  }
  return err->count > before ? -1 : 0;
}

/* A key's value as text: numbers in full (%.17g) or, short, in the shortest decimal that reads
 * back the same. */
static void key_value(const key_def *k, const char *base, int short_form, char *val, size_t n) {
  if (k->type == T_DOUBLE) {
    double v;
    memcpy(&v, base + k->offset, sizeof v);
    if (short_form)
      shortest(v, val, n);
    else
      snprintf(val, n, "%.17g", v);
  } else if (k->type == T_I64)
    snprintf(val, n, "%lld", (long long)*(const int64_t *)(base + k->offset));
  else if (k->type == T_INT)
    snprintf(val, n, "%d", *(const int *)(base + k->offset));
  else
    snprintf(val, n, "%s", k->names[*(const int *)(base + k->offset)]);
}

/* Words of text as '# ' comment lines of at most width characters. */
static void comment_wrapped(FILE *out, const char *text, int width) {
  const char *t = text;
  while (*t) {
    int len = (int)strlen(t), cut = len;
    if (len > width - 2) {
      cut = width - 2;
      while (cut > 0 && t[cut] != ' ') cut--;
      if (cut == 0) cut = width - 2;
    }
    fprintf(out, "# %.*s\n", cut, t);
    t += cut;
    while (*t == ' ') t++;
  }
}

void tb_params_write_commented(const tb_params *p, FILE *out) {
  const char *base = (const char *)p;
  const char *sect = "";
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &KEYS[i];
    if (strcmp(sect, k->section) != 0) {
      fprintf(out, "%s[%s]\n", *sect ? "\n" : "", k->section);
      sect = k->section;
    }
    char val[64], help[1200];
    key_value(k, base, 1, val, sizeof val);
    snprintf(help, sizeof help, "%s%s%s", k->help, *k->unit ? " [" : "", *k->unit ? k->unit : "");
    if (*k->unit) strncat(help, "]", sizeof help - strlen(help) - 1);
    comment_wrapped(out, help, 96);
    fprintf(out, "%s = %s\n", k->key, val);
  }
}

void tb_params_write(const tb_params *p, FILE *out) {
  const char *base = (const char *)p;
  const char *sect = "";
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &KEYS[i];
    if (strcmp(sect, k->section) != 0) fprintf(out, "[%s]\n", sect = k->section);
    char val[64];
    key_value(k, base, 0, val, sizeof val);
    int pad = 24 - (int)strlen(k->key) - (int)strlen(val);
    fprintf(out, "%s = %s%*s; %s%s%s\n", k->key, val, pad < 1 ? 1 : pad, "", k->unit,
            *k->unit ? ", " : "", k->help);
  }
}

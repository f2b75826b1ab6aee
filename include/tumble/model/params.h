/* Run parameters: one flat struct filled from an INI profile (libinih) and --set overrides.
 * Every key is declared once in a table (params.c) with its type, unit, range and help text, so
 * that parsing, validation, `tumble check` and the output files all read the same description. */
#ifndef TUMBLE_PARAMS_H
#define TUMBLE_PARAMS_H

#include <stdint.h>
#include <stdio.h>

#include "tumble/sys/error.h"

/* pulse: the paper's; mono: one species; mixed: each site of the large grid small with
 * probability small_fraction; mixture: the pulse scene's grains (the same counts; or, with
 * fill_fraction, the counts that fill that share of the drum at small_volume_fraction and the
 * assumed packing) in a uniform random mixture over the whole drum (issue 18: does the model band
 * from scratch?) */
/* where a mixture's small grains start: mixed at random, at the end x = -L/2 (an axially
 * segregated bed), or in the core of each cross-section (a radially segregated one) */
typedef enum { TB_START_RANDOM = 0, TB_START_END = 1, TB_START_CORE = 2 } tb_mixture_start;
/* how a mixture's grains start: on the large grains' grid, or poured (random places without
 * overlap in the drum's lower part, falling from rest) */
typedef enum { TB_BED_GRID = 0, TB_BED_POURED = 1 } tb_bed_kind;
typedef enum {
  TB_SCENE_PULSE = 0,
  TB_SCENE_MONO = 1,
  TB_SCENE_MIXED = 2,
  TB_SCENE_MIXTURE = 3
} tb_scene_kind;
typedef enum { TB_STIFF_CORRECTED = 0, TB_STIFF_PRINTED = 1 } tb_stiffness_law;
/* The tangential law: the paper's viscous friction (a dashpot capped at mu F_n) under one of three
 * treatments of its stiff viscosity, or a tangential spring with per-contact history (Cundall &
 * Strack; Mindlin's stiffness with the Hertz normal law). */
typedef enum {
  TB_TANG_IMPLICIT = 0,
  TB_TANG_EXPLICIT = 1,
  TB_TANG_LIMITED = 2,
  TB_TANG_SPRING = 3
} tb_tangential_mode;
/* The normal law: the paper's linear spring-dashpot or Hertz's with damping that keeps e. */
typedef enum { TB_NORMAL_LINEAR = 0, TB_NORMAL_HERTZ = 1 } tb_normal_law;
typedef enum { TB_DAMP_LINEAR = 0, TB_DAMP_CLAMPED = 1 } tb_damping_rule;
typedef enum { TB_SMALL = 0, TB_LARGE = 1, TB_NSPECIES = 2 } tb_species;
/* The end plates: turning with the drum (the paper's) or at rest while the cylinder turns. */
typedef enum { TB_PLATES_TURNING = 0, TB_PLATES_FIXED = 1 } tb_plates_mode;

typedef struct tb_params {
  /* [drum] */
  double drum_radius;   /* m, inner radius of the cylinder */
  double drum_length;   /* m, distance between the end plates (at x = +-L/2) */
  double rotation_rate; /* rev/s, about +x */
  double gravity;       /* m/s^2, along -z */
  int plates;           /* tb_plates_mode */
  double plate_mu;      /* friction coefficient of the end plates; < 0: contact.mu */
  /* [grains] */
  double d_small; /* m */
  double d_large; /* m */
  double density; /* kg/m^3, both species */
  double polydispersity; /* fraction: diameters uniform in d (1 +- it) per species; 0: identical */
  /* [scene] */
  int scene_kind;        /* tb_scene_kind */
  int mono_species;      /* tb_species, for scene = mono */
  double fill_height;    /* m, bed height above the lowest point of the drum */
  double pulse_length;   /* m, slab |x| < pulse_length/2 holds the small grains (pulse) */
  int pulse_count;       /* number of small grains in the pulse; 0 = fill the slab to fill_height */
  int large_per_layer;   /* large grains per layer (beside a pulse, mono large); 0 = every site */
  int small_per_layer;   /* small grains per layer of a mono scene of small grains; 0 = every site */
  double small_fraction; /* number fraction of small grains (scene = mixed) */
  double fill_fraction;  /* mixture: the settled bed's share of the drum's volume (0: the pulse
                          * scene's counts) */
  double small_volume_fraction; /* mixture with fill_fraction: small grains' share of the grain
                                 * volume */
  double packing;        /* mixture with fill_fraction: the packing the bed is assumed to settle to */
  int start;             /* tb_mixture_start: where a mixture's small grains start */
  int bed;               /* tb_bed_kind: a mixture on the grid or poured */
  double pour_packing;   /* poured bed: grain volume / volume of the region it is placed in */
  double settle;         /* s the bed settles with the drum at rest before t = 0 (0: none) */
  double jitter;         /* fraction of a diameter, random offset of the initial grid */
  double track_halfwidth; /* m, tracked set of a mono/mixed scene: |x0| < this */
  int64_t seed;           /* realisation (0: the grid at rest), jitter and mixing */
  double agitation;       /* m/s, rms velocity component of a realisation (seed >= 1) */
  /* [contact] */
  int stiffness_law;   /* tb_stiffness_law */
  double k0;           /* N/m, reference stiffness */
  double r0;           /* m, reference radius */
  double restitution;  /* normal restitution e (corrected law) */
  double gamma0;       /* kg/s, reference normal damping (printed law only) */
  double mu;           /* Coulomb friction coefficient */
  double gamma_t;      /* kg/s, tangential regularisation viscosity */
  int tangential;      /* tb_tangential_mode */
  int damping;         /* tb_damping_rule: how gamma_n follows from the restitution */
  double coordination; /* contacts per grain that the stable tangential treatments allow for */
  int normal;          /* tb_normal_law */
  double youngs;       /* Pa, Young's modulus of grains and walls (Hertz) */
  double poisson;      /* Poisson ratio of grains and walls (Hertz, Mindlin) */
  double kt_ratio;     /* k_t / k_n of the tangential spring with the linear normal law */
  double impact_speed; /* m/s, typical impact speed for the Hertz contact time; 0 = drum wall */
  double rolling_friction; /* mu_r: rolling resistance torque up to mu_r R* F_n; 0 = none */
  double rolling_gamma;    /* kg/s, the rolling torque's viscosity below its limit */
  /* [time] */
  double steps_per_contact;     /* dt = shortest contact time / this */
  double dt;                    /* s; > 0 overrides steps_per_contact */
  double min_steps_per_contact; /* check and run refuse fewer steps per contact; 0 = allow any */
  double rotations;             /* default run length in drum rotations */
  /* [neighbor] */
  double skin;       /* m, Verlet skin */
  int max_neighbors; /* per grain (half list), a capacity guard */
  /* [run] */
  double sample_interval;   /* rotations between samples of the time series */
  double progress_interval; /* s (wall clock) between plain progress lines */
  double max_overlap;       /* overlap / mean diameter of the pair that stops the run */
  /* [output] */
  int analysis;               /* 1: in-situ analysis thread on; 0: off (no samples, no snapshots) */
  double snapshot_interval;   /* rotations between snapshots of all grains; 0 = only the last */
  double band_bin;            /* d_S: the axial bins of the mixing index and the bands */
  double checkpoint_interval; /* rotations between checkpoints; 0 = only at the end */
  double checkpoint_wall;     /* s (wall clock) between checkpoints; 0 = off */
} tb_params;

/* Where each key's value came from, for messages that name the line. */
typedef struct tb_profile {
  tb_params p;
  char path[512];
  int line[64]; /* per key index: > 0 line in the file, 0 default, -1 from --set */
} tb_profile;

/* Fill with the defaults of the table. */
void tb_params_defaults(tb_profile *prof);
/* Read an INI file over the defaults; collects every problem into err (code TB_EXIT_INPUT). */
int tb_params_read_file(tb_profile *prof, const char *path, tb_err *err);
/* The same from an open stream; name stands for the file in messages (the fuzz target reads a
 * memory buffer through fmemopen). */
int tb_params_read_stream(tb_profile *prof, FILE *f, const char *name, tb_err *err);
/* Apply one "section.key=value" override. */
int tb_params_set(tb_profile *prof, const char *assignment, tb_err *err);
/* Cross-key checks (fill beyond the drum, pulse longer than the drum, ...). */
int tb_params_validate(const tb_profile *prof, tb_err *err);
/* Print every key as "section.key = value  # unit" (the fully resolved profile). */
void tb_params_write(const tb_params *p, FILE *out);
/* Every key for people to edit (tumble init): by section, each key's meaning and unit as comment
 * lines above it, its value in the shortest decimal that reads back the same. */
void tb_params_write_commented(const tb_params *p, FILE *out);
/* tb_params_write into a malloc'd string (NULL if out of memory). */
char *tb_params_text(const tb_params *p);
/* The parameter table, one key per line: section.key, type (number | integer | enum), lowest and
 * highest allowed value, default (or the enum's names separated by |), unit; tab-separated
 * (tumble check --keys; the table-driven bad-input test). */
void tb_params_list(FILE *out);
/* The same keys as a table for people: by section, a header, the default, the allowed values or
 * range, the unit and what each key is (tumble check --keys). */
void tb_params_table(FILE *out);
/* Print where a key was set, for cross-key messages: "FILE:LINE" or "--set" or "default". */
const char *tb_params_origin(const tb_profile *prof, const char *section, const char *key,
                             char *buf, size_t len);

#endif

/* The quantities `tumble analyze` pools over a scene's realisations, and the rules that say when
 * one measures what it says (issue 32: the science of the report, out of the command-line layer):
 * each quantity's name, its place in tb_record_result, its within-run standard error's place (or
 * none), unit and meaning; tb_quantity_not_measurable gives, for one run, why a value is "not
 * measurable yet" (a fit at its search's bound, a window too short, a variance that barely grows,
 * a window past the onset of confinement, a collapse not yet self-similar, a run short of its
 * steady state, ...) or NULL; and the rule that groups records into scenes (realisations of one
 * scene share its model, kind, tracked species, drum and pulse lengths). */
#ifndef TUMBLE_ANALYSIS_QUANTITIES_H
#define TUMBLE_ANALYSIS_QUANTITIES_H

#include <stddef.h>

#include "tumble/analysis/record.h"

typedef struct tb_quantity {
  const char *name;
  size_t off; /* offsetof(tb_record_result, the value) */
  long se;    /* offsetof its within-run standard error, -1 if it has none */
  const char *unit, *what;
} tb_quantity;

extern const tb_quantity tb_quantities[];
extern const int tb_nquantities;

/* Quantity q of run r (the field at its offset; t_*_rotations in rotations; msd_end_over_inf the
 * ratio of two fields). */
double tb_quantity_value(const tb_record *r, const tb_record_result *o, int q);
/* NULL where quantity q of run r measures what it says; otherwise why not (into buf). */
const char *tb_quantity_not_measurable(const tb_record *r, const tb_record_result *o, int q,
                                       char *buf, size_t len);
/* 1 if a and b are realisations of one scene (model, kind, tracked species, drum and pulse
 * lengths). */
int tb_record_same_scene(const tb_record *a, const tb_record *b);

#endif

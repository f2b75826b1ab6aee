/* The derived table of a profile (grain counts, per-pair k, gamma, restitution, contact time, dt,
 * memory) and every stability warning, as printed by `tumble check` and `tumble run`. */
#ifndef TUMBLE_REPORT_H
#define TUMBLE_REPORT_H

#include <stdio.h>

#include "tumble/contact/laws.h"
#include "tumble/sys/error.h"
#include "tumble/model/params.h"

/* Returns the number of warnings printed. */
int tb_derived_print(const tb_params *p, const tb_contact_model *m, const size_t count[TB_NSPECIES],
                    FILE *out);
double tb_derived_bytes_per_grain(void);
/* The start's fall onto the bed it settles into against run.max_overlap (a warning when the
 * estimated peak overlap passes 0.7 of the guard); ztop: the highest grain centre of the scene as
 * built (tb_scene_top), NAN for a bed from a file. Returns the number of warnings printed. */
int tb_derived_warn_fall(const tb_params *p, const tb_contact_model *m,
                         const size_t count[TB_NSPECIES], double ztop, FILE *out);
/* Refuse (exit 2) a dt with fewer steps per contact, for the shortest contact the scene holds,
 * than time.min_steps_per_contact, naming the factor and the largest safe dt. */
int tb_derived_check_dt(const tb_params *p, const tb_contact_model *m, tb_err *err);

#endif

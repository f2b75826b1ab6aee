/* tumble check: validate a profile and print the derived table and every warning. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/model/params.h"
#include "tumble/run/derived.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"

int tb_cmd_check(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  cli c;
  tb_profile prof;
  if (argc == 3 && strcmp(argv[2], "--keys") == 0) { /* the parameter table, for people */
    tb_params_table(stdout);
    return 0;
  }
  if (argc == 4 && strcmp(argv[2], "--keys") == 0 && strcmp(argv[3], "--tsv") == 0) {
    tb_params_list(stdout); /* for scripts: key, type, low, high, default, unit (tab-separated) */
    return 0;
  }
  if (tb_cli_parse(argc, argv, 0, &c, &err) || tb_cli_load_profile(&c, &prof, &err))
    return tb_cli_fail(&err, "check");
  size_t count[TB_NSPECIES];
  if (tb_scene_count(&prof.p, count, &err)) return tb_cli_fail(&err, "check");
  if (count[0] + count[1] == 0) {
    tb_err_add(&err, TB_EXIT_INPUT, "the scene holds no grain");
    return tb_cli_fail(&err, "check");
  }
  tb_contact_model m;
  const int present[TB_NSPECIES] = {count[0] > 0, count[1] > 0};
  tb_contact_model_init(&m, &prof.p, present);
  if (tb_derived_check_dt(&prof.p, &m, &err)) return tb_cli_fail(&err, "check");
  printf("profile: %s\n", c.profile);
  int w = tb_derived_print(&prof.p, &m, count, stdout);
  w += tb_derived_warn_fall(&prof.p, &m, count, tb_scene_top(&prof.p), stdout);
  printf("check:   can run (%d warning%s)\n", w, w == 1 ? "" : "s");
  return 0;
}

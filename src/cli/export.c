/* tumble export: any bed (a profile's initial grid, a checkpoint or state, a snapshot of an output
 * file, a LAMMPS data file) to a LAMMPS data file with the contact model beside it (FILE.vars), for
 * running the same bed in a peer code (bench/lammps_accuracy.sh). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "tumble/io/bed.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"

static int is_ini(const char *path) {
  const size_t n = strlen(path);
  return n > 4 && strcmp(path + n - 4, ".ini") == 0;
}

int tb_cmd_export(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  for (int i = 2; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      printf(
          "usage: tumble export SOURCE -o FILE.data [--snapshot K] [--set section.key=value]...\n"
          "  SOURCE: a profile (.ini: its initial bed), a checkpoint or state file, an output\n"
          "  file (.h5: snapshot K of /snapshots, default the last) or a LAMMPS data file.\n"
          "  Writes FILE.data (LAMMPS atom_style sphere) and FILE.data.vars (the contact model\n"
          "  as LAMMPS variables, for bench/in.drum.lmp). --set applies to the profile.\n");
      return 0;
    }
  cli c;
  if (tb_cli_parse(argc, argv, 1, &c, &err)) return tb_cli_fail(&err, "export");
  if (!c.profile || !c.out) {
    tb_err_add(&err, TB_EXIT_INPUT,
               "usage: tumble export SOURCE -o FILE.data [--snapshot K] (see --help)");
    return tb_cli_fail(&err, "export");
  }
  tb_profile prof;
  tb_bed bed;
  memset(&bed, 0, sizeof bed);
  tb_sim *s = malloc(sizeof *s);
  if (!s) return fprintf(stderr, "tumble export: out of memory\n"), TB_EXIT_INPUT;
  int rc = 0;
  if (is_ini(c.profile)) { /* the profile's initial bed */
    if (tb_cli_load_profile(&c, &prof, &err) || tb_sim_init(s, &prof.p, &err) ||
        tb_bed_from_sim(&bed, s, &err))
      rc = -1;
  } else {
    /* the model comes from the file's own profile (state, output) or, for a LAMMPS file, from
     * a profile given with --set only over the defaults */
    tb_err perr;
    tb_err_clear(&perr);
    tb_cli_watchdog(TB_CLI_READ_LIMIT_S, c.profile);
    if (tb_bed_read(&bed, c.profile, c.snapshot, &err)) {
      rc = -1;
    } else {
      if (strcmp(bed.kind, "lammps") == 0 || tb_bed_read_profile(c.profile, &prof, &perr))
        tb_params_defaults(&prof);
      tb_cli_watchdog(0, NULL);
      for (int i = 0; i < c.nsets; i++)
        tb_params_set(&prof, c.sets[i], &err);
      if (err.count == 0) tb_params_validate(&prof, &err);
      if (err.count || tb_sim_init_bed(s, &prof.p, &bed, &err)) rc = -1;
    }
  }
  if (rc == 0 && tb_bed_write_lammps(&bed, s, c.out, &err)) rc = -1;
  if (rc == 0)
    fprintf(stderr, "tumble export: %zu grains (t = %.6g s, source: %s) -> %s and %s.vars\n", bed.n,
            bed.time, bed.kind, c.out, c.out);
  tb_bed_free(&bed);
  if (rc) {
    free(s);
    return tb_cli_fail(&err, "export");
  }
  tb_sim_free(s);
  free(s);
  return 0;
}

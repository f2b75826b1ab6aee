/* tumble init: a commented profile for a new study, every key with its value, unit and meaning
 * (the defaults: the paper's L = 60 d_S drum; or another profile's values, with --set on top),
 * checked before it is written, never over an existing file without --force. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

int tb_cmd_init(int argc, char **argv) {
  tb_err err;
  tb_err_clear(&err);
  cli c;
  memset(&c, 0, sizeof c);
  const char *path = NULL;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--force") == 0) {
      c.force = 1;
    } else if ((strcmp(a, "--from") == 0 || strcmp(a, "--set") == 0) && i + 1 < argc) {
      if (a[2] == 'f')
        c.profile = argv[++i];
      else if (c.nsets < (int)(sizeof c.sets / sizeof c.sets[0]))
        c.sets[c.nsets++] = argv[++i];
      else
        tb_err_add(&err, TB_EXIT_INPUT, "too many --set (at most 64)");
    } else if (a[0] == '-') {
      tb_err_add(&err, TB_EXIT_INPUT, "unknown option '%s' (tumble init --help)", a);
    } else if (!path) {
      path = a;
    } else {
      tb_err_add(&err, TB_EXIT_INPUT, "one profile to write, not '%s' too", a);
    }
  }
  if (!path && !err.count) tb_err_add(&err, TB_EXIT_INPUT, "no profile to write (tumble init NEW.ini)");
  if (err.count) return tb_cli_fail(&err, "init");
  struct stat st;
  if (!c.force && stat(path, &st) == 0) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s exists: not overwritten (--force to replace it)", path);
    return tb_cli_fail(&err, "init");
  }
  tb_profile prof;
  if (tb_cli_load_profile(&c, &prof, &err)) return tb_cli_fail(&err, "init");
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    tb_err_add(&err, TB_EXIT_INPUT, "%s: cannot write it (does the folder exist?)", path);
    return tb_cli_fail(&err, "init");
  }
  fprintf(f,
          "# A tumble profile for a new drum study, written by `tumble init`%s%s.\n"
          "# Every key is here, what it means and its unit [in brackets] above its value; delete\n"
          "# the keys you keep at their defaults if you like. Ranges and defaults:\n"
          "# `tumble check --keys`. The drum: [drum] (radius, length, rotation rate, plates);\n"
          "# the grains: [grains] and [scene] (kind = pulse | mono | mixed | mixture, the fill,\n"
          "# the pulse, realisations by seed); the contact law: [contact]; the step: [time].\n"
          "# Then: tumble check THIS.ini   (the derived table and every warning, nothing run)\n"
          "#       tumble run THIS.ini -o out.h5 --rotations 10   (and tumble analyze out.h5)\n",
          c.profile ? " from " : "", c.profile ? c.profile : "");
  tb_params_write_commented(&prof.p, f);
  if (fclose(f) != 0 || rename(tmp, path) != 0) {
    remove(tmp);
    tb_err_add(&err, TB_EXIT_INPUT, "%s: writing it failed", path);
    return tb_cli_fail(&err, "init");
  }
  printf("wrote %s (%s%s%s, %d --set); next: tumble check %s\n", path,
         c.profile ? "the values of " : "the defaults", c.profile ? c.profile : "", "", c.nsets,
         path);
  return 0;
}

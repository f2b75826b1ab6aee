/* The output's schema (io/schema.h), and the seam it opens: a new in-situ measurement is a member
 * of a record struct, a row of its table and its computation, with nothing else to edit.
 *  1. the shipped table (tb_sample_schema) is well formed, and tb_schema_check refuses a table with
 *     a duplicate name, a width of 4, a per-slice field of width 2, or no unit, naming the field;
 *  2. the smallest new measurement: a record that extends tb_sample with "spin" (the mean |omega|
 *     of each species, computed here from the snapshot), its schema the shipped rows plus one.
 *     On the demo bed, 4 samples written through the unchanged writer: /series/spin holds the
 *     values computed (exactly), with its unit and description; the shipped fields beside it hold
 *     what the sample measured (step, msd, the small grains' profile); reopened for a restart at
 *     3 samples (tb_output_open_append), every field, spin too, is cut to 3 rows and grows by the
 *     next sample (steps 0, 150, 300, then 600); an output seeded from it (tb_output_seed) holds its
 *     rows;
 *  3. docs/output.md names every field of the shipped schema (the source folder: argv[1], else the
 *     build's TUMBLE_SOURCE_DIR). */
#define _POSIX_C_SOURCE 200809L
#include <hdf5.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "beds.h"
#include "check.h"
#include "tumble/analysis/sample.h"
#include "tumble/analysis/snapring.h"
#include "tumble/io/h5.h"
#include "tumble/io/output.h"
#include "tumble/io/schema.h"

/* the new measurement: the shipped sample and one field more */
typedef struct spin_sample {
  tb_sample base; /* first: the shipped rows' offsets hold */
  double spin[2]; /* rad/s, mean |omega| of small and large grains */
} spin_sample;

static void measure_spin(const tb_sampler *a, spin_sample *q) {
  double sum[2] = {0, 0};
  long cnt[2] = {0, 0};
  for (size_t i = 0; i < a->n; i++) {
    const int s = a->species[i] ? 1 : 0;
    sum[s] += sqrt(a->wx[i] * a->wx[i] + a->wy[i] * a->wy[i] + a->wz[i] * a->wz[i]);
    cnt[s]++;
  }
  for (int s = 0; s < 2; s++)
    q->spin[s] = cnt[s] ? sum[s] / (double)cnt[s] : 0;
}

static int check_table(void) {
  char why[200] = "";
  CHECK(tb_schema_check(&tb_sample_schema, why, sizeof why) == 0, "shipped schema: %s", why);
  CHECK(tb_sample_schema.n == 37, "%d fields, 30 series and 7 profiles expected",
        tb_sample_schema.n);
  const tb_field bad[][2] = {
      {{"a", TB_FIELD_F64, 1, 0, "m", "x"}, {"a", TB_FIELD_F64, 1, 8, "m", "y"}},
      {{"a", TB_FIELD_F64, 33, 0, "m", "x"}, {"b", TB_FIELD_F64, 1, 8, "m", "y"}},
      {{"a", TB_FIELD_F64, 1, 0, "m", "x"}, {"b", TB_FIELD_SLICES_I32, 2, 8, "m", "y"}},
      {{"a", TB_FIELD_F64, 1, 0, "m", "x"}, {"b", TB_FIELD_LONG, 1, 8, "", "y"}},
  };
  const char *names[] = {"a", "a", "b", "b"};
  for (int k = 0; k < 4; k++) {
    const tb_schema s = {bad[k], 2};
    why[0] = 0;
    CHECK(tb_schema_check(&s, why, sizeof why) != 0, "bad table %d passed", k);
    char want[16];
    snprintf(want, sizeof want, "field %s", names[k]);
    CHECK(strstr(why, want) != NULL, "bad table %d: '%s' does not name %s", k, why, names[k]);
  }
  const tb_field *f = tb_schema_find(&tb_sample_schema, "shadow");
  char path[64] = "";
  if (f) tb_field_path(f, path, sizeof path);
  CHECK(f && strcmp(path, "profiles/shadow") == 0, "shadow's path: %s", path);
  CHECK(tb_schema_find(&tb_sample_schema, "nonexistent") == NULL, "found a field never declared");
  return 0;
}

/* rows of dataset name as doubles (cols wide), NULL if absent */
static double *rows_of(const char *file, const char *name, int cols, int *rows) {
  hid_t f = tb_h5_open_read(file, TB_H5_PLAIN);
  double *v = f >= 0 ? tb_h5_read_table(f, name, cols, rows) : NULL;
  if (f >= 0) H5Fclose(f);
  return v;
}

static char *attr_of(const char *file, const char *dset, const char *attr) {
  hid_t f = tb_h5_open_read(file, TB_H5_PLAIN);
  if (f < 0) return NULL;
  hid_t d = H5Dopen2(f, dset, H5P_DEFAULT);
  char *s = d >= 0 ? tb_h5_attr_str(d, attr) : NULL;
  if (d >= 0) H5Dclose(d);
  H5Fclose(f);
  return s;
}

enum { NS = 4, EVERY = 150 };

static int check_new_field(const char *dir) {
  tb_profile prof;
  demo_bed(&prof);
  tb_err err;
  tb_err_clear(&err);
  tb_sim s;
  tb_sampler a;
  spin_sample q;
  tb_snap_ring ring;
  memset(&q, 0, sizeof q);
  if (tb_sim_init(&s, &prof.p, &err) || tb_sampler_init(&a, &s, &err) ||
      tb_sample_alloc(&a, &q.base, &err) || tb_snap_ring_init(&ring, 2, s.g.n, &err)) {
    fprintf(stderr, "setup: %s\n", err.msg);
    return 1;
  }
  /* the schema: the shipped rows, then the new one */
  const int n0 = tb_sample_schema.n;
  tb_field *fields = malloc((size_t)(n0 + 1) * sizeof *fields);
  memcpy(fields, tb_sample_schema.fields, (size_t)n0 * sizeof *fields);
  fields[n0] = (tb_field){"spin", TB_FIELD_F64, 2, offsetof(spin_sample, spin), "rad/s",
                          "mean |omega| of the small and the large grains"};
  tb_output_layout lay;
  tb_sampler_layout(&a, &lay);
  lay.schema = (tb_schema){fields, n0 + 1};
  char path[512], seeded[512];
  snprintf(path, sizeof path, "%s/spin.h5", dir);
  snprintf(seeded, sizeof seeded, "%s/seeded.h5", dir);
  const tb_output_meta meta = {"test_schema", "", "", 1, NULL, NULL};
  tb_output o;
  double spin[NS + 1][2] = {{0}}, msd[NS + 1] = {0};
  long step[NS + 1] = {0};
  int32_t small0[NS + 1] = {0};
  int rc = tb_output_create(&o, path, &s, &lay, &meta, &err);
  for (int k = 0; k <= NS && !rc; k++) {
    if (k == NS) { /* a restart at NS - 1 samples: the NS-th row written is cut off */
      rc = tb_output_close(&o, &err) ||
           tb_output_open_append(&o, path, &s, &lay, NS - 1, 0, &err);
      if (rc) break;
    }
    if (k > 0) rc = tb_sim_run(&s, EVERY, &err);
    tb_snap_ring_push(&ring, &s, TB_SNAP_SAMPLE);
    tb_snapshot *snap = tb_snap_ring_take(&ring);
    tb_sampler_load(&a, snap);
    tb_sampler_measure(&a, snap, &q.base);
    tb_snap_ring_release(&ring);
    measure_spin(&a, &q);
    const int row = k < NS ? k : NS - 1; /* the last sample takes the cut row's place */
    spin[row][0] = q.spin[0], spin[row][1] = q.spin[1];
    msd[row] = q.base.msd[0], step[row] = q.base.step, small0[row] = q.base.count[0][0];
    if (!rc) rc = tb_output_append_sample(&o, &q, &err);
  }
  if (!rc) rc = tb_output_close(&o, &err);
  CHECK(rc == 0, "writing: %s", err.msg);
  /* NS rows: samples 0 .. NS - 2, then the one after the restart */
  int nr = 0;
  double *v = rows_of(path, "series/spin", 2, &nr);
  CHECK(v && nr == NS, "series/spin: %d rows, %d expected", nr, NS);
  for (int r = 0; v && r < nr && r < NS; r++)
    CHECK(v[2 * r] == spin[r][0] && v[2 * r + 1] == spin[r][1],
          "row %d: spin %.17g %.17g, written %.17g %.17g", r, v[2 * r], v[2 * r + 1], spin[r][0],
          spin[r][1]);
  CHECK(v && nr > 1 && spin[1][0] > 0 && spin[1][1] > 0, "the grains spin after %d steps", EVERY);
  free(v);
  char *unit = attr_of(path, "series/spin", "unit"), *desc = attr_of(path, "series/spin",
                                                                      "description");
  CHECK(unit && strcmp(unit, "rad/s") == 0, "unit %s", unit ? unit : "(none)");
  CHECK(desc && strstr(desc, "mean |omega|"), "description %s", desc ? desc : "(none)");
  free(unit), free(desc);
  /* the shipped fields beside it */
  int nm = 0, nst = 0, np = 0;
  double *m = rows_of(path, "series/msd", 2, &nm), *st = rows_of(path, "series/step", 1, &nst);
  double *pr = rows_of(path, "profiles/small", a.nslices, &np);
  CHECK(nm == NS && nst == NS && np == NS, "rows: msd %d, step %d, small %d", nm, nst, np);
  for (int r = 0; m && st && pr && r < NS && r < nm && r < nst && r < np; r++) {
    CHECK(m[2 * r] == msd[r], "msd row %d", r);
    CHECK(st[r] == (double)step[r], "step row %d: %g, %ld", r, st[r], step[r]);
    CHECK(pr[(size_t)r * (size_t)a.nslices] == (double)small0[r], "profile row %d", r);
  }
  CHECK(st && nst == NS && st[NS - 1] == (double)(EVERY * NS), "the last row is step %d",
        EVERY * NS);
  free(m), free(st), free(pr);
  /* seeding a new output from the file: every field's rows, the new one's too */
  rc = tb_output_create(&o, seeded, &s, &lay, &meta, &err) ||
       tb_output_seed(&o, path, NS, &err) || tb_output_close(&o, &err);
  CHECK(rc == 0, "seeding: %s", err.msg);
  v = rows_of(seeded, "series/spin", 2, &nr);
  CHECK(v && nr == NS && v[2 * (NS - 1)] == spin[NS - 1][0], "seeded spin: %d rows", nr);
  free(v);
  free(fields);
  tb_snap_ring_free(&ring);
  tb_sample_free(&q.base);
  tb_sampler_free(&a);
  tb_sim_free(&s);
  return 0;
}

static void check_docs(const char *src) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", src, "docs/output.md");
  FILE *f = fopen(path, "r");
  CHECK(f != NULL, "cannot read %s", path);
  if (!f) return;
  static char text[1 << 20];
  const size_t len = fread(text, 1, sizeof text - 1, f);
  text[len] = 0;
  fclose(f);
  for (int k = 0; k < tb_sample_schema.n; k++) {
    char want[96];
    tb_field_path(&tb_sample_schema.fields[k], want, sizeof want);
    const char *name = strchr(want, '/') + 1;
    char tick[100];
    snprintf(tick, sizeof tick, "`%s`", name);
    CHECK(strstr(text, want) || strstr(text, tick), "docs/output.md does not name %s", want);
  }
}

int main(int argc, char **argv) {
  check_table();
  char dir[] = "/tmp/tumble-schema-XXXXXX";
  if (!mkdtemp(dir)) return fprintf(stderr, "mkdtemp failed\n"), 1;
  check_new_field(dir);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
#ifdef TUMBLE_SOURCE_DIR
  check_docs(argc > 1 ? argv[1] : TUMBLE_SOURCE_DIR);
#else
  if (argc > 1) check_docs(argv[1]);
#endif
  TEST_DONE();
}

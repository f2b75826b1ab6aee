/* Beds in and out of tumble (see bed.h): tumble's HDF5 state and output files, LAMMPS data files.
 * Numbers are written with %.17g, so a bed written and read back is the same to the last bit. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/io/bed.h"

#include <ctype.h>
#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/io/checkpoint.h"
#include "tumble/io/h5.h"
#include "tumble/sys/consts.h"

int tb_bed_alloc(tb_bed *b, size_t n, tb_err *err) {
  memset(b, 0, sizeof *b);
  const size_t m = n ? n : 1;
  b->n = n;
  b->species = calloc(m, 1);
  b->diam = calloc(m, sizeof(double));
  b->density = calloc(m, sizeof(double));
  b->pos = calloc(3 * m, sizeof(double));
  b->vel = calloc(3 * m, sizeof(double));
  b->omega = calloc(3 * m, sizeof(double));
  if (!b->species || !b->diam || !b->density || !b->pos || !b->vel || !b->omega) {
    tb_bed_free(b);
    return tb_err_add(err, TB_EXIT_INPUT, "out of memory for a bed of %zu grains", n), -1;
  }
  for (size_t i = 0; i < n; i++)
    b->density[i] = NAN;
  return 0;
}

void tb_bed_free(tb_bed *b) {
  free(b->species), free(b->diam), free(b->density), free(b->pos), free(b->vel), free(b->omega);
  memset(b, 0, sizeof *b);
}

/* A bed of the grains g (in any order), of the given kind and instant. */
static int bed_from_grains(tb_bed *b, const tb_grains *g, const char *kind, double time,
                           tb_err *err) {
  if (tb_bed_alloc(b, g->n, err)) return -1;
  snprintf(b->kind, sizeof b->kind, "%s", kind);
  b->time = time;
  for (size_t i = 0; i < g->n; i++) {
    const size_t k = g->id[i];
    b->species[k] = g->species[i];
    b->diam[k] = 2 * g->rad[i];
    b->density[k] = 1.0 / (g->inv_mass[i] * TB_PI / 6.0 * b->diam[k] * b->diam[k] * b->diam[k]);
    b->pos[3 * k] = g->x[i], b->pos[3 * k + 1] = g->y[i], b->pos[3 * k + 2] = g->z[i];
    b->vel[3 * k] = g->vx[i], b->vel[3 * k + 1] = g->vy[i], b->vel[3 * k + 2] = g->vz[i];
    b->omega[3 * k] = g->wx[i], b->omega[3 * k + 1] = g->wy[i], b->omega[3 * k + 2] = g->wz[i];
  }
  return 0;
}

int tb_bed_from_sim(tb_bed *b, const tb_sim *s, tb_err *err) {
  return bed_from_grains(b, &s->g, "simulation", tb_sim_time(s), err);
}

int tb_bed_from_state(tb_bed *b, const tb_checkpoint *st, tb_err *err) {
  return bed_from_grains(b, &st->g, "state", (double)st->step * st->dt, err);
}

/* ---- HDF5: tumble output files (a state is read by tb_checkpoint_load, checkpoint.c) ---- */

static int read_output(tb_bed *b, hid_t f, const char *path, long snapshot, tb_err *err) {
  hid_t g = H5Gopen2(f, "snapshots", H5P_DEFAULT);
  hsize_t dims[TB_H5_MAX_RANK] = {0};
  const int rank = g < 0 ? -1 : tb_h5_shape(g, "position", dims);
  const long long frames = rank >= 1 ? (long long)dims[0] : -1;
  const long long n = rank >= 2 ? (long long)dims[1] : -1;
  if (frames < 1 || n < 1) {
    if (g >= 0) H5Gclose(g);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: an output file without snapshots", path), -1;
  }
  const long long row = snapshot < 0 ? frames - 1 : snapshot;
  if (row >= frames) {
    H5Gclose(g);
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: snapshot %ld asked for, the file holds %lld (0 to %lld)", path, snapshot,
                      frames, frames - 1),
           -1;
  }
  if (tb_bed_alloc(b, (size_t)n, err)) return H5Gclose(g), -1;
  snprintf(b->kind, sizeof b->kind, "output");
  double *rad = malloc((size_t)n * sizeof(double)),
         *times = malloc((size_t)frames * sizeof(double));
  int rc = !rad || !times;
  /* row `row` of each (F, n, 3) dataset */
  static const char *const VEC[3] = {"position", "velocity", "angular_velocity"};
  double *const into[3] = {b->pos, b->vel, b->omega};
  const hsize_t inner[2] = {(hsize_t)n, 3};
  for (int v = 0; v < 3; v++)
    rc |=
        rc ? 0 : tb_h5_read_rows(g, VEC[v], (hsize_t)row, 1, 3, inner, H5T_NATIVE_DOUBLE, into[v]);
  rc |= rc ? 0 : tb_h5_read_array(g, "radius", H5T_NATIVE_DOUBLE, (size_t)n, rad);
  rc |= rc ? 0 : tb_h5_read_array(g, "species", H5T_NATIVE_UINT8, (size_t)n, b->species);
  rc |= rc ? 0 : tb_h5_read_array(g, "time", H5T_NATIVE_DOUBLE, (size_t)frames, times);
  for (long long i = 0; !rc && i < n; i++)
    b->diam[i] = 2 * rad[i];
  if (!rc) b->time = times[row];
  free(rad), free(times);
  H5Gclose(g);
  if (rc) {
    tb_bed_free(b);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: incomplete or damaged snapshot %lld", path, row), -1;
  }
  return 0;
}

/* ---- LAMMPS data files (atom_style sphere) ---- */

static char *skip_ws(char *p) {
  while (*p && isspace((unsigned char)*p))
    p++;
  return p;
}

typedef struct lmp_row {
  long long id;
  size_t at; /* row index in the file's section */
} lmp_row;

static int cmp_row(const void *a, const void *b) {
  const long long x = ((const lmp_row *)a)->id, y = ((const lmp_row *)b)->id;
  return (x > y) - (x < y);
}

/* Double the four row arrays of read_lammps. */
static int grow_rows(lmp_row **arow, lmp_row **vrow, double **a, double **v, size_t *cap) {
  const size_t c = 2 * *cap;
  lmp_row *ar = realloc(*arow, c * sizeof *ar);
  if (ar) *arow = ar;
  lmp_row *vr = realloc(*vrow, c * sizeof *vr);
  if (vr) *vrow = vr;
  double *na = realloc(*a, c * 6 * sizeof *na);
  if (na) *a = na;
  double *nv = realloc(*v, c * 6 * sizeof *nv);
  if (nv) *v = nv;
  if (!ar || !vr || !na || !nv) return -1;
  *cap = c;
  return 0;
}

/* Atoms rows in id order; Velocities rows matched by id (atoms without one are at rest). */
static int read_lammps(tb_bed *b, FILE *f, const char *path, tb_err *err) {
  char line[1024];
  long long natoms = -1, lineno = 0, na = 0, nv = 0;
  int section = 0; /* 0 header, 1 Atoms, 2 Velocities, 3 another (skipped) */
  lmp_row *arow = NULL, *vrow = NULL;
  double *a = NULL, *v = NULL; /* per row: type d rho x y z | vx vy vz wx wy wz */
  size_t cap = 0;              /* rows allocated in each of the four arrays */
  const char *why = NULL;
  if (!fgets(line, sizeof line, f)) { /* the first line is a title by definition */
    why = "empty file";
    goto fail;
  }
  lineno = 1;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    if (!strchr(line, '\n') && !feof(f)) {
      why = "line longer than 1023 characters";
      goto fail;
    }
    char *hash = strchr(line, '#');
    char comment[128] = "";
    if (hash) {
      snprintf(comment, sizeof comment, "%s", skip_ws(hash + 1));
      *hash = '\0';
    }
    char *p = skip_ws(line);
    if (!*p) continue;
    char head[64] = "";
    sscanf(p, "%63s", head);
    if (isalpha((unsigned char)*p)) { /* a section keyword */
      if (natoms < 0) {
        why = "a section before the 'N atoms' header line";
        goto fail;
      }
      section = strcmp(head, "Atoms") == 0 ? 1 : strcmp(head, "Velocities") == 0 ? 2 : 3;
      if (section == 1 && comment[0] && strncmp(comment, "sphere", 6) != 0) {
        why = "an Atoms section of another atom_style (tumble reads atom_style sphere)";
        goto fail;
      }
      continue;
    }
    if (section == 0) {
      long long n;
      char word[64];
      if (sscanf(p, "%lld %63s", &n, word) == 2 && strcmp(word, "atoms") == 0) {
        if (natoms >= 0) {
          why = "a second 'N atoms' header line";
          goto fail;
        }
        if (n < 1 || n > (1LL << 31)) {
          why = "the atom count must be in [1, 2^31]";
          goto fail;
        }
        natoms = n;
        /* grown as rows arrive (grow_rows): a header that claims more atoms than the file holds
         * costs nothing (found by tests/fuzz/fuzz_bed) */
        cap = n < 4096 ? (size_t)n : 4096;
        arow = malloc(cap * sizeof *arow), vrow = malloc(cap * sizeof *vrow);
        a = malloc(cap * 6 * sizeof *a), v = malloc(cap * 6 * sizeof *v);
        if (!arow || !vrow || !a || !v) {
          why = "out of memory";
          goto fail;
        }
      }
      continue; /* box bounds, atom types and other header lines are not needed */
    }
    if (section == 3) continue;
    long long id;
    double r[6];
    int type = 0, got;
    char extra[8] = "";
    if (section == 1) {
      got = sscanf(p, "%lld %d %lf %lf %lf %lf %lf %7s", &id, &type, r, r + 1, r + 2, r + 3, r + 4,
                   extra);
      /* optional image flags (three integers) may follow */
      if (got < 7 || type < 1 || type > TB_NSPECIES || !(r[0] > 0) || !(r[1] > 0) ||
          !isfinite(r[0]) || !isfinite(r[1]) || /* an infinite diameter: fuzz_bed */
          !isfinite(r[2]) || !isfinite(r[3]) || !isfinite(r[4]) ||
          (got == 8 && !(isdigit((unsigned char)extra[0]) || extra[0] == '-'))) {
        why = "cannot read this Atoms row (id type diameter density x y z; type 1 small or 2 "
              "large; diameter and density finite and > 0)";
        goto fail;
      }
      if (na >= natoms) {
        why = "more Atoms rows than the header's atom count";
        goto fail;
      }
      if ((size_t)na == cap && grow_rows(&arow, &vrow, &a, &v, &cap)) {
        why = "out of memory";
        goto fail;
      }
      arow[na] = (lmp_row){id, (size_t)na};
      a[6 * na] = type - 1;
      memcpy(a + 6 * na + 1, r, 5 * sizeof(double));
      na++;
    } else {
      got = sscanf(p, "%lld %lf %lf %lf %lf %lf %lf %7s", &id, r, r + 1, r + 2, r + 3, r + 4, r + 5,
                   extra);
      int finite = 1;
      for (int k = 0; k < 6; k++)
        finite &= isfinite(r[k]) != 0;
      if (got != 7 || !finite) {
        why = "cannot read this Velocities row (id vx vy vz wx wy wz, finite)";
        goto fail;
      }
      if (nv >= natoms) {
        why = "more Velocities rows than the header's atom count";
        goto fail;
      }
      if ((size_t)nv == cap && grow_rows(&arow, &vrow, &a, &v, &cap)) {
        why = "out of memory";
        goto fail;
      }
      vrow[nv] = (lmp_row){id, (size_t)nv};
      memcpy(v + 6 * nv, r, 6 * sizeof(double));
      nv++;
    }
  }
  if (natoms < 0) {
    why = "no 'N atoms' header line: not a LAMMPS data file";
    goto fail;
  }
  if (na != natoms) {
    tb_err_add(err, TB_EXIT_INPUT, "%s: %lld Atoms rows for the header's %lld atoms", path, na,
               natoms);
    goto fail_quiet;
  }
  qsort(arow, (size_t)na, sizeof *arow, cmp_row);
  for (long long k = 1; k < na; k++)
    if (arow[k].id == arow[k - 1].id) {
      tb_err_add(err, TB_EXIT_INPUT, "%s: atom id %lld appears twice in Atoms", path, arow[k].id);
      goto fail_quiet;
    }
  if (tb_bed_alloc(b, (size_t)na, err)) goto fail_quiet;
  snprintf(b->kind, sizeof b->kind, "lammps");
  for (long long k = 0; k < na; k++) {
    const double *r = a + 6 * arow[k].at;
    b->species[k] = (uint8_t)r[0];
    b->diam[k] = r[1], b->density[k] = r[2];
    memcpy(b->pos + 3 * k, r + 3, 3 * sizeof(double));
  }
  for (long long k = 0; k < nv; k++) {
    lmp_row key = {vrow[k].id, 0};
    const lmp_row *hit = bsearch(&key, arow, (size_t)na, sizeof *arow, cmp_row);
    if (!hit) {
      tb_err_add(err, TB_EXIT_INPUT, "%s: Velocities row for atom id %lld, which is not in Atoms",
                 path, vrow[k].id);
      tb_bed_free(b);
      goto fail_quiet;
    }
    const size_t at = (size_t)(hit - arow);
    memcpy(b->vel + 3 * at, v + 6 * vrow[k].at, 3 * sizeof(double));
    memcpy(b->omega + 3 * at, v + 6 * vrow[k].at + 3, 3 * sizeof(double));
  }
  free(arow), free(vrow), free(a), free(v);
  return 0;
fail:
  tb_err_add(err, TB_EXIT_INPUT, "%s:%lld: %s", path, lineno, why);
fail_quiet:
  free(arow), free(vrow), free(a), free(v);
  return -1;
}

int tb_bed_read(tb_bed *b, const char *path, long snapshot, tb_err *err) {
  memset(b, 0, sizeof *b);
  FILE *f = fopen(path, "rb");
  if (!f) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot open the bed file", path), -1;
  unsigned char sig[8] = {0};
  const size_t got = fread(sig, 1, 8, f);
  static const unsigned char h5sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (got < 8 || memcmp(sig, h5sig, 8) != 0) { /* text: a LAMMPS data file */
    rewind(f);
    const int rc = read_lammps(b, f, path, err);
    fclose(f);
    return rc;
  }
  fclose(f);
  hid_t h = tb_h5_open_read(path, TB_H5_SWMR | TB_H5_PLAIN);
  if (h < 0)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "%s: cannot open the HDF5 file (killed while writing? h5clear -s %s)", path,
                      path),
           -1;
  char *fmt = tb_h5_attr_str(h, "format");
  int rc;
  if (fmt && strcmp(fmt, "tumble-state") == 0) { /* read once, with every check of a restart's */
    tb_checkpoint st;
    rc = tb_checkpoint_load(&st, path, err) ? -1 : tb_bed_from_state(b, &st, err);
    tb_checkpoint_free(&st);
  } else if (H5Lexists(h, "snapshots", H5P_DEFAULT) > 0)
    rc = read_output(b, h, path, snapshot, err);
  else {
    tb_err_add(err, TB_EXIT_INPUT,
               "%s: an HDF5 file that is neither a tumble state nor a tumble output", path);
    rc = -1;
  }
  free(fmt);
  H5Fclose(h);
  return rc;
}

int tb_bed_read_profile(const char *path, tb_profile *prof, tb_err *err) {
  hid_t h = tb_h5_open_read(path, TB_H5_SWMR | TB_H5_PLAIN);
  if (h < 0) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot open the HDF5 file", path), -1;
  char *text = tb_h5_attr_str(h, "profile");
  H5Fclose(h);
  tb_params_defaults(prof);
  snprintf(prof->path, sizeof prof->path, "%s", path);
  if (!text) return tb_err_add(err, TB_EXIT_INPUT, "%s: holds no profile", path), -1;
  const int rc = tb_checkpoint_params_from_text(prof, text, err);
  free(text);
  return rc;
}

int tb_bed_write_lammps(const tb_bed *b, const tb_sim *s, const char *path, tb_err *err) {
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot create", tmp), -1;
  const double R = s->drum.R, hl = s->drum.hl, pad = 0.01;
  fprintf(f, "tumble bed: %zu grains, t = %.17g s (source: %s)\n\n%zu atoms\n2 atom types\n\n",
          b->n, b->time, b->kind, b->n);
  fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n",
          -hl - pad, hl + pad, -R - pad, R + pad, -R - pad, R + pad);
  for (size_t i = 0; i < b->n; i++) {
    const double rho = isfinite(b->density[i]) ? b->density[i] : s->p.density;
    fprintf(f, "%zu %d %.17g %.17g %.17g %.17g %.17g\n", i + 1, b->species[i] + 1, b->diam[i], rho,
            b->pos[3 * i], b->pos[3 * i + 1], b->pos[3 * i + 2]);
  }
  fprintf(f, "\nVelocities\n\n");
  for (size_t i = 0; i < b->n; i++)
    fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, b->vel[3 * i], b->vel[3 * i + 1],
            b->vel[3 * i + 2], b->omega[3 * i], b->omega[3 * i + 1], b->omega[3 * i + 2]);
  if (fclose(f) != 0 || rename(tmp, path) != 0) {
    remove(tmp);
    return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot write (disk full?)", path), -1;
  }
  /* the coefficients of the same model, as LAMMPS variables (path.vars, read by bench/in.drum.lmp):
   * pair_style granular hooke k eta_n, tangential linear_nohistory x_gammat mu with
   * eta_t = x_gammat eta_n, so x_gammat = gamma_t / eta_n */
  char vpath[1100];
  snprintf(vpath, sizeof vpath, "%s.vars", path);
  f = fopen(vpath, "w");
  if (!f) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot create", vpath), -1;
  const tb_contact_model *m = &s->model;
  const double gt = s->p.gamma_t;
  fprintf(f, "# tumble's contact model for LAMMPS pair_style granular (hooke, damping velocity)\n");
  if (s->p.plates != TB_PLATES_TURNING || s->p.plate_mu >= 0)
    fprintf(f, "# NOTE: this profile's end plates (drum.plates, drum.plate_mu) differ from the "
               "cylinder's; bench/in.drum*.lmp model turning plates with mu\n");
  for (int x = 0; x < TB_NSPECIES; x++)
    for (int y = x; y < TB_NSPECIES; y++) {
      const tb_pair_law *l = &m->pair[x][y];
      fprintf(
          f, "variable k%d%d equal %.17g\nvariable g%d%d equal %.17g\nvariable x%d%d equal %.17g\n",
          x + 1, y + 1, l->k, x + 1, y + 1, l->gamma_n, x + 1, y + 1,
          l->gamma_n > 0 ? gt / l->gamma_n : 0.0);
    }
  for (int x = 0; x < TB_NSPECIES; x++) {
    const tb_pair_law *l = &m->wall[x];
    fprintf(f, "variable kw%d equal %.17g\nvariable gw%d equal %.17g\nvariable xw%d equal %.17g\n",
            x + 1, l->k, x + 1, l->gamma_n, x + 1, l->gamma_n > 0 ? gt / l->gamma_n : 0.0);
  }
  fprintf(f,
          "variable mu equal %.17g\nvariable dt equal %.17g\nvariable skin equal %.17g\n"
          "variable omega equal %.17g\nvariable radius equal %.17g\nvariable halflen equal %.17g\n"
          "variable gravity equal %.17g\n",
          s->p.mu, s->dt, s->p.skin, s->drum.omega, s->drum.R, s->drum.hl, s->p.gravity);
  /* Hertz-Mindlin (bench/in.drum-hm.lmp): pair_style granular hertz/material E e nu with damping
   * tsuji (e given, its coefficient from Tsuji's fit), tangential mindlin NULL x_gammat mu, whose
   * tangential damping is x_gammat times the normal one: tumble's gth / ch = sqrt(8 G* / (2 E*)) */
  const tb_pair_law *l0 = &m->pair[0][0];
  fprintf(f,
          "variable youngs equal %.17g\nvariable poisson equal %.17g\nvariable restitution equal "
          "%.17g\nvariable xt_hm equal %.17g\n",
          s->p.youngs, s->p.poisson, s->p.restitution, l0->ch > 0 ? l0->gth / l0->ch : 0.0);
  /* the rolling part (bench/in.roll.lmp): LAMMPS's rolling sds k_roll gamma_roll mu_roll with
   * gamma_roll = 0 is, once its spring has reached mu_r F_n (elastic displacement mu_r F_n /
   * k_roll: well under a step's rolling here, with k_roll = k_n), the constant torque
   * mu_r R* F_n of tumble's part above its viscous range; the viscosities as tumble uses them */
  fprintf(f, "variable mur equal %.17g\nvariable krol equal %.17g\n", l0->mu_r, l0->k);
  for (int x = 0; x < TB_NSPECIES; x++)
    fprintf(f, "variable grw%d equal %.17g\n", x + 1, m->wall[x].g_r);
  if (fclose(f) != 0) return tb_err_add(err, TB_EXIT_INPUT, "%s: cannot write", vpath), -1;
  return 0;
}

int tb_sim_init_bed(tb_sim *s, const tb_params *p, const tb_bed *b, tb_err *err) {
  int present[TB_NSPECIES] = {0, 0};
  for (size_t i = 0; i < b->n; i++)
    if (b->species[i] < TB_NSPECIES) present[b->species[i]] = 1;
  const double d[TB_NSPECIES] = {p->d_small, p->d_large};
  const char *name[TB_NSPECIES] = {"small", "large"};
  for (size_t i = 0; i < b->n; i++) {
    const int sp = b->species[i];
    if (sp >= TB_NSPECIES)
      return tb_err_add(err, TB_EXIT_INPUT, "bed grain %zu: species %d (0 small, 1 large)", i, sp),
             -1;
    const double pd = p->polydispersity;
    if (pd > 0 ? !(fabs(b->diam[i] - d[sp]) <= pd * d[sp] * (1 + 1e-9))
               : fabs(b->diam[i] - d[sp]) > 1e-9 * d[sp])
      return tb_err_add(err, TB_EXIT_INPUT,
                        "bed grain %zu (%s): diameter %.9g m, but the profile's d_%s is %.9g m "
                        "%s",
                        i, name[sp], b->diam[i], name[sp], d[sp],
                        pd > 0 ? "beyond its grains.polydispersity"
                               : "(grains of one species are identical unless "
                                 "grains.polydispersity > 0)"),
             -1;
    if (isfinite(b->density[i]) && fabs(b->density[i] - p->density) > 1e-9 * p->density)
      return tb_err_add(err, TB_EXIT_INPUT,
                        "bed grain %zu: density %.9g kg/m^3, but the profile's is %.9g", i,
                        b->density[i], p->density),
             -1;
  }
  const double hl = 0.5 * p->drum_length, R = p->drum_radius;
  for (size_t i = 0; i < b->n; i++) {
    const double *x = b->pos + 3 * i;
    if (!(fabs(x[0]) <= hl) || !(hypot(x[1], x[2]) <= R))
      return tb_err_add(err, TB_EXIT_INPUT,
                        "bed grain %zu at (%.6g, %.6g, %.6g) m is outside the profile's drum "
                        "(radius %g m, length %g m): another drum's bed?",
                        i, x[0], x[1], x[2], R, p->drum_length),
             -1;
  }
  if (tb_sim_init_custom(s, p, b->n, present, err)) return -1;
  for (size_t i = 0; i < b->n; i++) {
    const double *x = b->pos + 3 * i, *v = b->vel + 3 * i, *w = b->omega + 3 * i;
    tb_sim_set_grain(s, i, b->species[i], x[0], x[1], x[2], v[0], v[1], v[2]);
    if (p->polydispersity > 0) tb_sim_set_grain_size(s, i, b->diam[i]);
    s->g.wx[i] = w[0], s->g.wy[i] = w[1], s->g.wz[i] = w[2];
  }
  if (tb_sim_start(s, err)) {
    tb_sim_free(s); /* nothing left for the caller to free */
    return -1;
  }
  return 0;
}

/* In-situ bed measurements (SPEC §3). The free surface is taken as a chord of the drum's cross
 * section: a bed whose surface is flat is a circular segment of central angle th, whose centroid
 * lies at d(th) = 4 R sin^3(th/2) / (3 (th - sin th)) from the axis, perpendicular to the chord.
 * Solving d(th) = |com_yz| gives th, the chord's distance a = R cos(th/2) from the axis and the
 * segment area R^2 (th - sin th)/2. A grain's depth below the surface is r_yz . n - a, with n the
 * unit vector from the axis to the centre of mass. The dynamic angle is atan2(y_c, -z_c) from
 * tb_bedstate_measure (bedstate.c). */
#include "tumble/analysis/sample.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/analysis/bedstate.h"
#include "tumble/analysis/flow.h"
#include "tumble/analysis/mixing.h"
#include "tumble/sys/consts.h"

#define SER(name, member, w, unit, help) \
  { name, TB_FIELD_F64, w, offsetof(tb_sample, member), unit, help }
#define SERL(name, member, w, unit, help) \
  { name, TB_FIELD_LONG, w, offsetof(tb_sample, member), unit, help }
#define PROF(name, member, kind, unit, help) \
  { name, kind, 1, offsetof(tb_sample, member), unit, help }

static const tb_field FIELDS[] = {
    SERL("step", step, 1, "steps", "steps done"),
    SER("time", time, 1, "s", "simulated time"),
    SER("rotations", rotations, 1, "rotations", "drum rotations"),
    SER("ke_trans", ke_trans, 1, "J", "translational kinetic energy"),
    SER("ke_rot", ke_rot, 1, "J", "rotational kinetic energy"),
    SER("angle_deg", angle_deg, 1, "degree", "dynamic angle of the free surface, atan2(y_c, -z_c)"),
    SER("com", com, 3, "m", "bed centre of mass (x, y, z)"),
    SER("surface_dist", surface_dist, 1, "m", "distance of the free surface chord from the axis"),
    SER("fill_area", fill_area, 1, "1", "bed segment area / drum cross-section"),
    SER("volume_fraction", volume_fraction, 1, "1", "grain volume / drum volume"),
    SER("packing_fraction", packing_fraction, 1, "1", "grain volume / bed segment volume"),
    SER("depth", depth, 2, "m", "mean depth below the free surface (small, large)"),
    SER("segregation", segregation, 1, "1",
        "mean depth of small grains / mean depth of all grains"),
    SER("mean_dx", mean_dx, 2, "m", "<x - x0> of the tracked grains (small, large)"),
    SER("msd", msd, 2, "m^2", "<(x - x0)^2> of the tracked grains (small, large)"),
    SERL("inside", inside, 1, "grains", "grains whose centre is inside the drum"),
    SER("max_overlap", max_overlap, 1, "1",
        "largest overlap / mean pair diameter, last force evaluation"),
    SERL("contacts", contacts, 1, "contacts", "grain-grain contacts"),
    SERL("neighbor_builds", builds, 1, "builds", "neighbour-list builds so far"),
    SER("wait_s", wait_s, 1, "s",
        "integrator time spent waiting for a free snapshot buffer, so far"),
    SERL("tracked_count", tracked, 2, "grains", "tracked grains (small, large)"),
    SER("omega_orbit", omega_orbit, 1, "rad/s",
        "mean over grains of (y v_z - z v_y) / (y^2 + z^2), about the axis"),
    SER("segregation_mixed", segregation_mixed, 1, "1",
        "segregation over the slices holding both species (each >= 10 % of the slice's grains)"),
    SER("segregation_core", segregation_core, 1, "1",
        "mean distance of small grains from the bed's centre of mass in (y, z) / that of large "
        "grains: 1 mixed, below 1 a core of small grains"),
    SER("mixing_axial", mixing_axial, 1, "1",
        "Lacey's mixing index of the species along the axis over bins of output.band_bin d_S: "
        "0 segregated, about 1 a random mixture"),
    SER("bands", bands, 1, "bands",
        "small-rich axial bands: runs of bins whose small share exceeds the bed's by 3 times a "
        "random mixture's counting noise, parted by a large-rich bin (a count)"),
    SER("band_wavelength", band_wavelength, 1, "m", "drum length / bands"),
    SER("flow_thickness", flow_thickness, 1, "m",
        "the flowing layer's thickness: the depth below the surface chord where the mean "
        "streamwise velocity (bins of d_S/2) turns from down-slope to the drum's direction"),
    SER("surface_velocity", surface_velocity, 1, "m/s",
        "mean streamwise velocity of the top d_S/2 bin below the surface chord that holds "
        "grains (< 0: down-slope, against the drum's turning)"),
    SER("flow_profile", flow_profile, TB_FLOW_PROFILE_BINS, "m/s",
        "the velocity profile across the free surface: the mean streamwise velocity (along the "
        "surface chord, the drum's turning direction at the bed's bottom; < 0 flowing down-slope) "
        "in depth bins of d_S/2 from the chord down, bin k at depths [k, k + 1) d_S/2 (NaN: no "
        "grain)"),
    PROF("small", count[0], TB_FIELD_SLICES_I32, "grains",
         "small grains per slice, one row per /series sample"),
    PROF("large", count[1], TB_FIELD_SLICES_I32, "grains",
         "large grains per slice, one row per /series sample"),
    PROF("surface_small", surface[0], TB_FIELD_SLICES_I32, "grains",
         "small grains in the free surface's top layer (centre < r + d_S/2 below the surface "
         "chord), per slice: what a camera sees of the surface"),
    PROF("surface_large", surface[1], TB_FIELD_SLICES_I32, "grains",
         "large grains in the free surface's top layer, per slice"),
    PROF("wall_small", wall[0], TB_FIELD_SLICES_I32, "grains",
         "small grains of the bed within d_S/2 of the cylinder, per slice: what a camera sees "
         "through the wall"),
    PROF("wall_large", wall[1], TB_FIELD_SLICES_I32, "grains",
         "large grains of the bed within d_S/2 of the cylinder, per slice"),
    PROF("shadow", shadow, TB_FIELD_SLICES_F64, "1",
         "fraction of the bed's projection perpendicular to the free surface covered by small "
         "grains, per slice (cells of d_S/4): Khan et al.'s back-lit projection"),
};

const tb_schema tb_sample_schema = {FIELDS, (int)(sizeof FIELDS / sizeof FIELDS[0])};

void tb_sampler_layout(const tb_sampler *a, tb_output_layout *lay) {
  lay->schema = tb_sample_schema;
  lay->nslices = a->nslices;
  lay->edges = a->edges;
  lay->species = a->species;
  lay->rad = a->rad, lay->x0 = a->x0, lay->y0 = a->y0, lay->z0 = a->z0;
}

void tb_sampler_snapshot_view(const tb_sampler *a, const double *v[9]) {
  const double *const f[9] = {a->x, a->y, a->z, a->vx, a->vy, a->vz, a->wx, a->wy, a->wz};
  memcpy(v, f, sizeof f);
}

int tb_sampler_init(tb_sampler *a, const tb_sim *s, tb_err *err) {
  memset(a, 0, sizeof *a);
  const tb_grains *g = &s->g;
  const size_t n = g->n;
  a->n = n;
  a->drum = s->drum;
  a->period = s->p.rotation_rate > 0 ? 1.0 / s->p.rotation_rate : 1.0;
  const double w = s->p.d_small;
  a->nslices = (int)ceil(2 * s->drum.hl / w - 1e-9);
  if (a->nslices < 1) a->nslices = 1;
  a->d_small = w;
  a->shadow_nx = 4 * a->nslices;
  a->shadow_nt = (int)ceil(2 * s->drum.R / (0.25 * w));
  a->band_bin = (int)llround(s->p.band_bin);
  if (a->band_bin < 1) a->band_bin = 1;
  int ok = (a->edges = malloc((size_t)(a->nslices + 1) * sizeof(double))) != NULL;
  ok &= (a->species = malloc(n)) != NULL && (a->tracked = malloc(n)) != NULL;
  double **f[] = {&a->rad, &a->inv_mass, &a->inv_inertia, &a->x0, &a->y0, &a->z0, &a->x, &a->y,
                  &a->z,   &a->vx,       &a->vy,          &a->vz, &a->wx, &a->wy, &a->wz};
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
    ok &= (*f[k] = malloc((n ? n : 1) * sizeof(double))) != NULL;
  if (!ok) {
    tb_sampler_free(a);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for the analysis of %zu grains", n);
    return -1;
  }
  for (int k = 0; k <= a->nslices; k++) {
    const double e = -s->drum.hl + k * w;
    a->edges[k] = k == a->nslices || e > s->drum.hl ? s->drum.hl : e;
  }
  for (size_t i = 0; i < n; i++) {
    const uint32_t id = g->id[i];
    a->species[id] = g->species[i];
    a->rad[id] = g->rad[i];
    a->inv_mass[id] = g->inv_mass[i];
    a->inv_inertia[id] = g->inv_inertia[i];
    a->x0[id] = g->x0[i], a->y0[id] = g->y0[i], a->z0[id] = g->z0[i];
  }
  for (size_t id = 0; id < n; id++) /* in id order: the same sum after any re-sort or restart */
    a->grain_volume += 4.0 / 3.0 * TB_PI * a->rad[id] * a->rad[id] * a->rad[id];
  for (size_t id = 0; id < n; id++) {
    a->tracked[id] = s->p.scene_kind == TB_SCENE_PULSE ? a->species[id] == TB_SMALL
                                                       : fabs(a->x0[id]) < s->p.track_halfwidth;
    if (a->tracked[id]) a->ntracked[a->species[id]]++;
  }
  tb_grains *v = &a->view;
  v->n = v->cap = n;
  v->x = a->x, v->y = a->y, v->z = a->z, v->vx = a->vx, v->vy = a->vy, v->vz = a->vz;
  v->wx = a->wx, v->wy = a->wy, v->wz = a->wz, v->rad = a->rad, v->inv_mass = a->inv_mass;
  v->inv_inertia = a->inv_inertia, v->species = a->species;
  v->x0 = a->x0, v->y0 = a->y0, v->z0 = a->z0;
  return 0;
}

void tb_sampler_free(tb_sampler *a) {
  free(a->edges), free(a->species), free(a->tracked), free(a->rad), free(a->inv_mass);
  free(a->inv_inertia), free(a->x0), free(a->y0), free(a->z0), free(a->x), free(a->y), free(a->z);
  free(a->vx), free(a->vy), free(a->vz), free(a->wx), free(a->wy), free(a->wz);
  memset(a, 0, sizeof *a);
}

int tb_sample_alloc(const tb_sampler *a, tb_sample *q, tb_err *err) {
  memset(q, 0, sizeof *q);
  const size_t ns = (size_t)a->nslices;
  int ok = 1;
  for (int sp = 0; sp < TB_NSPECIES; sp++) {
    ok &= (q->count[sp] = calloc(ns, sizeof(int32_t))) != NULL;
    ok &= (q->surface[sp] = calloc(ns, sizeof(int32_t))) != NULL;
    ok &= (q->wall[sp] = calloc(ns, sizeof(int32_t))) != NULL;
    ok &= (q->dsum[sp] = calloc(ns, sizeof(double))) != NULL;
  }
  ok &= (q->shadow = calloc(ns, sizeof(double))) != NULL;
  ok &= (q->grid = calloc((size_t)a->shadow_nx * (size_t)a->shadow_nt, 1)) != NULL;
  q->nflow = (int)ceil(2 * a->drum.R / (0.5 * a->d_small)) + 1;
  ok &= (q->fdep = calloc(a->n ? a->n : 1, sizeof(double))) != NULL;
  ok &= (q->fvt = calloc(a->n ? a->n : 1, sizeof(double))) != NULL;
  ok &= (q->fbins = calloc(3 * (size_t)q->nflow, sizeof(double))) != NULL;
  if (!ok) {
    tb_sample_free(q);
    return tb_err_add(err, TB_EXIT_INPUT, "out of memory for the profiles"), -1;
  }
  return 0;
}

void tb_sample_free(tb_sample *q) {
  for (int sp = 0; sp < TB_NSPECIES; sp++)
    free(q->count[sp]), free(q->surface[sp]), free(q->wall[sp]), free(q->dsum[sp]);
  free(q->shadow), free(q->grid), free(q->fdep), free(q->fvt), free(q->fbins);
  memset(q, 0, sizeof *q);
}

/* Mark the cells of the shadow grid that grain (x, t) of radius r covers: bit 1 any grain, bit 2
 * a small one. Cell (i, j) has its centre at x = -L/2 + (i + 1/2) c, t = -R + (j + 1/2) c. */
static void shadow_mark(const tb_sampler *a, uint8_t *grid, double x, double t, double r,
                        uint8_t bits) {
  const double c = 0.25 * a->d_small;
  const double u = (x + a->drum.hl) / c - 0.5, v = (t + a->drum.R) / c - 0.5, rr = r / c;
  int i0 = (int)ceil(u - rr), i1 = (int)floor(u + rr), j0 = (int)ceil(v - rr),
      j1 = (int)floor(v + rr);
  if (i0 < 0) i0 = 0;
  if (j0 < 0) j0 = 0;
  if (i1 >= a->shadow_nx) i1 = a->shadow_nx - 1;
  if (j1 >= a->shadow_nt) j1 = a->shadow_nt - 1;
  for (int i = i0; i <= i1; i++)
    for (int j = j0; j <= j1; j++) {
      const double du = i - u, dv = j - v;
      if (du * du + dv * dv <= rr * rr) grid[(size_t)i * (size_t)a->shadow_nt + (size_t)j] |= bits;
    }
}

void tb_sampler_load(tb_sampler *a, const tb_snapshot *q) {
  for (size_t i = 0; i < q->n; i++) {
    const uint32_t id = q->id[i];
    a->x[id] = q->x[i], a->y[id] = q->y[i], a->z[id] = q->z[i];
    a->vx[id] = q->vx[i], a->vy[id] = q->vy[i], a->vz[id] = q->vz[i];
    a->wx[id] = q->wx[i], a->wy[id] = q->wy[i], a->wz[id] = q->wz[i];
  }
}

/* Central angle th of the circular segment whose centroid is at distance d from the centre. */
static double segment_angle(double d, double R) {
  if (d >= R) return 0.0;
  if (d <= 0) return 2 * TB_PI;
  double lo = 1e-9, hi = 2 * TB_PI; /* centroid distance falls from R (th -> 0) to 0 (th = 2 pi) */
  for (int it = 0; it < 100; it++) {
    const double th = 0.5 * (lo + hi), s = sin(0.5 * th);
    const double dc = 4 * R * s * s * s / (3 * (th - sin(th)));
    if (dc > d)
      lo = th;
    else
      hi = th;
  }
  return 0.5 * (lo + hi);
}

void tb_sampler_measure(const tb_sampler *a, const tb_snapshot *q, tb_sample *out) {
  tb_bed_state bed;
  tb_bedstate_measure(&a->view, &a->drum, &bed);
  out->step = q->step;
  out->time = q->time;
  out->rotations = q->time / a->period;
  out->ke_trans = bed.ke_trans, out->ke_rot = bed.ke_rot;
  out->angle_deg = bed.angle_deg;
  out->omega_orbit = bed.omega_orbit;
  memcpy(out->com, bed.com, sizeof out->com);
  out->inside = (long)bed.inside;
  out->max_overlap = q->max_overlap;
  out->contacts = (long)q->contacts;
  out->builds = q->builds;
  out->wait_s = q->wait_s;
  out->tracked[0] = (long)a->ntracked[0], out->tracked[1] = (long)a->ntracked[1];
  /* free surface */
  const double R = a->drum.R, L = 2 * a->drum.hl;
  const double dc = hypot(bed.com[1], bed.com[2]);
  const double th = segment_angle(dc, R);
  const double seg_area = 0.5 * R * R * (th - sin(th));
  out->surface_dist = R * cos(0.5 * th);
  out->fill_area = seg_area / (TB_PI * R * R);
  out->volume_fraction = a->grain_volume / (TB_PI * R * R * L);
  out->packing_fraction = seg_area > 0 ? a->grain_volume / (seg_area * L) : NAN;
  const double ny = dc > 0 ? bed.com[1] / dc : 0, nz = dc > 0 ? bed.com[2] / dc : -1;
  double depth[TB_NSPECIES] = {0, 0}, sdx[TB_NSPECIES] = {0, 0}, sdx2[TB_NSPECIES] = {0, 0};
  double rcore[TB_NSPECIES] = {0, 0}; /* distances from the bed's centre of mass in (y, z) */
  size_t cnt[TB_NSPECIES] = {0, 0};
  const size_t ns = (size_t)a->nslices;
  for (int sp = 0; sp < TB_NSPECIES; sp++) {
    memset(out->count[sp], 0, ns * sizeof(int32_t));
    memset(out->surface[sp], 0, ns * sizeof(int32_t));
    memset(out->wall[sp], 0, ns * sizeof(int32_t));
    memset(out->dsum[sp], 0, ns * sizeof(double));
  }
  memset(out->grid, 0, (size_t)a->shadow_nx * (size_t)a->shadow_nt);
  const double w = a->nslices > 1 ? a->edges[1] - a->edges[0] : L;
  const double half_ds = 0.5 * a->d_small;
  const double turn = a->drum.omega >= 0 ? 1.0 : -1.0; /* t = turn (-n_z, n_y): flow.h */
  for (size_t id = 0; id < a->n; id++) {
    const int sp = a->species[id];
    const double dep = a->y[id] * ny + a->z[id] * nz - out->surface_dist;
    out->fdep[id] = dep, out->fvt[id] = turn * (-a->vy[id] * nz + a->vz[id] * ny);
    depth[sp] += dep;
    rcore[sp] += hypot(a->y[id] - bed.com[1], a->z[id] - bed.com[2]);
    cnt[sp]++;
    long k = (long)floor((a->x[id] + a->drum.hl) / w);
    if (k < 0) k = 0;
    if (k >= a->nslices) k = a->nslices - 1;
    out->count[sp][k]++;
    out->dsum[sp][k] += dep;
    /* the camera's layers and the projection perpendicular to the free surface */
    const double r = a->rad[id];
    if (dep < r + half_ds) out->surface[sp][k]++;
    if (dep > 0 && hypot(a->y[id], a->z[id]) >= R - r - half_ds) out->wall[sp][k]++;
    if (dep > -r) {
      const double t = -a->y[id] * nz + a->z[id] * ny;
      shadow_mark(a, out->grid, a->x[id], t, r, (uint8_t)(sp == TB_SMALL ? 3 : 1));
    }
    if (a->tracked[id]) {
      const double dx = a->x[id] - a->x0[id];
      sdx[sp] += dx, sdx2[sp] += dx * dx;
    }
  }
  double all = 0;
  size_t nall = 0;
  for (int sp = 0; sp < TB_NSPECIES; sp++) {
    all += depth[sp], nall += cnt[sp];
    out->depth[sp] = cnt[sp] ? depth[sp] / (double)cnt[sp] : NAN;
    out->mean_dx[sp] = a->ntracked[sp] ? sdx[sp] / (double)a->ntracked[sp] : NAN;
    out->msd[sp] = a->ntracked[sp] ? sdx2[sp] / (double)a->ntracked[sp] : NAN;
  }
  for (int k = 0; k < a->nslices; k++) {
    size_t bed = 0, dark = 0;
    for (size_t c = (size_t)k * 4 * (size_t)a->shadow_nt;
         c < (size_t)(k + 1) * 4 * (size_t)a->shadow_nt; c++)
      bed += out->grid[c] & 1, dark += (out->grid[c] >> 1) & 1;
    out->shadow[k] = bed ? (double)dark / (double)bed : 0;
  }
  {
    double ds = 0, da = 0;
    long ns_ = 0, na = 0;
    for (int k = 0; k < a->nslices; k++) {
      const long cs = out->count[TB_SMALL][k], cl = out->count[TB_LARGE][k], ct = cs + cl;
      if (ct == 0 || 10 * cs < ct || 10 * cl < ct) continue;
      ds += out->dsum[TB_SMALL][k], ns_ += cs;
      da += out->dsum[TB_SMALL][k] + out->dsum[TB_LARGE][k], na += ct;
    }
    out->segregation_mixed = ns_ && na && da != 0 ? (ds / (double)ns_) / (da / (double)na) : NAN;
  }
  out->segregation =
      cnt[TB_SMALL] && nall && all != 0 ? out->depth[TB_SMALL] / (all / (double)nall) : NAN;
  out->segregation_core = cnt[TB_SMALL] && cnt[TB_LARGE] && rcore[TB_LARGE] > 0
                              ? (rcore[TB_SMALL] / (double)cnt[TB_SMALL]) /
                                    (rcore[TB_LARGE] / (double)cnt[TB_LARGE])
                              : NAN;
  tb_axial_mix mix;
  tb_axial_mix_measure(out->count[TB_SMALL], out->count[TB_LARGE], a->nslices, a->band_bin, L,
                       &mix);
  out->mixing_axial = mix.lacey, out->bands = mix.bands, out->band_wavelength = mix.wavelength;
  tb_flow_layer fl;
  tb_flow_layer_measure(a->n, out->fdep, out->fvt, half_ds, 2 * R, out->fbins, out->nflow, &fl);
  out->flow_thickness = fl.thickness, out->surface_velocity = fl.surface_velocity;
  memcpy(out->flow_profile, fl.profile, sizeof out->flow_profile);
}

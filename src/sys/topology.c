/* Machine topology and thread pinning through hwloc (see topology.h). The OpenMP runtime keeps its
 * worker threads between parallel regions, so pinning each team member once (from inside a
 * parallel region) holds for every later region with the same thread count. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/sys/topology.h"

#include <hdf5.h>
#include <hwloc.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "tumble/sys/consts.h"

#ifndef TUMBLE_C_FLAGS
#define TUMBLE_C_FLAGS "(not recorded)"
#endif

static long cache_kib(hwloc_topology_t t, hwloc_obj_type_t type) {
  hwloc_obj_t o = hwloc_get_obj_by_type(t, type, 0);
  return o && o->attr ? (long)(o->attr->cache.size / 1024) : 0;
}

int tb_topology_summary_get(tb_topology_summary *s) {
  memset(s, 0, sizeof *s);
  hwloc_topology_t t;
  if (hwloc_topology_init(&t) || hwloc_topology_load(t)) return -1;
  s->packages = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_PACKAGE);
  s->cores = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_CORE);
  s->pus = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_PU);
  s->numa_nodes = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_NUMANODE);
  s->l1d_kib = cache_kib(t, HWLOC_OBJ_L1CACHE);
  s->l2_kib = cache_kib(t, HWLOC_OBJ_L2CACHE);
  s->l3_kib = cache_kib(t, HWLOC_OBJ_L3CACHE);
  s->l3_count = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_L3CACHE);
  hwloc_obj_t pkg = hwloc_get_obj_by_type(t, HWLOC_OBJ_PACKAGE, 0);
  const char *model = pkg ? hwloc_obj_get_info_by_name(pkg, "CPUModel") : NULL;
  snprintf(s->cpu_model, sizeof s->cpu_model, "%s", model ? model : "unknown");
  for (size_t k = strlen(s->cpu_model); k > 0 && s->cpu_model[k - 1] == ' '; k--)
    s->cpu_model[k - 1] = '\0';
  if (s->cores == 0) s->cores = s->pus; /* some virtual machines report no cores */
  hwloc_topology_destroy(t);
  return 0;
}

static void print_tree(hwloc_topology_t t, hwloc_obj_t o, int depth, FILE *out) {
  char type[64], attr[256];
  hwloc_obj_type_snprintf(type, sizeof type, o, 0);
  hwloc_obj_attr_snprintf(attr, sizeof attr, o, " ", 0);
  fprintf(out, "  %*s%s", 2 * depth, "", type);
  if (o->os_index != (unsigned)-1 && o->type != HWLOC_OBJ_MACHINE)
    fprintf(out, " #%u", o->os_index);
  if (attr[0]) fprintf(out, " (%s)", attr);
  fprintf(out, "\n");
  for (hwloc_obj_t c = o->memory_first_child; c; c = c->next_sibling)
    print_tree(t, c, depth + 1, out);
  for (unsigned k = 0; k < o->arity; k++)
    print_tree(t, o->children[k], depth + 1, out);
}

void tb_topology_print(FILE *out) {
  hwloc_topology_t t;
  if (hwloc_topology_init(&t) || hwloc_topology_load(t)) {
    fprintf(out, "topology: hwloc could not load the topology\n");
    return;
  }
  tb_topology_summary s;
  tb_topology_summary_get(&s);
  fprintf(out, "topology: %s\n", s.cpu_model);
  fprintf(out, "topology: %d package(s), %d core(s), %d hardware thread(s), %d NUMA node(s)\n",
          s.packages, s.cores, s.pus, s.numa_nodes);
  fprintf(out, "topology: caches L1d %ld KiB, L2 %ld KiB, L3 %ld KiB x %d\n", s.l1d_kib, s.l2_kib,
          s.l3_kib, s.l3_count);
  print_tree(t, hwloc_get_root_obj(t), 0, out);
  hwloc_topology_destroy(t);
}

void tb_build_print(FILE *out) {
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  fprintf(out, "build: tumble %s, compiler %s\n", TUMBLE_VERSION, __VERSION__);
  fprintf(out, "build: flags %s\n", TUMBLE_C_FLAGS);
  fprintf(out, "build: OpenMP %d (max threads %d, procs %d)\n", _OPENMP, omp_get_max_threads(),
          omp_get_num_procs());
  const unsigned hv = hwloc_get_api_version();
  fprintf(out, "build: HDF5 %u.%u.%u (headers %d.%d.%d), hwloc API %u.%u.%u (headers %d.%d.%d)\n",
          maj, min, rel, H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE, hv >> 16, (hv >> 8) & 0xff,
          hv & 0xff, HWLOC_API_VERSION >> 16, (HWLOC_API_VERSION >> 8) & 0xff,
          HWLOC_API_VERSION & 0xff);
  fprintf(out, "build: the same bits on every path (no FMA contraction; tests/test_golden.c)\n");
}

int tb_bind_parse(const char *s) {
  if (strcmp(s, "cores") == 0) return TB_BIND_CORES;
  if (strcmp(s, "none") == 0) return TB_BIND_NONE;
  return -1;
}

static int bind_to(hwloc_topology_t t, hwloc_const_cpuset_t set) {
  return hwloc_set_cpubind(t, set, HWLOC_CPUBIND_THREAD);
}

int tb_topology_bind_threads(int nthreads, int mode, char *report, size_t len, int *analysis_core) {
  if (analysis_core) *analysis_core = -1;
  hwloc_topology_t t;
  if (hwloc_topology_init(&t) || hwloc_topology_load(t)) {
    snprintf(report, len, "none (hwloc could not load the topology)");
    return -1;
  }
  int ncores = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_CORE);
  const hwloc_obj_type_t unit = ncores > 0 ? HWLOC_OBJ_CORE : HWLOC_OBJ_PU;
  if (ncores <= 0) ncores = hwloc_get_nbobjs_by_type(t, HWLOC_OBJ_PU);
  int failed = 0;
  if (mode == TB_BIND_NONE) { /* undo any earlier pinning: every thread may run anywhere */
    hwloc_const_cpuset_t all = hwloc_topology_get_allowed_cpuset(t);
#pragma omp parallel num_threads(nthreads) reduction(+ : failed)
    failed += bind_to(t, all) != 0;
    snprintf(report, len, "none (%d threads free to migrate)", nthreads);
  } else {
    int used[4096];
    const int nt = nthreads < 4096 ? nthreads : 4096;
#pragma omp parallel num_threads(nthreads) reduction(+ : failed)
    {
      const int k = omp_get_thread_num();
      hwloc_obj_t core = hwloc_get_obj_by_type(t, unit, (unsigned)(k % ncores));
      hwloc_bitmap_t set = hwloc_bitmap_dup(core->cpuset);
      hwloc_bitmap_singlify(set); /* one hardware thread of the core */
      failed += bind_to(t, set) != 0;
      if (k < nt) used[k] = hwloc_bitmap_first(set);
      hwloc_bitmap_free(set);
    }
    size_t at = (size_t)snprintf(report, len, "cores:");
    for (int k = 0; k < nt && at < len; k++)
      at += (size_t)snprintf(report + at, len - at, "%s t%d->core %d (PU %d)", k ? "," : "", k,
                             k % ncores, used[k]);
    if (nthreads > ncores && at < len)
      at += (size_t)snprintf(report + at, len - at, " [%d threads on %d cores: oversubscribed]",
                             nthreads, ncores);
    if (nthreads < ncores) {
      if (analysis_core) *analysis_core = ncores - 1;
      if (at < len) snprintf(report + at, len - at, "; analysis -> core %d", ncores - 1);
    } else if (at < len) {
      snprintf(report + at, len - at, "; analysis shares the compute cores (no core free)");
    }
  }
  hwloc_topology_destroy(t);
  if (failed) {
    size_t at = strlen(report);
    if (at < len) snprintf(report + at, len - at, " [binding failed on %d thread(s)]", failed);
    return -1;
  }
  return 0;
}

int tb_topology_bind_self_to_core(int core) {
  hwloc_topology_t t;
  if (hwloc_topology_init(&t) || hwloc_topology_load(t)) return -1;
  hwloc_obj_t o = hwloc_get_obj_by_type(t, HWLOC_OBJ_CORE, (unsigned)core);
  int rc = o ? bind_to(t, o->cpuset) : -1;
  hwloc_topology_destroy(t);
  return rc ? -1 : 0;
}

/* The machine as hwloc sees it (packages, cores, hardware threads, caches, NUMA nodes) and the
 * pinning of the OpenMP compute threads: one per core, keeping a core for the analysis thread when
 * one is free. The pinning used is written into a report string for every figure printed. */
#ifndef TUMBLE_TOPOLOGY_H
#define TUMBLE_TOPOLOGY_H

#include <stdio.h>

typedef enum { TB_BIND_NONE = 0, TB_BIND_CORES = 1 } tb_bind_mode;

typedef struct tb_topology_summary {
  int packages, cores, pus, numa_nodes;
  long l1d_kib, l2_kib, l3_kib; /* per instance, 0 when not reported */
  int l3_count;
  char cpu_model[128];
} tb_topology_summary;

/* Fill the summary; returns 0, or -1 when hwloc cannot load the topology. */
int tb_topology_summary_get(tb_topology_summary *t);
/* Print the topology (tree of packages, NUMA nodes, caches, cores, PUs) and the build. */
void tb_topology_print(FILE *out);
void tb_build_print(FILE *out);
/* Parse "cores" or "none"; returns -1 on anything else. */
int tb_bind_parse(const char *s);
/* Pin the compute threads of the next parallel regions (nthreads of them) for mode and describe
 * what was done in report ("none", or "cores: thread 0 -> core 0 (PU 0), ...; analysis -> core 2").
 * *analysis_core is the core left free for an analysis thread, or -1. Call it again after the
 * thread count changes. Returns 0, or -1 when pinning failed (report says why; threads run
 * unpinned). */
int tb_topology_bind_threads(int nthreads, int mode, char *report, size_t len, int *analysis_core);
/* Pin the calling thread to a core (the analysis thread); returns 0 or -1. */
int tb_topology_bind_self_to_core(int core);

#endif

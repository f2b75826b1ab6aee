/* tumble info: the machine's topology as hwloc sees it and how this binary was built. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "cli.h"
#include "tumble/engine/isa.h"
#include "tumble/sys/topology.h"

int tb_cmd_info(int argc, char **argv) {
  (void)argc, (void)argv;
  tb_topology_print(stdout);
  tb_build_print(stdout);
  const char *names[TB_ISA_MAX];
  int runs[TB_ISA_MAX];
  const int np = tb_isa_paths(names, runs);
  printf("vector path: %s, %s\n", tb_isa_name(), tb_isa_what());
  printf("vector paths: this binary has");
  for (int k = 0; k < np; k++) printf(" %s%s", names[k], runs[k] ? "" : " (not on this CPU)");
  printf(np > 1 ? "; the best this CPU runs is taken, TUMBLE_ISA=NAME chooses another\n"
                : " (one path: built with TUMBLE_ARCH set, or not for x86-64)\n");
  char pin[1024];
  int ac;
  tb_topology_bind_threads(1, TB_BIND_NONE, pin, sizeof pin, &ac);
  printf("pinning: default none; --bind cores pins compute threads one per core and keeps the last "
         "core for the analysis thread when one is free\n");
  return 0;
}

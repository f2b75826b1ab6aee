/* tumble info: the machine's topology as hwloc sees it and how this binary was built. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "cli.h"
#include "tumble/sys/topology.h"

int tb_cmd_info(int argc, char **argv) {
  (void)argc, (void)argv;
  tb_topology_print(stdout);
  tb_build_print(stdout);
  char pin[1024];
  int ac;
  tb_topology_bind_threads(1, TB_BIND_NONE, pin, sizeof pin, &ac);
  printf("pinning: default none; --bind cores pins compute threads one per core and keeps the last "
         "core for the analysis thread when one is free\n");
  return 0;
}

/* Constants shared by the layers: pi, and the version a file reports when it is compiled without
 * the build's definition (CMake sets TUMBLE_VERSION from the project's version for every target;
 * the fallback keeps a file compiled by hand, or by a tool such as a fuzzer's driver, buildable).
 */
#ifndef TUMBLE_CONSTS_H
#define TUMBLE_CONSTS_H

#define TB_PI 3.14159265358979323846

#ifndef TUMBLE_VERSION
#define TUMBLE_VERSION "0.1.0"
#endif

/* The engine's bits: changed whenever a change of the engine (a summation order, a law's
 * arithmetic) changes the bits a run computes, as test_golden's stored checksums do. An output
 * records it ("engine_bits"), and a continued output whose rows were begun by other bits says
 * from which sample on the bits changed ("bits_changed"; io/output.c). */
#define TB_ENGINE_BITS "2026-12-21: cells by layer, tile colour, Morton (issue 34)"

#endif

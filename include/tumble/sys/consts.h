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

#endif

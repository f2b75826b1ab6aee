cmake_minimum_required(VERSION 3.25)
project(tumble VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3")
# The engine's kernels are built for three x86-64 levels and chosen at run time (isa.h): one binary
# for every x86-64 CPU. TUMBLE_ARCH=VALUE builds everything with -march=VALUE instead (native: for
# this machine alone; x86-64-v3: one AVX2 path, ...), one path and no choice; TUMBLE_NATIVE=ON is
# short for TUMBLE_ARCH=native. The bits are the same either way (tests/test_golden.c).
set(TUMBLE_ARCH "" CACHE STRING "One vector path, -march=VALUE (native, x86-64-v3, ...); empty: every x86-64 level's kernels, chosen at run time")
option(TUMBLE_NATIVE "Short for TUMBLE_ARCH=native" OFF)
if(TUMBLE_NATIVE AND NOT TUMBLE_ARCH)
  set(TUMBLE_ARCH native)
endif()
# e.g. -DTUMBLE_SANITIZE=address,undefined (.ci/run builds and tests this way too)
set(TUMBLE_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=...), empty for none")
option(TUMBLE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)
if(TUMBLE_FUZZ AND NOT TUMBLE_SANITIZE)
  set(TUMBLE_SANITIZE "fuzzer-no-link,address,undefined")
endif()
if(TUMBLE_SANITIZE)
  add_compile_options(-fsanitize=${TUMBLE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=${TUMBLE_SANITIZE})
endif()

find_package(OpenMP REQUIRED COMPONENTS C)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWLOC REQUIRED IMPORTED_TARGET hwloc)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

# What every object of the library is compiled with, and links (an interface, shared by the
# library and the kernels' per-path copies).
find_package(Threads REQUIRED)
add_library(tumble_flags INTERFACE)
target_include_directories(tumble_flags INTERFACE include ${HDF5_C_INCLUDE_DIRS})
# No fused multiply-add unless written: every vector path (AVX-512, AVX2, baseline) then computes
# each pair with the same IEEE operations, so a run continues bit for bit on another host
# (tests/test_golden.c holds one set of checksums for every path)
target_compile_options(tumble_flags INTERFACE -Wall -Wextra -ffp-contract=off)
if(TUMBLE_ARCH)
  target_compile_options(tumble_flags INTERFACE -march=${TUMBLE_ARCH})
endif()
target_compile_definitions(tumble_flags INTERFACE TUMBLE_VERSION="${PROJECT_VERSION}")
target_link_libraries(tumble_flags INTERFACE OpenMP::OpenMP_C PkgConfig::INIH PkgConfig::HWLOC m
  ${HDF5_C_LIBRARIES} Threads::Threads)

# The kernels the vector unit sets the speed of (isa.h): one copy per x86-64 level where the
# choice is made at run time, else compiled into the library like the rest.
set(TUMBLE_KERNELS src/engine/grains.c src/engine/neighbor.c src/engine/pairs.c
  src/engine/sweep.c src/engine/walls.c)
set(TUMBLE_DISPATCH OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT TUMBLE_ARCH)
  set(TUMBLE_DISPATCH ON)
endif()
set(TUMBLE_PATH_FLAGS "")
set(TUMBLE_KERNEL_OBJECTS "")
if(TUMBLE_DISPATCH)
  foreach(path "x86-64:_x86_64" "x86-64-v3:_v3" "x86-64-v4:_v4")
    string(REPLACE ":" ";" ps ${path})
    list(GET ps 0 arch)
    list(GET ps 1 suffix)
    add_library(tumble_kernels${suffix} OBJECT ${TUMBLE_KERNELS})
    target_link_libraries(tumble_kernels${suffix} PRIVATE tumble_flags)
    target_compile_definitions(tumble_kernels${suffix} PRIVATE TB_ISA_SUFFIX=${suffix})
    target_compile_options(tumble_kernels${suffix} PRIVATE -march=${arch}
      "SHELL:-include ${CMAKE_SOURCE_DIR}/include/tumble/engine/isa_rename.h")
    list(APPEND TUMBLE_KERNEL_OBJECTS $<TARGET_OBJECTS:tumble_kernels${suffix}>)
  endforeach()
  set(TUMBLE_PATH_FLAGS " (kernels: -march=x86-64, x86-64-v3, x86-64-v4, chosen at run time)")
  set(TUMBLE_CORE_KERNELS ${TUMBLE_KERNEL_OBJECTS})
else()
  set(TUMBLE_CORE_KERNELS ${TUMBLE_KERNELS})
endif()

# The layers (docs/architecture.md), each calling only those before it (tools/layer_check.py):
# sys (errors, topology, constants, fault hooks), model (the profile's parameters), contact (the
# laws as parts), engine (grains, the scene, cells, list, kernels, schedule, the step driver), io
# (HDF5 helpers, output, checkpoints, beds) and analysis (in-situ sampling, tumble analyze), run
# (one run's driver, the derived table of tumble check), cli.
add_library(tumble_core STATIC
  src/sys/error.c src/sys/topology.c
  src/model/params.c
  src/contact/laws.c
  src/engine/scene.c src/engine/cells.c src/engine/schedule.c src/engine/tiles.c src/engine/sim.c src/engine/isa.c
  src/engine/drum.c
  ${TUMBLE_CORE_KERNELS}
  src/io/h5.c src/io/schema.c src/io/output.c src/io/checkpoint.c src/io/bed.c
  src/analysis/sample.c src/analysis/insitu.c src/analysis/snapring.c src/analysis/bedstate.c
  src/analysis/record.c src/analysis/quantities.c src/analysis/mixing.c src/analysis/flow.c src/analysis/diffusion.c src/analysis/theory.c
  src/analysis/windows.c
  src/run/drive.c src/run/derived.c)
target_link_libraries(tumble_core PUBLIC tumble_flags)
if(TUMBLE_DISPATCH)
  set_source_files_properties(src/engine/isa.c PROPERTIES COMPILE_DEFINITIONS TB_ISA_DISPATCH)
elseif(TUMBLE_ARCH)
  set_source_files_properties(src/engine/isa.c PROPERTIES COMPILE_DEFINITIONS
    "TB_ISA_ONE=\"${TUMBLE_ARCH}\"")
endif()
# sqrt without errno, so that the contact-law loops vectorise (results unchanged: sqrt is exact);
# the walls' batch (tb_walls_grains) also without trapping math, so that the AVX2 path can compute
# its masked lanes' divisions instead of branching around them (no value changes: test_golden,
# test_walls_batch)
set_source_files_properties(src/engine/pairs.c PROPERTIES COMPILE_OPTIONS -fno-math-errno)
set_source_files_properties(src/engine/walls.c PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
string(TOUPPER "${CMAKE_BUILD_TYPE}" TUMBLE_BT)
set_source_files_properties(src/sys/topology.c PROPERTIES COMPILE_DEFINITIONS
  "TUMBLE_C_FLAGS=\"${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${TUMBLE_BT}} $<$<BOOL:${TUMBLE_ARCH}>:-march=${TUMBLE_ARCH}> -fopenmp${TUMBLE_PATH_FLAGS}\"")

add_executable(tumble src/cli/main.c src/cli/common.c src/cli/check.c src/cli/run.c
  src/cli/info.c src/cli/bench.c src/cli/export.c src/cli/analyze.c src/cli/ensemble.c
  src/cli/init.c)
target_link_libraries(tumble PRIVATE tumble_core)
target_compile_definitions(tumble PRIVATE TUMBLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

enable_testing()
add_subdirectory(tests)
if(TUMBLE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installing (cmake --install build, or the .deb below): the binary, the scripts it and its users
# run (analyze finds analyze_plots.py beside the binary, BINDIR/../share/tumble/scripts), the
# shipped profiles, the man page made from the binary's own --help, and the user's documents.
include(GNUInstallDirs)
install(TARGETS tumble RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES scripts/analyze_plots.py scripts/plot_demo.py scripts/paper_figures.py
  scripts/slurm-array.sh scripts/render.py tools/compact_record.py tools/check_output.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/tumble/scripts)
install(DIRECTORY profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumble/profiles
  FILES_MATCHING PATTERN "*.ini")
install(FILES README.md LICENSE CHANGELOG.md CITATION.cff docs/output.md docs/architecture.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
find_program(TUMBLE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TUMBLE_PYTHON3)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/tumble.1
    COMMAND ${TUMBLE_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/make_man.py $<TARGET_FILE:tumble>
      ${CMAKE_BINARY_DIR}/tumble.1
    DEPENDS tumble ${CMAKE_SOURCE_DIR}/tools/make_man.py
    COMMENT "the man page from tumble --help")
  add_custom_target(man ALL DEPENDS ${CMAKE_BINARY_DIR}/tumble.1)
  install(FILES ${CMAKE_BINARY_DIR}/tumble.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# A Debian package: cpack --config build/CPackConfig.cmake (scripts/package.sh builds, installs
# and tries it). The default build runs on every x86-64 CPU (its kernels chosen at run time); one
# made with TUMBLE_ARCH=native runs only on CPUs like the build machine's.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tumble)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "tumble developers <tumble@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEM simulator of grains in a horizontal rotating drum")
set(CPACK_PACKAGE_DESCRIPTION "tumble simulates grains in a rotating drum (OpenMP, HDF5, hwloc), reproducibly bit for bit, with the axial-diffusion analysis of Taberlet and Richard built in.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-h5py, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_LICENSE BSD-3-Clause)
include(CPack)

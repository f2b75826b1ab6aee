# Tests are found by name: every tests/test_*.c is one executable and one ctest.
# GOMP_SPINCOUNT=1000, as tumble sets for itself (main.c): libgomp's default spins 300 000 times at
# each barrier, and a 2-thread test sharing its cores with other work (a long run beside the suite)
# then crawls (test_hard: 18 s alone, past ctest's 600 s beside two runs). The bits do not depend on
# the wait policy.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tumble_core)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000")
endforeach()
# test_schema checks that docs/output.md names every field of the output's schema.
target_compile_definitions(test_schema PRIVATE TUMBLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The analytic single-contact cases have one to a few grains: a second thread only adds barrier
# waits (and, on a loaded machine, spinning), so they run on one. The parallel paths are covered by
# test_determinism, test_neighbor, test_sort, test_rest and the command-line tests.
# The mirror test compares beds, not thread counts (test_determinism does that); one thread keeps
# its steps-at-a-time biased run cheap on a loaded machine.
set_tests_properties(test_impact test_energy test_sliding test_wall_carry test_laws test_mirror
  test_plates PROPERTIES
  ENVIRONMENT "OMP_NUM_THREADS=1;GOMP_SPINCOUNT=1000")
# Command-line tests (bad input, demo scene) run the built program through a shell script.
add_test(NAME cli_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# Output, checkpoint and restart of tumble run (HDF5, SWMR, SIGKILL/SIGTERM).
add_test(NAME cli_restart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_restart.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
add_test(NAME cli_kill COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_kill.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
add_test(NAME cli_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_demo.sh $<TARGET_FILE:tumble> ${CMAKE_SOURCE_DIR})
# tumble bench: the settled-bed cache (state file) and the JSON report.
add_test(NAME cli_bench COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# tumble export and run --from (bed.c): LAMMPS data files, snapshots and checkpoints as beds.
add_test(NAME cli_export COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_export.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# tumble analyze on real outputs: refusals, the demo's alpha and D, JSON, figures, a live file.
add_test(NAME cli_output_schema COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_schema.sh
  $<TARGET_FILE:tumble> ${CMAKE_SOURCE_DIR})
add_test(NAME cli_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_slurm.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
add_test(NAME cli_ensemble COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_ensemble.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
add_test(NAME cli_analyze COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_analyze.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# Bad input generated from the parameter table (tumble check --keys): every key, every kind of error.
add_test(NAME cli_bad_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_table.py $<TARGET_FILE:tumble>)
# Faults: an injected NaN, SIGKILL then h5dump, an unwritable output, a full disk mid-run.
add_test(NAME cli_faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_faults.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# Hard scenes through run, output and analyze: one grain, no small grains, a drum filled to 95 %.
add_test(NAME cli_hard COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_hard.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# ParaView on a run's .xmf (OpenDataFile: the grains, their arrays, the snapshots as time steps) and
# scripts/render.py's pictures; skipped (exit 77) where ParaView (pvbatch, pvpython) is not installed.
add_test(NAME cli_render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_render.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_render PROPERTIES SKIP_RETURN_CODE 77)
# tumble init: a commented profile that passes check; long lines in profiles.
add_test(NAME cli_init COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_init.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# The vector path chosen at run time: info names the CPU's best, TUMBLE_ISA each, refusals.
add_test(NAME cli_isa COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_isa.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# Damaged, foreign and other-version checkpoints refused (format version, checksum, values).
add_test(NAME cli_checkpoint COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_checkpoint.sh $<TARGET_FILE:tumble>
  ${CMAKE_SOURCE_DIR})
# The history laws through the same checks: Hertz with the tangential spring (per-contact state
# carried across rebuilds, reorders, thread counts and restarts).
add_test(NAME test_determinism_history COMMAND test_determinism contact.normal=hertz contact.tangential=spring)
add_test(NAME test_restart_history COMMAND test_restart contact.normal=hertz contact.tangential=spring)
add_test(NAME test_determinism_poly COMMAND test_determinism grains.polydispersity=0.05 run.max_overlap=0.2)
# every law on 1, 2, 3 and 7 threads (the paper's: test_determinism; Hertz-Mindlin: _history)
add_test(NAME test_determinism_spring COMMAND test_determinism contact.tangential=spring)
add_test(NAME test_determinism_hertz COMMAND test_determinism contact.normal=hertz)
set_tests_properties(test_determinism_spring test_determinism_hertz PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000")
set_tests_properties(test_determinism_poly PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000")
add_test(NAME test_mirror_history COMMAND test_mirror contact.normal=hertz contact.tangential=spring)
set_tests_properties(test_mirror_history PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;GOMP_SPINCOUNT=1000")
set_tests_properties(test_determinism_history test_restart_history PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;GOMP_SPINCOUNT=1000")
# the tiled schedule (engine/tiles.h) through a restart: its units are rows of the list, which the
# checkpoint's restore rebuilds (a bug found this way: the restart's bits differed on 2 threads)
add_test(NAME test_restart_tiles COMMAND test_restart)
set_tests_properties(test_restart_tiles PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=3;GOMP_SPINCOUNT=1000;TUMBLE_SCHEDULE=tiles")
# The schedule for 1-64 threads on every shipped scene (their beds built, not run)
target_compile_definitions(test_schedule PRIVATE TUMBLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_definitions(test_scene PRIVATE TUMBLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(test_schedule PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;GOMP_SPINCOUNT=1000")
# The repository keeps only the figures its pages embed (results/README.md; skipped outside git)
add_test(NAME docs_figures COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/docs_figures.py)
set_tests_properties(docs_figures PROPERTIES SKIP_RETURN_CODE 77)
# A mixture set by its fill and volume fractions: the counts, and the fill after a rotation.
add_test(NAME cli_fill COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_fill.sh $<TARGET_FILE:tumble> ${CMAKE_SOURCE_DIR})
# The rolling part against LAMMPS's rolling sds on one grain (skipped where lmp is not installed).
add_test(NAME lammps_rolling COMMAND ${CMAKE_SOURCE_DIR}/bench/lammps_rolling.sh $<TARGET_FILE:tumble>)
set_tests_properties(lammps_rolling PROPERTIES SKIP_RETURN_CODE 77)
# scripts/scenes_report.py's verdicts for claims 2, 3 and 7 on profiles of known kurtosis
add_test(NAME report_rules COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_rules.py ${CMAKE_SOURCE_DIR})
# scripts/spread_cause.py on walkers whose answer is known (free, moved by a field, a mixture)
add_test(NAME spread_cause COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/spread_cause.py ${CMAKE_SOURCE_DIR})
# No comment or current document names a file the tree no longer has (tools/stale_names.py)
add_test(NAME stale_names COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/stale_names.py
  ${CMAKE_SOURCE_DIR})
# The house's rules on the built objects: no call or include circle, layers call only downwards
add_test(NAME layer_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/layer_check.py
  ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
# ctest -j N (scripts/test.sh, sanitize.sh): a test that runs two threads or two processes takes
# two of the N slots, so that a 2-core host runs it alone (the test binaries spin at barriers: two
# such tests on two cores slow each other many times over) and runs the one-thread tests in pairs.
set_tests_properties(test_analyze test_bed test_contact_parts test_determinism
  test_determinism_history test_determinism_poly test_determinism_spring test_determinism_hertz
  test_drive test_golden test_hard test_neighbor test_rest test_restart test_restart_history
  test_scene test_sort cli_demo cli_hard cli_kill cli_restart cli_bench cli_ensemble
  PROPERTIES PROCESSORS 2)
# Their cost, so that ctest -j starts the longest first on a fresh clone (no timings stored yet):
# seconds under ASan + UBSan on the 2-core Zen 5 VM (scripts/sanitize.sh step 1), where the two
# longest, run side by side, set the suite's length.
foreach(t cli_analyze:130 cli_faults:100 test_hard:60 cli_demo:40 test_analyze:40 cli_ensemble:30
    cli_hard:28 cli_checkpoint:20 cli_bad_table:20)
  string(REPLACE ":" ";" tc ${t})
  list(GET tc 0 name)
  list(GET tc 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()

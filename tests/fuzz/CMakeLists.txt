# libFuzzer targets (clang only: configure with CC=clang -DTUMBLE_FUZZ=ON; scripts/fuzz.sh does it).
# The library is built with -fsanitize=fuzzer-no-link,address,undefined (TUMBLE_SANITIZE, set by
# the top-level CMakeLists when TUMBLE_FUZZ is on); each target links libFuzzer's main.
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tumble_core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

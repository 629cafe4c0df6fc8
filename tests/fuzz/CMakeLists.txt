# libFuzzer harnesses (configure with CC=clang -DDS_FUZZ=ON; scripts/ci-fuzz.sh runs each briefly,
# bench/fuzz-campaign for longer). Every library and CLI object is built with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt) so crashes and UB are found.
#
# Adding a harness for a new parser is one file:
#   1. tests/fuzz/fuzz_NAME.c defining
#        int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
#      that feeds data to the parser (fuzz_common.h: fuzz_string for a NUL-terminated copy, fuzz_file for
#      readers that take a path, fuzz_names_system_file to skip inputs naming /dev, /proc, /sys) and
#      frees what it got; call abort() on a broken invariant (e.g. a round trip that does not read back);
#   2. a few seed inputs, one per file, in tests/fuzz/corpus/NAME/ (valid examples and near misses).
# Nothing else: the glob below builds fuzz_NAME, and both scripts run every harness they find.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
file(GLOB cli_fuzz_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
list(REMOVE_ITEM cli_fuzz_srcs ${PROJECT_SOURCE_DIR}/cli/main.c)
# The command-line parser as a library for the harnesses that fuzz it (everything in cli/ but main).
add_library(ds_fuzz_cli STATIC ${cli_fuzz_srcs})
target_compile_definitions(ds_fuzz_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(ds_fuzz_cli PUBLIC dampspec_io)
if(TARGET dampspec_serve)
  target_link_libraries(ds_fuzz_cli PUBLIC dampspec_serve)
endif()
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ds_fuzz_cli)
endforeach()

# Golden CLI runs (tests/cli): each case is tests/cli/cases/<name>.* and becomes the ctest test cli_<name>
# (label "cli"). A new case needs no CMake edit: drop its files in cases/ and re-run cmake.
#
#   <name>.args           REQUIRED. The arguments after `dampspec`, e.g. `modes --model quarter1 --json`.
#                         Words split on white space; '...' or "..." quote; a line starting with # is a
#                         comment. @DATA@ = the tests/ folder (for input files: @DATA@/ref/dyno.csv),
#                         @OUT@ = this case's scratch folder (emptied before each run: --csv @OUT@/x.csv),
#                         @CASES@ = the cases/ folder.
#   <name>.status         expected exit status (default 0). A non-zero status also requires stderr to be
#                         exactly one line starting "dampspec: error: ".
#   <name>.expected.json  stdout must be one JSON value; every key here must be there with an equal value
#                         (objects: extra keys in the output are allowed, keys starting with "_" here are
#                         notes such as "_provenance" and are skipped; arrays: same length, element by
#                         element; numbers: |actual - expected| <= rtol |expected| + atol; strings, booleans
#                         and null exactly).
#   <name>.tol            tolerances, one per line ('#' comments): `rtol 1e-9` and `atol 0` are the defaults;
#                         `at PATH rtol R [atol A]` or `at PATH atol A [rtol R]` override them for a JSON path prefix
#                         such as `metrics.body.settling_time` or `modes[1]` (the longest match wins).
#                         What a rule leaves out is the default above it. Numbers must be >= 0; a line
#                         outside this grammar fails the case (`dampspec_golden --self-test` checks it).
#                         Say on each line why the tolerance is what it is.
#   <name>.stderr         each non-comment line must occur in stderr (and allows stderr output on success).
#   <name>.stdout         each non-comment line must occur in stdout (text output).
#   <name>.exists         each line is a path (with @OUT@) that must exist after the run.
#   <name>.absent         each line is a path that must NOT exist after the run (no half-written output).
#   <name>.contains       lines `PATH :: TEXT`: the file at PATH must contain TEXT exactly (CSV headers).
# Always checked: no NaN or Inf as a word on stdout; on success, empty stderr unless <name>.stderr exists.
# Expected numbers come from independent computations (closed forms, polynomial roots): the scripts in
# tests/ref/gen/ write them, with their provenance in a "_provenance" key. To see every expected number
# fail once: python3 tests/cli/perturb.py BUILD_DIR [CASE_PREFIX] (lists perturbations that still pass);
# the measured agreement: python3 tests/cli/deviation.py BUILD_DIR [CASE_PREFIX].
add_executable(dampspec_golden golden.c)
target_compile_options(dampspec_golden PRIVATE ${DS_WARNINGS})
target_compile_definitions(dampspec_golden PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(dampspec_golden PRIVATE PkgConfig::JANSSON m)

add_test(NAME cli_golden_self_test COMMAND dampspec_golden --self-test)
set_tests_properties(cli_golden_self_test PROPERTIES LABELS cli)

file(GLOB golden_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.args)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/out)
foreach(args ${golden_cases})
  get_filename_component(name ${args} NAME_WE)
  add_test(NAME cli_${name}
           COMMAND dampspec_golden $<TARGET_FILE:dampspec> ${CMAKE_CURRENT_SOURCE_DIR}/cases ${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_BINARY_DIR}/out/${name})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli)
endforeach()

# A default `dampspec run` writes under 5 MB (full-rate histories and SVG only when asked): measured on the
# folder the golden case run_default leaves behind.
find_program(DS_PYTHON3_CLI NAMES python3)
if(DS_PYTHON3_CLI)
  set_tests_properties(cli_run_default PROPERTIES FIXTURES_SETUP default_run_folder)
  add_test(NAME cli_run_default_under_5mb
           COMMAND ${DS_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/folder_size.py ${CMAKE_CURRENT_BINARY_DIR}/out/run_default/out 5000000)
  set_tests_properties(cli_run_default_under_5mb PROPERTIES LABELS cli FIXTURES_REQUIRED default_run_folder)
endif()

# Every option a command's --help lists is one it takes (no `match --csv` listed and then refused).
if(DS_PYTHON3_CLI)
  add_test(NAME cli_help_lists_only_taken_options
           COMMAND ${DS_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/help_options.py $<TARGET_FILE:dampspec>)
  add_test(NAME cli_help_options_self_test
           COMMAND ${DS_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/help_options.py --self-test $<TARGET_FILE:dampspec>)
  set_tests_properties(cli_help_lists_only_taken_options cli_help_options_self_test PROPERTIES LABELS cli)
endif()

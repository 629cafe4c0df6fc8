# Allocation-failure injection (label "alloc"): the LD_PRELOAD shim failalloc.c fails the N-th
# allocation made by dampspec's own code (and GSL, jansson, libyaml) for every N of a small case of
# each command; run.sh classifies every outcome (see its head). Not under the sanitizers: ASan
# replaces malloc itself.
# Opt-in (-DDS_ALLOC_TESTS=ON, scripts/ci-alloc.sh) until `run` passes: its study loader reports a
# failed allocation as a YAML syntax error and its report commits the folder before the check.
option(DS_ALLOC_TESTS "register the allocation-failure injection tests (label alloc)" OFF)
if(DS_SANITIZE OR NOT DS_ALLOC_TESTS)
  return()
endif()
add_library(ds_failalloc MODULE failalloc.c)
target_compile_options(ds_failalloc PRIVATE -Wall -Wextra -O1)
target_link_libraries(ds_failalloc PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(ds_failalloc PROPERTIES PREFIX "")

set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
# name | stride | the command line (small cases: every allocation is failed once, one process each)
function(ds_alloc_test name stride)
  add_test(NAME alloc_${name}
           COMMAND ${run} $<TARGET_FILE:ds_failalloc> $<TARGET_FILE:dampspec> ${name} -- ${ARGN})
  set_tests_properties(alloc_${name} PROPERTIES LABELS alloc ENVIRONMENT "DS_ALLOC_STRIDE=${stride}"
                       TIMEOUT 900)
endfunction()
ds_alloc_test(simulate_step 1 simulate --step 0.05 --duration 0.5 --rate 200)
ds_alloc_test(simulate_json 1 simulate --step 0.05 --duration 0.5 --rate 200 --json --csv ch.csv)
ds_alloc_test(sweep 1 sweep --sweep 1:3:2 --velocity 0.1 --rate 50 --bands 1:3)
ds_alloc_test(sweep_json 1 sweep --sweep 1:3:2 --velocity 0.1 --rate 50 --bands 1:3 --json)
ds_alloc_test(doe 1 doe --rebound 3000,1200,0.1 --sweep 1:3:2 --velocity 0.1 --rate 50 --factor ls=2000:3000
              --factor hs=800:1200 --threads 2 --response body_displacement.time_rms@1:3 --json)
ds_alloc_test(match 1 match --method 2dof --new-ms 500)
ds_alloc_test(match_json 1 match --new-ms 500 --json)
# One `dampspec run` takes about half a second (the report starts the font stack for its SVG plots):
# every 10th N here; DS_ALLOC_ALL=1 in the environment runs every one.
ds_alloc_test(run 10 run ${CMAKE_CURRENT_SOURCE_DIR}/tiny.yaml -o out --quiet)

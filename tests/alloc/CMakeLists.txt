# Allocation-failure injection (label "alloc"): the LD_PRELOAD shim failalloc.c fails the N-th
# allocation made by dampspec's own code (and GSL, jansson, libyaml) for every N of a small case of
# each command; run.sh classifies every outcome (see its head). Not under the sanitizers: ASan
# replaces malloc itself.
# Opt-in (-DDS_ALLOC_TESTS=ON): scripts/ci-alloc.sh, called from scripts/check, builds and runs them and
# prints the outcome table (tests/alloc/table.sh).
option(DS_ALLOC_TESTS "register the allocation-failure injection tests (label alloc)" OFF)
if(DS_SANITIZE OR NOT DS_ALLOC_TESTS)
  return()
endif()
add_library(ds_failalloc MODULE failalloc.c)
target_compile_options(ds_failalloc PRIVATE -Wall -Wextra -O1)
target_link_libraries(ds_failalloc PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(ds_failalloc PROPERTIES PREFIX "")

set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
# name | shards | the command line (small cases: every allocation is failed once, one process each; a
# command with K shards is K tests alloc_NAME_I that each fail every K-th N)
function(ds_alloc_test name shards)
  math(EXPR last "${shards} - 1")
  foreach(i RANGE ${last})
    set(test alloc_${name})
    if(shards GREATER 1)
      set(test alloc_${name}_${i})
    endif()
    add_test(NAME ${test}
             COMMAND ${run} $<TARGET_FILE:ds_failalloc> $<TARGET_FILE:dampspec> ${name} -- ${ARGN})
    set_tests_properties(${test} PROPERTIES LABELS alloc ENVIRONMENT "DS_ALLOC_SHARD=${i}/${shards}"
                         TIMEOUT 1200)
  endforeach()
endfunction()
ds_alloc_test(simulate_step 1 simulate --step 0.05 --duration 0.5 --rate 200)
ds_alloc_test(simulate_json 1 simulate --step 0.05 --duration 0.5 --rate 200 --json --csv ch.csv)
ds_alloc_test(sweep 1 sweep --sweep 1:3:2 --velocity 0.1 --rate 50 --bands 1:3)
ds_alloc_test(sweep_json 1 sweep --sweep 1:3:2 --velocity 0.1 --rate 50 --bands 1:3 --json)
ds_alloc_test(doe 1 doe --rebound 3000,1200,0.1 --sweep 1:3:2 --velocity 0.1 --rate 50 --factor ls=2000:3000
              --factor hs=800:1200 --threads 2 --response body_displacement.time_rms@1:3 --json)
ds_alloc_test(match 1 match --method 2dof --new-ms 500)
ds_alloc_test(match_json 1 match --new-ms 500 --json)
# One `dampspec run` takes a quarter to half a second (the report draws its pole map through the font
# stack): every N, in 4 shards that run side by side.
ds_alloc_test(run 4 run ${CMAKE_CURRENT_SOURCE_DIR}/tiny.yaml -o out --quiet)

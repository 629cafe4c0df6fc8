# The Octave MEX gateway (octave/dampspec_mex.c; the same source builds as a MATLAB MEX with `mex`) built
# into build/octave/dampspec.mex with mkoctfile (Debian octave-dev), and its test registered with ctest
# (octave_mex, label "bindings"). Without mkoctfile and octave-cli it is skipped with a message.
find_program(DS_MKOCTFILE mkoctfile)
find_program(DS_OCTAVE_CLI octave-cli)
if(NOT DS_MKOCTFILE OR NOT DS_OCTAVE_CLI)
  message(STATUS "octave: mkoctfile or octave-cli not found (Debian octave-dev): the MEX gateway is not built")
  return()
endif()
set(ds_mex ${CMAKE_CURRENT_BINARY_DIR}/dampspec.mex)
file(GLOB ds_mex_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/dampspec/*.h)
add_custom_command(
  OUTPUT ${ds_mex}
  COMMAND ${DS_MKOCTFILE} --mex -std=c17 -D_POSIX_C_SOURCE=200809L -I${PROJECT_SOURCE_DIR}/include
          -L$<TARGET_FILE_DIR:dampspec_shared> -ldampspec -ljansson -Wl,-rpath,$<TARGET_FILE_DIR:dampspec_shared>
          ${CMAKE_CURRENT_SOURCE_DIR}/dampspec_mex.c -o ${ds_mex}
  DEPENDS dampspec_shared ${CMAKE_CURRENT_SOURCE_DIR}/dampspec_mex.c ${ds_mex_headers}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "octave: building the dampspec MEX gateway")
add_custom_target(dampspec_octave ALL DEPENDS ${ds_mex})
add_test(NAME octave_mex
         COMMAND ${DS_OCTAVE_CLI} --no-gui --quiet --norc --eval
                 "addpath('${CMAKE_CURRENT_BINARY_DIR}'); cd('${CMAKE_CURRENT_SOURCE_DIR}/tests'); test_dampspec('$<TARGET_FILE:dampspec>')")
# GSL's own cblas first: with Octave's OpenBLAS bound to GSL's cblas_* calls, results move by a few ulp and
# a design search (whose path follows every digit) can end elsewhere (test_dampspec.m's header).
set_tests_properties(octave_mex PROPERTIES LABELS bindings ENVIRONMENT "LD_PRELOAD=libgslcblas.so.0")

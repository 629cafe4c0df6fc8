# Unit tests: every tests/unit/test_<concept>.c is one cmocka executable registered with ctest.
add_library(ds_check STATIC support/ds_check.c)
target_include_directories(ds_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(ds_check PRIVATE ${DS_WARNINGS})
target_link_libraries(ds_check PUBLIC PkgConfig::CMOCKA dampspec_io)

file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${unit_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${DS_WARNINGS} -Wno-missing-prototypes)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
                             DS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ds_check)
  if(DS_VALGRIND)
    add_test(NAME ${name} COMMAND valgrind --error-exitcode=9 --leak-check=full $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS unit)
endforeach()

# Golden CLI runs and example studies register themselves here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# The report opened in headless Chromium.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()

# The documentation needs nothing outside the repository: every relative link resolves inside it.
find_program(DS_PYTHON3 NAMES python3)
if(DS_PYTHON3)
  add_test(NAME docs_links COMMAND ${DS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_links_self_test COMMAND ${DS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py --self-test)
  set_tests_properties(docs_links docs_links_self_test PROPERTIES LABELS docs)
endif()

# dampspec serve: the API against the CLI, and the page in a real browser.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/serve/CMakeLists.txt)
  add_subdirectory(serve)
endif()

# The layering rule (core <- analysis <- io <- front ends) on every include of src/ and include/, and its
# self-test (an upward include must be caught).
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME layers_self_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test)
set_tests_properties(layers layers_self_test PROPERTIES LABELS layers)

# Allocation-failure injection (label alloc).
add_subdirectory(alloc)

# libFuzzer harnesses (-DDS_FUZZ=ON with clang; scripts/ci-fuzz.sh).
if(DS_FUZZ)
  add_subdirectory(fuzz)
endif()

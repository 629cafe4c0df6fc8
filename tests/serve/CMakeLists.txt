# Tests of `dampspec serve` (issue 14), in Node.js (the machine's node; the browser test also needs
# playwright-core from serve/web/node_modules, installed by scripts/setup, and Debian's chromium).
# Registered from tests/CMakeLists.txt with add_subdirectory(serve).
find_program(DS_NODE NAMES node nodejs)
if(NOT DS_NODE)
  message(WARNING "tests/serve: node not found; the serve tests are not registered")
  return()
endif()
add_test(NAME serve_api_matches_cli
         COMMAND ${DS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/api_test.mjs $<TARGET_FILE:dampspec>
                 ${CMAKE_CURRENT_BINARY_DIR}/api)
set_tests_properties(serve_api_matches_cli PROPERTIES LABELS serve)

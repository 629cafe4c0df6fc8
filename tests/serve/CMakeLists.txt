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
# The page in Debian's Chromium through playwright-core (exit 77: skipped, when either is not installed).
find_program(DS_CHROMIUM_SERVE NAMES chromium chromium-browser)
add_test(NAME serve_page_in_chromium
         COMMAND ${DS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs $<TARGET_FILE:dampspec>
                 ${CMAKE_CURRENT_BINARY_DIR}/page "${DS_CHROMIUM_SERVE}")
set_tests_properties(serve_page_in_chromium PROPERTIES LABELS serve SKIP_RETURN_CODE 77)
# The twin: the same test on a page whose metrics table is never filled must fail.
add_test(NAME serve_page_test_catches_a_broken_page
         COMMAND ${DS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs $<TARGET_FILE:dampspec>
                 ${CMAKE_CURRENT_BINARY_DIR}/page_broken "${DS_CHROMIUM_SERVE}")
set_tests_properties(serve_page_test_catches_a_broken_page PROPERTIES LABELS serve WILL_FAIL TRUE
                     SKIP_RETURN_CODE 77 ENVIRONMENT DS_BREAK_PAGE=1)

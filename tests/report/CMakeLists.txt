# Headless Chromium check of report.html (issue 6): every <img> of the default study's report loads and the
# page fetches nothing. Needs Debian's chromium (scripts/setup installs it). Registered from
# tests/CMakeLists.txt with add_subdirectory(report).
find_program(DS_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME report_html_in_chromium
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_report.sh $<TARGET_FILE:dampspec>
                 ${CMAKE_CURRENT_BINARY_DIR}/out "${DS_CHROMIUM}")
set_tests_properties(report_html_in_chromium PROPERTIES LABELS report)
# The same check on a copy with one outside image added must fail: proof that the check can fail.
add_test(NAME report_html_check_catches_an_outside_image
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_report.sh $<TARGET_FILE:dampspec>
                 ${CMAKE_CURRENT_BINARY_DIR}/out_selftest "${DS_CHROMIUM}")
set_tests_properties(report_html_check_catches_an_outside_image PROPERTIES LABELS report WILL_FAIL TRUE
                     ENVIRONMENT DS_CHECK_SELFTEST=1)

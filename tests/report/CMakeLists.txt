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
# A screenshot of every section of the default study's report and of the design example's (saved under
# sections/screens in the build tree), each checked to have rendered (tests/report/sections.mjs); needs node
# and playwright-core (serve/web, npm ci), else skipped. Its twin breaks one image and must fail.
find_program(DS_NODE_REPORT NAMES node nodejs)
if(DS_NODE_REPORT)
  add_test(NAME report_sections_screenshots
           COMMAND ${DS_NODE_REPORT} ${CMAKE_CURRENT_SOURCE_DIR}/sections.mjs $<TARGET_FILE:dampspec>
                   ${CMAKE_CURRENT_BINARY_DIR}/sections "${DS_CHROMIUM}" ${PROJECT_SOURCE_DIR}/examples/design_knee.yaml)
  set_tests_properties(report_sections_screenshots PROPERTIES LABELS report SKIP_RETURN_CODE 77)
  add_test(NAME report_sections_check_catches_a_broken_image
           COMMAND ${DS_NODE_REPORT} ${CMAKE_CURRENT_SOURCE_DIR}/sections.mjs $<TARGET_FILE:dampspec>
                   ${CMAKE_CURRENT_BINARY_DIR}/sections_broken "${DS_CHROMIUM}")
  set_tests_properties(report_sections_check_catches_a_broken_image PROPERTIES LABELS report WILL_FAIL TRUE
                       SKIP_RETURN_CODE 77 ENVIRONMENT DS_BREAK_SECTION=1)
endif()
# Every SVG plot of the default study's and the design example's reports: axis titles carry a unit, no
# x10^k multiplier remains (tests/report/check_svgs.py); its twin adds a bad title and must fail.
find_program(DS_PYTHON3_REPORT NAMES python3)
if(DS_PYTHON3_REPORT)
  add_test(NAME report_svg_axes_carry_units
           COMMAND ${DS_PYTHON3_REPORT} ${CMAKE_CURRENT_SOURCE_DIR}/check_svgs.py $<TARGET_FILE:dampspec>
                   ${CMAKE_CURRENT_BINARY_DIR}/svgs ${PROJECT_SOURCE_DIR}/examples/design_knee.yaml)
  set_tests_properties(report_svg_axes_carry_units PROPERTIES LABELS report)
  add_test(NAME report_svg_check_catches_a_unitless_title
           COMMAND ${DS_PYTHON3_REPORT} ${CMAKE_CURRENT_SOURCE_DIR}/check_svgs.py $<TARGET_FILE:dampspec>
                   ${CMAKE_CURRENT_BINARY_DIR}/svgs_selftest)
  set_tests_properties(report_svg_check_catches_a_unitless_title PROPERTIES LABELS report WILL_FAIL TRUE
                       ENVIRONMENT DS_SVG_SELFTEST=1)
endif()

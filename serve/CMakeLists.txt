# dampspec serve: the local web tool (issue 14), a front end beside cli/ on the same library: an HTTP
# server on GNU libmicrohttpd with a JSON API and one page whose files (and uPlot, from the npm
# registry through serve/web/package-lock.json, installed by scripts/setup with `npm ci`) are embedded
# into the binary at build time. Included from the top-level CMakeLists.txt.
pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd)

set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(uplot ${web}/node_modules/uplot/dist)
if(NOT EXISTS ${uplot}/uPlot.iife.min.js)
  message(WARNING "serve: ${uplot} is missing (scripts/setup runs `npm ci` in serve/web); the page's "
                  "charts are replaced by a notice until it is installed")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/uplot-missing.js
       "throw new Error('uPlot is not installed: run scripts/setup (npm ci in serve/web) and rebuild');\n")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/uplot-missing.css "\n")
  set(uplot_js ${CMAKE_CURRENT_BINARY_DIR}/uplot-missing.js)
  set(uplot_css ${CMAKE_CURRENT_BINARY_DIR}/uplot-missing.css)
else()
  set(uplot_js ${uplot}/uPlot.iife.min.js)
  set(uplot_css ${uplot}/uPlot.min.css)
endif()
# One asset a line: URL|MIME|FILE (read by embed.cmake).
set(manifest ${CMAKE_CURRENT_BINARY_DIR}/assets.list)
file(WRITE ${manifest} "/|text/html; charset=utf-8|${web}/index.html\n"
                       "/app.js|text/javascript; charset=utf-8|${web}/app.js\n"
                       "/app.css|text/css; charset=utf-8|${web}/app.css\n"
                       "/uPlot.min.js|text/javascript; charset=utf-8|${uplot_js}\n"
                       "/uPlot.min.css|text/css; charset=utf-8|${uplot_css}\n")
set(asset_files ${web}/index.html ${web}/app.js ${web}/app.css ${uplot_js} ${uplot_css})
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.c
                   COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/assets.c -DMANIFEST=${manifest}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
                   DEPENDS ${asset_files} ${manifest} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
                   COMMENT "embedding the serve page")

file(GLOB serve_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(dampspec_serve STATIC ${serve_srcs} ${CMAKE_CURRENT_BINARY_DIR}/assets.c)
target_include_directories(dampspec_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dampspec_serve PRIVATE ${DS_WARNINGS})
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/assets.c PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
target_compile_definitions(dampspec_serve PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(dampspec_serve PUBLIC dampspec_io PkgConfig::MHD Threads::Threads)

# dampspec: objective numbers for damper specifications (quarter and half car models).
# Layers (data flows one way): core <- analysis <- io <- cli (docs/README.md).
cmake_minimum_required(VERSION 3.20)
# The version's one source is include/dampspec/version.h (DS_VERSION_MAJOR/MINOR/PATCH).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/dampspec/version.h ds_version_lines
     REGEX "^#define DS_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(line ${ds_version_lines})
  string(REGEX MATCH "DS_VERSION_([A-Z]+) ([0-9]+)" _ "${line}")
  set(ds_version_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(dampspec VERSION ${ds_version_MAJOR}.${ds_version_MINOR}.${ds_version_PATCH} LANGUAGES C)
include(GNUInstallDirs)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(DS_WERROR "treat warnings as errors on our own targets" ON)
option(DS_SANITIZE "build with address and undefined-behaviour sanitizers" OFF)
option(DS_VALGRIND "run the unit tests under valgrind memcheck" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Threads REQUIRED)

set(DS_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wno-unused-parameter)
if(DS_WERROR)
  list(APPEND DS_WARNINGS -Werror)
endif()
if(DS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses (tests/fuzz, clang only): every object instrumented for coverage and sanitizers.
option(DS_FUZZ "build the libFuzzer harnesses in tests/fuzz (clang)" OFF)
if(DS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Define DS_BUILDING so DS_API marks exported symbols; everything else stays hidden.
function(ds_layer name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.c)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
  target_compile_options(${name} PRIVATE ${DS_WARNINGS} -fvisibility=hidden)
  target_compile_definitions(${name} PRIVATE DS_BUILDING _POSIX_C_SOURCE=200809L)
endfunction()

ds_layer(dampspec_core src/core)
# The simulator's hot loops: full optimisation; errno is never read, so libm may skip setting it.
set_source_files_properties(src/core/sim.c src/core/sim_region.c src/core/road.c src/core/damper.c
                            TARGET_DIRECTORY dampspec_core PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
target_link_libraries(dampspec_core PUBLIC PkgConfig::GSL m)
ds_layer(dampspec_analysis src/analysis)
target_link_libraries(dampspec_analysis PUBLIC dampspec_core PkgConfig::FFTW PkgConfig::NLOPT Threads::Threads)
ds_layer(dampspec_io src/io)
target_link_libraries(dampspec_io PUBLIC dampspec_analysis PkgConfig::YAML PkgConfig::JANSSON PkgConfig::PLPLOT)

# The installable shared library libdampspec: all layers, only DS_API symbols exported.
add_library(dampspec_shared SHARED $<TARGET_OBJECTS:dampspec_core> $<TARGET_OBJECTS:dampspec_analysis>
                                   $<TARGET_OBJECTS:dampspec_io>)
set_target_properties(dampspec_shared PROPERTIES OUTPUT_NAME dampspec EXPORT_NAME dampspec VERSION ${PROJECT_VERSION}
                                                 SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(dampspec_shared INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dampspec_shared PRIVATE PkgConfig::GSL PkgConfig::FFTW PkgConfig::YAML
                      PkgConfig::JANSSON PkgConfig::PLPLOT PkgConfig::NLOPT Threads::Threads m)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
add_executable(dampspec ${cli_srcs})
target_compile_options(dampspec PRIVATE ${DS_WARNINGS})
target_compile_definitions(dampspec PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(dampspec PRIVATE dampspec_io)
# The second front end, `dampspec serve` (serve/CMakeLists.txt), linked into the same binary.
add_subdirectory(serve)
target_link_libraries(dampspec PRIVATE dampspec_serve)

# Install (cmake/install.cmake): the command, libdampspec.so.MAJOR, the headers, dampspec.pc and the
# exported CMake package dampspec::dampspec.
include(cmake/install.cmake)

enable_testing()
add_subdirectory(tests)
# Bindings beside the front ends, on the public API alone: Python (python/) and Octave/MATLAB (octave/).
add_subdirectory(python)
add_subdirectory(octave)
add_subdirectory(bench)

# Benchmarks: each bench/bench_<thing>.c is one executable; `scripts/bench` runs them all and prints medians.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${DS_WARNINGS} -Wno-missing-prototypes)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name} PRIVATE dampspec_io)
endforeach()
# bench_serve measures dampspec serve in process and over loopback HTTP.
if(TARGET bench_serve)
  target_link_libraries(bench_serve PRIVATE dampspec_serve)
endif()

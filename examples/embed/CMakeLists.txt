# The embedding example built against an installed libdampspec through its CMake package:
#     cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/where/it/is/installed
cmake_minimum_required(VERSION 3.20)
project(dampspec_embed LANGUAGES C)
find_package(dampspec 0.1 REQUIRED)
add_executable(embed embed.c)
target_link_libraries(embed PRIVATE dampspec::dampspec m)

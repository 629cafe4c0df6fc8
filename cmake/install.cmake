# install.cmake: what `cmake --install` puts where (GNUInstallDirs), so a third party can build against an
# installed libdampspec by pkg-config (dampspec.pc) or by CMake (find_package(dampspec), target
# dampspec::dampspec). Included from the top CMakeLists.txt after the targets exist.
include(CMakePackageConfigHelpers)

install(TARGETS dampspec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dampspec_shared EXPORT dampspecTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/dampspec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# pkg-config: the library's own dependencies are private (a program that only calls dampspec needs none
# of them on its link line); their cflags come along, for the opt-in JSON headers that name jansson.
set(DS_PC_REQUIRES_PRIVATE "gsl fftw3 yaml-0.1 jansson plplot")
if(NLOPT_FOUND) # the design search (pkg_check_modules(NLOPT ... nlopt))
  string(APPEND DS_PC_REQUIRES_PRIVATE " nlopt")
endif()
# Relocatable: the prefix is found from the .pc file's own place, so `cmake --install --prefix DIR` works.
file(RELATIVE_PATH DS_PC_UP "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
string(REGEX REPLACE "/$" "" DS_PC_UP "${DS_PC_UP}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/dampspec.pc.in ${CMAKE_CURRENT_BINARY_DIR}/dampspec.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dampspec.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: dampspecConfig.cmake, its version file (same major version is compatible) and the
# exported target.
set(DS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dampspec)
install(EXPORT dampspecTargets NAMESPACE dampspec:: FILE dampspecTargets.cmake DESTINATION ${DS_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dampspecConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/dampspecConfig.cmake INSTALL_DESTINATION ${DS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dampspecConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dampspecConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/dampspecConfigVersion.cmake
        DESTINATION ${DS_CMAKE_DIR})

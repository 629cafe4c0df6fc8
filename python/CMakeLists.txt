# The dampspec Python package (python/dampspec: cffi glue over libdampspec.so) built into
# build/python/dampspec, and its pytest suite registered with ctest (label "bindings"). Uses Debian's
# /usr/bin/python3 with python3-cffi, python3-numpy and python3-pytest; skipped with a message without them.
set(DS_PY /usr/bin/python3)
execute_process(COMMAND ${DS_PY} -c "import cffi, numpy, pytest" RESULT_VARIABLE ds_py_missing OUTPUT_QUIET
                ERROR_QUIET)
if(NOT EXISTS ${DS_PY} OR ds_py_missing)
  message(STATUS "python: ${DS_PY} with cffi, numpy and pytest not found: the Python package is not built")
  return()
endif()
set(ds_py_out ${CMAKE_CURRENT_BINARY_DIR})
file(GLOB ds_py_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/dampspec/*.h)
add_custom_command(
  OUTPUT ${ds_py_out}/dampspec/__init__.py ${ds_py_out}/dampspec/.built
  COMMAND ${DS_PY} ${CMAKE_CURRENT_SOURCE_DIR}/build_ffi.py ${PROJECT_SOURCE_DIR}/include
          $<TARGET_FILE_DIR:dampspec_shared> ${ds_py_out}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dampspec/__init__.py ${ds_py_out}/dampspec/__init__.py
  COMMAND ${CMAKE_COMMAND} -E touch ${ds_py_out}/dampspec/.built
  DEPENDS dampspec_shared ${CMAKE_CURRENT_SOURCE_DIR}/build_ffi.py ${CMAKE_CURRENT_SOURCE_DIR}/dampspec/__init__.py
          ${ds_py_headers}
  COMMENT "python: building the dampspec package (cffi)")
add_custom_target(dampspec_python ALL DEPENDS ${ds_py_out}/dampspec/.built)
add_test(NAME python_bindings
         COMMAND ${DS_PY} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_bindings PROPERTIES LABELS bindings
                     ENVIRONMENT "PYTHONPATH=${ds_py_out};DAMPSPEC_CLI=$<TARGET_FILE:dampspec>")

# The Python module rfm: the package python/rfm (pure Python: the API,
# docstrings, stubs) and its native part rfm._rfm (src/rfm_module.cpp, over
# the public core API). In the build tree the package is assembled in
# build/python/rfm, so that PYTHONPATH=build/python imports it; `cmake
# --install` puts it into the interpreter's site-packages, and
# `pip install ./python` (pyproject.toml, scikit-build-core) builds this
# file as the top-level project with the core beside it.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(rfm_python LANGUAGES C CXX)
  set(RFM_PYTHON_WHEEL ON)
  foreach(part RFM_BUILD_TESTS RFM_BUILD_PLUGIN RFM_BUILD_BENCH RFM_PYTHON)
    set(${part} OFF CACHE BOOL "" FORCE)
  endforeach()
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. rfm EXCLUDE_FROM_ALL)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

pybind11_add_module(rfm_python MODULE src/rfm_module.cpp)
set_target_properties(rfm_python PROPERTIES OUTPUT_NAME _rfm
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rfm)
target_link_libraries(rfm_python PRIVATE rfmcore rfm_warnings)

# The pure-Python files beside the native module, copied at configure time.
file(GLOB RFM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rfm/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/rfm/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/rfm/py.typed)
foreach(f IN LISTS RFM_PYTHON_FILES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/rfm/${name} COPYONLY)
endforeach()

if(RFM_PYTHON_WHEEL)
  # A wheel carries the core library beside the module.
  set_target_properties(rfm_python PROPERTIES INSTALL_RPATH "$ORIGIN")
  install(TARGETS rfm_python LIBRARY DESTINATION rfm COMPONENT python)
  install(FILES $<TARGET_FILE:rfmcore> DESTINATION rfm RENAME librfmcore.so.0 COMPONENT python)
  install(FILES ${RFM_PYTHON_FILES} DESTINATION rfm COMPONENT python)
else()
  # The interpreter's site-packages, relative to the install prefix when it
  # lies under it (Debian: /usr/local/lib/python3.X/dist-packages), so that
  # `cmake --install build --prefix P` stays inside P.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                          "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE rfm_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(RELATIVE_PATH rfm_platlib_rel "${CMAKE_INSTALL_PREFIX}" "${rfm_platlib}")
  if(rfm_platlib_rel MATCHES "^\\.\\.")
    set(rfm_platlib_rel "${rfm_platlib}")
  endif()
  set(RFM_PYTHON_INSTALL_DIR "${rfm_platlib_rel}" CACHE PATH
      "Where cmake --install puts the package rfm (default: the interpreter's site-packages)")
  if(IS_ABSOLUTE "${RFM_PYTHON_INSTALL_DIR}")
    set_target_properties(rfm_python PROPERTIES INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
  else()
    file(RELATIVE_PATH rfm_to_lib "/${RFM_PYTHON_INSTALL_DIR}/rfm" "/${CMAKE_INSTALL_LIBDIR}")
    set_target_properties(rfm_python PROPERTIES INSTALL_RPATH "$ORIGIN/${rfm_to_lib}")
  endif()
  install(TARGETS rfm_python LIBRARY DESTINATION ${RFM_PYTHON_INSTALL_DIR}/rfm)
  install(FILES ${RFM_PYTHON_FILES} DESTINATION ${RFM_PYTHON_INSTALL_DIR}/rfm)
endif()

if(RFM_BUILD_TESTS)
  # pytest, with the package of the build tree and the rfm binary the tests
  # compare against.
  get_filename_component(RFM_PYTHON_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
  add_test(NAME PythonModule
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(PythonModule PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};RFM_CLI=$<TARGET_FILE:rfm>;RFM_SHARED_DATA=${RFM_PYTHON_SHARED_DATA};RFM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OPENBLAS_NUM_THREADS=1"
    TIMEOUT 900)
endif()

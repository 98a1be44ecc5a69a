cmake_minimum_required(VERSION 3.25)
project(rfm VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Rational Function Model toolkit for GDAL")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RFM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RFM_BUILD_PLUGIN "Build the GDAL plugin gdal_RFM.so" ON)
option(RFM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(RFM_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(RFM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RFM_TSAN "Build with ThreadSanitizer (scripts/tsan.sh)" OFF)
option(RFM_WERROR "Treat warnings as errors" OFF)
# The Python module (python/): on when pybind11, Python's headers and numpy
# are installed. Debian's pybind11-dev, python3-numpy and python3-gdal belong
# to the system interpreter: prefer it to another python3 first on PATH
# (pyenv, conda) unless one is named.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  option(RFM_PYTHON "Build the Python module rfm (python/)" ON)
else()
  option(RFM_PYTHON "Build the Python module rfm (python/)" OFF)
endif()

include(GNUInstallDirs)

find_package(GDAL 3.6 CONFIG REQUIRED)
find_package(PROJ CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

# Warnings for every target of the project, through one interface target.
add_library(rfm_warnings INTERFACE)
target_compile_options(rfm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor)
# GCC notes that the ABI of 64-byte vector arguments changed in GCC 4.6: the
# SIMD helpers taking them (core/src/model/simd.hpp) are always inlined in
# their translation unit, so no such argument crosses an ABI boundary.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(rfm_warnings INTERFACE -Wno-psabi)
endif()
if(RFM_WERROR)
  target_compile_options(rfm_warnings INTERFACE -Werror)
endif()
if(RFM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RFM_TSAN)
  if(RFM_SANITIZE)
    message(FATAL_ERROR "RFM_TSAN and RFM_SANITIZE exclude each other")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

add_subdirectory(core)
add_subdirectory(converter)
add_subdirectory(samples)
if(RFM_BUILD_PLUGIN)
  add_subdirectory(plugin)
endif()
if(RFM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RFM_PYTHON)
  if(NOT pybind11_FOUND)
    find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  add_subdirectory(python)
endif()
if(RFM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RFM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Installable CMake package: find_package(rfm) gives rfm::rfmcore.
include(CMakePackageConfigHelpers)
install(EXPORT rfmTargets NAMESPACE rfm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfm)
configure_package_config_file(cmake/rfmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rfmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rfmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rfmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/rfmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rfm)

# The core library rfmcore: one shared library built from concept folders,
# each with its own source list (src/<concept>/sources.cmake), its public
# headers in include/rfm/<concept>/ and its private ones in src/<concept>/.
# The layer order is in layers.txt; scripts/check-layers.py enforces it.
set(RFM_CORE_CONCEPTS util model formats terrain gcps sensors sensors/readers fit transform gdal)

set(RFM_CORE_SOURCES)
set(RFM_CORE_PRIVATE_HEADERS)
set(RFM_CORE_HEADERS include/rfm/rfm.hpp)
foreach(concept IN LISTS RFM_CORE_CONCEPTS)
  string(TOUPPER "${concept}" var)
  string(REPLACE "/" "_" var "${var}")
  include(src/${concept}/sources.cmake)
  list(APPEND RFM_CORE_SOURCES ${RFM_${var}_SOURCES})
  list(APPEND RFM_CORE_PRIVATE_HEADERS ${RFM_${var}_PRIVATE_HEADERS})
  list(APPEND RFM_CORE_HEADERS ${RFM_${var}_HEADERS})
endforeach()

# The x86-64-v3 copy of the least-squares kernels (picked at run time when
# the CPU has AVX2 and FMA; see src/fit/least_squares_kernels.hpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND
   CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/fit/least_squares_kernels_x86_64_v3.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
endif()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/rfm/version.hpp @ONLY)

add_library(rfmcore SHARED ${RFM_CORE_SOURCES} ${RFM_CORE_PRIVATE_HEADERS})
add_library(rfm::rfmcore ALIAS rfmcore)
set_target_properties(rfmcore PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_sources(rfmcore PUBLIC FILE_SET HEADERS
  BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated
  FILES ${RFM_CORE_HEADERS} ${CMAKE_CURRENT_BINARY_DIR}/generated/rfm/version.hpp)
# Private headers are found as "<concept>/name.hpp" from the sources (and from
# the tests, which may look inside).
target_include_directories(rfmcore PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# GDAL is public (the gdal layer's headers use GDAL's types); PROJ, Eigen and
# nlohmann-json stay inside the library.
target_link_libraries(rfmcore PUBLIC GDAL::GDAL PRIVATE PROJ::proj Eigen3::Eigen
                      nlohmann_json::nlohmann_json $<BUILD_INTERFACE:rfm_warnings>)
install(TARGETS rfmcore EXPORT rfmTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# For targets that compile the core again (the fuzzers) or look inside it.
list(TRANSFORM RFM_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(RFM_CORE_SOURCES ${RFM_CORE_SOURCES} PARENT_SCOPE)
set(RFM_CORE_PRIVATE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src PARENT_SCOPE)
set(RFM_CORE_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated PARENT_SCOPE)

# The core library: every concept in its own file; the plugin, the CLI and the
# tests all link this one target. Sources are globbed so that a new concept is
# one new .hpp/.cpp pair and nothing else.
file(GLOB RFM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB RFM_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/rfm/*.hpp)

add_library(rfmcore SHARED ${RFM_CORE_SOURCES})
add_library(rfm::rfmcore ALIAS rfmcore)
set_target_properties(rfmcore PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
                      PUBLIC_HEADER "${RFM_CORE_HEADERS}")
target_include_directories(rfmcore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rfmcore PUBLIC GDAL::GDAL PRIVATE PROJ::proj Eigen3::Eigen
                      nlohmann_json::nlohmann_json $<BUILD_INTERFACE:rfm_warnings>)
install(TARGETS rfmcore EXPORT rfmTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rfm)

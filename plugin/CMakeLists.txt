# gdal_RFM.so, the GDAL plugin with the extended RFM transformer (issue 5).
# It installs into the folder the GDAL we build against searches by itself
# (cmake/GdalPluginDir.cmake), so that GDAL programs and QGIS find it with no
# GDAL_DRIVER_PATH. RFM_GDAL_PLUGIN_DIR overrides it; a relative value is
# relative to the install prefix (e.g. lib/gdalplugins, then point
# GDAL_DRIVER_PATH there).
file(GLOB RFM_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RFM_PLUGIN_SOURCES)
  include(${PROJECT_SOURCE_DIR}/cmake/GdalPluginDir.cmake)
  rfm_gdal_plugin_dir(rfm_gdal_default_plugin_dir)
  set(RFM_GDAL_PLUGIN_DIR "${rfm_gdal_default_plugin_dir}" CACHE PATH
      "Where gdal_RFM.so is installed (default: the folder GDAL searches for plugins)")
  message(STATUS "gdal_RFM.so installs into ${RFM_GDAL_PLUGIN_DIR}")
  add_library(gdal_RFM MODULE ${RFM_PLUGIN_SOURCES})
  # The plugin may live outside the prefix (GDAL's folder): it finds
  # librfmcore.so by the prefix's absolute libdir, else next to it ($ORIGIN/..)
  # for a plugin folder inside the prefix.
  set_target_properties(gdal_RFM PROPERTIES PREFIX "" OUTPUT_NAME gdal_RFM
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/gdalplugins
                        INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR};$ORIGIN/..")
  target_link_libraries(gdal_RFM PRIVATE rfmcore rfm_warnings)
  install(TARGETS gdal_RFM LIBRARY DESTINATION ${RFM_GDAL_PLUGIN_DIR})
endif()

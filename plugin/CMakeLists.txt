# gdal_RFM.so, the GDAL plugin with the extended RFM transformer (issue 5).
file(GLOB RFM_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RFM_PLUGIN_SOURCES)
  add_library(gdal_RFM MODULE ${RFM_PLUGIN_SOURCES})
  set_target_properties(gdal_RFM PROPERTIES PREFIX "" OUTPUT_NAME gdal_RFM
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/gdalplugins
                        # installed in LIBDIR/gdalplugins, next to LIBDIR/librfmcore.so
                        INSTALL_RPATH "$ORIGIN/..")
  target_link_libraries(gdal_RFM PRIVATE rfmcore rfm_warnings)
  install(TARGETS gdal_RFM LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gdalplugins)
endif()

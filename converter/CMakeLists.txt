# The `rfm` command: a thin front end. Each sub-command parses its own options
# in its own file and calls the core library.
file(GLOB RFM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rfm ${RFM_CLI_SOURCES})
target_link_libraries(rfm PRIVATE rfmcore nlohmann_json::nlohmann_json rfm_warnings)
set_target_properties(rfm PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS rfm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

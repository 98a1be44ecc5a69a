# The `rfm` command: a thin front end. Each sub-command declares its options
# in a table (option_table.hpp) in its own file and calls the core library.
# The commands form an object library, so that the tests can check every
# command's table (tests/cli_grammar_test.cpp); rfm_main.cpp only dispatches.
file(GLOB RFM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM RFM_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rfm_main.cpp)
add_library(rfmcli OBJECT ${RFM_CLI_SOURCES})
target_include_directories(rfmcli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rfmcli PUBLIC rfmcore PRIVATE nlohmann_json::nlohmann_json rfm_warnings)

add_executable(rfm rfm_main.cpp)
target_link_libraries(rfm PRIVATE rfmcli rfmcore rfm_warnings)
set_target_properties(rfm PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS rfm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

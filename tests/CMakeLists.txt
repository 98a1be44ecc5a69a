find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest binary; every tests/*_test.cpp is part of it.
file(GLOB RFM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(rfm_tests ${RFM_TEST_SOURCES})
# White-box tests may include the library's private headers.
target_include_directories(rfm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${RFM_CORE_PRIVATE_INCLUDE_DIR})
# rfmcli: the commands' option tables, checked directly (cli_grammar_test.cpp).
target_link_libraries(rfm_tests PRIVATE rfmcli rfmcore GTest::gtest GTest::gtest_main PROJ::proj
                      Eigen3::Eigen nlohmann_json::nlohmann_json rfm_warnings)
# The real data lives beside the clone (../shared/data), as in CI.
get_filename_component(RFM_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(rfm_tests PRIVATE
  RFM_SHARED_DATA_DIR="${RFM_SHARED_DATA_DIR}"
  RFM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RFM_CLI="$<TARGET_FILE:rfm>"
  RFM_PLUGIN_DIR="${CMAKE_BINARY_DIR}/gdalplugins"
  RFM_TEST_LOCALE_DIR="${CMAKE_CURRENT_BINARY_DIR}/locales")
add_dependencies(rfm_tests rfm)
# A decimal-comma locale for the number-reader test, compiled into the build
# tree so that the test runs where de_DE.UTF-8 is not installed (localedef is
# glibc's; the definitions come with Debian's locales package).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/locales)
execute_process(COMMAND localedef -i de_DE -f UTF-8
                        ${CMAKE_CURRENT_BINARY_DIR}/locales/de_DE.UTF-8
                RESULT_VARIABLE rfm_localedef_result OUTPUT_QUIET ERROR_QUIET)
gtest_discover_tests(rfm_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GDAL_DRIVER_PATH=${CMAKE_BINARY_DIR}/gdalplugins")

# The batch kernels again on the narrower instruction sets (the CPU's own
# widest one runs above).
foreach(level avx2 baseline)
  add_test(NAME InverseBatchAccuracy_${level}
           COMMAND rfm_tests --gtest_filter=*InverseBatchAccuracy*:*ImageToGround.Batch*:*GroundToImage.Batch*)
  set_tests_properties(InverseBatchAccuracy_${level} PROPERTIES ENVIRONMENT
                       "RFM_SIMD_LEVEL=${level};GDAL_DRIVER_PATH=${CMAKE_BINARY_DIR}/gdalplugins")
endforeach()

# rfm ortho's nearest kernel on its scalar loop too (AVX2 above, where the
# CPU has it).
add_test(NAME OrthoKernel_baseline COMMAND rfm_tests --gtest_filter=OrthoKernel.*:NearestWarpRule.*)
set_tests_properties(OrthoKernel_baseline PROPERTIES ENVIRONMENT
                     "RFM_SIMD_LEVEL=baseline;GDAL_DRIVER_PATH=${CMAKE_BINARY_DIR}/gdalplugins")

# The installed package works for a program outside the project.
add_test(NAME InstallPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                 ${RFM_SHARED_DATA_DIR}/rpc/gdal_autotest/md_dg.RPB)
# gdal_RFM.so installs into the folder GDAL searches by itself.
if(RFM_BUILD_PLUGIN)
  add_test(NAME PluginInstall
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/plugin_install_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(PluginInstall PROPERTIES DEPENDS InstallPackage)
endif()

# The core's layers (core/layers.txt): no include points up a layer, and the
# check itself fails on a planted upward include.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME LayeringCheck
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})

# The GCP fits whose reweighting needs a raised lambda to settle, on the
# scalar kernels: their result must not hang on the kernels' round-off.
add_test(NAME GcpFit_baseline COMMAND rfm_tests --gtest_filter=GcpFit.*)
set_tests_properties(GcpFit_baseline PROPERTIES ENVIRONMENT
                     "RFM_SIMD_LEVEL=baseline;GDAL_DRIVER_PATH=${CMAKE_BINARY_DIR}/gdalplugins")

# libFuzzer targets, one per text parser (configure with CC=clang CXX=clang++
# and -DRFM_BUILD_FUZZERS=ON; scripts/fuzz.sh does both). A parser may throw
# rfm::Error on any input and nothing else: no crash, hang, leak, undefined
# behaviour or other exception.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RFM_BUILD_FUZZERS needs clang (CC=clang CXX=clang++), found "
                      "${CMAKE_CXX_COMPILER_ID}")
endif()

set(RFM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                   -fno-omit-frame-pointer)

# The core sources again, instrumented for coverage, as a static library so
# that the fuzzers see every branch of the parsers.
add_library(rfmcore_fuzz STATIC ${RFM_CORE_SOURCES})
target_include_directories(rfmcore_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/core/include
                           ${RFM_CORE_PRIVATE_INCLUDE_DIR} ${RFM_CORE_GENERATED_INCLUDE_DIR})
target_compile_options(rfmcore_fuzz PRIVATE ${RFM_FUZZ_FLAGS})
target_link_libraries(rfmcore_fuzz PUBLIC GDAL::GDAL PROJ::proj Eigen3::Eigen
                      nlohmann_json::nlohmann_json PRIVATE rfm_warnings)

foreach(parser rpb rpc_txt alos_rpc json_model dimap dg_xml rigorous_json gcps vrt_transformer)
  add_executable(fuzz_${parser} fuzz_${parser}.cpp)
  target_compile_options(fuzz_${parser} PRIVATE ${RFM_FUZZ_FLAGS})
  target_link_options(fuzz_${parser} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${parser} PRIVATE rfmcore_fuzz rfm_warnings)
endforeach()

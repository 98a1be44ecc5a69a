# Benchmarks: never run by CI; each prints ours vs the peer and the ratio.
file(GLOB RFM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${RFM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rfmcore rfm_warnings)
endforeach()
# The GCP accuracy bench simulates its GCPs as the tests do.
target_sources(gcp_accuracy_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/gcp_simulation.cpp)
target_include_directories(gcp_accuracy_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(gcp_accuracy_bench PRIVATE RFM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

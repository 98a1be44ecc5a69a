# The generator of the committed samples (rigorous-model JSON + DEM GeoTIFFs).
# Run it by hand after a change: build/samples/rfm_make_samples samples/
add_library(rfm_sample_support STATIC sample_dem.cpp)
target_include_directories(rfm_sample_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rfm_sample_support PUBLIC rfmcore PRIVATE rfm_warnings)

add_executable(rfm_make_samples make_samples.cpp)
target_link_libraries(rfm_make_samples PRIVATE rfmcore rfm_sample_support rfm_warnings)
target_compile_definitions(rfm_make_samples PRIVATE
  RFM_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_subdirectory(ortho)

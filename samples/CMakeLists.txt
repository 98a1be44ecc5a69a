# The generator of the committed samples (rigorous-model JSON + DEM GeoTIFFs).
# Run it by hand after a change: build/samples/rfm_make_samples samples/
add_executable(rfm_make_samples make_samples.cpp)
target_link_libraries(rfm_make_samples PRIVATE rfmcore rfm_warnings)
target_compile_definitions(rfm_make_samples PRIVATE
  RFM_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_subdirectory(ortho)

# The generator of the orthorectification sample (samples/ortho/README.md).
# Run it by hand after a change: build/samples/ortho/rfm_make_ortho_sample
add_executable(rfm_make_ortho_sample make_ortho_sample.cpp)
target_link_libraries(rfm_make_ortho_sample PRIVATE rfmcore rfm_sample_support rfm_warnings)
target_compile_definitions(rfm_make_ortho_sample PRIVATE
  RFM_ORTHO_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

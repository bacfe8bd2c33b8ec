# Tests of panto::render: analytic fields with known answers, checked by geometry and pixel
# statistics (never byte-exact images).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(render_tests
  colormap_test.cpp
  ticks_test.cpp
  image_test.cpp
  gl_context_test.cpp
  field2d_test.cpp
  marching_squares_test.cpp
  streamlines_test.cpp
  marching_cubes_test.cpp
  field_figure_test.cpp
  scene3d_test.cpp
  plot_test.cpp
  run_products_test.cpp
  vts_reader_test.cpp
  synthetic_run.cpp)
target_link_libraries(render_tests PRIVATE panto::render GTest::gtest_main opencv_imgcodecs)
gtest_discover_tests(render_tests PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)
panto_label_tests(render_tests)  # short or long, and the TIMEOUT: tests/CMakeLists.txt

# Not a test: writes a synthetic run with its images and report (for eyes and the browser check).
add_executable(render_synthetic_run synthetic_run_main.cpp synthetic_run.cpp)
target_link_libraries(render_synthetic_run PRIVATE panto::render)

# panto::render — headless images and reports from plain data (DESIGN.md "Layers").
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs freetype)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

set(PANTO_RENDER_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
    CACHE FILEPATH "TrueType font for image text")

add_library(panto_render
  gl_functions.cpp
  gl_context.cpp
  gl_context_osmesa.cpp
  gl_context_egl.cpp
  gl_program.cpp
  framebuffer.cpp
  colormap.cpp
  image.cpp
  text.cpp
  ticks.cpp
  field2d.cpp
  grid3d.cpp
  marching_squares.cpp
  streamlines.cpp
  mesh.cpp
  marching_cubes.cpp
  scene3d.cpp
  axes.cpp
  line_batch.cpp
  field_figure.cpp
  plot.cpp
  report.cpp
  run_products.cpp
  vts_reader.cpp
)
add_library(panto::render ALIAS panto_render)
target_include_directories(panto_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(panto_render PRIVATE PANTO_RENDER_FONT="${PANTO_RENDER_FONT}")
# libOSMesa is the only GL library linked: OpenGL::GL or -lGL ahead of it makes every GL
# call a silent no-op with Mesa. EGL is opened at run time (gl_context_egl.cpp).
target_link_libraries(panto_render
  PUBLIC panto::core opencv_core opencv_imgproc Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OSMESA opencv_imgcodecs opencv_freetype Threads::Threads
          ${CMAKE_DL_LIBS})

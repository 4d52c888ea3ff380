# libs/render: off-screen OpenGL (OSMesa, no libGL), Cairo text and charts, PNG output.
# FreeType is Cairo's own dependency; we load DejaVu Sans through it directly.
pkg_check_modules(PUSHGRASP_FREETYPE REQUIRED IMPORTED_TARGET freetype2)

pushgrasp_add_library(render
  SOURCES
    src/image.cpp
    src/camera.cpp
    src/renderer.cpp
    src/canvas.cpp
    src/charts.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::OSMESA PkgConfig::CAIRO PkgConfig::PUSHGRASP_FREETYPE PNG::PNG)

if(BUILD_TESTING)
  pushgrasp_add_test(render_test
    SOURCES test/render_test.cpp test/charts_test.cpp
    LIBS pushgrasp::render)
endif()

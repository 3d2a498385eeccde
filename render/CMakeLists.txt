# gransph_render: pictures of a run's output — PNG sequences of its frames and the report's
# charts — drawn off-screen with VTK + OSMesa. It draws only: the frames are read, and the slip
# surfaces and the report's figures measured, by gransph_analysis below it. No CLI11 here (the
# flags are cli/'s). render/README.md says why the pieces below are as they are.

# The top-level CMakeLists finds VTK with these components too (their imported dependencies
# must be visible where VTK is first found); finding it again here keeps ${VTK_LIBRARIES} ours.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  IOCore IOXML IOXMLParser IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
list(APPEND CMAKE_MODULE_PATH ${VTK_DIR})
find_package(OSMesa REQUIRED)
find_package(fmt REQUIRED)

add_library(gransph_render STATIC
  src/charts.cpp
  src/colour_maps.cpp
  src/draw_data.cpp
  src/ffmpeg.cpp
  src/fields.cpp
  src/hillshade.cpp
  src/image_check.cpp
  src/map_cells.cpp
  src/map_input.cpp
  src/map_picture.cpp
  src/outline.cpp
  src/osmesa_context.cpp
  src/png_file.cpp
  src/render.cpp
  src/scene.cpp
  src/scene_impl.cpp
  src/scene_map.cpp
  src/scene_overlays.cpp
  src/series.cpp
  src/slip_lines.cpp
  src/view3d.cpp)
target_include_directories(gransph_render
  PUBLIC include
  PRIVATE src)
# OSMesa first: its gl* symbols must be found before libGL's (RENDERING.md).
target_link_libraries(gransph_render
  PUBLIC gransph_analysis
  PRIVATE OSMesa::OSMesa ${VTK_LIBRARIES} fmt::fmt gransph_reference gransph_atomic_file)
# The GLX shim in osmesa_context.cpp must be visible to the system GLEW, i.e. exported from the
# executable's dynamic symbol table, whatever executable links this library.
target_link_options(gransph_render INTERFACE
  "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
  "LINKER:--export-dynamic-symbol=glXGetProcAddress"
  "LINKER:--export-dynamic-symbol=glXGetCurrentDisplay"
  "LINKER:--export-dynamic-symbol=glXQueryVersion"
  "LINKER:--export-dynamic-symbol=glXGetClientString")
vtk_module_autoinit(TARGETS gransph_render MODULES ${VTK_LIBRARIES})

# The renderer's internal headers (render/src), for its own tests and benchmark only.
add_library(gransph_render_internals INTERFACE)
target_include_directories(gransph_render_internals INTERFACE src)
target_link_libraries(gransph_render_internals INTERFACE gransph_render ${VTK_LIBRARIES} fmt::fmt)

# Synthetic series in the solver's output format, for the tests and the benchmark.
add_library(gransph_render_synthetic STATIC bench/synthetic_series.cpp)
target_include_directories(gransph_render_synthetic PUBLIC bench)
target_link_libraries(gransph_render_synthetic PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS gransph_render_synthetic MODULES ${VTK_LIBRARIES})

add_executable(gransph_render_bench bench/render_bench.cpp)
target_link_libraries(gransph_render_bench PRIVATE gransph_render_internals gransph_render_synthetic)

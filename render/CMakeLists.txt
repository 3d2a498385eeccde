# gransph_render: PNG sequences of a run's VTU/PVD output, drawn off-screen with VTK + OSMesa.
# render/README.md says why the pieces below are as they are.

# The top-level CMakeLists finds VTK with these components too (their imported dependencies
# must be visible where VTK is first found); finding it again here keeps ${VTK_LIBRARIES} ours.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  IOCore IOXML IOXMLParser IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle)
list(APPEND CMAKE_MODULE_PATH ${VTK_DIR})
find_package(OSMesa REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_library(gransph_render STATIC
  src/colour_maps.cpp
  src/ffmpeg.cpp
  src/frame_data.cpp
  src/frame_reader.cpp
  src/image_check.cpp
  src/options.cpp
  src/outline.cpp
  src/osmesa_context.cpp
  src/png_file.cpp
  src/pvd.cpp
  src/render.cpp
  src/scene.cpp
  src/slip.cpp
  src/slip_files.cpp
  src/slip_run.cpp
  src/view3d.cpp
  src/vtk_messages.cpp)
target_include_directories(gransph_render
  PUBLIC include
  PRIVATE src)
# OSMesa first: its gl* symbols must be found before libGL's (RENDERING.md).
target_link_libraries(gransph_render
  PUBLIC CLI11::CLI11
  PRIVATE OSMesa::OSMesa ${VTK_LIBRARIES} fmt::fmt nlohmann_json::nlohmann_json gransph_reference)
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

add_executable(gransph-render main.cpp)
target_link_libraries(gransph-render PRIVATE gransph_render CLI11::CLI11)

# Synthetic series in the solver's output format, for the tests and the benchmark.
add_library(gransph_render_synthetic STATIC bench/synthetic_series.cpp)
target_include_directories(gransph_render_synthetic PUBLIC bench)
target_link_libraries(gransph_render_synthetic PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS gransph_render_synthetic MODULES ${VTK_LIBRARIES})

add_executable(gransph_render_bench bench/render_bench.cpp)
target_link_libraries(gransph_render_bench PRIVATE gransph_render_internals gransph_render_synthetic)

# gransph_report: verification/validation charts (VTK charts through the same OSMesa context)
# and report.md. API in include/gransph/render/report.hpp; `gransph-report` on its own.
find_package(VTK 9.1 REQUIRED COMPONENTS
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2 CommonDataModel IOXML)
set(GRANSPH_REPORT_VTK_LIBRARIES ${VTK_LIBRARIES})
find_package(nlohmann_json REQUIRED)
add_library(gransph_report STATIC
  src/report.cpp
  src/report_data.cpp
  src/report_measures.cpp
  src/report_plot.cpp)
target_include_directories(gransph_report
  PUBLIC include
  PRIVATE src)
target_link_libraries(gransph_report
  PUBLIC CLI11::CLI11 gransph_render
  PRIVATE OSMesa::OSMesa ${GRANSPH_REPORT_VTK_LIBRARIES} fmt::fmt nlohmann_json::nlohmann_json gransph_reference)
vtk_module_autoinit(TARGETS gransph_report MODULES ${GRANSPH_REPORT_VTK_LIBRARIES})

add_executable(gransph-report report_main.cpp)
target_link_libraries(gransph-report PRIVATE gransph_report CLI11::CLI11)

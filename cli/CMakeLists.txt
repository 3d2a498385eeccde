# The command line: `gransph` (and, with the renderer, `gransph-render` and `gransph-report` on
# their own). The one place that includes CLI11: the libraries below expose plain option
# structs and functions; the flags that fill them are here.
find_package(CLI11 REQUIRED)

add_library(gransph_cli STATIC analysis_options.cpp progress.cpp)
target_include_directories(gransph_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gransph_cli PUBLIC gransph_solver gransph_analysis CLI11::CLI11 PRIVATE fmt::fmt)
if(TARGET gransph_render)
  target_sources(gransph_cli PRIVATE render_options.cpp)
  target_link_libraries(gransph_cli PUBLIC gransph_render)
  target_compile_definitions(gransph_cli PUBLIC GRANSPH_HAVE_RENDER)
endif()

# gransph: where the README, the scripts and the tests' habits find it, build/src/gransph.
add_executable(gransph main.cpp)
target_link_libraries(gransph PRIVATE gransph_cli)
set_target_properties(gransph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/src)

if(TARGET gransph_render)
  # Beside the renderer's build folder, where scripts/validate.sh finds gransph-report.
  add_executable(gransph-render render_main.cpp)
  target_link_libraries(gransph-render PRIVATE gransph_cli)
  add_executable(gransph-report report_main.cpp)
  target_link_libraries(gransph-report PRIVATE gransph_cli)
  set_target_properties(gransph-render gransph-report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/render)
endif()

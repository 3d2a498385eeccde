# gransph_analysis: what is measured on a run's output, above the solver library and below the
# renderer — the one frame reader (frame.hpp), the slip surfaces (slip/) and the report's studies
# (report/). It reads what a run writes; it never draws (the report's charts are data, drawn by
# the caller) and never includes the renderer or CLI11. analysis/README.md says more.
add_library(gransph_analysis STATIC
  frame.cpp
  pvd.cpp
  vtk_messages.cpp
  slip/grid.cpp
  slip/volume.cpp
  slip/band3d.cpp
  slip/files.cpp
  slip/extract.cpp
  report/context.cpp
  report/measures.cpp
  report/report.cpp
  report/run_data.cpp
  report/study_block.cpp
  report/study_collapse.cpp
  report/study_collapse_failure.cpp
  report/study_collapse_series.cpp
  report/study_geostatic.cpp
  report/study_shear.cpp)
target_include_directories(gransph_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gransph_analysis
  PUBLIC gransph_solver gransph_reference gransph_atomic_file nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOXML VTK::IOXMLParser)

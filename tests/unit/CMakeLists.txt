add_executable(unit_tests
  test_kernel.cpp
  test_neighbours.cpp
  test_pair_terms.cpp
  test_drucker_prager.cpp
  test_mu_i.cpp
  test_case.cpp
  test_bed.cpp
  test_terrain.cpp
  test_surface.cpp
  test_diagnostics.cpp
  test_schedule.cpp
  test_slab_balance.cpp
  test_reference.cpp
  test_paraview_script.cpp
  test_particles.cpp
  test_phase.cpp
)
target_link_libraries(unit_tests PRIVATE gransph_solver gransph_reference gransph_catch_main)
target_compile_definitions(unit_tests PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(unit_tests PROPERTIES LABELS unit)

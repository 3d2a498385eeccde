add_executable(unit_tests
  test_kernel.cpp
)
target_link_libraries(unit_tests PRIVATE gransph_solver gransph_catch_main)
catch_discover_tests(unit_tests PROPERTIES LABELS unit)

# Fast checks of the verification cases in cases/validation/ (label verification) and of the
# report engine (label render); the long runs and the report are scripts/validate.sh
# (label validation: ctest -L validation, ≈ 30–60 min on 2 cores).
add_executable(validation_tests test_block_on_slope.cpp)
target_link_libraries(validation_tests PRIVATE gransph_solver gransph_reference gransph_catch_main)
target_compile_definitions(validation_tests PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(validation_tests PROPERTIES LABELS verification)

if(TARGET gransph_render)
  add_executable(report_tests test_report.cpp)
  target_link_libraries(report_tests PRIVATE gransph_cli gransph_render_synthetic gransph_catch_main)
  catch_discover_tests(report_tests PROPERTIES LABELS render ENVIRONMENT "DISPLAY=")

  add_test(NAME validation_suite
           COMMAND ${CMAKE_COMMAND} -E env BUILD=${CMAKE_BINARY_DIR}
                   OUT=${CMAKE_BINARY_DIR}/validation TO=${CMAKE_BINARY_DIR}/validation/report
                   ${PROJECT_SOURCE_DIR}/scripts/validate.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(validation_suite PROPERTIES LABELS validation TIMEOUT 4800)
endif()

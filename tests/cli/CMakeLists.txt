add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS "unit;cli")

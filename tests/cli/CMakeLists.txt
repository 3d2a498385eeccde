add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS "unit;cli")
# The layers: no include from a lower layer (src < analysis < render < cli) to a higher one.
add_test(NAME layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS "unit;cli")

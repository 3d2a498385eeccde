# The ParaView script beside each run, run in pvpython (Debian's, unpacked by
# scripts/fetch-pvpython.sh into build/pvpython; skipped when there is none). 30–45 s.
add_test(NAME paraview COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.sh $<TARGET_FILE:gransph>
                               ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/pvpython)
set_tests_properties(paraview PROPERTIES LABELS "paraview" SKIP_RETURN_CODE 77 TIMEOUT 300)

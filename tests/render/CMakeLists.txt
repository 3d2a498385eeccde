# Renderer tests: off-screen (OSMesa), with DISPLAY unset, on series the tests write themselves.
add_executable(gransph_render_tests test_render.cpp test_render3d.cpp test_inputs.cpp test_options.cpp test_slip.cpp test_slip3d.cpp test_report_pictures.cpp test_hillshade.cpp test_maps.cpp scenes.cpp)
target_link_libraries(gransph_render_tests PRIVATE
  gransph_catch_main gransph_render_internals gransph_render_synthetic gransph_cli)
catch_discover_tests(gransph_render_tests
  TEST_PREFIX "render: "
  PROPERTIES LABELS render ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

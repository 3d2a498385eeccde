# gransph_bench: throughput, cost per phase, memory and output share of the column collapse at
# four resolutions with 1 and 2 threads (see README.md).
add_executable(gransph_bench bench.cpp primitives.cpp)
target_link_libraries(gransph_bench PRIVATE gransph_solver nlohmann_json::nlohmann_json)
target_compile_definitions(gransph_bench PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING)
  # Smoke run: asserts only that every figure is produced and finite, never a timing.
  add_test(NAME bench_smoke
           COMMAND gransph_bench --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results_quick.json)
  set_tests_properties(bench_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
  add_test(NAME bench_primitives_smoke
           COMMAND gransph_bench --primitives --out ${CMAKE_CURRENT_BINARY_DIR}/results_primitives.json)
  set_tests_properties(bench_primitives_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
endif()

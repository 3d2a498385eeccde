#pragma once
#include <string>

namespace gransph {
// gransph_bench --primitives (primitives.cpp): prints a table, writes JSON to `out`; 0 when every
// figure is positive and finite.
int run_primitives(const std::string& out, int threads);
}  // namespace gransph

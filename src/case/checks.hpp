#pragma once
// The loader's consistency checks (case/checks.cpp): what no single key's range can tell — keys
// against each other, the spacing against the column, the column on its bed, the numerical
// parameters' limits, and the model's own checks. Each error names the key and what is allowed.
#include "case/schema.hpp"

namespace gransph::schema {

// All of them, once every default is filled.
void check_consistency(const Case& c, const Context& x);

// A profile the dummy layers can follow at this spacing, with the column on one straight segment.
void check_profile(const Case& c, const Context& x);

}  // namespace gransph::schema

#pragma once
// The schema of a case (case/schema.cpp): every key with its field of Case, its type, unit,
// default — a value, required, or computed from other keys (the rule and its code beside the row)
// — its allowed range or choices, and its documentation. The loader (case/loader.cpp) and the
// consistency checks (case/checks.cpp) read it; nothing outside case/ includes this header.
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "case/case.hpp"

namespace gransph::schema {

inline constexpr double inf = std::numeric_limits<double>::infinity();

using Points = std::vector<std::array<double, 2>>;
using Field = std::variant<double Case::*, int Case::*, bool Case::*, std::string Case::*, Points Case::*>;

// fail(section, key, what) throws the loader's CaseError (naming the file and any --set).
using Fail = std::function<void(const std::string& section, const std::string& key, const std::string& what)>;

// What a computed default and a check may need of the loading besides the case.
struct Context {
  std::string source;  // the case file
  Fail fail;
};

struct Spec;
struct Required {};
struct Computed {
  const char* rule;                                        // how the default follows (documentation)
  void (*compute)(Case& c, const Spec& s, const Context& x);  // and the code that follows it
};
using Default = std::variant<Required, Computed, double, int, bool, const char*>;

struct Spec {
  const char* section;
  const char* key;
  Field field;
  Default def;
  const char* unit;
  double min = -inf, max = inf;  // closed range unless the open flags say otherwise
  bool min_open = false, max_open = false;
  std::vector<std::string> choices = {};
  const char* doc = "";
};

// Every key, in the order the computed defaults are filled (a default may use those above it).
const std::vector<Spec>& table();

std::vector<std::string> sections();
std::vector<std::string> keys_of(const std::string& section);

std::string type_name(const Field& f);
std::string fmt_number(double v);
std::string allowed_text(const Spec& s);
std::string default_text(const Default& d);

// A key or value as it may be echoed in a message: control bytes escaped, at most 60 characters.
std::string printable(const std::string& text);

// Fails "missing; required, <allowed> — <doc>" for a key that is required in this case.
[[noreturn]] void missing(const Spec& s, const Context& x);

// The bed's inclination under the middle of the column [deg]: bed.inclination, on a profile that
// of the segment the column stands on, on a DEM its mean plane's (both asked of the case's Bed).
double inclination_under_column(const Case& c);

}  // namespace gransph::schema

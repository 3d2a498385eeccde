#include "case/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include "bed/bed.hpp"
#include "bed/surface.hpp"
#include "case/checks.hpp"
#include "case/schema.hpp"
#include "case/terrain.hpp"
#include "core/error.hpp"
#include "material/material.hpp"
#include "reference/slip.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {

using namespace schema;

std::string node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

// Parses a --set value as a TOML value; a bare word that is not TOML is taken as a string.
toml::table override_value(const std::string& value) {
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value);
    return t;
  }
}

class Loader {
 public:
  Loader(std::string source, const Overrides& overrides) : source_(std::move(source)) {
    for (const auto& [k, v] : overrides) origin_[k] = "--set " + k + "=" + v;
  }

  [[noreturn]] void fail(const std::string& section, const std::string& key, const std::string& what) const {
    const std::string full = key.empty() ? section : section + "." + key;
    auto it = origin_.find(full);
    std::string where = source_ + (it != origin_.end() ? " (" + it->second + ")" : "");
    throw CaseError(where, key.empty() ? "[" + printable(section) + "]" : "[" + printable(section) + "] " + printable(key),
                    what);
  }

  Case load(toml::table raw, const Overrides& overrides) {
    for (const auto& [key, value] : overrides) {
      const auto dot = key.find('.');
      const std::string sec = key.substr(0, dot), k = key.substr(dot + 1);
      toml::table parsed = override_value(value);
      if (!raw.contains(sec)) raw.insert(sec, toml::table{});
      if (auto* t = raw[sec].as_table()) t->insert_or_assign(k, *parsed.get("v"));
      else fail(sec, "", "is not a table");
    }
    check_unknown(raw);
    Case c{};
    c.file = source_;
    std::vector<const Spec*> computed;
    for (const auto& spec : table()) {
      const toml::node* node = raw[spec.section][spec.key].node();
      if (node) {
        assign(c, spec, *node);
      } else if (std::holds_alternative<Required>(spec.def)) {
        fail(spec.section, spec.key, "missing; required, " + allowed_text(spec) + (spec.doc[0] ? " — " + std::string(spec.doc) : ""));
      } else if (std::holds_alternative<Computed>(spec.def)) {
        computed.push_back(&spec);
      } else {
        assign_default(c, spec);
      }
    }
    const Context x{source_, [this](const std::string& sec, const std::string& key, const std::string& what) {
                      fail(sec, key, what);
                    }};
    resolve_profile(c, raw);  // before the computed defaults: eta_max follows from the profile's Bed
    resolve_terrain(c, raw, std::filesystem::path(source_).parent_path(), x.fail);
    check_implied(c, raw);
    for (const Spec* spec : computed) std::get<Computed>(spec->def).compute(c, *spec, x);
    if (!c.bed) c.bed = std::make_shared<const Bed>(straight_bed(c));  // after bed.length's default
    parse_choices(c);
    check_consistency(c, x);
    fill_resolved(c);
    return c;
  }

 private:
  // [[x, y], ...] as points (finite numbers).
  Points points(const Spec& s, const toml::node& n, const std::string& want) const {
    const toml::array* a = n.as_array();
    if (!a) fail(s.section, s.key, want);
    Points out;
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::array* q = (*a)[k].as_array();
      std::optional<double> x, y;
      auto num = [](const toml::node& v) -> std::optional<double> {
        if (v.is_floating_point()) return v.as_floating_point()->get();
        if (v.is_integer()) return static_cast<double>(v.as_integer()->get());
        return std::nullopt;
      };
      if (q && q->size() == 2) x = num((*q)[0]), y = num((*q)[1]);
      if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
        fail(s.section, s.key, fmt::format("point {} is not a pair of finite numbers [x, y]; allowed: {}", k + 1,
                                           allowed_text(s)));
      out.push_back({*x, *y});
    }
    return out;
  }

  // bed.profile_file, relative to the case file's folder (case/terrain.hpp reads it).
  Points read_profile(const std::string& file) const {
    namespace fs = std::filesystem;
    const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : fs::path(source_).parent_path() / file;
    return read_points(path, [this](const std::string& s, const std::string& k, const std::string& what) { fail(s, k, what); },
                       "bed", "profile_file");
  }

  // A terrain profile: its points read and checked as points, then the case's Bed through them
  // (its inclination and length are the Bed's: implied_by_bed).
  void resolve_profile(Case& c, const toml::table& raw) const {
    const bool inline_profile = raw["bed"]["profile"].node() != nullptr;
    if (inline_profile && !c.profile_file.empty())
      fail("bed", "profile_file", "given with bed.profile; allowed: one of the two");
    if (!c.profile_file.empty()) c.profile = read_profile(c.profile_file);
    if (c.profile.empty()) return;
    const char* key = inline_profile ? "profile" : "profile_file";
    if (c.runout_length > 0.0) fail("bed", "runout_length", std::string("is for a straight bed; allowed: 0 with bed.") + key);
    if (c.dimension != 2) fail("bed", key, "is for 2D only (3D terrain is not built yet); allowed: case.dimension = 2");
    if (c.profile.size() < 2)
      fail("bed", key, fmt::format("has {} point{}; allowed: at least 2", c.profile.size(), c.profile.size() == 1 ? "" : "s"));
    std::vector<Bed::P> world;
    for (std::size_t k = 0; k < c.profile.size(); ++k) {
      if (k > 0 && !(c.profile[k][0] > c.profile[k - 1][0]))
        fail("bed", key, fmt::format("point {} (x = {} m) does not lie beyond point {} (x = {} m); allowed: x increasing",
                                     k + 1, c.profile[k][0], k, c.profile[k - 1][0]));
      world.emplace_back(c.profile[k][0], c.profile[k][1]);
    }
    c.bed = std::make_shared<const Bed>(world);
    const double inclination = c.bed->frame_inclination();
    if (inclination < 0.0 || inclination > 80.0)
      fail("bed", key, fmt::format("its first segment rises at {:.3g} deg; allowed: a first segment level or falling "
                                   "(0 to 80 deg down towards +x)", -inclination));
  }

  // A straight bed of bed.length at bed.inclination, and a level run-out zone of
  // bed.runout_length after it (a flume: a polyline of three points).
  static Bed straight_bed(const Case& c) {
    if (!(c.runout_length > 0.0)) return Bed::straight(c.inclination, c.length);
    const double th = c.inclination * reference::degree;
    const Bed::P foot(c.length * std::cos(th), -c.length * std::sin(th));
    return Bed({Bed::P(0.0, 0.0), foot, foot + Bed::P(c.runout_length, 0.0)});
  }

  // What a profile or a DEM sets may be given too (a resolved case read back), with its value only.
  void check_implied(const Case& c, const toml::table& raw) const {
    const std::string by = !c.surface_file.empty() ? "surface_file" : c.profile_file.empty() ? "profile" : "profile_file";
    for (const auto& [k, v] : implied_by_bed(c))
      if (const toml::node* n = raw["bed"][k].node(); n && !(std::abs(n->value_or(0.0) - v) <= 1e-9 * std::max(1.0, v)))
        fail("bed", k, fmt::format("is set by bed.{} ({:.10g}); allowed: leave it out with {}", by, v,
                                   c.surface ? "a DEM" : "a profile"));
  }

  void check_unknown(const toml::table& raw) const {
    const auto known_sections = sections();
    for (const auto& [sec_key, sec_node] : raw) {
      const std::string sec(sec_key.str());
      if (std::find(known_sections.begin(), known_sections.end(), sec) == known_sections.end())
        fail(sec, "", "unknown section" + suggestion(sec, known_sections) + "; sections: " + join(known_sections));
      const toml::table* t = sec_node.as_table();
      if (!t) fail(sec, "", "must be a table ([" + sec + "]), got " + node_type_name(sec_node));
      const auto known = keys_of(sec);
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (std::find(known.begin(), known.end(), key) == known.end())
          fail(sec, key, "unknown key" + suggestion(key, known) + "; keys of [" + sec + "]: " + join(known));
      }
    }
  }

  void check_range(const Spec& s, double v) const {
    const bool low = s.min_open ? v <= s.min : v < s.min;
    const bool high = s.max_open ? v >= s.max : v > s.max;
    if (!std::isfinite(v) || low || high)
      fail(s.section, s.key, fmt::format("{} is out of range; allowed: {}", fmt_number(v), allowed_text(s)));
  }

  void assign(Case& c, const Spec& s, const toml::node& n) const {
    const std::string want = "expected " + type_name(s.field) + (s.unit[0] ? std::string(" [") + s.unit + "]" : "") +
                             ", got " + node_type_name(n) + "; allowed: " + allowed_text(s);
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            std::optional<double> v;
            if (n.is_floating_point()) v = n.as_floating_point()->get();
            else if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
            if (!v) fail(s.section, s.key, want);
            check_range(s, *v);
            c.*member = *v;
          } else if constexpr (std::is_same_v<T, int>) {
            if (!n.is_integer()) fail(s.section, s.key, want);
            const auto v = n.as_integer()->get();
            check_range(s, static_cast<double>(v));
            c.*member = static_cast<int>(v);
          } else if constexpr (std::is_same_v<T, bool>) {
            if (!n.is_boolean()) fail(s.section, s.key, want);
            c.*member = n.as_boolean()->get();
          } else if constexpr (std::is_same_v<T, Points>) {
            c.*member = points(s, n, want);
          } else {
            if (!n.is_string()) fail(s.section, s.key, want);
            const std::string v = n.as_string()->get();
            if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), v) == s.choices.end())
              fail(s.section, s.key, "\"" + printable(v) + "\" is not allowed" + suggestion(v, s.choices) + "; allowed: " + allowed_text(s));
            c.*member = v;
          }
        },
        s.field);
  }

  void assign_default(Case& c, const Spec& s) const {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, double>) c.*member = std::get<double>(s.def);
          else if constexpr (std::is_same_v<T, int>) c.*member = std::get<int>(s.def);
          else if constexpr (std::is_same_v<T, bool>) c.*member = std::get<bool>(s.def);
          else if constexpr (std::is_same_v<T, Points>) c.*member = {};
          else c.*member = std::get<const char*>(s.def);
        },
        s.field);
  }

  // The choices as enums, once: hot code never compares strings.
  static void parse_choices(Case& c) {
    auto condition = [](const std::string& v) {
      return v == "free-slip" ? BedCondition::free_slip : v == "friction" ? BedCondition::friction : BedCondition::no_slip;
    };
    c.setup_kind = c.setup == "simple_shear" ? Setup::simple_shear : Setup::collapse;
    c.bed_condition = condition(c.condition);
    // A DEM has no side walls; its dummies' normals lean across (z), which the solver would take for
    // a side wall's (Solver::condition_of): they carry the bed's condition.
    c.side_wall_condition = c.surface ? c.bed_condition : condition(c.side_condition);
    c.column_shape = c.shape == "cylinder" ? ColumnShape::cylinder : ColumnShape::box;
    c.kernel_type = parse_kernel(c.kernel);
    c.diffusion_model = parse_diffusion(c.diffusion);
    c.corrected_gradient = c.velocity_gradient == "corrected";
    c.summation_density = c.density_update == "summation";
  }

  void fill_resolved(Case& c) const {
    for (const auto& s : table()) {
      if (!c.resolved.contains(s.section)) c.resolved.insert(s.section, toml::table{});
      toml::table& t = *c.resolved[s.section].as_table();
      std::visit(
          [&](auto member) {
            using T = std::remove_reference_t<decltype(c.*member)>;
            if constexpr (std::is_same_v<T, Points>) {
              toml::array a;
              for (const auto& q : c.*member) a.push_back(toml::array{q[0], q[1]});
              t.insert_or_assign(s.key, std::move(a));
            } else {
              t.insert_or_assign(s.key, c.*member);
            }
          },
          s.field);
    }
    for (const auto& [k, v] : implied_by_bed(c)) c.resolved["bed"].as_table()->insert_or_assign(k, v);
  }

  std::string source_;
  std::map<std::string, std::string> origin_;
};

}  // namespace

std::pair<std::string, std::string> parse_override(const std::string& arg) {
  const auto eq = arg.find('=');
  const auto dot = arg.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw Error("--set " + arg + ": expected section.key=value, e.g. --set numerics.particle_spacing=0.004");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

// toml++ builds (and walks, recursively) one table per dot of a dotted key: a key thousands of
// levels deep overflows the stack. gransph's keys are two levels deep; refuse anything deeper
// than 64 before parsing: the dots of one key, outside strings, counted from the start of its line,
// a '{' or a ',' to its '=' (keys cannot span lines; a float in an array adds one dot at most).
static void check_key_depth(const std::string& text, const std::string& source_name) {
  constexpr int max_depth = 64;
  int line = 1, dots = 0;
  char quote = 0;       // inside a one-line string: its quote character
  bool multi = false;   // inside a multi-line string
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    const bool triple = i + 2 < text.size() && (ch == '"' || ch == '\'') && text[i + 1] == ch && text[i + 2] == ch;
    if (ch == '\n') {
      ++line, dots = 0;
      if (!multi) quote = 0;
    } else if (multi) {
      if (triple && ch == quote) multi = false, quote = 0, i += 2;
    } else if (quote) {
      if (ch == '\\' && quote == '"') ++i;
      else if (ch == quote) quote = 0;
    } else if (triple) {
      multi = true, quote = ch, i += 2;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (ch == '=' || ch == '{' || ch == ',') {
      dots = 0;
    } else if (ch == '.' && ++dots > max_depth) {
      throw CaseError(source_name, "", fmt::format("line {}: a key nested more than {} levels deep; allowed: "
                                                   "[section] key = value (a dotted key at most {} levels)",
                                                   line, max_depth, max_depth));
    }
  }
}

std::vector<std::pair<const char*, double>> implied_by_bed(const Case& c) {
  if (!c.bed || (c.profile.empty() && !c.surface)) return {};
  std::vector<std::pair<const char*, double>> out = {{"inclination", c.bed->frame_inclination()}, {"length", c.bed->length()}};
  if (c.surface) out.emplace_back("width", c.surface->width());
  return out;
}

const std::shared_ptr<const Bed>& bed_of(const Case& c) {
  if (!c.bed) throw std::logic_error("a case without its Bed: load it through load_case");
  return c.bed;
}

Case load_case_from_string(const std::string& text, const std::string& source_name, const Overrides& overrides) {
  toml::table raw;
  check_key_depth(text, source_name);
  try {
    raw = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw CaseError(source_name, "", fmt::format("line {}, column {}: not valid TOML: {}", where.line, where.column,
                                                 std::string(e.description())));
  }
  return Loader(source_name, overrides).load(std::move(raw), overrides);
}

Case load_case(const std::string& path, const Overrides& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw CaseError(path, "", "cannot read the case file: no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path, "", "cannot read the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_case_from_string(ss.str(), path, overrides);
}

std::string to_toml(const Case& c) {
  std::stringstream ss;
  ss << "# resolved case (every key, defaults filled in) from " << c.file << "\n";
  for (const auto& sec : sections()) {
    ss << "\n[" << sec << "]\n";
    for (const auto& spec : table()) {
      if (sec != spec.section) continue;
      const toml::node* n = c.resolved[sec][spec.key].node();
      std::stringstream v;
      if (n->is_floating_point()) v << fmt::format("{:.10g}", n->as_floating_point()->get());
      else v << toml::toml_formatter{*n};
      const std::string val = v.str();
      // Keep floats visibly floats in TOML.
      std::string out = val;
      if (n->is_floating_point() && out.find_first_of(".eEn") == std::string::npos) out += ".0";
      ss << spec.key << " = " << out << "\n";
    }
  }
  return ss.str();
}

std::vector<KeyDoc> schema_documentation() {
  std::vector<KeyDoc> out;
  for (const auto& s : table())
    out.push_back({s.section, s.key, type_name(s.field), s.unit, default_text(s.def), allowed_text(s), s.doc});
  return out;
}

}  // namespace gransph

#include "gransph/render/fields.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace gransph::render {

const std::vector<Field>& fields() {
  static const std::vector<Field> table{
      {"plastic_strain", "plastic strain", "accumulated plastic strain [-]", "plastic_strain", ColourMap::viridis, 1,
       true, false},
      {"speed", "speed", "speed [m/s]", "speed", ColourMap::plasma, 1, false, false},
      {"pressure", "pressure", "pressure p = -tr(σ)/3 [Pa]", "pressure", ColourMap::inferno, 1, false, false},
      {"density", "density", "density ρ [kg/m³]", "density", ColourMap::cividis, 1, false, true},
      {"displacement", "displacement", "displacement from the start, magnitude [m]", "displacement (its magnitude)",
       ColourMap::magma, 3, false, false},
      {"eta", "η", "diffusive term's coefficient η [Pa s]", "eta (the diffusive term's coefficient)",
       ColourMap::viridis, 1, true, false},
  };
  return table;
}

namespace {
// "a, b, c or d".
template <typename Table, typename Name>
std::string names_of(const Table& all, Name name) {
  std::string out;
  for (size_t k = 0; k < all.size(); ++k) out += (k == 0 ? "" : k + 1 == all.size() ? " or " : ", ") + std::string(name(all[k]));
  return out;
}
}  // namespace

std::string field_names() {
  return names_of(fields(), [](const Field& f) { return f.array; });
}

const Field& field(const std::string& array) {
  for (const Field& f : fields())
    if (array == f.array) return f;
  throw std::runtime_error(fmt::format("unknown field '{}' (expected {})", array, field_names()));
}

// The hazard maps: depths and speeds are 0 where the flow never was (left transparent); the arrival
// time is 0 under the release and no-data where the flow never arrived.
const std::vector<HazardMap>& hazard_maps() {
  static const std::vector<HazardMap> table{
      {"max_flow_height", "largest flow depth", "largest flow depth over the run (vertical) [m]",
       "max_flow_height (the largest flow depth)", ColourMap::ylorrd, true},
      {"max_speed", "largest speed", "largest speed over the run [m/s]", "max_speed (the largest speed)",
       ColourMap::plasma, true},
      {"deposit_depth", "deposit depth", "deposit depth at the end (vertical) [m]",
       "deposit_depth (the flow depth at the end)", ColourMap::ylorrd, true},
      {"arrival_time", "arrival time", "arrival time [s]", "arrival_time (the first time the flow is 5 % of dx deep)",
       ColourMap::viridis, false},
  };
  return table;
}

std::string hazard_map_names() {
  return names_of(hazard_maps(), [](const HazardMap& m) { return m.name; });
}

const HazardMap& hazard_map(const std::string& name) {
  for (const HazardMap& m : hazard_maps())
    if (name == m.name) return m;
  throw std::runtime_error(fmt::format("unknown map '{}' (expected {})", name, hazard_map_names()));
}

}  // namespace gransph::render

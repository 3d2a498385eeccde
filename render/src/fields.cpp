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

std::string field_names() {
  std::string out;
  const auto& all = fields();
  for (size_t k = 0; k < all.size(); ++k) out += (k == 0 ? "" : k + 1 == all.size() ? " or " : ", ") + std::string(all[k].array);
  return out;
}

const Field& field(const std::string& array) {
  for (const Field& f : fields())
    if (array == f.array) return f;
  throw std::runtime_error(fmt::format("unknown field '{}' (expected {})", array, field_names()));
}

}  // namespace gransph::render

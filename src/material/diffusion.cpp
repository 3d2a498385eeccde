#include "material/diffusion.hpp"

#include "core/error.hpp"

namespace gransph {

Diffusion parse_diffusion(const std::string& name) {
  if (name == "dp") return Diffusion::dp;
  if (name == "mc") return Diffusion::mc;
  if (name == "eta0") return Diffusion::eta0;
  if (name == "none") return Diffusion::none;
  if (name == "artificial_viscosity") return Diffusion::artificial_viscosity;
  throw Error("unknown diffusion model '" + name + "'");
}

std::string to_string(Diffusion d) {
  switch (d) {
    case Diffusion::dp: return "dp";
    case Diffusion::mc: return "mc";
    case Diffusion::eta0: return "eta0";
    case Diffusion::none: return "none";
    case Diffusion::artificial_viscosity: return "artificial_viscosity";
  }
  return "?";
}

}  // namespace gransph

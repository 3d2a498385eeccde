#include "sph/kernel.hpp"

#include <cmath>

#include "core/error.hpp"

namespace gransph {

Kernel::Kernel(KernelType type, double h, int dim) : type_(type), h_(h), inv_h_(1.0 / h) {
  if (dim != 2 && dim != 3) throw Error("internal: kernels are normalised for 2D and 3D, not " + std::to_string(dim) + "D");
  const double pi = M_PI;
  if (type == KernelType::cubic_spline)
    norm_ = (dim == 2 ? 10.0 / (7.0 * pi * h * h) : 1.0 / (pi * h * h * h));
  else
    norm_ = (dim == 2 ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h));
}

KernelType parse_kernel(const std::string& name) {
  if (name == "cubic_spline") return KernelType::cubic_spline;
  if (name == "wendland_c2") return KernelType::wendland_c2;
  throw Error("unknown kernel '" + name + "'");
}

std::string to_string(KernelType type) {
  return type == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2";
}

}  // namespace gransph

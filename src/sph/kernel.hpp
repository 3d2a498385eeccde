#pragma once
// Smoothing kernels with compact support 2h (docs/method.md §2): cubic B-spline (default, Bui et al.
// 2008) and Wendland C2. `gradient_factor(r)` = (dW/dr)/r, so ∇_a W_ab = gradient_factor(r_ab) x_ab.
#include <string>

namespace gransph {

enum class KernelType { cubic_spline, wendland_c2 };

class Kernel {
 public:
  // Normalised in `dim` = 2 or 3 dimensions.
  Kernel(KernelType type, double h, int dim);

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }
  KernelType type() const { return type_; }

  double W(double r) const {
    return type_ == KernelType::cubic_spline ? W<KernelType::cubic_spline>(r) : W<KernelType::wendland_c2>(r);
  }
  // (dW/dr) / r, finite at r = 0.
  double gradient_factor(double r) const {
    return type_ == KernelType::cubic_spline ? gradient_factor<KernelType::cubic_spline>(r)
                                             : gradient_factor<KernelType::wendland_c2>(r);
  }

  // The same for a kernel type known at compile time (hot loops choose it once, outside).
  template <KernelType T>
  double W(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if constexpr (T == KernelType::cubic_spline) {
      // (A branch on q < 1, mispredicted about half the time over a support, is still cheaper
      // than both pieces and a select: 985 k mispredictions against 113 M more instructions in
      // 40 steps of the 5 k column.)
      return q < 1.0 ? norm_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
                     : norm_ * 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
    }
    const double t = 1.0 - 0.5 * q;
    return norm_ * t * t * t * t * (2.0 * q + 1.0);
  }
  template <KernelType T>
  double gradient_factor(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if constexpr (T == KernelType::cubic_spline) {
      // dW/dq = norm (-3q + 9/4 q²) for q<1, -3/4 norm (2-q)² for 1≤q<2
      if (q < 1.0) return norm_ * (-3.0 + 2.25 * q) * inv_h_ * inv_h_;
      return -0.75 * norm_ * (2.0 - q) * (2.0 - q) * inv_h_ / r;
    }
    // dW/dq = norm * (-5 q) (1 - q/2)^3
    const double t = 1.0 - 0.5 * q;
    return -5.0 * norm_ * t * t * t * inv_h_ * inv_h_;
  }

 private:
  KernelType type_;
  double h_, inv_h_, norm_;
};

KernelType parse_kernel(const std::string& name);  // "cubic_spline" | "wendland_c2"
std::string to_string(KernelType type);

}  // namespace gransph

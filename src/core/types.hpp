#pragma once
// Shared vocabulary: vector and tensor types of a spatial dimension Dim (2: plane strain, 3),
// particle kinds. The solver is a template on Dim, instantiated for 2 and 3 (case.dimension).
#include <Eigen/Dense>
#include <cstdint>

namespace gransph {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;  // tensors of the dimension: velocity gradient
using Tensor3 = Eigen::Matrix3d;              // full stress/strain-rate tensor (2D: σ_zz tracked)

enum class Kind : std::uint8_t { material = 0, boundary = 1 };

// A tensor of the dimension as 3×3 (plane strain: the zz and out-of-plane components zero).
template <int Dim>
inline Tensor3 embed(const Mat<Dim>& m) {
  if constexpr (Dim == 3) {
    return m;
  } else {
    Tensor3 t = Tensor3::Zero();
    t.template topLeftCorner<Dim, Dim>() = m;
    return t;
  }
}

// The components of σ that act in the dimension's space (the in-plane part in 2D).
template <int Dim>
inline Mat<Dim> in_space(const Tensor3& t) {
  return t.template topLeftCorner<Dim, Dim>();
}

// m += u vᵀ, column by column: the same products u_i v_j as Eigen's outer product,
// which the compiler does not always inline (a call per pair in the pair sums).
template <int Dim>
inline void add_outer(Mat<Dim>& m, const Vec<Dim>& u, const Vec<Dim>& v) {
  for (int j = 0; j < Dim; ++j) m.col(j) += v[j] * u;
}
// The upper triangle (i ≤ j) of m −= u vᵀ alone: for a sum of outer products known to be symmetric.
template <int Dim>
inline void sub_outer_upper(Mat<Dim>& m, const Vec<Dim>& u, const Vec<Dim>& v) {
  for (int j = 0; j < Dim; ++j)
    for (int i = 0; i <= j; ++i) m(i, j) -= u[i] * v[j];
}

}  // namespace gransph

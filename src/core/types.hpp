#pragma once
// Shared vocabulary: the spatial dimension, vector and tensor aliases, particle kinds.
// Only the files that must know the dimension (kernels, geometry, these aliases) use `dim`.
#include <Eigen/Dense>
#include <cstdint>

namespace gransph {

constexpr int dim = 2;  // plane strain; 3D later changes this and the geometry builders

using Vec = Eigen::Matrix<double, dim, 1>;
using Mat = Eigen::Matrix<double, dim, dim>;  // in-plane tensors: velocity gradient
using Tensor3 = Eigen::Matrix3d;              // full stress/strain-rate tensor (σ_zz tracked)

enum class Kind : std::uint8_t { material = 0, boundary = 1 };

// Embed an in-plane tensor into 3×3 (plane strain: zz and out-of-plane components zero).
inline Tensor3 embed(const Mat& m) {
  Tensor3 t = Tensor3::Zero();
  t.topLeftCorner<dim, dim>() = m;
  return t;
}

}  // namespace gransph

#include "material/material.hpp"

#include <cmath>

#include "case/case.hpp"
#include "core/error.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
// The model named `name`, of the I-th registered type or a later one.
template <std::size_t I = 0>
Models model_named(const std::string& name, const Case& c) {
  if constexpr (I == std::variant_size_v<Models>) {
    throw CaseError(c.file, "[material] model", "\"" + name + "\" is not a model");
  } else {
    using M = std::variant_alternative_t<I, Models>;
    if (name == M::name) return M::from_case(c);
    return model_named<I + 1>(name, c);
  }
}

template <std::size_t I = 0>
Material::Defaults defaults_named(const std::string& name) {
  if constexpr (I == std::variant_size_v<Models>) {
    throw Error("internal: no material model \"" + name + "\"");
  } else {
    using M = std::variant_alternative_t<I, Models>;
    if (name == M::name) return {M::default_pressure, M::default_diffusion, M::default_av_pairs, M::default_av_alpha};
    return defaults_named<I + 1>(name);
  }
}

template <std::size_t... I>
std::vector<std::string> names_of(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, Models>::name...};
}
}  // namespace

Material Material::from_case(const Case& c) { return Material(model_named(c.material_model, c)); }

std::vector<std::string> Material::names() { return names_of(std::make_index_sequence<std::variant_size_v<Models>>{}); }

Material::Defaults Material::defaults_of(const std::string& model) { return defaults_named(model); }

std::string Material::name() const {
  return visit([](const auto& m) { return std::string(m.name); });
}
double Material::p_wave_speed(double rho) const {
  return visit([&](const auto& m) { return m.p_wave_speed(rho); });
}
double Material::bulk_modulus() const {
  return visit([](const auto& m) { return m.bulk_modulus(); });
}
double Material::shear_modulus() const {
  return visit([](const auto& m) { return m.shear_modulus(); });
}
double Material::yield_stress(const Tensor3& sigma) const {
  return visit([&](const auto& m) { return m.yield_stress(sigma); });
}
bool Material::is_stress_free(const Tensor3& sigma, double rho) const {
  return visit([&](const auto& m) { return m.is_stress_free(sigma, rho); });
}
double Material::initial_density(const Tensor3& sigma0, double rho0) const {
  return visit([&](const auto& m) { return m.initial_density(sigma0, rho0); });
}
double Material::flowing_friction() const {
  return visit([](const auto& m) { return m.flowing_friction(); });
}
double Material::arrest_angle() const { return std::atan(flowing_friction()) / reference::degree; }

}  // namespace gransph

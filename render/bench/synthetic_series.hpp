// Synthetic runs in the solver's output format (<case>.pvd + frames/*.vtu, VTK XML binary
// appended, zlib), for the renderer's tests and benchmark.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gransph::render::synthetic {

struct Particles {
  std::vector<std::array<double, 3>> x;
  std::vector<int> kind;  // 0 material, 1 boundary
  std::vector<double> plastic_strain, speed;

  std::optional<double> dimension;  // written as field data `dimension` if set (3D frames: 3)
  std::vector<std::array<double, 3>> displacement;  // per particle if not empty; else zero
  std::vector<double> pressure, density, eta;        // per particle if not empty; else 0, 1500, 0
  std::optional<double> inclination;  // written as field data `inclination` [deg] if set

  void add(double px, double py, int k, double strain, double v) { add(px, py, 0.0, k, strain, v); }
  void add(double px, double py, double pz, int k, double strain, double v) {
    x.push_back({px, py, pz});
    kind.push_back(k);
    plastic_strain.push_back(strain);
    speed.push_back(v);
  }
};

// Writes one VTU with every array the solver writes; `spacing` (and p.dimension) as field data
// if given.
void write_vtu(const std::filesystem::path& path, const Particles& p, double time,
               std::optional<double> spacing);

// Writes dir/<case_name>.pvd and dir/frames/<case_name>_NNNNNN.vtu (NNNNNN from 0), frame i at
// time i * dt. Returns the pvd's path.
std::filesystem::path write_series(const std::filesystem::path& dir, const std::string& case_name,
                                   const std::vector<Particles>& frames, double dt,
                                   std::optional<double> spacing);

}  // namespace gransph::render::synthetic

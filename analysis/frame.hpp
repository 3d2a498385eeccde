// One frame of a run, as the solver writes it (io/vtu_writer): a .vtu (one rank), or a .pvtu
// (several ranks: VTK's parallel reader reads the pieces it lists as one grid). The one frame type
// and the one frame reader of everything above the solver: the slip surfaces, the report and the
// renderer all read frames through read_frame.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gransph::analysis {

// A point array: `components` values per particle, particle after particle.
struct PointArray {
  int components = 1;
  std::vector<double> values;
  double operator()(std::size_t i, int c = 0) const { return values[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)]; }
};

// A point array to read: its name and the components it must have.
struct ArrayRequest {
  std::string name;
  int components = 1;
  bool required = true;  // false: left out of Frame::arrays when the file has no such array
};

struct Frame {
  std::filesystem::path file;
  std::optional<double> time;              // field data TimeValue [s]
  std::optional<double> particle_spacing;  // field data particle_spacing [m]
  std::optional<double> dimension;         // field data dimension (3 in 3D frames)
  std::optional<double> inclination;       // field data inclination: the bed frame's angle [deg]
  std::vector<std::array<double, 3>> x;    // every particle, in the file's order (world frame)
  std::vector<int> kind;                   // 0: material; any other value: boundary
  std::map<std::string, PointArray> arrays;

  std::size_t size() const { return x.size(); }
  bool material(std::size_t i) const { return kind[i] == 0; }
  bool has(const std::string& name) const { return arrays.count(name) > 0; }
  const PointArray& array(const std::string& name) const;  // throws naming the file if it was not read
  // A 3D frame: field data dimension = 3, or any particle off the z = 0 plane.
  bool is_3d() const;
};

// Reads `file`: positions, kind (when there are particles), field data and the `arrays` asked.
// Throws std::runtime_error naming the file when it is missing or unreadable, or an array asked
// is missing or has another number of values or components.
Frame read_frame(const std::filesystem::path& file, const std::vector<ArrayRequest>& arrays);

// World frame → bed frame (x along the bed, y normal to it) for a bed inclined `degrees`: the
// transpose of vtu_writer's bed → world rotation; and back.
std::array<double, 2> to_bed(double x, double y, double degrees);
std::array<double, 2> to_world(double s, double n, double degrees);

}  // namespace gransph::analysis

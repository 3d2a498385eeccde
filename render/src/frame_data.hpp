// One frame of a run read from its VTU: material and boundary particles split apart, with only
// the point arrays that are drawn.
#pragma once

#include <vtkFloatArray.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gransph::render {

struct FrameData {
  std::optional<double> time;              // field data TimeValue [s]
  std::optional<double> particle_spacing;  // field data particle_spacing [m], if written
  std::optional<double> dimension;         // field data dimension (3 in 3D frames), if written
  std::optional<double> inclination;       // field data inclination: the bed frame's angle [deg], if written
  vtkSmartPointer<vtkPoints> material;     // kind 0
  vtkSmartPointer<vtkPoints> boundary;     // kind 1 (and any other non-zero kind)
  std::map<std::string, vtkSmartPointer<vtkFloatArray>> fields;  // on material points, by name
  std::map<std::string, double> field_max;                      // over material points
  std::map<std::string, double> field_min;                      // over material points
  std::array<double, 4> bounds{1, -1, 1, -1};  // xmin xmax ymin ymax of all particles; empty if min > max
  std::array<double, 2> z_bounds{1, -1};       // zmin zmax of all particles; empty if min > max

  // A 3D frame: field data dimension = 3, or any particle off the z = 0 plane. 2D frames have
  // every particle at z = 0 (and no dimension array, or dimension = 2).
  bool is_3d() const {
    return (dimension && *dimension == 3) ||
           (z_bounds[0] <= z_bounds[1] && (z_bounds[0] != 0 || z_bounds[1] != 0));
  }
};

// Reads `vtu` (positions with their z), keeping the scalar point arrays `fields` (each must exist
// with one component; "displacement" has three and is kept as its magnitude).
// Throws std::runtime_error naming the file on a missing or unreadable file or missing array.
FrameData read_frame(const std::filesystem::path& vtu, const std::vector<std::string>& fields);

// The particle spacing: the frame's particle_spacing if present, else the median nearest-
// neighbour distance of the boundary particles (a regular lattice), else of the material ones.
// Returns nullopt when there are fewer than two particles.
std::optional<double> infer_spacing(const FrameData& frame);

}  // namespace gransph::render

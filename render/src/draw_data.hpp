// What a scene draws of one frame (analysis/frame.hpp, read through analysis::read_frame): the
// material and boundary particles apart, as VTK points, with the drawn fields as float arrays on
// the material.
#pragma once

#include "analysis/frame.hpp"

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

struct DrawData {
  std::optional<double> time;              // field data TimeValue [s]
  std::optional<double> particle_spacing;  // field data particle_spacing [m], if written
  std::optional<double> inclination;       // field data inclination: the bed frame's angle [deg], if written
  bool three_d = false;                    // analysis::Frame::is_3d
  vtkSmartPointer<vtkPoints> material;     // kind 0
  vtkSmartPointer<vtkPoints> boundary;     // kind 1 (and any other non-zero kind)
  std::map<std::string, vtkSmartPointer<vtkFloatArray>> fields;  // on material points, by name
  std::map<std::string, double> field_max;                      // over material points
  std::map<std::string, double> field_min;                      // over material points
  std::array<double, 4> bounds{1, -1, 1, -1};  // xmin xmax ymin ymax of all particles; empty if min > max
  std::array<double, 2> z_bounds{1, -1};       // zmin zmax of all particles; empty if min > max

  bool is_3d() const { return three_d; }
};

// The frame's particles and the fields `fields` (arrays of fields.hpp's table; a vector field is
// drawn as its magnitude).
DrawData draw_data(const analysis::Frame& frame, const std::vector<std::string>& fields);
// Reads `file` (analysis::read_frame) with the arrays of `fields`, as draw_data. Throws
// std::runtime_error naming the file on a missing or unreadable file or a missing array.
DrawData read_draw_data(const std::filesystem::path& file, const std::vector<std::string>& fields);

// The particle spacing: the frame's particle_spacing if present, else the median nearest-
// neighbour distance of the boundary particles (a regular lattice), else of the material ones.
// Returns nullopt when there are fewer than two particles.
std::optional<double> infer_spacing(const DrawData& frame);

}  // namespace gransph::render

// The slip surfaces' files: one VTP (polylines) and one CSV per frame, their pvd; each written
// to a temporary name and renamed into place.
#pragma once

#include "slip.hpp"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>
#include <vector>

namespace gransph::render {

struct SlipFileInfo {
  double time, inclination, threshold, dead_zone_displacement;
};

// Polylines in the bed frame, written in the world frame (z = 0): cell data kind (0
// plastic_strain, 1 dead_zone) and line_id; field data TimeValue, slip_threshold,
// dead_zone_displacement.
void write_slip_vtp(const std::filesystem::path& file, const std::vector<slip::Polyline>& lines, const SlipFileInfo& info);
// line_id,kind,x,y (world frame), one row per point.
void write_slip_csv(const std::filesystem::path& file, const std::vector<slip::Polyline>& lines, double inclination);

struct SlipPvdEntry {
  double timestep;
  std::string file;  // relative to the pvd's folder
};
void write_slip_pvd(const std::filesystem::path& file, const std::vector<SlipPvdEntry>& entries);

// `text` to `file` through a temporary name beside it; throws std::runtime_error naming the file.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

// A slip VTP back (for drawing); throws std::runtime_error naming the file.
vtkSmartPointer<vtkPolyData> read_slip_vtp(const std::filesystem::path& file);

}  // namespace gransph::render

// The slip surfaces' files: per frame one VTP (2D: polylines, and a CSV; 3D: triangles), and
// their pvd; each written whole or not at all (io/atomic_file).
#pragma once

#include "analysis/slip/grid.hpp"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>
#include <vector>

namespace gransph::analysis {

struct SlipFileInfo {
  double time, inclination, threshold, dead_zone_displacement;
};

// Polylines in the bed frame, written in the world frame (z = 0): cell data kind (0
// plastic_strain, 1 dead_zone) and line_id; field data TimeValue, slip_threshold,
// dead_zone_displacement.
void write_slip_vtp(const std::filesystem::path& file, const std::vector<slip::Polyline>& lines, const SlipFileInfo& info);
// 3D: iso-surfaces in the bed frame (slip::iso_surface), written in the world frame as
// triangles, binary and zlib-compressed: cell data kind (0 plastic_strain, 1 dead_zone); the
// same field data.
struct SlipSurface {
  slip::LineKind kind;
  vtkSmartPointer<vtkPolyData> triangles;
};
void write_slip_surface_vtp(const std::filesystem::path& file, const std::vector<SlipSurface>& surfaces,
                            const SlipFileInfo& info);
// line_id,kind,x,y (world frame), one row per point.
void write_slip_csv(const std::filesystem::path& file, const std::vector<slip::Polyline>& lines, double inclination);

struct SlipPvdEntry {
  double timestep;
  std::string file;  // relative to the pvd's folder
};
void write_slip_pvd(const std::filesystem::path& file, const std::vector<SlipPvdEntry>& entries);

}  // namespace gransph::analysis

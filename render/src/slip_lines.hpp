// The slip surfaces' polylines (analysis/slip/files.hpp wrote them) read back for drawing.
#pragma once

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>

namespace gransph::render {

// A slip VTP; throws std::runtime_error naming the file.
vtkSmartPointer<vtkPolyData> read_slip_vtp(const std::filesystem::path& file);

// The title's legend for the slip surfaces, from a VTP's field data.
std::string slip_legend(vtkPolyData* lines);

}  // namespace gransph::render

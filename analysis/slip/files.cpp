#include "analysis/slip/files.hpp"

#include "analysis/file_error.hpp"
#include "analysis/frame.hpp"
#include "analysis/vtk_messages.hpp"
#include "io/atomic_file.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>


namespace fs = std::filesystem;

namespace gransph::analysis {
namespace {

// The field data (TimeValue, slip_threshold, dead_zone_displacement) and the file, written whole
// or not at all: ASCII (2D, small, readable by anyone who opens it) or binary, zlib-compressed (3D).
void write_vtp(const fs::path& file, vtkPolyData* data, const SlipFileInfo& info, bool ascii) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"TimeValue", info.time},
                                    {"slip_threshold", info.threshold},
                                    {"dead_zone_displacement", info.dead_zone_displacement}}) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, value);
    data->GetFieldData()->AddArray(a);
  }

  const fs::path tmp = temporary_name(file);
  VtkMessages messages;
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(tmp.c_str());
  if (ascii) {
    writer->SetDataModeToAscii();
  } else {
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
  }
  if (writer->Write() != 1 || writer->GetErrorCode() != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    const std::string why = messages.first_error();
    fail(file, "cannot write the VTP" + (why.empty() ? std::string() : " (" + why + ")"));
  }
  commit_file(tmp, file);
}

}  // namespace

void write_slip_vtp(const fs::path& file, const std::vector<slip::Polyline>& lines, const SlipFileInfo& info) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> kind, line_id;
  kind->SetName("kind");
  line_id->SetName("line_id");
  for (size_t l = 0; l < lines.size(); ++l) {
    cells->InsertNextCell(static_cast<vtkIdType>(lines[l].points.size()));
    for (const slip::Point& p : lines[l].points) {
      const auto w = to_world(p[0], p[1], info.inclination);
      cells->InsertCellPoint(points->InsertNextPoint(w[0], w[1], 0.0));
    }
    kind->InsertNextValue(static_cast<int>(lines[l].kind));
    line_id->InsertNextValue(static_cast<int>(l));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(cells);
  data->GetCellData()->AddArray(kind);
  data->GetCellData()->AddArray(line_id);
  data->GetCellData()->SetActiveScalars("kind");
  write_vtp(file, data, info, true);
}

void write_slip_surface_vtp(const fs::path& file, const std::vector<SlipSurface>& surfaces, const SlipFileInfo& info) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> triangles;
  vtkNew<vtkIntArray> kind;
  kind->SetName("kind");
  vtkNew<vtkIdList> ids;
  for (const SlipSurface& s : surfaces) {
    const vtkIdType first = points->GetNumberOfPoints();
    for (vtkIdType q = 0; q < s.triangles->GetNumberOfPoints(); ++q) {
      double x[3];
      s.triangles->GetPoint(q, x);
      const auto w = to_world(x[0], x[1], info.inclination);
      points->InsertNextPoint(w[0], w[1], x[2]);
    }
    for (vtkIdType t = 0; t < s.triangles->GetNumberOfCells(); ++t) {
      s.triangles->GetCellPoints(t, ids);
      triangles->InsertNextCell(ids->GetNumberOfIds());
      for (vtkIdType q = 0; q < ids->GetNumberOfIds(); ++q) triangles->InsertCellPoint(first + ids->GetId(q));
      kind->InsertNextValue(static_cast<int>(s.kind));
    }
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(triangles);
  data->GetCellData()->AddArray(kind);
  data->GetCellData()->SetActiveScalars("kind");
  write_vtp(file, data, info, false);
}

void write_slip_csv(const fs::path& file, const std::vector<slip::Polyline>& lines, double inclination) {
  std::string text = "line_id,kind,x,y\n";
  for (size_t l = 0; l < lines.size(); ++l)
    for (const slip::Point& p : lines[l].points) {
      const auto w = to_world(p[0], p[1], inclination);
      text += fmt::format("{},{},{:.9g},{:.9g}\n", l, slip::kind_name(lines[l].kind), w[0], w[1]);
    }
  write_file_atomically(file, text);
}

void write_slip_pvd(const fs::path& file, const std::vector<SlipPvdEntry>& entries) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& e : entries)
    text += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.timestep, e.file);
  text += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(file, text);
}

}  // namespace gransph::analysis

#include "slip_files.hpp"

#include "vtk_messages.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}", path.string(), what));
}

fs::path temporary(const fs::path& file) {
  return file.parent_path() / fmt::format(".{}.tmp{}", file.filename().string(), ::getpid());
}

void rename_into_place(const fs::path& tmp, const fs::path& file) {
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    fail(file, "cannot rename into place (" + ec.message() + ")");
  }
}

// Bed frame → world (vtu_writer's rotation by the inclination).
std::array<double, 2> world(const slip::Point& b, double inclination) {
  const double th = inclination * M_PI / 180, c = std::cos(th), s = std::sin(th);
  return {c * b[0] + s * b[1], -s * b[0] + c * b[1]};
}

}  // namespace

void write_text_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = temporary(file);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(file, "cannot write");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fail(file, "cannot write (disk full?)");
  }
  rename_into_place(tmp, file);
}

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
      const auto w = world(p, info.inclination);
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
  for (const auto& [name, value] : {std::pair<const char*, double>{"TimeValue", info.time},
                                    {"slip_threshold", info.threshold},
                                    {"dead_zone_displacement", info.dead_zone_displacement}}) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, value);
    data->GetFieldData()->AddArray(a);
  }

  const fs::path tmp = temporary(file);
  VtkMessages messages;
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToAscii();  // small, and readable by anyone who opens it
  if (writer->Write() != 1 || writer->GetErrorCode() != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    const std::string why = messages.first_error();
    fail(file, "cannot write the VTP" + (why.empty() ? std::string() : " (" + why + ")"));
  }
  rename_into_place(tmp, file);
}

void write_slip_csv(const fs::path& file, const std::vector<slip::Polyline>& lines, double inclination) {
  std::string text = "line_id,kind,x,y\n";
  for (size_t l = 0; l < lines.size(); ++l)
    for (const slip::Point& p : lines[l].points) {
      const auto w = world(p, inclination);
      text += fmt::format("{},{},{:.9g},{:.9g}\n", l, slip::kind_name(lines[l].kind), w[0], w[1]);
    }
  write_text_atomically(file, text);
}

void write_slip_pvd(const fs::path& file, const std::vector<SlipPvdEntry>& entries) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& e : entries)
    text += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.timestep, e.file);
  text += "  </Collection>\n</VTKFile>\n";
  write_text_atomically(file, text);
}

vtkSmartPointer<vtkPolyData> read_slip_vtp(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "no such VTP file");
  VtkMessages messages;
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(file.c_str())) fail(file, "not a VTK XML PolyData (.vtp) file");
  reader->SetFileName(file.c_str());
  reader->Update();
  const std::string why = messages.first_error();
  if (!why.empty() || reader->GetErrorCode() != 0)
    fail(file, "cannot read the VTP (" + (why.empty() ? std::string("corrupt or truncated") : why) + ")");
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}

}  // namespace gransph::render

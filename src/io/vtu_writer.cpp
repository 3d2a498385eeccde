#include "io/vtu_writer.hpp"

#include <cmath>

#include <fmt/format.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "material/drucker_prager.hpp"

namespace gransph {

namespace {
vtkNew<vtkDoubleArray> double_array(const char* name, int components, vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  return a;
}
}  // namespace

template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& p, const FrameInfo& info) {
  const auto n = static_cast<vtkIdType>(p.size());
  const double th = info.inclination_deg * M_PI / 180.0;
  // Bed frame → world: the bed's x axis points down the slope, (cos θ, −sin θ); z across is z.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = std::cos(th), R(0, 1) = std::sin(th);
  R(1, 0) = -std::sin(th), R(1, 1) = std::cos(th);
  const Mat<Dim> Rd = R.topLeftCorner<Dim, Dim>();
  // A vector of the dimension in the world frame, as three components (z = 0 in 2D).
  auto world = [&](const Vec<Dim>& v) {
    const Vec<Dim> w = Rd * v;
    return Eigen::Vector3d(w.x(), w.y(), Dim == 3 ? w[Dim - 1] : 0.0);
  };

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto velocity = double_array("velocity", 3, n);
  auto speed = double_array("speed", 1, n);
  auto plastic = double_array("plastic_strain", 1, n);
  auto stress = double_array("stress", 6, n);
  auto pressure = double_array("pressure", 1, n);
  auto density = double_array("density", 1, n);
  auto eta = double_array("eta", 1, n);
  auto displacement = double_array("displacement", 3, n);
  vtkNew<vtkIntArray> kind;
  kind->SetName("kind");
  kind->SetNumberOfTuples(n);
  vtkNew<vtkTypeInt64Array> id;
  id->SetName("id");
  id->SetNumberOfTuples(n);

  for (vtkIdType i = 0; i < n; ++i) {
    const bool mat = p.is_material(static_cast<std::size_t>(i));
    const Eigen::Vector3d x = world(p.x[i]);
    points->SetPoint(i, x.x(), x.y(), x.z());
    const Eigen::Vector3d u = mat ? world(p.u[i]) : Eigen::Vector3d::Zero();
    velocity->SetTuple3(i, u.x(), u.y(), u.z());
    speed->SetValue(i, Dim == 3 ? u.norm() : u.template head<2>().norm());
    plastic->SetValue(i, mat ? p.plastic_strain[i] : 0.0);
    const Eigen::Matrix3d s = R * p.sigma[i] * R.transpose();
    const double st[6] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(0, 2)};
    stress->SetTuple(i, st);
    pressure->SetValue(i, -s.trace() / 3.0);
    density->SetValue(i, p.rho[i]);
    eta->SetValue(i, mat ? p.eta[i] : 0.0);
    const Eigen::Vector3d d = mat ? world(p.x[i] - p.x0[i]) : Eigen::Vector3d::Zero();
    displacement->SetTuple3(i, d.x(), d.y(), d.z());
    kind->SetValue(i, mat ? 0 : 1);
    id->SetValue(i, p.id[i]);
  }

  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(n + 1);
  connectivity->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) offsets->SetValue(i, i), connectivity->SetValue(i, i);
  offsets->SetValue(n, n);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_VERTEX, cells);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(velocity), static_cast<vtkDataArray*>(speed),
                          static_cast<vtkDataArray*>(plastic), static_cast<vtkDataArray*>(stress),
                          static_cast<vtkDataArray*>(pressure), static_cast<vtkDataArray*>(density),
                          static_cast<vtkDataArray*>(eta), static_cast<vtkDataArray*>(displacement),
                          static_cast<vtkDataArray*>(kind), static_cast<vtkDataArray*>(id)})
    grid->GetPointData()->AddArray(a);
  grid->GetPointData()->SetActiveScalars("plastic_strain");
  grid->GetPointData()->SetActiveVectors("velocity");

  auto field = [&](const char* name, double v) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, v);
    grid->GetFieldData()->AddArray(a);
  };
  field("TimeValue", info.time);
  field("particle_spacing", info.particle_spacing);
  field("inclination", info.inclination_deg);
  if (Dim == 3) field("dimension", 3.0);

  const auto tmp = temporary_name(path);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  writer->SetCompressionLevel(1);  // fast; the arrays compress well even so
  // VTK reports failures (a full disk) on the console by default; collect them for one clear line.
  std::string vtk_message, pipeline_message;
  auto collect = [](vtkObject*, unsigned long, void* client, void* call) {
    auto& m = *static_cast<std::string*>(client);
    if (m.empty() && call) m = static_cast<const char*>(call);
  };
  vtkNew<vtkCallbackCommand> on_error, on_pipeline_error;
  on_error->SetClientData(&vtk_message);
  on_error->SetCallback(collect);
  on_pipeline_error->SetClientData(&pipeline_message);  // "returned failure for request": no news
  on_pipeline_error->SetCallback(collect);
  writer->AddObserver(vtkCommand::ErrorEvent, on_error);
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, on_pipeline_error);
  if (writer->Write() != 1 || writer->GetErrorCode() != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    const unsigned long code = writer->GetErrorCode();
    std::string why;
    if (code == vtkErrorCode::OutOfDiskSpaceError) why = "no space left on the device (disk full)";
    else if (code == vtkErrorCode::CannotOpenFileError) why = "cannot create the file (folder not writable?)";
    else if (const auto sp = std::filesystem::space(path.parent_path(), ec); !ec && sp.available < (1u << 20))
      why = "no space left on the device (disk full)";
    else why = "the VTK writer failed" + (vtk_message.empty() ? std::string() : ": " + vtk_message);
    throw Error("cannot write " + path.string() + ": " + why);
  }
  commit_file(tmp, path);
}

template void write_vtu(const std::filesystem::path&, const Particles<2>&, const FrameInfo&);
template void write_vtu(const std::filesystem::path&, const Particles<3>&, const FrameInfo&);

void PvdFile::add(double time, const std::string& relative_file) {
  frames_.emplace_back(time, relative_file);
  write();
}

void PvdFile::write() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [t, file] : frames_)
    xml += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, xml);
}

}  // namespace gransph

#include "io/vtu_writer.hpp"

#include <type_traits>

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

namespace gransph {

namespace {
vtkNew<vtkDoubleArray> double_array(const char* name, int components, vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  return a;
}

// The XML type name of an array's values.
std::string xml_type(vtkDataArray* a) {
  const int size = a->GetDataTypeSize();
  switch (a->GetDataType()) {
    case VTK_DOUBLE: return "Float64";
    case VTK_FLOAT: return "Float32";
    case VTK_UNSIGNED_CHAR: return "UInt8";
    default: return fmt::format("Int{}", 8 * size);
  }
}

// Computational frame → world (for a straight bed the bed's x axis points down the slope,
// (cos θ, −sin θ)); z across is z. A vector of the dimension as three components (z = 0 in 2D).
template <int Dim>
struct ToWorld {
  Eigen::Matrix3d R;
  Mat<Dim> Rd = R.topLeftCorner<Dim, Dim>();
  Eigen::Vector3d operator()(const Vec<Dim>& v) const {
    const Vec<Dim> w = Rd * v;
    return Eigen::Vector3d(w.x(), w.y(), Dim == 3 ? w[Dim - 1] : 0.0);
  }
};

// The registry's output fields, each as its type asks: scalars as they are, vectors and
// (symmetric) tensors in the world frame, ids as 64-bit integers.
template <int Dim>
void add_registry_fields(vtkPointData* point_data, const Particles<Dim>& p, const ToWorld<Dim>& world) {
  const auto n = static_cast<vtkIdType>(p.size());
  const Eigen::Matrix3d& R = world.R;
  Particles<Dim>::for_each_field(p, [&](const auto& v, const Field& f) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if (!f.vtu) return;
    const auto written = static_cast<vtkIdType>(p.count(f.vtu_range));
    if constexpr (std::is_same_v<T, std::int64_t>) {
      vtkNew<vtkTypeInt64Array> a;
      a->SetName(f.vtu);
      a->SetNumberOfTuples(n);
      for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, i < written ? v[i] : 0);
      point_data->AddArray(a);
    } else if constexpr (std::is_same_v<T, double>) {
      auto a = double_array(f.vtu, 1, n);
      for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, i < written ? v[i] : 0.0);
      point_data->AddArray(a);
    } else if constexpr (std::is_same_v<T, Vec<Dim>>) {
      auto a = double_array(f.vtu, 3, n);
      for (vtkIdType i = 0; i < n; ++i) {
        const Eigen::Vector3d w = i < written ? world(v[i]) : Eigen::Vector3d::Zero();
        a->SetTuple3(i, w.x(), w.y(), w.z());
      }
      point_data->AddArray(a);
    } else if constexpr (!std::is_same_v<T, Tensor3>) {
      // (a registry field of another type, the 2D velocity gradient, is not written: f.vtu is nullptr)
      throw Error(std::string("internal: the VTU writer cannot write ") + f.name);
    } else {
      auto a = double_array(f.vtu, 6, n);
      for (vtkIdType i = 0; i < n; ++i) {
        const Eigen::Matrix3d s = i < written ? Eigen::Matrix3d(R * v[i] * R.transpose()) : Eigen::Matrix3d::Zero();
        const double st[6] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(0, 2)};
        a->SetTuple(i, st);
      }
      point_data->AddArray(a);
    }
  });

}

// Derived: the points, and what users colour by that no field holds as such.
template <int Dim>
void add_points_and_derived(vtkUnstructuredGrid* grid, const Particles<Dim>& p, const ToWorld<Dim>& world,
                            const FrameInfo& info) {
  const auto n = static_cast<vtkIdType>(p.size());
  const Eigen::Matrix3d& R = world.R;
  const Eigen::Vector3d origin = info.bed.world_origin();
  const bool surface = info.bed.surface() != nullptr;  // (a profile's origin lies at z = 0)
  vtkPointData* point_data = grid->GetPointData();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto speed = double_array("speed", 1, n);
  auto pressure = double_array("pressure", 1, n);
  auto displacement = double_array("displacement", 3, n);
  vtkNew<vtkIntArray> kind;
  kind->SetName("kind");
  kind->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const bool mat = p.is_material(static_cast<std::size_t>(i));
    const Eigen::Vector3d x = world(p.x[i]);
    points->SetPoint(i, origin.x() + x.x(), origin.y() + x.y(), surface ? origin.z() + x.z() : x.z());
    const Eigen::Vector3d u = mat ? world(p.u[i]) : Eigen::Vector3d::Zero();
    speed->SetValue(i, Dim == 3 ? u.norm() : u.template head<2>().norm());
    const Eigen::Matrix3d s = R * p.sigma[i] * R.transpose();
    pressure->SetValue(i, -s.trace() / 3.0);
    const Eigen::Vector3d d = mat ? world(p.x[i] - p.x0[i]) : Eigen::Vector3d::Zero();
    displacement->SetTuple3(i, d.x(), d.y(), d.z());
    kind->SetValue(i, mat ? 0 : 1);
  }
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(speed), static_cast<vtkDataArray*>(pressure),
                          static_cast<vtkDataArray*>(displacement), static_cast<vtkDataArray*>(kind)})
    point_data->AddArray(a);
  grid->SetPoints(points);
}

// The particles as vertices: cell i is point i.
void add_vertices(vtkUnstructuredGrid* grid, vtkIdType n) {
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(n + 1);
  connectivity->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) offsets->SetValue(i, i), connectivity->SetValue(i, i);
  offsets->SetValue(n, n);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  grid->SetCells(VTK_VERTEX, cells);
}

// The field data: the time, the spacing, the frame, and on a DEM its georeferencing.
template <int Dim>
void add_field_data(vtkUnstructuredGrid* grid, const FrameInfo& info) {
  auto field = [&](const char* name, double v) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, v);
    grid->GetFieldData()->AddArray(a);
  };
  field("TimeValue", info.time);
  field("particle_spacing", info.particle_spacing);
  field("inclination", info.bed.frame_inclination());
  if (Dim == 3) field("dimension", 3.0);
  if (const Surface* s = info.bed.surface()) {
    // The georeferencing (bed/surface.hpp): the points are the local world x = E − E₀, y the
    // elevation, z = N₀ − N, in the DEM's CRS.
    field("map_origin_easting", s->map_origin_x());
    field("map_origin_northing", s->map_origin_y());
    auto text = [&](const char* name, const std::string& v) {
      vtkNew<vtkStringArray> a;
      a->SetName(name);
      a->InsertNextValue(v);
      grid->GetFieldData()->AddArray(a);
    };
    text("crs_wkt", s->dem().crs_wkt);
    text("crs_name", s->dem().crs_name);
    text("axes", "x = easting - map_origin_easting, y = elevation, z = map_origin_northing - northing [m]");
  }
}

// The frame's grid: the particles as vertices with their point arrays and field data.
template <int Dim>
vtkSmartPointer<vtkUnstructuredGrid> frame_grid(const Particles<Dim>& p, const FrameInfo& info) {
  const ToWorld<Dim> world{info.bed.to_world()};
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  add_registry_fields(grid->GetPointData(), p, world);
  add_points_and_derived(grid.Get(), p, world, info);
  add_vertices(grid, static_cast<vtkIdType>(p.size()));
  grid->GetPointData()->SetActiveScalars("plastic_strain");
  grid->GetPointData()->SetActiveVectors("velocity");
  add_field_data<Dim>(grid, info);
  return grid;
}

// Writes a grid as a .vtu atomically; throws Error naming the file (and why: disk full, …).
void write_grid(const std::filesystem::path& path, vtkUnstructuredGrid* grid) {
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

}  // namespace

template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& p, const FrameInfo& info) {
  write_grid(path, frame_grid(p, info));
}

namespace {
// The string arrays of `fd` (a DEM's CRS) as VTK's XML writer writes them in ASCII: the elements
// between its <FieldData> tags, so that the parallel reader reads them as the pieces' own.
std::string string_arrays_xml(vtkFieldData* fd) {
  vtkNew<vtkUnstructuredGrid> strings;
  for (int k = 0; k < fd->GetNumberOfArrays(); ++k)
    if (auto* a = vtkStringArray::SafeDownCast(fd->GetAbstractArray(k))) strings->GetFieldData()->AddArray(a);
  if (strings->GetFieldData()->GetNumberOfArrays() == 0) return "";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(strings);
  w->SetDataModeToAscii();
  w->WriteToOutputStringOn();
  if (!w->Write()) throw Error("cannot lay out the frame's string field data");
  const std::string out = w->GetOutputString(), open = "<FieldData>\n", close = "</FieldData>";
  const std::size_t a = out.find(open), b = out.find(close);
  if (a == std::string::npos || b == std::string::npos) throw Error("cannot lay out the frame's string field data");
  // (its lines end before the closing tag's own indentation)
  return out.substr(a + open.size(), out.rfind('\n', b) + 1 - (a + open.size()));
}
}  // namespace

template <int Dim>
void write_pvtu(const std::filesystem::path& path, const FrameInfo& info, const std::vector<std::string>& pieces) {
  // The pieces' layout: the grid of no particles has every array (and the field data) they have.
  const vtkSmartPointer<vtkUnstructuredGrid> layout = frame_grid(Particles<Dim>{}, info);
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <PUnstructuredGrid GhostLevel=\"0\">\n";
  // The field data as inline ASCII values (VTK's parallel reader takes it from the summary).
  vtkFieldData* fd = layout->GetFieldData();
  xml += "    <FieldData>\n";
  for (int k = 0; k < fd->GetNumberOfArrays(); ++k)
    if (vtkDataArray* a = fd->GetArray(k))
      xml += fmt::format("      <DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n",
                         a->GetName(), a->GetComponent(0, 0));
  xml += string_arrays_xml(fd) + "    </FieldData>\n";
  vtkPointData* pd = layout->GetPointData();
  xml += "    <PPointData Scalars=\"plastic_strain\" Vectors=\"velocity\">\n";
  for (int k = 0; k < pd->GetNumberOfArrays(); ++k) {
    vtkDataArray* a = pd->GetArray(k);
    xml += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n", xml_type(a), a->GetName(),
                       a->GetNumberOfComponents());
  }
  xml += "    </PPointData>\n"
         "    <PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n    </PPoints>\n";
  for (const std::string& piece : pieces) xml += fmt::format("    <Piece Source=\"{}\"/>\n", piece);
  xml += "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path, xml);
}

template void write_vtu(const std::filesystem::path&, const Particles<2>&, const FrameInfo&);
template void write_vtu(const std::filesystem::path&, const Particles<3>&, const FrameInfo&);
template void write_pvtu<2>(const std::filesystem::path&, const FrameInfo&, const std::vector<std::string>&);
template void write_pvtu<3>(const std::filesystem::path&, const FrameInfo&, const std::vector<std::string>&);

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

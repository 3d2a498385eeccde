#include "synthetic_series.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render::synthetic {
namespace {

vtkSmartPointer<vtkDoubleArray> array(const char* name, int components, vtkIdType n) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  a->Fill(0.0);
  return a;
}

}  // namespace

void write_vtu(const fs::path& path, const Particles& p, double time, std::optional<double> spacing) {
  const auto n = static_cast<vtkIdType>(p.x.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i) points->SetPoint(i, p.x[i].data());
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->Allocate(n);
  for (vtkIdType i = 0; i < n; ++i) grid->InsertNextCell(VTK_VERTEX, 1, &i);

  auto velocity = array("velocity", 3, n), speed = array("speed", 1, n);
  auto strain = array("plastic_strain", 1, n);
  for (vtkIdType i = 0; i < n; ++i) {
    velocity->SetComponent(i, 0, p.speed[i]);
    speed->SetValue(i, p.speed[i]);
    strain->SetValue(i, p.plastic_strain[i]);
  }
  vtkNew<vtkIntArray> kind, id;
  kind->SetName("kind");
  id->SetName("id");
  kind->SetNumberOfTuples(n);
  id->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) kind->SetValue(i, p.kind[i]), id->SetValue(i, static_cast<int>(i));
  vtkPointData* pd = grid->GetPointData();
  pd->AddArray(velocity);
  pd->AddArray(speed);
  pd->AddArray(strain);
  pd->AddArray(array("stress", 6, n));
  // Per particle where given, else 0 Pa, 1500 kg/m^3, 0 Pa s.
  auto scalar = [&](const char* name, const std::vector<double>& values, double otherwise) {
    auto a = array(name, 1, n);
    for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, values.empty() ? otherwise : values[static_cast<size_t>(i)]);
    pd->AddArray(a);
  };
  scalar("pressure", p.pressure, 0.0);
  scalar("density", p.density, 1500.0);
  scalar("eta", p.eta, 0.0);
  auto displacement = array("displacement", 3, n);
  if (!p.displacement.empty())
    for (vtkIdType i = 0; i < n; ++i) displacement->SetTuple(i, p.displacement[static_cast<size_t>(i)].data());
  pd->AddArray(displacement);
  pd->AddArray(kind);
  pd->AddArray(id);

  auto t = array("TimeValue", 1, 1);
  t->SetValue(0, time);
  grid->GetFieldData()->AddArray(t);
  if (spacing) {
    auto s = array("particle_spacing", 1, 1);
    s->SetValue(0, *spacing);
    grid->GetFieldData()->AddArray(s);
  }
  if (p.inclination) {
    auto a = array("inclination", 1, 1);
    a->SetValue(0, *p.inclination);
    grid->GetFieldData()->AddArray(a);
  }
  if (p.dimension) {
    auto d = array("dimension", 1, 1);
    d->SetValue(0, *p.dimension);
    grid->GetFieldData()->AddArray(d);
  }

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  if (!writer->Write()) throw std::runtime_error(path.string() + ": cannot write the VTU");
}

fs::path write_series(const fs::path& dir, const std::string& case_name,
                      const std::vector<Particles>& frames, double dt, std::optional<double> spacing) {
  fs::create_directories(dir / "frames");
  const fs::path pvd = dir / (case_name + ".pvd");
  std::ofstream out(pvd);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06zu.vtu", case_name.c_str(), i);
    write_vtu(dir / "frames" / name, frames[i], i * dt, spacing);
    out << "    <DataSet timestep=\"" << i * dt << "\" group=\"\" part=\"0\" file=\"frames/" << name
        << "\"/>\n";
  }
  out << "  </Collection>\n</VTKFile>\n";
  if (!out) throw std::runtime_error(pvd.string() + ": cannot write the pvd");
  return pvd;
}

}  // namespace gransph::render::synthetic

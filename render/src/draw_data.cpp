#include "draw_data.hpp"

#include "gransph/render/fields.hpp"

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

double median_nn_distance(vtkPoints* points) {
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(points);
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(pd);
  locator->BuildLocator();
  const vtkIdType n = points->GetNumberOfPoints();
  const vtkIdType samples = std::min<vtkIdType>(n, 2000);
  std::vector<double> d;
  d.reserve(samples);
  vtkNew<vtkIdList> ids;
  for (vtkIdType s = 0; s < samples; ++s) {
    const vtkIdType i = s * n / samples;
    double x[3];
    points->GetPoint(i, x);
    locator->FindClosestNPoints(2, x, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      if (ids->GetId(k) == i) continue;
      double y[3];
      points->GetPoint(ids->GetId(k), y);
      const double r = std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
      if (r > 0) d.push_back(r);  // coincident particles say nothing about the spacing
      break;
    }
  }
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace

DrawData draw_data(const analysis::Frame& frame, const std::vector<std::string>& fields) {
  DrawData d;
  d.time = frame.time;
  d.particle_spacing = frame.particle_spacing;
  d.inclination = frame.inclination;
  d.three_d = frame.is_3d();
  const std::size_t n = frame.size();
  std::size_t n_material = 0;
  for (std::size_t i = 0; i < n; ++i) n_material += frame.material(i);
  d.material = vtkSmartPointer<vtkPoints>::New();
  d.boundary = vtkSmartPointer<vtkPoints>::New();
  d.material->SetNumberOfPoints(static_cast<vtkIdType>(n_material));
  d.boundary->SetNumberOfPoints(static_cast<vtkIdType>(n - n_material));
  std::vector<vtkFloatArray*> out;
  std::vector<const analysis::PointArray*> in;
  for (const auto& f : fields) {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetName(f.c_str());
    a->SetNumberOfTuples(static_cast<vtkIdType>(n_material));
    d.fields[f] = a;
    d.field_max[f] = 0;
    d.field_min[f] = 0;
    out.push_back(a);
    in.push_back(n > 0 ? &frame.array(f) : nullptr);
  }
  std::vector<double> max(fields.size(), -INFINITY), min(fields.size(), INFINITY);

  // One pass: split by kind, copy the fields, track bounds and extremes.
  vtkIdType m = 0, b = 0;
  auto& bb = d.bounds;
  auto& bz = d.z_bounds;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& x = frame.x[i];
    bb[0] = i ? std::min(bb[0], x[0]) : x[0];
    bb[1] = i ? std::max(bb[1], x[0]) : x[0];
    bb[2] = i ? std::min(bb[2], x[1]) : x[1];
    bb[3] = i ? std::max(bb[3], x[1]) : x[1];
    bz[0] = i ? std::min(bz[0], x[2]) : x[2];
    bz[1] = i ? std::max(bz[1], x[2]) : x[2];
    // 2D frames have z = 0 throughout, so keeping z leaves their pictures as they were.
    if (!frame.material(i)) {
      d.boundary->SetPoint(b++, x[0], x[1], x[2]);
      continue;
    }
    d.material->SetPoint(m, x[0], x[1], x[2]);
    for (size_t k = 0; k < in.size(); ++k) {
      const analysis::PointArray& a = *in[k];
      const double v = a.components == 3 ? std::sqrt(a(i, 0) * a(i, 0) + a(i, 1) * a(i, 1) + a(i, 2) * a(i, 2)) : a(i);
      out[k]->SetValue(m, static_cast<float>(v));
      if (std::isfinite(v)) max[k] = std::max(max[k], v), min[k] = std::min(min[k], v);
    }
    ++m;
  }
  for (size_t k = 0; k < fields.size(); ++k)
    if (std::isfinite(max[k])) d.field_max[fields[k]] = max[k], d.field_min[fields[k]] = min[k];
  return d;
}

DrawData read_draw_data(const fs::path& file, const std::vector<std::string>& fields) {
  std::vector<analysis::ArrayRequest> arrays;
  for (const auto& f : fields) {
    int components = 1;  // an array not in the table (a scalar the caller knows of)
    for (const Field& known : render::fields())
      if (f == known.array) components = known.components;
    arrays.push_back({f, components});
  }
  return draw_data(analysis::read_frame(file, arrays), fields);
}

std::optional<double> infer_spacing(const DrawData& frame) {
  if (frame.particle_spacing && *frame.particle_spacing > 0) return frame.particle_spacing;
  for (vtkPoints* p : {frame.boundary.Get(), frame.material.Get()})
    if (p && p->GetNumberOfPoints() >= 2)
      if (double d = median_nn_distance(p); d > 0) return d;
  return std::nullopt;
}

}  // namespace gransph::render

// Scene's parts for hazard-map pictures (scene.hpp): the map's cells, the release, the north arrow.
#include "map_picture.hpp"
#include "scene_impl.hpp"

#include <vtkTexture.h>

#include <algorithm>

namespace gransph::render {

using namespace scene_detail;

void Scene::set_caption(const std::string& caption) {
  if (!impl_->three_d) impl_->caption->SetInput(caption.c_str());
}

void Scene::set_map_image(vtkImageData* cells, double cell_x, double cell_y) {
  Impl& s = *impl_;
  // A rectangle over the cells' whole extent with the picture as its texture, sampled at the
  // nearest texel: each cell a flat square (a vtkImageActor would end at the outer cells' centres).
  int dims[3];
  cells->GetDimensions(dims);
  const double e = dims[0] * cell_x, n = dims[1] * cell_y;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> uv;
  uv->SetNumberOfComponents(2);
  for (const auto& [x, y] : {std::array<double, 2>{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
    pts->InsertNextPoint(x * e, y * n, 0);
    uv->InsertNextTuple2(x, y);
  }
  vtkNew<vtkCellArray> quad;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, ids);
  vtkNew<vtkPolyData> rect;
  rect->SetPoints(pts);
  rect->SetPolys(quad);
  rect->GetPointData()->SetTCoords(uv);
  vtkNew<vtkTexture> texture;
  texture->SetInputData(cells);
  texture->InterpolateOff();
  texture->MipmapOff();
  texture->SetColorModeToDirectScalars();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(rect);
  mapper->ScalarVisibilityOff();
  s.map_image->SetMapper(mapper);
  s.map_image->SetTexture(texture);
  s.map_image->GetProperty()->SetColor(1, 1, 1);
  flat_colours(s.map_image);
  if (!s.main().renderer->HasViewProp(s.map_image)) s.main().renderer->AddActor(s.map_image);
}

void Scene::set_release(const std::vector<std::array<double, 2>>& polygon) {
  Impl& s = *impl_;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  const double z = 0.5 * view_.world_per_pixel * 10;  // in front of the map (the camera's range is wider)
  std::vector<vtkIdType> ids;
  for (const auto& p : polygon) ids.push_back(pts->InsertNextPoint(p[0], p[1], z));
  if (!ids.empty()) ids.push_back(ids.front());  // closed
  cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  s.release->SetPoints(pts);
  s.release->SetLines(cells);
  if (s.release_actor->GetMapper()) return;
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(s.release);
  mapper->ScalarVisibilityOff();
  s.release_actor->SetMapper(mapper);
  s.release_actor->GetProperty()->SetColor(release_rgb[0], release_rgb[1], release_rgb[2]);
  s.release_actor->GetProperty()->SetLineWidth(static_cast<float>(std::max(2.0, s.height / 240.0)));
  flat_colours(s.release_actor);
  s.main().renderer->AddActor(s.release_actor);
}

void Scene::set_north_arrow() {
  Impl& s = *impl_;
  if (s.north_actor->GetMapper()) return;
  // Bottom right of the colour-bar band (where 2D frames have the bed's frame): a filled arrow head
  // over a shaft, "N" above it.
  const double h = s.height, len = 0.075 * h, half = 0.022 * h;
  const double x = s.width - side_margin * h - 2 * half, y0 = 0.03 * h, tip = y0 + len;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  const vtkIdType head[3] = {pts->InsertNextPoint(x, tip, 0), pts->InsertNextPoint(x - half, tip - 1.6 * half, 0),
                             pts->InsertNextPoint(x + half, tip - 1.6 * half, 0)};
  polys->InsertNextCell(3, head);
  const double w = 0.18 * half, foot = tip - 1.6 * half;
  const vtkIdType shaft[4] = {pts->InsertNextPoint(x - w, y0, 0), pts->InsertNextPoint(x + w, y0, 0),
                              pts->InsertNextPoint(x + w, foot, 0), pts->InsertNextPoint(x - w, foot, 0)};
  polys->InsertNextCell(4, shaft);
  s.north->SetPoints(pts);
  s.north->SetPolys(polys);
  s.pixel_lines(s.north, s.north_actor, 1.0);
  s.north_text->SetInput("N");
  style_text(s.north_text->GetTextProperty(), 0.032 * h);
  s.north_text->GetTextProperty()->SetJustificationToCentered();
  s.north_text->GetTextProperty()->SetVerticalJustificationToBottom();
  s.north_text->SetPosition(x, tip + 0.008 * h);
  s.annotation->AddViewProp(s.north_text);
}

}  // namespace gransph::render

#include "scene_impl.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace gransph::render::scene_detail {

void flat_colours(vtkActor* actor) {
  vtkProperty* p = actor->GetProperty();
  p->LightingOff();
  p->SetAmbient(1.0);
  p->SetDiffuse(0.0);
  p->SetSpecular(0.0);
}


void style_text(vtkTextProperty* tp, double size_px) {
  static const bool have_font = std::filesystem::exists(text_font);
  if (have_font) {
    tp->SetFontFamily(VTK_FONT_FILE);
    tp->SetFontFile(text_font);
  } else {
    tp->SetFontFamilyToArial();
  }
  tp->SetFontSize(static_cast<int>(std::lround(size_px)));
  tp->SetColor(text_rgb[0], text_rgb[1], text_rgb[2]);
  tp->BoldOff();
  tp->ItalicOff();
  tp->ShadowOff();
}

// Colour-bar labels with as many decimals as the range needs (0.00 0.60 1.20 ..., 0 30 60 ...).
std::string label_format(const FieldStyle& f) {
  if (f.log) return "%.2g";  // 0.015 0.06 0.24 0.95 3.8 15
  const double step = (f.max - f.min) / 5;
  const int decimals = step > 0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(step))), 0, 6) : 2;
  return "%." + std::to_string(decimals) + "f";
}

// The 3D views' caption (top right): where the camera is and which way the axes run.
std::string view_caption(const std::optional<Clip>& clip) {
  if (!clip) return "seen from downslope (+x), the front (+z) and above; x downslope, y up";
  const std::string kept = std::string("material at ") + clip->axis + " <= cut, ";
  if (clip->axis == 'x') return kept + "seen from downslope (+x): z to the left, y up";
  if (clip->axis == 'y') return kept + "seen from above (+y): x to the right, z down";
  return kept + "seen from the front (+z): x to the right, y up";
}

vtkSmartPointer<vtkPointGaussianMapper> disc_mapper(vtkPolyData* data, double radius) {
  auto m = vtkSmartPointer<vtkPointGaussianMapper>::New();
  m->SetInputData(data);
  m->SetScaleFactor(radius);
  m->SetSplatShaderCode(disc_shader);
  m->SetTriangleScale(1.05);  // just enclose the unit disc: fewer fragments than the default 3
  m->EmissiveOff();
  return m;
}

}  // namespace gransph::render::scene_detail

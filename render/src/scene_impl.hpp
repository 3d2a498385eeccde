// Scene's parts (scene.cpp, scene_overlays.cpp): the layout, the shaders, what one panel draws
// and the scene's VTK pipeline.
#pragma once

#include "scene.hpp"

#include "osmesa_context.hpp"

#include "osmesa_context.hpp"
#include "reference/analytic.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPolyDataMapper.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

namespace gransph::render {
namespace scene_detail {


// Layout, as fractions of the picture height.
inline constexpr double title_band = 0.09;  // top
inline constexpr double bar_band = 0.17;    // bottom: colour bar, its labels and title
inline constexpr double side_margin = 0.03;
inline constexpr std::array<double, 3> text_rgb{0.12, 0.12, 0.12};

// A flat, opaque disc of radius ScaleFactor instead of the default gaussian splat.
inline constexpr const char* disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n";

// 3D (oblique view): a sphere impostor lit by one light from the upper left, in front. The shade
// is 1 where the sphere faces the light (there the colour is the colour map's) and falls to 0.3
// at the rim, which shows each particle's shape and the surface's relief.
inline constexpr const char* sphere_shader =
    "//VTK::Color::Impl\n"
    "float r2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (r2 > 1.0) { discard; }\n"
    "vec3 n = vec3(offsetVCVSOutput.xy, sqrt(1.0 - r2));\n"
    "float lambert = max(dot(n, normalize(vec3(-0.35, 0.45, 0.82))), 0.0);\n"
    "float shade = 0.3 + 0.7 * lambert;\n"
    "ambientColor *= shade;\n"
    "diffuseColor *= shade;\n";

// 3D (--clip): the material behind the cut layer, faded towards the white background.
inline constexpr const char* faded_disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n"
    "ambientColor = mix(ambientColor, vec3(1.0), 0.6);\n"
    "diffuseColor = mix(diffuseColor, vec3(1.0), 0.6);\n";

inline constexpr std::array<double, 3> faint_boundary_rgb{0.55, 0.55, 0.55};
inline constexpr double faint_boundary_opacity = 0.12;

// DejaVu Sans when installed (Debian's fontconfig pulls it in): VTK's embedded "Arial" draws
// [ ] almost like ( ), which garbles "[-]" and "[m/s]".
inline constexpr const char* text_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

void flat_colours(vtkActor* actor);
void style_text(vtkTextProperty* tp, double size_px);
// Colour-bar labels with as many decimals as the range needs (0.00 0.60 1.20 ..., 0 30 60 ...).
std::string label_format(const FieldStyle& f);
// The 3D views' caption (top right): where the camera is and which way the axes run.
std::string view_caption(const std::optional<Clip>& clip);
vtkSmartPointer<vtkPointGaussianMapper> disc_mapper(vtkPolyData* data, double radius);

// What one view draws: the particles, the lines over them, and (side by side) its label.
struct Panel {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> material, boundary;
  vtkNew<vtkActor> boundary_actor;
  std::vector<vtkSmartPointer<vtkActor>> field_actors;
  vtkNew<vtkPolyData> slip;  // 2D: the slip surfaces' polylines, over the material
  vtkNew<vtkActor> slip_actor;
  vtkNew<vtkPolyData> outline;  // 2D: the initial column's outline, dashed
  vtkNew<vtkActor> outline_actor;
  vtkNew<vtkPolyData> bed_frame;  // 2D: the bed frame's arrows, in pixels
  vtkNew<vtkActor2D> bed_frame_actor;
  std::array<vtkNew<vtkTextActor>, 3> bed_frame_text;  // "s", "n", "bed 20°"
  vtkNew<vtkTextActor> label;  // side by side: the run's name
  vtkNew<vtkPolyData> behind;                           // 3D --clip: the material behind the cut layer
  std::vector<vtkSmartPointer<vtkActor>> behind_actors;  // one per field
};

}  // namespace scene_detail

using namespace scene_detail;  // this header is the scene's own (render/src)

struct Scene::Impl {
  OSMesaContext context;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  std::vector<std::unique_ptr<Panel>> panels;
  // Where the colour bars and the title go: the scene's renderer (2D, one panel), or a layer of
  // their own above it (3D: VTK's translucent pass, used for the faint boundary, misplaces the
  // bar's labels onto the bar when they share its renderer; side by side: over every panel).
  vtkRenderer* annotation = nullptr;
  vtkNew<vtkRenderer> overlay;
  std::vector<vtkSmartPointer<vtkScalarBarActor>> bars;
  std::vector<vtkSmartPointer<vtkTextActor>> bar_titles;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkWindowToImageFilter> grab;
  vtkNew<vtkPolyData> scale_bar;  // 2D and --clip: a bar of a round length in metres, in pixels
  vtkNew<vtkActor2D> scale_bar_actor;
  vtkNew<vtkTextActor> scale_bar_text;
  // Hazard-map pictures (scene_map.cpp): the map over the hillshade, the release, a north arrow.
  vtkNew<vtkActor> map_image;  // a textured rectangle: each texel one cell, the outer ones whole
  vtkNew<vtkPolyData> release;
  vtkNew<vtkActor> release_actor;
  vtkNew<vtkPolyData> north;
  vtkNew<vtkActor2D> north_actor;
  vtkNew<vtkTextActor> north_text;

  // 3D scenes only.
  bool three_d = false;
  std::optional<Clip> clip;
  double spacing = 0;
  vtkNew<vtkTextActor> caption;  // 3D: which way the camera looks; 2D: the slip surfaces' legend
  int width = 0, height = 0;     // the whole picture [px]

  Impl(int w, int h, int n_panels) : context(w, h), width(w), height(h) {
    for (int k = 0; k < n_panels; ++k) panels.push_back(std::make_unique<Panel>());
  }
  Panel& main() { return *panels.front(); }

  // The colour bar of `f` at the bottom centre, hidden until render() shows it.
  void add_bar(const FieldStyle& f, vtkLookupTable* lut, int w, int h) {
    // The bar with its labels below it; its title is a text actor above it (the scalar bar's
    // own title collides with the labels at fixed font sizes).
    auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
    bar->SetLookupTable(lut);
    bar->SetOrientationToHorizontal();
    bar->SetNumberOfLabels(6);
    bar->SetMaximumNumberOfColors(256);
    bar->SetLabelFormat(label_format(f).c_str());
    bar->SetTextPositionToPrecedeScalarBar();
    bar->UnconstrainedFontSizeOn();
    bar->SetBarRatio(0.45);
    bar->DrawTickLabelsOn();
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->GetPositionCoordinate()->SetValue(0.25, 0.01);
    bar->SetWidth(0.5);
    bar->SetHeight(0.10);
    style_text(bar->GetLabelTextProperty(), 0.024 * h);
    bar->GetLabelTextProperty()->SetFontFamilyToArial();  // the bar ignores font files; digits only
    annotation->AddViewProp(bar);
    auto bar_title = vtkSmartPointer<vtkTextActor>::New();
    bar_title->SetInput(f.bar_title.c_str());
    style_text(bar_title->GetTextProperty(), 0.028 * h);
    bar_title->GetTextProperty()->SetJustificationToCentered();
    bar_title->GetTextProperty()->SetVerticalJustificationToBottom();
    bar_title->SetPosition(w / 2.0, 0.115 * h);
    annotation->AddViewProp(bar_title);
    bar_titles.push_back(bar_title);
    bars.push_back(bar);
  }

  // A scale bar `pixels` long for `metres`, in the colour-bar band's left part.
  void add_scale_bar(double metres, double pixels) {
    const double h = height, x0 = side_margin * h + 0.01 * h, y = 0.045 * h, tick = 0.012 * h;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    auto segment = [&](double ax, double ay, double bx, double by) {
      const vtkIdType a = pts->InsertNextPoint(ax, ay, 0), b = pts->InsertNextPoint(bx, by, 0);
      const vtkIdType ids[2] = {a, b};
      lines->InsertNextCell(2, ids);
    };
    segment(x0, y, x0 + pixels, y);
    segment(x0, y - tick, x0, y + tick);
    segment(x0 + pixels, y - tick, x0 + pixels, y + tick);
    scale_bar->SetPoints(pts);
    scale_bar->SetLines(lines);
    pixel_lines(scale_bar, scale_bar_actor, std::max(2.0, h / 360.0));
    scale_bar_text->SetInput(scale_bar_label(metres).c_str());
    style_text(scale_bar_text->GetTextProperty(), 0.024 * h);
    scale_bar_text->GetTextProperty()->SetJustificationToCentered();
    scale_bar_text->GetTextProperty()->SetVerticalJustificationToBottom();
    scale_bar_text->SetPosition(x0 + pixels / 2, y + 1.6 * tick);
    annotation->AddViewProp(scale_bar_text);
  }

  // Lines in pixel coordinates, in the annotation layer, in the text colour.
  void pixel_lines(vtkPolyData* data, vtkActor2D* actor, double width_px) {
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(data);
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(text_rgb[0], text_rgb[1], text_rgb[2]);
    actor->GetProperty()->SetLineWidth(static_cast<float>(width_px));
    annotation->AddViewProp(actor);
  }

  void add_title(int h) {
    style_text(title->GetTextProperty(), 0.036 * h);
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->SetPosition(side_margin * h, h - 0.025 * h);
    annotation->AddViewProp(title);
  }

  void set_up_grab() {
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();  // render() renders once, then reads
  }

  // An actor drawing `data` coloured by field `f` with splats of `radius` and `shader` (or the
  // mapper's default splat when null).
  vtkSmartPointer<vtkActor> field_actor(vtkRenderer* renderer, vtkPolyData* data, const FieldStyle& f,
                                        vtkLookupTable* lut, double radius, const char* shader) {
    auto mapper = disc_mapper(data, radius);
    if (shader) mapper->SetSplatShaderCode(shader);  // none: the mapper's own flat disc (2D)
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(f.array.c_str());
    mapper->SetScalarRange(f.min, f.max);
    mapper->UseLookupTableScalarRangeOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    flat_colours(actor);
    renderer->AddActor(actor);
    return actor;
  }
};

}  // namespace gransph::render

// Charts through the renderer's own OSMesa context (osmesa_context.hpp): a vtkContextActor that
// holds a vtkContextScene with one vtkChartXY, in a vtkRenderer on a vtkGenericOpenGLRenderWindow
// that VTK neither creates nor owns (RENDERING.md: never a plain vtkRenderWindow).
#include "gransph/render/charts.hpp"

#include "image_check.hpp"
#include "osmesa_context.hpp"
#include "png_file.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace gransph::render {
namespace {

constexpr int png_compression = 9;  // line charts: few colours, level 9 is cheap and smallest
constexpr const char* text_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// Colour-blind-safe qualitative palette (Okabe & Ito) plus greys.
constexpr std::array<std::array<unsigned char, 3>, 9> palette{{{0, 114, 178},
                                                              {213, 94, 0},
                                                              {0, 158, 115},
                                                              {204, 121, 167},
                                                              {230, 159, 0},
                                                              {86, 180, 233},
                                                              {120, 60, 160},
                                                              {160, 40, 40},
                                                              {90, 90, 90}}};

void style_text(vtkTextProperty* tp, int size) {
  static const bool have_font = std::filesystem::exists(text_font);
  if (have_font) {
    tp->SetFontFamily(VTK_FONT_FILE);
    tp->SetFontFile(text_font);
  }
  tp->SetFontSize(size);
  tp->SetColor(0.1, 0.1, 0.1);
  tp->BoldOff();
  tp->ItalicOff();
  tp->ShadowOff();
}

// Pixels of a saturated (non-grey) colour: the data lines and markers, not axes or text.
long coloured_pixels(vtkImageData* image) {
  int dims[3];
  image->GetDimensions(dims);
  const int nc = image->GetNumberOfScalarComponents();
  const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer());
  long n = 0;
  for (long i = 0; i < static_cast<long>(dims[0]) * dims[1]; ++i) {
    const int r = p[i * nc], g = p[i * nc + 1], b = p[i * nc + 2];
    if (std::abs(r - g) + std::abs(g - b) + std::abs(r - b) > 60) ++n;
  }
  return n;
}

}  // namespace

struct ChartWriter::Impl {
  int width, height;
  OSMesaContext context;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkWindowToImageFilter> grab;
  Impl(int w, int h) : width(w), height(h), context(w, h) {}
};

ChartWriter::ChartWriter(int width, int height) : impl_(std::make_unique<Impl>(width, height)) {
  Impl& s = *impl_;
  adopt_current_context(*s.window, width, height);
  s.window->AddRenderer(s.renderer);
  s.renderer->SetBackground(1, 1, 1);
  s.grab->SetInput(s.window);
  s.grab->SetInputBufferTypeToRGB();
  s.grab->ReadFrontBufferOff();
  s.grab->ShouldRerenderOff();
}

ChartWriter::~ChartWriter() = default;

namespace {

// The chart's title, axes and legend.
void style_chart(vtkChartXY* chart, const Chart& c) {
  chart->SetTitle(c.title);
  style_text(chart->GetTitleProperties(), 17);
  chart->GetTitleProperties()->SetJustificationToCentered();
  const std::array<std::pair<int, const std::string*>, 2> axes{
      {{vtkAxis::BOTTOM, &c.x_label}, {vtkAxis::LEFT, &c.y_label}}};
  for (const auto& [which, label] : axes) {
    vtkAxis* a = chart->GetAxis(which);
    a->SetTitle(*label);
    style_text(a->GetTitleProperties(), 15);
    style_text(a->GetLabelProperties(), 13);
    a->GetGridPen()->SetColor(225, 225, 225);
    const auto& range = which == vtkAxis::BOTTOM ? c.x_range : c.y_range;
    if (range) {
      a->SetBehavior(vtkAxis::FIXED);
      a->SetRange(range->first, range->second);
    }
  }
  // Legend inside the plot area, top right (or left): the caller picks the emptier corner.
  chart->SetShowLegend(c.legend);
  if (c.legend) {
    vtkChartLegend* legend = chart->GetLegend();
    style_text(legend->GetLabelProperties(), 13);
    legend->SetLabelSize(13);
    legend->SetHorizontalAlignment(c.legend_left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
    legend->SetVerticalAlignment(vtkChartLegend::TOP);
  }
}

// One plot per series with data, in the palette's colours; the tables they draw go to `tables`.
void add_series(vtkChartXY* chart, const Chart& c, std::vector<vtkSmartPointer<vtkTable>>& tables) {
  int next = 0;
  for (const auto& ser : c.series) {
    const size_t n = std::min(ser.x.size(), ser.y.size());
    if (n == 0) continue;
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName(ser.label.c_str());
    xs->SetNumberOfValues(static_cast<vtkIdType>(n));
    ys->SetNumberOfValues(static_cast<vtkIdType>(n));
    for (size_t i = 0; i < n; ++i) {
      xs->SetValue(static_cast<vtkIdType>(i), ser.x[i]);
      ys->SetValue(static_cast<vtkIdType>(i), ser.y[i]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    tables.push_back(table);
    const int colour = ser.colour >= 0 ? ser.colour : next++;
    const auto& rgb = palette[static_cast<size_t>(colour) % palette.size()];
    vtkPlot* plot = chart->AddPlot(ser.style == Series::Style::points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetLabel(ser.label);
    plot->SetColor(rgb[0], rgb[1], rgb[2], 255);
    if (ser.style == Series::Style::points) {
      auto* pts = vtkPlotPoints::SafeDownCast(plot);
      pts->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      pts->SetMarkerSize(n > 400 ? 3.0f : 6.0f);
    } else {
      plot->SetWidth(2.0f);
      if (ser.style == Series::Style::dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
    }
  }
}

}  // namespace

void ChartWriter::write(const Chart& c, const std::filesystem::path& png) {
  Impl& s = *impl_;
  size_t points = 0;
  for (const auto& ser : c.series) points += std::min(ser.x.size(), ser.y.size());
  if (points == 0) throw std::runtime_error(fmt::format("{}: chart '{}' has no data", png.string(), c.title));

  vtkNew<vtkChartXY> chart;
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart);
  actor->GetScene()->SetRenderer(s.renderer);
  s.renderer->AddActor(actor);

  style_chart(chart, c);
  std::vector<vtkSmartPointer<vtkTable>> tables;  // kept until drawn
  add_series(chart, c, tables);

  s.context.make_current();
  s.window->Render();
  s.grab->Modified();
  s.grab->Update();
  vtkImageData* image = s.grab->GetOutput();
  const std::string blank =
      blank_frame_problem(image_stats(image, {0.0, double(s.width), 0.0, double(s.height)}, {1.0, 1.0, 1.0}));
  const long coloured = coloured_pixels(image);
  s.renderer->RemoveActor(actor);
  if (!blank.empty())
    throw std::runtime_error(fmt::format("{}: chart '{}' renders blank: {}", png.string(), c.title, blank));
  if (coloured < 50)
    throw std::runtime_error(fmt::format("{}: chart '{}' renders no data ({} coloured pixels)", png.string(),
                                         c.title, coloured));
  write_png(image, png, png_compression);
}

}  // namespace gransph::render

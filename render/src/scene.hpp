// The picture of one frame: particles as flat discs on a fixed 2D camera (2D runs) or on a fixed
// 3D camera (3D runs: lit spheres in an oblique view, or the discs of a cut), a colour bar and a
// title line, drawn off-screen into an OSMesa context.
#pragma once

#include "colour_maps.hpp"
#include "draw_data.hpp"
#include "view3d.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;
class vtkPolyData;

namespace gransph::render {

struct FieldStyle {
  std::string array;      // point array drawn, e.g. "plastic_strain"
  std::string name;       // for the title line, e.g. "plastic strain"
  std::string bar_title;  // colour-bar title with units, e.g. "accumulated plastic strain [-]"
  ColourMap map;
  double min, max;        // the fixed colour range of the whole sequence
  bool log;
};

// The fixed 2D camera: world (x, y) -> pixel (x from the left, y from the bottom; pixel i spans
// [i, i+1)). The world box is centred in the scene area (between the title band at the top and
// the colour-bar band at the bottom) with a margin.
struct View2D {
  int width, height;
  double centre_x, centre_y;  // world point at the window centre
  double world_per_pixel;
  std::array<double, 4> scene_px;  // the scene area in pixels: x0 x1 y0 y1

  std::array<double, 2> to_pixel(double x, double y) const {
    return {width / 2.0 + (x - centre_x) / world_per_pixel,
            height / 2.0 + (y - centre_y) / world_per_pixel};
  }
};

// Frames `bounds` (xmin xmax ymin ymax, the whole run's extent; discs of `disc_radius` reach
// beyond it) in a width x height picture.
View2D fit_view(const std::array<double, 4>& bounds, double disc_radius, int width, int height);

// The scene area of a width x height picture (x0 x1 y0 y1 in pixels): between the title band at
// the top and the colour-bar band at the bottom, with a side margin.
std::array<double, 4> scene_area(int width, int height);

inline constexpr std::array<double, 3> background_rgb{1.0, 1.0, 1.0};
inline constexpr std::array<double, 3> boundary_rgb{0.62, 0.62, 0.62};
// The slip surfaces (--slip): red reads on both viridis and plasma; the dead zone black.
inline constexpr std::array<double, 3> slip_plastic_rgb{0.93, 0.0, 0.0};
inline constexpr std::array<double, 3> slip_dead_zone_rgb{0.0, 0.0, 0.0};

// The outline of the initial column (--outline): dark grey and dashed, over the material.
inline constexpr std::array<double, 3> outline_rgb{0.15, 0.15, 0.15};

// A scale bar's length: the largest 1, 2 or 5 × 10^k metres not above `at_most` metres.
double scale_bar_length(double at_most);
// Its label: "0.05 m", "2 mm", "1 m".
std::string scale_bar_label(double metres);

class Scene {
 public:
  // disc_radius in world units (at least ~1 px is enforced). Throws std::runtime_error if the
  // OpenGL context cannot be made. `panels` > 1: that many views side by side (--beside), each
  // `view.width` wide and framed by `view`, under one title and one colour bar; the picture is
  // panels × view.width wide. 2D scenes carry a scale bar in metres (bottom left).
  Scene(const View2D& view, double disc_radius, const std::vector<FieldStyle>& fields, int panels = 1);
  // A 3D scene for particles of spacing `spacing`: without `clip`, the material as lit spheres
  // over a faint, translucent boundary; with `clip`, the material at AXIS <= VALUE as flat discs
  // (the layer within cut_layer_spacings of the plane in full colour, the rest faded) and the
  // boundary of that layer in grey.
  Scene(const View3D& view, double spacing, const std::vector<FieldStyle>& fields,
        std::optional<Clip> clip);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  void set_frame(const DrawData& frame, int panel = 0);
  // 2D scenes: the slip surfaces drawn over the particles (polylines in the world frame with the
  // cell array kind: 0 the plastic-strain iso-line, red; 1 the dead zone's boundary, black);
  // null or empty: none.
  void set_slip(vtkPolyData* lines, int panel = 0);
  // 2D scenes: a line under the title saying what the slip lines are (one-panel scenes).
  void set_slip_legend(const std::string& legend);
  // 2D scenes: the initial column's outline (world-frame polylines), drawn dashed; null: none.
  void set_outline(vtkPolyData* lines, int panel = 0);
  // 2D scenes: the bed's frame (arrows s down the bed's first segment, n normal to it, over the
  // horizontal) for a frame inclined `degrees`, captioned `caption`, in the colour-bar band:
  // bottom right (the last panel's), or left of the colour bar (other panels').
  void set_bed_frame(double degrees, const std::string& caption, int panel = 0);
  // 2D scenes: a second, smaller line under the title.
  void set_caption(const std::string& caption);
  // Hazard-map pictures (scene_map.cpp), one-panel 2D scenes whose world is the map's metres from
  // its south-west corner: `cells` (RGB, one texel per cell, row 0 the southern) drawn cell by cell
  // (no interpolation) with its corner at the origin; the release polygon (same coordinates) as a
  // solid line; a north arrow bottom right (the maps are north-up: bed/raster.hpp refuses others).
  void set_map_image(vtkImageData* cells, double cell_x, double cell_y);
  void set_release(const std::vector<std::array<double, 2>>& polygon);
  void set_north_arrow();
  // Side-by-side scenes: the line naming the run over `panel`.
  void set_panel_label(const std::string& label, int panel);
  // Draws field `field` (index into the constructor's list) with the given title line and
  // returns the RGB picture (owned by the scene, valid until the next call).
  vtkImageData* render(size_t field, const std::string& title);

  const View2D& view() const { return view_; }  // 2D scenes
  std::string gl_version() const;

  struct Impl;  // scene_impl.hpp: the VTK pipeline (for scene.cpp and scene_overlays.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  View2D view_{};
};

}  // namespace gransph::render

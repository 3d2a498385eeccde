// Slip surfaces of one 2D frame, without VTK: the particles' accumulated plastic strain and
// displacement interpolated to a grid (Shepard-normalised, with the solver's cubic spline), their iso-lines by
// marching squares joined into polylines, and the failure plane where the plastic band crosses
// the column. Everything here works in the bed frame (x along the bed, y normal to it); the
// caller turns the lines back into the world frame.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace gransph::analysis::slip {

using Point = std::array<double, 2>;

// The material particles of one frame, in the bed frame.
struct Particles {
  std::vector<Point> x;                  // position
  std::vector<double> plastic_strain;    // accumulated ε̄_p
  std::vector<double> displacement;      // |x − x₀|
  double spacing = 0;                    // Δx (each particle stands for Δx² of material)
  double smoothing_length = 0;           // h of the interpolation (support 2h)
};

// Values on a regular grid of nodes (x0 + i·step, y0 + j·step), node n = j·nx + i. A node is in
// the material when its colour function Σ_j Δx² W(x − x_j) is at least ½ (the free surface sits
// at ½); the fields are Shepard-normalised there and NaN outside.
struct Grid {
  double x0 = 0, y0 = 0, step = 0;
  int nx = 0, ny = 0;
  std::vector<double> colour, plastic_strain, displacement;
  bool inside(int i, int j) const { return colour[static_cast<size_t>(j * nx + i)] >= 0.5; }
  Point node(int i, int j) const { return {x0 + i * step, y0 + j * step}; }
};

// The grid of step Δx/2 over the particles' extent plus the kernel's support 2h.
Grid interpolate(const Particles& p);

enum class LineKind { plastic_strain = 0, dead_zone = 1, outline = 2 };
const char* kind_name(LineKind k);  // "plastic_strain" | "dead_zone" | "outline"

struct Polyline {
  LineKind kind;
  std::vector<Point> points;  // closed lines repeat their first point at the end
};

// The iso-line field = level over the cells whose four corners are in the material, joined
// into polylines (saddles resolved by the cell's mean). `edges`, if given, receives per line
// the grid edge of each point (for telling which side of the line a point belongs to).
std::vector<Polyline> iso_lines(const Grid& g, const std::vector<double>& field, double level, LineKind kind,
                                std::vector<std::vector<long>>* edges = nullptr);

// The material's outline: the colour function's ½ iso-line (the free surface of the SPH
// continuum, Δx/2 beyond the outermost particles of a lattice), over every cell of the grid.
std::vector<Polyline> outline(const Grid& g);

// The failure plane in a frame where the plastic band crosses the column.
struct Plane {
  double angle_to_bed = NAN;   // of the least-squares line, acute, from the bed [deg]
  double depth = NAN;          // the deepest point of the band's iso-line below the free surface above it [m]
  double bed_x = NAN;          // where the fitted line meets the bed (y = 0), along the bed [m]
  double rms_distance = NAN;   // of the fitted points from their iso-line's own line (fit_line) [m]: is it a plane?
  std::vector<Point> points;   // the iso-line points fitted
  std::vector<int> line_of;    // the iso-line each belongs to (one per edge of the band)
};

// The band: a connected part (4 neighbours) of the grid nodes with ε̄_p ≥ threshold that holds
// a node on the bed (in the material's bottom Δx) and one on its upper free surface (a node
// whose neighbour above is out of the material, with material for 2h on both sides in its row:
// not a corner or a side face). Of the crossing parts, the largest. The line is fitted (total
// least squares) through the points of the threshold's iso-lines that bound that part and lie
// at least 2h inside the material: the kernel's truncation makes a skin along every free face
// yield on its own, and that skin is not the failure plane. nullopt: no part crosses, or fewer
// than 3 points to fit.
std::optional<Plane> crossing_band(const Grid& g, const Particles& p, double threshold);

// Total least-squares line through `pts`: its direction's acute angle from the x axis [deg],
// where it meets y = 0 (through the points' centroid), and the rms distance of the points from
// it. With `group` (one per point), the direction common to the groups, each about its own
// centroid (pooled within-group covariance), and the rms distance from each group's own line:
// a band's two edges are parallel lines a band-width apart, cut off at different places by the
// bed and the free surface; one line through both would tilt towards the diagonal joining their
// centroids (by ~1° for the 55° test band at Δx = 2 mm). NaNs with fewer than 3 points.
struct Line {
  double angle = NAN, x_at_y0 = NAN, rms = NAN;
};
Line fit_line(const std::vector<Point>& pts, const std::vector<int>* group = nullptr);

}  // namespace gransph::analysis::slip

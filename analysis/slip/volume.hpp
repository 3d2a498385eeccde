// Slip surfaces of one 3D frame: the particles' accumulated plastic strain and displacement
// interpolated to a regular grid of nodes (Shepard-normalised, with the solver's cubic spline, as
// grid.hpp does in 2D), its iso-surfaces (VTK's flying edges, over the cells inside the
// material) and the failure plane where the plastic band crosses the mass. Everything here works
// in the bed frame (x along the bed, y normal to it, z across); the caller turns the surfaces
// back into the world frame.
#pragma once

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace gransph::analysis::slip {

using Point3 = std::array<double, 3>;

// The material particles of one 3D frame, in the bed frame.
struct Particles3 {
  std::vector<Point3> x;                // position
  std::vector<double> plastic_strain;   // accumulated ε̄_p
  std::vector<double> displacement;     // |x − x₀|
  double spacing = 0;                   // Δx (each particle stands for Δx³ of material)
  double smoothing_length = 0;          // h of the interpolation (support 2h)
};

// Values on the nodes origin + (i, j, k)·step, node n = (k·ny + j)·nx + i. A node is in the
// material when its colour function Σ_j Δx³ W(x − x_j) is at least ½ (the free surface sits at
// ½). The fields are Shepard-normalised wherever the colour function is above 0 and 0 beyond the
// kernel's reach (no NaN: VTK's contouring takes every node; the cells it may use are masked).
struct Volume {
  Point3 origin{};
  double step = 0;
  std::array<int, 3> n{};
  std::vector<double> colour, plastic_strain, displacement;
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n[0]) + static_cast<std::size_t>(i);
  }
  bool valid(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2]; }
  bool inside(int i, int j, int k) const { return valid(i, j, k) && colour[index(i, j, k)] >= 0.5; }
  Point3 node(int i, int j, int k) const {
    return {origin[0] + i * step, origin[1] + j * step, origin[2] + k * step};
  }
};

// The grid of step Δx over the particles' extent plus the kernel's support 2h, rounded up to
// whole steps, so that the nodes of a frame still on its lattice sit on the particles. Throws
// std::runtime_error past 4·10⁷ nodes (about 1 GB).
Volume interpolate(const Particles3& p);

// The iso-surface field = level (triangles, in the bed frame) over the grid cells whose eight
// corners are in the material: vtkFlyingEdges3D over the whole grid, then the triangles of the
// other cells dropped, as iso_lines (grid.hpp) keeps to the material's cells in 2D. Points are
// shared between triangles.
vtkSmartPointer<vtkPolyData> iso_surface(const Volume& v, const std::vector<double>& field, double level);

// The failure plane in a frame where the plastic band crosses the mass.
struct Plane3 {
  Point3 normal{};             // unit, bed frame, pointing away from the bed (normal[1] ≥ 0)
  double angle_to_bed = NAN;   // of the plane, from the bed [deg]
  double depth = NAN;          // the deepest point of the band's iso-surface below the free surface above it, normal to the bed [m]
  double bed_x = NAN;          // where the plane meets the bed (y = 0) at its points' mean z, along the bed [m]
  double rms_distance = NAN;   // of the fitted points from their sheet's own plane [m]
  std::vector<Point3> points;  // the iso-surface points fitted
  std::vector<int> sheet_of;   // the connected sheet of the iso-surface each belongs to
};

// The band: a connected part (6 neighbours) of the grid nodes in the material with ε̄_p ≥
// threshold that holds a node on the bed (in the node layers through the lowest material particle
// and Δx above it)
// and one on its upper free surface (a node whose neighbour above is out of the material, with
// material for 2h on its four sides along x and z: not an edge or a side face). Of the crossing
// parts, the largest. The plane is fitted (total least squares) through the points of
// `surface` (the iso-surface of ε̄_p at `threshold`) that bound that part and lie at least 2h
// inside the material, each connected sheet about its own centroid (a band's two faces are
// parallel, as fit_line's groups in 2D). nullopt: no part crosses, or fewer than 3 points.
std::optional<Plane3> crossing_band(const Volume& v, const Particles3& p, vtkPolyData* surface, double threshold);

// Total least-squares plane through `pts`: its unit normal (normal[1] ≥ 0), the centroid and the
// rms distance of the points from it; with `group`, the normal common to the groups (pooled
// within-group covariance) and the rms from each group's own plane. With `normals` (row-major
// Σ A n nᵀ over the surface's triangles), of the directions of least and second-least spread the
// one the surface faces more: a band narrower across than its own bow (a channel's band at the
// onset, bent like a "<") has least spread across the channel, and the plane of that ribbon
// itself is no failure plane. NaNs with fewer than 3 points.
struct PlaneFit {
  Point3 normal{NAN, NAN, NAN}, centroid{NAN, NAN, NAN};
  double rms = NAN;
};
PlaneFit fit_plane(const std::vector<Point3>& pts, const std::vector<int>* group = nullptr,
                   const std::array<double, 9>* normals = nullptr);

}  // namespace gransph::analysis::slip

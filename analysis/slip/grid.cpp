#include "analysis/slip/grid.hpp"

#include "reference/analytic.hpp"
#include "sph/kernel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace gransph::analysis::slip {
namespace {

constexpr long max_nodes = 10'000'000;  // ~300 MB of grid: a run thrown far beyond its bed

// Grid edges: the horizontal edge from node (i, j) to (i+1, j) is 2n, the vertical one to
// (i, j+1) is 2n + 1, n = j·nx + i.
long h_edge(const Grid& g, int i, int j) { return 2L * (static_cast<long>(j) * g.nx + i); }
long v_edge(const Grid& g, int i, int j) { return 2L * (static_cast<long>(j) * g.nx + i) + 1; }
std::pair<long, long> edge_nodes(const Grid& g, long e) {
  const long n = e / 2;
  return {n, e % 2 ? n + g.nx : n + 1};
}

}  // namespace

const char* kind_name(LineKind k) {
  return k == LineKind::plastic_strain ? "plastic_strain" : k == LineKind::dead_zone ? "dead_zone" : "outline";
}

Grid interpolate(const Particles& p) {
  Grid g;
  if (p.x.empty() || !(p.spacing > 0) || !(p.smoothing_length > 0)) return g;
  const double h = p.smoothing_length, support = 2 * h, volume = p.spacing * p.spacing;
  // The solver's 2D cubic spline (sph/kernel.hpp), support 2h.
  const Kernel kernel(KernelType::cubic_spline, h, 2);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const Point& x : p.x)
    xmin = std::min(xmin, x[0]), xmax = std::max(xmax, x[0]), ymin = std::min(ymin, x[1]), ymax = std::max(ymax, x[1]);
  g.step = p.spacing / 2;
  g.x0 = xmin - support, g.y0 = ymin - support;
  const double nx = std::ceil((xmax - xmin + 2 * support) / g.step) + 1, ny = std::ceil((ymax - ymin + 2 * support) / g.step) + 1;
  if (nx * ny > max_nodes)
    throw std::runtime_error(fmt::format("the material spans {:.3g} m × {:.3g} m, {:.0f} × {:.0f} grid nodes at Δx/2: "
                                         "too many (at most {})", xmax - xmin, ymax - ymin, nx, ny, max_nodes));
  g.nx = static_cast<int>(nx), g.ny = static_cast<int>(ny);

  // The particles binned in cells of the kernel's support: a node gathers from 3 × 3 cells.
  const int cx = static_cast<int>(std::ceil(g.nx * g.step / support)) + 1;
  const int cy = static_cast<int>(std::ceil(g.ny * g.step / support)) + 1;
  std::vector<int> start(static_cast<size_t>(cx * cy + 1), 0), order(p.x.size());
  auto cell_of = [&](const Point& x) {
    const int i = std::clamp(static_cast<int>((x[0] - g.x0) / support), 0, cx - 1);
    const int j = std::clamp(static_cast<int>((x[1] - g.y0) / support), 0, cy - 1);
    return j * cx + i;
  };
  for (const Point& x : p.x) ++start[static_cast<size_t>(cell_of(x)) + 1];
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t a = 0; a < p.x.size(); ++a) order[static_cast<size_t>(fill[static_cast<size_t>(cell_of(p.x[a]))]++)] = static_cast<int>(a);
  }

  const size_t n = static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny);
  g.colour.assign(n, 0.0), g.plastic_strain.assign(n, NAN), g.displacement.assign(n, NAN);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const Point at = g.node(i, j);
      const int ci = std::clamp(static_cast<int>((at[0] - g.x0) / support), 0, cx - 1);
      const int cj = std::clamp(static_cast<int>((at[1] - g.y0) / support), 0, cy - 1);
      double c = 0, eps = 0, disp = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = ci + di, jj = cj + dj;
          if (ii < 0 || ii >= cx || jj < 0 || jj >= cy) continue;
          const int cell = jj * cx + ii;
          for (int k = start[static_cast<size_t>(cell)]; k < start[static_cast<size_t>(cell) + 1]; ++k) {
            const auto a = static_cast<size_t>(order[static_cast<size_t>(k)]);
            const double w = volume * kernel.W<KernelType::cubic_spline>(std::hypot(p.x[a][0] - at[0], p.x[a][1] - at[1]));
            c += w, eps += w * p.plastic_strain[a], disp += w * p.displacement[a];
          }
        }
      const size_t node = static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i);
      g.colour[node] = c;
      if (c >= 0.5) g.plastic_strain[node] = eps / c, g.displacement[node] = disp / c;  // Shepard
    }
  return g;
}

std::vector<Polyline> iso_lines(const Grid& g, const std::vector<double>& field, double level, LineKind kind,
                                std::vector<std::vector<long>>* edges) {
  auto value = [&](long node) { return field[static_cast<size_t>(node)]; };
  // Marching squares: per cell, the segments between the edges its corners' signs cut.
  // Corners c0 (i, j), c1 (i+1, j), c2 (i+1, j+1), c3 (i, j+1); edges e0 bottom, e1 right,
  // e2 top, e3 left.
  static constexpr int table[16][4] = {{-1, -1, -1, -1}, {3, 0, -1, -1}, {0, 1, -1, -1}, {3, 1, -1, -1},
                                       {1, 2, -1, -1},   {3, 0, 1, 2},   {0, 2, -1, -1}, {3, 2, -1, -1},
                                       {2, 3, -1, -1},   {0, 2, -1, -1}, {0, 1, 2, 3},   {1, 2, -1, -1},
                                       {1, 3, -1, -1},   {0, 1, -1, -1}, {3, 0, -1, -1}, {-1, -1, -1, -1}};
  std::vector<std::pair<long, long>> segments;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const bool material_cell = g.inside(i, j) && g.inside(i + 1, j) && g.inside(i + 1, j + 1) && g.inside(i, j + 1);
      if (!material_cell && kind != LineKind::outline) continue;
      const long n0 = static_cast<long>(j) * g.nx + i;
      const double f[4] = {value(n0), value(n0 + 1), value(n0 + 1 + g.nx), value(n0 + g.nx)};
      int index = 0;
      for (int k = 0; k < 4; ++k) index |= (f[k] >= level) << k;
      const long e[4] = {h_edge(g, i, j), v_edge(g, i + 1, j), h_edge(g, i, j + 1), v_edge(g, i, j)};
      const int* row = table[index];
      int pairs[4] = {row[0], row[1], row[2], row[3]};
      // Saddles: the cell's mean decides whether the two inside corners are joined.
      const bool joined = (f[0] + f[1] + f[2] + f[3]) / 4 >= level;
      if (index == 5 && joined) pairs[0] = 0, pairs[1] = 1, pairs[2] = 2, pairs[3] = 3;  // cut off c1 and c3
      if (index == 10 && joined) pairs[0] = 3, pairs[1] = 0, pairs[2] = 1, pairs[3] = 2;  // cut off c0 and c2
      for (int s = 0; s < 4 && pairs[s] >= 0; s += 2) segments.emplace_back(e[pairs[s]], e[pairs[s + 1]]);
    }

  // Where the iso-line cuts an edge, by linear interpolation between its nodes.
  auto point_on = [&](long edge) {
    const auto [a, b] = edge_nodes(g, edge);
    const double fa = value(a), fb = value(b), t = fb != fa ? (level - fa) / (fb - fa) : 0.5;
    const int ia = static_cast<int>(a % g.nx), ja = static_cast<int>(a / g.nx);
    const Point pa = g.node(ia, ja);
    return edge % 2 ? Point{pa[0], pa[1] + t * g.step} : Point{pa[0] + t * g.step, pa[1]};
  };

  // Join the segments end to end: an edge is shared by at most two segments (its two cells).
  std::unordered_map<long, std::array<int, 2>> at;
  for (int s = 0; s < static_cast<int>(segments.size()); ++s)
    for (long e : {segments[static_cast<size_t>(s)].first, segments[static_cast<size_t>(s)].second}) {
      auto [it, fresh] = at.try_emplace(e, std::array<int, 2>{-1, -1});
      it->second[it->second[0] < 0 ? 0 : 1] = s;
    }
  std::vector<char> used(segments.size(), 0);
  auto next_segment = [&](long edge) {
    for (int s : at[edge])
      if (s >= 0 && !used[static_cast<size_t>(s)]) return s;
    return -1;
  };
  auto other_end = [&](int s, long edge) {
    const auto& sg = segments[static_cast<size_t>(s)];
    return sg.first == edge ? sg.second : sg.first;
  };
  std::vector<Polyline> lines;
  if (edges) edges->clear();
  for (size_t s0 = 0; s0 < segments.size(); ++s0) {
    if (used[s0]) continue;
    used[s0] = 1;
    std::vector<long> chain{segments[s0].first, segments[s0].second};
    bool closed = false;
    for (int s; !closed && (s = next_segment(chain.back())) >= 0;) {
      used[static_cast<size_t>(s)] = 1;
      chain.push_back(other_end(s, chain.back()));
      closed = chain.back() == chain.front();
    }
    if (!closed) {
      std::vector<long> front;
      for (long e = chain.front(), s; (s = next_segment(e)) >= 0;) {
        used[static_cast<size_t>(s)] = 1;
        e = other_end(static_cast<int>(s), e);
        front.push_back(e);
      }
      chain.insert(chain.begin(), front.rbegin(), front.rend());
    }
    Polyline line{kind, {}};
    for (long e : chain) line.points.push_back(point_on(e));
    lines.push_back(std::move(line));
    if (edges) edges->push_back(std::move(chain));
  }
  return lines;
}

std::vector<Polyline> outline(const Grid& g) { return iso_lines(g, g.colour, 0.5, LineKind::outline); }

Line fit_line(const std::vector<Point>& pts, const std::vector<int>* group) {
  if (pts.size() < 3) return {};
  double mx = 0, my = 0;
  for (const Point& p : pts) mx += p[0], my += p[1];
  mx /= pts.size(), my /= pts.size();
  // Each point about its group's centroid (the overall one without groups).
  std::unordered_map<int, std::array<double, 3>> centroid;  // sum x, sum y, count
  for (size_t k = 0; k < pts.size(); ++k) {
    auto& c = centroid[group ? (*group)[k] : 0];
    c[0] += pts[k][0], c[1] += pts[k][1], c[2] += 1;
  }
  auto centre = [&](size_t k) {
    const auto& c = centroid[group ? (*group)[k] : 0];
    return Point{c[0] / c[2], c[1] / c[2]};
  };
  double sxx = 0, syy = 0, sxy = 0;
  for (size_t k = 0; k < pts.size(); ++k) {
    const Point m = centre(k);
    const double dx = pts[k][0] - m[0], dy = pts[k][1] - m[1];
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);  // the principal direction
  const double c = std::cos(theta), s = std::sin(theta);
  double d2 = 0;
  for (size_t k = 0; k < pts.size(); ++k) {
    const Point m = centre(k);
    d2 += std::pow(-(pts[k][0] - m[0]) * s + (pts[k][1] - m[1]) * c, 2);
  }
  Line out;
  out.angle = std::abs(theta) / reference::degree;
  out.x_at_y0 = std::abs(s) > 1e-12 ? mx - my * c / s : NAN;
  out.rms = std::sqrt(d2 / pts.size());
  return out;
}

namespace {

size_t node_index(const Grid& g, int i, int j) {
  return static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i);
}

// The connected parts (4 neighbours) of the nodes where in_band holds: a label per node (-1
// outside the band) and each part's size.
template <class InBand>
std::vector<int> label_parts(const Grid& g, InBand in_band, std::vector<int>& size) {
  std::vector<int> label(g.colour.size(), -1);
  std::vector<std::pair<int, int>> stack;
  for (int j0 = 0; j0 < g.ny; ++j0)
    for (int i0 = 0; i0 < g.nx; ++i0) {
      if (!in_band(i0, j0) || label[node_index(g, i0, j0)] >= 0) continue;
      const int part = static_cast<int>(size.size());
      size.push_back(0);
      label[node_index(g, i0, j0)] = part;
      stack.emplace_back(i0, j0);
      while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        ++size.back();
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || ii >= g.nx || jj < 0 || jj >= g.ny || !in_band(ii, jj) || label[node_index(g, ii, jj)] >= 0) continue;
          label[node_index(g, ii, jj)] = part;
          stack.emplace_back(ii, jj);
        }
      }
    }
  return label;
}

// Of the parts that reach the bed (the material's bottom Δx) and the upper free surface, the
// largest; -1 when none does.
int crossing_part(const Grid& g, const Particles& p, const std::vector<int>& label, const std::vector<int>& size) {
  double y_bottom = INFINITY;
  for (const Point& x : p.x) y_bottom = std::min(y_bottom, x[1]);
  const int reach = static_cast<int>(std::ceil(2 * p.smoothing_length / g.step));
  std::vector<char> on_bed(size.size(), 0), on_top(size.size(), 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int l = label[node_index(g, i, j)];
      if (l < 0) continue;
      if (g.node(i, j)[1] <= y_bottom + p.spacing / 2) on_bed[static_cast<size_t>(l)] = 1;
      if (j + 1 < g.ny && g.inside(i, j + 1)) continue;
      bool flat = true;
      for (int k = 1; k <= reach && flat; ++k)
        flat = i - k >= 0 && i + k < g.nx && g.inside(i - k, j) && g.inside(i + k, j);
      if (flat) on_top[static_cast<size_t>(l)] = 1;
    }
  int part = -1;
  for (size_t l = 0; l < size.size(); ++l)
    if (on_bed[l] && on_top[l] && (part < 0 || size[l] > size[static_cast<size_t>(part)])) part = static_cast<int>(l);
  return part;
}

}  // namespace

std::optional<Plane> crossing_band(const Grid& g, const Particles& p, double threshold) {
  if (g.nx < 2 || g.ny < 2) return std::nullopt;
  const double support = 2 * p.smoothing_length;
  const int reach = static_cast<int>(std::ceil(support / g.step));
  auto node_index = [&](int i, int j) { return slip::node_index(g, i, j); };
  auto in_band = [&](int i, int j) { return g.inside(i, j) && g.plastic_strain[node_index(i, j)] >= threshold; };
  std::vector<int> size;
  const std::vector<int> label = label_parts(g, in_band, size);
  if (size.empty()) return std::nullopt;
  const int part = crossing_part(g, p, label, size);
  if (part < 0) return std::nullopt;

  // The iso-line points that bound that part: the edge's node in the band belongs to it.
  std::vector<std::vector<long>> edges;
  const std::vector<Polyline> lines = iso_lines(g, g.plastic_strain, threshold, LineKind::plastic_strain, &edges);
  auto deep_inside = [&](const Point& x) {  // no node out of the material within 2h
    const int ci = static_cast<int>(std::lround((x[0] - g.x0) / g.step)), cj = static_cast<int>(std::lround((x[1] - g.y0) / g.step));
    for (int j = cj - reach; j <= cj + reach; ++j)
      for (int i = ci - reach; i <= ci + reach; ++i) {
        const Point n = g.node(i, j);
        if (std::hypot(n[0] - x[0], n[1] - x[1]) >= support) continue;
        if (i < 0 || i >= g.nx || j < 0 || j >= g.ny || !g.inside(i, j)) return false;
      }
    return true;
  };
  // The free surface above x: in the grid column nearest x, the highest node in the material,
  // raised to where the colour function falls to ½ before the node above it.
  auto surface_above = [&](const Point& x) {
    const int i = std::clamp(static_cast<int>(std::lround((x[0] - g.x0) / g.step)), 0, g.nx - 1);
    for (int j = g.ny - 1; j >= 0; --j) {
      if (!g.inside(i, j)) continue;
      const double c = g.colour[node_index(i, j)];
      const double above = j + 1 < g.ny ? g.colour[node_index(i, j + 1)] : 0.0;
      return g.node(i, j)[1] + g.step * (c - 0.5) / std::max(c - above, 1e-12);
    }
    return x[1];
  };
  Plane plane;
  double depth = 0;
  for (size_t k = 0; k < lines.size(); ++k)
    for (size_t q = 0; q < lines[k].points.size(); ++q) {
      const auto [a, b] = edge_nodes(g, edges[k][q]);
      const bool a_in = g.plastic_strain[static_cast<size_t>(a)] >= threshold;
      if (label[static_cast<size_t>(a_in ? a : b)] != part) continue;
      const Point& x = lines[k].points[q];
      depth = std::max(depth, surface_above(x) - x[1]);
      if (deep_inside(x)) plane.points.push_back(x), plane.line_of.push_back(static_cast<int>(k));
    }
  const Line line = fit_line(plane.points, &plane.line_of);
  if (std::isnan(line.angle)) return std::nullopt;
  plane.angle_to_bed = line.angle, plane.bed_x = line.x_at_y0, plane.rms_distance = line.rms;
  plane.depth = depth;
  return plane;
}

}  // namespace gransph::analysis::slip

// gransph slip: a run's frames in, each frame's slip surfaces (VTP + CSV), their pvd and the
// onset's failure plane (run.json) out.
#include "analysis/slip/slip.hpp"

#include "analysis/file_error.hpp"
#include "analysis/frame.hpp"
#include "analysis/pvd.hpp"
#include "analysis/slip/files.hpp"
#include "analysis/slip/grid.hpp"
#include "analysis/slip/volume.hpp"
#include "io/atomic_file.hpp"
#include "reference/analytic.hpp"
#include "reference/slip.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <set>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::analysis {
namespace {
// One frame's material particles in the bed frame (2D or 3D), with the initial positions'
// bed-normal extent.
struct SlipFrame {
  double time = NAN, inclination = 0, spacing = NAN;
  bool three_d = false;
  slip::Particles particles;    // 2D
  slip::Particles3 particles3;  // 3D
  double y0_min = INFINITY, y0_max = -INFINITY;  // initial positions, normal to the bed
  bool empty() const { return three_d ? particles3.x.empty() : particles.x.empty(); }
};

// 3D: the material particles in `order` into f.particles3 (z, across, is the same in both frames).
void read_particles3(const Frame& frame, const std::vector<std::size_t>& order, SlipFrame& f) {
  const PointArray &eps = frame.array("plastic_strain"), &disp = frame.array("displacement");
  for (const std::size_t i : order) {
    if (!frame.material(i)) continue;
    const auto& x = frame.x[i];
    const double d[3] = {disp(i, 0), disp(i, 1), disp(i, 2)};
    const auto b = to_bed(x[0], x[1], f.inclination);
    f.particles3.x.push_back({b[0], b[1], x[2]});
    f.particles3.plastic_strain.push_back(eps(i));
    f.particles3.displacement.push_back(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    const double y0 = to_bed(x[0] - d[0], x[1] - d[1], f.inclination)[1];
    f.y0_min = std::min(f.y0_min, y0), f.y0_max = std::max(f.y0_max, y0);
  }
}

SlipFrame read_slip_frame(const fs::path& vtu, double smoothing_ratio) {
  const Frame frame = read_frame(vtu, {{"plastic_strain", 1}, {"displacement", 3}, {"id", 1, false}});
  SlipFrame f;
  f.time = frame.time.value_or(NAN);
  f.inclination = frame.inclination.value_or(0.0);
  f.three_d = frame.is_3d();
  const double spacing = frame.particle_spacing.value_or(NAN);
  if (frame.size() == 0) return f;
  if (!(spacing > 0)) fail(vtu, "no field data 'particle_spacing' (a frame written by gransph has it)");
  f.spacing = spacing;
  // The particles in the order of their ids, whatever the file's order (a run on several ranks
  // writes its pieces rank by rank): the sums over them, and so the surfaces, are then the same
  // bit for bit for any rank count.
  std::vector<std::size_t> order(frame.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (frame.has("id")) {
    const PointArray& id = frame.array("id");
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id(a) < id(b); });
  }
  if (f.three_d) {
    f.particles3.spacing = spacing;
    f.particles3.smoothing_length = smoothing_ratio * spacing;
    read_particles3(frame, order, f);
    return f;
  }
  f.particles.spacing = spacing;
  f.particles.smoothing_length = smoothing_ratio * spacing;
  const PointArray &eps = frame.array("plastic_strain"), &disp = frame.array("displacement");
  for (const std::size_t i : order) {
    if (!frame.material(i)) continue;
    const auto& x = frame.x[i];
    const double d[2] = {disp(i, 0), disp(i, 1)};
    f.particles.x.push_back(to_bed(x[0], x[1], f.inclination));
    f.particles.plastic_strain.push_back(eps(i));
    f.particles.displacement.push_back(std::hypot(d[0], d[1]));
    const double y0 = to_bed(x[0] - d[0], x[1] - d[1], f.inclination)[1];
    f.y0_min = std::min(f.y0_min, y0), f.y0_max = std::max(f.y0_max, y0);
  }
  return f;
}

// run.json, if the folder has one (a run's record); null otherwise.
nlohmann::json read_run_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  std::ifstream in(file);
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    fail(file, std::string("cannot parse (") + e.what() + ")");
  }
}

double json_number(const nlohmann::json& j, std::initializer_list<const char*> path, double otherwise) {
  const nlohmann::json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return otherwise;
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : otherwise;
}

// The onset's figures from the band's plane (bed frame) at inclination θ.
SlipOnset onset_of(const slip::Plane& plane, int frame, double time, double inclination) {
  SlipOnset o;
  o.found = true, o.frame = frame, o.time = time;
  o.angle_to_bed = plane.angle_to_bed;
  // The plane rises from the bed towards the back wall, against the slope: seen from the
  // horizontal it is steeper by the bed's inclination.
  o.angle = plane.angle_to_bed + inclination;
  o.depth = plane.depth, o.bed_x = plane.bed_x, o.rms_distance = plane.rms_distance;
  o.points = static_cast<int>(plane.points.size());
  return o;
}

// 3D: the onset's figures from the band's plane (bed frame) at inclination θ: the normal turned
// into the world frame (about z, as the positions) gives the dip from the horizontal and its
// direction.
SlipOnset onset_of(const slip::Plane3& plane, int frame, double time, double inclination) {
  SlipOnset o;
  o.found = true, o.frame = frame, o.time = time;
  o.angle_to_bed = plane.angle_to_bed;
  const auto w = to_world(plane.normal[0], plane.normal[1], inclination);  // world x, y; z unchanged
  o.angle = std::acos(std::min(1.0, std::abs(w[1]))) / reference::degree;
  // Down the dip: the upward normal's horizontal part (a plane falling towards +x has n_x > 0).
  const double up = w[1] < 0 ? -1.0 : 1.0;
  o.dip_direction = std::atan2(up * plane.normal[2], up * w[0]) / reference::degree;
  o.depth = plane.depth, o.bed_x = plane.bed_x, o.rms_distance = plane.rms_distance;
  o.points = static_cast<int>(plane.points.size());
  return o;
}

nlohmann::json to_json(const SlipSummary& s, const fs::path& pvd) {
  nlohmann::json j;
  j["plastic_strain_threshold"] = s.threshold;
  j["dead_zone_displacement"] = s.dead_zone_displacement;
  j["pvd"] = pvd.filename().string();
  j["frames"] = s.frames;
  if (!s.onset.found) {
    j["onset"] = nullptr;
    return j;
  }
  const SlipOnset& o = s.onset;
  j["onset"] = {{"frame", o.frame},           {"time", o.time},
                {"angle_deg", o.angle},       {"angle_to_bed_deg", o.angle_to_bed},
                {"depth", o.depth},           {"bed_x", o.bed_x},
                {"rms_distance", o.rms_distance}, {"points", o.points},
                {"definition", "the first frame in which the band of plastic_strain >= threshold crosses the column "
                               "from its upper free surface to the bed; least-squares line through that band's "
                               "iso-line points at least 2h inside the material; angle from the horizontal"}};
  if (s.three_d) {
    j["onset"]["dip_direction_deg"] = o.dip_direction;
    j["onset"]["definition"] =
        "3D: the first frame in which the band of plastic_strain >= threshold (6-connected grid nodes in the "
        "material) holds a node within 1.5 dx above the lowest material particle and one of the upper free surface "
        "away from its edges; "
        "least-squares plane through that band's iso-surface points at least 2h inside the material, each sheet "
        "about its own centroid; angle_deg: its dip from the horizontal; dip_direction_deg: the azimuth down the "
        "dip in the world's x-z plane, from +x towards +z; depth normal to the bed; bed_x: where it meets the bed "
        "at the points' mean z";
  }
  return j;
}

// 2D: one frame's iso-lines (VTP and CSV) and, until the onset is found, its crossing band.
void slip_frame_2d(const SlipFrame& f, int frame, const fs::path& stem, const SlipFileInfo& info, SlipSummary& summary) {
  std::vector<slip::Polyline> lines;
  if (!f.particles.x.empty()) {
    const slip::Grid grid = slip::interpolate(f.particles);
    lines = slip::iso_lines(grid, grid.plastic_strain, summary.threshold, slip::LineKind::plastic_strain);
    auto dead = slip::iso_lines(grid, grid.displacement, summary.dead_zone_displacement, slip::LineKind::dead_zone);
    lines.insert(lines.end(), dead.begin(), dead.end());
    if (!summary.onset.found)
      if (auto plane = slip::crossing_band(grid, f.particles, summary.threshold))
        summary.onset = onset_of(*plane, frame, f.time, f.inclination);
  }
  write_slip_vtp(stem.string() + ".vtp", lines, info);
  write_slip_csv(stem.string() + ".csv", lines, f.inclination);
}

// 3D: one frame's iso-surfaces (VTP) and, until the onset is found, its crossing band.
void slip_frame_3d(const SlipFrame& f, int frame, const fs::path& stem, const SlipFileInfo& info, SlipSummary& summary) {
  std::vector<SlipSurface> surfaces;
  if (!f.particles3.x.empty()) {
    const slip::Volume v = slip::interpolate(f.particles3);
    const auto band = slip::iso_surface(v, v.plastic_strain, summary.threshold);
    surfaces.push_back({slip::LineKind::plastic_strain, band});
    surfaces.push_back({slip::LineKind::dead_zone, slip::iso_surface(v, v.displacement, summary.dead_zone_displacement)});
    if (!summary.onset.found)
      if (auto plane = slip::crossing_band(v, f.particles3, band, summary.threshold))
        summary.onset = onset_of(*plane, frame, f.time, f.inclination);
  }
  write_slip_surface_vtp(stem.string() + ".vtp", surfaces, info);
}

// The slip surfaces of every frame of `pvd` into slip_dir, and the onset into `summary`; returns
// the pvd's entries.
std::vector<SlipPvdEntry> extract_frames(const Pvd& pvd, const fs::path& slip_dir, double smoothing_ratio,
                                         SlipSummary& summary) {
  std::vector<SlipPvdEntry> entries;
  std::set<std::string> written;
  for (size_t i = 0; i < pvd.frames.size(); ++i) {
    const SlipFrame f = read_slip_frame(pvd.frames[i].file, smoothing_ratio);
    summary.three_d = summary.three_d || f.three_d;
    // The dead zone's displacement: a fraction of the column's initial height (frame 0's x₀).
    if (i == 0)
      summary.dead_zone_displacement =
          f.empty() ? NAN : reference::dead_zone_fraction * (f.y0_max - f.y0_min + f.spacing);
    const double time = std::isfinite(f.time) ? f.time : pvd.frames[i].timestep;
    const std::string stem = fmt::format("{}_slip_{:06d}", pvd.case_name, i);
    SlipFileInfo info{time, f.inclination, summary.threshold, summary.dead_zone_displacement};
    if (f.three_d) {
      slip_frame_3d(f, static_cast<int>(i), slip_dir / stem, info, summary);
    } else {
      slip_frame_2d(f, static_cast<int>(i), slip_dir / stem, info, summary);
      written.insert(stem + ".csv");
    }
    written.insert(stem + ".vtp");
    entries.push_back({pvd.frames[i].timestep, "slip/" + stem + ".vtp"});
  }
  // An earlier extraction's files for frames this series no longer has.
  const std::string prefix = pvd.case_name + "_slip_";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(slip_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && !written.count(name)) fs::remove(e.path(), ec);
  }
  return entries;
}

void print_summary(const SlipSummary& summary, const nlohmann::json& run, const fs::path& out_dir,
                   const fs::path& slip_dir, const fs::path& slip_pvd) {
  std::printf("slip %s: %d frames -> %s, %s (plastic_strain = %g, dead zone: moved %.3g m)\n",
              summary.case_name.c_str(), summary.frames, slip_dir.string().c_str(), slip_pvd.string().c_str(),
              summary.threshold, summary.dead_zone_displacement);
  const SlipOnset& o = summary.onset;
  if (o.found) {
    std::printf("onset: t = %.4g s (frame %d): failure plane at %.1f deg from the horizontal (%.1f to the bed), ",
                o.time, o.frame, o.angle, o.angle_to_bed);
    if (summary.three_d) std::printf("dipping towards %.1f deg (from +x towards +z), ", o.dip_direction);
    std::printf("depth %.4g m, meets the bed at x = %.4g m, rms %.2g m over %d points", o.depth, o.bed_x,
                o.rms_distance, o.points);
    const double phi = json_number(run, {"case", "material", "friction_angle"}, NAN);
    if (std::isfinite(phi)) std::printf("; Rankine 45 + phi/2 = %.1f deg", reference::rankine_active_angle(phi));
    std::printf("\n");
  } else {
    std::printf("onset: the band plastic_strain >= %g never crosses the column from its free surface to the bed\n",
                summary.threshold);
  }
  if (!summary.run_json_amended) std::printf("no run.json in %s: nothing amended\n", out_dir.string().c_str());
  std::fflush(stdout);
}

}  // namespace

SlipSummary extract_slip_surfaces(const SlipOptions& opts) {
  const fs::path out_dir(opts.out_dir);
  const Pvd pvd = read_pvd(find_pvd(out_dir));
  const fs::path run_json = out_dir / "run.json";
  const nlohmann::json run = read_run_json(run_json);
  SlipSummary summary;
  summary.case_name = pvd.case_name;
  summary.threshold = opts.threshold.value_or(
      json_number(run, {"case", "case", "slip_threshold"}, reference::default_slip_threshold));
  if (!(summary.threshold > 0)) fail(out_dir, fmt::format("slip threshold {} must be above 0", summary.threshold));
  const double smoothing_ratio = json_number(run, {"case", "numerics", "smoothing_ratio"}, 1.2);

  const fs::path slip_dir = out_dir / "slip";
  std::error_code ec;
  fs::create_directories(slip_dir, ec);
  if (ec) fail(slip_dir, "cannot make the folder (" + ec.message() + ")");
  const std::vector<SlipPvdEntry> entries = extract_frames(pvd, slip_dir, smoothing_ratio, summary);
  const fs::path slip_pvd = out_dir / (pvd.case_name + "_slip.pvd");
  write_slip_pvd(slip_pvd, entries);
  summary.frames = static_cast<int>(entries.size());

  if (!run.is_null()) {
    nlohmann::json amended = run;
    amended["slip_surface"] = to_json(summary, slip_pvd);
    write_file_atomically(run_json, amended.dump(2) + "\n");
    summary.run_json_amended = true;
  }
  if (!opts.quiet) print_summary(summary, run, out_dir, slip_dir, slip_pvd);
  return summary;
}

}  // namespace gransph::analysis

#pragma once
// Hazard maps of a run on a DEM, on the DEM window's own grid, written at the end
// as GeoTIFF through GDAL (georeferenced as the DEM, so that they lie on it in a GIS):
//   max_flow_height.tif  the largest flow depth over the frames [m];
//   max_speed.tif        the largest speed of the material over the frames [m/s];
//   deposit_depth.tif    the flow depth at the end [m];
//   arrival_time.tif     the first frame time at which the flow there is 5 % of Δx deep [s] (0 under
//                        the release; no data where it never arrives).
// Depths are vertical, as a GIS's (volume per map area): each particle's volume m/ρ shared among the
// four cells around its map point (bilinearly), so that the deposit integrates to the material's
// volume; speeds by the cell holding the particle. Sampled at every frame (case.output_interval).
//
// On several ranks each rank samples its own material and the maps are reduced over the ranks
// (ProfileReduce): the depths as integer sums (fixed point, 2⁻⁴⁰ Δx), the speeds and the travel as
// maxima (the travel's farthest point by distance, then by drop), so the maps are the same to the
// bit for any split of the material, one rank included.
//
// The travel angle (Fahrböschung) in 3D: from the release's crown (its highest particle at t = 0) to
// the bulk's farthest point from it in map distance, atan(drop / horizontal distance).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bed/surface.hpp"
#include "diagnostics/diagnostics.hpp"
#include "particles/particles.hpp"

namespace gransph {

class HazardMaps {
 public:
  // `initial`: the run's particles at t = 0 (the crown, the released volume): this rank's share,
  // with `reduce` over the ranks.
  // `release_volume`: the release's from the rasters (Case::release_volume), which the deposit is held to.
  HazardMaps(const Surface& surface, double dx, const Particles<3>& initial, double release_volume,
             const ProfileReduce& reduce = {});

  // The frame at `time`: the maps' maxima and arrivals; the travel of the bulk (the material
  // particles whose `along` lies in [bulk_begin, bulk_end], Bed::local's s) from the crown.
  struct Travel {
    double horizontal = 0, angle = NAN;  // [m], [deg] (NaN before the bulk moves away from the crown)
  };
  // On several ranks every rank calls it with its share and `reduce`.
  Travel sample(const Particles<3>& p, double time, double bulk_begin, double bulk_end, const ProfileReduce& reduce = {});

  // Writes the four maps into `dir` (the last sample is the deposit); the figures for run.json:
  // the release's volume from the rasters, the particles' at t = 0 and the deposit's [m³], the
  // deposit's to the release's, the travel (horizontal [m], angle [deg]).
  std::map<std::string, double> write(const std::filesystem::path& dir) const;
  std::map<std::string, double> summary() const;

  // What the maps hold so far, as bytes for a checkpoint, and taken back from them on a restart
  // (throws Error for bytes of another grid).
  std::string state() const;
  void restore(const std::string& bytes);

  // The flow depth on the grid for the particles `p` (row by row, as Raster::z), summed over the ranks.
  std::vector<double> depth(const Particles<3>& p, const ProfileReduce& reduce = {}) const;

 private:
  const Surface& surface_;
  double dx_;
  double release_volume_ = 0, released_volume_ = 0, crown_elevation_ = 0;
  Eigen::Vector2d crown_ = Eigen::Vector2d::Zero();  // in the local world's (x, z)
  std::vector<double> max_height_, max_speed_, arrival_, last_depth_;
  Travel travel_;
  double samples_ = 0;  // frames sampled (a double: one of the state's parts)
  // The state's parts in one order (state(), restore()): the scalars, then the four grids.
  template <class Self, class F>
  static void each_part(Self& self, F&& f);
};

}  // namespace gransph

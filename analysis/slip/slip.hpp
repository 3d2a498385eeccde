// gransph::analysis slip surfaces — where a run's material yielded, frame by frame.
//
// Input : OUTDIR/<case>.pvd and its frames (2D or 3D), OUTDIR/run.json if there.
// Output: OUTDIR/slip/<case>_slip_NNNNNN.vtp, NNNNNN = the frame's 0-based position in the pvd,
//         in the world frame, cell data kind: 0 the plastic-strain iso-line (2D) or iso-surface
//         (3D), 1 the dead zone's boundary. 2D: polylines (and line_id), and a .csv
//         (line_id,kind,x,y) beside each (grid.hpp); 3D: triangles, binary (volume.hpp).
//         OUTDIR/<case>_slip.pvd listing the VTPs at the frames' times (ParaView lays it over
//         the particles); run.json amended with "slip_surface" (the onset's failure plane; in
//         3D with its dip direction).
//         Every file is written whole or not at all (io/atomic_file).
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace gransph::analysis {

struct SlipOptions {
  std::string out_dir;              // a run's output folder
  std::optional<double> threshold;  // ε̄_p iso-value; default run.json's case.slip_threshold, else the schema's default
  bool quiet = false;
};

// The failure plane at the onset: the first frame in which the band ε̄_p ≥ threshold crosses
// the column from its upper free surface to the bed (2D: grid.hpp's crossing_band, a line; 3D:
// volume.hpp's, a plane).
struct SlipOnset {
  bool found = false;
  int frame = -1;               // position in the pvd
  double time = NAN;            // [s]
  double angle = NAN;           // of the least-squares line (3D: plane) through the band's iso-line (iso-surface) points, from the horizontal [deg]
  double angle_to_bed = NAN;    // the same, from the bed [deg]
  double dip_direction = NAN;   // 3D: the azimuth down the dip in the world's x–z plane, from +x towards +z [deg]
  double depth = NAN;           // the deepest point of the band below the free surface, normal to the bed [m]
  double bed_x = NAN;           // where the line meets the bed, along it from the back wall (3D: at the points' mean z) [m]
  double rms_distance = NAN;    // of the fitted points from the line (plane) [m]
  int points = 0;               // iso-line (iso-surface) points fitted
};

struct SlipSummary {
  std::string case_name;
  int frames = 0;
  double threshold = NAN, dead_zone_displacement = NAN;  // the two iso-values
  SlipOnset onset;
  bool three_d = false;
  bool run_json_amended = false;
};

// Extract, write, amend run.json and (unless quiet) print the figures on stdout. Throws
// std::runtime_error with one line naming the folder or file on failure.
SlipSummary extract_slip_surfaces(const SlipOptions& opts);

}  // namespace gransph::analysis

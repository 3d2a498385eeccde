// gransph::render — PNG sequences (and optionally mp4s) of a run's output, coloured by
// accumulated plastic strain and by speed. Off-screen (OSMesa), no X server needed.
//
// Input : OUTDIR/<case>.pvd listing frames/<case>_*.vtu (as written by the solver), 2D or 3D.
// Output: OUTDIR/png/<field>/<case>_<field>_NNNNNN.png, NNNNNN = the frame's 0-based position
//         in the pvd; with --mp4 also OUTDIR/png/<case>_<field>.mp4 (10 frames/s, H.264).
//         2D runs: the x-y plane, flat discs. 3D runs: an oblique, shaded view of the material
//         over a faint bed; with --clip the cut face instead, in OUTDIR/png/<field>_<cut>/
//         (<cut> e.g. clip_z0.05), named <case>_<field>_<cut>_NNNNNN.png.
//         --slip (2D): the slip surfaces of `gransph slip` drawn over the particles, in
//         OUTDIR/png/<field>_slip/<case>_<field>_slip_NNNNNN.png (extracted first if absent).
//         --outline (2D): the initial column's outline, dashed, over every frame.
//         --beside OUTDIR2 (2D): OUTDIR2's run to the right of OUTDIR's, frame by frame (nearest
//         time), at one scale under one colour bar, in OUTDIR/png/<field>_beside_<run2>/
//         (<run2> = OUTDIR2's folder name), named <case>_<field>_beside_<run2>_NNNNNN.png.
//         2D pictures carry a scale bar in metres and the bed's frame (s along, n normal).
//         --map NAME (3D runs on a DEM): the hazard map OUTDIR/maps/NAME.tif over the DEM's
//         hillshade instead of the frames, in OUTDIR/png/maps/<case>_NAME.png (render/README.md).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gransph::render {

// --clip AXIS=VALUE (3D runs): keep the material at AXIS <= VALUE [m] and look at the cut face
// square-on from the AXIS > VALUE side.
struct Clip {
  char axis = 'z';  // 'x', 'y' or 'z' (world frame: x downslope, y up, z across the channel)
  double value = 0;
};

struct Options {
  std::string out_dir;                  // a run's output folder (holds <case>.pvd and frames/)
  std::vector<std::string> fields{"plastic_strain", "speed"};  // arrays of fields.hpp's table
  int width = 1280, height = 720;
  std::optional<std::pair<double, double>> range; // --range MIN:MAX; default 0..sequence max
  bool log = false;                     // --log (plastic strain log colour scale)
  int every = 1;                        // --every N: every N-th frame
  bool mp4 = false;                     // --mp4
  std::optional<Clip> clip;             // --clip AXIS=VALUE (3D runs only)
  bool slip = false;                    // --slip: the slip surfaces (OUTDIR/<case>_slip.pvd) over the particles (2D)
  bool outline = false;                 // --outline: the initial column's outline, dashed (2D)
  std::string beside;                   // --beside OUTDIR2: a second run drawn to the right (2D)
  std::vector<std::string> maps;        // --map: hazard maps (fields.hpp's hazard_maps()) instead of the frames
  std::string dem;                      // --dem FILE: the DEM under the maps (default: run.json's)
  bool quiet = false;
};

// The flags are cli/render_options.cpp's. Render; returns 0 on success. Throws std::runtime_error with one clear line (naming the file
// and what is wrong) on failure.
int run(const Options& opts);

}  // namespace gransph::render

// gransph::render — PNG sequences (and optionally mp4s) of a run's output, coloured by
// accumulated plastic strain and by speed. Off-screen (OSMesa), no X server needed.
//
// Input : OUTDIR/<case>.pvd listing frames/<case>_*.vtu (as written by the solver).
// Output: OUTDIR/png/<field>/<case>_<field>_NNNNNN.png, NNNNNN = the frame's 0-based position
//         in the pvd; with --mp4 also OUTDIR/png/<case>_<field>.mp4 (10 frames/s, H.264).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gransph::render {

struct Options {
  std::string out_dir;                  // a run's output folder (holds <case>.pvd and frames/)
  std::vector<std::string> fields{"plastic_strain", "speed"};
  int width = 1280, height = 720;
  std::optional<std::pair<double, double>> range; // --range MIN:MAX; default 0..sequence max
  bool log = false;                     // --log (plastic strain log colour scale)
  int every = 1;                        // --every N: every N-th frame
  bool mp4 = false;                     // --mp4
  bool quiet = false;
};

// Register the render flags on a CLI11 (sub)command: positional OUTDIR,
// --field plastic_strain|speed|all, --size WxH, --range MIN:MAX, --log, --every N, --mp4.
// Values are validated as they are parsed (CLI::ValidationError with a clear message).
void add_options(CLI::App& cmd, Options& opts);

// Render; returns 0 on success. Throws std::runtime_error with one clear line (naming the file
// and what is wrong) on failure.
int run(const Options& opts);

}  // namespace gransph::render

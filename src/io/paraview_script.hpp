#pragma once
// OUTDIR/<case>_paraview.py: a standalone pvpython script that opens the run in ParaView — the
// particles as Point Gaussian discs of radius half the spacing, the material coloured by plastic
// strain on a log scale, the boundary grey, the slip surfaces if there are any, the time. Written
// when the run starts, so that a failed or interrupted run has it too.
#include <filesystem>
#include <string>

#include "case/case.hpp"

namespace gransph {

std::filesystem::path paraview_script_path(const std::filesystem::path& dir, const std::string& case_name);

// The script for the case's run; it finds the run's files beside itself, so it is the same
// wherever the run is (and stays right when the folder is moved). The case name is letters,
// digits, _ - . only (the case loader checks), so it needs no quoting.
std::string paraview_script(const Case& c);

// Writes it atomically into `dir`; throws Error naming the file on failure.
void write_paraview_script(const Case& c, const std::filesystem::path& dir);

}  // namespace gransph

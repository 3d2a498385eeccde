// The ParaView collection file (<case>.pvd) that lists a run's frames.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gransph::analysis {

struct PvdFrame {
  double timestep;             // the DataSet's timestep attribute [s]
  std::filesystem::path file;  // resolved against the pvd's folder
};

struct Pvd {
  std::filesystem::path path;
  std::string case_name;  // the pvd file's stem
  std::vector<PvdFrame> frames;
};

// Parses <VTKFile type="Collection"><Collection><DataSet timestep=".." file=".."/>...
// Throws std::runtime_error naming the file on a missing, unreadable or malformed pvd.
Pvd read_pvd(const std::filesystem::path& path);

// The single *.pvd in a run's output folder (leaving out <case>_slip.pvd, the slip surfaces');
// throws if there is none or more than one.
std::filesystem::path find_pvd(const std::filesystem::path& out_dir);

}  // namespace gransph::analysis

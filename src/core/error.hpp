#pragma once
// Errors that reach the user as one clear line: what, where (file, key, particle), what is allowed.
#include <stdexcept>
#include <string>

namespace gransph {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A case-file problem: names the file (and where an override came from), the key, what is allowed.
struct CaseError : Error {
  CaseError(const std::string& file, const std::string& key_label, const std::string& what)
      : Error(file + ": " + (key_label.empty() ? "" : key_label + ": ") + what) {}
};

// The simulation itself became unphysical or unstable.
struct SimulationError : Error {
  using Error::Error;
};

// A checkpoint that cannot be used: damaged, foreign, of another format version or another case.
struct CheckpointError : Error {
  CheckpointError(const std::string& file, const std::string& what) : Error(file + ": " + what) {}
};

}  // namespace gransph

// Capture VTK's error and warning messages (normally printed to stderr) while an instance lives,
// so that a failure reaches the user as one clear line that can quote VTK's reason.
#pragma once

#include <string>

namespace gransph::analysis {

class VtkMessages {
 public:
  VtkMessages();   // installs the capturing output window
  ~VtkMessages();  // restores the previous one
  VtkMessages(const VtkMessages&) = delete;
  VtkMessages& operator=(const VtkMessages&) = delete;

  void clear();
  // The first error captured since clear(), on one line, without VTK's "ERROR: In file, line"
  // preamble; empty if none.
  std::string first_error() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace gransph::analysis

// The progress line of `gransph run` on stderr: in place on a terminal (twice a second), a line
// every 10 s otherwise.
#pragma once

#include "solver/run.hpp"

namespace gransph::cli {

class Progress {
 public:
  explicit Progress(bool quiet);
  void operator()(const RunProgress& p);

 private:
  bool quiet_, tty_, started_ = false;
  double last_ = 0, last_t_ = 0;
  long last_steps_ = 0;
};

}  // namespace gransph::cli

#pragma once
// A run's schedule: the next output time (stepped onto exactly, without a sliver of a step), the
// checkpoint times and the at-rest rule. Plain arithmetic on times and speeds: no I/O.
#include <algorithm>

#include "case/case.hpp"

namespace gransph {

struct ScheduleSettings {
  double end_time = 0, output_interval = 0;
  double checkpoint_interval = 0;  // ≤ 0: no periodic checkpoints
  bool stop_at_rest = false;
  double rest_speed = 0, rest_duration = 0;
};

// The case's schedule (simple shear never comes to rest: it is driven).
ScheduleSettings schedule_settings(const Case& c);

class Schedule {
 public:
  enum class Stop { none, end_time, at_rest };

  // `time`, `next_frame` and `rest_since` as of a checkpoint (a fresh run: 0, 1, -1).
  explicit Schedule(const ScheduleSettings& s, double time = 0.0, int next_frame = 1, double rest_since = -1.0);

  // The next output time: the next multiple of output_interval, or end_time.
  double output_time() const;
  // The step to take from `time`: `stable_dt`, or what remains to the output time when that is
  // at most `stable_dt`, or half of it when less than two stable steps remain (no sliver).
  double step(double time, double stable_dt) const;
  // A step this small means the run became unstable.
  bool collapsed(double dt) const { return !(dt > 1e-14 * std::max(1.0, s_.end_time)); }
  bool output_due(double time) const { return time >= output_time() - eps_; }
  // After the frame of output_time() was written: end_time reached, or the bulk's largest speed
  // stayed below rest_speed for rest_duration (a faster frame starts the count again).
  Stop frame_written(double time, double bulk_max_speed);

  bool checkpoint_due(double time) const { return time >= next_checkpoint_ - eps_; }
  void checkpoint_written(double time) { next_checkpoint_ = next_checkpoint_after(time); }
  double next_checkpoint() const { return next_checkpoint_; }

  int next_frame() const { return next_frame_; }
  double rest_since() const { return rest_since_; }  // -1: not at rest

 private:
  double next_checkpoint_after(double time) const;

  ScheduleSettings s_;
  double eps_;
  int next_frame_;
  double rest_since_;
  double next_checkpoint_;
};

const char* to_string(Schedule::Stop stop);  // "end_time", "at_rest" (none: "")

}  // namespace gransph

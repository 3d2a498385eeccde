#include "solver/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gransph {

ScheduleSettings schedule_settings(const Case& c) {
  return {c.end_time,
          c.output_interval,
          c.checkpoint_interval,
          c.stop_at_rest && c.setup_kind != Setup::simple_shear,
          c.rest_speed,
          c.rest_duration};
}

Schedule::Schedule(const ScheduleSettings& s, double time, int next_frame, double rest_since)
    : s_(s), eps_(1e-12 * std::max(1.0, s.end_time)), next_frame_(next_frame), rest_since_(rest_since) {
  next_checkpoint_ = next_checkpoint_after(time);
}

double Schedule::output_time() const { return std::min(s_.end_time, next_frame_ * s_.output_interval); }

double Schedule::step(double time, double stable_dt) const {
  const double remaining = output_time() - time;
  if (remaining <= stable_dt) return remaining;
  if (remaining < 2.0 * stable_dt) return 0.5 * remaining;
  return stable_dt;
}

Schedule::Stop Schedule::frame_written(double time, double bulk_max_speed) {
  const double t_out = output_time();
  ++next_frame_;
  if (t_out >= s_.end_time) return Stop::end_time;
  if (!s_.stop_at_rest) return Stop::none;
  if (bulk_max_speed < s_.rest_speed) {
    if (rest_since_ < 0) rest_since_ = time;
    if (time - rest_since_ >= s_.rest_duration - 1e-12) return Stop::at_rest;
  } else {
    rest_since_ = -1.0;
  }
  return Stop::none;
}

double Schedule::next_checkpoint_after(double time) const {
  return s_.checkpoint_interval > 0
             ? (std::floor(time / s_.checkpoint_interval + 1e-9) + 1.0) * s_.checkpoint_interval
             : std::numeric_limits<double>::infinity();
}

const char* to_string(Schedule::Stop stop) {
  switch (stop) {
    case Schedule::Stop::end_time: return "end_time";
    case Schedule::Stop::at_rest: return "at_rest";
    default: return "";
  }
}

}  // namespace gransph

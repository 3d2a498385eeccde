// The run's schedule: output times stepped onto exactly, no sliver of a step, the at-rest rule,
// checkpoint times.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "case/case.hpp"
#include "solver/schedule.hpp"

using namespace gransph;

namespace {
ScheduleSettings settings(double end_time, double output_interval) {
  ScheduleSettings s;
  s.end_time = end_time, s.output_interval = output_interval;
  return s;
}
}  // namespace

TEST_CASE("output times are hit exactly, end_time last", "[schedule]") {
  // 0.25 is not a whole number of stable steps of 0.1; end_time 0.6 is not an output time.
  Schedule s(settings(0.6, 0.25));
  const double stable = 0.1;
  std::vector<double> frames;
  double t = 0.0;
  Schedule::Stop stop = Schedule::Stop::none;
  for (int n = 0; n < 100 && stop == Schedule::Stop::none; ++n) {
    const double dt = s.step(t, stable);
    REQUIRE(dt > 0.0);
    REQUIRE(dt <= stable);
    t += dt;
    if (s.output_due(t)) {
      CHECK(t == s.output_time());  // exactly: the last step is what remains
      frames.push_back(t);
      stop = s.frame_written(t, 1.0);
    }
  }
  CHECK(frames == std::vector<double>{0.25, 0.5, 0.6});
  CHECK(stop == Schedule::Stop::end_time);
  CHECK(std::string(to_string(stop)) == "end_time");
  CHECK(s.next_frame() == 4);
}

TEST_CASE("a sliver before an output time is split into two halves", "[schedule]") {
  Schedule s(settings(10.0, 1.0));
  const double stable = 0.4;
  CHECK(s.step(0.0, stable) == stable);          // two stable steps or more remain
  CHECK(s.step(0.2, stable) == stable);          // exactly two remain
  CHECK(s.step(0.4, stable) == 0.5 * (1.0 - 0.4));  // 0.6: one stable step would leave 0.2
  CHECK(s.step(0.7, stable) == 1.0 - 0.7);       // at most one stable step remains: all of it
  CHECK(s.step(0.6, stable) == 1.0 - 0.6);       // exactly one remains
  // Stepping from 0.4: two steps of 0.3, not 0.4 and a sliver of 0.2.
  double t = 0.4;
  const double first = s.step(t, stable);
  t += first;
  const double second = s.step(t, stable);
  CHECK(first == Approx(0.3));
  CHECK(second == Approx(0.3));
  CHECK(t + second == 1.0);
}

TEST_CASE("a collapsed step is recognised, NaN included", "[schedule]") {
  Schedule s(settings(2.0, 1.0));
  CHECK_FALSE(s.collapsed(1e-9));
  CHECK(s.collapsed(1e-15));
  CHECK(s.collapsed(0.0));
  CHECK(s.collapsed(std::numeric_limits<double>::quiet_NaN()));
  CHECK(std::isnan(s.step(0.0, std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("at rest: below rest_speed for rest_duration; a faster frame starts the count again", "[schedule]") {
  ScheduleSettings set = settings(10.0, 0.05);
  set.stop_at_rest = true, set.rest_speed = 0.01, set.rest_duration = 0.1;
  Schedule s(set);
  using Stop = Schedule::Stop;
  CHECK(s.frame_written(0.05, 0.005) == Stop::none);
  CHECK(s.rest_since() == 0.05);
  CHECK(s.frame_written(0.10, 0.005) == Stop::none);  // at rest for 0.05 s
  CHECK(s.frame_written(0.15, 0.02) == Stop::none);   // moving again: the count resets
  CHECK(s.rest_since() == -1.0);
  CHECK(s.frame_written(0.20, 0.005) == Stop::none);
  CHECK(s.rest_since() == 0.20);
  CHECK(s.frame_written(0.25, 0.005) == Stop::none);
  CHECK(s.frame_written(0.30, 0.005) == Stop::at_rest);  // 0.1 s since 0.20
  CHECK(std::string(to_string(Stop::at_rest)) == "at_rest");

  SECTION("not asked to stop at rest: never") {
    set.stop_at_rest = false;
    Schedule t(set);
    for (int n = 1; n < 50; ++n) CHECK(t.frame_written(0.05 * n, 0.0) == Stop::none);
  }
  SECTION("continued from a checkpoint: the count goes on") {
    Schedule t(set, 0.25, 6, 0.20);
    CHECK(t.output_time() == Approx(0.30));
    CHECK(t.frame_written(0.30, 0.005) == Stop::at_rest);
  }
}

TEST_CASE("simple shear never stops at rest", "[schedule]") {
  const std::string shear = std::string(GRANSPH_SOURCE_DIR) + "/cases/simple_shear.toml";
  const std::string collapse = std::string(GRANSPH_SOURCE_DIR) + "/cases/inclined_collapse.toml";
  CHECK_FALSE(schedule_settings(load_case(shear, {{"case.stop_at_rest", "true"}})).stop_at_rest);
  const ScheduleSettings c = schedule_settings(load_case(collapse));
  CHECK(c.stop_at_rest);
  CHECK(c.end_time == 3.0);
  CHECK(c.output_interval == 0.02);
}

TEST_CASE("a checkpoint every checkpoint_interval of simulated time", "[schedule]") {
  ScheduleSettings set = settings(0.5, 0.05);
  set.checkpoint_interval = 0.1;
  Schedule s(set);
  const double stable = 0.013;  // steps land on the output times (every 0.05), so on each multiple
  std::vector<double> due_at;
  double t = 0.0;
  while (t < 0.5 - 1e-12) {
    t += s.step(t, stable);
    if (s.output_due(t)) s.frame_written(t, 1.0);
    if (s.checkpoint_due(t)) {
      due_at.push_back(t);
      s.checkpoint_written(t);
    }
  }
  REQUIRE(due_at.size() == 5);
  for (std::size_t k = 0; k < due_at.size(); ++k) {
    CHECK(due_at[k] >= 0.1 * (k + 1) - 1e-12);  // the first step at or past each multiple
    CHECK(due_at[k] < 0.1 * (k + 1) + stable);
  }
  CHECK(s.next_checkpoint() == Approx(0.6));

  SECTION("continued from a checkpoint a rounding short of a multiple: the next multiple") {
    CHECK(Schedule(set, 0.2 - 1e-13).next_checkpoint() == Approx(0.3));
    CHECK(Schedule(set, 0.25).next_checkpoint() == Approx(0.3));
  }
  SECTION("checkpoint_interval 0: none") {
    set.checkpoint_interval = 0.0;
    const Schedule none(set);
    CHECK_FALSE(none.checkpoint_due(1e9));
  }
}

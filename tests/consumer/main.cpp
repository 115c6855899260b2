// Runs the paper's one-fault circle through the installed core: weighted_pinv must cancel the fault exactly, so
// the run with wheel 1 dead from 20 s tracks as the healthy one (the paper's claim, docs/model.md).
#include <cmath>
#include <cstdio>

#include "ftcsim/core/simulate.hpp"

int main() {
  ftcsim::Scenario s;
  ftcsim::Circle c;
  c.radius_m = 2.0;
  s.trajectory = c;
  s.initial_pose = ftcsim::Pose(2.1, -0.1, 0.1);
  s.simulation.duration_s = 30.0;
  const ftcsim::RunResult healthy = ftcsim::simulate(ftcsim::make_model(s));
  s.faults = {{0, 0.0, 20.0}};
  const ftcsim::RunResult faulty = ftcsim::simulate(ftcsim::make_model(s));
  const double a = healthy.metrics.rms(3), b = faulty.metrics.rms(3);
  std::printf("rms position error: healthy %.17g m, wheel 1 dead from 20 s %.17g m\n", a, b);
  return a > 0 && std::abs(a - b) <= 1e-12 * a ? 0 : 1;
}

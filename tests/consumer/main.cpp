// Runs the paper's one-fault circle through the installed core: weighted_pinv must cancel the fault exactly, so
// the run with wheel 1 dead from 20 s tracks as the healthy one (the paper's claim, docs/model.md); then a
// plug-in allocator written here, and the step-by-step Stepper.
#include <cmath>
#include <cstdio>

#include <Eigen/LU>

#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/core/stepper.hpp"

// A user's allocator, written in this project: eq. (11) by the normal equations of B Hhat's full-rank rows.
struct NormalEquations final : ftcsim::AllocatorPlugin {
  ftcsim::Vec4 allocate(const ftcsim::AllocatorCall& c) override {
    return c.BH.transpose() * (c.BH * c.BH.transpose()).inverse() * c.xi_c;
  }
};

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
  // The same run with the user's allocator plugged into the loop: the same law, so the same error to rounding.
  NormalEquations mine;
  const ftcsim::Model model = ftcsim::make_model(s);
  const double p = ftcsim::simulate(ftcsim::use_plugins(model, &mine)).metrics.rms(3);
  std::printf("with a plug-in allocator: %.17g m\n", p);
  // Step by step: wheels at rest for 10 steps leave the robot where it started.
  ftcsim::Stepper sim(model, 2);
  for (int k = 0; k < 10; ++k) sim.step(0, ftcsim::Vec4::Zero());
  const ftcsim::Observation o = sim.observe(0);
  const bool still = o.k == 10 && o.eta == model.eta0 && sim.observe(1).k == 0;
  return a > 0 && std::abs(a - b) <= 1e-12 * a && std::abs(p - b) <= 1e-9 * b && still ? 0 : 1;
}

// The plug-in allocator from C++ (core/plugin.hpp): the built-in through it, a law of its own, and the errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

Scenario limited_circle(Allocation method) {
  Scenario s;
  s.robot.configuration = 4;
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(10.0);
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.4;
  s.trajectory = c;
  s.initial_pose = Pose(2.1, -0.1, 0.1);
  s.faults = {{1, 0.0, 5.0}};
  s.controller.allocation = method;
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 20.0;
  return s;
}

struct Builtin final : AllocatorPlugin {
  std::int64_t calls{0};
  Vec4 allocate(const AllocatorCall& call) override {
    ++calls;
    return call.builtin();
  }
};

// eq. (11) written here: (B Hhat)^+ xi_c by the normal equations of the full-rank rows, no SVD.
struct NormalEquations final : AllocatorPlugin {
  Vec4 allocate(const AllocatorCall& call) override {
    const Mat34& BH = call.BH;
    return BH.transpose() * (BH * BH.transpose()).inverse() * call.xi_c;
  }
};

struct NaNAt final : AllocatorPlugin {
  std::int64_t k;
  explicit NaNAt(std::int64_t k_in) : k(k_in) {}
  Vec4 allocate(const AllocatorCall& call) override {
    return call.k == k ? Vec4(0, 0, std::numeric_limits<double>::quiet_NaN(), 0) : call.builtin();
  }
};

}  // namespace

TEST_CASE("plugin: the built-in through the plug-in path gives the built-in's results") {
  for (Allocation m : {Allocation::weighted_pinv, Allocation::wls, Allocation::direct, Allocation::cgi}) {
    const Model model = make_model(limited_circle(m));
    Builtin b;
    const RunResult want = simulate(model), got = simulate(use_plugins(model, &b));
    CHECK(b.calls == model.steps + 1);
    for (int c = 0; c < 5; ++c) {
      CHECK(std::abs(got.metrics.rms(c) - want.metrics.rms(c)) <= 1e-12 * want.metrics.rms(c));
      CHECK(std::abs(got.metrics.max_abs(c) - want.metrics.max_abs(c)) <= 1e-12 * want.metrics.max_abs(c));
    }
  }
}

TEST_CASE("plugin: weighted_pinv written as normal equations matches the built-in without limits") {
  Scenario s = limited_circle(Allocation::weighted_pinv);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(kUnlimited);
  const Model model = make_model(s);
  REQUIRE(model.stages.linear_map);  // the built-in runs the fast path, the plug-in the general loop
  NormalEquations ne;
  const Model plugged = use_plugins(model, &ne);
  CHECK_FALSE(plugged.stages.linear_map);
  const RunResult want = simulate(model), got = simulate(plugged);
  for (int c = 0; c < 5; ++c) CHECK(std::abs(got.metrics.rms(c) - want.metrics.rms(c)) <= 1e-9 * want.metrics.rms(c));
}

TEST_CASE("plugin: a non-finite wheel speed stops the run naming the stage, step and time") {
  const Model model = make_model(limited_circle(Allocation::wls));
  NaNAt bad(250);
  try {
    simulate(use_plugins(model, &bad));
    FAIL("no StageError");
  } catch (const StageError& e) {
    CHECK(e.stage() == "allocator");
    CHECK(e.k() == 250);
    CHECK(e.t_s() == Approx(2.5).epsilon(1e-15));
    CHECK(std::string(e.what()) ==
          "the allocator plug-in stopped the run at step 250 (t = 2.5 s): wheel 3 speed is nan (expected a finite "
          "number [rad/s])");
  }
}

TEST_CASE("plugin: RK4 with a continuous hold refuses a plug-in; a zero-order hold takes it") {
  Scenario s = limited_circle(Allocation::weighted_pinv);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(kUnlimited);
  s.simulation.integrator = Integrator::rk4;
  Builtin b;
  CHECK_THROWS_AS(use_plugins(make_model(s), &b), ScenarioError);
  s.controller.hold = Hold::zero_order;
  const Model model = make_model(s);
  const RunResult want = simulate(model), got = simulate(use_plugins(model, &b));
  for (int c = 0; c < 5; ++c) CHECK(std::abs(got.metrics.rms(c) - want.metrics.rms(c)) <= 1e-12 * want.metrics.rms(c));
}

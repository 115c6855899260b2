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

namespace {

// The circle of scenarios/examples/circle_one_fault_estimated.yaml, cut short: noisy encoders, health estimated.
Scenario estimated_circle() {
  Scenario s = limited_circle(Allocation::weighted_pinv);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(kUnlimited);
  s.controller.health = HealthMode::estimated;
  s.sensors.present = true;
  s.faults = {{1, 0.0, 4.0}};
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 10.0;
  s.simulation.seed = 3;
  return s;
}

struct BuiltinLaw final : ControllerPlugin {
  std::int64_t calls{0};
  Twist control(const ControllerCall& call) override {
    ++calls;
    return call.xi_c_builtin;
  }
};

// eq. (12) written here: xi_c = J(psi)^T (eta_d_dot + Kp (eta_d - eta)), the heading error wrapped.
struct Eq12 final : ControllerPlugin {
  Vec3 Kp;
  explicit Eq12(Vec3 kp) : Kp(std::move(kp)) {}
  Twist control(const ControllerCall& call) override {
    Vec3 e = call.eta_d - call.eta;
    e(2) = std::remainder(call.psi_c_rad - call.eta(2), 2.0 * kPi);
    const Vec3 v = call.eta_d_dot + Kp.cwiseProduct(e);
    const double c = std::cos(call.eta(2)), s = std::sin(call.eta(2));
    return Twist(c * v(0) + s * v(1), -s * v(0) + c * v(1), v(2));
  }
};

struct BuiltinDetector final : EstimatorPlugin {
  std::int64_t calls{0};
  Vec4 estimate(const EstimatorCall& call) override {
    ++calls;
    return call.Hhat_builtin;
  }
};

// Knows the truth: wheel 2 dead from the first step the fault acts on.
struct Oracle final : EstimatorPlugin {
  std::int64_t k_on;
  explicit Oracle(std::int64_t k) : k_on(k) {}
  Vec4 estimate(const EstimatorCall& call) override {
    return call.k >= k_on ? Vec4(1, 0, 1, 1) : Vec4(1, 1, 1, 1);
  }
};

struct Returns final : EstimatorPlugin {
  Vec4 value;
  explicit Returns(Vec4 v) : value(std::move(v)) {}
  Vec4 estimate(const EstimatorCall&) override { return value; }
};

}  // namespace

TEST_CASE("plugin: the built-in law and detector through their plug-ins give the built-in's results bit for bit") {
  const Model model = make_model(estimated_circle());
  REQUIRE(model.stages.estimator);
  Builtin alloc;  // the same general variant on both sides, so the same operations
  BuiltinLaw law;
  BuiltinDetector det;
  const RunResult want = simulate(use_plugins(model, &alloc));
  const RunResult got = simulate(use_plugins(model, Plugins{&alloc, &law, &det}));
  CHECK(law.calls == model.steps + 1);
  CHECK(det.calls == model.steps);  // after every step; the last sample has none
  for (int c = 0; c < 5; ++c) CHECK(got.metrics.rms(c) == want.metrics.rms(c));
  CHECK(got.Hhat_final == want.Hhat_final);
  CHECK(got.alarm_count == want.alarm_count);
  REQUIRE(got.fdi.detected.size() == 1);
  // The plug-in's alarms are its falls in known health; the built-in's Hhat falls when its alarm is confirmed.
  CHECK(got.fdi.detected[0] >= want.fdi.detected[0]);
  CHECK(got.fdi.detected[0] > 0);
}

TEST_CASE("plugin: eq. (12) written as a controller plug-in matches the built-in law") {
  const Model model = make_model(limited_circle(Allocation::weighted_pinv));
  Builtin alloc;
  Eq12 law(model.Kp);
  const RunResult want = simulate(use_plugins(model, &alloc));
  const RunResult got = simulate(use_plugins(model, Plugins{&alloc, &law, nullptr}));
  for (int c = 0; c < 5; ++c) CHECK(std::abs(got.metrics.rms(c) - want.metrics.rms(c)) <= 1e-9 * want.metrics.rms(c));
}

TEST_CASE("plugin: an estimator's falls in health are the detections; its errors stop the run") {
  const Model model = make_model(estimated_circle());
  REQUIRE(model.events.size() == 1);
  const std::int64_t k_on = model.events[0].k_on;
  Oracle oracle(k_on);
  const RunResult r = simulate(use_plugins(model, Plugins{nullptr, nullptr, &oracle}));
  REQUIRE(r.fdi.detected.size() == 1);
  CHECK(r.fdi.detected[0] == k_on + 1);  // returned after step k_on: the known health from sample k_on + 1
  CHECK(r.fdi.false_alarm_count == 0);
  CHECK(r.Hhat_final == Vec4(1, 0, 1, 1));

  Returns early(Vec4(1, 1, 0.5, 1));  // wheel 3 has no fault: a false alarm at sample 1
  const RunResult f = simulate(use_plugins(model, Plugins{nullptr, nullptr, &early}));
  CHECK(f.fdi.false_alarm_count == 1);
  CHECK(f.fdi.detected[0] == -1);

  Returns bad(Vec4(1, 1.5, 1, 1));
  CHECK_THROWS_WITH(simulate(use_plugins(model, Plugins{nullptr, nullptr, &bad})),
                    Catch::Contains("the estimator plug-in stopped the run at step 0") && Catch::Contains("wheel 2 health is 1.5"));

  Scenario true_health = estimated_circle();
  true_health.controller.health = HealthMode::true_health;
  BuiltinDetector det;
  try {
    use_plugins(make_model(true_health), Plugins{nullptr, nullptr, &det});
    FAIL("no error");
  } catch (const ScenarioError& e) {
    CHECK(e.field().id == FieldId::controller_health);
  }
}

TEST_CASE("plugin: a controller returning NaN stops the run naming the stage") {
  struct NaNLaw final : ControllerPlugin {
    Twist control(const ControllerCall& call) override {
      return call.k == 7 ? Twist(0, std::numeric_limits<double>::quiet_NaN(), 0) : call.xi_c_builtin;
    }
  } law;
  const Model model = make_model(limited_circle(Allocation::weighted_pinv));
  CHECK_THROWS_WITH(simulate(use_plugins(model, Plugins{nullptr, &law, nullptr})),
                    Catch::Contains("the controller plug-in stopped the run at step 7") && Catch::Contains("twist v [m/s] is nan"));
}

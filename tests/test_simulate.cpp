// Closed-loop invariants: exact Euler decay, integrator order, FTC symmetry, LOS.
#include <catch2/catch.hpp>
#include <vector>

#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

struct Recorder {
  static constexpr bool kWantsSamples = true;
  std::vector<Vec3> e, eta;
  std::vector<double> psi_c;
  void sample(const Sample& s) {
    e.push_back(s.e);
    eta.push_back(s.eta);
    psi_c.push_back(s.psi_c_rad);
  }
};

Scenario circle_base() {
  Scenario s;
  s.robot.configuration = 4;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Vec3(2.1, -0.1, 0.1);
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 65.0;
  return s;
}

}  // namespace

TEST_CASE("no fault with a set-point and Euler gives e_k = e0 (1 - kp dt)^k per component") {
  Scenario s;
  // Target at the origin, so the pose itself decays and rounding stays relative to e (not to |eta| ~ 1).
  s.trajectory = Setpoint{Vec3(0.0, 0.0, 0.0)};
  s.initial_pose = Vec3(-0.8, 0.8, -1.2);
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 5.0;
  for (int c = 1; c <= 5; ++c) {
    // Presets 1..4 with a scalar gain; then a diagonal gain over a shorter run, because unequal decay rates
    // let the 1e-16 rounding of B W = I leak from the slow component into the fast one.
    s.robot.configuration = std::min(c, 4);
    if (c == 5) {
      s.controller.gain = Vec3(2.0, 1.5, 3.0);
      s.controller.gain_is_scalar = false;
      s.simulation.duration_s = 2.5;
    }
    const Model p = make_model(s);
    Recorder rec;
    REQUIRE(simulate(p, rec).status == RunStatus::ok);
    REQUIRE(rec.e.size() == static_cast<std::size_t>(std::lround(s.simulation.duration_s / s.simulation.dt_s)) + 1);
    const Vec3 e0 = s.trajectory.index() == 0 ? Vec3(std::get<Setpoint>(s.trajectory).target - *s.initial_pose) : Vec3();
    for (std::size_t k = 0; k < rec.e.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        const double expected = e0(i) * std::pow(1.0 - s.controller.gain(i) * s.simulation.dt_s, static_cast<double>(k));
        CHECK(std::abs(rec.e[k](i) - expected) <= 1e-12 * std::abs(expected) + 1e-300);
      }
  }
}

TEST_CASE("RK4 converges with dt^4 and Euler with dt against a fine-step solution") {
  Scenario s = circle_base();
  s.controller.allocation = Allocation::pinv;  // non-trivial closed loop after the fault
  s.faults = {{0, 0.0, 1.0}};
  s.simulation.duration_s = 4.0;
  s.trajectory = [] {
    Circle c;
    c.radius_m = 1.0;
    c.speed_m_s = 0.5;
    c.heading = HeadingMode::tangent;
    return c;
  }();
  s.initial_pose = Vec3(1.2, -0.1, 1.2);
  auto final_pose = [&](Integrator in, double dt) {
    Scenario x = s;
    x.simulation.integrator = in;
    x.simulation.dt_s = dt;
    Recorder rec;
    simulate(make_model(x), rec);
    return rec.eta.back();
  };
  const Vec3 ref = final_pose(Integrator::rk4, 1e-4);
  const double rk_a = (final_pose(Integrator::rk4, 0.04) - ref).norm();
  const double rk_b = (final_pose(Integrator::rk4, 0.02) - ref).norm();
  const double eu_a = (final_pose(Integrator::euler, 0.02) - ref).norm();
  const double eu_b = (final_pose(Integrator::euler, 0.01) - ref).norm();
  INFO("rk4 ratio " << rk_a / rk_b << ", euler ratio " << eu_a / eu_b);
  CHECK(rk_a / rk_b == Approx(16.0).epsilon(0.15));
  CHECK(eu_a / eu_b == Approx(2.0).epsilon(0.1));
  CHECK(rk_b < eu_b);
}

TEST_CASE("weighted_pinv gives identical errors whichever wheel fails and pinv gives different larger ones") {
  Scenario s = circle_base();
  std::vector<ErrorStats> weighted, plain;
  for (int w = 0; w < 4; ++w) {
    s.faults = {{w, 0.0, 20.0}};
    s.controller.allocation = Allocation::weighted_pinv;
    weighted.push_back(simulate(make_model(s)).metrics);
    s.controller.allocation = Allocation::pinv;
    plain.push_back(simulate(make_model(s)).metrics);
  }
  for (int w = 1; w < 4; ++w)
    for (int c = 0; c < 4; ++c) {
      CHECK(std::abs(weighted[w].rms(c) - weighted[0].rms(c)) <= 1e-12 * weighted[0].rms(c));
      CHECK(std::abs(weighted[w].mean(c) - weighted[0].mean(c)) <= 1e-12 * std::abs(weighted[0].mean(c)) + 1e-15);
    }
  for (int w = 0; w < 4; ++w) {
    CHECK(plain[w].rms(3) > weighted[w].rms(3));
    CHECK(plain[w].steady_state(3) > 10 * weighted[w].steady_state(3));
  }
  bool pinv_differs = false;
  for (int w = 1; w < 4; ++w) pinv_differs = pinv_differs || std::abs(plain[w].rms(3) - plain[0].rms(3)) > 1e-6;
  CHECK(pinv_differs);
}

TEST_CASE("weighted_pinv before detection behaves like pinv and recovers after it") {
  Scenario s = circle_base();
  s.faults = {{1, 0.0, 20.0}};
  s.controller.detection_delay_s = 5.0;
  const Model p = make_model(s);
  REQUIRE(p.phases.size() == 3);
  CHECK(p.phases[1].k_begin == 20000);
  CHECK(p.phases[2].k_begin == 25000);
  CHECK(p.phases[1].lambda_known == Vec4::Ones());
  CHECK(p.phases[2].lambda_known(1) == 0.0);
  CHECK((p.phases[2].M - Mat3::Identity()).norm() < 1e-10);
  CHECK((p.phases[1].M - Mat3::Identity()).norm() > 0.1);
}

TEST_CASE("with two faults the LOS heading points at the set-point and a pair reaches it") {
  Scenario s;
  s.robot.configuration = 1;
  s.trajectory = Setpoint{Vec3(2.0, 1.0, 0.0)};
  s.initial_pose = Vec3(0, 0, 0);
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 60.0;
  constexpr double kReachTol_m = 1e-3;
  int reached = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      s.faults = {{i, 0.0, 0.0}, {j, 0.0, 0.0}};
      const Model p = make_model(s);
      REQUIRE(p.phases.size() == 1);
      CHECK(p.phases[0].allocation_rank == 2);
      CHECK(p.phases[0].line_of_sight);
      Recorder rec;
      const RunResult r = simulate(p, rec);
      CHECK(rec.psi_c[0] == Approx(std::atan2(1.0, 2.0)).margin(1e-15));
      // At every sample outside the hold distance, psi_c = atan2(y_d - y, x_d - x).
      for (std::size_t k = 0; k < rec.eta.size(); k += 97) {
        const double dx = 2.0 - rec.eta[k](0), dy = 1.0 - rec.eta[k](1);
        if (std::hypot(dx, dy) > limits::kLosHoldDistance_m) CHECK(rec.psi_c[k] == Approx(std::atan2(dy, dx)).margin(1e-12));
      }
      if (r.status == RunStatus::ok && r.metrics.final(3) < kReachTol_m) ++reached;
    }
  CHECK(reached >= 1);
}

TEST_CASE("guidance auto uses LOS only when weighted_pinv knows two wheels are dead") {
  Scenario s = circle_base();
  s.faults = {{0, 0.0, 10.0}, {2, 0.0, 10.0}};
  Model p = make_model(s);
  REQUIRE(p.phases.size() == 2);
  CHECK_FALSE(p.phases[0].line_of_sight);
  CHECK(p.phases[1].line_of_sight);
  s.controller.allocation = Allocation::pinv;
  p = make_model(s);
  CHECK_FALSE(p.phases[1].line_of_sight);
  s.controller.guidance = Guidance::line_of_sight;
  p = make_model(s);
  CHECK(p.phases[0].line_of_sight);
}

TEST_CASE("more than two dead wheels is refused") {
  Scenario s = circle_base();
  s.faults = {{0, 0.0, 1.0}, {1, 0.0, 2.0}, {2, 0.0, 3.0}};
  CHECK_THROWS_WITH(make_model(s), Catch::Contains("fewer than two working wheels"));
  s.faults[2].health = 0.5;  // three faults, one partial: still controllable
  CHECK_NOTHROW(make_model(s));
}

TEST_CASE("the heading error is wrapped to the half-open interval from -pi to pi") {
  CHECK(wrap_angle(kPi) == Approx(kPi));
  CHECK(wrap_angle(-kPi) == Approx(kPi));
  CHECK(wrap_angle(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(wrap_angle(-7.0) == Approx(-7.0 + 2 * kPi));
}

TEST_CASE("a diverging run stops with diverged at the failing step") {
  Scenario s;
  s.trajectory = Setpoint{Vec3(1, 0, 0)};
  s.initial_pose = Vec3(0, 0, 0);
  s.controller.gain = Vec3::Constant(1e6);  // kp dt = 1000: Euler blows up
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 10.0;
  const RunResult r = simulate(make_model(s));
  CHECK(r.status == RunStatus::diverged);
  CHECK(r.fail_step > 0);
  CHECK(r.fail_step < 10000);
}

TEST_CASE("a run whose state grows past 1e100 stops as diverged instead of reporting infinite statistics") {
  // Euler with Kp dt = 2.02: the error grows as 1.02^k and passes 1e100 m near k = 11,600 of 20,000, long
  // before the pose itself overflows; its square would overflow the RMS accumulators. Found by fuzzing.
  Scenario s;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Vec3(2.1, 0, 0);
  s.simulation.dt_s = 1.01;
  s.simulation.duration_s = 20200;
  const RunResult r = simulate(make_model(s));
  CHECK(r.status == RunStatus::diverged);
  CHECK(r.fail_step > 11000);
  CHECK(r.fail_step < 12500);
}

TEST_CASE("duration over dt may differ from an integer only by the rounding of the division") {
  Scenario s;
  s.trajectory = Setpoint{Vec3(1, 0, 0)};
  s.simulation.duration_s = 65.0;
  s.simulation.dt_s = 6.5e-6;  // 1e7 steps; the quotient is 1e7 + 2e-9 in floating point
  CHECK(make_model(s).steps == 10'000'000);
  s.simulation.duration_s = 1e8;
  s.simulation.dt_s = 1.01;  // 99,009,900.99 steps: a fraction of a step, refused (found by fuzzing)
  CHECK_THROWS_WITH(make_model(s), Catch::Contains("simulation.dt: duration / dt must be a whole number"));
}

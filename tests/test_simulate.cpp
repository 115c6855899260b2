// Closed-loop invariants: exact Euler decay, integrator order, FTC symmetry, LOS.
#include <catch2/catch.hpp>
#include <vector>

#include <Eigen/Geometry>

#include "ftcsim/core/error.hpp"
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
  s.initial_pose = Pose(2.1, -0.1, 0.1);
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 65.0;
  return s;
}

}  // namespace

TEST_CASE("no fault with a set-point and Euler gives e_k = e0 (1 - kp dt)^k per component") {
  Scenario s;
  // Target at the origin, so the pose itself decays and rounding stays relative to e (not to |eta| ~ 1).
  s.trajectory = Setpoint{Pose(0.0, 0.0, 0.0)};
  s.initial_pose = Pose(-0.8, 0.8, -1.2);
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
    const Model model = make_model(s);
    Recorder rec;
    REQUIRE(simulate(model, rec).status == RunStatus::ok);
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
  s.initial_pose = Pose(1.2, -0.1, 1.2);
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
  const Model model = make_model(s);
  REQUIRE(model.phases.size() == 3);
  CHECK(model.phases[1].k_begin == 20000);
  CHECK(model.phases[2].k_begin == 25000);
  CHECK(model.phases[1].Hhat == Vec4::Ones());
  CHECK(model.phases[2].Hhat(1) == 0.0);
  CHECK((model.phases[2].M - Mat3::Identity()).norm() < 1e-10);
  CHECK((model.phases[1].M - Mat3::Identity()).norm() > 0.1);
}

TEST_CASE("with two faults the LOS heading points at the set-point and a pair reaches it") {
  Scenario s;
  s.robot.configuration = 1;
  s.trajectory = Setpoint{Pose(2.0, 1.0, 0.0)};
  s.initial_pose = Pose(0, 0, 0);
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 60.0;
  constexpr double kReachTol_m = 1e-3;  // the LOS heading is held within kLosHoldDistance_m (1 mm)
  int reached = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      s.faults = {{i, 0.0, 0.0}, {j, 0.0, 0.0}};
      const Model model = make_model(s);
      // The two working wheels reach the twists xi with n . xi = 0, n = the cross product of their columns of B.
      // LOS drives the centre at the goal along body x. It gets there when a pure translation is reachable at some
      // heading (n_r = 0: the diagonal pairs), or when body x is (n_u = 0) and the point with no lateral velocity,
      // x = n_r / n_v, lies behind the centre, so that the centre leads it (the front pair); with that point ahead
      // (the rear pair) or forward motion tied to a turn (the side pairs) it does not.
      int active[2], a = 0;
      for (int w = 0; w < 4; ++w)
        if (w != i && w != j) active[a++] = w;
      Vec3 n = model.kin.B.col(active[0]).cross(model.kin.B.col(active[1]));
      n /= n.cwiseAbs().maxCoeff();
      const bool predicted = std::abs(n(2)) < 1e-12 || (std::abs(n(0)) < 1e-12 && n(2) / n(1) < 0);
      REQUIRE(model.phases.size() == 1);
      CHECK(model.phases[0].allocation_rank == 2);
      CHECK(model.phases[0].line_of_sight);
      Recorder rec;
      const RunResult r = simulate(model, rec);
      CHECK(rec.psi_c[0] == Approx(std::atan2(1.0, 2.0)).margin(1e-15));
      // At every sample outside the hold distance, psi_c = atan2(y_d - y, x_d - x).
      for (std::size_t k = 0; k < rec.eta.size(); k += 97) {
        const double dx = 2.0 - rec.eta[k](0), dy = 1.0 - rec.eta[k](1);
        if (std::hypot(dx, dy) > limits::kLosHoldDistance_m) CHECK(rec.psi_c[k] == Approx(std::atan2(dy, dx)).margin(1e-12));
      }
      const bool ok = r.status == RunStatus::ok && r.metrics.final(3) < kReachTol_m;
      CAPTURE(i, j, n.transpose(), r.metrics.final(3));
      CHECK(ok == predicted);
      reached += ok;
    }
  CHECK(reached == 3);  // both diagonals and the front pair
}

TEST_CASE("guidance auto uses LOS only when weighted_pinv knows two wheels are dead") {
  Scenario s = circle_base();
  s.faults = {{0, 0.0, 10.0}, {2, 0.0, 10.0}};
  Model model = make_model(s);
  REQUIRE(model.phases.size() == 2);
  CHECK_FALSE(model.phases[0].line_of_sight);
  CHECK(model.phases[1].line_of_sight);
  s.controller.allocation = Allocation::pinv;
  model = make_model(s);
  CHECK_FALSE(model.phases[1].line_of_sight);
  s.controller.guidance = Guidance::line_of_sight;
  model = make_model(s);
  CHECK(model.phases[0].line_of_sight);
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
  s.trajectory = Setpoint{Pose(1, 0, 0)};
  s.initial_pose = Pose(0, 0, 0);
  s.controller.gain = Vec3::Constant(1e6);  // kp dt = 1000: Euler blows up
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 10.0;
  const RunResult r = simulate(make_model(s));
  CHECK(r.status == RunStatus::diverged);
  CHECK(r.fail_step > 0);
  CHECK(r.fail_step < 10000);
}

TEST_CASE("a run whose error grows past 1e6 m stops as diverged instead of reporting absurd statistics") {
  // Euler with Kp dt = 2.02: the error grows as 1.02^k from e0 = 0.1 m, so it passes 1e6 m near
  // k = ln(1e7) / ln(1.02) = 814; the chord error of the 0.2-m steps on the 2-m circle shifts that by some dozens
  // of steps. The state would pass 1e100 m, where the squares overflow the RMS accumulators, only near
  // k = 11,600 (found by fuzzing, when that was the bound).
  Scenario s;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Pose(2.1, 0, 0);
  s.simulation.dt_s = 1.01;
  s.simulation.duration_s = 20200;
  const RunResult r = simulate(make_model(s));
  CHECK(r.status == RunStatus::diverged);
  CHECK(r.fail_step > 750);
  CHECK(r.fail_step < 880);
}

TEST_CASE("duration over dt may differ from an integer only by the rounding of the division") {
  Scenario s;
  s.trajectory = Setpoint{Pose(1, 0, 0)};
  s.simulation.duration_s = 65.0;
  s.simulation.dt_s = 6.5e-6;  // 1e7 steps; the quotient is 1e7 + 2e-9 in floating point
  CHECK(make_model(s).steps == 10'000'000);
  s.simulation.duration_s = 1e8;
  s.simulation.dt_s = 1.01;  // 99,009,900.99 steps: a fraction of a step, refused (found by fuzzing)
  try {
    make_model(s);
    FAIL("a fraction of a step was accepted");
  } catch (const ScenarioError& e) {
    CHECK(e.field() == Field(FieldId::simulation_dt));
    CHECK_THAT(e.problem(), Catch::Contains("duration / dt must be a whole number"));
  }
}

namespace {

struct WheelCheck {
  static constexpr bool kWantsSamples = true;
  const Model* model{nullptr};
  double worst_over{-1e300};     // max over samples and wheels of |omega_i| - omega_max_i [rad/s]
  double worst_direction{0.0};   // max |xi - (xi . xi_c / |xi_c|^2) xi_c| / |xi_c|
  std::int64_t saturated_samples{0};
  void sample(const Sample& s) {
    for (int w = 0; w < 4; ++w) worst_over = std::max(worst_over, std::abs(s.omega(w)) - model->actuators.max_speed_rad_s(w));
    const Vec3 xi = model->kin.B * s.omega;
    if (s.xi_c.norm() > 1e-9)
      worst_direction = std::max(worst_direction, (xi - xi.dot(s.xi_c) / s.xi_c.squaredNorm() * s.xi_c).norm() / s.xi_c.norm());
    saturated_samples += s.saturated != 0;
  }
};

Scenario limited(Allocation a, Desaturation d, double omega_max) {
  Scenario s = circle_base();
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(omega_max);
  s.controller.allocation = a;
  s.controller.desaturation = d;
  return s;
}

}  // namespace

TEST_CASE("with limits far above every command the sampled loop equals the fast path (Euler)") {
  for (Allocation a : {Allocation::pinv, Allocation::weighted_pinv, Allocation::cgi, Allocation::direct}) {
    Scenario s = limited(a, Desaturation::none, 1e9);
    s.faults = {{2, 0.0, 20.0}};
    const Model general = make_model(s);
    REQUIRE_FALSE(general.stages.linear_map);
    s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(kUnlimited);
    const Model fast = make_model(s);
    REQUIRE(fast.stages.linear_map);
    const RunResult g = simulate(general), f = simulate(fast);
    INFO(to_string(a));
    for (int c = 0; c < 4; ++c) {
      CHECK(g.metrics.rms(c) == Approx(f.metrics.rms(c)).epsilon(1e-9));
      CHECK(g.metrics.max_abs(c) == Approx(f.metrics.max_abs(c)).epsilon(1e-9));
    }
    CHECK((g.actuation.peak_commanded_rad_s - f.actuation.peak_commanded_rad_s).norm() <= 1e-9);
    CHECK(g.actuation.saturated_time_s.isZero());
  }
}

TEST_CASE("no delivered wheel speed exceeds its limit, for every method, limit and fault pattern") {
  const std::vector<std::vector<FaultSpec>> faults = {{}, {{0, 0.0, 20.0}}, {{1, 0.3, 10.0}}, {{0, 0.0, 20.0}, {2, 0.0, 20.0}}};
  const std::pair<Allocation, Desaturation> methods[] = {
      {Allocation::pinv, Desaturation::none},          {Allocation::pinv, Desaturation::scale},
      {Allocation::weighted_pinv, Desaturation::none}, {Allocation::weighted_pinv, Desaturation::scale},
      {Allocation::cgi, Desaturation::none},           {Allocation::wls, Desaturation::none},
      {Allocation::direct, Desaturation::none}};
  for (double lim : {20.0, 10.0, 4.0})
    for (const auto& [a, d] : methods)
      for (const auto& f : faults) {
        Scenario s = limited(a, d, lim);
        s.faults = f;
        s.simulation.duration_s = 30.0;
        const Model m = make_model(s);
        WheelCheck chk;
        chk.model = &m;
        const RunResult r = simulate(m, chk);
        INFO(to_string(a) << " " << to_string(d) << " limit " << lim << " faults " << f.size());
        REQUIRE(r.status == RunStatus::ok);
        CHECK(chk.worst_over <= 0.0);
        CHECK((r.actuation.peak_delivered_rad_s.array() <= lim).all());
        if (lim == 4.0) CHECK(chk.saturated_samples > 0);  // 4 rad/s is below what the start needs
      }
}

TEST_CASE("scale keeps the delivered twist parallel to xi_c in the closed loop, and the wheels within limits") {
  // One dead wheel that the controller knows at once: B H (B H)^+ = I, so xi = c xi_c exactly.
  Scenario s = limited(Allocation::weighted_pinv, Desaturation::scale, 6.0);
  s.faults = {{0, 0.0, 20.0}};
  const Model m = make_model(s);
  WheelCheck chk;
  chk.model = &m;
  const RunResult r = simulate(m, chk);
  CHECK(chk.worst_direction <= 1e-12);
  CHECK(chk.saturated_samples > 0);
  CHECK(chk.worst_over <= 0.0);
  CHECK(r.actuation.shortfall_max > 0.0);  // it did have to shorten the twist
  // Without scaling, the plant's clip bends the direction.
  Scenario n = s;
  n.controller.desaturation = Desaturation::none;
  const Model mn = make_model(n);
  WheelCheck chn;
  chn.model = &mn;
  simulate(mn, chn);
  CHECK(chn.worst_direction > 1e-3);
}

TEST_CASE("a lagging motor delays the response: larger transient error, the same steady state") {
  Scenario s = circle_base();
  s.simulation.duration_s = 30.0;
  const RunResult ideal = simulate(make_model(s));
  s.robot.motor_time_constant_s.value = Vec4::Constant(0.05);
  const RunResult lag = simulate(make_model(s));
  CHECK(lag.metrics.rms(3) > ideal.metrics.rms(3));
  CHECK(lag.metrics.steady_state(3) < 1e-3);
}

TEST_CASE("the error factor per step is 1 - Kp dt under Euler and R(-Kp dt) under RK4, stable up to 2 and 2.785") {
  // Classical RK4 applied to e' = -Kp e multiplies e by the degree-4 Taylor polynomial of exp(-x), x = Kp dt.
  auto rk4_factor = [](double x) { return 1 - x + x * x / 2 - x * x * x / 6 + x * x * x * x / 24; };
  // Its real stability bound, the root of R(-x) = 1 beyond 0, found here by bisection: 2.78529...
  double lo = 2.0, hi = 3.0;
  for (int i = 0; i < 60; ++i) (rk4_factor(0.5 * (lo + hi)) < 1 ? lo : hi) = 0.5 * (lo + hi);
  CHECK(lo == Approx(limits::kRk4UnstableKpDt).margin(5e-4));
  struct Case {
    Integrator in;
    double x;  // Kp dt
    bool stable;
  };
  for (const Case c : {Case{Integrator::euler, 1.9, true}, Case{Integrator::euler, 2.1, false},
                       Case{Integrator::rk4, 2.7, true}, Case{Integrator::rk4, 2.9, false}}) {
    Scenario s;
    s.trajectory = Setpoint{Pose(0.0, 0.0, 0.0)};
    s.initial_pose = Pose(-0.3, 0.2, 0.1);
    s.simulation.integrator = c.in;
    s.simulation.dt_s = 0.01;
    s.simulation.duration_s = 0.3;  // 30 steps
    s.controller.gain = Vec3::Constant(c.x / s.simulation.dt_s);
    const Model model = make_model(s);
    Recorder rec;
    REQUIRE(simulate(model, rec).status == RunStatus::ok);
    const double f = c.in == Integrator::euler ? 1 - c.x : rk4_factor(c.x);
    CHECK((std::abs(f) < 1) == c.stable);
    const double expected = 0.2 * std::pow(std::abs(f), 30.0);  // |e_y| after 30 steps
    CHECK(std::abs(rec.e.back()(1)) == Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("a run whose position error passes 1e6 m stops as diverged at that sample") {
  Scenario s;
  s.trajectory = Setpoint{Pose(0.0, 0.0, 0.0)};
  s.initial_pose = Pose(0.0, 0.1, 0.0);
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 10.0;
  s.controller.gain = Vec3::Constant(1000.0);  // Kp dt = 10: |e| grows 9x per step under Euler
  const Model model = make_model(s);
  Recorder rec;
  const RunResult r = simulate(model, rec);
  CHECK(r.status == RunStatus::diverged);
  // 0.1 * 9^k passes 1e6 first at k = 8 (0.1 * 9^7 = 4.8e5, 0.1 * 9^8 = 4.3e6).
  CHECK(r.fail_step == 8);
  CHECK(r.fail_time_s == Approx(0.08));
  CHECK(std::abs(rec.e.back()(1)) == Approx(0.1 * std::pow(9.0, 7)).epsilon(1e-9));
}

namespace {
Scenario rk4_circle_one_fault(double dt_s) {
  Scenario s = circle_base();
  s.faults = {{2, 0.0, 20.0}};
  s.simulation.integrator = Integrator::rk4;
  s.simulation.dt_s = dt_s;
  s.simulation.duration_s = 30.0;
  return s;
}
}  // namespace

TEST_CASE("the default hold is continuous on the linear map and zero-order elsewhere") {
  Scenario s = rk4_circle_one_fault(0.01);
  CHECK(make_model(s).stages.hold == Hold::continuous);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(1e9);
  CHECK(make_model(s).stages.hold == Hold::zero_order);
}

TEST_CASE("under Euler both holds integrate the same: the results are bit-identical") {
  Scenario s = rk4_circle_one_fault(0.01);
  s.simulation.integrator = Integrator::euler;
  s.controller.hold = Hold::continuous;
  const RunResult a = simulate(make_model(s));
  s.controller.hold = Hold::zero_order;
  const RunResult b = simulate(make_model(s));
  CHECK(a.metrics.rms == b.metrics.rms);
  CHECK(a.metrics.final == b.metrics.final);
  CHECK(a.actuation.peak_commanded_rad_s == b.actuation.peak_commanded_rad_s);
}

TEST_CASE("with RK4 and the same zero-order hold, limits far above every command change nothing but rounding") {
  // The O(dt) move an unreached limit used to cause came from switching the hold silently; declared, it is gone.
  Scenario s = rk4_circle_one_fault(0.01);
  s.controller.hold = Hold::zero_order;
  const Model linear = make_model(s);
  REQUIRE(linear.stages.linear_map);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(1e9);
  const Model sampled = make_model(s);
  REQUIRE_FALSE(sampled.stages.linear_map);
  const RunResult a = simulate(linear), b = simulate(sampled);
  for (int c = 0; c < 4; ++c) {
    CHECK(b.metrics.rms(c) == Approx(a.metrics.rms(c)).epsilon(1e-10));
    CHECK(b.metrics.max_abs(c) == Approx(a.metrics.max_abs(c)).epsilon(1e-10));
  }
}

TEST_CASE("RK4: the zero-order hold departs from the continuous law by O(dt)") {
  // Holding a continuous law over a step is a first-order approximation of it: halving dt halves the gap.
  auto gap = [](double dt_s) {
    Scenario s = rk4_circle_one_fault(dt_s);
    s.controller.hold = Hold::continuous;
    const RunResult c = simulate(make_model(s));
    s.controller.hold = Hold::zero_order;
    const RunResult z = simulate(make_model(s));
    return std::abs(c.metrics.rms(3) - z.metrics.rms(3));
  };
  const double g1 = gap(0.02), g2 = gap(0.01), g3 = gap(0.005);
  INFO("gaps " << g1 << " " << g2 << " " << g3);
  CHECK(g1 > 0);
  CHECK(g1 / g2 == Approx(2.0).epsilon(0.15));
  CHECK(g2 / g3 == Approx(2.0).epsilon(0.15));
}

TEST_CASE("continuous is refused where a stage keeps state between samples, naming controller.hold") {
  auto refused = [](Scenario s) {
    s.controller.hold = Hold::continuous;
    try {
      make_model(s);
    } catch (const ScenarioError& e) {
      return e.field().id == FieldId::controller_hold;
    }
    return false;
  };
  Scenario limits = rk4_circle_one_fault(0.01);
  limits.robot.motor_time_constant_s.value = Vec4::Constant(0.05);
  CHECK(refused(limits));
  Scenario sensors = rk4_circle_one_fault(0.01);
  sensors.sensors.present = true;
  CHECK(refused(sensors));
  Scenario ramp = rk4_circle_one_fault(0.01);
  ramp.faults[0].kind = FaultKind::ramp;
  ramp.faults[0].duration_s = 2.0;
  CHECK(refused(ramp));
  Scenario two = rk4_circle_one_fault(0.01);
  two.faults.push_back({0, 0.0, 20.0});
  two.controller.guidance = Guidance::unicycle;
  CHECK(refused(two));
  Scenario ok = rk4_circle_one_fault(0.01);
  ok.controller.hold = Hold::continuous;
  CHECK_NOTHROW(make_model(ok));
}

TEST_CASE("a known health seen before is never rebuilt: an intermittent fault reuses its two reconfigurations") {
  Scenario s = circle_base();
  s.simulation.duration_s = 20.0;
  FaultSpec f{1, 0.0, 2.0};
  f.kind = FaultKind::intermittent;
  f.period_s = 1.0;
  f.duty = 0.5;
  s.faults = {f};
  const Model m = make_model(s);
  REQUIRE(m.stages.health_per_sample);
  const RunResult r = simulate(m);
  // On at 2.0, 3.0, ..., 20.0 s (the last sample) and off at 2.5, ..., 19.5 s: 37 changes of Hhat, and both
  // healths are precomputed phases.
  CHECK(r.fdi.reconfigurations == 37);
  CHECK(r.reconfiguration_builds == 0);
}

TEST_CASE("a ramp builds one reconfiguration per distinct known health, and each once") {
  Scenario s = circle_base();
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 10.0;
  FaultSpec f{1, 0.0, 2.0};
  f.kind = FaultKind::ramp;
  f.duration_s = 1.0;
  s.faults = {f};
  const RunResult r = simulate(make_model(s));
  // Samples 2.01 .. 2.99 s lie strictly inside the ramp (99 healths); 2.0 s (health 1) and 3.0 s (health 0)
  // are the precomputed phases.
  CHECK(r.fdi.reconfigurations == 100);
  CHECK(r.reconfiguration_builds == 99);
}

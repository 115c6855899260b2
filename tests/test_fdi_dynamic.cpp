// Detection on the dynamic plant (docs/fdi.md, "On the dynamic plant"): the torque residual on the motor currents,
// the lock test's traction bound, a removed wheel switched off, and the sensors' validation.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

// scenarios/dynamic/circle_estimated.yaml: the Table 1 circle on the dynamic plant, wheels 2 % larger than the
// controller's model, 4096-tick encoders, motor currents with sigma 0.01 N m, health estimated, column_removal.
Scenario circle_estimated(std::uint64_t seed, double duration_s) {
  Scenario s;
  s.robot.wheel_radius_m = 0.05;
  s.robot.half_length_m = 0.25;
  s.robot.half_width_m = 0.10;
  s.robot.configuration = 4;
  s.controller.allocation = Allocation::column_removal;
  s.controller.gain = Vec3::Constant(2.0);
  s.controller.health = HealthMode::estimated;
  Circle c;
  c.radius_m = 13.0 / (2.0 * kPi);
  c.speed_m_s = 0.2;
  c.heading = HeadingMode::fixed;
  s.trajectory = c;
  PlantSpec p;
  p.type = PlantType::dynamic;
  p.yaw_inertia_kgm2 = 0.36;
  p.wheel_radius_m = 0.051;
  s.plant = p;
  s.sensors.present = true;
  s.sensors.encoder_ticks_per_rev = 4096;
  s.sensors.current_noise_Nm = 0.01;
  s.sensors.current_given = true;
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = duration_s;
  s.simulation.seed = seed;
  return s;
}

FaultSpec fault(int wheel, FaultKind kind, double health = 0.0) {
  FaultSpec f;
  f.wheel = wheel;
  f.kind = kind;
  f.health = health;
  f.onset_s = 20.0;
  return f;
}

struct MotorRecorder {
  static constexpr bool kWantsSamples = true;
  std::vector<double> t_s;
  std::vector<Vec4> tau_motor, slip, tau_meas;
  void sample(const Sample& s) {
    if (!s.dyn_step || std::isnan(s.dyn_step->tau_start(0))) return;
    t_s.push_back(s.t_s);
    tau_motor.push_back(s.dyn_step->tau_motor_mean);
    slip.push_back(s.dyn_step->slip);
    if (s.tau_meas) tau_meas.push_back(*s.tau_meas);
  }
};

}  // namespace

TEST_CASE("dynamic plant, health estimated: no alarm in healthy 60-s runs with quantised encoders and a radius mismatch") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Scenario s = circle_estimated(seed, 60.0);
    const Model m = make_model(s);
    NullObserver none;
    const RunResult r = simulate(m, none);
    REQUIRE(r.status == RunStatus::ok);
    INFO("seed " << seed);
    CHECK(r.alarm_count == 0);
    CHECK(r.Hhat_final == Vec4::Ones());
  }
}

TEST_CASE("dynamic plant: a free-rolling or locked wheel is detected, isolated and removed within 0.3 s") {
  for (int w = 0; w < kWheels; ++w)
    for (FaultKind kind : {FaultKind::free_rolling, FaultKind::locked}) {
      Scenario s = circle_estimated(7, 21.5);
      s.faults.push_back(fault(w, kind));
      const Model m = make_model(s);
      NullObserver none;
      const RunResult r = simulate(m, none);
      REQUIRE(r.status == RunStatus::ok);
      INFO("wheel " << w << ", " << to_string(kind));
      REQUIRE(r.fdi.detected.size() == 1);
      REQUIRE(r.fdi.detected[0] >= 0);
      const double delay_s = static_cast<double>(r.fdi.detected[0] - m.events[0].k_on) * m.dt_s;
      CHECK(delay_s > 0.0);
      CHECK(delay_s <= 0.3);
      CHECK(r.fdi.false_alarm_count == 0);
      Vec4 expected = Vec4::Ones();
      expected(w) = 0.0;
      CHECK(r.Hhat_final == expected);
    }
}

TEST_CASE("dynamic plant: a weak motor's torque health is estimated from its current, and the allocator keeps it") {
  // The drive delivers lambda of the torque the PI loop asks for, so the current is lambda x the request: the RLS on
  // y = lambda m is unbiased. A weak wheel still reaches its speed where its torque suffices, so the allocator is
  // told 1 (docs/dynamics.md: told lambda, the wheels fight).
  for (double lambda : {0.3, 0.6}) {
    Scenario s = circle_estimated(3, 21.5);
    s.faults.push_back(fault(1, FaultKind::step, lambda));
    const Model m = make_model(s);
    NullObserver none;
    const RunResult r = simulate(m, none);
    REQUIRE(r.status == RunStatus::ok);
    INFO("lambda " << lambda);
    REQUIRE(r.fdi.detected[0] >= 0);
    CHECK(r.fdi.false_alarm_count == 0);
    CHECK(r.fdi.estimate_at_check[0] == Approx(lambda).margin(0.02));
    CHECK(r.Hhat_final == Vec4::Ones());
  }
}

TEST_CASE("the lock test never fires on a healthy wheel that spins out: the floor's torque is at most a cos(gamma) mu N") {
  // A slippery floor (mu 0.1) and a start from rest 0.3 m behind a line driven at 0.5 m/s: the velocity loops ask for
  // far more torque than the contact carries, so the wheels slide at the traction limit. The lock test's unexplained
  // torque is then the contact torque, which cannot exceed its bound; with the margin no alarm is possible.
  Scenario s = circle_estimated(5, 6.0);
  Line line;
  line.velocity_m_s = Vec2(0.5, 0.0);
  s.trajectory = line;
  s.initial_pose = Pose(-0.3, 0.0, 0.0);
  s.plant->friction = 0.1;
  const Model m = make_model(s);
  MotorRecorder rec;
  const RunResult r = simulate(m, rec);
  REQUIRE(r.status == RunStatus::ok);
  // The test means something only if the wheels did slide hard.
  CHECK(r.dynamics.slipping_time_s.maxCoeff() > 0.1);
  CHECK(r.alarm_count == 0);
}

TEST_CASE("a wheel column_removal removes is switched off: no current, no torque, it rolls free") {
  // Told 0 for a weak motor: without the switch the motor would hold its zero command against the floor and brake.
  Scenario s = circle_estimated(1, 22.0);
  s.controller.health = HealthMode::true_health;
  FaultSpec f = fault(1, FaultKind::step, 0.3);
  f.known_health = 0.0;
  s.faults.push_back(f);
  const Model m = make_model(s);
  MotorRecorder rec;
  const RunResult r = simulate(m, rec);
  REQUIRE(r.status == RunStatus::ok);
  double before = 0.0, after = 0.0;
  for (std::size_t k = 0; k < rec.t_s.size(); ++k) {
    if (rec.t_s[k] < 19.9) before = std::max(before, std::abs(rec.tau_motor[k](1)));
    if (rec.t_s[k] >= 20.0) after = std::max(after, std::abs(rec.tau_motor[k](1)));
  }
  CHECK(before > 0.01);
  CHECK(after == 0.0);
  CHECK(r.dynamics.torque_limited_time_s(1) == 0.0);
}

TEST_CASE("the motor-current sensor is validated at its keys") {
  SECTION("with the kinematic plant it is refused at sensors.current") {
    Scenario s = circle_estimated(1, 1.0);
    s.plant.reset();
    s.controller.health = HealthMode::true_health;
    try {
      (void)make_model(s);
      FAIL("no error");
    } catch (const ScenarioError& e) {
      CHECK(e.field().id == FieldId::sensors_current);
    }
  }
  SECTION("estimated health needs its noise > 0") {
    Scenario s = circle_estimated(1, 1.0);
    s.sensors.current_noise_Nm = 0.0;
    try {
      (void)make_model(s);
      FAIL("no error");
    } catch (const ScenarioError& e) {
      CHECK(e.field().id == FieldId::sensors_current_noise);
    }
  }
  SECTION("a negative noise is refused") {
    Scenario s = circle_estimated(1, 1.0);
    s.sensors.current_noise_Nm = -0.01;
    CHECK_THROWS_AS(make_model(s), ScenarioError);
  }
  SECTION("absent, the dynamic plant's sensors measure the currents with the default noise") {
    Scenario s = circle_estimated(1, 1.0);
    s.sensors.current_noise_Nm.reset();
    s.sensors.current_given = false;
    const Model m = make_model(s);
    CHECK(m.stages.current_sensor);
    CHECK(m.current_sigma_Nm == limits::kDefaultCurrentNoise_Nm);
  }
}

TEST_CASE("the current sensors measure the motor torque plus white noise of sigma_tau, one stream per wheel") {
  // 20,000 samples: the mean error is within 4 sigma / sqrt(n) of 0 and the standard deviation within 3 % of sigma
  // (its relative standard error is 1 / sqrt(2 n) = 0.5 %); neighbouring wheels' errors are uncorrelated.
  Scenario s = circle_estimated(11, 20.0);
  s.controller.health = HealthMode::true_health;
  s.sensors.current_noise_Nm = 0.02;
  const Model m = make_model(s);
  MotorRecorder rec;
  REQUIRE(simulate(m, rec).status == RunStatus::ok);
  REQUIRE(rec.tau_meas.size() == rec.tau_motor.size());
  const auto n = static_cast<double>(rec.tau_meas.size());
  Vec4 sum = Vec4::Zero(), sq = Vec4::Zero();
  double cross = 0.0;
  for (std::size_t k = 0; k < rec.tau_meas.size(); ++k) {
    const Vec4 e = rec.tau_meas[k] - rec.tau_motor[k];
    sum += e;
    sq += e.cwiseAbs2();
    cross += e(0) * e(1);
  }
  for (int w = 0; w < kWheels; ++w) {
    CHECK(std::abs(sum(w) / n) < 4.0 * 0.02 / std::sqrt(n));
    CHECK(std::sqrt(sq(w) / n) == Approx(0.02).epsilon(0.03));
  }
  CHECK(std::abs(cross / n) / (0.02 * 0.02) < 4.0 / std::sqrt(n));
}

// Active fault tolerance: the random streams, the sensors, the fault profiles, and the CUSUM + RLS detector.
// Expected values come from the algorithms' definitions (an independent Python implementation of splitmix64,
// xoshiro256** and Box-Muller for the pinned numbers), from CUSUM arithmetic, or from least squares.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "ftcsim/core/fdi.hpp"
#include "ftcsim/core/random.hpp"
#include "ftcsim/core/sensors.hpp"
#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

FaultSpec fault(int wheel, double health, double onset, FaultKind kind = FaultKind::step) {
  FaultSpec f;
  f.wheel = wheel;
  f.health = health;
  f.onset_s = onset;
  f.kind = kind;
  return f;
}

// The circle of scenarios/examples/circle_one_fault_estimated.yaml, cut to `duration`.
Scenario circle(double duration) {
  Scenario s;
  s.robot.configuration = 4;
  s.controller.allocation = Allocation::weighted_pinv;
  s.controller.gain = Vec3::Constant(2.0);
  s.controller.health = HealthMode::estimated;
  s.sensors.present = true;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Pose(2.1, -0.1, 0.1);
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = duration;
  s.simulation.seed = 0;
  return s;
}

struct Trace {
  static constexpr bool kWantsSamples = true;
  std::vector<Vec4> lambda_hat, known, omega_meas, omega, qdot, cusum;
  void sample(const Sample& s) {
    known.push_back(s.Hhat);
    qdot.push_back(s.qdot);
    if (s.fdi) cusum.push_back(Vec4(s.fdi->cusum(0), s.fdi->cusum(1), s.fdi->cusum(2), s.fdi->cusum(3)));
    omega.push_back(s.omega);
    if (s.omega_meas) omega_meas.push_back(*s.omega_meas);
    if (s.fdi) {
      Vec4 l;
      for (int w = 0; w < 4; ++w) l(w) = s.fdi->wheel[static_cast<std::size_t>(w)].lambda_hat;
      lambda_hat.push_back(l);
    }
  }
};

}  // namespace

TEST_CASE("xoshiro256** seeded through splitmix64 gives the pinned first values") {
  Rng r(1, kStreamEncoder0);
  CHECK(r.next() == 0xb3f2af6d0fc710c5ull);
  CHECK(r.next() == 0x853b559647364ceaull);
  CHECK(r.next() == 0x92f89756082a4514ull);
  Rng p(1, kStreamPose);
  CHECK(p.normal() == Approx(1.6594552171277503).epsilon(1e-15));
  CHECK(p.normal() == Approx(-1.723561012366042).epsilon(1e-15));
}

TEST_CASE("the normal sampler has mean 0 and variance 1, and streams of one seed are uncorrelated") {
  constexpr int n = 1'000'000;
  Rng a(42, 0), b(42, 1);
  double sum = 0, sumsq = 0, cross = 0, fourth = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal(), y = b.normal();
    sum += x;
    sumsq += x * x;
    fourth += x * x * x * x;
    cross += x * y;
  }
  const double mean = sum / n, var = sumsq / n - mean * mean;
  // Standard errors: 1/sqrt(n) for the mean and the cross moment, sqrt(2/n) for the variance; 5 of them.
  CHECK(std::abs(mean) < 5.0 / std::sqrt(n));
  CHECK(std::abs(var - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(cross / n) < 5.0 / std::sqrt(n));
  CHECK(fourth / n == Approx(3.0).margin(5.0 * std::sqrt(96.0 / n)));  // Gaussian kurtosis, var(x^4) = 96
  double u = 0;
  for (int i = 0; i < n; ++i) u += a.uniform();
  CHECK(std::abs(u / n - 0.5) < 5.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST_CASE("encoders count ticks over each step and the residual sigma includes the quantisation") {
  SensorSpec s;
  s.present = true;
  s.encoder_noise_rad_s = 0.0;
  s.encoder_ticks_per_rev = 1000;  // tick = 2 pi / 1000 rad
  EncoderState e;
  const double dt = 0.01, tick = 2 * kPi / 1000;
  const Vec4 omega(1.0, -1.0, 0.0, 10.0);
  double total3 = 0;
  for (int k = 0; k < 100; ++k) total3 += measure_wheels(s, dt, omega, e)(3) * dt;
  // Counting never loses ticks: after 1 s the measured angle is the counted one, within one tick.
  CHECK(std::abs(total3 - 10.0) <= tick);
  CHECK(encoder_sigma(s, dt) == Approx(tick / dt / std::sqrt(6.0)));
  s.encoder_noise_rad_s = 0.05;
  CHECK(encoder_sigma(s, dt) == Approx(std::sqrt(0.05 * 0.05 + std::pow(tick / dt, 2) / 6.0)));
}

TEST_CASE("CUSUM alarms at the sample its arithmetic predicts, and the estimate restarts at the change point") {
  FdiParams prm;  // kappa 2, h 7
  FdiState st;
  const Mat34 B = make_kinematics(Geometry{0.05, 0.3, 0.2, {kPi / 4, -kPi / 4, kPi / 4, -kPi / 4}}).B;
  // Wheel 0 delivers 0.4 m with sigma 1: r = (1 - 0.4) m = 0.6 m. At m = 5 the statistic grows by 3 - 2 = 1 per
  // sample and passes 7 at the 8th.
  const Vec4 m(5.0, 5.0, 5.0, 5.0);
  int alarm_k = -1;
  for (int k = 0; k < 20 && alarm_k < 0; ++k) {
    const Vec4 y(0.4 * 5.0, 5.0, 5.0, 5.0);
    if (fdi_update(prm, FdiChannel::speed, 1.0, prm.min_excitation_rad_s, 0.001, B, m, y, 0xFu, k + 1, st) != 0) alarm_k = k + 1;
  }
  CHECK(alarm_k == 8);
  CHECK(st.wheel[0].alarmed);
  CHECK_FALSE(st.wheel[1].alarmed);  // isolation: only the faulty wheel's statistic moved
  CHECK(st.wheel[0].lambda_hat == Approx(0.4).epsilon(1e-12));  // noise-free least squares since the change point
  // sigma sqrt(P) = 1 / sqrt(8 * 25) = 0.07 is not yet confident (< 0.025): Hhat waits, then follows.
  CHECK(st.Hhat(0) == 1.0);
  for (int k = 8; k < 400; ++k) fdi_update(prm, FdiChannel::speed, 1.0, prm.min_excitation_rad_s, 0.001, B, m, Vec4(2.0, 5.0, 5.0, 5.0), 0xFu, k + 1, st);
  CHECK(st.Hhat(0) == Approx(0.4).epsilon(1e-9));
  CHECK(st.alarm_count == 1);
}

TEST_CASE("the detector refuses an estimate that would leave fewer than two working wheels") {
  FdiParams prm;
  FdiState st;
  st.Hhat = st.known = Vec4(0.0, 0.0, 1.0, 1.0);  // on the speed channel the residual assumes Hhat
  const Mat34 B = make_kinematics(Geometry{0.05, 0.3, 0.2, {kPi / 4, -kPi / 4, kPi / 4, -kPi / 4}}).B;
  for (int k = 0; k < 50; ++k) fdi_update(prm, FdiChannel::speed, 0.05, prm.min_excitation_rad_s, 0.001, B, Vec4::Constant(5.0), Vec4(0, 0, 0, 5.0), 0xFu, k + 1, st);
  CHECK(st.wheel[2].alarmed);
  CHECK(st.Hhat(2) == 1.0);
  // Wheel 2 stops (y = 0 at m = 5 rad/s, sigma 0.05): r = 100 sigmas, so the CUSUM passes h = 7 at every sample;
  // the least squares since the change point give lambda_hat = 0 with sigma sqrt(P) = 0.05 / 5 = 0.01 < 0.025, so
  // each alarm is confident at once, and each Hhat = (0, 0, 0, 1) is refused: one alarm and one refusal a sample.
  CHECK(st.alarm_count == 50);
  CHECK(st.rejected_updates == 50);
}

TEST_CASE("a seeded run repeats exactly, and another seed changes only the noise") {
  Scenario s = circle(22.0);
  s.faults = {fault(1, 0.3, 20.0)};
  s.simulation.seed = 11;
  s.sensors.encoder_ticks_per_rev = 0;  // ideal encoders: the measurement error is the noise alone
  const Model model = make_model(s);
  REQUIRE(model.stages.health_per_sample);
  REQUIRE_FALSE(model.stages.linear_map);
  Trace a, b, c;
  const RunResult ra = simulate(model, a), rb = simulate(model, b);
  CHECK(ra.metrics.rms == rb.metrics.rms);
  CHECK(a.omega_meas == b.omega_meas);
  s.simulation.seed = 12;
  const RunResult rc = simulate(make_model(s), c);
  CHECK(a.omega_meas != c.omega_meas);
  // Measurement noise has the configured sigma: the measured minus delivered speeds over 2 s of wheel 3.
  double ss = 0;
  for (std::size_t k = 0; k < 2000; ++k) ss += std::pow(a.omega_meas[k](3) - a.omega[k](3), 2);
  CHECK(std::sqrt(ss / 2000) == Approx(0.05).epsilon(5 * std::sqrt(0.5 / 2000)));
  CHECK(rc.fdi.detected[0] > 0);
}

TEST_CASE("estimated health detects and isolates step faults on every wheel, with no false alarm") {
  // 20 seeds x 4 wheels x {0, 0.3, 0.7}: the shipped sweep (scripts/fdi.sh) runs 100 seeds of the same.
  int within_fast = 0, total = 0, false_alarms = 0, estimate_ok = 0;
  for (int w = 0; w < 4; ++w)
    for (double lam : {0.0, 0.3, 0.7})
      for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        Scenario s = circle(21.5);
        s.faults = {fault(w, lam, 20.0)};
        s.simulation.seed = seed;
        const Model model = make_model(s);
        const RunResult r = simulate(model);
        ++total;
        false_alarms += static_cast<int>(r.fdi.false_alarm_count);
        const double delay = static_cast<double>(r.fdi.detected[0] - model.events[0].k_on) * model.dt_s;
        within_fast += r.fdi.detected[0] > 0 && delay <= 0.1;
        estimate_ok += std::abs(r.fdi.estimate_at_check[0] - r.fdi.lambda_at_check[0]) <= 0.02;
        CHECK(r.fdi.onset_speed_rad_s[0] >= 1.0);  // the promise is for a turning wheel
      }
  CHECK(within_fast == total);
  CHECK(estimate_ok == total);
  CHECK(false_alarms == 0);
}

TEST_CASE("no false alarm in healthy 60-s runs") {
  int alarms = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Scenario s = circle(60.0);
    s.simulation.seed = seed;
    alarms += static_cast<int>(simulate(make_model(s)).alarm_count);
  }
  CHECK(alarms == 0);
}

TEST_CASE("fault profiles: several events per wheel, ramp, intermittent and stuck follow their definitions") {
  Scenario s = circle(10.0);
  s.controller.health = HealthMode::true_health;
  FaultSpec ramp = fault(1, 0.5, 2.0, FaultKind::ramp);
  ramp.duration_s = 2.0;
  FaultSpec inter = fault(2, 0.2, 1.0, FaultKind::intermittent);
  inter.period_s = 1.0;
  inter.duty = 0.25;
  FaultSpec stuck = fault(3, 0.0, 5.0, FaultKind::stuck);
  stuck.stuck_speed_rad_s = 2.0;
  s.faults = {ramp, fault(1, 0.0, 6.0), inter, stuck};
  const Model model = make_model(s);
  CHECK(wheel_health(model, 1, 1999, false).lambda == 1.0);
  CHECK(wheel_health(model, 1, 3000, false).lambda == Approx(0.75));  // halfway along 1 -> 0.5
  CHECK(wheel_health(model, 1, 4500, false).lambda == 0.5);
  CHECK(wheel_health(model, 1, 6000, false).lambda == 0.0);             // the second event
  CHECK(wheel_health(model, 2, 1000, false).lambda == 0.2);             // on for the first quarter of each second
  CHECK(wheel_health(model, 2, 1249, false).lambda == 0.2);
  CHECK(wheel_health(model, 2, 1250, false).lambda == 1.0);
  CHECK(wheel_health(model, 2, 3100, false).lambda == 0.2);
  const WheelHealth h = wheel_health(model, 3, 5000, false);
  CHECK(h.stuck);
  CHECK(h.stuck_speed_rad_s == 2.0);
  Trace t;
  simulate(model, t);
  CHECK(t.omega[5500](3) == 2.0);     // delivers its stuck speed
  CHECK(t.known[5500](3) == 0.0);     // and health true knows it as failed
  CHECK(t.known[3000](1) == Approx(0.75));
}

TEST_CASE("health delayed takes each event's own delay, and the old detection_delay is its alias") {
  Scenario s = circle(10.0);
  s.sensors.present = false;
  s.controller.health.reset();  // not given: a detection delay means health delayed
  s.controller.detection_delay_s = 0.5;
  FaultSpec f = fault(0, 0.0, 2.0);
  FaultSpec g = fault(1, 0.5, 3.0);
  g.detection_delay_s = 1.0;
  s.faults = {f};
  const Model old = make_model(s);
  CHECK(old.health_mode == HealthMode::delayed);
  s.controller.health = HealthMode::delayed;
  s.faults = {f, g};
  const Model model = make_model(s);
  REQUIRE(model.stages.linear_map);  // steps only: the precomputed phases, no health stage
  std::vector<std::pair<double, Vec4>> known;
  for (const auto& ph : model.phases) known.emplace_back(ph.t_begin_s, ph.Hhat);
  REQUIRE(known.size() == 5);  // 0, 2 (true), 2.5 (known), 3 (true), 4 (known)
  CHECK(known[2].first == Approx(2.5));
  CHECK(known[2].second(0) == 0.0);
  CHECK(known[4].first == Approx(4.0));
  CHECK(known[4].second(1) == 0.5);
}

TEST_CASE("onset and health drawn from the seed: in range, the same for a seed, different between seeds") {
  Scenario s = circle(30.0);
  s.controller.health = HealthMode::true_health;
  s.sensors.present = false;
  FaultSpec f = fault(2, 0.0, 0.0);
  f.onset_uniform_s = Vec2(15.0, 25.0);
  f.health_uniform = Vec2(0.2, 0.6);
  s.faults = {f};
  std::vector<double> onsets;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    s.simulation.seed = seed;
    const Model model = make_model(s);
    const FaultSpec& e = model.events[0].spec;
    CHECK(e.onset_s >= 15.0);
    CHECK(e.onset_s <= 25.0);
    CHECK(e.health >= 0.2);
    CHECK(e.health <= 0.6);
    // The rule of docs/fdi.md: stream 5 + event, the first uniform for the onset, the second for the health.
    Rng r(seed, kStreamFault0 + 0);
    const double u1 = r.uniform(), u2 = r.uniform();
    CHECK(e.onset_s == 15.0 + (25.0 - 15.0) * u1);  // a + (b - a) u, as docs/fdi.md writes it
    CHECK(e.health == 0.2 + (0.6 - 0.2) * u2);
    onsets.push_back(e.onset_s);
  }
  double mean = 0;
  for (double o : onsets) mean += o / static_cast<double>(onsets.size());
  CHECK(std::abs(mean - 20.0) < 5.0 * 10.0 / std::sqrt(12.0 * 200.0));  // uniform: sd (b - a) / sqrt(12)
  s.simulation.seed = 9;
  CHECK(make_model(s).events[0].spec.onset_s == make_model(s).events[0].spec.onset_s);
}

TEST_CASE("the residual goes through the motor model: a lagged, rate-limited robot raises no false alarm") {
  Scenario s = circle(30.0);
  s.robot.motor_time_constant_s.value = Vec4::Constant(0.05);
  s.robot.max_wheel_acceleration_rad_s2.value = Vec4::Constant(100.0);
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(10.0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    s.simulation.seed = seed;
    s.faults = {};
    CHECK(simulate(make_model(s)).alarm_count == 0);
    s.faults = {fault(0, 0.3, 20.0)};
    const Model model = make_model(s);
    const RunResult r = simulate(model);
    CHECK(r.fdi.false_alarm_count == 0);
    REQUIRE(r.fdi.detected[0] > 0);
    CHECK(static_cast<double>(r.fdi.detected[0] - model.events[0].k_on) * model.dt_s <= 0.1);
    CHECK(std::abs(r.fdi.estimate_at_check[0] - 0.3) <= 0.02);
  }
}

TEST_CASE("a stuck wheel is detected and isolated like any other fault") {
  Scenario s = circle(22.0);
  FaultSpec f = fault(1, 0.0, 20.0, FaultKind::stuck);
  f.stuck_speed_rad_s = 1.0;
  s.faults = {f};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    s.simulation.seed = seed;
    const Model model = make_model(s);
    const RunResult r = simulate(model);
    CHECK(r.fdi.false_alarm_count == 0);
    REQUIRE(r.fdi.detected[0] > 0);
    CHECK(static_cast<double>(r.fdi.detected[0] - model.events[0].k_on) * model.dt_s <= 0.1);
  }
}

TEST_CASE("known_health: the controller is told the given health from the known onset, whatever the fault") {
  Scenario s = circle(10.0);
  s.sensors.present = false;
  s.controller.health = HealthMode::true_health;
  FaultSpec f = fault(1, 0.3, 2.0);
  const auto rms = [](const Scenario& sc) {
    const Model m = make_model(sc);
    NullObserver none;
    const RunResult r = simulate(m, none);
    REQUIRE(r.status == RunStatus::ok);
    return r.metrics.rms;
  };
  // Told 1, weighted_pinv allocates as if healthy: the fault-unaware pinv's run.
  f.known_health = 1.0;
  s.faults = {f};
  const Model told_one = make_model(s);
  CHECK(told_one.phases.back().Hhat == Vec4::Ones());
  const ErrorVec weighted_told_one = rms(s);
  Scenario p = s;
  p.controller.allocation = Allocation::pinv;
  p.faults[0].known_health.reset();
  const ErrorVec plain = rms(p);
  CHECK((weighted_told_one - plain).cwiseAbs().maxCoeff() <= 1e-12 * plain.cwiseAbs().maxCoeff());
  // Told 0 of a weak wheel: its column is removed from Hhat while it still turns at 30 %.
  s.faults[0].known_health = 0.0;
  const Model told_zero = make_model(s);
  CHECK(told_zero.phases.back().Hhat(1) == 0.0);
  CHECK(told_zero.phases.back().lambda(1) == 0.3);
  CHECK(told_zero.phases.back().alloc.A.row(1).cwiseAbs().maxCoeff() == 0.0);
  // Not with the estimator, which decides the health; in [0, 1]; pinv ignores it (a warning).
  const auto refused = [](const Scenario& sc, const std::string& fragment) {
    try {
      make_model(sc);
      FAIL("accepted");
    } catch (const ScenarioError& e) {
      CHECK(e.field().id == FieldId::fault_known_health);
      CHECK_THAT(e.problem() + " " + e.expected(), Catch::Matchers::Contains(fragment));
    }
  };
  Scenario est = circle(10.0);
  est.faults = {f};
  est.faults[0].known_health = 0.0;
  refused(est, "estimator");
  s.faults[0].known_health = 1.5;
  refused(s, "0 <= health <= 1");
  s.faults[0].known_health = 0.0;
  s.controller.allocation = Allocation::pinv;
  const Model warned = make_model(s);
  REQUIRE(warned.warnings.size() == 1);
  CHECK(warned.warnings[0].field.id == FieldId::fault_known_health);
}

TEST_CASE("the speed residual's window: its default, its sigma, and the detector it feeds replayed from the samples") {
  SensorSpec enc;
  enc.present = true;
  enc.encoder_noise_rad_s = 0.05;
  // One count 2 pi / 2048 = 3.07e-3 rad is at most 0.3 rad/s over 10.23 ms: 11 steps of 1 ms.
  CHECK(default_fdi_window_s(enc, 0.001) == Approx(0.011).epsilon(1e-15));
  enc.encoder_ticks_per_rev = 4096;  // 5.11 ms: 6 steps
  CHECK(default_fdi_window_s(enc, 0.001) == Approx(0.006).epsilon(1e-15));
  enc.encoder_ticks_per_rev = 65536;  // 0.32 ms: one step
  CHECK(default_fdi_window_s(enc, 0.001) == 0.001);
  enc.encoder_ticks_per_rev = 0;
  CHECK(default_fdi_window_s(enc, 0.001) == 0.001);
  enc.encoder_ticks_per_rev = 2048;
  const double q11 = 2 * kPi / 2048 / 0.011;  // one count over the window [rad/s]
  CHECK(encoder_sigma(enc, 0.001, 11) == Approx(std::sqrt(0.05 * 0.05 / 11 + q11 * q11 / 6)).epsilon(1e-14));

  // The run's detector against fdi_update driven here from the recorded commands and encoder speeds, with the
  // window's means formed here: the same alarm sample and the same final estimates.
  for (double ticks : {0.0, 2048.0}) {
    INFO("ticks " << ticks);
    Scenario s = circle(21.5);
    s.sensors.encoder_ticks_per_rev = ticks;
    s.faults = {fault(2, 0.3, 20.0)};
    s.simulation.seed = 5;
    const Model model = make_model(s);
    REQUIRE(model.fdi_window_steps == (ticks > 0 ? 11 : 1));
    Trace tr;
    const RunResult r = simulate(model, tr);
    REQUIRE(r.fdi.detected[0] > 0);
    FdiParams prm = model.fdi;
    prm.forgetting = std::pow(prm.forgetting, model.fdi_window_steps);
    const double sigma = encoder_sigma(model.sensors, model.dt_s, model.fdi_window_steps);
    FdiState st;
    std::int64_t alarm_k = -1;
    Vec4 sm = Vec4::Zero(), sy = Vec4::Zero();
    int n = 0;
    for (std::size_t k = 0; k + 1 < tr.qdot.size(); ++k) {  // ideal actuators: the motor speed m is qdot
      sm += tr.qdot[k];
      sy += tr.omega_meas[k];
      if (++n < model.fdi_window_steps) continue;
      const unsigned raised = fdi_update(prm, FdiChannel::speed, sigma, prm.min_excitation_rad_s, model.dt_s, model.kin.B,
                                         Vec4(sm / n), Vec4(sy / n), 0xFu, static_cast<std::int64_t>(k) + 1, st);
      if (raised && alarm_k < 0) alarm_k = static_cast<std::int64_t>(k) + 1;
      sm.setZero();
      sy.setZero();
      n = 0;
    }
    CHECK(alarm_k == r.fdi.detected[0]);
    for (int w = 0; w < 4; ++w) CHECK(st.wheel[static_cast<std::size_t>(w)].lambda_hat == r.lambda_hat(w));
  }
}

TEST_CASE("counted speeds: without noise a healthy wheel's CUSUM stays below sqrt(6) - kappa, window or not") {
  // Over any run of windows the residuals sum to (angle - counted angle) at its ends over (W dt sigma_W): less than
  // one count, which is sqrt(6) sigma_W with no noise; the drift takes kappa per window.
  for (double window_s : {0.001, 0.011}) {
    INFO("window " << window_s);
    Scenario s = circle(60.0);
    s.sensors.encoder_noise_rad_s = 0.0;
    s.sensors.encoder_ticks_per_rev = 2048;
    FdiParams prm;
    prm.window_s = window_s;
    s.controller.fdi = prm;
    Trace tr;
    const RunResult r = simulate(make_model(s), tr);
    double peak = 0;
    for (const Vec4& g : tr.cusum) peak = std::max(peak, g.maxCoeff());
    CHECK(peak <= std::sqrt(6.0) - limits::kFdiDefaultDrift + 1e-9);
    CHECK(r.alarm_count == 0);
  }
}

TEST_CASE("with 2048 counts a slow wheel's complete fault is seen through the window and missed without it") {
  // At 20 s rear_right turns at 1.97 rad/s: per sample (sigma 1.25 rad/s) the shift is 1.57 sigma, below the drift
  // of 2; over 11-ms windows (sigma 0.115 rad/s) it is 17 sigma.
  Scenario s = circle(21.5);
  s.faults = {fault(2, 0.0, 20.0)};
  s.simulation.seed = 2;
  const Model windowed = make_model(s);
  REQUIRE(windowed.fdi_window_steps == 11);
  const RunResult a = simulate(windowed);
  REQUIRE(a.fdi.detected[0] > 0);
  CHECK(static_cast<double>(a.fdi.detected[0] - windowed.events[0].k_on) * windowed.dt_s <= 0.1);
  FdiParams per_sample;
  per_sample.window_s = 0.001;
  s.controller.fdi = per_sample;
  const Model m1 = make_model(s);
  const RunResult b = simulate(m1);
  CHECK((b.fdi.detected[0] < 0 || static_cast<double>(b.fdi.detected[0] - m1.events[0].k_on) * m1.dt_s > 0.1));
}

// The step-by-step interface (core/stepper.hpp): a lane driven with a run's own commands retraces that run, lanes
// of a batch are the single lanes, and lanes that diverge or end at other times are left as they are.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/core/stepper.hpp"

using namespace ftcsim;

namespace {

Scenario circle() {
  Scenario s;
  s.robot.configuration = 4;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.4;
  s.trajectory = c;
  s.initial_pose = Pose(2.1, -0.1, 0.1);
  s.faults = {{1, 0.0, 2.0}};
  s.controller.allocation = Allocation::weighted_pinv;
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 6.0;
  return s;
}

Scenario limited() {
  Scenario s = circle();
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(10.0);
  s.robot.motor_time_constant_s.value = Vec4::Constant(0.05);
  return s;
}

// Noisy encoders and pose, the health estimated: every random stream is drawn.
Scenario noisy() {
  Scenario s = circle();
  s.faults = {{1, 0.0, 1.0}};
  s.controller.health = HealthMode::estimated;
  s.sensors.present = true;
  s.sensors.pose_noise_m = 0.002;
  s.sensors.pose_noise_rad = 0.002;
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 3.0;
  s.simulation.seed = 7;
  return s;
}

Scenario dynamic() {
  Scenario s = circle();
  PlantSpec p;
  p.type = PlantType::dynamic;
  p.yaw_inertia_kgm2 = 0.36;
  p.wheel_radius_m = 0.051;
  s.plant = p;
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 2.0;
  return s;
}

// The built-in allocator's commands, recorded.
struct Record final : AllocatorPlugin {
  std::vector<Vec4> qdot;
  Vec4 allocate(const AllocatorCall& call) override {
    qdot.push_back(call.builtin());
    return qdot.back();
  }
};

struct Trace {
  static constexpr bool kWantsSamples = true;
  std::vector<Pose> eta, eta_meas, eta_d;
  std::vector<Vec4> H, Hhat, omega, omega_meas;
  void sample(const Sample& s) {
    eta.push_back(s.eta);
    eta_meas.push_back(s.eta_meas ? *s.eta_meas : s.eta);
    eta_d.push_back(s.eta_d);
    H.push_back(s.lambda);
    Hhat.push_back(s.Hhat);
    omega.push_back(s.omega);
    omega_meas.push_back(s.omega_meas ? *s.omega_meas : s.omega);
  }
};

// simulate(model, trace) for these circles on the general loop: the one instantiation this file needs (the
// dispatch over every trajectory and variant would compile the loop a dozen times).
RunResult traced(const Model& model, Trace& trace) {
  REQUIRE(!model.stages.linear_map);
  REQUIRE(model.integrator == Integrator::euler);
  return detail::run<Circle, Integrator::euler, Variant<false, Hold::zero_order>>(model, std::get<Circle>(model.trajectory),
                                                                                   trace);
}

Vec4 probe_command(std::int64_t k, std::size_t lane) {
  const double t = 0.01 * static_cast<double>(k) + static_cast<double>(lane);
  return {6.0 * std::sin(t), 5.0 * std::cos(t), 4.0, -3.0 * std::sin(2.0 * t)};
}

void check_same(const Observation& a, const Observation& b) {
  CHECK(a.k == b.k);
  CHECK(a.eta == b.eta);
  CHECK(a.eta_meas == b.eta_meas);
  CHECK(a.eta_d == b.eta_d);
  CHECK(a.H == b.H);
  CHECK(a.Hhat == b.Hhat);
  CHECK(a.omega == b.omega);
  CHECK(a.omega_meas == b.omega_meas);
  CHECK(a.done == b.done);
  CHECK(a.status == b.status);
}

}  // namespace

TEST_CASE("stepper: a lane driven with a run's own commands retraces the run bit for bit") {
  for (const Scenario& s : {limited(), noisy(), dynamic()}) {
    const Model model = make_model(s);
    Record rec;
    Trace trace;
    const RunResult want = traced(use_plugins(model, &rec), trace);
    REQUIRE(want.status == RunStatus::ok);
    REQUIRE(rec.qdot.size() == static_cast<std::size_t>(model.steps + 1));

    Stepper sim(model, 1);
    for (std::int64_t k = 0; k <= model.steps; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const Observation o = sim.observe(0);
      REQUIRE(o.k == k);
      REQUIRE(o.done == (k == model.steps));
      CHECK(o.t_s == static_cast<double>(k) * model.dt_s);
      CHECK(o.eta == trace.eta[i]);
      if (k < model.steps) CHECK(o.eta_meas == trace.eta_meas[i]);  // the sensor's draw, seen before the step
      CHECK(o.eta_d == trace.eta_d[i]);
      CHECK(o.H == trace.H[i]);
      CHECK(o.Hhat == trace.Hhat[i]);
      if (k > 0) {
        CHECK(o.omega == trace.omega[i - 1]);
        CHECK(o.omega_meas == trace.omega_meas[i - 1]);
      }
      if (k < model.steps) sim.step(0, rec.qdot[i]);
    }
    // The final sample held the last command; the run's allocator gave one more, so only the actuation differs.
    const RunResult got = sim.result(0);
    CHECK(got.samples == want.samples);
    for (int c = 0; c < 5; ++c) {
      CHECK(got.metrics.rms(c) == want.metrics.rms(c));
      CHECK(got.metrics.max_abs(c) == want.metrics.max_abs(c));
    }
    CHECK(got.alarm_count == want.alarm_count);
    CHECK(got.lambda_hat == want.lambda_hat);
  }
}

TEST_CASE("stepper: every lane of a batch is the single lane with its seed") {
  const Model model = make_model(noisy());
  const std::vector<std::uint64_t> seeds{7, 1, 2, 12345};
  Stepper batch(model, seeds.size());
  std::vector<std::unique_ptr<Stepper>> single;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    batch.reset(i, seeds[i]);
    single.push_back(std::make_unique<Stepper>(model, 1));
    single.back()->reset(0, seeds[i]);
  }
  std::vector<double> q(4 * seeds.size());
  const std::size_t n = seeds.size();
  std::vector<std::int64_t> ks(n);
  std::vector<double> t(n), eta(3 * n), eta_meas(3 * n), eta_d(3 * n), H(4 * n), Hhat(4 * n), omega(4 * n), omega_meas(4 * n);
  const auto done = std::make_unique<bool[]>(n), diverged = std::make_unique<bool[]>(n);
  const ObservationArrays out{ks.data(),   t.data(),     eta.data(),        eta_meas.data(), eta_d.data(),   H.data(),
                              Hhat.data(), omega.data(), omega_meas.data(), done.get(),      diverged.get()};
  for (std::int64_t k = 0; k < model.steps; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec4 c = probe_command(k, i);
      for (int w = 0; w < 4; ++w) q[4 * i + w] = c(w);
      single[i]->step(0, c);
    }
    batch.step(q.data(), k % 97 == 0 ? &out : nullptr);
    if (k % 97 == 0)
      for (std::size_t i = 0; i < n; ++i) {
        const Observation o = single[i]->observe(0);
        check_same(batch.observe(i), o);
        // The arrays written in the step's pass hold the same numbers.
        CHECK(ks[i] == o.k);
        CHECK(t[i] == o.t_s);
        for (int j = 0; j < 3; ++j) {
          CHECK(eta[3 * i + j] == o.eta(j));
          CHECK(eta_meas[3 * i + j] == o.eta_meas(j));
          CHECK(eta_d[3 * i + j] == o.eta_d(j));
        }
        for (int j = 0; j < 4; ++j) {
          CHECK(H[4 * i + j] == o.H(j));
          CHECK(Hhat[4 * i + j] == o.Hhat(j));
          CHECK(omega[4 * i + j] == o.omega(j));
          CHECK(omega_meas[4 * i + j] == o.omega_meas(j));
        }
        CHECK(done[i] == o.done);
        CHECK_FALSE(diverged[i]);
      }
  }
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    check_same(batch.observe(i), single[i]->observe(0));
    CHECK(batch.done(i));
    CHECK(batch.result(i).metrics.rms(4) == single[i]->result(0).metrics.rms(4));
  }
  // The seeds matter: the encoders of lanes 1 and 2 measured differently.
  CHECK(batch.observe(1).omega_meas != batch.observe(2).omega_meas);
}

TEST_CASE("stepper: a lane that diverges or ends later leaves the others as they are") {
  const Model model = make_model(limited());
  const std::int64_t n = model.steps;
  Stepper batch(model, 3), alone(model, 1);
  std::vector<double> q(12);
  Observation diverged_at;
  for (std::int64_t k = 0; k < n + 50; ++k) {
    if (k == 50) batch.reset(2, model.seed);  // lane 2 starts again: it ends 50 steps after the others
    for (std::size_t i = 0; i < 3; ++i) {
      const Vec4 c = i == 1 && k >= 20 ? Vec4::Constant(1e12) : probe_command(k, 0);
      for (int w = 0; w < 4; ++w) q[4 * i + w] = c(w);
    }
    batch.step(q.data());
    if (k >= 50) alone.step(0, probe_command(k, 0));
    const Observation d = batch.observe(1);
    if (d.done && diverged_at.k == 0) diverged_at = d;
    if (d.done) check_same(d, diverged_at);  // masked: never stepped again
    if (k == n - 1) CHECK(batch.done(0));
    if (k < n + 49) CHECK_FALSE(batch.done(2));
  }
  // The motors' lag and limit make 1e12 rad/s a bounded speed: the lane diverges only if its error grows past
  // the bound. Either way it stopped, and lane 2 is the lane run alone.
  CHECK(batch.done(1));
  CHECK(batch.done(2));
  check_same(batch.observe(2), alone.observe(0));
  CHECK(batch.result(2).metrics.rms(4) == alone.result(0).metrics.rms(4));
  CHECK(batch.observe(0).k == n);
}

TEST_CASE("stepper: diverged lanes are reported and masked") {
  Scenario s = circle();  // no limits: a huge command moves the robot that far
  const Model model = make_model(s);
  Stepper batch(model, 2);
  std::vector<double> q(8, 0.0);
  for (int w = 0; w < 4; ++w) q[4 + w] = w < 2 ? 3e8 : -3e8;
  batch.step(q.data());
  const Observation o1 = batch.observe(1);
  const double per_step_m = std::hypot(o1.eta(0) - model.eta0(0), o1.eta(1) - model.eta0(1));
  REQUIRE(per_step_m > 1e5);
  // A constant twist: the error passes kDivergedError_m (1e6 m) at the first k with k per_step_m beyond it (the
  // reference's few metres aside).
  const auto expected_fail = static_cast<std::int64_t>(std::floor(1e6 / per_step_m)) + 1;
  for (int i = 0; i < 20 && !batch.done(1); ++i) batch.step(q.data());
  const Observation d = batch.observe(1);
  CHECK(d.done);
  CHECK(d.status == RunStatus::diverged);
  CHECK(batch.result(1).status == RunStatus::diverged);
  CHECK(batch.result(1).fail_step == expected_fail);
  const std::int64_t k0 = batch.observe(0).k;
  batch.step(q.data());
  check_same(batch.observe(1), d);
  CHECK(batch.observe(0).k == k0 + 1);
  CHECK_FALSE(batch.done(0));
}

TEST_CASE("stepper: a non-finite command moves no lane; a seed is refused where the faults were drawn from another") {
  const Model model = make_model(circle());
  Stepper batch(model, 2);
  std::vector<double> q(8, 1.0);
  q[6] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(batch.step(q.data()), Catch::Contains("lane 1, wheel 3") && Catch::Contains("finite"));
  CHECK(batch.observe(0).k == 0);
  CHECK(batch.observe(1).k == 0);
  CHECK_THROWS_AS(batch.step(5, Vec4::Zero()), std::out_of_range);

  Scenario drawn = circle();
  drawn.faults[0].onset_uniform_s = Vec2(1.0, 2.0);
  drawn.simulation.seed = 3;
  Stepper d(make_model(drawn), 1);
  CHECK_NOTHROW(d.reset(0, 3));
  CHECK_THROWS_AS(d.reset(0, 4), ScenarioError);
}

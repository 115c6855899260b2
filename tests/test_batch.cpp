// Batched simulation (core/batch.hpp): every lane against simulate() on random parameter sets, with lanes that
// diverge, switch phase and end at different samples; a case alone, in any batch and under either instruction
// set; the kernel's sin and cos against libm.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "ftcsim/core/batch.hpp"

using namespace ftcsim;

namespace {

// The distance in units in the last place between two doubles of the same sign (0 when equal).
double ulps(double a, double b) {
  if (a == b) return 0;
  if (std::signbit(a) != std::signbit(b)) return std::abs(a - b) / std::numeric_limits<double>::denorm_min();
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, 8);
  std::memcpy(&ib, &b, 8);
  return static_cast<double>(ia > ib ? ia - ib : ib - ia);
}

std::vector<BatchIsa> isas() {
  std::vector<BatchIsa> v{BatchIsa::portable};
  if (resolve_batch_isa(BatchIsa::automatic) == BatchIsa::avx2) v.push_back(BatchIsa::avx2);
  return v;
}

// A random case of the fast path on one circle and step: geometry, allocation, gains, start, duration and up to
// two step faults. divergent: a gain beyond the Euler bound Kp dt < 2, so the error grows each step.
Scenario random_case(std::mt19937_64& g, bool divergent) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s;
  s.robot.configuration = 1 + static_cast<int>(g() % 4);
  s.robot.half_length_m = 0.15 + 0.2 * u(g);
  s.robot.half_width_m = 0.08 + 0.15 * u(g);
  s.controller.allocation = g() % 2 ? Allocation::weighted_pinv : Allocation::pinv;
  s.controller.gain = Vec3(0.5 + 4 * u(g), 0.5 + 4 * u(g), 0.5 + 4 * u(g));
  if (divergent) s.controller.gain(g() % 2) = 230.0 + 20 * u(g);  // x or y: |1 - Kp dt| ~ 1.4 at dt = 0.01
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.4;
  s.trajectory = c;
  // Heading errors up to 2 rad: the pose error's libm branch (beyond kPoseSeriesBelow_rad) is taken.
  s.initial_pose = Pose(2.0 + 0.4 * (u(g) - 0.5), 0.4 * (u(g) - 0.5), 4.0 * (u(g) - 0.5));
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 3.0 + 0.01 * static_cast<double>(g() % 300);  // ends at different samples
  // A divergent case has no fault: with one, B H A can leave the unstable loop bounded and chaotic, where a
  // difference of one ulp grows to any size, in any two implementations.
  const int n_faults = divergent ? 0 : static_cast<int>(g() % 3);
  for (int f = 0; f < n_faults; ++f) {
    FaultSpec fs;
    fs.wheel = (f == 0 ? 0 : 2) + static_cast<int>(g() % 2);  // two different wheels
    fs.health = g() % 3 == 0 ? 0.0 : u(g);
    fs.onset_s = 0.01 * static_cast<double>(g() % 280);  // phases switch at different samples
    s.faults.push_back(fs);
  }
  return s;
}

void check_equal(const RunResult& a, const RunResult& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.fail_step == b.fail_step);
  CHECK(a.fail_time_s == b.fail_time_s);
  CHECK(a.samples == b.samples);
  const ErrorStats &x = a.metrics, &y = b.metrics;
  CHECK(x.rms == y.rms);
  CHECK(x.mean == y.mean);
  CHECK(x.max_abs == y.max_abs);
  CHECK(x.final == y.final);
  CHECK(x.steady_state == y.steady_state);
  CHECK(a.actuation.peak_commanded_rad_s == b.actuation.peak_commanded_rad_s);
  CHECK(a.actuation.peak_delivered_rad_s == b.actuation.peak_delivered_rad_s);
  CHECK(a.actuation.shortfall_rms == b.actuation.shortfall_rms);
  CHECK(a.actuation.shortfall_max == b.actuation.shortfall_max);
  CHECK(a.actuation.shortfall_rms_components == b.actuation.shortfall_rms_components);
  CHECK(a.actuation.saturated_time_s == b.actuation.saturated_time_s);
  CHECK(a.actuation.rate_limited_time_s == b.actuation.rate_limited_time_s);
}

// Every figure of a within rel of b's (relative to the larger magnitude; equal zeros pass).
template <class V>
double worst_rel(const V& a, const V& b) {
  double w = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double m = std::max(std::abs(a(i)), std::abs(b(i)));
    if (m > 0) w = std::max(w, std::abs(a(i) - b(i)) / m);
  }
  return w;
}
double worst_rel(const RunResult& a, const RunResult& b) {
  const ErrorStats &x = a.metrics, &y = b.metrics;
  double w = std::max({worst_rel(x.rms, y.rms), worst_rel(x.mean, y.mean), worst_rel(x.max_abs, y.max_abs),
                       worst_rel(x.final, y.final), worst_rel(x.steady_state, y.steady_state)});
  w = std::max({w, worst_rel(a.actuation.peak_commanded_rad_s, b.actuation.peak_commanded_rad_s),
                worst_rel(a.actuation.peak_delivered_rad_s, b.actuation.peak_delivered_rad_s),
                worst_rel(a.actuation.shortfall_rms_components, b.actuation.shortfall_rms_components)});
  return w;
}

// The same with actuator limits or lag (the sampled loop): speed limits that the faulted cases reach, and in
// some cases an acceleration limit, a motor lag, desaturation scale, column_removal.
Scenario random_limited_case(std::mt19937_64& g, bool divergent) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s = random_case(g, divergent);
  if (g() % 3 == 0) s.controller.allocation = Allocation::column_removal;
  for (int w = 0; w < 4; ++w) s.robot.max_wheel_speed_rad_s.value(w) = 6.0 + 10.0 * u(g);
  s.robot.max_wheel_speed_rad_s.per_wheel = true;
  if (g() % 2) s.robot.max_wheel_acceleration_rad_s2.value = Vec4::Constant(20.0 + 60.0 * u(g));
  if (g() % 2) s.robot.motor_time_constant_s.value = Vec4::Constant(0.02 + 0.08 * u(g));
  if (g() % 2) s.controller.desaturation = Desaturation::scale;
  return s;
}

struct Cases {
  std::vector<Model> models;
  std::vector<const Model*> ptrs;
  std::vector<RunResult> scalar;
};

Cases random_cases(std::uint64_t seed, int n, bool limited = false) {
  std::mt19937_64 g(seed);
  Cases c;
  c.models.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    c.models.push_back(make_model(limited ? random_limited_case(g, i % 7 == 3) : random_case(g, i % 7 == 3)));
  for (const Model& m : c.models) {
    c.ptrs.push_back(&m);
    c.scalar.push_back(simulate(m));
  }
  return c;
}

// The noisy path: the sampled loop's cases with encoders (noise, ticks or both: kind 0, 1, 2), each seeded, and
// fault events of every kind the health stage has; health estimated in half of them (the detector then changes
// the allocation), else true.
Scenario random_noisy_case(std::mt19937_64& g, int kind, bool divergent) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A divergent case without limits, which would bound it.
  Scenario s = divergent ? random_case(g, true) : random_limited_case(g, false);
  if (!divergent && g() % 3 == 0) s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(40.0);  // rarely reached
  s.sensors.present = true;
  // kind 0: encoder noise; 1: ticks; 2: both; 3: noise and the pose sensor; 4: the pose sensor alone.
  s.sensors.encoder_noise_rad_s = kind == 1 || kind == 4 ? 0.0 : 0.02 + 0.2 * u(g);
  s.sensors.encoder_ticks_per_rev = kind == 0 || kind >= 3 ? 0.0 : 512.0 + static_cast<double>(g() % 2048);
  if (kind >= 3) {  // now and then one of the two sigmas 0
    const std::uint64_t which = g() % 4;
    s.sensors.pose_noise_m = which == 0 ? 0.0 : 0.002 + 0.05 * u(g);
    s.sensors.pose_noise_rad = which == 1 ? 0.0 : 0.002 + 0.05 * u(g);
  }
  s.simulation.seed = g();
  if (!divergent && g() % 2 && kind != 4) s.controller.health = HealthMode::estimated;  // it needs the encoders' noise
  const FaultKind kinds[] = {FaultKind::step, FaultKind::ramp, FaultKind::intermittent, FaultKind::stuck, FaultKind::locked};
  for (FaultSpec& f : s.faults) {
    f.kind = kinds[g() % 5];
    if (f.kind == FaultKind::ramp) f.duration_s = 0.2 + u(g);
    if (f.kind == FaultKind::intermittent) {
      f.period_s = 0.2 + 0.5 * u(g);
      f.duty = 0.2 + 0.6 * u(g);
    }
    if (f.kind == FaultKind::stuck) f.stuck_speed_rad_s = 4.0 * (u(g) - 0.5);
  }
  return s;
}

Cases random_noisy_cases(std::uint64_t seed, int n, int kind) {
  std::mt19937_64 g(seed);
  Cases c;
  c.models.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) c.models.push_back(make_model(random_noisy_case(g, kind, i % 9 == 4)));
  for (const Model& m : c.models) {
    c.ptrs.push_back(&m);
    c.scalar.push_back(simulate(m));
  }
  return c;
}

// check_equal and the health stage's and detector's figures.
void check_equal_noisy(const RunResult& a, const RunResult& b) {
  check_equal(a, b);
  REQUIRE(a.dynamic_health == b.dynamic_health);
  const FdiLog &x = a.fdi, &y = b.fdi;
  CHECK(x.detected == y.detected);
  CHECK(std::equal(x.onset_speed_rad_s.begin(), x.onset_speed_rad_s.end(), y.onset_speed_rad_s.begin(), y.onset_speed_rad_s.end(),
                   [](double p, double q) { return p == q || (std::isnan(p) && std::isnan(q)); }));
  CHECK(std::equal(x.estimate_at_check.begin(), x.estimate_at_check.end(), y.estimate_at_check.begin(), y.estimate_at_check.end(),
                   [](double p, double q) { return p == q || (std::isnan(p) && std::isnan(q)); }));
  CHECK(x.false_alarm_count == y.false_alarm_count);
  CHECK(x.false_alarms.size() == y.false_alarms.size());
  CHECK(x.repeat_alarms == y.repeat_alarms);
  CHECK(x.reconfigurations == y.reconfigurations);
  CHECK(x.min_allocation_rank == y.min_allocation_rank);
  CHECK(x.line_of_sight_used == y.line_of_sight_used);
  CHECK(a.lambda_hat == b.lambda_hat);
  CHECK(a.Hhat_final == b.Hhat_final);
  CHECK(a.lambda_final == b.lambda_final);
  CHECK(a.alarm_count == b.alarm_count);
  CHECK(a.rejected_updates == b.rejected_updates);
  CHECK(a.reconfiguration_builds == b.reconfiguration_builds);
}

std::vector<RunResult> batched(const std::vector<const Model*>& ptrs, BatchOptions opt) {
  std::vector<RunResult> out(ptrs.size());
  simulate_batch(ptrs, out, opt);
  return out;
}

}  // namespace

TEST_CASE("batch: the random cases cover what the lanes must handle") {
  const Cases c = random_cases(1, 61);
  int diverged = 0, multi_phase = 0, faulted = 0, in_batch = 0;
  std::vector<std::int64_t> ends;
  for (std::size_t i = 0; i < c.models.size(); ++i) {
    // Two dead wheels leave rank 2, where automatic guidance turns LOS on: that case runs simulate().
    bool los = false;
    for (const Phase& ph : c.models[i].phases) los = los || ph.line_of_sight;
    CHECK(batchable(c.models[i]) == !los);
    in_batch += !los;
    CHECK(same_batch(c.models[0], c.models[i]));
    diverged += c.scalar[i].status == RunStatus::diverged;
    multi_phase += c.models[i].phases.size() >= 3;
    faulted += c.models[i].phases.size() >= 2;
    ends.push_back(c.models[i].steps);
  }
  std::sort(ends.begin(), ends.end());
  CHECK(in_batch >= 50);
  CHECK(diverged >= 5);
  CHECK(multi_phase >= 5);
  CHECK(faulted >= 20);
  CHECK(std::unique(ends.begin(), ends.end()) - ends.begin() >= 20);
  // The sampled loop's cases reach their speed limits, and some their acceleration limits.
  const Cases l = random_cases(12, 61, true);
  int saturated = 0, rate_limited = 0, sampled = 0;
  for (std::size_t i = 0; i < l.models.size(); ++i) {
    bool los = false;
    for (const Phase& ph : l.models[i].phases) los = los || ph.line_of_sight;
    CHECK(batchable(l.models[i]) == !los);
    sampled += !l.models[i].stages.linear_map;
    saturated += l.scalar[i].actuation.saturated_time_s.sum() > 0;
    rate_limited += l.scalar[i].actuation.rate_limited_time_s.sum() > 0;
  }
  CHECK(sampled == 61);
  CHECK(saturated >= 20);
  CHECK(rate_limited >= 10);
}

TEST_CASE("batch: with libm's sin and cos every lane is simulate() bit for bit") {
  const Cases fast_path = random_cases(2, 61), sampled = random_cases(12, 61, true);
  for (const BatchIsa isa : isas())
    for (const Cases* cp : {&fast_path, &sampled}) {
      INFO("isa " << to_string(isa) << (cp == &sampled ? ", the sampled loop" : ", the fast path"));
      const std::vector<RunResult> b = batched(cp->ptrs, {isa, BatchSinCos::libm});
      for (std::size_t i = 0; i < b.size(); ++i) {
        INFO("case " << i);
        check_equal(b[i], cp->scalar[i]);
      }
    }
}

TEST_CASE("batch: with the polynomial every lane is within 1e-12 of simulate(), and the sets agree bit for bit") {
  const bool limited = GENERATE(false, true);
  INFO((limited ? "the sampled loop" : "the fast path"));
  const Cases c = random_cases(limited ? 13 : 3, 61, limited);
  std::vector<std::vector<RunResult>> per_isa;
  for (const BatchIsa isa : isas()) {
    INFO("isa " << to_string(isa));
    const std::vector<RunResult> b = batched(c.ptrs, {isa, BatchSinCos::polynomial});
    double worst = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      INFO("case " << i);
      REQUIRE(b[i].status == c.scalar[i].status);
      REQUIRE(b[i].fail_step == c.scalar[i].fail_step);
      REQUIRE(b[i].samples == c.scalar[i].samples);
      if (b[i].status == RunStatus::ok) worst = std::max(worst, worst_rel(b[i], c.scalar[i]));
    }
    CHECK(worst <= 1e-12);
    per_isa.push_back(b);
  }
  for (std::size_t k = 1; k < per_isa.size(); ++k)
    for (std::size_t i = 0; i < c.ptrs.size(); ++i) check_equal(per_isa[k][i], per_isa[0][i]);
}

TEST_CASE("batch: a case gives the same result alone, in any batch and in any order") {
  // Fast-path and sampled-loop cases mixed: each kind is grouped with its own.
  const Cases a = random_cases(4, 23), l = random_cases(14, 17, true);
  Cases c;
  c.ptrs = a.ptrs;
  c.ptrs.insert(c.ptrs.end(), l.ptrs.begin(), l.ptrs.end());
  std::mt19937_64 mix(3);
  std::shuffle(c.ptrs.begin(), c.ptrs.end(), mix);
  const std::vector<RunResult> all = batched(c.ptrs, {});
  std::mt19937_64 g(9);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<std::size_t> idx(c.ptrs.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::shuffle(idx.begin(), idx.end(), g);
    idx.resize(1 + g() % idx.size());  // a shard: any subset, in any order
    std::vector<const Model*> sub;
    for (const std::size_t i : idx) sub.push_back(c.ptrs[i]);
    const std::vector<RunResult> b = batched(sub, {});
    for (std::size_t j = 0; j < idx.size(); ++j) check_equal(b[j], all[idx[j]]);
  }
}

TEST_CASE("batch: models that cannot share a pack run simulate() in place, in order") {
  const Cases c = random_cases(5, 6);
  std::mt19937_64 g7(7);
  Scenario limited = random_case(g7, false);
  limited.robot.max_wheel_speed_rad_s.value = Vec4::Constant(10.0);
  const Model lim = make_model(limited);  // batchable (the sampled loop), but not in a fast-path pack
  limited.controller.allocation = Allocation::wls;
  const Model wls = make_model(limited);
  std::mt19937_64 g8(8);
  Scenario rk4 = random_case(g8, false);
  rk4.simulation.integrator = Integrator::rk4;
  const Model rk = make_model(rk4);
  std::mt19937_64 g9(9);
  Scenario other = random_case(g9, false);
  other.simulation.dt_s = 0.005;  // another step: its own group
  const Model oth = make_model(other);
  CHECK(batchable(lim));
  CHECK_FALSE(same_batch(c.models[0], lim));
  CHECK_FALSE(batchable(wls));
  CHECK_FALSE(batchable(rk));
  CHECK(batchable(oth));
  CHECK_FALSE(same_batch(c.models[0], oth));
  std::vector<const Model*> mix{c.ptrs[0], &lim, c.ptrs[1], &rk, &oth, &wls, c.ptrs[2]};
  const std::vector<RunResult> b = batched(mix, {BatchIsa::automatic, BatchSinCos::libm});
  for (std::size_t i = 0; i < mix.size(); ++i) check_equal(b[i], simulate(*mix[i]));
  std::vector<RunResult> wrong(2);
  CHECK_THROWS_AS(simulate_batch(mix, wrong), std::invalid_argument);
}

TEST_CASE("batch: the kernel's sin and cos are within kBatchSinCosMaxUlp of libm, the same under each instruction set") {
  std::mt19937_64 g(11);
  std::vector<double> x;
  std::uniform_real_distribution<double> wide(-limits::kBatchSinCosMax_rad, limits::kBatchSinCosMax_rad), narrow(-7.0, 7.0);
  for (int i = 0; i < 200000; ++i) x.push_back(wide(g));
  for (int i = 0; i < 200000; ++i) x.push_back(narrow(g));
  for (int n = -64; n <= 64; ++n)  // near multiples of pi/2, where the reduced argument is smallest
    for (int d = -3; d <= 3; ++d) x.push_back(std::nextafter(n * (kPi / 2), 0.0) + d * 1e-15);
  for (const double v : {0.0, -0.0, 1e-300, -1e-20, 0.7853981633974483, 2.0 * limits::kBatchSinCosMax_rad, 1e300})
    x.push_back(v);
  x.push_back(std::numeric_limits<double>::infinity());
  x.push_back(std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<double>> sines;
  for (const BatchIsa isa : isas()) {
    INFO("isa " << to_string(isa));
    std::vector<double> s(x.size()), c(x.size());
    batch_sincos(isa, x, s, c);
    double worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::isnan(std::sin(x[i]))) {
        CHECK(std::isnan(s[i]));
        CHECK(std::isnan(c[i]));
        continue;
      }
      worst = std::max({worst, ulps(s[i], std::sin(x[i])), ulps(c[i], std::cos(x[i]))});
      if (std::abs(x[i]) > limits::kBatchSinCosMax_rad) {  // libm's own
        CHECK(s[i] == std::sin(x[i]));
        CHECK(c[i] == std::cos(x[i]));
      }
    }
    CHECK(worst <= limits::kBatchSinCosMaxUlp);
    CHECK(s[0] != 0.0);
    sines.push_back(s);
  }
  for (std::size_t k = 1; k < sines.size(); ++k)
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isnan(sines[0][i])) REQUIRE(sines[k][i] == sines[0][i]);
}

TEST_CASE("batch: the instruction set is chosen from the CPU, and the portable one can be forced") {
  CHECK(resolve_batch_isa(BatchIsa::portable) == BatchIsa::portable);
  const BatchIsa a = resolve_batch_isa(BatchIsa::automatic);
  CHECK(a != BatchIsa::automatic);
  if (a == BatchIsa::portable)
    CHECK_THROWS_AS(resolve_batch_isa(BatchIsa::avx2), std::invalid_argument);
  else
    CHECK(resolve_batch_isa(BatchIsa::avx2) == BatchIsa::avx2);
}

TEST_CASE("batch: the noisy path (encoders, the pose sensor, health per sample, the detector) is simulate() bit for bit") {
  const int kind = GENERATE(0, 1, 2, 3, 4);
  const char* const kinds[] = {"encoder noise", "ticks", "noise and ticks", "encoder noise and the pose sensor",
                               "the pose sensor alone"};
  INFO("sensors: " << kinds[kind]);
  const Cases c = random_noisy_cases(21 + static_cast<std::uint64_t>(kind), 45, kind);
  int estimated = 0, alarmed = 0, reconfigured = 0, diverged = 0, los = 0;
  for (std::size_t i = 0; i < c.models.size(); ++i) {
    CHECK(c.models[i].stages.health_per_sample);
    CHECK(c.models[i].stages.pose_noise == (kind >= 3));
    bool los_phase = false;
    for (const Phase& ph : c.models[i].phases) los_phase = los_phase || ph.line_of_sight;
    CHECK(batchable(c.models[i]) == !los_phase);
    estimated += c.models[i].stages.estimator;
    alarmed += c.scalar[i].alarm_count > 0;
    reconfigured += c.scalar[i].fdi.reconfigurations >= 2;
    diverged += c.scalar[i].status == RunStatus::diverged;
    los += c.scalar[i].fdi.line_of_sight_used;  // such a lane leaves the batch when its allocation turns LOS
  }
  // Coverage: the detector raises alarms and changes the allocation; some lanes diverge. The pose sensor alone
  // has no detector (the health is true), so only the divergence applies to it.
  CHECK(diverged >= 3);
  if (kind != 4) {
    CHECK(estimated >= 15);
    CHECK(alarmed >= 8);
    CHECK(reconfigured >= 10);
    CHECK(los >= 2);  // lanes that leave the batch for simulate() when the detector's allocation turns LOS on
  }
  for (const BatchIsa isa : isas())
    for (const BatchSinCos sc : {BatchSinCos::libm, BatchSinCos::polynomial}) {
      // The noisy path keeps libm's sin and cos whatever is asked: its detector thresholds.
      INFO("isa " << to_string(isa) << ", sincos " << to_string(sc) << ", " << los << " cases use LOS");
      const std::vector<RunResult> b = batched(c.ptrs, {isa, sc});
      for (std::size_t i = 0; i < b.size(); ++i) {
        INFO("case " << i);
        check_equal_noisy(b[i], c.scalar[i]);
      }
    }
  // Alone and in any subset.
  std::mt19937_64 g(5);
  std::vector<std::size_t> idx(c.ptrs.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), g);
  idx.resize(7);
  std::vector<const Model*> sub;
  for (const std::size_t i : idx) sub.push_back(c.ptrs[i]);
  const std::vector<RunResult> b = batched(sub, {});
  for (std::size_t j = 0; j < idx.size(); ++j) check_equal_noisy(b[j], c.scalar[idx[j]]);
  for (const std::size_t i : idx) check_equal_noisy(batched({c.ptrs[i]}, {})[0], c.scalar[i]);
}

TEST_CASE("batch: lanes with the pose sensor share packs with each other only, whatever their sigmas") {
  std::mt19937_64 g(77);
  Scenario s = random_noisy_case(g, 3, false);
  s.sensors.pose_noise_m = 0.01;
  s.sensors.pose_noise_rad = 0.02;
  const Model pose = make_model(s);
  s.sensors.pose_noise_m = 0.03;
  s.sensors.pose_noise_rad = 0.0;
  const Model other_sigma = make_model(s);
  s.sensors.pose_noise_m = 0.0;
  const Model none = make_model(s);
  REQUIRE(pose.stages.pose_noise);
  REQUIRE(other_sigma.stages.pose_noise);
  REQUIRE_FALSE(none.stages.pose_noise);
  CHECK(batchable(pose));
  CHECK(same_batch(pose, other_sigma));
  CHECK_FALSE(same_batch(pose, none));
  const std::vector<const Model*> mix{&pose, &none, &other_sigma, &none, &pose};
  for (const BatchIsa isa : isas()) {
    INFO("isa " << to_string(isa));
    const std::vector<RunResult> b = batched(mix, {isa, BatchSinCos::polynomial});
    for (std::size_t i = 0; i < mix.size(); ++i) check_equal_noisy(b[i], simulate(*mix[i]));
  }
  // The noise reaches the control law: the three differ.
  const RunResult a = simulate(pose), o = simulate(other_sigma), n = simulate(none);
  CHECK(a.metrics.rms(3) != n.metrics.rms(3));
  CHECK(o.metrics.rms(3) != n.metrics.rms(3));
}

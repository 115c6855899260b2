// Step-loop benchmarks on Table 1's setup (the fast path), and the same setup under 10 rad/s wheel limits for each
// allocation method (the sampled loop). On Table 1's setup: circle, one complete fault at 20 s, weighted_pinv, Euler, summary
// only. The baseline is a hand-written fixed-size Eigen loop of the same model computing the same metrics;
// main() checks that both give the same metrics before anything is timed.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "ftcsim/core/batch.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/core/stepper.hpp"

using namespace ftcsim;

namespace {

constexpr double kDuration_s = 65.0;
constexpr std::int64_t kSteps = 1'000'000;

FaultSpec step_fault(int wheel, double health, double onset_s) {
  FaultSpec f;
  f.wheel = wheel;
  f.health = health;
  f.onset_s = onset_s;
  return f;
}

Scenario table1(Integrator in = Integrator::euler, Allocation alloc = Allocation::weighted_pinv,
                Desaturation desat = Desaturation::none, double omega_max = kUnlimited) {
  Scenario s;
  s.robot.configuration = 4;
  s.robot.half_length_m = 0.25;
  s.robot.half_width_m = 0.10;
  s.faults = {step_fault(0, 0.0, 20.0)};
  s.controller.allocation = alloc;
  s.controller.desaturation = desat;
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(omega_max);
  Circle c;
  c.radius_m = 13.0 / (2 * kPi);
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Pose(c.radius_m + 0.09, -0.12, 0.1);
  s.simulation.dt_s = kDuration_s / static_cast<double>(kSteps);
  s.simulation.duration_s = kDuration_s;
  s.simulation.integrator = in;
  return s;
}

struct Baseline {
  double sum[5]{}, sumsq[5]{}, maxabs[5]{}, ss[5]{}, last[5]{}, peak[4]{};
  std::int64_t n{0}, ss_n{0};
};

// The same model written out by hand: per-phase matrices precomputed, fixed-size Eigen, no branches on modes.
Baseline handwritten(const Model& model) {
  const Circle& c = std::get<Circle>(model.trajectory);
  const Mat43 A0 = model.phases[0].alloc.A, A1 = model.phases[1].alloc.A;
  const Mat3 M0 = model.phases[0].M, M1 = model.phases[1].M;
  const std::int64_t k_fault = model.phases[1].k_begin;
  Baseline b;
  Vec3 eta = model.eta0;
  const double dt = model.dt_s, w = c.omega_rad_s, R = c.radius_m;
  // The pose error: the contact points placed by both poses (the reference's heading is fixed).
  const double cd = std::cos(c.heading_rad), sd = std::sin(c.heading_rad);
  const double px[4] = {model.contacts.x_m(0), model.contacts.x_m(1), model.contacts.x_m(2), model.contacts.x_m(3)};
  const double py[4] = {model.contacts.y_m(0), model.contacts.y_m(1), model.contacts.y_m(2), model.contacts.y_m(3)};
  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool faulted = k >= k_fault;
    const double th = c.phase_rad + w * t;
    const double cth = std::cos(th), sth = std::sin(th);
    const double ex = c.center_m.x() + R * cth - eta(0), ey = c.center_m.y() + R * sth - eta(1);
    const double epsi = wrap_angle(c.heading_rad - eta(2));
    const double cp = std::cos(eta(2)), sp = std::sin(eta(2));
    double pose = 0;
    for (int i = 0; i < 4; ++i) {
      const double dx = ex + (cd - cp) * px[i] - (sd - sp) * py[i], dy = ey + (sd - sp) * px[i] + (cd - cp) * py[i];
      pose += std::sqrt(dx * dx + dy * dy);
    }
    const double e[5] = {ex, ey, epsi, std::sqrt(ex * ex + ey * ey), 0.25 * pose};
    const bool steady = k >= model.k_steady_begin;
    for (int i = 0; i < 5; ++i) {
      const double a = std::abs(e[i]);
      b.sum[i] += e[i];
      b.sumsq[i] += e[i] * e[i];
      b.maxabs[i] = std::max(b.maxabs[i], a);
      if (steady) b.ss[i] += a;
      b.last[i] = e[i];
    }
    b.ss_n += steady;
    ++b.n;
    const double v0 = -R * w * sth + model.Kp(0) * ex, v1 = R * w * cth + model.Kp(1) * ey, v2 = model.Kp(2) * epsi;
    const Vec3 xi_c(cp * v0 + sp * v1, -sp * v0 + cp * v1, v2);
    const Vec4 qdot = (faulted ? A1 : A0) * xi_c;
    for (int i = faulted ? 1 : 0; i < 4; ++i) b.peak[i] = std::max(b.peak[i], std::abs(qdot(i)));  // wheel 1 known dead
    if (k == model.steps) break;
    const Vec3 xi = (faulted ? M1 : M0) * xi_c;
    eta += dt * Vec3(cp * xi(0) - sp * xi(1), sp * xi(0) + cp * xi(1), xi(2));
  }
  return b;
}

// A direct port of a MATLAB loop: the pseudo-inverse of B H recomputed at every step.
double naive(const Model& model) {
  const Circle& c = std::get<Circle>(model.trajectory);
  const std::int64_t k_fault = model.phases[1].k_begin;
  Vec3 eta = model.eta0;
  double sumsq = 0;
  for (std::int64_t k = 0; k <= model.steps; ++k) {
    const double t = static_cast<double>(k) * model.dt_s;
    Vec4 lambda = Vec4::Ones();
    if (k >= k_fault) lambda(0) = 0.0;
    const Mat34 BH = model.kin.B * lambda.asDiagonal();
    const Mat43 A = pinv(BH);
    const Reference r = c.at(t);
    Vec3 e = r.eta_d - eta;
    e(2) = wrap_angle(e(2));
    sumsq += e(0) * e(0);
    const Vec3 xi_c = J(eta(2)).transpose() * (r.eta_d_dot + model.Kp.cwiseProduct(e));
    const Vec3 xi = BH * (A * xi_c);
    if (k < model.steps) eta += model.dt_s * J(eta(2)) * xi;
  }
  return std::sqrt(sumsq / static_cast<double>(model.steps + 1));
}

void BM_ftcsim_euler(benchmark::State& st) {
  const Model model = make_model(table1());
  for (auto _ : st) benchmark::DoNotOptimize(simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
void BM_handwritten_euler(benchmark::State& st) {
  const Model model = make_model(table1());
  for (auto _ : st) benchmark::DoNotOptimize(handwritten(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
void BM_ftcsim_rk4(benchmark::State& st) {
  const Model model = make_model(table1(Integrator::rk4));
  for (auto _ : st) benchmark::DoNotOptimize(simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
void BM_naive_pinv_every_step(benchmark::State& st) {
  Scenario s = table1();
  s.simulation.dt_s = kDuration_s / 100'000.0;  // 1e5 steps: the naive loop is slow
  const Model model = make_model(s);
  for (auto _ : st) benchmark::DoNotOptimize(naive(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}

// The sampled loop with wheel-speed limits of 10 rad/s (about 20 % of the run at a limit), per method.
constexpr double kLimit_rad_s = 10.0;
void run_limited(benchmark::State& st, Allocation a, Desaturation d) {
  const Model model = make_model(table1(Integrator::euler, a, d, kLimit_rad_s));
  RunResult r;
  for (auto _ : st) benchmark::DoNotOptimize(r = simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
  st.counters["saturated_s"] = r.actuation.saturated_time_s.sum();
  if (r.wls_solves > 0)
    st.counters["wls_iterations_per_step"] = static_cast<double>(r.wls_iterations) / static_cast<double>(r.wls_solves);
}
void BM_limited_weighted_pinv(benchmark::State& st) { run_limited(st, Allocation::weighted_pinv, Desaturation::none); }
void BM_limited_scale(benchmark::State& st) { run_limited(st, Allocation::weighted_pinv, Desaturation::scale); }
void BM_limited_cgi(benchmark::State& st) { run_limited(st, Allocation::cgi, Desaturation::none); }
void BM_limited_wls(benchmark::State& st) { run_limited(st, Allocation::wls, Desaturation::none); }
void BM_limited_direct(benchmark::State& st) { run_limited(st, Allocation::direct, Desaturation::none); }

// Two failed wheels (wheels 1 and 4 at 20 s, configuration 4: a centre look-ahead case; wheels 2 and 4,
// configuration 2: the axle at the centre, Kanayama): LOS on the fast path against the unicycle law on the
// sampled loop.
void run_two_fault(benchmark::State& st, int configuration, int w1, int w2, Guidance g) {
  Scenario s = table1();
  s.robot.configuration = configuration;
  s.faults = {step_fault(w1 - 1, 0.0, 20.0), step_fault(w2 - 1, 0.0, 20.0)};
  s.controller.guidance = g;
  const Model model = make_model(s);
  for (auto _ : st) benchmark::DoNotOptimize(simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
void BM_two_fault_los(benchmark::State& st) { run_two_fault(st, 4, 1, 4, Guidance::automatic); }
void BM_two_fault_unicycle_centre(benchmark::State& st) { run_two_fault(st, 4, 1, 4, Guidance::unicycle); }
void BM_two_fault_unicycle_kanayama(benchmark::State& st) { run_two_fault(st, 2, 2, 4, Guidance::unicycle); }

// Active fault tolerance (wheel 1 failing at 20 s, docs/fdi.md): the health stage with noisy encoders and the
// CUSUM + RLS detector, against the same fault known at once; and the true health through the health stage
// (sensors present, so the general loop and the encoders run, but nothing is estimated).
// The pose sensor's sigma in the benchmarks with it [m] and [rad].
constexpr double kPoseSigma = 0.002;

void run_health(benchmark::State& st, HealthMode mode, bool sensors, bool pose = false) {
  Scenario s = table1();
  s.controller.health = mode;
  s.sensors.present = sensors;
  if (pose) s.sensors.pose_noise_m = s.sensors.pose_noise_rad = kPoseSigma;
  s.simulation.seed = 1;
  const Model model = make_model(s);
  RunResult r;
  for (auto _ : st) benchmark::DoNotOptimize(r = simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
  st.counters["alarms"] = static_cast<double>(r.alarm_count);
}
void BM_health_true_sensors(benchmark::State& st) { run_health(st, HealthMode::true_health, true); }
void BM_health_estimated(benchmark::State& st) { run_health(st, HealthMode::estimated, true); }
void BM_health_estimated_pose(benchmark::State& st) { run_health(st, HealthMode::estimated, true, true); }

// The dynamic plant (docs/dynamics.md) on Table 1's circle at dt = 1 ms (one motor period and one plant step per
// control step), 1e6 steps; the fault at 20 s leaves wheel 1 without torque (free rolling).
void BM_dynamic_plant(benchmark::State& st) {
  Scenario s = table1();
  s.simulation.dt_s = 1e-3;
  s.simulation.duration_s = 1e-3 * static_cast<double>(kSteps);
  PlantSpec p;
  p.type = PlantType::dynamic;
  s.plant = p;
  const Model model = make_model(s);
  RunResult r;
  for (auto _ : st) benchmark::DoNotOptimize(r = simulate(model));
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(model.steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
  st.counters["newton_iterations_per_step"] = r.dynamics.newton_mean_iterations;
}

// The step-by-step interface (core/stepper.hpp): 1,024 lanes of Table 1's model stepped one sample per call with
// commands given, the loop's general variant, every observation written; 512,000 case-steps per iteration, every
// lane reset before each (64 lanes: the same work with the lanes' states in the L2 cache).
void BM_stepper_lanes(benchmark::State& st) {
  const Model model = make_model(table1());
  const auto lanes = static_cast<std::size_t>(st.range(0));
  const int calls = static_cast<int>(512000 / lanes);
  Stepper sim(model, lanes);
  std::vector<double> q(4 * lanes);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = 3.0 + 0.001 * static_cast<double>(i % 97);
  // The observations as the Python module asks for them: every array.
  std::vector<std::int64_t> k(lanes);
  std::vector<double> t(lanes), eta(3 * lanes), eta_meas(3 * lanes), eta_d(3 * lanes), H(4 * lanes), Hhat(4 * lanes),
      omega(4 * lanes), omega_meas(4 * lanes);
  const auto done = std::make_unique<bool[]>(lanes), diverged = std::make_unique<bool[]>(lanes);
  const ObservationArrays out{k.data(),     t.data(), eta.data(),   eta_meas.data(),   eta_d.data(), H.data(),
                              Hhat.data(),  omega.data(), omega_meas.data(), done.get(), diverged.get()};
  for (auto _ : st) {
    for (std::size_t i = 0; i < lanes; ++i) sim.reset(i, 0);
    for (int c = 0; c < calls; ++c) sim.step(q.data(), &out);
    benchmark::DoNotOptimize(eta.data());
  }
  st.counters["case_steps_per_s"] = benchmark::Counter(static_cast<double>(lanes * calls) * static_cast<double>(st.iterations()),
                                                       benchmark::Counter::kIsRate);
}

// Batched simulation (core/batch.hpp): 16 cases of Table 1's model, 1e6 steps each, wheel 1's health at 20 s
// 0, 1/15, ..., 1 (so that no two lanes are the same), in packs of 4 lanes; the kernel's polynomial sin and cos
// (even Arg) or libm's (odd Arg, every lane bit for bit simulate()). Counted in case-steps, comparable with
// steps_per_s.
void run_batch(benchmark::State& st, Desaturation desat, double omega_max) {
  constexpr int kCases = 16;
  std::vector<Model> models;
  for (int i = 0; i < kCases; ++i) {
    Scenario s = table1(Integrator::euler, Allocation::weighted_pinv, desat, omega_max);
    s.faults[0].health = static_cast<double>(i) / (kCases - 1);
    models.push_back(make_model(s));
  }
  std::vector<const Model*> ptrs;
  for (const Model& m : models) ptrs.push_back(&m);
  std::vector<RunResult> out(ptrs.size());
  const BatchOptions opt{BatchIsa::automatic, st.range(0) % 2 == 0 ? BatchSinCos::polynomial : BatchSinCos::libm};
  for (auto _ : st) {
    simulate_batch(ptrs, out, opt);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetLabel(to_string(resolve_batch_isa(BatchIsa::automatic)));
  st.counters["case_steps_per_s"] = benchmark::Counter(
      static_cast<double>(kCases) * static_cast<double>(models[0].steps) * static_cast<double>(st.iterations()),
      benchmark::Counter::kIsRate);
}
void BM_batch_table1(benchmark::State& st) { run_batch(st, Desaturation::none, kUnlimited); }
// The sampled loop batched: the same 16 cases under 10 rad/s wheel limits, weighted_pinv with the plant
// clipping (Arg 0 / 1 as above) and with scale (Arg 2 / 3); compare with BM_limited_weighted_pinv and _scale.
void BM_batch_limited(benchmark::State& st) {
  run_batch(st, st.range(0) >= 2 ? Desaturation::scale : Desaturation::none, kLimit_rad_s);
}

// The noisy path batched: BM_health_true_sensors' (Arg 0), BM_health_estimated's (Arg 1) and
// BM_health_estimated_pose's (Arg 2) model, 16 cases with seeds 1..16, in packs of 4 lanes (every lane bit for bit
// simulate()); compare with those three.
void BM_batch_health(benchmark::State& st) {
  constexpr int kCases = 16;
  std::vector<Model> models;
  for (int i = 0; i < kCases; ++i) {
    Scenario s = table1();
    s.controller.health = st.range(0) >= 1 ? HealthMode::estimated : HealthMode::true_health;
    s.sensors.present = true;
    if (st.range(0) == 2) s.sensors.pose_noise_m = s.sensors.pose_noise_rad = kPoseSigma;
    s.simulation.seed = static_cast<std::uint64_t>(i + 1);
    models.push_back(make_model(s));
  }
  std::vector<const Model*> ptrs;
  for (const Model& m : models) ptrs.push_back(&m);
  std::vector<RunResult> out(ptrs.size());
  for (auto _ : st) {
    simulate_batch(ptrs, out, {});
    benchmark::DoNotOptimize(out.data());
  }
  st.SetLabel(to_string(resolve_batch_isa(BatchIsa::automatic)));
  st.counters["case_steps_per_s"] = benchmark::Counter(
      static_cast<double>(kCases) * static_cast<double>(models[0].steps) * static_cast<double>(st.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ftcsim_euler)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_handwritten_euler)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ftcsim_rk4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_naive_pinv_every_step)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_limited_weighted_pinv)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_limited_scale)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_limited_cgi)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_limited_wls)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_limited_direct)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_two_fault_los)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_two_fault_unicycle_centre)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_two_fault_unicycle_kanayama)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_health_true_sensors)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_health_estimated)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_health_estimated_pose)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_dynamic_plant)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_batch_table1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_batch_limited)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_batch_health)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_stepper_lanes)->Arg(1024)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// The baseline must compute what ftcsim computes, or the comparison means nothing.
bool same_metrics() {
  const Model model = make_model(table1());
  const RunResult r = simulate(model);
  const Baseline b = handwritten(model);
  const double n = static_cast<double>(b.n);
  bool ok = b.n == r.samples;
  auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(y)); };
  for (int i = 0; i < 5; ++i)
    ok = ok && near(std::sqrt(b.sumsq[i] / n), r.metrics.rms(i)) && near(b.sum[i] / n, r.metrics.mean(i)) &&
         near(b.maxabs[i], r.metrics.max_abs(i)) && near(b.ss[i] / static_cast<double>(b.ss_n), r.metrics.steady_state(i));
  for (int i = 0; i < 4; ++i) ok = ok && near(b.peak[i], r.actuation.peak_commanded_rad_s(i));
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (!same_metrics()) {
    std::fprintf(stderr, "bench: the hand-written baseline disagrees with ftcsim; refusing to compare\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

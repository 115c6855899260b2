// The closed loop: reference -> guidance -> control law (eq. 12) -> allocator -> actuators -> plant ->
// integrator, with the metrics streamed at every sample. Two loops share the stages:
//   - the fast path (ideal actuators): the allocation of each phase is one linear map A, so the plant is the
//     precomputed xi = B H A xi_c; with RK4 the controller is evaluated at every stage (a continuous law);
//   - step() for everything else: a sampled controller whose command and delivered twist are held over the step.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "ftcsim/core/actuators.hpp"
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/control.hpp"
#include "ftcsim/core/guidance.hpp"
#include "ftcsim/core/integrator.hpp"
#include "ftcsim/core/metrics.hpp"
#include "ftcsim/core/model.hpp"
#include "ftcsim/core/plant.hpp"
#include "ftcsim/core/reference.hpp"
#include "ftcsim/core/sensors.hpp"
#include "ftcsim/core/state.hpp"
#include "ftcsim/core/unicycle.hpp"

namespace ftcsim {

struct RunResult {
  RunStatus status{RunStatus::ok};
  std::int64_t fail_step{-1};  // step at which the error passed kDivergedError_m or the state kDivergedState (or NaN)
  double fail_time_s{0.0};
  std::int64_t samples{0};  // N + 1 when the run completes
  ErrorStats metrics;
  ActuationStats actuation;
  std::int64_t wls_solves{0}, wls_iterations{0}, allocation_fallbacks{0};
  std::int64_t unicycle_engagements{0}, unicycle_flips{0};  // engagements, and those that reversed the axis
  bool dynamic_health{false};  // the health stage ran (then fdi holds its log)
  FdiLog fdi;
  Vec4 lambda_hat{Vec4::Ones()};    // final RLS estimates (health estimated)
  Vec4 Hhat_final{Vec4::Ones()};    // final known health
  Vec4 lambda_final{Vec4::Ones()};  // final true health (0 for a stuck wheel)
  std::int64_t alarm_count{0}, rejected_updates{0};
};

// What an observer sees at each sample t_k (before the step).
struct Sample {
  std::int64_t k;
  double t_s;
  const Vec3& eta;           // pose
  const Vec3& eta_d;         // reference pose
  const Vec3& e;             // eta_d - eta, heading wrapped to (-pi, pi]
  double e_pos_m;            // sqrt(e_x^2 + e_y^2)
  double psi_c_rad;          // heading reference the controller used (LOS or the trajectory's)
  const Vec3& xi_c;          // twist command of eq. (12) [m/s, m/s, rad/s]
  const Vec4& qdot_cmd;      // commanded wheel speeds k [rad/s]
  const Vec4& omega;         // delivered wheel speeds lambda m [rad/s]
  const Vec4& lambda;        // true health
  const Vec4& lambda_known;  // health the controller knows
  unsigned saturated;        // bit w: wheel w at its speed limit
  bool line_of_sight;        // LOS heading guidance active
  bool unicycle;             // the unicycle law produced xi_c
  const Vec3* eta_meas{nullptr};     // pose the controller saw (sensors only)
  const Vec4* omega_meas{nullptr};   // encoder speeds over the step from t_k (sensors only)
  const FdiState* fdi{nullptr};      // detector after that measurement (health estimated only)
};

struct NullObserver {
  static constexpr bool kWantsSamples = false;
  void sample(const Sample&) {}
};

namespace detail {

inline bool diverged(const Vec3& eta) {
  // Also catches NaN; beyond kDivergedState the squared errors would overflow the statistics.
  return !(std::abs(eta(0)) + std::abs(eta(1)) + std::abs(eta(2)) <= limits::kDivergedState);
}

inline Eigen::Array4d tracking_error(const Reference& r, const Vec3& eta, Vec3& e) {
  e = r.eta_d - eta;
  e(2) = wrap_angle(e(2));
  return {e(0), e(1), e(2), std::sqrt(e(0) * e(0) + e(1) * e(1))};
}

// Closed-loop pose rate of the fast path at (t, eta), for the inner RK4 stages.
template <class Traj>
inline Vec3 closed_loop_rate(const Model& p, const Traj& traj, const Phase& ph, double t, const Vec3& eta,
                             LosState& los) {
  const double c = std::cos(eta(2)), s = std::sin(eta(2));
  const Reference r = traj.at(t);
  const HeadingReference h = heading_reference(ph.line_of_sight, traj, r, t, p.lookahead_s, ph.los_axis_rad, eta, los, false);
  return pose_rate(Vec3(ph.M * control_law(p.Kp, r, h, eta, c, s)), c, s);
}

template <class Traj, Integrator kIntegrator, class Observer>
RunResult run_fast(const Model& p, const Traj& traj, Observer& obs) {
  RunResult res;
  // The accumulators are locals, not State members, so that they stay in registers.
  ErrorAccumulator acc;
  ActuationAccumulator act;
  Eigen::Array4d phase_peak = Eigen::Array4d::Zero();  // peak |k| in the current phase
  Vec3 eta = p.eta0;
  LosState los{eta(2)};
  std::size_t iph = 0;
  const Phase* ph = &p.phases[0];
  std::int64_t next_k = p.phases.size() > 1 ? p.phases[1].k_begin : std::numeric_limits<std::int64_t>::max();
  const double dt = p.dt_s;
  const std::int64_t N = p.steps;

  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k == next_k) {
      act.fold_phase(phase_peak, ph->lambda);
      phase_peak.setZero();
      ph = &p.phases[++iph];
      next_k = iph + 1 < p.phases.size() ? p.phases[iph + 1].k_begin : std::numeric_limits<std::int64_t>::max();
    }
    const Reference r = traj.at(t);
    Vec3 e;
    const Eigen::Array4d e4 = tracking_error(r, eta, e);
    acc.add(e4, k >= p.k_steady_begin);
    if (!(e4(3) <= limits::kDivergedError_m)) [[unlikely]] {
      res.status = RunStatus::diverged;
      res.fail_step = k;
      res.fail_time_s = t;
      break;
    }

    const double c = std::cos(eta(2)), s = std::sin(eta(2));
    const HeadingReference h = heading_reference(ph->line_of_sight, traj, r, t, p.lookahead_s, ph->los_axis_rad, eta, los, true);
    const Vec3 xi_c = control_law(p.Kp, r, h, eta, c, s);
    const Vec4 q = ph->alloc.A * xi_c;
    const Vec3 xi = ph->M * xi_c;
    phase_peak = phase_peak.max(q.array().abs());
    if (!ph->delivers_exactly) [[unlikely]]  // else xi = xi_c up to rounding: the shortfall is 0 by construction
      act.add_shortfall(xi_c - xi);
    if constexpr (Observer::kWantsSamples) {
      const Vec4 omega = ph->lambda.cwiseProduct(q);
      obs.sample(Sample{k, t, eta, r.eta_d, e, e4(3), h.psi_c_rad, xi_c, q, omega, ph->lambda, ph->lambda_known, 0u,
                        ph->line_of_sight, false});
    }
    if (k == N) break;

    const Vec3 k1 = pose_rate(xi, c, s);
    if constexpr (kIntegrator == Integrator::euler) {
      eta += dt * k1;  // explicit Euler, as the paper's MATLAB loop
    } else {
      const Vec3 k2 = closed_loop_rate(p, traj, *ph, t + 0.5 * dt, eta + 0.5 * dt * k1, los);
      const Vec3 k3 = closed_loop_rate(p, traj, *ph, t + 0.5 * dt, eta + 0.5 * dt * k2, los);
      const Vec3 k4 = closed_loop_rate(p, traj, *ph, t + dt, eta + dt * k3, los);
      eta += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (diverged(eta)) {
      res.status = RunStatus::diverged;
      res.fail_step = k + 1;
      res.fail_time_s = static_cast<double>(k + 1) * dt;
      break;
    }
  }
  act.fold_phase(phase_peak, ph->lambda);
  act.n = acc.n;
  res.samples = acc.n;
  res.metrics = acc.stats();
  res.actuation = act.stats(dt);
  return res;
}

}  // namespace detail

namespace detail {

// Stage 1 of the dynamic loop, the health: the true lambda at sample k (stuck wheels in `stuck`, with their
// speeds), and the allocation for the known health, rebuilt only when that changes.
inline const Phase& health_stage(const Model& p, std::int64_t k, State& st, Vec4& lambda, unsigned& stuck,
                                 Vec4& stuck_speed) {
  Vec4 known;
  for (int w = 0; w < kWheels; ++w) {
    const WheelHealth h = wheel_health(p, w, k, false);
    lambda(w) = h.lambda;
    if (h.stuck) {
      stuck |= 1u << w;
      stuck_speed(w) = h.stuck_speed_rad_s;
    }
    known(w) = p.health_mode == HealthMode::estimated ? st.fdi.Hhat(w) : wheel_health(p, w, k, true).lambda;
  }
  if (known != st.dyn_known) {
    if (st.dyn_known(0) >= 0) ++st.log.reconfigurations;
    st.dyn = make_phase(p, lambda, known);
    st.dyn_known = known;
    st.log.min_allocation_rank = std::min(st.log.min_allocation_rank, st.dyn.allocation_rank);
    st.log.line_of_sight_used = st.log.line_of_sight_used || st.dyn.line_of_sight;
  }
  return st.dyn;
}

// The encoders, the detector, and the per-event records (all after the step's actuation).
inline void sense_and_detect(const Model& p, std::int64_t k, const Vec4& omega, const Vec4& lambda, State& st) {
  if (p.sensors.present) st.omega_meas = measure_wheels(p.sensors, p.dt_s, omega, st.enc);
  unsigned raised = 0;
  if (p.health_mode == HealthMode::estimated && k < p.steps)
    raised = fdi_update(p.fdi, p.encoder_sigma_rad_s, p.dt_s, p.kin.B, st.m, st.omega_meas, k + 1, st.fdi);
  for (std::size_t i = 0; i < p.events.size(); ++i) {
    const FaultEvent& e = p.events[i];
    const int w = e.spec.wheel;
    if (k == e.k_on) st.log.onset_speed_rad_s[i] = std::abs(st.m(w));
    if (k == e.k_check) {
      st.log.estimate_at_check[i] = st.fdi.wheel[static_cast<std::size_t>(w)].lambda_hat;
      st.log.lambda_at_check[i] = lambda(w);
    }
  }
  for (int w = 0; raised != 0 && w < kWheels; ++w) {
    if (!((raised >> w) & 1u)) continue;
    // The alarm (known at k + 1) belongs to the wheel's latest event that had acted by sample k.
    int ev = -1;
    for (std::size_t i = 0; i < p.events.size(); ++i)
      if (p.events[i].spec.wheel == w && p.events[i].k_on <= k) ev = static_cast<int>(i);
    if (ev < 0) {
      ++st.log.false_alarm_count;
      if (st.log.false_alarms.size() < limits::kFdiMaxStoredAlarms) st.log.false_alarms.push_back({w, k + 1});
    } else if (st.log.detected[static_cast<std::size_t>(ev)] < 0) {
      st.log.detected[static_cast<std::size_t>(ev)] = k + 1;
    } else {
      ++st.log.repeat_alarms;
    }
  }
}

}  // namespace detail

// One sample of the general loop (as MuJoCo's mj_step): measures the error at t_k, computes and allocates the
// command, runs the motors, and, unless k is the last sample, integrates to t_{k+1}. Returns false when the
// run is over (the last sample, or a diverged state: then res says so).
template <class Traj, Integrator kIntegrator, class Observer>
inline bool step(const Model& p, const Traj& traj, State& st, Observer& obs, RunResult& res) {
  const std::int64_t k = st.k;
  const double t = static_cast<double>(k) * p.dt_s;
  Vec4 lambda;
  unsigned stuck = 0;
  Vec4 stuck_speed = Vec4::Zero();
  const Phase* php;
  if (p.dynamic_health) [[unlikely]] {
    php = &detail::health_stage(p, k, st, lambda, stuck, stuck_speed);
  } else {
    while (st.phase + 1 < p.phases.size() && p.phases[st.phase + 1].k_begin <= k) ++st.phase;
    php = &p.phases[st.phase];
    lambda = php->lambda;
  }
  const Phase& ph = *php;

  const Reference r = traj.at(t);
  Vec3 e;
  const Eigen::Array4d e4 = detail::tracking_error(r, st.eta, e);
  st.errors.add(e4, k >= p.k_steady_begin);
  if (!(e4(3) <= limits::kDivergedError_m)) [[unlikely]] {
    res.status = RunStatus::diverged;
    res.fail_step = k;
    res.fail_time_s = t;
    return false;
  }

  // The controller sees the measured pose; the plant moves with the true one.
  const bool pose_noise = p.sensors.pose_noise_m > 0 || p.sensors.pose_noise_rad > 0;
  const Vec3 eta_c = pose_noise ? measure_pose(p.sensors, st.eta, st.pose_rng) : st.eta;
  const double c = std::cos(st.eta(2)), s = std::sin(st.eta(2));
  const double cc = pose_noise ? std::cos(eta_c(2)) : c, sc = pose_noise ? std::sin(eta_c(2)) : s;
  Vec3 xi_c;
  double psi_c;
  if (ph.unicycle) {
    const UnicycleCommand u =
        unicycle_command(p.unicycle, p.Kp, ph.axle, ph.alloc.A, p.actuators.max_speed_rad_s, p.actuators.speed_limited,
                         p.reference_stands_still, traj, r, t, eta_c, cc, sc, st.uni);
    xi_c = u.xi_c;
    psi_c = u.psi_c_rad;
  } else {
    st.uni.engaged = false;
    const HeadingReference h = heading_reference(ph.line_of_sight, traj, r, t, p.lookahead_s, ph.los_axis_rad, eta_c,
                                                 st.los, true);
    xi_c = control_law(p.Kp, r, h, eta_c, cc, sc);
    psi_c = h.psi_c_rad;
  }
  const Vec4 q = allocate(ph.alloc, xi_c, st.alloc);
  ActuatorFlags flags;
  Vec4 omega = actuate(p.actuators, p.dt_s, q, lambda, st.m, flags);
  if (stuck != 0) [[unlikely]]
    for (int w = 0; w < kWheels; ++w)
      if ((stuck >> w) & 1u) omega(w) = stuck_speed(w);  // a stuck wheel ignores its motor
  const Vec3 xi = body_twist(p.kin.B, omega);
  st.actuation.add(q, omega, xi_c - xi);
  if (p.dynamic_health) [[unlikely]]
    detail::sense_and_detect(p, k, omega, lambda, st);
  if constexpr (Observer::kWantsSamples)
    obs.sample(Sample{k, t, st.eta, r.eta_d, e, e4(3), psi_c, xi_c, q, omega, lambda, ph.lambda_known,
                      flags.saturated, ph.line_of_sight, ph.unicycle, p.sensors.present ? &eta_c : nullptr,
                      p.sensors.present ? &st.omega_meas : nullptr,
                      p.health_mode == HealthMode::estimated ? &st.fdi : nullptr});
  if (k == p.steps) return false;
  st.actuation.add_flags(flags.saturated, flags.rate_limited);

  st.eta = step_held_twist<kIntegrator>(st.eta, xi, p.dt_s, c, s);
  ++st.k;
  if (detail::diverged(st.eta)) {
    res.status = RunStatus::diverged;
    res.fail_step = st.k;
    res.fail_time_s = static_cast<double>(st.k) * p.dt_s;
    return false;
  }
  return true;
}

namespace detail {

template <class Traj, Integrator kIntegrator, class Observer>
RunResult run_general(const Model& p, const Traj& traj, Observer& obs) {
  RunResult res;
  State st = initial_state(p);
  while (step<Traj, kIntegrator>(p, traj, st, obs, res)) {
  }
  res.samples = st.errors.n;
  res.metrics = st.errors.stats();
  res.actuation = st.actuation.stats(p.dt_s);
  res.wls_solves = st.alloc.solves;
  res.wls_iterations = st.alloc.iterations;
  res.allocation_fallbacks = st.alloc.fallbacks;
  res.unicycle_engagements = st.uni.engagements;
  res.unicycle_flips = st.uni.flips;
  if (p.dynamic_health) {
    res.dynamic_health = true;
    res.fdi = std::move(st.log);
    for (int w = 0; w < kWheels; ++w) {
      res.lambda_hat(w) = st.fdi.wheel[static_cast<std::size_t>(w)].lambda_hat;
      res.lambda_final(w) = wheel_health(p, w, st.k, false).lambda;
    }
    res.Hhat_final = st.dyn_known;
    res.alarm_count = st.fdi.alarm_count;
    res.rejected_updates = st.fdi.rejected_updates;
  }
  return res;
}

}  // namespace detail

// Runs the model; the observer sees every sample when Observer::kWantsSamples.
template <class Observer>
RunResult simulate(const Model& p, Observer& obs) {
  return std::visit(
      [&](const auto& traj) {
        using T = std::decay_t<decltype(traj)>;
        if (p.fast_path)
          return p.integrator == Integrator::euler ? detail::run_fast<T, Integrator::euler>(p, traj, obs)
                                                   : detail::run_fast<T, Integrator::rk4>(p, traj, obs);
        return p.integrator == Integrator::euler ? detail::run_general<T, Integrator::euler>(p, traj, obs)
                                                 : detail::run_general<T, Integrator::rk4>(p, traj, obs);
      },
      p.trajectory);
}

// Summary only.
RunResult simulate(const Model& p);

}  // namespace ftcsim

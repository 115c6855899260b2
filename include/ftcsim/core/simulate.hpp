// The closed loop, one step(model, state) as MuJoCo's mj_step: health -> reference -> metrics -> sensors ->
// guidance and control law (eq. 12) -> allocator -> actuators -> plant -> estimator -> integrator. The variant of
// each stage is chosen once by make_model (Model::stages); simulate() picks the matching instantiation of the one
// loop, so a stage a scenario does not use costs nothing per step. The paper's model is the linear-map variant of
// the allocator and plant: xi = B H A xi_c precomputed per phase (docs/model.md, "One step").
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
#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/reference.hpp"
#include "ftcsim/core/sensors.hpp"
#include "ftcsim/core/state.hpp"
#include "ftcsim/core/unicycle.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FTCSIM_FLATTEN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FTCSIM_FLATTEN
#endif
#endif
#ifndef FTCSIM_FLATTEN
#define FTCSIM_FLATTEN [[gnu::flatten]]
#endif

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
  bool dynamic_health{false};  // the health ran per sample (then fdi holds its log)
  FdiLog fdi;
  Vec4 lambda_hat{Vec4::Ones()};    // final RLS estimates (health estimated)
  Vec4 Hhat_final{Vec4::Ones()};    // final known health
  Vec4 lambda_final{Vec4::Ones()};  // final true health (0 for a stuck wheel)
  std::int64_t alarm_count{0}, rejected_updates{0};
  std::int64_t reconfiguration_builds{0};  // health per sample: reconfigurations built in the run (cache misses)
  bool dynamic_plant{false};  // the dynamic plant ran (then dynamics holds its figures)
  DynamicStats dynamics;
};

// What an observer sees at each sample t_k (before the step).
struct Sample {
  std::int64_t k;
  double t_s;
  const Pose& eta;           // pose
  const Pose& eta_d;         // reference pose
  const Vec3& e;             // eta_d - eta, heading wrapped to (-pi, pi]
  double e_pos_m;            // sqrt(e_x^2 + e_y^2)
  double e_pose_m;           // the pose error: mean displacement of the wheel contact points (pose_error_m)
  double psi_c_rad;          // heading reference the controller used (LOS or the trajectory's)
  const Twist& xi_c;         // twist command of eq. (12) [m/s, m/s, rad/s]
  const Vec4& qdot;          // commanded wheel speeds, the paper's k (eq. 3) [rad/s]
  const Vec4& omega;         // delivered wheel speeds lambda m [rad/s]
  const Vec4& lambda;        // true health
  const Vec4& Hhat;          // known health (diag of Hhat; ones for pinv, which does not use it)
  unsigned known_dead;       // bit w: the controller is told wheel w is dead (left out of peaks and saturation)
  unsigned saturated;        // bit w: wheel w at its speed limit
  bool line_of_sight;        // LOS heading guidance active
  bool unicycle;             // the unicycle law produced xi_c
  const Pose* eta_meas{nullptr};     // pose the controller saw (sensors only)
  const Vec4* omega_meas{nullptr};   // encoder speeds over the step from t_k (sensors only)
  const FdiState* fdi{nullptr};      // detector after that measurement (health estimated only)
  const DynamicState* dyn{nullptr};  // the dynamic plant's state at t_k (dynamic plant only)
  const DynamicStep* dyn_step{nullptr};  // what it did over the step from t_k (dynamic plant only)
  const Vec4* tau_meas{nullptr};  // motor currents over the step from t_k, as torque [N m] (current sensor only)
};

struct NullObserver {
  static constexpr bool kWantsSamples = false;
  void sample(const Sample&) {}
};

namespace detail {

inline bool diverged(const Pose& eta) {
  // Also catches NaN; beyond kDivergedState the squared errors would overflow the statistics.
  return !(std::abs(eta(0)) + std::abs(eta(1)) + std::abs(eta(2)) <= limits::kDivergedState);
}

inline Eigen::Array4d tracking_error(const Reference& r, const Pose& eta, Vec3& e) {
  e = r.eta_d - eta;
  e(2) = wrap_angle(e(2));
  return {e(0), e(1), e(2), std::sqrt(e(0) * e(0) + e(1) * e(1))};
}

// Closed-loop pose rate of a continuous law at (t, eta) on the linear map, for the inner RK4 stages.
template <class Traj>
inline Vec3 closed_loop_rate(const Model& model, const Traj& traj, const Phase& ph, double t, const Pose& eta,
                             LosState& los) {
  const double c = std::cos(eta(2)), s = std::sin(eta(2));
  const Reference r = traj.at(t);
  const HeadingReference h = heading_reference(ph.line_of_sight, traj, r, t, model.lookahead_s, ph.los_axis_rad, eta, los, false);
  return pose_rate(Twist(ph.M * control_law(model.Kp, r, h, eta, c, s)), c, s);
}

// The reconfiguration for the known health: a precomputed phase's, one built earlier in the run, or a new one.
inline const Reconfiguration& reconfiguration_for(const Model& model, const Vec4& Hhat, ReconfigurationCache& cache) {
  const Vec4 key = reconfiguration_key(model, Hhat);
  for (const Phase& ph : model.phases)
    if (ph.Hhat == key) return ph;
  for (const Reconfiguration& rc : cache.built)
    if (rc.Hhat == key) return rc;
  ++cache.builds;
  if (cache.built.size() < limits::kReconfigurationCacheSize) {
    cache.built.push_back(make_reconfiguration(model, key));
    return cache.built.back();
  }
  Reconfiguration& slot = cache.built[cache.next_evict];
  cache.next_evict = (cache.next_evict + 1) % cache.built.size();
  slot = make_reconfiguration(model, key);
  return slot;
}

// The health stage per sample: the true lambda at sample k (stuck wheels in `stuck`, with their speeds), and the
// reconfiguration for the known health, looked up again only when that changes.
inline const Reconfiguration& health_per_sample(const Model& model, std::int64_t k, State& st, Vec4& lambda,
                                                unsigned& stuck, Vec4& stuck_speed) {
  Vec4 Hhat;
  for (int w = 0; w < kWheels; ++w) {
    const WheelHealth h = wheel_health(model, w, k, false);
    lambda(w) = h.lambda;
    if (h.stuck) {
      stuck |= 1u << w;
      stuck_speed(w) = h.stuck_speed_rad_s;
    }
    Hhat(w) = model.stages.estimator ? estimated_health(model, st)(w) : wheel_health(model, w, k, true).lambda;
  }
  if (Hhat != st.Hhat) {
    if (st.Hhat(0) >= 0) ++st.log.reconfigurations;
    st.Hhat_rc = &reconfiguration_for(model, Hhat, st.cache);
    st.Hhat = Hhat;
    st.log.min_allocation_rank = std::min(st.log.min_allocation_rank, st.Hhat_rc->allocation_rank);
    st.log.line_of_sight_used = st.log.line_of_sight_used || st.Hhat_rc->line_of_sight;
  }
  return *st.Hhat_rc;
}

// Plug-in stages' answers, checked (plugin.hpp); out of line: the loop without them stays as it was.
Vec4 plugged_allocate(const Model& model, const Reconfiguration& rc, const Twist& xi_c, std::int64_t k, double t,
                      const Pose& eta_c, AllocatorState& st);
Twist plugged_control(const Model& model, const Reconfiguration& rc, std::int64_t k, double t, const Pose& eta_c,
                      const Reference& r, double psi_c, const Twist& xi_c_builtin);
// The wheels whose known health fell (the plug-in's alarms); the new known health is in st.plugin_Hhat.
unsigned plugged_estimate(const Model& model, std::int64_t k, State& st);

// The detector and the per-event records, on the measurements in st.omega_meas and st.tau_meas (the batch calls
// it with its lanes' own encoder readings). dyn: what the dynamic plant did over the step (nullptr on the
// kinematic plant).
inline void detect(const Model& model, std::int64_t k, const Vec4& lambda, State& st, const DynamicStep* dyn) {
  unsigned raised = 0;
  if (model.stages.estimator && k < model.steps) {
    if (dyn) {
      // The torque the PI loop asked for against the current, where the motor is not at its limit; then the lock test.
      raised = fdi_update(model.fdi, FdiChannel::torque, model.current_sigma_Nm, limits::kFdiDefaultMinExcitation_Nm,
                          model.dt_s, model.kin.B, dyn->tau_request_mean, st.tau_meas, ~dyn->request_clipped & 0xFu, k + 1,
                          st.fdi);
      raised |= fdi_lock_update(model.fdi_lock, model.dt_s, model.kin.B, st.tau_meas, st.omega_meas, k + 1, st.fdi);
    } else {
      // The mean command against the mean measured speed over each window (one sample by default without ticks).
      st.window_m += st.m;
      st.window_y += st.omega_meas;
      if (++st.window_n == model.fdi_window_steps) {
        const double n = static_cast<double>(st.window_n);
        raised = fdi_update(model.fdi_per_window, FdiChannel::speed, model.fdi_sigma_rad_s, model.fdi.min_excitation_rad_s,
                            model.dt_s, model.kin.B, Vec4(st.window_m / n), Vec4(st.window_y / n), 0xFu, k + 1, st.fdi);
        st.window_m.setZero();
        st.window_y.setZero();
        st.window_n = 0;
      }
    }
    if (model.estimator_plugin) [[unlikely]]  // after the built-in's update, which it sees
      raised = plugged_estimate(model, k, st);
  }
  for (std::size_t i = 0; i < model.events.size(); ++i) {
    const FaultEvent& e = model.events[i];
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
    for (std::size_t i = 0; i < model.events.size(); ++i)
      if (model.events[i].spec.wheel == w && model.events[i].k_on <= k) ev = static_cast<int>(i);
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

// The encoders (and on the dynamic plant the motor currents), then detect() (all after the step's actuation).
inline void sense_and_detect(const Model& model, std::int64_t k, const Vec4& omega, const Vec4& lambda, State& st,
                             const DynamicStep* dyn) {
  if (model.stages.sensors) st.omega_meas = measure_wheels(model.sensors, model.dt_s, omega, st.enc);
  if (model.stages.current_sensor && dyn && k < model.steps)
    st.tau_meas = measure_current(model.current_sigma_Nm, dyn->tau_motor_mean, st.current_rng);
  detect(model, k, lambda, st, dyn);
}

inline Vec4 allocate_stage(const Model& model, const Reconfiguration& rc, const Twist& xi_c, std::int64_t k, double t,
                           const Pose& eta_c, AllocatorState& st) {
  if (model.allocator_plugin) [[unlikely]]
    return plugged_allocate(model, rc, xi_c, k, t, eta_c, st);
  return allocate(rc.alloc, xi_c, st);
}

inline bool fail(State& st, std::int64_t k) {
  st.status = RunStatus::diverged;
  st.fail_step = k;
  return false;
}

}  // namespace detail

// The variant of the loop a model runs: the allocator and plant as a linear map or not, and the hold. The
// trajectory type and the integrator are the other two template choices.
template <bool kLinearMap, Hold kHold>
struct Variant {
  static constexpr bool linear_map = kLinearMap;
  static constexpr Hold hold = kHold;
  static_assert(kLinearMap || kHold == Hold::zero_order, "a continuous law needs the linear map");
};

// One sample (as MuJoCo's mj_step): the health at t_k, the error at t_k, the command, its allocation and the
// wheels, the sensors and the estimator, and, unless k is the last sample, the integration to t_{k+1}. Returns
// false when the run is over: the last sample, or a diverged state (then st.status says so).
template <class Traj, Integrator kIntegrator, class V, class Observer>
[[gnu::always_inline]] inline bool step(const Model& model, const Traj& traj, State& st, Observer& obs) {
  const std::int64_t k = st.k;
  const double dt = model.dt_s;
  const double t = static_cast<double>(k) * dt;
  // The heading's cos and sin first: the pose is the loop's critical path (step k + 1 needs step k's pose), the
  // reference and the metrics are not, and the earlier the call the more of them the CPU overlaps with it.
  const double c = std::cos(st.eta(2)), s = std::sin(st.eta(2));

  // Health: the precomputed phase, or H and Hhat evaluated now.
  Vec4 lambda;
  unsigned stuck = 0;
  Vec4 stuck_speed = Vec4::Zero();
  const Reconfiguration* rcp;
  const Phase* php = nullptr;
  unsigned known_dead;
  if (!V::linear_map && model.stages.health_per_sample) [[unlikely]] {
    rcp = &detail::health_per_sample(model, k, st, lambda, stuck, stuck_speed);
    known_dead = known_dead_mask(st.Hhat);
  } else {
    if (k == st.next_phase_k) [[unlikely]] {
      if constexpr (V::linear_map) {
        st.actuation.fold_phase(st.phase_peak_cmd, model.phases[st.phase].lambda, model.phases[st.phase].known_dead);
        st.phase_peak_cmd.setZero();
      }
      ++st.phase;
      st.next_phase_k =
          st.phase + 1 < model.phases.size() ? model.phases[st.phase + 1].k_begin : std::numeric_limits<std::int64_t>::max();
    }
    php = &model.phases[st.phase];
    rcp = php;
    lambda = php->lambda;
    known_dead = php->known_dead;
  }
  const Reconfiguration& rc = *rcp;

  // Reference and tracking error (metrics on the true pose).
  const Reference r = traj.at(t);
  Vec3 e;
  const Eigen::Array4d e4 = detail::tracking_error(r, st.eta, e);
  const double e_pose = pose_error_m(model.contacts, e, c, s);
  st.errors.add(e4, e_pose, k >= model.k_steady_begin);
  if (!(e4(3) <= limits::kDivergedError_m)) [[unlikely]]
    return detail::fail(st, k);

  // Pose sensor: the controller sees the measured pose; the plant moves with the true one.
  Pose eta_c = st.eta;
  double cc = c, sc = s;
  if (!V::linear_map && model.stages.pose_noise) [[unlikely]] {
    eta_c = measure_pose(model.sensors, st.eta, st.pose_rng);
    cc = std::cos(eta_c(2));
    sc = std::sin(eta_c(2));
  }

  // Guidance and control law.
  Twist xi_c;
  double psi_c;
  if (!V::linear_map && rc.unicycle) {
    const UnicycleCommand u = unicycle_command(
        UnicyclePlatform{model.unicycle, model.Kp, rc.axle, rc.alloc.A, model.actuators.max_speed_rad_s, model.actuators.speed_limited,
                         model.reference_stands_still},
        traj, UnicycleSample{r, t, eta_c, cc, sc}, st.uni);
    xi_c = u.xi_c;
    psi_c = u.psi_c_rad;
  } else {
    if constexpr (!V::linear_map) st.uni.engaged = false;
    const HeadingReference h =
        heading_reference(rc.line_of_sight, traj, r, t, model.lookahead_s, rc.los_axis_rad, eta_c, st.los, true);
    xi_c = control_law(model.Kp, r, h, eta_c, cc, sc);
    psi_c = h.psi_c_rad;
  }
  if (!V::linear_map && model.controller_plugin) [[unlikely]]
    xi_c = detail::plugged_control(model, rc, k, t, eta_c, r, psi_c, xi_c);

  // Allocator, actuators and plant.
  Vec4 qdot, omega;
  Twist xi;
  ActuatorFlags flags;
  Pose dyn_eta;  // dynamic plant: the pose at t_{k+1}
  DynamicState dyn_before;
  DynamicStep dyn_step;
  if constexpr (V::linear_map) {
    qdot = rc.alloc.A * xi_c;
    xi = Twist(php->M * xi_c);
    st.phase_peak_cmd = st.phase_peak_cmd.max(qdot.array().abs());  // omega = lambda qdot: folded per phase
    if (!php->delivers_exactly) [[unlikely]]  // else xi = xi_c up to rounding: the shortfall is 0 by construction
      st.actuation.add_shortfall(xi_c - xi);
    if constexpr (Observer::kWantsSamples) omega = lambda.cwiseProduct(qdot);
  } else if (model.stages.dynamic_plant) {
    // The dynamic plant: the command (clipped at the speed limit the allocator knows) drives the PI loops, and the
    // body and wheels integrate to t_{k+1} here; the integrator stage below takes the pose it reached.
    qdot = detail::allocate_stage(model, rc, xi_c, k, t, eta_c, st.alloc);
    Vec4 omega_c = qdot;
    if (model.actuators.speed_limited)
      for (int w = 0; w < kWheels; ++w) {
        const double lim = model.actuators.max_speed_rad_s(w);
        omega_c(w) = std::clamp(qdot(w), -lim, lim);
        if (std::abs(omega_c(w)) >= lim * (1.0 - limits::kSaturationRelTol)) flags.saturated |= 1u << w;
      }
    st.m = omega_c;
    if (k < model.steps) {
      dyn_eta = st.eta;
      if constexpr (Observer::kWantsSamples) dyn_before = st.dyn;  // the state at t_k, for the time series only
      // A wheel column_removal removed is switched off, so that it rolls free as that allocation assumes.
      const unsigned off = rc.alloc.method == Allocation::column_removal ? rc.alloc.locked : 0u;
      dyn_step = advance_dynamic(model.dyn, omega_c, lambda, stuck, stuck_speed, off, st.dyn, dyn_eta);
      st.dyn_stats.add(dyn_step, model.dyn.motor_steps * model.dyn.substeps);
      omega = dyn_step.omega_mean;
      xi = dyn_step.nu_mean;
    } else {
      if constexpr (Observer::kWantsSamples) dyn_before = st.dyn;
      dyn_step.tau_start.setConstant(std::numeric_limits<double>::quiet_NaN());  // no step from the last sample
      omega = st.dyn.omega;
      xi = st.dyn.nu;
    }
    st.actuation.add(qdot, omega, xi_c - xi, known_dead);
    if (model.stages.health_per_sample) [[unlikely]]
      detail::sense_and_detect(model, k, omega, lambda, st, &dyn_step);
  } else {
    qdot = detail::allocate_stage(model, rc, xi_c, k, t, eta_c, st.alloc);
    omega = actuate(model.actuators, dt, qdot, lambda, st.m, flags);
    if (stuck != 0) [[unlikely]]
      for (int w = 0; w < kWheels; ++w)
        if ((stuck >> w) & 1u) omega(w) = stuck_speed(w);  // a stuck wheel ignores its motor
    xi = body_twist(model.kin.B, omega);
    st.actuation.add(qdot, omega, xi_c - xi, known_dead);
    // Encoders and estimator.
    if (model.stages.health_per_sample) [[unlikely]]
      detail::sense_and_detect(model, k, omega, lambda, st, nullptr);
  }

  if constexpr (Observer::kWantsSamples)
    obs.sample(Sample{k, t, st.eta, r.eta_d, e, e4(3), e_pose, psi_c, xi_c, qdot, omega, lambda, rc.Hhat, known_dead,
                      flags.saturated, rc.line_of_sight, !V::linear_map && rc.unicycle,
                      model.stages.sensors ? &eta_c : nullptr, model.stages.sensors ? &st.omega_meas : nullptr,
                      model.stages.estimator ? &st.fdi : nullptr,
                      model.stages.dynamic_plant ? &dyn_before : nullptr, model.stages.dynamic_plant ? &dyn_step : nullptr,
                      model.stages.current_sensor ? &st.tau_meas : nullptr});
  if (k == model.steps) return false;
  if constexpr (!V::linear_map) st.actuation.add_flags(flags.saturated, flags.rate_limited, known_dead);

  // Integrator.
  if constexpr (V::hold == Hold::continuous && kIntegrator == Integrator::rk4) {
    const Vec3 k1 = pose_rate(xi, c, s);
    const Vec3 k2 = detail::closed_loop_rate(model, traj, *php, t + 0.5 * dt, Pose(st.eta + 0.5 * dt * k1), st.los);
    const Vec3 k3 = detail::closed_loop_rate(model, traj, *php, t + 0.5 * dt, Pose(st.eta + 0.5 * dt * k2), st.los);
    const Vec3 k4 = detail::closed_loop_rate(model, traj, *php, t + dt, Pose(st.eta + dt * k3), st.los);
    st.eta += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  } else if (!V::linear_map && model.stages.dynamic_plant) {
    st.eta = dyn_eta;
  } else {
    st.eta = step_held_twist<kIntegrator>(st.eta, xi, dt, c, s);  // Euler: the same for both holds
  }
  ++st.k;
  if (detail::diverged(st.eta)) return detail::fail(st, st.k);
  return true;
}

// What the run did, from its final state.
RunResult run_result(const Model& model, const State& st);

namespace detail {

// The one step loop. Flattened: everything step() calls that the compiler can see is inlined into it (GCC 12
// otherwise leaves Eigen's small products as calls once the step has grown: 22 instructions a step). Not under
// the sanitizers, where a flattened loop takes minutes per file to compile and speed does not matter.
template <class Traj, Integrator kIntegrator, class V, class Observer>
FTCSIM_FLATTEN RunResult run(const Model& model, const Traj& traj, Observer& obs) {
  State st = initial_state(model);
  while (step<Traj, kIntegrator, V>(model, traj, st, obs)) {
  }
  return run_result(model, st);
}

template <class Traj, class V, class Observer>
RunResult run(const Model& model, const Traj& traj, Observer& obs) {
  return model.integrator == Integrator::euler ? run<Traj, Integrator::euler, V>(model, traj, obs)
                                           : run<Traj, Integrator::rk4, V>(model, traj, obs);
}

}  // namespace detail

// Runs the model; the observer sees every sample when Observer::kWantsSamples.
template <class Observer>
RunResult simulate(const Model& model, Observer& obs) {
  return std::visit(
      [&](const auto& traj) {
        using T = std::decay_t<decltype(traj)>;
        if (!model.stages.linear_map) return detail::run<T, Variant<false, Hold::zero_order>>(model, traj, obs);
        // Euler integrates the same under both holds: one instantiation serves both.
        if (model.stages.hold == Hold::continuous || model.integrator == Integrator::euler)
          return detail::run<T, Variant<true, Hold::continuous>>(model, traj, obs);
        return detail::run<T, Variant<true, Hold::zero_order>>(model, traj, obs);
      },
      model.trajectory);
}

// Summary only.
RunResult simulate(const Model& model);

}  // namespace ftcsim

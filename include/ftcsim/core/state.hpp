// The per-run mutable state (as MuJoCo's mjData): small, and separate from the immutable Model.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "ftcsim/core/actuators.hpp"
#include "ftcsim/core/dynamics.hpp"
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/fdi.hpp"
#include "ftcsim/core/random.hpp"
#include "ftcsim/core/sensors.hpp"
#include "ftcsim/core/guidance.hpp"
#include "ftcsim/core/metrics.hpp"
#include "ftcsim/core/model.hpp"

namespace ftcsim {

// What the fault detection did in one run, classified against the true fault events (bookkeeping of the
// simulator; the controller never sees it).
struct FdiLog {
  bool active{false};                       // health estimated
  std::vector<std::int64_t> detected;       // per event: sample of the alarm that detected it, or -1
  std::vector<double> onset_speed_rad_s;    // per event: |m| of its wheel at the onset sample (NaN: never acted)
  std::vector<double> estimate_at_check;    // per event: lambda_hat of its wheel kFdiEstimateCheck_s after onset
  std::vector<double> lambda_at_check;      // and the true lambda then
  std::vector<FdiAlarm> false_alarms;       // alarms on a wheel without a fault in effect (first few)
  std::int64_t false_alarm_count{0};
  std::int64_t repeat_alarms{0};            // further alarms while a detected event is in effect
  std::int64_t reconfigurations{0};         // changes of Hhat after the first sample (each a new allocation)
  int min_allocation_rank{3};
  bool line_of_sight_used{false};
};

// Reconfigurations built during a run for known healths that no precomputed phase has, kept so that an Hhat seen
// before (an intermittent fault, an estimate that returns) is never rebuilt. Bounded: a ramp's Hhat changes at every
// sample and never repeats, so the oldest entry gives way (docs/model.md, "One step").
struct ReconfigurationCache {
  std::vector<Reconfiguration> built;  // in the order built, at most limits::kReconfigurationCacheSize
  std::size_t next_evict{0};           // the entry the next build replaces once the cache is full
  std::int64_t builds{0};              // make_reconfiguration calls in this run
};

struct State {
  // Clock and phase.
  std::int64_t k{0};                 // current sample index; t_k = k dt
  std::size_t phase{0};              // index into Model::phases of the phase at sample k (precomputed health)
  std::int64_t next_phase_k{0};      // first sample of the next phase (INT64_MAX: none)
  // Plant.
  Pose eta;                          // pose [m, m, rad], 3 x 1
  Vec4 m{Vec4::Zero()};              // motor speeds before the wheel health [rad/s], 4 x 1 (dynamic: the command)
  DynamicState dyn;                  // the dynamic plant: body twist, wheel speeds, PI loops (starts at rest)
  DynamicAccumulator dyn_stats;      // its per-run figures
  // Guidance and control law.
  LosState los;                      // held LOS heading [rad]
  UnicycleState uni;                 // engagement, forward-axis sign and capture of the unicycle law
  // Allocator.
  AllocatorState alloc;              // wls warm start [rad/s], working set, counters
  // Health per sample (Model::stages.health_per_sample only).
  // The reconfiguration for the current Hhat: into Model::phases or into `cache` below, so a copy of a State
  // mid-run would still point into the original's cache (start copies from initial_state).
  const Reconfiguration* Hhat_rc{nullptr};
  Vec4 Hhat{Vec4::Constant(-1.0)};   // the known health Hhat_rc was chosen for [-], 4 x 1; -1: none yet
  ReconfigurationCache cache;        // reconfigurations beyond Model::phases
  // Sensors and estimator.
  EncoderState enc;                  // wheel angles [rad], tick counts, one RNG stream per encoder
  Rng pose_rng;                      // the pose sensor's stream
  Vec4 omega_meas{Vec4::Zero()};     // the last encoder measurement [rad/s], 4 x 1
  Rng current_rng[kWheels];          // the motor-current sensors' streams (dynamic plant)
  Vec4 tau_meas{Vec4::Zero()};       // the last motor-current measurement, as torque [N m], 4 x 1
  FdiState fdi;                      // CUSUM and RLS per wheel, the Hhat they give
  Vec4 plugin_Hhat{Vec4::Ones()};    // an estimator plug-in's known health [-] (it replaces fdi.Hhat), 4 x 1
  Vec4 window_m{Vec4::Zero()}, window_y{Vec4::Zero()};  // sums of m and omega_meas over the speed residual's window [rad/s]
  int window_n{0};                   // samples in those sums
  FdiLog log;                        // detections against the true events (bookkeeping, not seen by the controller)
  // Metrics.
  ErrorAccumulator errors;           // tracking-error statistics [m, m, rad, m]
  ActuationAccumulator actuation;    // wheel-speed, saturation and shortfall statistics
  Eigen::Array4d phase_peak_cmd{Eigen::Array4d::Zero()};  // linear map: peak |k| in the current phase [rad/s]
  // End of the run.
  RunStatus status{RunStatus::ok};
  std::int64_t fail_step{-1};        // sample at which the run diverged, or -1
};

// The known health the estimator gives: the built-in detector's, or a plug-in's.
inline const Vec4& estimated_health(const Model& model, const State& st) {
  return model.estimator_plugin ? st.plugin_Hhat : st.fdi.Hhat;
}

// The state at t = 0: the model's initial pose, motors at rest, the random streams of `seed` (docs/fdi.md).
inline State initial_state(const Model& model, std::uint64_t seed) {
  State st;
  st.eta = model.eta0;
  st.los.held_rad = model.eta0(2);
  st.next_phase_k = model.phases.size() > 1 ? model.phases[1].k_begin : std::numeric_limits<std::int64_t>::max();
  if (model.stages.health_per_sample) {
    for (int w = 0; w < kWheels; ++w) st.enc.rng[w] = Rng(seed, kStreamEncoder0 + static_cast<std::uint64_t>(w));
    st.pose_rng = Rng(seed, kStreamPose);
    if (model.stages.current_sensor)
      for (int w = 0; w < kWheels; ++w) st.current_rng[w] = Rng(seed, kStreamCurrent0 + static_cast<std::uint64_t>(w));
    st.log.active = model.health_mode == HealthMode::estimated;
    st.log.onset_speed_rad_s.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.estimate_at_check.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.lambda_at_check.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.detected.assign(model.events.size(), -1);
  }
  return st;
}

// ... with the scenario's seed (simulation.seed).
inline State initial_state(const Model& model) { return initial_state(model, model.seed); }

}  // namespace ftcsim

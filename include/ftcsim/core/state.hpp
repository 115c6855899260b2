// The per-run mutable state (as MuJoCo's mjData): small, and separate from the immutable Model.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "ftcsim/core/actuators.hpp"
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
  std::int64_t reconfigurations{0};         // allocation rebuilds for a new Hhat (after the first)
  int min_allocation_rank{3};
  bool line_of_sight_used{false};
};

struct State {
  std::int64_t k{0};        // current sample index; t_k = k dt
  std::size_t phase{0};     // index into Model::phases of the phase at sample k
  Vec3 eta{Vec3::Zero()};   // pose [m, m, rad]
  Vec4 m{Vec4::Zero()};     // motor speeds before the wheel health [rad/s], 4 x 1
  LosState los;             // held LOS heading [rad]
  UnicycleState uni;        // engagement, forward-axis sign and capture of the unicycle law
  AllocatorState alloc;     // warm start, working set and counters of the allocator
  ErrorAccumulator errors;  // tracking-error statistics
  ActuationAccumulator actuation;  // wheel-speed, saturation and shortfall statistics
  // The health stage (Model::dynamic_health only).
  Phase dyn;              // allocation and guidance for the known health dyn_known
  Vec4 dyn_known{Vec4::Constant(-1.0)};  // -1: not built yet
  FdiState fdi;
  EncoderState enc;
  Rng pose_rng;
  Vec4 omega_meas{Vec4::Zero()};  // the last encoder measurement [rad/s]
  FdiLog log;
};

// The state at t = 0: the model's initial pose, motors at rest.
inline State initial_state(const Model& model) {
  State st;
  st.eta = model.eta0;
  st.los.held_rad = model.eta0(2);
  if (model.dynamic_health) {
    for (int w = 0; w < kWheels; ++w) st.enc.rng[w] = Rng(model.seed, kStreamEncoder0 + static_cast<std::uint64_t>(w));
    st.pose_rng = Rng(model.seed, kStreamPose);
    st.log.active = model.health_mode == HealthMode::estimated;
    st.log.onset_speed_rad_s.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.estimate_at_check.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.lambda_at_check.assign(model.events.size(), std::numeric_limits<double>::quiet_NaN());
    st.log.detected.assign(model.events.size(), -1);
  }
  return st;
}

}  // namespace ftcsim

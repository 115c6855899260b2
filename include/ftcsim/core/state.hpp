// The per-run mutable state (as MuJoCo's mjData): small, and separate from the immutable Model.
#pragma once
#include <cstddef>
#include <cstdint>

#include "ftcsim/core/actuators.hpp"
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/guidance.hpp"
#include "ftcsim/core/metrics.hpp"
#include "ftcsim/core/model.hpp"

namespace ftcsim {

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
};

// The state at t = 0: the model's initial pose, motors at rest.
inline State initial_state(const Model& model) {
  State st;
  st.eta = model.eta0;
  st.los.held_rad = model.eta0(2);
  return st;
}

}  // namespace ftcsim

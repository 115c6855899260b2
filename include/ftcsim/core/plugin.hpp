// Plug-in stages: a user's allocator called by the one step loop in place of the built-in one (docs/python.md,
// "Plug-in stages", and its "From C++"). The core calls it and checks what it returns; the caller (the Python
// module, or a C++ program against ftcsim::core) implements it.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ftcsim/core/types.hpp"

namespace ftcsim {

struct AllocationProblem;
struct AllocatorState;

// What the built-in allocator receives at step k, and the built-in's own answer on request.
struct AllocatorCall {
  std::int64_t k;               // the step
  double t_s;                   // its time t_k [s]
  const Twist& xi_c;            // the twist command of eq. (12) [m/s, m/s, rad/s], body frame
  const Mat34& BH;              // B Hhat: the twist each wheel speed makes, as the controller knows the health
                                // [m/rad; m/rad; rad/rad]
  const Vec4& Hhat;             // the known health (diag of Hhat) [-]
  const Vec4& qdot_max_rad_s;   // the speed bounds the allocator must respect: 0 for a wheel known dead, inf unlimited
  const Pose& eta;              // the pose the controller sees [m, m, rad]
  const AllocationProblem& problem;  // the built-in method's tables, for builtin()
  AllocatorState& state;             // its warm start
  // The built-in allocator's wheel speeds for this step [rad/s]; advances its warm start as the built-in does.
  Vec4 builtin() const;
};

class AllocatorPlugin {
 public:
  virtual ~AllocatorPlugin() = default;
  // The commanded wheel speeds qdot [rad/s], wheel order 1..4. Called once a step, from the thread that runs the
  // model; may throw (the run stops with the exception).
  virtual Vec4 allocate(const AllocatorCall& call) = 0;
};

// A plug-in stage failed or returned something unusable: the run stopped at step k (t_s), nothing was written.
class StageError : public std::runtime_error {
 public:
  StageError(std::string stage, std::int64_t k, double t_s, const std::string& what);
  const std::string& stage() const { return stage_; }
  std::int64_t k() const { return k_; }
  double t_s() const { return t_s_; }

 private:
  std::string stage_;
  std::int64_t k_;
  double t_s_;
};

}  // namespace ftcsim

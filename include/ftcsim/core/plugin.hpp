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

// What the built-in control law receives at step k, and its answer (eq. 12, LOS or the unicycle law).
struct ControllerCall {
  std::int64_t k;
  double t_s;
  const Pose& eta;            // the pose the controller sees [m, m, rad], inertial frame
  const Pose& eta_d;          // reference pose at t_k [m, m, rad]
  const Vec3& eta_d_dot;      // its rate [m/s, m/s, rad/s]
  double psi_c_rad;           // the heading reference the built-in used (LOS or the trajectory's) [rad]
  const Vec4& Hhat;           // the known health [-]
  const Mat34& BH;            // B Hhat [m/rad; m/rad; rad/rad]
  const Twist& xi_c_builtin;  // the built-in law's twist command [m/s, m/s, rad/s], body frame
};

class ControllerPlugin {
 public:
  virtual ~ControllerPlugin() = default;
  // The twist command xi_c [u m/s, v m/s, r rad/s], body frame, that the allocator then distributes.
  virtual Twist control(const ControllerCall& call) = 0;
};

// What the built-in detector receives after the step from t_k (health estimated), and its own answer.
struct EstimatorCall {
  std::int64_t k;                // the step just taken: the answer is the known health from sample k + 1
  double t_s;                    // t_k [s]
  double dt_s;                   // the step [s]
  const Vec4& m;                 // the motor speeds the controller commanded over it, after lag and limits [rad/s]
  const Vec4& omega_meas;        // the encoders' mean speeds over it [rad/s]
  const Vec4& tau_meas;          // the motor currents as torque [N m] (dynamic plant with current sensors; else NaN)
  const Mat34& B;                // the kinematic matrix of eq. (7) [m/rad; m/rad; rad/rad]
  const Vec4& Hhat;              // the known health the step used [-]
  const Vec4& Hhat_builtin;      // the built-in detector's known health after this step [-]
  const Vec4& lambda_hat_builtin;  // its RLS estimates [-]
};

class EstimatorPlugin {
 public:
  virtual ~EstimatorPlugin() = default;
  // The known health Hhat from sample k + 1, each in [0, 1]. A wheel whose value falls below the one it had
  // is an alarm (docs/python.md, "Plug-in stages").
  virtual Vec4 estimate(const EstimatorCall& call) = 0;
};

// The plug-ins a run uses; null: the built-in stage.
struct Plugins {
  AllocatorPlugin* allocator{nullptr};
  ControllerPlugin* controller{nullptr};
  EstimatorPlugin* estimator{nullptr};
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

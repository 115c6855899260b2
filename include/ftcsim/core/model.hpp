// The model: a validated, immutable description of one run (as MuJoCo's mjModel). Everything the step loop
// needs, with the allocation problem of each health phase computed once.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ftcsim/core/actuators.hpp"
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/scenario.hpp"
#include "ftcsim/core/underactuated.hpp"
#include "ftcsim/core/unicycle.hpp"

namespace ftcsim {

// A stretch of samples over which the true health H and the known health Hhat are constant.
struct Phase {
  std::int64_t k_begin{0};  // first sample of the phase
  double t_begin_s{0.0};
  Vec4 lambda{Vec4::Ones()};        // true health, diag of H (eq. 10)
  Vec4 lambda_known{Vec4::Ones()};  // health the controller knows, diag of Hhat
  AllocationProblem alloc;          // allocation for Hhat and the speed limits; alloc.A is the linear map
  Mat3 M{Mat3::Identity()};         // fast path: achieved body twist xi = B H A xi_c
  bool delivers_exactly{true};      // |M - I| <= kExactTwistTol: xi = xi_c, the shortfall is 0 (fast path)
  int allocation_rank{3};           // rank of B (pinv) or of B Hhat (the other methods)
  int effective_rank{3};            // rank of B H A
  bool line_of_sight{false};        // LOS heading guidance active
  double los_axis_rad{0.0};         // body angle of the axis LOS points at the aim (0: body +x) [rad]
  bool unicycle{false};             // the unicycle law replaces eq. (12) (guidance unicycle, rank(B Hhat) = 2)
  VirtualAxle axle;                 // constraint and virtual axle of B Hhat (mode full when rank 3)
};

// A problem that does not stop the run, e.g. an onset after the end.
struct Warning {
  std::string key;
  std::string message;
};

struct Model {
  Kinematics kin;
  Trajectory trajectory;
  Vec3 Kp{2, 2, 2};  // diagonal gain [1/s]
  Integrator integrator{Integrator::euler};
  double dt_s{0.001};
  std::int64_t steps{0};           // N; samples are k = 0..N
  std::int64_t k_steady_begin{0};  // first sample of the steady-state window
  double lookahead_s{0.0};
  Vec3 eta0{Vec3::Zero()};
  UnicycleGains unicycle;     // gains of guidance unicycle
  bool reference_stands_still{false};  // a set-point (or a line at zero velocity): the polar law and the capture
  ActuatorModel actuators;    // ideal unless a limit or a lag is set
  AllocationSpec allocation;  // as the scenario asks; each phase's alloc.method is the one in effect
  // Ideal actuators and no unicycle phase: every method is a fixed linear map per phase, and the precomputed
  // loop runs.
  bool fast_path{true};
  std::vector<Phase> phases;  // sorted by k_begin, phases[0].k_begin == 0
  std::vector<Warning> warnings;
};

// Validates the scenario (throws ScenarioError naming the key) and builds the model.
Model make_model(const Scenario& s);

}  // namespace ftcsim

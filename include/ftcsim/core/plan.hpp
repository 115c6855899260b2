// A validated, immutable run plan: everything the step loop needs, with the allocation matrices of
// each health phase computed once.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/scenario.hpp"

namespace ftcsim {

// A stretch of samples over which the true health H and the known health Hhat are constant.
struct Phase {
  std::int64_t k_begin{0};  // first sample of the phase
  double t_begin_s{0.0};
  Vec4 lambda{Vec4::Ones()};        // true health, diag of H (eq. 10)
  Vec4 lambda_known{Vec4::Ones()};  // health the controller knows, diag of Hhat
  Mat43 A{Mat43::Zero()};           // allocation k = A xi_c: B^+ (pinv) or (B Hhat)^+ (weighted_pinv, eq. 11)
  Mat3 M{Mat3::Identity()};         // achieved body twist xi = B H A xi_c
  int allocation_rank{3};           // rank of B (pinv) or of B Hhat (weighted_pinv)
  int effective_rank{3};            // rank of B H A
  bool line_of_sight{false};        // LOS heading guidance active
};

// A problem that does not stop the run, e.g. an onset after the end.
struct Warning {
  std::string key;
  std::string message;
};

struct Plan {
  Kinematics kin;
  Trajectory trajectory;
  Vec3 Kp{2, 2, 2};  // diagonal gain [1/s]
  Integrator integrator{Integrator::euler};
  double dt_s{0.001};
  std::int64_t steps{0};           // N; samples are k = 0..N
  std::int64_t k_steady_begin{0};  // first sample of the steady-state window
  double lookahead_s{0.0};
  Vec3 eta0{Vec3::Zero()};
  std::vector<Phase> phases;   // sorted by k_begin, phases[0].k_begin == 0
  std::vector<Warning> warnings;
};

// Validates the scenario (throws ScenarioError naming the key) and builds the plan.
Plan make_plan(const Scenario& s);

}  // namespace ftcsim

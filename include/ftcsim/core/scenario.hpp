// A scenario as plain data: what the YAML file says, with every default explicit.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ftcsim/core/trajectory.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

enum class Allocation { pinv, weighted_pinv };
enum class Guidance { automatic, none, line_of_sight };
enum class Integrator { euler, rk4 };

struct RobotSpec {
  double wheel_radius_m{0.05};  // a
  double half_length_m{0.30};   // L
  double half_width_m{0.20};    // d
  // Either a preset 1..4 or explicit roller angles; configuration == 0 means the angles are used.
  int configuration{1};
  std::array<double, 4> roller_angles_deg{45, -45, 45, -45};
};

struct FaultSpec {
  int wheel{0};         // 0-based wheel index
  double health{0.0};   // lambda in [0, 1]; 0 = dead
  double onset_s{0.0};  // lambda applies from the first sample t_k >= onset
};

struct ControllerSpec {
  Allocation allocation{Allocation::weighted_pinv};
  Vec3 gain{2, 2, 2};  // diagonal of Kp [1/s]
  bool gain_is_scalar{true};
  Guidance guidance{Guidance::automatic};
  double detection_delay_s{0.0};
  double lookahead_s{0.0};  // LOS aims at the reference point at t + lookahead
};

struct SimulationSpec {
  double dt_s{0.001};
  double duration_s{0.0};
  Integrator integrator{Integrator::euler};
  std::optional<double> steady_window_s;  // default: 10 % of duration
};

struct Scenario {
  std::string name;
  RobotSpec robot;
  std::vector<FaultSpec> faults;
  ControllerSpec controller;
  Trajectory trajectory{Setpoint{}};
  std::optional<Vec3> initial_pose;  // default: reference pose at t = 0
  SimulationSpec simulation;
};

const char* to_string(Allocation a);
const char* to_string(Guidance g);
const char* to_string(Integrator i);
const char* to_string(HeadingMode h);
const char* trajectory_type(const Trajectory& t);

}  // namespace ftcsim

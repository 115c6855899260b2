// A scenario as plain data: what the YAML file says, with every default explicit.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/dynamics.hpp"
#include "ftcsim/core/fdi.hpp"
#include "ftcsim/core/guidance.hpp"
#include "ftcsim/core/integrator.hpp"
#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/reference.hpp"
#include "ftcsim/core/sensors.hpp"
#include "ftcsim/core/types.hpp"
#include "ftcsim/core/unicycle.hpp"

namespace ftcsim {

// A per-wheel actuator parameter given as one number or as a list of four.
struct PerWheel {
  Vec4 value;
  bool per_wheel{false};  // written as a list of 4
};

struct RobotSpec {
  double wheel_radius_m{limits::kDefaultWheelRadius_m};  // a [m]
  double half_length_m{limits::kDefaultHalfLength_m};    // L [m]
  double half_width_m{limits::kDefaultHalfWidth_m};      // d [m]
  // Either a preset 1..4 or explicit roller angles; configuration == 0 means the angles are used.
  int configuration{1};
  std::array<double, 4> roller_angles_deg{preset_roller_angles_deg(1)};
  PerWheel max_wheel_speed_rad_s{Vec4::Constant(kUnlimited)};          // omega_max; inf: unlimited
  PerWheel max_wheel_acceleration_rad_s2{Vec4::Constant(kUnlimited)};  // |m'| limit; inf: unlimited
  PerWheel motor_time_constant_s{Vec4::Zero()};                        // tau; 0: no lag
};

// How a fault event changes its wheel (docs/fdi.md, "Fault profiles").
// locked and free_rolling are the physical faults of the dynamic plant (docs/dynamics.md, "Faults"): a braked
// wheel (stuck at 0 rad/s, also in the kinematic plant) and an unpowered one (torque 0; dynamic plant only).
enum class FaultKind { step, ramp, intermittent, stuck, locked, free_rolling };
inline constexpr EnumName<FaultKind> kFaultKindNames[] = {{"step", FaultKind::step}, {"ramp", FaultKind::ramp}, {"intermittent", FaultKind::intermittent}, {"stuck", FaultKind::stuck}, {"locked", FaultKind::locked}, {"free_rolling", FaultKind::free_rolling}};
inline constexpr const char* to_string(FaultKind v) { return name_of(kFaultKindNames, v); }
// The wheel turns at a prescribed speed (stuck; locked at 0), whatever its motor does.
inline constexpr bool is_stuck(FaultKind k) { return k == FaultKind::stuck || k == FaultKind::locked; }
// The event has a health level lambda (free_rolling: 0, the motor's torque is gone).
inline constexpr bool has_health(FaultKind k) { return !is_stuck(k); }

// One fault event. A wheel may have several, in time order; each acts until the wheel's next event.
struct FaultSpec {
  int wheel{0};         // 0-based wheel index
  double health{0.0};   // lambda in [0, 1]; 0 = dead (not used by stuck)
  double onset_s{0.0};  // the event starts at the first sample t_k >= onset
  FaultKind kind{FaultKind::step};
  double duration_s{0.0};  // ramp: lambda moves linearly from the previous level to health over this [s]
  double period_s{0.0};    // intermittent: the fault is on for duty * period at the start of every period [s]
  double duty{0.0};        // intermittent: fraction on, in (0, 1)
  double stuck_speed_rad_s{0.0};  // stuck: the wheel delivers this speed whatever it is commanded [rad/s]
  // Random draws (docs/fdi.md, "Random streams"): onset or health uniform on [a, b], drawn from the seed.
  std::optional<Vec2> onset_uniform_s{};
  std::optional<Vec2> health_uniform{};
  std::optional<double> detection_delay_s{};  // health delayed: this event's delay (default: the controller's)
  // health true or delayed: the health Hhat the controller is told from the known onset (default: lambda, 0 for
  // stuck, locked and free_rolling); to study which health an allocator should know (docs/dynamics.md).
  std::optional<double> known_health{};
};

// The health the controller knows.
enum class HealthMode { true_health, delayed, estimated };
inline constexpr EnumName<HealthMode> kHealthModeNames[] = {{"true", HealthMode::true_health}, {"delayed", HealthMode::delayed}, {"estimated", HealthMode::estimated}};
inline constexpr const char* to_string(HealthMode v) { return name_of(kHealthModeNames, v); }

struct ControllerSpec {
  Allocation allocation{Allocation::weighted_pinv};
  Desaturation desaturation{Desaturation::none};
  std::optional<WlsParams> wls;  // absent: the defaults; given only with allocation wls
  Vec3 gain{2, 2, 2};  // diagonal of Kp [1/s]
  bool gain_is_scalar{true};
  Guidance guidance{Guidance::automatic};
  std::optional<LosAxis> los_axis;  // absent: body_x; given only with guidance auto or line_of_sight
  std::optional<UnicycleGains> unicycle;  // absent: the defaults; given only with guidance unicycle
  std::optional<HealthMode> health;  // absent: true, or delayed when detection_delay_s > 0 (the old form)
  double detection_delay_s{0.0};  // health delayed: the default delay of every fault event [s]
  std::optional<FdiParams> fdi;  // absent: the defaults; given only with health estimated
  double lookahead_s{0.0};  // LOS aims at the reference point at t + lookahead
  std::optional<Hold> hold;  // default: continuous where the allocation is a fixed linear map, else zero_order
};

struct SimulationSpec {
  double dt_s{0.001};
  double duration_s{0.0};
  Integrator integrator{Integrator::euler};
  std::optional<std::uint64_t> seed;  // every random stream derives from it (docs/fdi.md); absent: 0, warned
  std::optional<double> steady_window_s;  // default: kDefaultSteadyWindowFraction of the duration
  double steady_window_or_default() const {
    return steady_window_s.value_or(limits::kDefaultSteadyWindowFraction * duration_s);
  }
};

struct Scenario {
  std::string name;
  RobotSpec robot;
  std::vector<FaultSpec> faults;
  ControllerSpec controller;
  Trajectory trajectory{Setpoint{}};
  std::optional<Pose> initial_pose;  // default: reference pose at t = 0
  SensorSpec sensors;                // absent: ideal, noiseless
  std::optional<PlantSpec> plant;    // absent: the kinematic plant (docs/dynamics.md)
  SimulationSpec simulation;
};

}  // namespace ftcsim

// A scenario field as the core names it: an id and up to three list indices. The core knows no file format;
// io/format/fields.cpp turns a Field into the key path of the file and renders hints and mentions.
#pragma once
#include <array>
#include <cstdint>

namespace ftcsim {

// One id per field a check can name. Indices: a fault's number, a list entry, a vector component.
enum class FieldId : std::uint8_t {
  none,
  robot,
  robot_wheel_radius,
  robot_half_length,
  robot_half_width,
  robot_configuration,
  robot_roller_angles_deg,
  robot_max_wheel_speed,
  robot_max_wheel_acceleration,
  robot_motor_time_constant,
  faults,
  fault_wheel,  // index: the fault
  fault_health,
  fault_health_uniform,
  fault_onset,
  fault_onset_uniform,
  fault_duration,
  fault_period,
  fault_duty,
  fault_speed,
  fault_detection_delay,
  controller_allocation,
  controller_desaturation,
  controller_wls,
  controller_wls_gamma,
  controller_wls_twist_weight,
  controller_wls_max_iterations,
  controller_gain,
  controller_guidance,
  controller_los_axis,
  controller_unicycle,
  controller_unicycle_k_x,
  controller_unicycle_k_y,
  controller_unicycle_k_theta,
  controller_unicycle_k_psi,
  controller_unicycle_polar_gamma,
  controller_unicycle_polar_k,
  controller_unicycle_polar_h,
  controller_unicycle_capture_radius,
  controller_health,
  controller_detection_delay,
  controller_fdi,
  controller_fdi_cusum_drift,
  controller_fdi_cusum_threshold,
  controller_fdi_forgetting,
  controller_fdi_min_excitation,
  controller_fdi_hysteresis,
  controller_fdi_hold,
  controller_fdi_dead_health,
  controller_lookahead,
  controller_hold,
  trajectory,
  trajectory_file,
  trajectory_samples,
  trajectory_target,
  trajectory_center,
  trajectory_radius,
  trajectory_period,
  trajectory_speed,
  trajectory_phase_rad,
  trajectory_heading,
  trajectory_heading_rad,
  trajectory_start,
  trajectory_velocity,
  trajectory_points,
  trajectory_max_speed,
  trajectory_max_acceleration,
  trajectory_blend_radius,
  trajectory_amplitude,
  initial_pose,
  sensors,
  sensors_encoders,
  sensors_encoders_noise,
  sensors_encoders_ticks_per_revolution,
  sensors_pose_noise_xy,
  sensors_pose_noise_psi,
  simulation_dt,
  simulation_duration,
  simulation_seed,
  simulation_steady_window,
  fault_type,
  simulation_integrator,
  plant,
  plant_type,
  plant_mass,
  plant_yaw_inertia,
  plant_com_offset,
  plant_wheel_inertia,
  plant_wheel_damping,
  plant_friction,
  plant_slip_velocity,
  plant_rolling_resistance,
  plant_substeps,
  plant_motor,
  plant_motor_stall_torque,
  plant_motor_free_speed,
  plant_motor_max_torque,
  plant_motor_kp,
  plant_motor_ki,
  plant_motor_period,
  fault_known_health,
  plant_wheel_radius,
  sensors_current,
  sensors_current_noise,
  controller_fdi_window,
  count_,  // not a field: the number of ids
};

struct Field {
  FieldId id{FieldId::none};
  std::array<std::int64_t, 3> index{-1, -1, -1};  // -1: unused; the used ones first

  constexpr Field() = default;
  constexpr Field(FieldId f) : id(f) {}  // NOLINT(google-explicit-constructor): a bare id is a field
  constexpr Field(FieldId f, std::int64_t i) : id(f), index{i, -1, -1} {}
  // The same field one level down: its entry i.
  constexpr Field at(std::int64_t i) const {
    Field f = *this;
    for (auto& x : f.index)
      if (x < 0) {
        x = i;
        break;
      }
    return f;
  }
  friend constexpr bool operator==(const Field&, const Field&) = default;
};

// A likely slip that io spells out after the problem ("did you mean ...?"); the text is the file format's.
enum class HintKind : std::uint8_t {
  none,
  fraction_not_percent,  // a health of 30 meant 0.3
  metres_not_millimetres,  // a size of 47.5 meant 0.0475 m
  rad_s_not_rpm,  // a speed limit of 3000 meant 3000 rpm = 314 rad/s
  seconds_not_milliseconds,  // a time constant of 50 meant 50 ms = 0.05 s
};
struct Hint {
  HintKind kind{HintKind::none};
  double value{0};  // the value as given
};

}  // namespace ftcsim

#include "ftcsim/core/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/core/random.hpp"

namespace ftcsim {

namespace {

using std::isfinite;

void require_finite(Field key, double v) {
  if (!isfinite(v)) throw ScenarioError(key, "must be a finite number", format_number(v), "a finite number");
}
void require_positive(Field key, double v) {
  require_finite(key, v);
  if (!(v > 0)) throw ScenarioError(key, "must be positive", format_number(v), "a number > 0");
}
void require_nonnegative(Field key, double v) {
  require_finite(key, v);
  if (v < 0) throw ScenarioError(key, "must not be negative", format_number(v), "a number >= 0");
}
void require_finite(Field key, const Vec2& v) {
  for (int i = 0; i < 2; ++i) require_finite(key.at(i), v(i));
}

// First sample k with k*dt >= t (within a tiny slack so that 20.0 / 0.001 lands on k = 20000).
std::int64_t first_sample_at_or_after(double t_s, double dt_s) {
  if (t_s <= 0) return 0;
  const double k = std::ceil(t_s / dt_s - limits::kOnsetSlack_steps);
  return k < static_cast<double>(limits::kNeverSample) ? static_cast<std::int64_t>(k) : limits::kNeverSample;
}

void validate_trajectory(const Trajectory& tr) {
  std::visit(
      [](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Setpoint>) {
          for (int i = 0; i < 3; ++i) require_finite(Field(FieldId::trajectory_target, i), x.target(i));
        } else if constexpr (std::is_same_v<T, Circle>) {
          require_finite(FieldId::trajectory_center, x.center_m);
          require_positive(FieldId::trajectory_radius, x.radius_m);
          if (x.period_s != 0)
            require_positive(FieldId::trajectory_period, x.period_s);
          else
            require_positive(FieldId::trajectory_speed, x.speed_m_s);
          require_finite(FieldId::trajectory_phase_rad, x.phase_rad);
          require_finite(FieldId::trajectory_heading_rad, x.heading_rad);
        } else if constexpr (std::is_same_v<T, Line>) {
          require_finite(FieldId::trajectory_start, x.start_m);
          require_finite(FieldId::trajectory_velocity, x.velocity_m_s);
          require_finite(FieldId::trajectory_heading_rad, x.heading_rad);
          if (x.heading == HeadingMode::tangent && x.velocity_m_s.norm() == 0)
            throw ScenarioError(FieldId::trajectory_heading, "a tangent heading needs a non-zero velocity", "velocity [0, 0]",
                                "heading: fixed, or a non-zero velocity");
        } else if constexpr (std::is_same_v<T, Waypoints>) {
          for (std::size_t i = 0; i < x.points.size(); ++i)
            for (int c = 0; c < 3; ++c)
              require_finite(Field(FieldId::trajectory_points, static_cast<std::int64_t>(i)).at(c), x.points[i](c));
          require_positive(FieldId::trajectory_max_speed, x.max_speed_m_s);
          require_positive(FieldId::trajectory_max_acceleration, x.max_acceleration_m_s2);
          require_nonnegative(FieldId::trajectory_blend_radius, x.blend_radius_m);
          require_finite(FieldId::trajectory_heading_rad, x.heading_rad);
        } else if constexpr (std::is_same_v<T, Sampled>) {
          if (!x.table) throw ScenarioError(FieldId::trajectory, "no samples", "", "a file or samples");
          for (std::size_t i = 0; i < x.table->t_s.size(); ++i) {
            const Field k(FieldId::trajectory_samples, static_cast<std::int64_t>(i));
            require_finite(k.at(0), x.table->t_s[i]);
            for (int c = 0; c < 3; ++c) require_finite(k.at(c + 1), x.table->eta[i](c));
            if (!x.table->eta_dot.empty())
              for (int c = 0; c < 3; ++c) require_finite(k.at(c + 4), x.table->eta_dot[i](c));
          }
        } else {
          require_finite(FieldId::trajectory_center, x.center_m);
          require_positive(Field(FieldId::trajectory_amplitude, 0), x.amplitude_m.x());
          require_positive(Field(FieldId::trajectory_amplitude, 1), x.amplitude_m.y());
          require_positive(FieldId::trajectory_period, x.period_s);
          require_finite(FieldId::trajectory_heading_rad, x.heading_rad);
        }
      },
      tr);
}

// A per-wheel parameter: every entry must satisfy `check`; the key names the entry when it was a list.
template <class Check>
void require_per_wheel(Field key, const PerWheel& v, Check check) {
  for (int w = 0; w < kWheels; ++w) check(v.per_wheel ? key.at(w) : key, v.value(w));
}

ActuatorModel make_actuators(const RobotSpec& rb, double dt_s) {
  ActuatorModel a;
  auto positive_or_unlimited = [](Field key, double v) {
    if (std::isnan(v) || !(v > 0))
      throw ScenarioError(key, "must be positive", format_number(v), "a number > 0 [per wheel], or unlimited");
  };
  require_per_wheel(FieldId::robot_max_wheel_speed, rb.max_wheel_speed_rad_s, positive_or_unlimited);
  require_per_wheel(FieldId::robot_max_wheel_acceleration, rb.max_wheel_acceleration_rad_s2, positive_or_unlimited);
  require_per_wheel(FieldId::robot_motor_time_constant, rb.motor_time_constant_s, require_nonnegative);
  a.max_speed_rad_s = rb.max_wheel_speed_rad_s.value;
  a.max_accel_rad_s2 = rb.max_wheel_acceleration_rad_s2.value;
  a.time_constant_s = rb.motor_time_constant_s.value;
  a.speed_limited = (a.max_speed_rad_s.array() < kUnlimited).any();
  a.accel_limited = (a.max_accel_rad_s2.array() < kUnlimited).any();
  a.lagged = (a.time_constant_s.array() > 0).any();
  for (int w = 0; w < kWheels; ++w)
    a.lag_gain(w) = a.time_constant_s(w) > 0 ? -std::expm1(-dt_s / a.time_constant_s(w)) : 1.0;  // 1 - e^(-dt/tau)
  return a;
}

void validate_allocation(const ControllerSpec& c) {
  if (limit_aware(c.allocation) && c.desaturation != Desaturation::none)
    throw ScenarioError(FieldId::controller_desaturation,
                        std::string("desaturation applies to the linear methods pinv, weighted_pinv and column_removal only; ") + to_string(c.allocation) +
                            " respects the limits itself",
                        to_string(c.desaturation), "no desaturation key with allocation " + std::string(to_string(c.allocation)));
  if (c.wls && c.allocation != Allocation::wls)
    throw ScenarioError(FieldId::controller_wls, "wls settings given, but the allocation is not wls",
                        std::string("allocation ") + to_string(c.allocation), "allocation: wls, or no wls key");
  const WlsParams w = c.wls.value_or(WlsParams{});
  require_positive(FieldId::controller_wls_gamma, w.gamma);
  for (int i = 0; i < 3; ++i) require_nonnegative(Field(FieldId::controller_wls_twist_weight, i), w.twist_weight(i));
  if (w.twist_weight.maxCoeff() == 0.0)
    throw ScenarioError(FieldId::controller_wls_twist_weight, "all twist weights are zero: wls would command nothing",
                        "[0, 0, 0]", "at least one weight > 0");
  if (w.max_iterations < 1 || w.max_iterations > limits::kWlsMaxIterationsLimit)
    throw ScenarioError(FieldId::controller_wls_max_iterations, "out of range", std::to_string(w.max_iterations),
                        "an integer 1 .. " + std::to_string(limits::kWlsMaxIterationsLimit));
}

void validate_guidance(const ControllerSpec& c) {
  const bool los_capable = c.guidance == Guidance::automatic || c.guidance == Guidance::line_of_sight;
  if (c.los_axis && !los_capable)
    throw ScenarioError(FieldId::controller_los_axis, "los_axis applies to line-of-sight guidance only",
                        std::string("guidance ") + to_string(c.guidance),
                        "guidance auto or line_of_sight, or no los_axis key");
  if (c.unicycle && c.guidance != Guidance::unicycle)
    throw ScenarioError(FieldId::controller_unicycle, "unicycle gains given, but the guidance is not unicycle",
                        std::string("guidance ") + to_string(c.guidance), "guidance: unicycle, or no unicycle key");
  const UnicycleGains g = c.unicycle.value_or(UnicycleGains{});
  require_positive(FieldId::controller_unicycle_k_x, g.k_x_1_s);
  require_positive(FieldId::controller_unicycle_k_y, g.k_y_1_m2);
  require_positive(FieldId::controller_unicycle_k_theta, g.k_theta_1_m);
  require_nonnegative(FieldId::controller_unicycle_k_psi, g.k_psi_1_s);
  require_positive(FieldId::controller_unicycle_polar_gamma, g.polar_gamma_1_s);
  require_positive(FieldId::controller_unicycle_polar_k, g.polar_k_1_s);
  require_nonnegative(FieldId::controller_unicycle_polar_h, g.polar_h);
  require_positive(FieldId::controller_unicycle_capture_radius, g.capture_radius_m);
}

// Body angle of the forward axis, with the sign closest to body +x (LOS with los_axis: forward).
double forward_axis_angle(const VirtualAxle& ax) {
  if (ax.mode == AxleMode::full || ax.mode == AxleMode::translation_only) return 0.0;
  Vec2 f = ax.f;
  if (f.x() < 0 || (f.x() == 0 && f.y() < 0)) f = -f;
  return std::atan2(f.y(), f.x());
}

void validate_sensors(const SensorSpec& sn) {
  require_nonnegative(FieldId::sensors_encoders_noise, sn.encoder_noise_rad_s);
  require_nonnegative(FieldId::sensors_encoders_ticks_per_revolution, sn.encoder_ticks_per_rev);
  require_nonnegative(FieldId::sensors_pose_noise_xy, sn.pose_noise_m);
  require_nonnegative(FieldId::sensors_pose_noise_psi, sn.pose_noise_rad);
  if (sn.current_noise_Nm) require_nonnegative(FieldId::sensors_current_noise, *sn.current_noise_Nm);
}

void validate_fdi(const FdiParams& f) {
  require_nonnegative(FieldId::controller_fdi_cusum_drift, f.cusum_drift);
  require_positive(FieldId::controller_fdi_cusum_threshold, f.cusum_threshold);
  require_positive(FieldId::controller_fdi_forgetting, f.forgetting);
  if (f.forgetting > 1)
    throw ScenarioError(FieldId::controller_fdi_forgetting, "out of range", format_number(f.forgetting), "0 < forgetting <= 1");
  require_positive(FieldId::controller_fdi_min_excitation, f.min_excitation_rad_s);
  require_nonnegative(FieldId::controller_fdi_hysteresis, f.hysteresis);
  require_nonnegative(FieldId::controller_fdi_hold, f.hold_s);
  require_nonnegative(FieldId::controller_fdi_dead_health, f.dead_health);
  if (!(f.dead_health < 1))
    throw ScenarioError(FieldId::controller_fdi_dead_health, "out of range", format_number(f.dead_health), "0 <= dead_health < 1");
}

// The hold: as asked, or by default continuous where the allocation is a fixed linear map per phase (the paper's
// continuous law) and zero-order elsewhere. Continuous is refused where a stage has state between samples.
Hold hold_stage(const ControllerSpec& c, const Model& model, bool linear_map) {
  if (!c.hold) return linear_map ? Hold::continuous : Hold::zero_order;
  if (*c.hold == Hold::continuous && !linear_map) {
    std::string why;
    if (model.stages.dynamic_plant)
      why = "the dynamic plant has state (body twist, wheel speeds, motor loops)";
    else if (!model.actuators.ideal())
      why = "the motors have state (a wheel-speed or acceleration limit, or a motor time constant)";
    else if (model.stages.health_per_sample)
      why = model.stages.sensors ? "the sensors sample the wheels at every step"
                             : "the health changes within a phase (a ramp, intermittent or stuck fault)";
    else
      why = "the unicycle law has state (its engagement and capture)";
    throw ScenarioError(FieldId::controller_hold, "continuous evaluation needs a fixed linear allocation per phase, but " + why,
                        "continuous", "zero_order, or no hold key (the default then is zero_order)");
  }
  return *c.hold;
}

// The robot: wheel sizes (with the plausibility warnings) and the roller layout: B and W.
void build_geometry(const Scenario& s, Model& model) {
  const RobotSpec& rb = s.robot;
  require_positive(FieldId::robot_wheel_radius, rb.wheel_radius_m);
  require_positive(FieldId::robot_half_length, rb.half_length_m);
  require_positive(FieldId::robot_half_width, rb.half_width_m);
  // Sizes no mecanum robot has are most likely a unit slip (47.5 typed for 47.5 mm): warned, never changed.
  auto plausible = [&](FieldId key, double v_m, double lo_m, double hi_m) {
    if (v_m >= lo_m && v_m <= hi_m) return;
    // Too big is most likely millimetres; too small has no one likely slip, so no guess.
    model.warnings.push_back({key,
                          format_number(v_m) + " m is implausible for a mecanum robot (expected " + format_number(lo_m) +
                              " .. " + format_number(hi_m) + " m)",
                          v_m > hi_m ? Hint{HintKind::metres_not_millimetres, v_m} : Hint{}});
  };
  plausible(FieldId::robot_wheel_radius, rb.wheel_radius_m, limits::kPlausibleWheelRadiusMin_m, limits::kPlausibleWheelRadiusMax_m);
  plausible(FieldId::robot_half_length, rb.half_length_m, limits::kPlausibleHalfSizeMin_m, limits::kPlausibleHalfSizeMax_m);
  plausible(FieldId::robot_half_width, rb.half_width_m, limits::kPlausibleHalfSizeMin_m, limits::kPlausibleHalfSizeMax_m);
  Geometry g{rb.wheel_radius_m, rb.half_length_m, rb.half_width_m, {}};
  const FieldId layout_key = rb.configuration == 0 ? FieldId::robot_roller_angles_deg : FieldId::robot_configuration;
  if (rb.configuration != 0) {
    if (rb.configuration < 1 || rb.configuration > 4)
      throw ScenarioError(layout_key, "unknown configuration preset", std::to_string(rb.configuration),
                          "1, 2, 3 or 4, or {0}", Hint{}, {FieldId::robot_roller_angles_deg});
    const auto deg = preset_roller_angles_deg(rb.configuration);
    for (int i = 0; i < kWheels; ++i) g.gamma_rad[i] = deg[i] * kPi / 180.0;
  } else {
    for (int i = 0; i < kWheels; ++i) {
      const Field key = Field(layout_key, i);
      const double deg = rb.roller_angles_deg[i];
      require_finite(key, deg);
      if (!(std::abs(deg) < limits::kMaxRollerAngle_deg))
        throw ScenarioError(key, "roller angle out of range", format_number(deg), "|gamma| < 90 degrees");
      g.gamma_rad[i] = deg * kPi / 180.0;
    }
  }
  model.kin = make_kinematics(g, layout_key);
  for (int i = 0; i < kWheels; ++i) {
    const Vec2 p = wheel_position(g, i);
    model.contacts.x_m(i) = p.x();
    model.contacts.y_m(i) = p.y();
  }
}

// The simulation clock: dt, the number of steps and the steady-state window.
void build_clock(const Scenario& s, Model& model) {
  const SimulationSpec& sim = s.simulation;
  require_positive(FieldId::simulation_dt, sim.dt_s);
  require_positive(FieldId::simulation_duration, sim.duration_s);
  const double ratio = sim.duration_s / sim.dt_s;
  if (!(ratio <= static_cast<double>(limits::kMaxSteps)))
    throw ScenarioError(FieldId::simulation_duration, "too many steps", format_number(ratio) + " steps",
                        "duration / dt <= " + std::to_string(limits::kMaxSteps));
  const double n_round = std::round(ratio);
  const double step_tol =
      std::max(limits::kStepRatioAbsTol, limits::kStepRatioUlps * std::numeric_limits<double>::epsilon() * ratio);
  if (n_round < 1 || std::abs(ratio - n_round) > step_tol)
    throw ScenarioError(FieldId::simulation_dt, "duration / dt must be a whole number of steps",
                        format_number(sim.duration_s) + " / " + format_number(sim.dt_s) + " = " + format_number(ratio),
                        "an integer, up to the rounding of the division");
  model.dt_s = sim.dt_s;
  model.steps = static_cast<std::int64_t>(n_round);
  model.integrator = sim.integrator;
  const double window = sim.steady_window_or_default();
  require_positive(FieldId::simulation_steady_window, window);
  if (window > sim.duration_s * (1 + limits::kStepRatioAbsTol))
    throw ScenarioError(FieldId::simulation_steady_window, "longer than the run", format_number(window),
                        "at most duration = " + format_number(sim.duration_s));
  model.k_steady_begin = std::clamp<std::int64_t>(first_sample_at_or_after(sim.duration_s - window, sim.dt_s), 0, model.steps);
}

// The control law: Kp (with the stability warnings), lookahead, allocation and guidance settings.
void build_controller(const Scenario& s, Model& model) {
  const ControllerSpec& c = s.controller;
  for (int i = 0; i < 3; ++i)
    require_positive(c.gain_is_scalar ? Field(FieldId::controller_gain) : Field(FieldId::controller_gain, i),
                     c.gain(i));
  model.Kp = c.gain;
  {
    const double x = c.gain.maxCoeff() * model.dt_s;  // Kp dt of the fastest axis
    const bool euler = model.integrator == Integrator::euler;
    const double unstable = euler ? limits::kEulerUnstableKpDt : limits::kRk4UnstableKpDt;
    auto g4 = [](double v) { return format_significant(v, 4); };
    // Built only for a warning: a sweep makes a model per case.
    auto what = [&] { return "Kp dt = " + g4(x) + " with " + to_string(model.integrator) + ": "; };
    if (x >= unstable)
      model.warnings.push_back({FieldId::controller_gain, what() + "the integrator is unstable for the error dynamics e' = -Kp e (at Kp dt >= " +
                                                   format_number(unstable) + "); use dt < " +
                                                   g4(unstable / c.gain.maxCoeff()) + " s" +
                                                   (euler ? " or integrator rk4" : "")});
    else if (euler && x >= limits::kEulerOscillatesKpDt)
      model.warnings.push_back({FieldId::controller_gain, what() + "the Euler error factor 1 - Kp dt is negative, so the error changes sign "
                                                   "every step (at Kp dt >= 1); use dt < " +
                                                   g4(limits::kEulerOscillatesKpDt / c.gain.maxCoeff()) + " s"});
  }
  require_nonnegative(FieldId::controller_detection_delay, c.detection_delay_s);
  require_nonnegative(FieldId::controller_lookahead, c.lookahead_s);
  model.lookahead_s = c.lookahead_s;
  if (c.lookahead_s > 0 && (c.guidance == Guidance::none || c.guidance == Guidance::unicycle))
    model.warnings.push_back({FieldId::controller_lookahead, std::string("applies to line-of-sight guidance only; unused with guidance ") +
                                                      to_string(c.guidance)});
  validate_allocation(c);
  validate_guidance(c);
  model.allocation = {c.allocation, c.desaturation, c.wls.value_or(WlsParams{})};
  model.unicycle = c.unicycle.value_or(UnicycleGains{});
}

// The motors in front of the wheels, and the warnings for options that need a limit.
void build_actuators(const Scenario& s, Model& model) {
  const RobotSpec& rb = s.robot;
  const ControllerSpec& c = s.controller;
  model.actuators = make_actuators(rb, model.dt_s);
  model.stages.linear_map = model.actuators.ideal();  // the phases may still rule it out
  // Limits no mecanum robot has are most likely a unit slip (rpm for rad/s, ms for s): warned, never changed.
  const auto plausible = [&](FieldId id, const PerWheel& v, double lo, double hi, const char* unit, HintKind too_big) {
    for (int w = 0; w < kWheels; ++w) {
      const double x = v.value(w);
      if (!std::isfinite(x) || x == 0.0 || (x >= lo && x <= hi)) continue;  // unlimited, no lag, or plausible
      model.warnings.push_back({v.per_wheel ? Field(id, w) : Field(id),
                                format_number(x) + " " + unit + " is implausible for a mecanum robot (expected " +
                                    format_number(lo) + " .. " + format_number(hi) + " " + unit + ")",
                                x > hi ? Hint{too_big, x} : Hint{}});
      if (!v.per_wheel) break;
    }
  };
  plausible(FieldId::robot_max_wheel_speed, rb.max_wheel_speed_rad_s, limits::kPlausibleWheelSpeedMin_rad_s,
            limits::kPlausibleWheelSpeedMax_rad_s, "rad/s", HintKind::rad_s_not_rpm);
  plausible(FieldId::robot_max_wheel_acceleration, rb.max_wheel_acceleration_rad_s2, limits::kPlausibleWheelAccelMin_rad_s2,
            limits::kPlausibleWheelAccelMax_rad_s2, "rad/s^2", HintKind::none);
  plausible(FieldId::robot_motor_time_constant, rb.motor_time_constant_s, limits::kPlausibleMotorTimeConstantMin_s,
            limits::kPlausibleMotorTimeConstantMax_s, "s", HintKind::seconds_not_milliseconds);
  if (!model.actuators.speed_limited && c.desaturation != Desaturation::none)
    model.warnings.push_back({FieldId::controller_desaturation, "has no effect without {0} (the wheels are unlimited)", Hint{},
                          {FieldId::robot_max_wheel_speed}});
  if (!model.actuators.speed_limited && limit_aware(c.allocation))
    model.warnings.push_back({FieldId::controller_allocation, std::string(to_string(c.allocation)) +
                                                       " without {0} is the weighted pseudo-inverse (no limit to respect)",
                          Hint{}, {FieldId::robot_max_wheel_speed}});
}

// The dynamic plant (docs/dynamics.md): validated, with its geometry, loads and mass matrix derived once.
void build_plant(const Scenario& s, Model& model) {
  if (!s.plant || s.plant->type == PlantType::kinematic) return;
  const PlantSpec& ps = *s.plant;
  const RobotSpec& rb = s.robot;
  // Options of the kinematic motor model have no meaning here: the motor is the PI loop and the wheel's inertia.
  auto kinematic_only = [&](FieldId key, const PerWheel& v, double unset, const char* what) {
    if ((v.value.array() == unset).all()) return;
    std::string got = format_number(v.value(0));
    if (v.per_wheel) got = "[" + got + ", " + format_number(v.value(1)) + ", " + format_number(v.value(2)) + ", " + format_number(v.value(3)) + "]";
    throw ScenarioError(key, std::string("has no meaning with the dynamic plant: ") + what, got,
                        "no such key with {0}: dynamic (docs/dynamics.md, \"Motor\")", Hint{}, {FieldId::plant_type});
  };
  kinematic_only(FieldId::robot_motor_time_constant, rb.motor_time_constant_s, 0.0,
                 "the motor's response comes from its PI loop and the wheel's inertia");
  kinematic_only(FieldId::robot_max_wheel_acceleration, rb.max_wheel_acceleration_rad_s2, kUnlimited,
                 "the wheel's acceleration comes from its torque");
  if (s.simulation.integrator != Integrator::euler)
    throw ScenarioError(FieldId::simulation_integrator, "the dynamic plant has its own integrator (implicit Euler)",
                        to_string(s.simulation.integrator), "euler, or no integrator key, with {0}: dynamic", Hint{},
                        {FieldId::plant_type});
  require_positive(FieldId::plant_mass, ps.mass_kg);
  require_positive(FieldId::plant_yaw_inertia, ps.yaw_inertia_kgm2);
  require_finite(FieldId::plant_com_offset, ps.com_offset_m);
  require_positive(FieldId::plant_wheel_inertia, ps.wheel_inertia_kgm2);
  require_nonnegative(FieldId::plant_wheel_damping, ps.wheel_damping_Nms);
  require_positive(FieldId::plant_friction, ps.friction);
  require_positive(FieldId::plant_slip_velocity, ps.slip_velocity_m_s);
  require_nonnegative(FieldId::plant_rolling_resistance, ps.rolling_resistance);
  const double a_plant_m = ps.wheel_radius_m.value_or(s.robot.wheel_radius_m);
  require_positive(FieldId::plant_wheel_radius, a_plant_m);
  const MotorSpec& mo = ps.motor;
  require_positive(FieldId::plant_motor_stall_torque, mo.stall_torque_Nm);
  require_positive(FieldId::plant_motor_free_speed, mo.free_speed_rad_s);
  require_positive(FieldId::plant_motor_max_torque, mo.max_torque_Nm);
  require_positive(FieldId::plant_motor_kp, mo.kp_Nms);
  require_nonnegative(FieldId::plant_motor_ki, mo.ki_Nm);
  if (ps.substeps < 1 || ps.substeps > limits::kMaxPlantSubsteps)
    throw ScenarioError(FieldId::plant_substeps, "out of range", std::to_string(ps.substeps),
                        "an integer 1 .. " + std::to_string(limits::kMaxPlantSubsteps));
  DynamicPlant P;
  const Geometry& g = model.kin.geometry;
  // Normal loads of a rigid chassis on four equal springs: the least-squares solution of sum N = m g and the two
  // moment balances, N_i = m g / 4 (1 + c_x x_i / L^2 + c_y y_i / d^2).
  const double cx = ps.com_offset_m.x(), cy = ps.com_offset_m.y();
  if (!(std::abs(cx) / g.L_m + std::abs(cy) / g.d_m < 1.0))
    throw ScenarioError(FieldId::plant_com_offset, "the centre of mass lifts a wheel off the ground",
                        "[" + format_number(cx) + ", " + format_number(cy) + "] m",
                        "|c_x| / L + |c_y| / d < 1 (L = " + format_number(g.L_m) + " m, d = " + format_number(g.d_m) + " m)");
  for (int i = 0; i < kWheels; ++i) {
    const Vec2 p = wheel_position(g, i);
    P.p[i] = p;
    // From W's row (1/a) [1, s_i, s_i x_i - y_i]: n_i = (1, s_i) / sqrt(1 + s_i^2), e_i = (-s_i, 1) / sqrt(1 + s_i^2).
    const double si = std::tan(g.gamma_rad[i]);
    const double c = 1.0 / std::sqrt(1.0 + si * si);
    const Vec2 n(c, si * c), e(-si * c, c);
    P.q[i] = Vec3(n.x(), n.y(), -p.y() * n.x() + p.x() * n.y());  // V_i^T n_i, V_i = [1 0 -y_i; 0 1 x_i]
    P.w[i] = Vec3(e.x(), e.y(), -p.y() * e.x() + p.x() * e.y());
    P.a_c(i) = a_plant_m * c;
    P.N(i) = ps.mass_kg * limits::kGravity_m_s2 / 4.0 * (1.0 + cx * p.x() / (g.L_m * g.L_m) + cy * p.y() / (g.d_m * g.d_m));
  }
  const double m = ps.mass_kg;
  P.M << m, 0, -m * cy, 0, m, m * cx, -m * cy, m * cx, ps.yaw_inertia_kgm2 + m * (cx * cx + cy * cy);
  P.m = m;
  P.cx = cx;
  P.cy = cy;
  P.Jw = ps.wheel_inertia_kgm2;
  P.bw = ps.wheel_damping_Nms;
  P.mu = ps.friction;
  P.vs = ps.slip_velocity_m_s;
  P.crr = ps.rolling_resistance;
  P.tau_stall = mo.stall_torque_Nm;
  P.w_free = mo.free_speed_rad_s;
  P.tau_max = mo.max_torque_Nm;
  P.kp = mo.kp_Nms;
  P.ki = mo.ki_Nm;
  // The motor period divides dt: as given, or the largest dt / n <= kDefaultMotorPeriod_s.
  const double dt = model.dt_s;
  double n = mo.period_s ? dt / *mo.period_s : std::ceil(dt / limits::kDefaultMotorPeriod_s * (1 - limits::kStepRatioAbsTol));
  if (mo.period_s) {
    require_positive(FieldId::plant_motor_period, *mo.period_s);
    const double n_round = std::round(n);
    if (n_round < 1 || std::abs(n - n_round) > std::max(limits::kStepRatioAbsTol, limits::kStepRatioUlps * std::numeric_limits<double>::epsilon() * n))
      throw ScenarioError(FieldId::plant_motor_period, "the control step must be a whole number of motor periods",
                          format_number(*mo.period_s) + " s with dt " + format_number(dt) + " s",
                          "dt / n for an integer n >= 1 (the loop samples within each control step)");
    n = n_round;
  }
  n = std::max(1.0, n);
  if (n > static_cast<double>(limits::kMaxMotorStepsPerControlStep))
    throw ScenarioError(FieldId::plant_motor_period, "too many motor periods per control step", format_number(n),
                        "at most " + std::to_string(limits::kMaxMotorStepsPerControlStep));
  P.motor_steps = static_cast<int>(n);
  P.period_s = dt / n;
  P.substeps = ps.substeps;
  // The sampled PI loop on a wheel that slips (no ground torque, inertia J_w alone): with g = T / J_w its poles are
  // the roots of z^2 - (2 - g Kp) z + (1 - g Kp + g Ki T); Jury's conditions give the two bounds below.
  const double gk = P.period_s / P.Jw * P.kp, gi = P.period_s / P.Jw * P.ki * P.period_s;
  if (!(gi < gk) || !(gk < 2.0 + gi / 2.0))
    throw ScenarioError(FieldId::plant_motor_kp, "the velocity loop is unstable on a wheel that slips",
                        "Kp T / J_w = " + format_number(gk) + ", Ki T^2 / J_w = " + format_number(gi),
                        "Ki T < Kp and Kp T / J_w < 2 + Ki T^2 / (2 J_w), with T = " + format_number(P.period_s) +
                            " s and J_w = " + format_number(P.Jw) + " kg m^2 (docs/dynamics.md, \"Motor\")");
  // Values no mecanum robot has are most likely a unit slip: warned, never changed. unit: " kg" or "" [-].
  auto plausible = [&](FieldId key, double v, double lo, double hi, const std::string& unit) {
    if (v >= lo && v <= hi) return;
    model.warnings.push_back({key, format_number(v) + unit + " is implausible for a mecanum robot (expected " +
                                       format_number(lo) + " .. " + format_number(hi) + unit + ")"});
  };
  plausible(FieldId::plant_mass, m, limits::kPlausibleMassMin_kg, limits::kPlausibleMassMax_kg, " kg");
  plausible(FieldId::plant_friction, P.mu, limits::kPlausibleFrictionMin, limits::kPlausibleFrictionMax, "");
  plausible(FieldId::plant_motor_stall_torque, P.tau_stall, 0.0, limits::kPlausibleStallTorqueMax_Nm, " N m");
  plausible(FieldId::plant_motor_free_speed, P.w_free, 0.0, limits::kPlausibleFreeSpeedMax_rad_s, " rad/s");
  if (std::abs(a_plant_m / g.a_m - 1.0) > limits::kPlausibleRadiusMismatch)
    model.warnings.push_back({FieldId::plant_wheel_radius,
                              format_number(a_plant_m) + " m differs from {0} " + format_number(g.a_m) +
                                  " m by more than " + format_number(100 * limits::kPlausibleRadiusMismatch) +
                                  " % (a model mismatch of a few per cent is usual)",
                              Hint{}, {FieldId::robot_wheel_radius}});
  model.dyn = P;
  model.stages.dynamic_plant = true;
  model.stages.linear_map = false;
}

// The trajectory (derived, with its warnings) and the initial pose.
void build_reference(const Scenario& s, Model& model) {
  validate_trajectory(s.trajectory);
  model.trajectory = s.trajectory;
  std::visit(
      [](auto& x) {
        if constexpr (requires { x.derive(); }) x.derive();
      },
      model.trajectory);
  const double duration_s = s.simulation.duration_s;
  if (const auto* w = std::get_if<Waypoints>(&model.trajectory); w && duration_s < w->plan->end_time_s)
    model.warnings.push_back({FieldId::simulation_duration, "the run ends at " + format_number(duration_s) +
                                                     " s, before the path does (at " +
                                                     format_significant(w->plan->end_time_s, 6) + " s)"});
  if (const auto* sm = std::get_if<Sampled>(&model.trajectory); sm && duration_s < sm->table->t_s.back())
    model.warnings.push_back({FieldId::simulation_duration, "the run ends at " + format_number(duration_s) +
                                                     " s, before the reference's last sample (t = " +
                                                     format_number(sm->table->t_s.back()) + " s)"});
  if (const auto* sm = std::get_if<Sampled>(&model.trajectory)) {
    // A wrapped heading column (3.1, then -3.1) is interpolated as written: almost a full turn.
    const SampleTable& tb = *sm->table;
    std::size_t jumps = 0, first = 0;
    for (std::size_t i = 0; i + 1 < tb.eta.size(); ++i)
      if (std::abs(tb.eta[i + 1](2) - tb.eta[i](2)) > limits::kSampledHeadingJump_rad && jumps++ == 0) first = i;
    if (jumps > 0) {
      const bool from_file = !tb.source.empty();
      const std::string where = from_file ? " (" + tb.source + " line " + std::to_string(tb.source_line[first + 1]) + ")"
                                          : std::string();
      model.warnings.push_back(
          {from_file ? Field(FieldId::trajectory_file) : Field(FieldId::trajectory_samples, static_cast<std::int64_t>(first + 1)),
           "psi changes by " + format_significant(tb.eta[first + 1](2) - tb.eta[first](2), 4) + " rad from t = " +
               format_number(tb.t_s[first]) + " s to t = " + format_number(tb.t_s[first + 1]) + " s" + where +
               (jumps > 1 ? ", and " + std::to_string(jumps - 1) + " more such step(s)" : std::string()) +
               "; the heading is interpolated as written, so the robot turns that far: unwrap the angles "
               "(numpy.unwrap) if this is a wrap at +-pi"});
    }
  }
  model.reference_stands_still =
      std::holds_alternative<Setpoint>(model.trajectory) ||
      (std::holds_alternative<Line>(model.trajectory) && std::get<Line>(model.trajectory).velocity_m_s.norm() == 0);
  if (s.initial_pose) {
    for (int i = 0; i < 3; ++i) require_finite(Field(FieldId::initial_pose, i), (*s.initial_pose)(i));
    model.eta0 = *s.initial_pose;
  } else {
    model.eta0 = reference_at(model.trajectory, 0.0).eta_d;
  }
}

// The known-health mode, the sensors and the FDI.
void build_health(const Scenario& s, Model& model) {
  const ControllerSpec& c = s.controller;
  const SimulationSpec& sim = s.simulation;
  model.guidance = c.guidance;
  model.los_axis = c.los_axis.value_or(LosAxis::body_x);
  model.half_diagonal_m = std::hypot(s.robot.half_length_m, s.robot.half_width_m);
  model.health_mode = c.health.value_or(c.detection_delay_s > 0 ? HealthMode::delayed : HealthMode::true_health);
  if (model.health_mode != HealthMode::delayed && c.detection_delay_s > 0)
    model.warnings.push_back({FieldId::controller_detection_delay, std::string("applies to health delayed only; unused with health ") +
                                                            to_string(model.health_mode)});
  if (c.fdi && model.health_mode != HealthMode::estimated)
    throw ScenarioError(FieldId::controller_fdi, "fdi settings given, but the health is not estimated",
                        std::string("health ") + to_string(model.health_mode), "health: estimated, or no fdi key");
  validate_sensors(s.sensors);
  model.fdi = c.fdi.value_or(FdiParams{});
  validate_fdi(model.fdi);
  model.sensors = s.sensors;
  model.seed = sim.seed.value_or(0);
  model.encoder_sigma_rad_s = s.sensors.present ? encoder_sigma(s.sensors, model.dt_s) : 0.0;
  if (model.fdi.window_s) {
    const double w = *model.fdi.window_s;
    require_finite(FieldId::controller_fdi_window, w);
    if (!(w > 0) || w > static_cast<double>(model.steps) * model.dt_s)
      throw ScenarioError(FieldId::controller_fdi_window, "out of range", format_number(w) + " s",
                          "0 < window <= the duration (" + format_number(static_cast<double>(model.steps) * model.dt_s) +
                              " s); it is rounded up to whole steps of dt");
  }
  if (model.health_mode == HealthMode::estimated && s.sensors.present) {
    const double w = model.fdi.window_s.value_or(default_fdi_window_s(s.sensors, model.dt_s));
    model.fdi_window_steps = static_cast<int>(std::max(1.0, std::ceil(w / model.dt_s - limits::kOnsetSlack_steps)));
    model.fdi_sigma_rad_s = encoder_sigma(s.sensors, model.dt_s, model.fdi_window_steps);
    model.fdi_per_window = model.fdi;
    model.fdi_per_window.forgetting = std::pow(model.fdi.forgetting, model.fdi_window_steps);
  }
  if (model.health_mode == HealthMode::estimated && !(model.encoder_sigma_rad_s > 0))
    throw ScenarioError(FieldId::controller_health, "estimated health needs wheel encoders with noise or ticks",
                        s.sensors.present ? "{0} with noise 0 and no ticks" : "no {1} section",
                        "a {1} section (encoder noise defaults to " +
                            format_number(limits::kDefaultEncoderNoise_rad_s) + " rad/s)",
                        Hint{}, {FieldId::sensors_encoders, FieldId::sensors});
  // The dynamic plant's motors report their currents wherever sensors are fitted (docs/fdi.md, "On the dynamic plant").
  const bool dynamic = model.stages.dynamic_plant;
  if (s.sensors.current_given && !dynamic)
    throw ScenarioError(FieldId::sensors_current, "a sensor of the dynamic plant's motors, but the plant is kinematic",
                        "{1} absent or kinematic", "plant: {type: dynamic}, or no current key", Hint{},
                        {FieldId::sensors_current, FieldId::plant_type});
  model.stages.current_sensor = dynamic && s.sensors.present;
  model.current_sigma_Nm =
      model.stages.current_sensor ? s.sensors.current_noise_Nm.value_or(limits::kDefaultCurrentNoise_Nm) : 0.0;
  if (dynamic && model.health_mode == HealthMode::estimated) {
    if (!(model.current_sigma_Nm > 0))
      throw ScenarioError(FieldId::sensors_current_noise,
                          "estimated health on the dynamic plant normalises its torque residual by the current noise",
                          "0", "a noise > 0 [N m] (default " + format_number(limits::kDefaultCurrentNoise_Nm) + ")");
    FdiLockModel& lm = model.fdi_lock;
    lm.Jw_kgm2 = model.dyn.Jw;
    lm.bw_Nms = model.dyn.bw;
    // The controller's radius: the detector knows the platform only as its model does.
    for (int i = 0; i < kWheels; ++i)
      lm.traction_Nm(i) = limits::kFdiTractionMargin * model.kin.geometry.a_m * std::cos(model.kin.geometry.gamma_rad[i]) *
                          model.dyn.mu * model.dyn.N(i);
  }
  if (dynamic && model.fdi.window_s)
    model.warnings.push_back({FieldId::controller_fdi_window, "the dynamic plant's detector reads the motor currents at every "
                                                             "sample; the window of the speed residual is unused"});
  if (model.health_mode != HealthMode::true_health && !knows_health(c.allocation))
    model.warnings.push_back({FieldId::controller_health, std::string("allocation pinv does not use the known health; health ") +
                                                   to_string(model.health_mode) + " changes nothing but the outputs"});
  if (s.sensors.present && !sim.seed && (s.sensors.encoder_noise_rad_s > 0 || s.sensors.pose_noise_m > 0 ||
                                               s.sensors.pose_noise_rad > 0))
    model.warnings.push_back({FieldId::simulation_seed, "noisy sensors without a seed: seed 0 is used"});

  if (!sim.seed && std::any_of(s.faults.begin(), s.faults.end(), [](const FaultSpec& f) {
        return f.onset_uniform_s || f.health_uniform;
      }))
    model.warnings.push_back({FieldId::simulation_seed, "random fault draws without a seed: seed 0 is used"});
}

// Event f's draws (onset or health uniform on [a, b]): two uniforms from the event's own stream, always in this
// order, so one draw never shifts another.
void draw_fault(std::uint64_t seed, std::size_t f, FaultSpec& fs) {
  const auto fi = static_cast<std::int64_t>(f);
  if (!fs.onset_uniform_s && !fs.health_uniform) return;
  Rng rng(seed, kStreamFault0 + f);
  const double u_onset = rng.uniform(), u_health = rng.uniform();
  auto range = [&](FieldId k, const Vec2& ab, double lo, double hi, const char* what) {
    require_finite(Field(k, fi).at(0), ab.x());
    require_finite(Field(k, fi).at(1), ab.y());
    if (!(ab.x() <= ab.y()) || ab.x() < lo || ab.y() > hi)
      throw ScenarioError(Field(k, fi), "range out of order or out of bounds",
                          "[" + format_number(ab.x()) + ", " + format_number(ab.y()) + "]", what);
  };
  if (fs.onset_uniform_s) {
    range(FieldId::fault_onset_uniform, *fs.onset_uniform_s, 0.0, kUnlimited, "[a, b] with 0 <= a <= b [s]");
    fs.onset_s = fs.onset_uniform_s->x() + (fs.onset_uniform_s->y() - fs.onset_uniform_s->x()) * u_onset;
  }
  if (fs.health_uniform) {
    range(FieldId::fault_health_uniform, *fs.health_uniform, 0.0, 1.0, "[a, b] with 0 <= a <= b <= 1");
    fs.health = fs.health_uniform->x() + (fs.health_uniform->y() - fs.health_uniform->x()) * u_health;
  }
}

// A health lambda or Hhat in [0, 1], with the percentage hint.
void require_health(Field key, double health) {
  require_finite(key, health);
  if (health < 0 || health > 1)
    throw ScenarioError(key, "health out of range", format_number(health), "0 <= health <= 1",
                        health >= limits::kHealthPercentHintMin && health <= 100
                            ? Hint{HintKind::fraction_not_percent, health}
                            : Hint{});
}

// The health and the parameters of the event's profile.
void validate_fault_profile(std::int64_t f, const FaultSpec& fs) {
  if (has_health(fs.kind)) require_health(Field(FieldId::fault_health, f), fs.health);
  switch (fs.kind) {
    case FaultKind::step: break;
    case FaultKind::ramp: require_positive(Field(FieldId::fault_duration, f), fs.duration_s); break;
    case FaultKind::intermittent:
      require_positive(Field(FieldId::fault_period, f), fs.period_s);
      require_finite(Field(FieldId::fault_duty, f), fs.duty);
      if (!(fs.duty > 0 && fs.duty < 1))
        throw ScenarioError(Field(FieldId::fault_duty, f), "duty out of range", format_number(fs.duty), "0 < duty < 1");
      break;
    case FaultKind::stuck: require_finite(Field(FieldId::fault_speed, f), fs.stuck_speed_rad_s); break;
    case FaultKind::locked: break;
    case FaultKind::free_rolling: break;
  }
}

// The fault events with their sample indices, drawn from the seed where asked; the per-sample health stage.
void build_fault_events(const Scenario& s, Model& model) {
  const ControllerSpec& c = s.controller;
  const SimulationSpec& sim = s.simulation;
  int last_of[kWheels] = {-1, -1, -1, -1};
  bool dynamic = model.health_mode == HealthMode::estimated || s.sensors.present;
  std::vector<double> onset_max;  // per event: the latest its onset can be drawn [s]
  for (std::size_t f = 0; f < s.faults.size(); ++f) {
    FaultSpec fs = s.faults[f];
    const auto fi = static_cast<std::int64_t>(f);
    onset_max.push_back(fs.onset_uniform_s ? fs.onset_uniform_s->y() : fs.onset_s);
    draw_fault(model.seed, f, fs);
    if (fs.wheel < 0 || fs.wheel >= kWheels)
      throw ScenarioError(Field(FieldId::fault_wheel, fi), "no such wheel", std::to_string(fs.wheel + 1),
                          "1..4 or front_left, rear_left, rear_right, front_right (or FL, RL, RR, FR)");
    FaultEvent e;
    e.spec = fs;
    validate_fault_profile(fi, fs);
    if (fs.kind == FaultKind::free_rolling && !model.stages.dynamic_plant)
      throw ScenarioError(Field(FieldId::fault_type, fi),
                          "a free-rolling wheel needs the dynamic plant (the kinematic plant has no free wheel)", "free_rolling",
                          "{0}: dynamic, or health 0 (the kinematic plant's dead wheel)", Hint{}, {FieldId::plant_type});
    if (fs.kind == FaultKind::intermittent) {
      // Sampled at dt, an on or off time below one step vanishes: a period at dt would be a permanent fault.
      const double on_s = fs.duty * fs.period_s, off_s = (1 - fs.duty) * fs.period_s;
      if (std::min(on_s, off_s) < model.dt_s * (1 - limits::kOnsetSlack_steps))
        throw ScenarioError(Field(FieldId::fault_period, fi),
                            "the fault's on or off time is shorter than one step, so the sampling cannot show it",
                            "period " + format_number(fs.period_s) + " s with duty " + format_number(fs.duty) + ": on " +
                                format_number(on_s) + " s, off " + format_number(off_s) + " s, dt " +
                                format_number(model.dt_s) + " s",
                            "on and off times of at least dt: period >= " +
                                format_number(model.dt_s / std::min(fs.duty, 1 - fs.duty)) + " s");
    }
    dynamic = dynamic || (fs.kind != FaultKind::step && fs.kind != FaultKind::free_rolling);
    require_nonnegative(Field(FieldId::fault_onset, fi), fs.onset_s);
    if (fs.onset_s > sim.duration_s)
      model.warnings.push_back({Field(FieldId::fault_onset, fi), "onset " + format_number(fs.onset_s) + " s is after the end of the run (" +
                                                format_number(sim.duration_s) + " s); this fault never acts"});
    if (fs.detection_delay_s) {
      if (model.health_mode != HealthMode::delayed)
        throw ScenarioError(Field(FieldId::fault_detection_delay, fi), "a detection delay applies to health delayed only",
                            std::string("health ") + to_string(model.health_mode), "{0}: delayed, or no detection_delay key",
                            Hint{}, {FieldId::controller_health});
      require_nonnegative(Field(FieldId::fault_detection_delay, fi), *fs.detection_delay_s);
    }
    if (fs.known_health) {
      if (model.health_mode == HealthMode::estimated)
        throw ScenarioError(Field(FieldId::fault_known_health, fi),
                            "the known health applies to health true or delayed; the estimator decides it",
                            "health estimated", "{0}: true or delayed, or no known_health key", Hint{},
                            {FieldId::controller_health});
      require_health(Field(FieldId::fault_known_health, fi), *fs.known_health);
      if (!knows_health(c.allocation))
        model.warnings.push_back({Field(FieldId::fault_known_health, fi),
                                  "allocation pinv does not use the known health; known_health has no effect"});
    }
    const double delay =
        model.health_mode == HealthMode::delayed ? fs.detection_delay_s.value_or(c.detection_delay_s) : 0.0;
    e.k_on = first_sample_at_or_after(fs.onset_s, model.dt_s);
    e.known_onset_s = fs.onset_s + delay;
    e.k_known = first_sample_at_or_after(e.known_onset_s, model.dt_s);
    e.k_check = first_sample_at_or_after(fs.onset_s + limits::kFdiEstimateCheck_s, model.dt_s);
    if (const int prev = last_of[fs.wheel]; prev >= 0) {
      const FaultEvent& q = model.events[static_cast<std::size_t>(prev)];
      // With drawn onsets the ranges must not overlap, so that no seed reorders the events.
      const double busy_until =
          onset_max[static_cast<std::size_t>(prev)] + (q.spec.kind == FaultKind::ramp ? q.spec.duration_s : 0.0);
      const double earliest = fs.onset_uniform_s ? fs.onset_uniform_s->x() : fs.onset_s;
      if (earliest > busy_until && !(e.k_on > q.k_on))  // in time order, but sampled at one step
        throw ScenarioError(Field(FieldId::fault_onset, fi),
                            "two events of one wheel take effect at the same step, so the earlier would never act",
                            "onset " + format_number(fs.onset_s) + " s and the previous event's " +
                                format_number(q.spec.onset_s) + " s, with dt " + format_number(model.dt_s) + " s",
                            "onset after the step at which the previous event acts: > " +
                                format_number(static_cast<double>(q.k_on) * model.dt_s) + " s");
      if (!(e.k_on > q.k_on) || earliest < busy_until)
        throw ScenarioError(Field(FieldId::fault_onset, fi), "events of one wheel must not overlap",
                            "onset " + format_number(earliest) + " s after " + to_string(q.spec.kind) +
                                " at " + format_number(onset_max[static_cast<std::size_t>(prev)]) + " s",
                            std::string(q.spec.kind == FaultKind::ramp ? "onset >= " : "onset > ") +
                                format_number(busy_until) + " s (each wheel's events in time order)");
      if (!(e.k_known > q.k_known))
        throw ScenarioError(Field(FieldId::fault_detection_delay, fi), "the detection delays reorder this wheel's events",
                            "known at " + format_number(e.known_onset_s) + " s, the previous event at " +
                                format_number(q.known_onset_s) + " s",
                            "each event known after the previous one");
      e.prev_level = q.level();
    }
    last_of[fs.wheel] = static_cast<int>(model.events.size());
    model.events.push_back(e);
  }
  model.stages.health_per_sample = dynamic;
  model.stages.sensors = s.sensors.present;
  model.stages.pose_noise = s.sensors.present && (s.sensors.pose_noise_m > 0 || s.sensors.pose_noise_rad > 0);
  model.stages.estimator = model.health_mode == HealthMode::estimated;
}

// The health phases: a precomputed phase at every sample where H or Hhat changes, checked for at most two dead
// wheels and rank(B H) >= 2; the linear-map stage and the hold.
void build_phases(const Scenario& s, Model& model, PhaseMemo* memo) {
  const ControllerSpec& c = s.controller;
  const PhaseMemo::Inputs memo_inputs = memo ? PhaseMemo::inputs_of(model) : PhaseMemo::Inputs{};
  std::vector<std::int64_t> bounds{0};
  for (const FaultEvent& e : model.events) {
    bounds.push_back(e.k_on);
    bounds.push_back(e.k_known);
    if (e.spec.kind == FaultKind::ramp) bounds.push_back(first_sample_at_or_after(e.spec.onset_s + e.spec.duration_s, model.dt_s));
  }
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());

  const Mat34& B = model.kin.B;
  for (std::int64_t k : bounds) {
    if (k > model.steps) break;
    // The worst the wheels can be from k on: an intermittent fault at the lower of its two levels, a stuck wheel
    // as a dead one.
    Vec4 lambda, Hhat = Vec4::Ones(), told = Vec4::Ones();
    Vec4 worst;
    for (int w = 0; w < kWheels; ++w) {
      const WheelHealth h = wheel_health(model, w, k, false);
      lambda(w) = h.lambda;
      worst(w) = h.lambda;
      if (h.event >= 0 && model.events[static_cast<std::size_t>(h.event)].spec.kind == FaultKind::intermittent) {
        const FaultEvent& e = model.events[static_cast<std::size_t>(h.event)];
        worst(w) = std::min(e.spec.health, e.prev_level);
      }
      if (model.health_mode != HealthMode::estimated) told(w) = wheel_health(model, w, k, true).lambda;
      if (knows_health(c.allocation)) Hhat(w) = told(w);
    }
    const double t_k = static_cast<double>(k) * model.dt_s;
    const Phase* seen = memo ? memo->find(memo_inputs, lambda, Hhat, worst) : nullptr;
    Phase ph = seen ? *seen : Phase{};  // made before from the same inputs, which passed the checks below then
    if (!seen) {
      const HealthScope scope = health_scope(B, worst);
      if (scope == HealthScope::too_many_dead) {
        const int dead = static_cast<int>((worst.array() == 0.0).count());
        throw ScenarioError(FieldId::faults, "fewer than two working wheels from t = " + format_number(t_k) + " s",
                            std::to_string(dead) + " wheels with health 0 (or stuck)",
                            "at most two failed wheels (three faults are outside the model's scope)");
      }
      if (scope == HealthScope::cannot_steer)
        throw ScenarioError(FieldId::faults, "the working wheels cannot steer the platform from t = " + format_number(t_k) + " s",
                            "rank(B H) < 2", "rank(B H) >= 2");
      ph = make_phase(model, lambda, Hhat);
      if (memo) memo->add(memo_inputs, lambda, Hhat, worst, ph);
    }
    ph.known_dead = known_dead_mask(told);  // what the controller is told, whether or not its allocation uses it
    ph.k_begin = k;
    ph.t_begin_s = t_k;
    model.stages.linear_map = model.stages.linear_map && !ph.unicycle && !model.stages.health_per_sample;
    model.phases.push_back(std::move(ph));
  }
  model.stages.hold = hold_stage(c, model, model.stages.linear_map);
  if (c.guidance == Guidance::unicycle && model.health_mode != HealthMode::estimated && std::none_of(model.phases.begin(), model.phases.end(), [](const Phase& ph) { return ph.unicycle; }))
    model.warnings.push_back({FieldId::controller_guidance, !knows_health(c.allocation)
                                                     ? "unicycle never engages with allocation pinv (it does not know "
                                                       "the health); eq. (12) runs throughout"
                                                     : "unicycle never engages: the known health never leaves two "
                                                       "working wheels; eq. (12) runs throughout"});
}

}  // namespace

WheelHealth wheel_health(const Model& model, int w, std::int64_t k, bool known) {
  WheelHealth h;
  for (std::size_t i = 0; i < model.events.size(); ++i) {
    const FaultEvent& e = model.events[i];
    if (e.spec.wheel == w && k >= (known ? e.k_known : e.k_on)) h.event = static_cast<int>(i);
  }
  if (h.event < 0) return h;
  const FaultEvent& e = model.events[static_cast<std::size_t>(h.event)];
  if (known && e.spec.known_health) {
    h.lambda = *e.spec.known_health;
    return h;
  }
  const double t = static_cast<double>(k) * model.dt_s;
  const double t0 = known ? e.known_onset_s : e.spec.onset_s;
  switch (e.spec.kind) {
    case FaultKind::step: h.lambda = e.spec.health; break;
    case FaultKind::ramp: {
      const double frac = std::clamp((t - t0) / e.spec.duration_s, 0.0, 1.0);
      h.lambda = frac >= 1.0 ? e.spec.health : e.prev_level + (e.spec.health - e.prev_level) * frac;
      break;
    }
    case FaultKind::intermittent: {
      const double x = std::max(0.0, (t - t0) / e.spec.period_s);
      const double phase = x - std::floor(x + limits::kOnsetSlack_steps);  // a whole period counts as its start
      h.lambda = phase < e.spec.duty - limits::kOnsetSlack_steps ? e.spec.health : e.prev_level;
      break;
    }
    case FaultKind::free_rolling: h.lambda = 0.0; break;
    case FaultKind::stuck:
    case FaultKind::locked:
      h.lambda = 0.0;
      h.stuck = true;
      h.stuck_speed_rad_s = e.spec.stuck_speed_rad_s;
      break;
  }
  return h;
}

Vec4 reconfiguration_key(const Model& model, const Vec4& Hhat) {
  return knows_health(model.allocation.method) ? Hhat : Vec4::Ones();
}

Reconfiguration make_reconfiguration(const Model& model, const Vec4& Hhat) {
  const Mat34& B = model.kin.B;
  const bool knows = knows_health(model.allocation.method);
  Reconfiguration rc;
  rc.Hhat = reconfiguration_key(model, Hhat);
  rc.alloc = make_allocation_problem(model.allocation, B, rc.Hhat, model.actuators.max_speed_rad_s);
  rc.allocation_rank = knows ? matrix_rank(Mat34(B * rc.Hhat.asDiagonal())) : 3;
  if (knows && rc.allocation_rank == 2) rc.axle = virtual_axle(Mat34(B * rc.Hhat.asDiagonal()), model.half_diagonal_m);
  switch (model.guidance) {
    case Guidance::none: rc.line_of_sight = false; break;
    case Guidance::line_of_sight: rc.line_of_sight = true; break;
    case Guidance::automatic: rc.line_of_sight = knows && rc.allocation_rank < 3; break;
    case Guidance::unicycle: rc.unicycle = rc.axle.mode != AxleMode::full; break;
  }
  if (rc.line_of_sight && model.los_axis == LosAxis::forward) rc.los_axis_rad = forward_axis_angle(rc.axle);
  return rc;
}

Phase make_phase(const Model& model, const Vec4& lambda, const Vec4& Hhat) {
  Phase ph;
  static_cast<Reconfiguration&>(ph) = make_reconfiguration(model, Hhat);
  ph.lambda = lambda;
  ph.M = Mat34(model.kin.B * lambda.asDiagonal()) * ph.alloc.A;
  ph.delivers_exactly = (ph.M - Mat3::Identity()).cwiseAbs().maxCoeff() <= limits::kExactTwistTol;
  ph.effective_rank = matrix_rank(ph.M);
  return ph;
}

// The alignment phase (moving references only) holds its yaw rate over the step: warn where k_psi dt makes
// its heading error overshoot or grow.
void warn_alignment_gain(Model& model) {
  if (model.guidance != Guidance::unicycle || model.reference_stands_still) return;
  const double x = model.unicycle.k_psi_1_s * model.dt_s;  // the alignment phase's heading factor is 1 - x
  const std::string what = "k_psi dt = " + format_significant(x, 4) + ": the alignment phase's held yaw rate ";
  const auto below = [&](double limit) { return format_significant(limit / model.unicycle.k_psi_1_s, 4); };
  if (x >= limits::kAlignUnstableGainDt)
    model.warnings.push_back({FieldId::controller_unicycle_k_psi,
                              what + "makes the heading error grow (at k_psi dt >= 2); use dt < " +
                                  below(limits::kAlignUnstableGainDt) + " s or a smaller k_psi"});
  else if (x >= limits::kAlignOscillatesGainDt)
    model.warnings.push_back({FieldId::controller_unicycle_k_psi,
                              what + "overshoots, so the heading error changes sign every step (at k_psi dt >= 1); "
                                     "use dt < " + below(limits::kAlignOscillatesGainDt) + " s or a smaller k_psi"});
}

namespace {

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

// Every input of a phase, bit for bit (a negative zero is not a zero here: it can reach an output's sign).
bool same_inputs(const PhaseMemo::Inputs& a, const PhaseMemo::Inputs& b) {
  static_assert(sizeof(AllocationSpec) == 2 * sizeof(int) + sizeof(WlsParams) && sizeof(WlsParams) == 5 * sizeof(double),
                "a field was added to AllocationSpec or WlsParams: compare it here");
  const WlsParams &wa = a.allocation.wls, &wb = b.allocation.wls;
  return same_bits(a.B.data(), b.B.data(), 12) && a.allocation.method == b.allocation.method &&
         a.allocation.desaturation == b.allocation.desaturation && same_bits(&wa.gamma, &wb.gamma, 1) &&
         same_bits(wa.twist_weight.data(), wb.twist_weight.data(), 3) && wa.max_iterations == wb.max_iterations &&
         same_bits(a.max_speed_rad_s.data(), b.max_speed_rad_s.data(), 4) &&
         same_bits(&a.half_diagonal_m, &b.half_diagonal_m, 1) && a.guidance == b.guidance && a.los_axis == b.los_axis;
}

}  // namespace

PhaseMemo::Inputs PhaseMemo::inputs_of(const Model& model) {
  return {model.kin.B, model.allocation, model.actuators.max_speed_rad_s, model.half_diagonal_m, model.guidance, model.los_axis};
}

const Phase* PhaseMemo::find(const Inputs& in, const Vec4& lambda, const Vec4& Hhat, const Vec4& worst) const {
  if (entries_.empty() || !same_inputs(in, inputs_)) return nullptr;
  for (const Entry& e : entries_)
    if (same_bits(e.lambda.data(), lambda.data(), 4) && same_bits(e.Hhat.data(), Hhat.data(), 4) &&
        same_bits(e.worst.data(), worst.data(), 4)) {
      ++hits_;
      return &e.phase;
    }
  return nullptr;
}

void PhaseMemo::add(const Inputs& in, const Vec4& lambda, const Vec4& Hhat, const Vec4& worst, const Phase& ph) {
  if (!same_inputs(in, inputs_)) {
    inputs_ = in;
    entries_.clear();
    next_ = 0;
  }
  if (entries_.size() < limits::kPhaseMemoEntries) {
    entries_.push_back({lambda, Hhat, worst, ph});
    return;
  }
  entries_[next_] = {lambda, Hhat, worst, ph};
  next_ = (next_ + 1) % entries_.size();
}

Model make_model(const Scenario& s, PhaseMemo* memo) {
  Model model;
  build_geometry(s, model);
  build_clock(s, model);
  build_controller(s, model);
  build_actuators(s, model);
  build_plant(s, model);
  build_reference(s, model);
  build_health(s, model);
  warn_alignment_gain(model);
  build_fault_events(s, model);
  build_phases(s, model, memo);
  return model;
}

}  // namespace ftcsim

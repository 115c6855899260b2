#include <algorithm>
#include <cmath>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/scenario_io.hpp"

namespace ftcsim::io {

namespace {
// The parts of a line, each appended where it stands (a part built as a string first cost an allocation).
struct Num {
  double v;
};
struct Vec {
  const double* v;
  int n;
};
struct Limit {  // a bound, "unlimited" when infinite
  double v;
};
struct Wheels {  // one bound for all wheels, or a list
  const PerWheel* p;
};
Num num(double v) { return {v}; }
Vec vec(const double* v, int n) { return {v, n}; }
void put(std::string& o, std::string_view s) { o.append(s); }
void put(std::string& o, Num x) { append_number(o, x.v); }
void put(std::string& o, Vec x) {
  o += '[';
  for (int i = 0; i < x.n; ++i) {
    if (i) o += ", ";
    append_number(o, x.v[i]);
  }
  o += ']';
}
void put(std::string& o, Limit x) {
  if (std::isinf(x.v))
    o += "unlimited";
  else
    append_number(o, x.v);
}
void put(std::string& o, Wheels w) {
  if (!w.p->per_wheel) return put(o, Limit{w.p->value(0)});
  o += '[';
  for (int i = 0; i < 4; ++i) {
    if (i) o += ", ";
    put(o, Limit{w.p->value(i)});
  }
  o += ']';
}
template <class T, std::enable_if_t<std::is_integral_v<T>, int> = 0>
void put(std::string& o, T v) {
  static_assert(!std::is_same_v<T, bool> && !std::is_same_v<T, char>, "a flag or a character is not a count");
  o += std::to_string(v);
}
}  // namespace

std::string resolved_seed_line(std::uint64_t seed) {
  return "\n  seed: " + std::to_string(seed) + "  # every random stream derives from it\n";
}

std::string resolved_yaml(const Scenario& s, const Model& model) {
  std::string o;
  o.reserve(4096);  // a resolved scenario is about 2 KB
  // Each part appended in turn: a line built by + first cost an allocation per part.
  auto line = [&o](const auto&... part) {
    (put(o, part), ...);
    o += '\n';
  };
  line("# ftcsim resolved scenario: every default made explicit; running this file repeats the run exactly.");
  line("name: ", nlohmann::json(s.name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  line("robot:");
  line("  wheel_radius: ", num(s.robot.wheel_radius_m), "  # a [m]");
  line("  half_length: ", num(s.robot.half_length_m), "  # L [m]");
  line("  half_width: ", num(s.robot.half_width_m), "  # d [m]");
  if (s.robot.configuration != 0)
    line("  configuration: ", s.robot.configuration, "  # roller angles [deg] ",
         vec(s.robot.roller_angles_deg.data(), 4));
  else
    line("  roller_angles_deg: ", vec(s.robot.roller_angles_deg.data(), 4));
  line("  max_wheel_speed: ", Wheels{&s.robot.max_wheel_speed_rad_s}, "  # omega_max [rad/s]");
  line("  max_wheel_acceleration: ", Wheels{&s.robot.max_wheel_acceleration_rad_s2}, "  # [rad/s^2]");
  line("  motor_time_constant: ", Wheels{&s.robot.motor_time_constant_s}, "  # tau [s]; 0: no lag");
  if (s.faults.empty()) {
    line("faults: []");
  } else {
    line("faults:");
    for (const auto& f : s.faults) {
      auto value = [&](const std::optional<Vec2>& ab, double v) {
        if (ab) {
          o += "{uniform: [";
          append_number(o, ab->x());
          o += ", ";
          append_number(o, ab->y());
          o += "]}";
        } else {
          append_number(o, v);
        }
      };
      auto field = [&](std::string_view name, double v) {
        o += name;
        append_number(o, v);
      };
      o += "  - {wheel: ";
      o += kWheelNames[f.wheel];
      if (f.kind != FaultKind::step) (o += ", type: ") += to_string(f.kind);
      if (f.kind != FaultKind::free_rolling && has_health(f.kind)) {
        o += ", health: ";
        value(f.health_uniform, f.health);
      }
      o += ", onset: ";
      value(f.onset_uniform_s, f.onset_s);
      if (f.kind == FaultKind::ramp) field(", duration: ", f.duration_s);
      if (f.kind == FaultKind::intermittent) {
        field(", period: ", f.period_s);
        field(", duty: ", f.duty);
      }
      if (f.kind == FaultKind::stuck) field(", speed: ", f.stuck_speed_rad_s);
      if (f.detection_delay_s) field(", detection_delay: ", *f.detection_delay_s);
      if (f.known_health) field(", known_health: ", *f.known_health);
      o += "}  # wheel ";
      o += std::to_string(f.wheel + 1);
      o += ", onset [s]";
      if (f.kind == FaultKind::ramp || f.kind == FaultKind::intermittent) o += ", duration/period [s]";
      if (f.kind == FaultKind::stuck) o += ", speed [rad/s]";
      if (f.detection_delay_s) o += ", detection_delay [s]";
      if (f.known_health) o += ", known_health: the health the controller is told";
      if (f.onset_uniform_s || f.health_uniform) {
        const std::size_t ev = static_cast<std::size_t>(&f - s.faults.data());
        o += "; drawn from the seed: ";
        if (f.onset_uniform_s) {
          field("onset ", model.events[ev].spec.onset_s);
          o += " s";
        }
        if (f.onset_uniform_s && f.health_uniform) o += ", ";
        if (f.health_uniform) field("health ", model.events[ev].spec.health);
      }
      o += '\n';
    }
  }
  const ControllerSpec& c = s.controller;
  line("controller:");
  line("  allocation: ", to_string(c.allocation));
  if (limit_aware(c.allocation)) {
    if (c.allocation == Allocation::wls)
      line("  wls: {gamma: ", num(model.allocation.wls.gamma), ", twist_weight: ",
           vec(model.allocation.wls.twist_weight.data(), 3), ", max_iterations: ", model.allocation.wls.max_iterations,
           "}");
  } else {
    line("  desaturation: ", to_string(c.desaturation));
  }
  if (c.gain_is_scalar)
    line("  gain: ", num(c.gain(0)), "  # Kp [1/s]");
  else
    line("  gain: ", vec(c.gain.data(), 3), "  # Kp [1/s]");
  line("  guidance: ", to_string(c.guidance));
  if (c.guidance == Guidance::automatic || c.guidance == Guidance::line_of_sight)
    line("  los_axis: ", to_string(model.los_axis));
  if (c.guidance == Guidance::unicycle) {
    const UnicycleGains& g = model.unicycle;
    line("  unicycle:");
    line("    k_x: ", num(g.k_x_1_s), "  # [1/s]");
    line("    k_y: ", num(g.k_y_1_m2), "  # [1/m^2]");
    line("    k_theta: ", num(g.k_theta_1_m), "  # [1/m]");
    line("    k_psi: ", num(g.k_psi_1_s), "  # [1/s]");
    line("    polar_gamma: ", num(g.polar_gamma_1_s), "  # [1/s]");
    line("    polar_k: ", num(g.polar_k_1_s), "  # [1/s]");
    line("    polar_h: ", num(g.polar_h), "  # [-]");
    line("    capture_radius: ", num(g.capture_radius_m), "  # [m]");
  }
  line("  health: ", to_string(model.health_mode), "  # the health the controller knows");
  if (model.health_mode == HealthMode::delayed) line("  detection_delay: ", num(c.detection_delay_s), "  # [s]");
  if (model.health_mode == HealthMode::estimated) {
    const FdiParams& d = model.fdi;
    line("  fdi:");
    line("    cusum_drift: ", num(d.cusum_drift), "  # kappa [residual sigmas]");
    line("    cusum_threshold: ", num(d.cusum_threshold), "  # h [residual sigmas]");
    line("    forgetting: ", num(d.forgetting), "  # mu, per sample");
    line("    min_excitation: ", num(d.min_excitation_rad_s), "  # [rad/s]");
    line("    hysteresis: ", num(d.hysteresis), "  # [-]");
    line("    hold: ", num(d.hold_s), "  # [s]");
    line("    dead_health: ", num(d.dead_health), "  # [-]");
    if (!model.stages.dynamic_plant)
      line("    window: ", num(static_cast<double>(model.fdi_window_steps) * model.dt_s), "  # [s], ",
           std::to_string(model.fdi_window_steps), " step(s) of dt");
  }
  line("  lookahead: ", num(c.lookahead_s), "  # [s]");
  // Only when given: by default the hold follows from the actuators, guidance and health (docs/model.md).
  if (c.hold) line("  hold: ", to_string(*c.hold));
  line("trajectory:");
  std::visit(
      [&](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        line("  type: ", trajectory_type(Trajectory{t}));
        auto heading = [&](HeadingMode h, double rad) {
          line("  heading: ", to_string(h));
          if (h == HeadingMode::fixed) line("  heading_rad: ", num(rad));
        };
        if constexpr (std::is_same_v<T, Setpoint>) {
          line("  target: ", vec(t.target.data(), 3), "  # [x m, y m, psi rad]");
        } else if constexpr (std::is_same_v<T, Circle>) {
          line("  center: ", vec(t.center_m.data(), 2), "  # [m]");
          line("  radius: ", num(t.radius_m), "  # [m]");
          if (t.period_s > 0)
            line("  period: ", num(t.period_s), "  # [s]");
          else
            line("  speed: ", num(t.speed_m_s), "  # [m/s]");
          line("  phase_rad: ", num(t.phase_rad));
          line("  direction: ", (t.clockwise ? "cw" : "ccw"));
          heading(t.heading, t.heading_rad);
        } else if constexpr (std::is_same_v<T, Line>) {
          line("  start: ", vec(t.start_m.data(), 2), "  # [m]");
          line("  velocity: ", vec(t.velocity_m_s.data(), 2), "  # [m/s]");
          heading(t.heading, t.heading_rad);
        } else if constexpr (std::is_same_v<T, Waypoints>) {
          const bool psi = t.heading == HeadingMode::waypoints;
          line("  points:  # ", (psi ? "[x m, y m, psi rad]" : "[x m, y m]"), "; the path is ",
               format_significant(t.plan->length_m, 6), " m long and ends at ",
               format_significant(t.plan->end_time_s, 6), " s");
          for (const Vec3& q : t.points) line("    - ", vec(q.data(), psi ? 3 : 2));
          line("  max_speed: ", num(t.max_speed_m_s), "  # [m/s]");
          line("  max_acceleration: ", num(t.max_acceleration_m_s2), "  # [m/s^2]");
          line("  blend_radius: ", num(t.blend_radius_m), "  # [m]",
               (t.blend_radius_m > 0 ? "" : "; 0: stops at every waypoint"));
          heading(t.heading, t.heading_rad);
        } else if constexpr (std::is_same_v<T, Sampled>) {
          const SampleTable& tb = *t.table;
          const bool v = !tb.eta_dot.empty();
          line("  interpolation: ", to_string(t.interpolation));
          line("  samples:  # [t s, x m, y m, psi rad",
               std::string(v ? ", x_dot m/s, y_dot m/s, psi_dot rad/s]" : "]"), "; ", std::to_string(tb.t_s.size()),
               " rows");
          for (std::size_t i = 0; i < tb.t_s.size(); ++i) {
            double row[7] = {tb.t_s[i], tb.eta[i](0), tb.eta[i](1), tb.eta[i](2), 0, 0, 0};
            if (v)
              for (int j = 0; j < 3; ++j) row[4 + j] = tb.eta_dot[i](j);
            line("    - ", vec(row, v ? 7 : 4));
          }
        } else {
          line("  center: ", vec(t.center_m.data(), 2), "  # [m]");
          line("  amplitude: ", vec(t.amplitude_m.data(), 2), "  # [m]");
          line("  period: ", num(t.period_s), "  # [s]");
          heading(t.heading, t.heading_rad);
        }
      },
      model.trajectory);  // derived: a waypoint path carries its plan
  line("initial_pose: ", vec(model.eta0.data(), 3), "  # [x m, y m, psi rad]");
  if (s.sensors.present) {
    const SensorSpec& d = s.sensors;
    line("sensors:");
    const char* units = "}  # sigma_enc [rad/s], counts per wheel revolution";
    if (d.encoder_ticks_per_rev > 0)
      line("  encoders: {noise: ", num(d.encoder_noise_rad_s), ", ticks_per_revolution: ", num(d.encoder_ticks_per_rev),
           units);
    else
      line("  encoders: {noise: ", num(d.encoder_noise_rad_s), ", ticks_per_revolution: none", units);
    line("  pose: {noise_xy: ", num(d.pose_noise_m), ", noise_psi: ", num(d.pose_noise_rad), "}  # [m], [rad]");
    if (model.stages.current_sensor)
      line("  current: {noise: ", num(model.current_sigma_Nm),
           "}  # sigma_tau of the motor currents, as torque at the wheel [N m]");
  }
  if (s.plant) {
    const PlantSpec& p = *s.plant;
    if (p.type == PlantType::kinematic) {
      line("plant: {type: kinematic}");
    } else {
      const MotorSpec& mo = p.motor;
      line("plant:");
      line("  type: dynamic");
      line("  mass: ", num(p.mass_kg), "  # m [kg]");
      line("  yaw_inertia: ", num(p.yaw_inertia_kgm2), "  # I_z about the centre of mass [kg m^2]");
      line("  com_offset: ", vec(p.com_offset_m.data(), 2), "  # [m]");
      line("  wheel_inertia: ", num(p.wheel_inertia_kgm2), "  # J_w [kg m^2]");
      line("  wheel_damping: ", num(p.wheel_damping_Nms), "  # b_w [N m s/rad]");
      line("  friction: ", num(p.friction), "  # mu [-]");
      line("  slip_velocity: ", num(p.slip_velocity_m_s), "  # v_s [m/s]");
      line("  rolling_resistance: ", num(p.rolling_resistance), "  # c_rr [-]");
      line("  wheel_radius: ", num(p.wheel_radius_m.value_or(s.robot.wheel_radius_m)),
           "  # the wheels' true a [m]; the controller's model assumes robot.wheel_radius");
      line("  substeps: ", std::to_string(p.substeps), "  # plant steps per motor period");
      line("  motor: {stall_torque: ", num(mo.stall_torque_Nm), ", free_speed: ", num(mo.free_speed_rad_s),
           ", max_torque: ", num(mo.max_torque_Nm), ", kp: ", num(mo.kp_Nms), ", ki: ", num(mo.ki_Nm), ", period: ",
           num(model.dyn.period_s), "}  # [N m], [rad/s], [N m], [N m s/rad], [N m/rad], [s]");
    }
  }
  line("simulation:");
  line("  dt: ", num(s.simulation.dt_s), "  # [s]");
  line("  duration: ", num(s.simulation.duration_s), "  # [s], ", std::to_string(model.steps), " steps");
  line("  integrator: ", to_string(s.simulation.integrator));
  const bool draws = std::any_of(s.faults.begin(), s.faults.end(),
                                 [](const FaultSpec& f) { return f.onset_uniform_s || f.health_uniform; });
  if (s.sensors.present || draws) o += resolved_seed_line(model.seed).substr(1);
  line("  steady_window: ", num(s.simulation.steady_window_or_default()), "  # [s]");
  return o;
}

}  // namespace ftcsim::io

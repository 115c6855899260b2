#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ftcsim/core/error.hpp"
#include "ftcsim/io/scenario_io.hpp"

namespace ftcsim::io {

namespace {
std::string num(double v) { return format_number(v); }
std::string vec(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}
}  // namespace

std::string resolved_yaml(const Scenario& s, const Plan& p) {
  std::string o;
  auto line = [&o](const std::string& l) { o += l + "\n"; };
  line("# ftcsim resolved scenario: every default made explicit; running this file repeats the run exactly.");
  line("name: " + nlohmann::json(s.name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  line("robot:");
  line("  wheel_radius: " + num(s.robot.wheel_radius_m) + "  # a [m]");
  line("  half_length: " + num(s.robot.half_length_m) + "  # L [m]");
  line("  half_width: " + num(s.robot.half_width_m) + "  # d [m]");
  if (s.robot.configuration != 0)
    line("  configuration: " + std::to_string(s.robot.configuration) + "  # roller angles [deg] " +
         vec(s.robot.roller_angles_deg.data(), 4));
  else
    line("  roller_angles_deg: " + vec(s.robot.roller_angles_deg.data(), 4));
  if (s.faults.empty()) {
    line("faults: []");
  } else {
    line("faults:");
    for (const auto& f : s.faults)
      line(fmt::format("  - {{wheel: {}, health: {}, onset: {}}}  # wheel {}, onset [s]", kWheelNames[f.wheel],
                       num(f.health), num(f.onset_s), f.wheel + 1));
  }
  const ControllerSpec& c = s.controller;
  line("controller:");
  line(std::string("  allocation: ") + to_string(c.allocation));
  line("  gain: " + (c.gain_is_scalar ? num(c.gain(0)) : vec(c.gain.data(), 3)) + "  # Kp [1/s]");
  line(std::string("  guidance: ") + to_string(c.guidance));
  line("  detection_delay: " + num(c.detection_delay_s) + "  # [s]");
  line("  lookahead: " + num(c.lookahead_s) + "  # [s]");
  line("trajectory:");
  std::visit(
      [&](const auto& t) {
        using T = std::decay_t<decltype(t)>;
        line(std::string("  type: ") + trajectory_type(Trajectory{t}));
        auto heading = [&](HeadingMode h, double rad) {
          line(std::string("  heading: ") + to_string(h));
          if (h == HeadingMode::fixed) line("  heading_rad: " + num(rad));
        };
        if constexpr (std::is_same_v<T, Setpoint>) {
          line("  target: " + vec(t.target.data(), 3) + "  # [x m, y m, psi rad]");
        } else if constexpr (std::is_same_v<T, Circle>) {
          line("  center: " + vec(t.center_m.data(), 2) + "  # [m]");
          line("  radius: " + num(t.radius_m) + "  # [m]");
          if (t.period_s > 0)
            line("  period: " + num(t.period_s) + "  # [s]");
          else
            line("  speed: " + num(t.speed_m_s) + "  # [m/s]");
          line("  phase_rad: " + num(t.phase_rad));
          line(std::string("  direction: ") + (t.clockwise ? "cw" : "ccw"));
          heading(t.heading, t.heading_rad);
        } else if constexpr (std::is_same_v<T, Line>) {
          line("  start: " + vec(t.start_m.data(), 2) + "  # [m]");
          line("  velocity: " + vec(t.velocity_m_s.data(), 2) + "  # [m/s]");
          heading(t.heading, t.heading_rad);
        } else {
          line("  center: " + vec(t.center_m.data(), 2) + "  # [m]");
          line("  amplitude: " + vec(t.amplitude_m.data(), 2) + "  # [m]");
          line("  period: " + num(t.period_s) + "  # [s]");
          heading(t.heading, t.heading_rad);
        }
      },
      s.trajectory);
  line("initial_pose: " + vec(p.eta0.data(), 3) + "  # [x m, y m, psi rad]");
  line("simulation:");
  line("  dt: " + num(s.simulation.dt_s) + "  # [s]");
  line("  duration: " + num(s.simulation.duration_s) + "  # [s], " + std::to_string(p.steps) + " steps");
  line(std::string("  integrator: ") + to_string(s.simulation.integrator));
  line("  steady_window: " + num(s.simulation.steady_window_s.value_or(0.1 * s.simulation.duration_s)) + "  # [s]");
  return o;
}

}  // namespace ftcsim::io

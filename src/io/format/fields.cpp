#include "ftcsim/io/format/fields.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/error.hpp"

namespace ftcsim::io {

namespace {

// Key path templates in FieldId order: each '#' takes the next index; indices left over follow as ".i".
constexpr std::array<std::string_view, static_cast<std::size_t>(FieldId::count_)> kKeys = {
    "",
    "robot",
    "robot.wheel_radius",
    "robot.half_length",
    "robot.half_width",
    "robot.configuration",
    "robot.roller_angles_deg",
    "robot.max_wheel_speed",
    "robot.max_wheel_acceleration",
    "robot.motor_time_constant",
    "faults",
    "faults.#.wheel",
    "faults.#.health",
    "faults.#.health.uniform",
    "faults.#.onset",
    "faults.#.onset.uniform",
    "faults.#.duration",
    "faults.#.period",
    "faults.#.duty",
    "faults.#.speed",
    "faults.#.detection_delay",
    "controller.allocation",
    "controller.desaturation",
    "controller.wls",
    "controller.wls.gamma",
    "controller.wls.twist_weight",
    "controller.wls.max_iterations",
    "controller.gain",
    "controller.guidance",
    "controller.los_axis",
    "controller.unicycle",
    "controller.unicycle.k_x",
    "controller.unicycle.k_y",
    "controller.unicycle.k_theta",
    "controller.unicycle.k_psi",
    "controller.unicycle.polar_gamma",
    "controller.unicycle.polar_k",
    "controller.unicycle.polar_h",
    "controller.unicycle.capture_radius",
    "controller.health",
    "controller.detection_delay",
    "controller.fdi",
    "controller.fdi.cusum_drift",
    "controller.fdi.cusum_threshold",
    "controller.fdi.forgetting",
    "controller.fdi.min_excitation",
    "controller.fdi.hysteresis",
    "controller.fdi.hold",
    "controller.fdi.dead_health",
    "controller.lookahead",
    "controller.hold",
    "trajectory",
    "trajectory.file",
    "trajectory.samples",
    "trajectory.target",
    "trajectory.center",
    "trajectory.radius",
    "trajectory.period",
    "trajectory.speed",
    "trajectory.phase_rad",
    "trajectory.heading",
    "trajectory.heading_rad",
    "trajectory.start",
    "trajectory.velocity",
    "trajectory.points",
    "trajectory.max_speed",
    "trajectory.max_acceleration",
    "trajectory.blend_radius",
    "trajectory.amplitude",
    "initial_pose",
    "sensors",
    "sensors.encoders",
    "sensors.encoders.noise",
    "sensors.encoders.ticks_per_revolution",
    "sensors.pose.noise_xy",
    "sensors.pose.noise_psi",
    "simulation.dt",
    "simulation.duration",
    "simulation.seed",
    "simulation.steady_window",
    "faults.#.type",
    "simulation.integrator",
    "plant",
    "plant.type",
    "plant.mass",
    "plant.yaw_inertia",
    "plant.com_offset",
    "plant.wheel_inertia",
    "plant.wheel_damping",
    "plant.friction",
    "plant.slip_velocity",
    "plant.rolling_resistance",
    "plant.substeps",
    "plant.motor",
    "plant.motor.stall_torque",
    "plant.motor.free_speed",
    "plant.motor.max_torque",
    "plant.motor.kp",
    "plant.motor.ki",
    "plant.motor.period",
    "faults.#.known_health",
    "plant.wheel_radius",
    "sensors.current",
    "sensors.current.noise",
    "controller.fdi.window",
};
static_assert(kKeys.back() == "controller.fdi.window", "kKeys follows FieldId");

}  // namespace

std::string field_key(const Field& f) {
  const auto id = static_cast<std::size_t>(f.id);
  const std::string_view tpl = id < kKeys.size() ? kKeys[id] : std::string_view("?");
  std::string out;
  std::size_t next = 0;
  for (const char c : tpl) {
    if (c != '#') {
      out += c;
      continue;
    }
    out += next < f.index.size() && f.index[next] >= 0 ? std::to_string(f.index[next]) : "#";
    ++next;
  }
  for (; next < f.index.size() && f.index[next] >= 0; ++next) out += "." + std::to_string(f.index[next]);
  return out;
}

std::string with_mentions(std::string_view text, const std::vector<Field>& mentions) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '{' && i + 2 < text.size() && text[i + 2] == '}' && text[i + 1] >= '0' && text[i + 1] <= '9') {
      const auto m = static_cast<std::size_t>(text[i + 1] - '0');
      if (m < mentions.size()) {
        out += field_key(mentions[m]);
        i += 2;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

std::string hint_text(const Hint& h) {
  switch (h.kind) {
    case HintKind::none: return {};
    case HintKind::fraction_not_percent:
      return "; did you mean " + format_number(h.value / 100) + "? (health is a fraction, not a percentage)";
    case HintKind::metres_not_millimetres:
      return "; did you mean " + format_number(h.value / 1000) + " (" + format_number(h.value) + " mm)?";
    case HintKind::rad_s_not_rpm:
      return "; is it in rpm? " + format_number(h.value) + " rpm = " +
             format_number(std::round(h.value * limits::kRadPerSecondPerRpm * 10) / 10) + " rad/s (the key is in rad/s)";
    case HintKind::seconds_not_milliseconds:
      return "; did you mean " + format_number(h.value / 1000) + " (" + format_number(h.value) + " ms)?";
  }
  return {};
}

std::string error_message(const ScenarioError& e) {
  return problem_message(field_key(e.field()), with_mentions(e.problem(), e.mentions()) + hint_text(e.hint()),
                         with_mentions(e.got(), e.mentions()), with_mentions(e.expected(), e.mentions()));
}

std::string warning_message(const Warning& w) { return with_mentions(w.message, w.mentions) + hint_text(w.hint); }

}  // namespace ftcsim::io

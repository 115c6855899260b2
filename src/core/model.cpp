#include "ftcsim/core/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"

namespace ftcsim {

namespace {

using std::isfinite;

void require_finite(const std::string& key, double v) {
  if (!isfinite(v)) throw ScenarioError(key, "must be a finite number", format_number(v), "a finite number");
}
void require_positive(const std::string& key, double v) {
  require_finite(key, v);
  if (!(v > 0)) throw ScenarioError(key, "must be positive", format_number(v), "a number > 0");
}
void require_nonnegative(const std::string& key, double v) {
  require_finite(key, v);
  if (v < 0) throw ScenarioError(key, "must not be negative", format_number(v), "a number >= 0");
}
void require_finite(const std::string& key, const Vec2& v) {
  for (int i = 0; i < 2; ++i) require_finite(key + "." + std::to_string(i), v(i));
}

// First sample k with k*dt >= t (within a tiny slack so that 20.0 / 0.001 lands on k = 20000).
std::int64_t first_sample_at_or_after(double t_s, double dt_s) {
  if (t_s <= 0) return 0;
  return static_cast<std::int64_t>(std::ceil(t_s / dt_s - limits::kOnsetSlack_steps));
}

void validate_trajectory(const Trajectory& tr) {
  std::visit(
      [](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Setpoint>) {
          for (int i = 0; i < 3; ++i) require_finite("trajectory.target." + std::to_string(i), x.target(i));
        } else if constexpr (std::is_same_v<T, Circle>) {
          require_finite("trajectory.center", x.center_m);
          require_positive("trajectory.radius", x.radius_m);
          if (x.period_s != 0)
            require_positive("trajectory.period", x.period_s);
          else
            require_positive("trajectory.speed", x.speed_m_s);
          require_finite("trajectory.phase_rad", x.phase_rad);
          require_finite("trajectory.heading_rad", x.heading_rad);
        } else if constexpr (std::is_same_v<T, Line>) {
          require_finite("trajectory.start", x.start_m);
          require_finite("trajectory.velocity", x.velocity_m_s);
          require_finite("trajectory.heading_rad", x.heading_rad);
          if (x.heading == HeadingMode::tangent && x.velocity_m_s.norm() == 0)
            throw ScenarioError("trajectory.heading", "a tangent heading needs a non-zero velocity", "velocity [0, 0]",
                                "heading: fixed, or a non-zero velocity");
        } else {
          require_finite("trajectory.center", x.center_m);
          require_positive("trajectory.amplitude.0", x.amplitude_m.x());
          require_positive("trajectory.amplitude.1", x.amplitude_m.y());
          require_positive("trajectory.period", x.period_s);
          require_finite("trajectory.heading_rad", x.heading_rad);
        }
      },
      tr);
}

// A per-wheel parameter: every entry must satisfy `check`; the key names the entry when it was a list.
template <class Check>
void require_per_wheel(const std::string& key, const PerWheel& v, Check check) {
  for (int w = 0; w < kWheels; ++w) check(v.per_wheel ? key + "." + std::to_string(w) : key, v.value(w));
}

ActuatorModel make_actuators(const RobotSpec& rb, double dt_s) {
  ActuatorModel a;
  auto positive_or_unlimited = [](const std::string& key, double v) {
    if (std::isnan(v) || !(v > 0))
      throw ScenarioError(key, "must be positive", format_number(v), "a number > 0 [per wheel], or unlimited");
  };
  require_per_wheel("robot.max_wheel_speed", rb.max_wheel_speed_rad_s, positive_or_unlimited);
  require_per_wheel("robot.max_wheel_acceleration", rb.max_wheel_acceleration_rad_s2, positive_or_unlimited);
  require_per_wheel("robot.motor_time_constant", rb.motor_time_constant_s, require_nonnegative);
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
    throw ScenarioError("controller.desaturation",
                        std::string("desaturation applies to pinv and weighted_pinv only; ") + to_string(c.allocation) +
                            " respects the limits itself",
                        to_string(c.desaturation), "no desaturation key with allocation " + std::string(to_string(c.allocation)));
  if (c.wls_given && c.allocation != Allocation::wls)
    throw ScenarioError("controller.wls", "wls settings given, but the allocation is not wls",
                        std::string("allocation ") + to_string(c.allocation), "allocation: wls, or no wls key");
  const WlsParams& w = c.wls;
  require_positive("controller.wls.gamma", w.gamma);
  for (int i = 0; i < 3; ++i) require_nonnegative("controller.wls.twist_weight." + std::to_string(i), w.twist_weight(i));
  if (w.twist_weight.maxCoeff() == 0.0)
    throw ScenarioError("controller.wls.twist_weight", "all twist weights are zero: wls would command nothing",
                        "[0, 0, 0]", "at least one weight > 0");
  if (w.max_iterations < 1 || w.max_iterations > limits::kWlsMaxIterationsLimit)
    throw ScenarioError("controller.wls.max_iterations", "out of range", std::to_string(w.max_iterations),
                        "1 .. " + std::to_string(limits::kWlsMaxIterationsLimit));
}

void validate_guidance(const ControllerSpec& c) {
  const bool los_capable = c.guidance == Guidance::automatic || c.guidance == Guidance::line_of_sight;
  if (c.los_axis_given && !los_capable)
    throw ScenarioError("controller.los_axis", "los_axis applies to line-of-sight guidance only",
                        std::string("guidance ") + to_string(c.guidance),
                        "guidance auto or line_of_sight, or no los_axis key");
  if (c.unicycle_given && c.guidance != Guidance::unicycle)
    throw ScenarioError("controller.unicycle", "unicycle gains given, but the guidance is not unicycle",
                        std::string("guidance ") + to_string(c.guidance), "guidance: unicycle, or no unicycle key");
  const UnicycleGains& g = c.unicycle;
  require_positive("controller.unicycle.k_x", g.k_x_1_s);
  require_positive("controller.unicycle.k_y", g.k_y_1_m2);
  require_positive("controller.unicycle.k_theta", g.k_theta_1_m);
  require_positive("controller.unicycle.polar_gamma", g.polar_gamma_1_s);
  require_positive("controller.unicycle.polar_k", g.polar_k_1_s);
  require_nonnegative("controller.unicycle.polar_h", g.polar_h);
  require_positive("controller.unicycle.capture_radius", g.capture_radius_m);
}

// Body angle of the forward axis, with the sign closest to body +x (LOS with los_axis: forward).
double forward_axis_angle(const VirtualAxle& ax) {
  if (ax.mode == AxleMode::full || ax.mode == AxleMode::translation_only) return 0.0;
  Vec2 f = ax.f;
  if (f.x() < 0 || (f.x() == 0 && f.y() < 0)) f = -f;
  return std::atan2(f.y(), f.x());
}

}  // namespace

Model make_model(const Scenario& s) {
  Model p;
  // Robot.
  const RobotSpec& rb = s.robot;
  require_positive("robot.wheel_radius", rb.wheel_radius_m);
  require_positive("robot.half_length", rb.half_length_m);
  require_positive("robot.half_width", rb.half_width_m);
  Geometry g{rb.wheel_radius_m, rb.half_length_m, rb.half_width_m, {}};
  const char* layout_key = rb.configuration == 0 ? "robot.roller_angles_deg" : "robot.configuration";
  if (rb.configuration != 0) {
    if (rb.configuration < 1 || rb.configuration > 4)
      throw ScenarioError(layout_key, "unknown configuration preset", std::to_string(rb.configuration),
                          "1, 2, 3 or 4, or robot.roller_angles_deg");
    const auto deg = preset_roller_angles_deg(rb.configuration);
    for (int i = 0; i < kWheels; ++i) g.gamma_rad[i] = deg[i] * kPi / 180.0;
  } else {
    for (int i = 0; i < kWheels; ++i) {
      const std::string key = std::string(layout_key) + "." + std::to_string(i);
      const double deg = rb.roller_angles_deg[i];
      require_finite(key, deg);
      if (!(std::abs(deg) < limits::kMaxRollerAngle_deg))
        throw ScenarioError(key, "roller angle out of range", format_number(deg), "|gamma| < 90 degrees");
      g.gamma_rad[i] = deg * kPi / 180.0;
    }
  }
  p.kin = make_kinematics(g, layout_key);

  // Simulation.
  const SimulationSpec& sim = s.simulation;
  require_positive("simulation.dt", sim.dt_s);
  require_positive("simulation.duration", sim.duration_s);
  const double ratio = sim.duration_s / sim.dt_s;
  if (!(ratio <= static_cast<double>(limits::kMaxSteps)))
    throw ScenarioError("simulation.duration", "too many steps", format_number(ratio) + " steps",
                        "duration / dt <= " + std::to_string(limits::kMaxSteps));
  const double n_round = std::round(ratio);
  const double step_tol =
      std::max(limits::kStepRatioAbsTol, limits::kStepRatioUlps * std::numeric_limits<double>::epsilon() * ratio);
  if (n_round < 1 || std::abs(ratio - n_round) > step_tol)
    throw ScenarioError("simulation.dt", "duration / dt must be a whole number of steps",
                        format_number(sim.duration_s) + " / " + format_number(sim.dt_s) + " = " + format_number(ratio),
                        "an integer, up to the rounding of the division");
  p.dt_s = sim.dt_s;
  p.steps = static_cast<std::int64_t>(n_round);
  p.integrator = sim.integrator;
  const double window = sim.steady_window_or_default();
  require_positive("simulation.steady_window", window);
  if (window > sim.duration_s * (1 + limits::kStepRatioAbsTol))
    throw ScenarioError("simulation.steady_window", "longer than the run", format_number(window),
                        "at most duration = " + format_number(sim.duration_s));
  p.k_steady_begin = std::clamp<std::int64_t>(first_sample_at_or_after(sim.duration_s - window, sim.dt_s), 0, p.steps);

  // Controller.
  const ControllerSpec& c = s.controller;
  for (int i = 0; i < 3; ++i)
    require_positive(c.gain_is_scalar ? std::string("controller.gain") : "controller.gain." + std::to_string(i),
                     c.gain(i));
  p.Kp = c.gain;
  require_nonnegative("controller.detection_delay", c.detection_delay_s);
  require_nonnegative("controller.lookahead", c.lookahead_s);
  p.lookahead_s = c.lookahead_s;
  if (c.lookahead_s > 0 && (c.guidance == Guidance::none || c.guidance == Guidance::unicycle))
    p.warnings.push_back({"controller.lookahead", std::string("applies to line-of-sight guidance only; unused with guidance ") +
                                                      to_string(c.guidance)});
  validate_allocation(c);
  validate_guidance(c);
  p.allocation = {c.allocation, c.desaturation, c.wls};
  p.unicycle = c.unicycle;

  // Actuators.
  p.actuators = make_actuators(rb, p.dt_s);
  p.fast_path = p.actuators.ideal();
  if (!p.actuators.speed_limited && c.desaturation != Desaturation::none)
    p.warnings.push_back({"controller.desaturation", "has no effect without robot.max_wheel_speed (the wheels are unlimited)"});
  if (!p.actuators.speed_limited && limit_aware(c.allocation))
    p.warnings.push_back({"controller.allocation", std::string(to_string(c.allocation)) +
                                                       " without robot.max_wheel_speed is the weighted pseudo-inverse "
                                                       "(no limit to respect)"});

  // Trajectory and initial pose.
  validate_trajectory(s.trajectory);
  p.trajectory = s.trajectory;
  std::visit(
      [](auto& x) {
        if constexpr (requires { x.derive(); }) x.derive();
      },
      p.trajectory);
  p.reference_stands_still =
      std::holds_alternative<Setpoint>(p.trajectory) ||
      (std::holds_alternative<Line>(p.trajectory) && std::get<Line>(p.trajectory).velocity_m_s.norm() == 0);
  if (s.initial_pose) {
    for (int i = 0; i < 3; ++i) require_finite("initial_pose." + std::to_string(i), (*s.initial_pose)(i));
    p.eta0 = *s.initial_pose;
  } else {
    p.eta0 = reference_at(p.trajectory, 0.0).eta_d;
  }

  // Faults.
  bool seen[kWheels] = {false, false, false, false};
  std::vector<std::int64_t> bounds{0};
  for (std::size_t f = 0; f < s.faults.size(); ++f) {
    const FaultSpec& fs = s.faults[f];
    const std::string key = "faults." + std::to_string(f);
    if (fs.wheel < 0 || fs.wheel >= kWheels)
      throw ScenarioError(key + ".wheel", "no such wheel", std::to_string(fs.wheel + 1),
                          "1..4 or front_left, rear_left, rear_right, front_right");
    if (seen[fs.wheel])
      throw ScenarioError(key + ".wheel", "the same wheel appears twice in faults",
                          std::string(kWheelNames[fs.wheel]), "each wheel at most once");
    seen[fs.wheel] = true;
    require_finite(key + ".health", fs.health);
    if (fs.health < 0 || fs.health > 1)
      throw ScenarioError(key + ".health", "health out of range", format_number(fs.health), "0 <= health <= 1");
    require_nonnegative(key + ".onset", fs.onset_s);
    if (fs.onset_s > sim.duration_s)
      p.warnings.push_back({key + ".onset", "onset " + format_number(fs.onset_s) + " s is after the end of the run (" +
                                                format_number(sim.duration_s) + " s); this fault never acts"});
    bounds.push_back(first_sample_at_or_after(fs.onset_s, p.dt_s));
    bounds.push_back(first_sample_at_or_after(fs.onset_s + c.detection_delay_s, p.dt_s));
  }
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());

  const Mat34& B = p.kin.B;
  for (std::int64_t k : bounds) {
    if (k > p.steps) break;
    Phase ph;
    ph.k_begin = k;
    ph.t_begin_s = static_cast<double>(k) * p.dt_s;
    for (std::size_t f = 0; f < s.faults.size(); ++f) {
      const FaultSpec& fs = s.faults[f];
      if (k >= first_sample_at_or_after(fs.onset_s, p.dt_s)) ph.lambda(fs.wheel) = fs.health;
      if (knows_health(c.allocation) && k >= first_sample_at_or_after(fs.onset_s + c.detection_delay_s, p.dt_s))
        ph.lambda_known(fs.wheel) = fs.health;
    }
    int dead = 0;
    for (int i = 0; i < kWheels; ++i) dead += ph.lambda(i) == 0.0;
    if (dead > 2)
      throw ScenarioError("faults", "fewer than two working wheels from t = " + format_number(ph.t_begin_s) + " s",
                          std::to_string(dead) + " wheels with health 0",
                          "at most two failed wheels (three faults are outside the model's scope)");
    const Mat34 BH = B * ph.lambda.asDiagonal();
    if (matrix_rank(BH) < 2)
      throw ScenarioError("faults", "the working wheels cannot steer the platform from t = " +
                                        format_number(ph.t_begin_s) + " s", "rank(B H) < 2", "rank(B H) >= 2");
    ph.alloc = make_allocation_problem(p.allocation, B, ph.lambda_known, p.actuators.max_speed_rad_s);
    ph.allocation_rank = knows_health(c.allocation) ? matrix_rank(Mat34(B * ph.lambda_known.asDiagonal())) : 3;
    ph.M = BH * ph.alloc.A;
    ph.delivers_exactly = (ph.M - Mat3::Identity()).cwiseAbs().maxCoeff() <= limits::kExactTwistTol;
    ph.effective_rank = matrix_rank(ph.M);
    if (knows_health(c.allocation) && ph.allocation_rank == 2)
      ph.axle = virtual_axle(Mat34(B * ph.lambda_known.asDiagonal()), std::hypot(g.L_m, g.d_m));
    switch (c.guidance) {
      case Guidance::none: ph.line_of_sight = false; break;
      case Guidance::line_of_sight: ph.line_of_sight = true; break;
      case Guidance::automatic: ph.line_of_sight = knows_health(c.allocation) && ph.allocation_rank < 3; break;
      case Guidance::unicycle: ph.unicycle = ph.axle.mode != AxleMode::full; break;
    }
    if (ph.line_of_sight && c.los_axis == LosAxis::forward) ph.los_axis_rad = forward_axis_angle(ph.axle);
    p.fast_path = p.fast_path && !ph.unicycle;
    p.phases.push_back(ph);
  }
  if (c.guidance == Guidance::unicycle && std::none_of(p.phases.begin(), p.phases.end(), [](const Phase& ph) { return ph.unicycle; }))
    p.warnings.push_back({"controller.guidance", !knows_health(c.allocation)
                                                     ? "unicycle never engages with allocation pinv (it does not know "
                                                       "the health); eq. (12) runs throughout"
                                                     : "unicycle never engages: the known health never leaves two "
                                                       "working wheels; eq. (12) runs throughout"});
  return p;
}

}  // namespace ftcsim

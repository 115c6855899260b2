// The reference: trajectories with analytic pose eta_d(t) and velocity eta_d_dot(t).
#pragma once
#include <cmath>
#include <numbers>
#include <iterator>
#include <variant>

#include "ftcsim/core/scalar_lane.hpp"
#include "ftcsim/core/paths.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

// waypoints: given per waypoint and interpolated along the path (type waypoints only).
enum class HeadingMode { fixed, tangent, waypoints };
inline constexpr EnumName<HeadingMode> kHeadingModeNames[] = {{"fixed", HeadingMode::fixed}, {"tangent", HeadingMode::tangent}, {"waypoints", HeadingMode::waypoints}};
inline constexpr const char* to_string(HeadingMode v) { return name_of(kHeadingModeNames, v); }

struct Reference {
  Pose eta_d;      // desired pose [m, m, rad]
  Vec3 eta_d_dot;  // desired velocity [m/s, m/s, rad/s]
};

struct Setpoint {
  Pose target;  // [x m, y m, psi rad]
  Reference at(double) const { return {target, Vec3::Zero()}; }
  Vec2 accel_m_s2(double) const { return Vec2::Zero(); }
};

struct Circle {
  Vec2 center_m{0, 0};
  double radius_m{1.0};
  double speed_m_s{0.2};  // used when period_s == 0
  double period_s{0.0};   // > 0: one lap per period, overrides speed
  bool clockwise{false};
  double phase_rad{0.0};
  HeadingMode heading{HeadingMode::fixed};
  double heading_rad{0.0};  // used when heading is fixed
  double omega_rad_s{0.2};  // derived by derive(): + ccw, - cw

  void derive() {
    const double w = period_s > 0 ? 2 * kPi / period_s : speed_m_s / radius_m;
    omega_rad_s = clockwise ? -w : w;
  }

  Reference at(double t) const {
    const double th = phase_rad + omega_rad_s * t;
    const double c = std::cos(th), s = std::sin(th);
    Reference r;
    r.eta_d << center_m.x() + radius_m * c, center_m.y() + radius_m * s,
        heading == HeadingMode::tangent ? th + std::copysign(kPi / 2, omega_rad_s) : heading_rad;
    r.eta_d_dot << -radius_m * omega_rad_s * s, radius_m * omega_rad_s * c,
        heading == HeadingMode::tangent ? omega_rad_s : 0.0;
    return r;
  }
  // Second derivative of the reference position [m/s^2] (the unicycle law's feed-forward yaw rate).
  Vec2 accel_m_s2(double t) const {
    const double th = phase_rad + omega_rad_s * t, w2 = omega_rad_s * omega_rad_s;
    return {-radius_m * w2 * std::cos(th), -radius_m * w2 * std::sin(th)};
  }
};

struct Line {
  Vec2 start_m{0, 0};
  Vec2 velocity_m_s{0.2, 0};
  HeadingMode heading{HeadingMode::fixed};
  double heading_rad{0.0};

  Reference at(double t) const {
    Reference r;
    const double psi = heading == HeadingMode::tangent ? std::atan2(velocity_m_s.y(), velocity_m_s.x()) : heading_rad;
    r.eta_d << start_m + velocity_m_s * t, psi;
    r.eta_d_dot << velocity_m_s, 0.0;
    return r;
  }
  Vec2 accel_m_s2(double) const { return Vec2::Zero(); }
};

// center + (ax sin(w t), ay sin(2 w t)), w = 2 pi / period.
struct FigureEight {
  Vec2 center_m{0, 0};
  Vec2 amplitude_m{1, 0.5};
  double period_s{60.0};
  HeadingMode heading{HeadingMode::fixed};
  double heading_rad{0.0};
  double omega_rad_s{2 * kPi / 60.0};  // derived by derive()

  void derive() { omega_rad_s = 2 * kPi / period_s; }

  Reference at(double t) const {
    const double w = omega_rad_s;
    const double s1 = std::sin(w * t), c1 = std::cos(w * t);
    const double s2 = std::sin(2 * w * t), c2 = std::cos(2 * w * t);
    const double vx = amplitude_m.x() * w * c1, vy = 2 * amplitude_m.y() * w * c2;
    Reference r;
    r.eta_d << center_m.x() + amplitude_m.x() * s1, center_m.y() + amplitude_m.y() * s2, heading_rad;
    r.eta_d_dot << vx, vy, 0.0;
    if (heading == HeadingMode::tangent) {
      const double axx = -amplitude_m.x() * w * w * s1, ayy = -4 * amplitude_m.y() * w * w * s2;
      r.eta_d(2) = std::atan2(vy, vx);
      r.eta_d_dot(2) = (vx * ayy - vy * axx) / (vx * vx + vy * vy);
    }
    return r;
  }
  Vec2 accel_m_s2(double t) const {
    const double w = omega_rad_s;
    return {-amplitude_m.x() * w * w * std::sin(w * t), -4 * amplitude_m.y() * w * w * std::sin(2 * w * t)};
  }
};

using Trajectory = std::variant<Setpoint, Circle, Line, FigureEight, Waypoints, Sampled>;

// The scenario's `type` of each alternative, in variant order.
enum class TrajectoryType { setpoint, circle, line, figure_eight, waypoints, csv };
inline constexpr EnumName<TrajectoryType> kTrajectoryTypeNames[] = {{"setpoint", TrajectoryType::setpoint}, {"circle", TrajectoryType::circle}, {"line", TrajectoryType::line}, {"figure_eight", TrajectoryType::figure_eight}, {"waypoints", TrajectoryType::waypoints}, {"csv", TrajectoryType::csv}};
inline constexpr const char* to_string(TrajectoryType v) { return name_of(kTrajectoryTypeNames, v); }
static_assert(std::size(kTrajectoryTypeNames) == std::variant_size_v<Trajectory>);
inline const char* trajectory_type(const Trajectory& t) { return kTrajectoryTypeNames[t.index()].name; }

inline Reference reference_at(const Trajectory& tr, double t) {
  return std::visit([t](const auto& x) { return x.at(t); }, tr);
}

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) { return lanes::wrap<lanes::ScalarLane>(a); }

}  // namespace ftcsim

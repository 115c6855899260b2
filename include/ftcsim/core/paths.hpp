// The reference, for paths given as data: a polyline through waypoints with a trapezoidal speed
// profile and optional circular blends, and a sampled reference (t, x, y, psi) interpolated linearly or with a
// cubic spline. Both have analytic pose, velocity and acceleration (docs/trajectories.md).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftcsim/core/types.hpp"

namespace ftcsim {

struct Reference;
enum class HeadingMode;

// --- waypoints ---

// One piece of the planned path: a straight line or a circular arc, at arc length s0 .. s0 + length.
struct PathPiece {
  bool arc{false};
  Vec2 p0_m{Vec2::Zero()};          // start point
  Vec2 dir{Vec2::Zero()};           // line: unit direction
  Vec2 center_m{Vec2::Zero()};      // arc: centre
  double radius_m{0};
  double phi0_rad{0};  // arc: polar angle of p0 about the centre
  double turn{1};      // arc: +1 counter-clockwise, -1 clockwise
  double s0_m{0};
  double length_m{0};
  double v_limit_m_s{0};  // min(max_speed, sqrt(max_acceleration * radius)) on an arc
  double psi0_rad{0};     // tangent heading at p0, unwrapped along the path
};

// One phase of the speed profile: constant tangential acceleration a from (t0, s0, v0).
struct SpeedPhase {
  double t0_s, s0_m, v0_m_s, a_m_s2;
  int piece;
};

struct PathPlan {
  std::vector<PathPiece> pieces;
  std::vector<SpeedPhase> phases;
  std::vector<double> station_s_m;  // arc length at which each waypoint is passed (heading: waypoints)
  double length_m{0};
  double end_time_s{0};
};

struct Waypoints {
  std::vector<Vec3> points;  // [x m, y m, psi rad]; psi is used with heading: waypoints only
  double max_speed_m_s{0};
  double max_acceleration_m_s2{0};
  double blend_radius_m{0};  // 0: stop at every waypoint
  HeadingMode heading{};
  double heading_rad{0};  // heading: fixed
  std::shared_ptr<const PathPlan> plan;  // derived by derive()

  // Plans the path; throws ScenarioError (field trajectory_points, index 3, ...) when it cannot be planned.
  void derive();
  Reference at(double t) const;
  Vec2 accel_m_s2(double t) const;
};

// --- sampled reference (type csv) ---

enum class Interpolation { linear, cubic };
inline constexpr EnumName<Interpolation> kInterpolationNames[] = {{"linear", Interpolation::linear}, {"cubic", Interpolation::cubic}};
inline constexpr const char* to_string(Interpolation v) { return name_of(kInterpolationNames, v); }

struct SampleTable {
  std::vector<double> t_s;
  std::vector<Vec3> eta;      // [x m, y m, psi rad]
  std::vector<Vec3> eta_dot;  // [m/s, m/s, rad/s]; empty when the velocity is not given
  std::string source;         // the file it was read from, as written (for the resolved scenario), or empty
  std::string source_sha256;  // SHA-256 of that file's bytes (the io layer reads it): a sweep's provenance
  std::vector<std::uint32_t> source_line;  // each row's line in that file (1-based), for messages
};

struct Sampled {
  std::shared_ptr<const SampleTable> table;
  Interpolation interpolation{Interpolation::linear};
  std::shared_ptr<const std::vector<Vec3>> second_derivative;  // cubic without velocities: spline moments

  // Checks the table and computes the spline; throws ScenarioError.
  void derive();
  Reference at(double t) const;
  Vec2 accel_m_s2(double t) const;
};

}  // namespace ftcsim

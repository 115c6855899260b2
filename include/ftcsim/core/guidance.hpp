// Guidance: the heading reference that eq. (12) tracks. Either the trajectory's heading, or the
// line-of-sight (LOS) heading toward the aim point when the platform is under-actuated (docs/model.md).
#pragma once
#include <cmath>
#include <type_traits>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/reference.hpp"

namespace ftcsim {

enum class Guidance { automatic, none, line_of_sight, unicycle };
inline constexpr EnumName<Guidance> kGuidanceNames[] = {{"auto", Guidance::automatic}, {"none", Guidance::none}, {"line_of_sight", Guidance::line_of_sight}, {"unicycle", Guidance::unicycle}};
inline constexpr const char* to_string(Guidance v) { return name_of(kGuidanceNames, v); }

// Which body axis LOS turns toward the aim point: body +x (the paper's law), or the achievable forward axis of
// the under-actuated platform (docs/two-fault-control.md).
enum class LosAxis { body_x, forward };
inline constexpr EnumName<LosAxis> kLosAxisNames[] = {{"body_x", LosAxis::body_x}, {"forward", LosAxis::forward}};
inline constexpr const char* to_string(LosAxis v) { return name_of(kLosAxisNames, v); }

// Guidance state that persists between samples.
struct LosState {
  double held_rad{0.0};  // last LOS heading, kept inside kLosHoldDistance_m of the aim point [rad]
};

struct HeadingReference {
  double psi_c_rad;   // heading the control law tracks [rad]
  bool feed_forward;  // add the trajectory's heading rate (off under LOS)
};

// psi_LOS = atan2(y_aim - y, x_aim - x) - axis_rad, aimed at the reference at t + lookahead_s; axis_rad is the
// body angle of the axis that LOS points at the aim (0: body +x). update_hold: only at samples, never inside
// RK4 stages.
template <class Traj>
inline HeadingReference heading_reference(bool line_of_sight, const Traj& traj, const Reference& r, double t,
                                          double lookahead_s, double axis_rad, const Pose& eta, LosState& los,
                                          bool update_hold) {
  if (!line_of_sight) return {r.eta_d(2), true};
  Vec2 aim = r.eta_d.template head<2>();
  if constexpr (!std::is_same_v<Traj, Setpoint>) {
    if (lookahead_s > 0) aim = traj.at(t + lookahead_s).eta_d.template head<2>();
  }
  const double dx = aim.x() - eta(0), dy = aim.y() - eta(1);
  double psi_c;
  if (dx * dx + dy * dy > limits::kLosHoldDistance_m * limits::kLosHoldDistance_m) {
    psi_c = std::atan2(dy, dx) - axis_rad;  // exact for axis 0: x - 0.0 == x
    if (update_hold) los.held_rad = psi_c;
  } else {
    psi_c = los.held_rad;
  }
  return {psi_c, false};
}

}  // namespace ftcsim

// The under-actuated platform (two dead wheels): the one linear constraint c . xi = 0 on the achievable body
// twists, and what it makes of the robot, a unicycle with a virtual axle point P and a forward axis f.
// Derivation: docs/two-fault-control.md.
#pragma once
#include "ftcsim/core/types.hpp"

namespace ftcsim {

enum class AxleMode {
  full,              // rank(B Hhat) = 3: no constraint
  centre_lookahead,  // P is off the centre: the centre velocity is fully steerable (feedback linearisation)
  axle_at_centre,    // P is (within tolerance) the centre: a unicycle at the centre (Kanayama / polar laws)
  translation_only,  // the constraint is r = 0: any translation, no rotation
};
inline constexpr const char* to_string(AxleMode m) {
  switch (m) {
    case AxleMode::full: return "full";
    case AxleMode::centre_lookahead: return "centre_lookahead";
    case AxleMode::axle_at_centre: return "axle_at_centre";
    case AxleMode::translation_only: return "translation_only";
  }
  return "?";
}

struct VirtualAxle {
  AxleMode mode{AxleMode::full};
  Vec3 c{Vec3::Zero()};   // unit left null vector of B Hhat: c . xi = 0 for every achievable twist
  Vec2 n{Vec2::Zero()};   // unit lateral direction (c_u, c_v) / |(c_u, c_v)|: P never moves along n
  double rho_m{0.0};      // c_r / |(c_u, c_v)| [m]: constraint n . (u, v) + rho r = 0
  Vec2 f{Vec2::Zero()};   // forward axis (n_v, -n_u), body frame; its sign is chosen when a law engages
  Vec2 P_m{Vec2::Zero()};  // virtual axle point rho (n_v, -n_u), body frame [m]
  // centre_lookahead: condition number of the map (v, omega) -> centre velocity, [f, -rho n] (SI units).
  double lookahead_condition{0.0};
};

// The virtual axle of B Hhat (3 x 4). length_scale_m (the robot's half diagonal) sets when P counts as the
// centre: |rho| < kAxleAtCentreRel * length_scale_m.
VirtualAxle virtual_axle(const Mat34& BH, double length_scale_m);

}  // namespace ftcsim

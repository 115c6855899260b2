// The plant: the paper's least-squares kinematics xi = B omega (eq. 3) and eta_dot = J(psi) xi (eq. 5).
#pragma once
#include "ftcsim/core/types.hpp"

namespace ftcsim {

// Body twist [m/s, m/s, rad/s] from the delivered wheel speeds omega [rad/s].
inline Twist body_twist(const Mat34& B, const Vec4& omega) { return Twist(B * omega); }

// Inertial pose rate J(psi) xi; cpsi/spsi are cos/sin of the heading.
inline Vec3 pose_rate(const Twist& xi, double cpsi, double spsi) {
  return {cpsi * xi(0) - spsi * xi(1), spsi * xi(0) + cpsi * xi(1), xi(2)};
}

}  // namespace ftcsim

// The control law of eq. (12): xi_c = J(psi)^T [eta_d_dot + Kp (eta_d - eta)], heading error wrapped.
#pragma once
#include "ftcsim/core/guidance.hpp"
#include "ftcsim/core/reference.hpp"

namespace ftcsim {

// Body-frame twist command xi_c [m/s, m/s, rad/s]. cpsi/spsi are cos/sin of eta(2). Forced inline: it is in
// every loop's hot path, and GCC's heuristics stop inlining it once the sampled loop grows.
[[gnu::always_inline]] inline Twist control_law(const Vec3& Kp, const Reference& r, const HeadingReference& h, const Pose& eta, double cpsi,
                        double spsi) {
  Vec3 v;
  if (h.feed_forward) {
    v = r.eta_d_dot;
    v(2) += Kp(2) * wrap_angle(h.psi_c_rad - eta(2));
  } else {
    v << r.eta_d_dot(0), r.eta_d_dot(1), Kp(2) * wrap_angle(h.psi_c_rad - eta(2));  // heading feed-forward 0
  }
  v(0) += Kp(0) * (r.eta_d(0) - eta(0));
  v(1) += Kp(1) * (r.eta_d(1) - eta(1));
  Twist xi_c;
  lanes::body_command<lanes::ScalarLane>(cpsi, spsi, v(0), v(1), xi_c(0), xi_c(1));  // J(psi)^T v
  xi_c(2) = v(2);
  return xi_c;
}

}  // namespace ftcsim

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
  return {cpsi * v(0) + spsi * v(1), -spsi * v(0) + cpsi * v(1), v(2)};  // J(psi)^T v
}

// Eq. (12) from the tracking error e = eta_d - eta (heading wrapped) when the law tracks the trajectory's own
// heading with feed-forward and sees the true pose: the same operations as control_law with
// h = {eta_d(2), true}, so the same numbers, without forming the error a second time.
[[gnu::always_inline]] inline Twist control_law_from_error(const Vec3& Kp, const Vec3& eta_d_dot, const Vec3& e,
                                                           double cpsi, double spsi) {
  const double v0 = eta_d_dot(0) + Kp(0) * e(0), v1 = eta_d_dot(1) + Kp(1) * e(1), v2 = eta_d_dot(2) + Kp(2) * e(2);
  return {cpsi * v0 + spsi * v1, -spsi * v0 + cpsi * v1, v2};  // J(psi)^T v
}

}  // namespace ftcsim

// Stages 2-3 for the under-actuated platform (guidance: unicycle): a twist command that satisfies the constraint
// c . xi = 0 exactly, from the virtual axle of the known health (docs/two-fault-control.md).
//   - centre_lookahead: the centre is a look-ahead point of the virtual unicycle; its velocity is steered straight
//     at the reference (feedback linearisation), the yaw rate follows from the constraint;
//   - axle_at_centre: moving references: an alignment phase on engagement turns the forward axis toward eq. (12)'s
//     velocity, then a Kanayama law tracks; an Aicardi-style polar law reaches set-points;
//   - translation_only: eq. (12)'s translation with r = 0.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/reference.hpp"
#include "ftcsim/core/types.hpp"
#include "ftcsim/core/underactuated.hpp"

namespace ftcsim {

// Gains of the unicycle laws, with their defaults (docs/two-fault-control.md). The centre law uses Kp.
struct UnicycleGains {
  double k_x_1_s{1.0};          // Kanayama along-track gain [1/s]
  double k_y_1_m2{25.0};        // Kanayama cross-track gain [1/m^2]
  double k_theta_1_m{10.0};     // Kanayama heading gain [1/m]
  double k_psi_1_s{5.0};        // alignment phase: turn rate per unit sine of the heading error [1/s]; 0: none
  double polar_gamma_1_s{0.5};  // Aicardi gamma: speed per metre of distance [1/s]
  double polar_k_1_s{2.0};      // Aicardi k: yaw rate per radian of bearing [1/s]
  double polar_h{1.0};          // Aicardi h: weight of the approach-direction error [-]
  double capture_radius_m{0.001};  // set-points: inside this distance [m] the robot stops
};

// Per-run state of the law.
struct UnicycleState {
  bool engaged{false};       // the law ran at the previous sample (step() clears it when eq. (12) runs)
  Vec3 c{Vec3::Zero()};      // constraint the law engaged with; a new one re-engages
  double sign{1.0};          // forward axis = sign * axle.f, chosen on engagement
  bool captured{false};      // set-point reached (released beyond kCaptureReleaseFactor * capture radius)
  bool aligning{false};      // moving reference, axle at the centre: the alignment phase after engagement
  double theta_r_rad{0.0};   // last reference direction of motion, held while the reference stands still
  double phi_f_rad{0.0};     // body angle of the chosen forward axis, sign * axle.f
  std::int64_t engagements{0};
  std::int64_t flips{0};     // engagements that reversed the forward axis
};

struct UnicycleCommand {
  Twist xi_c;        // body twist, c . xi_c = 0 up to rounding [m/s, m/s, rad/s]
  double psi_c_rad;  // body heading the law steers toward (the current heading under centre_lookahead)
  double speed_scale;  // <= 1: factor applied to respect the wheel-speed limits
};

namespace detail {
inline double sinc(double a) {
  return std::abs(a) < limits::kSincSeriesBelow_rad ? 1.0 - a * a / 6.0 : std::sin(a) / a;
}
// Capture with hysteresis: true while the set-point counts as reached.
inline bool captured(UnicycleState& st, double dist_m, double capture_radius_m) {
  if (st.captured) {
    if (dist_m > limits::kCaptureReleaseFactor * capture_radius_m) st.captured = false;
  } else if (dist_m < capture_radius_m) {
    st.captured = true;
  }
  return st.captured;
}
}  // namespace detail

// What the law knows of the platform over a phase.
struct UnicyclePlatform {
  const UnicycleGains& gains;
  const Vec3& Kp;              // eq. (12)'s gain, for the centre look-ahead law [1/s]
  const VirtualAxle& axle;     // constraint c and virtual axle of B Hhat
  const Mat43& A;              // the exact allocation (B Hhat)^+, used only to scale the twist into the limits
  const Vec4& max_speed_rad_s; // wheel-speed limits [rad/s]
  bool speed_limited;          // any of them finite
  bool stands_still;           // a set-point reference (the polar law and the capture)
};

// What it sees at one sample.
struct UnicycleSample {
  const Reference& r;  // reference at t
  double t_s;          // sample time [s]
  const Pose& eta;     // the pose the controller sees [m, m, rad]
  double cpsi, spsi;   // cos and sin of eta(2)
};

// One sample of the law: the twist command within the limits (the direction kept when scaled).
template <class Traj>
inline UnicycleCommand unicycle_command(const UnicyclePlatform& pf, const Traj& traj, const UnicycleSample& in,
                                        UnicycleState& st) {
  const UnicycleGains& g = pf.gains;
  const Vec3& Kp = pf.Kp;
  const VirtualAxle& ax = pf.axle;
  const Mat43& A = pf.A;
  const Vec4& max_speed_rad_s = pf.max_speed_rad_s;
  const bool speed_limited = pf.speed_limited, stands_still = pf.stands_still;
  const Reference& r = in.r;
  const double t = in.t_s, c = in.cpsi, s = in.spsi;
  const Pose& eta = in.eta;
  UnicycleCommand out{Twist(), eta(2), 1.0};
  const Vec2 p = eta.head<2>();
  // Engage on the first sample of an under-actuated stretch, or when the constraint changes (a new pair of dead
  // wheels); a new phase with the same constraint (e.g. a partial fault of a working wheel) keeps the axis sign.
  const bool engage = !st.engaged || (ax.c - st.c).cwiseAbs().maxCoeff() > limits::kSameConstraintTol;
  if (engage) {
    st.engaged = true;
    st.c = ax.c;
    st.captured = false;
    ++st.engagements;
  }
  if (ax.mode != AxleMode::axle_at_centre) {
    // Eq. (12)'s translation, for the centre; the yaw rate is what the constraint leaves.
    Vec2 w = r.eta_d_dot.head<2>() + Kp.head<2>().cwiseProduct(r.eta_d.head<2>() - p);
    if (stands_still && detail::captured(st, (r.eta_d.head<2>() - p).norm(), g.capture_radius_m)) w.setZero();
    const Vec2 ub(c * w.x() + s * w.y(), -s * w.x() + c * w.y());  // J(psi)^T
    out.xi_c << ub, ax.mode == AxleMode::centre_lookahead ? -ax.n.dot(ub) / ax.rho_m : 0.0;
  } else {
    const Vec2 Pw(c * ax.P_m.x() - s * ax.P_m.y(), s * ax.P_m.x() + c * ax.P_m.y());
    const Vec2 pP = p + Pw;  // axle point, inertial [m]
    const Vec2 d = r.eta_d.head<2>() - pP;
    const Vec2 vr = r.eta_d_dot.head<2>();
    const double v_r = vr.norm();
    if (!stands_still && v_r > limits::kUnicycleMinRefSpeed_m_s) st.theta_r_rad = std::atan2(vr.y(), vr.x());
    if (engage) {  // the sign of the forward axis that matches the reference's motion
      const double theta0 = eta(2) + std::atan2(ax.f.y(), ax.f.x());
      const double want = stands_still ? std::atan2(d.y(), d.x()) : st.theta_r_rad;
      const bool moving = stands_still ? d.norm() > g.capture_radius_m : v_r > limits::kUnicycleMinRefSpeed_m_s;
      st.sign = moving && std::cos(want - theta0) < 0 ? -1.0 : 1.0;
      st.flips += st.sign < 0;
      st.phi_f_rad = std::atan2(st.sign * ax.f.y(), st.sign * ax.f.x());
      st.aligning = !stands_still && g.k_psi_1_s > 0;
    }
    const Vec2 fv = st.sign * ax.f;
    const double phi_f = st.phi_f_rad;
    const double theta = eta(2) + phi_f;  // unicycle heading, inertial
    const double ct = c * fv.x() - s * fv.y(), stt = s * fv.x() + c * fv.y();  // cos, sin of theta
    double v = 0.0, omega = 0.0;
    if (stands_still) {
      // Aicardi et al. (1995): u = gamma e cos(alpha), omega = k alpha + gamma cos(alpha) sinc(alpha) (alpha + h th).
      const double e = d.norm();
      const double phi_d = std::atan2(d.y(), d.x());
      out.psi_c_rad = phi_d - phi_f;
      if (!detail::captured(st, e, g.capture_radius_m)) {
        const double alpha = wrap_angle(phi_d - theta);
        const double th = wrap_angle(phi_d - (r.eta_d(2) + phi_f));  // approach direction vs the goal heading
        v = g.polar_gamma_1_s * e * std::cos(alpha);
        omega = g.polar_k_1_s * alpha +
                g.polar_gamma_1_s * std::cos(alpha) * detail::sinc(alpha) * (alpha + g.polar_h * th);
      }
    } else {
      // Kanayama et al. (1990), errors in the unicycle frame; omega_r = (v x a) / |v|^2.
      const Vec2 acc = traj.accel_m_s2(t);
      const double omega_r =
          v_r > limits::kUnicycleMinRefSpeed_m_s ? (vr.x() * acc.y() - vr.y() * acc.x()) / (v_r * v_r) : 0.0;
      const double e_x = ct * d.x() + stt * d.y(), e_y = -stt * d.x() + ct * d.y();
      // cos and sin of e_theta = theta_r - theta, from the unit vectors (the held direction when v_r ~ 0).
      const Vec2 ur = v_r > limits::kUnicycleMinRefSpeed_m_s ? Vec2(vr / v_r)
                                                             : Vec2(std::cos(st.theta_r_rad), std::sin(st.theta_r_rad));
      const double cos_eth = ct * ur.x() + stt * ur.y(), sin_eth = ct * ur.y() - stt * ur.x();
      if (st.aligning) {
        // Turn the forward axis toward eq. (12)'s velocity w at a rate that does not scale with v_r, driving
        // along the axis at w's component on it (docs/two-fault-control.md, "The alignment phase").
        const Vec2 w = vr + Kp.head<2>().cwiseProduct(d);
        const double w_norm = w.norm();
        const Vec2 uw = w_norm > limits::kUnicycleMinRefSpeed_m_s ? Vec2(w / w_norm) : ur;
        const double sin_e = ct * uw.y() - stt * uw.x();
        v = w_norm * (ct * uw.x() + stt * uw.y());
        omega = omega_r + g.k_psi_1_s * sin_e;
        out.psi_c_rad = std::atan2(uw.y(), uw.x()) - phi_f;
        const double w_off_ref = uw.x() * ur.y() - uw.y() * ur.x();  // sine of the angle from w to the reference
        if (std::abs(sin_e) < limits::kAlignedSin && std::abs(w_off_ref) < limits::kAlignedSin && uw.dot(ur) > 0)
          st.aligning = false;  // from the next sample on
      } else {
        v = v_r * cos_eth + g.k_x_1_s * e_x;
        omega = omega_r + v_r * (g.k_y_1_m2 * e_y + g.k_theta_1_m * sin_eth);
        out.psi_c_rad = st.theta_r_rad - phi_f;
      }
    }
    // Centre velocity = v f + omega k x (O - P), O - P = -P (body frame).
    out.xi_c << v * fv.x() + omega * ax.P_m.y(), v * fv.y() - omega * ax.P_m.x(), omega;
  }
  if (speed_limited) {
    const Vec4 qdot = A * out.xi_c;
    double scale = 1.0;
    for (int w = 0; w < kWheels; ++w)
      if (std::abs(qdot(w)) > max_speed_rad_s(w)) scale = std::min(scale, max_speed_rad_s(w) / std::abs(qdot(w)));
    out.xi_c *= scale;
    out.speed_scale = scale;
  }
  return out;
}

}  // namespace ftcsim

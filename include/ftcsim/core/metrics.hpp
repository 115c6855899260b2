// The metrics: tracking-error statistics and actuation statistics, streamed over the samples.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/scalar_lane.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

enum class RunStatus { ok, diverged };
inline constexpr EnumName<RunStatus> kRunStatusNames[] = {{"ok", RunStatus::ok}, {"diverged", RunStatus::diverged}};
inline constexpr const char* to_string(RunStatus v) { return name_of(kRunStatusNames, v); }

// The error components: x [m], y [m], psi [rad], pos [m] (the position error's norm) and pose [m], the mean
// displacement of the four wheel contact points (docs/model.md, "Error metrics").
inline constexpr int kErrorComponents = 5;
using ErrorVec = Eigen::Matrix<double, kErrorComponents, 1>;

// Error statistics, each over the components above.
struct ErrorStats {
  ErrorVec rms{ErrorVec::Zero()};
  ErrorVec mean{ErrorVec::Zero()};  // signed
  ErrorVec max_abs{ErrorVec::Zero()};
  ErrorVec final{ErrorVec::Zero()};         // signed value at t = duration
  ErrorVec steady_state{ErrorVec::Zero()};  // mean |e| over the steady-state window
};

// The wheel contact points in the body frame [m], for the pose error.
struct ContactPoints {
  Eigen::Array4d x_m{Eigen::Array4d::Zero()}, y_m{Eigen::Array4d::Zero()};
};

// The pose error [m]: the mean over the wheels of |(eta_d's contact point) - (eta's)|. With e = eta_d - eta and
// (c, s) = (cos, sin) of eta's heading, contact point i moves by e_xy + R(psi) (R(e_psi) - I) p_i, whose norm is
// |R(psi)^T e_xy + (R(e_psi) - I) p_i|. Small heading errors take the series of cos - 1 and sin (no libm call).
[[gnu::always_inline]] inline double pose_error_m(const ContactPoints& p, const Vec3& e, double c, double s) {
  return lanes::pose_error<lanes::ScalarLane>(e(0), e(1), e(2), c, s, p.x_m.data(), p.y_m.data(), limits::kPoseSeriesBelow_rad);
}

struct ErrorAccumulator {
  Eigen::Array4d sum{Eigen::Array4d::Zero()}, sumsq{Eigen::Array4d::Zero()}, maxabs{Eigen::Array4d::Zero()};
  Eigen::Array4d ss_sum_abs{Eigen::Array4d::Zero()};
  Eigen::Array4d last{Eigen::Array4d::Zero()};
  // The pose error's (it is >= 0: its mean and steady-state mean are the same sums).
  double pose_sum{0}, pose_sumsq{0}, pose_max{0}, pose_ss_sum{0}, pose_last{0};
  std::int64_t n{0}, ss_n{0};

  // e = (x, y, psi, pos), pose = the pose error; in the hot loop of every run.
  [[gnu::always_inline]] void add(const Eigen::Array4d& e, double pose, bool steady) {
    const Eigen::Array4d a = e.abs();
    sum += e;
    sumsq += e * e;
    maxabs = maxabs.max(a);
    pose_sum += pose;
    pose_sumsq += pose * pose;
    pose_max = std::max(pose_max, pose);
    if (steady) {
      ss_sum_abs += a;
      pose_ss_sum += pose;
      ++ss_n;
    }
    last = e;
    pose_last = pose;
    ++n;
  }
  ErrorStats stats() const;
};

// What the wheels were asked for and what they did. Peak commanded speed and saturated time leave out a wheel while
// the controller is told it is dead (Hhat_i = 0): it has no motor to drive, whatever the allocator sends it. Twist shortfall = xi_c - xi in the body frame
// ([m/s, m/s, rad/s]); its norm mixes those units, with weight 1 on each.
struct ActuationStats {
  Vec4 peak_commanded_rad_s{Vec4::Zero()};  // max |qdot_i| over the samples
  Vec4 peak_delivered_rad_s{Vec4::Zero()};  // max |omega_i| = max |lambda_i m_i|
  Vec4 saturated_time_s{Vec4::Zero()};      // time with |m_i| at omega_max (over the N steps)
  Vec4 rate_limited_time_s{Vec4::Zero()};   // time in which the acceleration limit acted
  double shortfall_rms{0.0};                // sqrt(mean |xi_c - xi|^2) over the samples
  double shortfall_max{0.0};                // max |xi_c - xi|
  Vec3 shortfall_rms_components{Vec3::Zero()};  // per component [m/s, m/s, rad/s]
};

struct ActuationAccumulator {
  Eigen::Array4d peak_cmd{Eigen::Array4d::Zero()}, peak_del{Eigen::Array4d::Zero()};
  Eigen::Array3d sf_sumsq{Eigen::Array3d::Zero()};
  double sf_max_sq{0.0};
  std::array<std::int64_t, kWheels> sat_steps{}, rate_steps{};
  std::int64_t n{0};

  // One sample: commands qdot, delivered speeds omega, shortfall xi_c - xi; the commands of the wheels in
  // known_dead (bit w: the controller is told wheel w is dead) do not count.
  void add(const Vec4& qdot, const Vec4& omega, const Vec3& shortfall, unsigned known_dead) {
    peak_cmd = peak_cmd.max(alive_only(qdot.array().abs(), known_dead));
    peak_del = peak_del.max(omega.array().abs());
    add_shortfall(shortfall);
    ++n;
  }
  void add_shortfall(const Vec3& shortfall) {
    const Eigen::Array3d sq = shortfall.array().square();
    sf_sumsq += sq;
    sf_max_sq = std::max(sf_max_sq, sq.sum());
  }
  // The fast path keeps the peak |qdot| per phase; omega = lambda qdot with lambda fixed over the phase.
  void fold_phase(const Eigen::Array4d& phase_peak_cmd, const Vec4& lambda, unsigned known_dead) {
    peak_cmd = peak_cmd.max(alive_only(phase_peak_cmd, known_dead));
    peak_del = peak_del.max(phase_peak_cmd * lambda.array().abs());
  }
  // One step's actuator flags (bit w = wheel w); a wheel in known_dead is never counted saturated.
  void add_flags(unsigned saturated, unsigned rate_limited, unsigned known_dead) {
    saturated &= ~known_dead;
    for (int w = 0; w < kWheels; ++w) {
      sat_steps[w] += (saturated >> w) & 1u;
      rate_steps[w] += (rate_limited >> w) & 1u;
    }
  }
  ActuationStats stats(double dt_s) const;

  static Eigen::Array4d alive_only(const Eigen::Array4d& v, unsigned known_dead) {
    if (known_dead == 0) [[likely]] return v;
    Eigen::Array4d o = v;
    for (int w = 0; w < kWheels; ++w)
      if ((known_dead >> w) & 1u) o(w) = 0.0;
    return o;
  }
};

// Bit w set where the known health Hhat_w is 0.
inline unsigned known_dead_mask(const Vec4& Hhat) {
  unsigned m = 0;
  for (int w = 0; w < kWheels; ++w) m |= (Hhat(w) == 0.0 ? 1u : 0u) << w;
  return m;
}

}  // namespace ftcsim

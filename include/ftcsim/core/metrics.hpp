// The metrics: tracking-error statistics and actuation statistics, streamed over the samples.
#pragma once
#include <array>
#include <cstdint>

#include "ftcsim/core/types.hpp"

namespace ftcsim {

enum class RunStatus { ok, diverged };
inline constexpr EnumName<RunStatus> kRunStatusNames[] = {{"ok", RunStatus::ok}, {"diverged", RunStatus::diverged}};
inline constexpr const char* to_string(RunStatus v) { return name_of(kRunStatusNames, v); }

// Error statistics; each Vec4 holds the components (x [m], y [m], psi [rad], pos [m]).
struct ErrorStats {
  Vec4 rms{Vec4::Zero()};
  Vec4 mean{Vec4::Zero()};  // signed
  Vec4 max_abs{Vec4::Zero()};
  Vec4 final{Vec4::Zero()};         // signed value at t = duration
  Vec4 steady_state{Vec4::Zero()};  // mean |e| over the steady-state window
};

struct ErrorAccumulator {
  Eigen::Array4d sum{Eigen::Array4d::Zero()}, sumsq{Eigen::Array4d::Zero()}, maxabs{Eigen::Array4d::Zero()};
  Eigen::Array4d ss_sum_abs{Eigen::Array4d::Zero()};
  Eigen::Array4d last{Eigen::Array4d::Zero()};
  std::int64_t n{0}, ss_n{0};

  [[gnu::always_inline]] void add(const Eigen::Array4d& e, bool steady) {  // in the hot loop of every run
    const Eigen::Array4d a = e.abs();
    sum += e;
    sumsq += e * e;
    maxabs = maxabs.max(a);
    if (steady) {
      ss_sum_abs += a;
      ++ss_n;
    }
    last = e;
    ++n;
  }
  ErrorStats stats() const;
};

// What the wheels were asked for and what they did. Twist shortfall = xi_c - xi in the body frame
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

  // One sample: commands qdot, delivered speeds omega, shortfall xi_c - xi.
  void add(const Vec4& qdot, const Vec4& omega, const Vec3& shortfall) {
    peak_cmd = peak_cmd.max(qdot.array().abs());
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
  void fold_phase(const Eigen::Array4d& phase_peak_cmd, const Vec4& lambda) {
    peak_cmd = peak_cmd.max(phase_peak_cmd);
    peak_del = peak_del.max(phase_peak_cmd * lambda.array().abs());
  }
  // One step's actuator flags (bit w = wheel w).
  void add_flags(unsigned saturated, unsigned rate_limited) {
    for (int w = 0; w < kWheels; ++w) {
      sat_steps[w] += (saturated >> w) & 1u;
      rate_steps[w] += (rate_limited >> w) & 1u;
    }
  }
  ActuationStats stats(double dt_s) const;
};

}  // namespace ftcsim

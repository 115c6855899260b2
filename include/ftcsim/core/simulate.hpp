// The closed-loop step loop: control (eq. 12), allocation, health, integration, metrics.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "ftcsim/core/plan.hpp"

namespace ftcsim {

enum class RunStatus { ok, non_finite };

// Error statistics; each Vec4 holds the components (x [m], y [m], psi [rad], pos [m]).
struct ErrorStats {
  Vec4 rms{Vec4::Zero()};
  Vec4 mean{Vec4::Zero()};  // signed
  Vec4 max_abs{Vec4::Zero()};
  Vec4 final{Vec4::Zero()};        // signed value at t = duration
  Vec4 steady_state{Vec4::Zero()};  // mean |e| over the steady-state window
};

struct RunResult {
  RunStatus status{RunStatus::ok};
  std::int64_t fail_step{-1};  // step at which the state became non-finite or diverged (> kDivergedState)
  double fail_time_s{0.0};
  std::int64_t samples{0};  // N + 1 when the run completes
  ErrorStats metrics;
  Vec4 peak_qdot_rad_s{Vec4::Zero()};  // peak |commanded wheel speed| per wheel
};

// What an observer sees at each sample t_k (before the step).
struct Sample {
  std::int64_t k;
  double t_s;
  const Vec3& eta;       // pose
  const Vec3& eta_d;     // reference pose
  const Vec3& e;         // eta_d - eta, heading wrapped to (-pi, pi]
  double e_pos_m;        // sqrt(e_x^2 + e_y^2)
  double psi_c_rad;      // heading reference the controller used (LOS or the trajectory's)
  const Vec4& qdot_cmd;  // commanded wheel speeds k [rad/s]
  const Vec4& lambda;    // true health
};

struct NullObserver {
  static constexpr bool kWantsSamples = false;
  void sample(const Sample&) {}
};

namespace detail {

struct Accumulator {
  Eigen::Array4d sum{Eigen::Array4d::Zero()}, sumsq{Eigen::Array4d::Zero()}, maxabs{Eigen::Array4d::Zero()};
  Eigen::Array4d ss_sum_abs{Eigen::Array4d::Zero()};
  Eigen::Array4d last{Eigen::Array4d::Zero()};
  std::int64_t n{0}, ss_n{0};

  void add(const Eigen::Array4d& e, bool steady) {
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
  ErrorStats stats() const {
    ErrorStats s;
    if (n == 0) return s;
    const double dn = static_cast<double>(n);
    s.rms = (sumsq / dn).sqrt().matrix();
    s.mean = (sum / dn).matrix();
    s.max_abs = maxabs.matrix();
    s.final = last.matrix();
    if (ss_n > 0) s.steady_state = (ss_sum_abs / static_cast<double>(ss_n)).matrix();
    return s;
  }
};

// Controller state that persists between samples: the held LOS heading.
struct LosState {
  double held_rad;
};

// Body-frame command xi_c of eq. (12) at time t and pose eta; returns the heading reference used.
// cpsi/spsi are cos/sin of eta(2). update_hold: only at samples, never inside RK4 stages.
template <class Traj>
inline Vec3 command(const Plan& p, const Traj& traj, const Phase& ph, const Reference& r, double t, const Vec3& eta,
                    double cpsi, double spsi, LosState& los, bool update_hold, double* psi_c_out) {
  Vec3 v;
  double psi_c;
  if (!ph.line_of_sight) {
    psi_c = r.eta_d(2);
    v = r.eta_d_dot;
    v(2) += p.Kp(2) * wrap_angle(r.eta_d(2) - eta(2));
  } else {
    Vec2 aim = r.eta_d.template head<2>();
    if constexpr (!std::is_same_v<Traj, Setpoint>) {
      if (p.lookahead_s > 0) aim = traj.at(t + p.lookahead_s).eta_d.template head<2>();
    }
    const double dx = aim.x() - eta(0), dy = aim.y() - eta(1);
    if (dx * dx + dy * dy > limits::kLosHoldDistance_m * limits::kLosHoldDistance_m) {
      psi_c = std::atan2(dy, dx);  // psi_LOS
      if (update_hold) los.held_rad = psi_c;
    } else {
      psi_c = los.held_rad;
    }
    v << r.eta_d_dot(0), r.eta_d_dot(1), p.Kp(2) * wrap_angle(psi_c - eta(2));  // heading feed-forward 0
  }
  v(0) += p.Kp(0) * (r.eta_d(0) - eta(0));
  v(1) += p.Kp(1) * (r.eta_d(1) - eta(1));
  if (psi_c_out) *psi_c_out = psi_c;
  return {cpsi * v(0) + spsi * v(1), -spsi * v(0) + cpsi * v(1), v(2)};  // xi_c = J(psi)^T v
}

// eta_dot = J(psi) B H A xi_c
inline Vec3 pose_rate(const Phase& ph, const Vec3& xi_c, double cpsi, double spsi) {
  const Vec3 xi = ph.M * xi_c;
  return {cpsi * xi(0) - spsi * xi(1), spsi * xi(0) + cpsi * xi(1), xi(2)};
}

template <class Traj>
inline Vec3 closed_loop_rate(const Plan& p, const Traj& traj, const Phase& ph, double t, const Vec3& eta,
                             LosState& los) {
  const double c = std::cos(eta(2)), s = std::sin(eta(2));
  const Reference r = traj.at(t);
  return pose_rate(ph, command(p, traj, ph, r, t, eta, c, s, los, false, nullptr), c, s);
}

template <class Traj, Integrator kIntegrator, class Observer>
RunResult run_loop(const Plan& p, const Traj& traj, Observer& obs) {
  RunResult res;
  Accumulator acc;
  Vec3 eta = p.eta0;
  Vec4 peak = Vec4::Zero();
  std::size_t iph = 0;
  const Phase* ph = &p.phases[0];
  std::int64_t next_k = p.phases.size() > 1 ? p.phases[1].k_begin : std::numeric_limits<std::int64_t>::max();
  LosState los{eta(2)};
  const double dt = p.dt_s;
  const std::int64_t N = p.steps;

  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k == next_k) {
      ph = &p.phases[++iph];
      next_k = iph + 1 < p.phases.size() ? p.phases[iph + 1].k_begin : std::numeric_limits<std::int64_t>::max();
    }
    const Reference r = traj.at(t);
    Vec3 e = r.eta_d - eta;
    e(2) = wrap_angle(e(2));
    const double e_pos = std::sqrt(e(0) * e(0) + e(1) * e(1));
    acc.add(Eigen::Array4d(e(0), e(1), e(2), e_pos), k >= p.k_steady_begin);

    const double c = std::cos(eta(2)), s = std::sin(eta(2));
    double psi_c = 0.0;
    const Vec3 xi_c = command(p, traj, *ph, r, t, eta, c, s, los, true, &psi_c);
    const Vec4 q = ph->A * xi_c;
    peak = peak.cwiseMax(q.cwiseAbs());
    if constexpr (Observer::kWantsSamples) obs.sample(Sample{k, t, eta, r.eta_d, e, e_pos, psi_c, q, ph->lambda});
    if (k == N) break;

    const Vec3 k1 = pose_rate(*ph, xi_c, c, s);
    if constexpr (kIntegrator == Integrator::euler) {
      eta += dt * k1;  // explicit Euler, as the paper's MATLAB loop
    } else {
      const Vec3 k2 = closed_loop_rate(p, traj, *ph, t + 0.5 * dt, eta + 0.5 * dt * k1, los);
      const Vec3 k3 = closed_loop_rate(p, traj, *ph, t + 0.5 * dt, eta + 0.5 * dt * k2, los);
      const Vec3 k4 = closed_loop_rate(p, traj, *ph, t + dt, eta + dt * k3, los);
      eta += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    // Also catches NaN; beyond kDivergedState the squared errors would overflow the statistics.
    if (!(std::abs(eta(0)) + std::abs(eta(1)) + std::abs(eta(2)) <= limits::kDivergedState)) {
      res.status = RunStatus::non_finite;
      res.fail_step = k + 1;
      res.fail_time_s = static_cast<double>(k + 1) * dt;
      break;
    }
  }
  res.samples = acc.n;
  res.metrics = acc.stats();
  res.peak_qdot_rad_s = peak;
  return res;
}

}  // namespace detail

// Runs the plan; the observer sees every sample when Observer::kWantsSamples.
template <class Observer>
RunResult simulate(const Plan& p, Observer& obs) {
  return std::visit(
      [&](const auto& traj) {
        using T = std::decay_t<decltype(traj)>;
        return p.integrator == Integrator::euler ? detail::run_loop<T, Integrator::euler>(p, traj, obs)
                                                 : detail::run_loop<T, Integrator::rk4>(p, traj, obs);
      },
      p.trajectory);
}

// Summary only.
RunResult simulate(const Plan& p);

}  // namespace ftcsim

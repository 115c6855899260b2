#include "ftcsim/core/dynamics.hpp"

#include <Eigen/LU>

#include "ftcsim/core/integrator.hpp"

namespace ftcsim {

namespace {
// Regularised Coulomb: sat(z) = z / sqrt(1 + z^2), and its slope (1 + z^2)^(-3/2).
inline double sat(double z) { return z / std::sqrt(1.0 + z * z); }
inline double sat_slope(double z) {
  const double s = 1.0 / std::sqrt(1.0 + z * z);
  return s * s * s;
}
// The function the implicit Euler step minimises over (nu1, omega1): kinetic terms, the motor torques, and the
// dissipation potentials D(sigma) = mu N v_s (sqrt(1 + (sigma/v_s)^2) - 1) (and the same for the rollers), whose
// derivatives are the friction forces. Its gradient is the step's residual and its Hessian the Newton matrix.
double step_potential(const DynamicPlant& P, double h, const Vec4& tau, const Twist& nu0,
                      const Vec4& omega0, const Twist& nu1, const Vec4& omega1) {
  const Vec3 dnu = nu1 - nu0;
  const Vec4 dw = omega1 - omega0;
  double phi = 0.5 * dnu.dot(P.M * dnu) + 0.5 * P.Jw * dw.squaredNorm() - h * tau.dot(dw) +
               0.5 * h * P.bw * omega1.squaredNorm();
  for (int i = 0; i < kWheels; ++i) {
    const double zf = (P.q[i].dot(nu1) - P.a_c(i) * omega1(i)) / P.vs, zg = P.w[i].dot(nu1) / P.vs;
    phi += h * P.vs * (P.mu * P.N(i) * (std::sqrt(1.0 + zf * zf) - 1.0) + P.crr * P.N(i) * (std::sqrt(1.0 + zg * zg) - 1.0));
  }
  return phi;
}

}  // namespace

ContactForces contact_forces(const DynamicPlant& P, const Twist& nu, const Vec4& omega) {
  ContactForces c;
  for (int i = 0; i < kWheels; ++i) {
    c.sigma(i) = P.q[i].dot(nu) - P.a_c(i) * omega(i);  // n_i . v_ci - a cos(gamma_i) omega_i
    c.rho(i) = P.w[i].dot(nu);                           // e_i . v_ci
    c.f(i) = -P.mu * P.N(i) * sat(c.sigma(i) / P.vs);
    c.g(i) = -P.crr * P.N(i) * sat(c.rho(i) / P.vs);
    c.Q += c.f(i) * P.q[i] + c.g(i) * P.w[i];
  }
  return c;
}

double kinetic_energy(const DynamicPlant& P, const DynamicState& x) {
  return 0.5 * x.nu.dot(P.M * x.nu) + 0.5 * P.Jw * x.omega.squaredNorm();
}

int plant_substep(const DynamicPlant& P, double h, const Vec4& tau, unsigned held, DynamicState& x, Pose& eta) {
  // The Coriolis and centripetal terms first, M nu' = -C(r) nu with C(r) = m r [0 -1 -c_x; 1 0 -c_y; c_x c_y 0]
  // skew: by the Cayley transform at r frozen, which keeps nu^T M nu exactly (they do no work).
  if (const double r = x.nu(2); r != 0.0) {
    Mat3 C;
    C << 0, -1, -P.cx, 1, 0, -P.cy, P.cx, P.cy, 0;
    C *= 0.5 * h * P.m * r;
    x.nu = Twist((P.M + C).inverse() * ((P.M - C) * x.nu));
  }
  const Twist nu0 = x.nu;
  const Vec4 omega0 = x.omega;
  // Implicit Euler in (nu, omega) by Newton's method; its first iterate is the linearly implicit Euler step. Each
  // iterate solves the linearised equations with the wheels eliminated: a 3 x 3 Schur complement.
  int it = 0;
  while (true) {
    ++it;
    Mat3 S = P.M;             // M - h dQ/dnu - sum (h dQ/domega_i)(h dT_i/dnu) / (J_w - h dT_i/domega_i)
    Vec3 rhs = -(P.M * (x.nu - nu0));  // minus the body residual M (nu - nu0) - h Q, built below
    Vec4 Rw, denom, couple;   // per wheel: minus its residual, J_w - h dT/domega, and h a_c k_f
    for (int i = 0; i < kWheels; ++i) {
      const double sigma = P.q[i].dot(x.nu) - P.a_c(i) * x.omega(i);
      const double rho = P.w[i].dot(x.nu);
      const double zf = sigma / P.vs, zg = rho / P.vs;
      const double f = -P.mu * P.N(i) * sat(zf);
      const double g = -P.crr * P.N(i) * sat(zg);
      const double kf = P.mu * P.N(i) * sat_slope(zf) / P.vs;   // -df/dsigma [N s/m]
      const double kg = P.crr * P.N(i) * sat_slope(zg) / P.vs;  // -dg/drho [N s/m]
      rhs += h * (f * P.q[i] + g * P.w[i]);
      S.noalias() += (h * kf) * P.q[i] * P.q[i].transpose() + (h * kg) * P.w[i] * P.w[i].transpose();
      if ((held >> i) & 1u) {
        Rw(i) = 0.0;
        denom(i) = 1.0;
        couple(i) = 0.0;
        continue;
      }
      // The wheel: J_w omega_dot = tau - a_c f - b_w omega.
      Rw(i) = h * (tau(i) - P.a_c(i) * f - P.bw * x.omega(i)) - P.Jw * (x.omega(i) - omega0(i));
      denom(i) = P.Jw + h * (P.a_c(i) * P.a_c(i) * kf + P.bw);
      couple(i) = h * P.a_c(i) * kf;  // d(h Q)/d omega_i = couple q_i; d(h T_i)/d nu = couple q_i^T
      S.noalias() -= (couple(i) * couple(i) / denom(i)) * P.q[i] * P.q[i].transpose();
      rhs += (couple(i) * Rw(i) / denom(i)) * P.q[i];
    }
    const Vec3 dnu = S.inverse() * rhs;  // 3 x 3, symmetric positive definite (docs/dynamics.md)
    Vec4 domega = Vec4::Zero();
    double dsigma_max = 0.0;
    for (int i = 0; i < kWheels; ++i) {
      if (!((held >> i) & 1u)) domega(i) = (Rw(i) + couple(i) * P.q[i].dot(dnu)) / denom(i);
      dsigma_max = std::max(dsigma_max, std::abs(P.q[i].dot(dnu) - P.a_c(i) * domega(i)));
    }
    if (dsigma_max <= limits::kNewtonSlipTol * P.vs) {  // converged: the full step, no line search
      x.nu = Twist(x.nu + dnu);
      x.omega += domega;
      break;
    }
    // The implicit step minimises a strictly convex function (docs/dynamics.md, "Integration"): halve the step
    // until it decreases, so that Newton's method cannot cycle where sat() is flat.
    const double phi0 = step_potential(P, h, tau, nu0, omega0, x.nu, x.omega);
    double alpha = 1.0;
    Twist nu1;
    Vec4 omega1;
    for (int k = 0; k < limits::kMaxLineSearchHalvings; ++k, alpha *= 0.5) {
      nu1 = Twist(x.nu + alpha * dnu);
      omega1 = x.omega + alpha * domega;
      if (step_potential(P, h, tau, nu0, omega0, nu1, omega1) <= phi0) break;
    }
    x.nu = nu1;
    x.omega = omega1;
    if (it == limits::kMaxNewtonIterations) break;
  }
  eta = step_held_twist<Integrator::euler>(eta, x.nu, h);  // semi-implicit: the pose moves with the new twist
  return it;
}

DynamicStep advance_dynamic(const DynamicPlant& P, const Vec4& omega_c, const Vec4& torque_gain, unsigned held,
                            const Vec4& held_speed, unsigned off, DynamicState& x, Pose& eta) {
  DynamicStep out;
  const double h = P.period_s / P.substeps;
  Vec4 angle = Vec4::Zero();
  Vec3 travel = Vec3::Zero();
  Vec4 tau = Vec4::Zero();
  for (int w = 0; w < kWheels; ++w)
    if ((held >> w) & 1u) x.omega(w) = held_speed(w);
  for (int k = 0; k < P.motor_steps; ++k) {
    // The PI sample: request from the speed error; the integrator stops while the clip acts in its direction
    // (conditional integration, docs/dynamics.md "Motor").
    for (int w = 0; w < kWheels; ++w) {
      const double e = omega_c(w) - x.omega(w);
      const double request = P.kp * e + P.ki * x.integral(w);
      const double delivered = torque_limit(P, request, x.omega(w));
      const bool clipped = delivered != request;
      // A held wheel ignores its motor, and an unpowered one (free_rolling, gain 0) has none acting.
      if (clipped) out.request_clipped |= 1u << w;
      if (clipped && !((held >> w) & 1u) && !((off >> w) & 1u) && torque_gain(w) > 0.0) out.torque_limited |= 1u << w;
      out.tau_request_mean(w) += request;
      if (!clipped || e * request < 0.0) x.integral(w) += e * P.period_s;
      x.tau_request(w) = request;
    }
    for (int s = 0; s < P.substeps; ++s) {
      for (int w = 0; w < kWheels; ++w) {
        // A held wheel's motor is intact and pushes against the lock: its current flows, no torque reaches the wheel.
        const bool is_held = (held >> w) & 1u;
        const double gain = ((off >> w) & 1u) ? 0.0 : is_held ? 1.0 : torque_gain(w);
        const double motor = gain * torque_limit(P, x.tau_request(w), x.omega(w));
        out.tau_motor_mean(w) += h * motor;
        tau(w) = is_held ? 0.0 : motor;
      }
      if (k == 0 && s == 0) out.tau_start = tau;
      const Vec4 omega0 = x.omega;
      const int it = plant_substep(P, h, tau, held, x, eta);
      out.newton_iterations += it;
      out.unconverged += it == limits::kMaxNewtonIterations;
      angle += 0.5 * h * (omega0 + x.omega);
      travel += h * x.nu;
      out.energy_J += h * tau.cwiseProduct(0.5 * (omega0 + x.omega));
    }
  }
  const double dt = P.period_s * P.motor_steps;
  out.omega_mean = angle / dt;
  out.tau_motor_mean /= dt;
  out.tau_request_mean /= static_cast<double>(P.motor_steps);
  out.nu_mean = Twist(travel / dt);
  out.tau = tau;
  for (int i = 0; i < kWheels; ++i) out.slip(i) = P.q[i].dot(x.nu) - P.a_c(i) * x.omega(i);
  return out;
}

}  // namespace ftcsim

// The integrator stage: one fixed step of eta_dot = J(psi) xi, with the delivered twist xi held over the step
// (zero-order hold), or, for a continuous law, the closed loop evaluated at every stage (simulate.hpp).
#pragma once
#include <cmath>

#include "ftcsim/core/scalar_lane.hpp"
#include "ftcsim/core/plant.hpp"

namespace ftcsim {

enum class Integrator { euler, rk4 };
inline constexpr EnumName<Integrator> kIntegratorNames[] = {{"euler", Integrator::euler}, {"rk4", Integrator::rk4}};
inline constexpr const char* to_string(Integrator v) { return name_of(kIntegratorNames, v); }

// How the command is held between two samples (docs/model.md, "One step").
enum class Hold {
  continuous,  // the law is evaluated at every integrator stage (a continuous controller; linear map only)
  zero_order,  // the command and the delivered twist are held over the step (a sampled controller)
};
inline constexpr EnumName<Hold> kHoldNames[] = {{"continuous", Hold::continuous}, {"zero_order", Hold::zero_order}};
inline constexpr const char* to_string(Hold v) { return name_of(kHoldNames, v); }

// eta after one step of dt_s under the body twist xi held constant; cpsi/spsi are cos/sin of eta(2).
template <Integrator kIntegrator>
inline Pose step_held_twist(const Pose& eta, const Twist& xi, double dt_s, double cpsi, double spsi) {
  if constexpr (kIntegrator == Integrator::euler) {
    Pose next = eta;
    lanes::euler_step<lanes::ScalarLane>(next(0), next(1), next(2), xi(0), xi(1), xi(2), cpsi, spsi, dt_s);
    return next;
  } else {
    const Vec3 k1 = pose_rate(xi, cpsi, spsi);
    // Only the heading changes the rate: psi(t) = psi + r t. Classical RK4 on that ODE.
    const double r = xi(2);
    const double p2 = eta(2) + 0.5 * dt_s * r, p4 = eta(2) + dt_s * r;
    const Vec3 k2 = pose_rate(xi, std::cos(p2), std::sin(p2));
    const Vec3 k4 = pose_rate(xi, std::cos(p4), std::sin(p4));
    return Pose(eta + (dt_s / 6.0) * (k1 + 4.0 * k2 + k4));  // k3 == k2: the rate does not depend on x, y
  }
}

template <Integrator kIntegrator>
inline Pose step_held_twist(const Pose& eta, const Twist& xi, double dt_s) {
  return step_held_twist<kIntegrator>(eta, xi, dt_s, std::cos(eta(2)), std::sin(eta(2)));
}

}  // namespace ftcsim

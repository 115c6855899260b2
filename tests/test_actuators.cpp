// Motor lag (exact discretisation), acceleration limit, speed clip, delivered speed lambda m.
#include <catch2/catch.hpp>

#include "ftcsim/core/actuators.hpp"

using namespace ftcsim;

namespace {
ActuatorModel motor(double tau, double accel, double speed, double dt) {
  ActuatorModel a;
  a.time_constant_s = Vec4::Constant(tau);
  a.lagged = tau > 0;
  a.lag_gain = Vec4::Constant(tau > 0 ? -std::expm1(-dt / tau) : 1.0);
  a.max_accel_rad_s2 = Vec4::Constant(accel);
  a.accel_limited = accel < kUnlimited;
  a.max_speed_rad_s = Vec4::Constant(speed);
  a.speed_limited = speed < kUnlimited;
  return a;
}
}  // namespace

TEST_CASE("a step command through the lag follows k (1 - exp(-t/tau)) at every sample") {
  const double dt = 0.01, tau = 0.05;
  const ActuatorModel a = motor(tau, kUnlimited, kUnlimited, dt);
  Vec4 m = Vec4::Zero();
  const Vec4 k(10, -4, 0, 2);
  ActuatorFlags f;
  for (int n = 1; n <= 100; ++n) {
    const Vec4 omega = actuate(a, dt, k, Vec4::Ones(), m, f);
    const double expected = 1.0 - std::exp(-n * dt / tau);  // m' = (k - m)/tau solved exactly
    CHECK((omega - k * expected).cwiseAbs().maxCoeff() <= 1e-12);
  }
  CHECK(f.saturated == 0u);
}

TEST_CASE("the acceleration limit ramps the motor at exactly a_max and flags it") {
  const double dt = 0.001, amax = 50.0;
  const ActuatorModel a = motor(0.0, amax, kUnlimited, dt);
  Vec4 m = Vec4::Zero();
  ActuatorFlags f;
  for (int n = 1; n <= 100; ++n) {
    const Vec4 omega = actuate(a, dt, Vec4(10, -10, 0.01, 0), Vec4::Ones(), m, f);
    CHECK(omega(0) == Approx(amax * dt * n));
    CHECK(omega(1) == Approx(-amax * dt * n));
    CHECK(omega(2) == 0.01);  // 0.01 rad/s in one step is within 0.05 rad/s per step
    CHECK(f.rate_limited == 0b0011u);
  }
}

TEST_CASE("the speed clip holds |m| <= omega_max, flags saturation, and the wheel delivers lambda m") {
  const ActuatorModel a = motor(0.0, kUnlimited, 20.0, 0.001);
  Vec4 m = Vec4::Zero();
  ActuatorFlags f;
  const Vec4 omega = actuate(a, 0.001, Vec4(30, -25, 20, 5), Vec4(1, 0.5, 1, 0), m, f);
  CHECK(m == Vec4(20, -20, 20, 5));
  CHECK(omega == Vec4(20, -10, 20, 0));  // lambda = 0: a dead wheel delivers nothing
  CHECK(f.saturated == 0b0111u);         // wheel 3 commanded exactly at its limit counts as saturated
}

TEST_CASE("ideal actuators deliver lambda k exactly") {
  const ActuatorModel a;
  CHECK(a.ideal());
  Vec4 m = Vec4::Zero();
  ActuatorFlags f;
  const Vec4 k(1.5, -2.25, 1e6, 0.1);
  CHECK(actuate(a, 0.001, k, Vec4(1, 0.3, 1, 0), m, f) == Vec4(1.5, -2.25 * 0.3, 1e6, 0.0));
}

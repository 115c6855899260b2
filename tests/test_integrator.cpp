// A held body twist moves the robot along an exact circular arc; RK4 and Euler against that closed form.
#include <catch2/catch.hpp>

#include "ftcsim/core/integrator.hpp"

using namespace ftcsim;

namespace {
// Exact pose after time h under the constant body twist xi (r != 0).
Vec3 arc(const Vec3& eta, const Vec3& xi, double h) {
  const double r = xi(2), p0 = eta(2), p1 = p0 + r * h;
  const double dx = (xi(0) * (std::sin(p1) - std::sin(p0)) + xi(1) * (std::cos(p1) - std::cos(p0))) / r;
  const double dy = (-xi(0) * (std::cos(p1) - std::cos(p0)) + xi(1) * (std::sin(p1) - std::sin(p0))) / r;
  return {eta(0) + dx, eta(1) + dy, p1};
}
}  // namespace

TEST_CASE("one step under a held twist: RK4 error shrinks as dt^5, Euler as dt^2") {
  const Pose eta(0.3, -0.2, 0.4);
  const Twist xi(0.5, 0.2, 1.3);
  auto err = [&](auto stepper, double h) { return (stepper(eta, xi, h) - arc(eta, xi, h)).norm(); };
  auto rk4 = [](const Pose& e, const Twist& x, double h) { return step_held_twist<Integrator::rk4>(e, x, h); };
  auto euler = [](const Pose& e, const Twist& x, double h) { return step_held_twist<Integrator::euler>(e, x, h); };
  CHECK(err(rk4, 0.1) / err(rk4, 0.05) == Approx(32.0).epsilon(0.1));
  CHECK(err(euler, 0.1) / err(euler, 0.05) == Approx(4.0).epsilon(0.1));
  CHECK(err(rk4, 0.01) < 1e-11);
}

TEST_CASE("a held pure translation is integrated exactly by both") {
  const Pose eta(1, 2, 0.7);
  const Twist xi(0.4, -0.1, 0.0);
  const Vec3 expected = eta + 0.5 * Vec3(std::cos(0.7) * 0.4 + std::sin(0.7) * 0.1, std::sin(0.7) * 0.4 - std::cos(0.7) * 0.1, 0);
  CHECK((step_held_twist<Integrator::euler>(eta, xi, 0.5) - expected).norm() < 1e-15);
  CHECK((step_held_twist<Integrator::rk4>(eta, xi, 0.5) - expected).norm() < 1e-15);
}

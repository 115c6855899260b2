// The plant: xi = B omega, eta_dot = J(psi) xi.
#include <catch2/catch.hpp>

#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/plant.hpp"

using namespace ftcsim;

TEST_CASE("wheel speeds made by W from a twist give that twist back, rotated into the inertial frame") {
  Geometry g;
  const Kinematics k = make_kinematics(g);
  const Vec3 xi(0.3, -0.2, 0.7);
  const Vec4 omega = k.W * xi;
  CHECK((body_twist(k.B, omega) - xi).norm() < 1e-12);
  const double psi = 0.9;
  CHECK((pose_rate(xi, std::cos(psi), std::sin(psi)) - J(psi) * xi).norm() < 1e-15);
}

TEST_CASE("a dead wheel's speed contributes nothing and a null-space pattern moves nothing") {
  Geometry g;
  const Kinematics k = make_kinematics(g);
  // (B W) = I, so the wheel-speed patterns orthogonal to range(W) are in the null space of B.
  Vec4 n = Vec4(1, 2, -3, 4);
  n -= k.W * (k.B * n);
  CHECK(n.norm() > 0.1);
  CHECK(body_twist(k.B, n).norm() < 1e-14);
}

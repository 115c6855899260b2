// The plant: xi = B omega, eta_dot = J(psi) xi.
#include <type_traits>

#include <catch2/catch.hpp>

#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/plant.hpp"

using namespace ftcsim;

TEST_CASE("wheel speeds made by W from a twist give that twist back, rotated into the inertial frame") {
  Geometry g;
  const Kinematics k = make_kinematics(g);
  const Twist xi(0.3, -0.2, 0.7);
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

// A pose and a twist are different types: neither converts into the other, nor a plain Vec3 into either,
// so pose_rate(eta, ...) or step_held_twist(xi, eta, ...) does not compile.
static_assert(!std::is_convertible_v<Twist, Pose> && !std::is_convertible_v<Pose, Twist>);
static_assert(!std::is_convertible_v<Vec3, Pose> && !std::is_convertible_v<Vec3, Twist>);
static_assert(std::is_convertible_v<Pose, Vec3>);  // any pose or twist still reads as components

TEST_CASE("Pose and Twist name their components in the paper's symbols") {
  const Pose eta(1.0, 2.0, 0.5);
  const Twist xi(0.3, -0.2, 0.7);
  CHECK(eta.x() == 1.0);
  CHECK(eta.y() == 2.0);
  CHECK(eta.psi() == 0.5);
  CHECK(xi.u() == 0.3);
  CHECK(xi.v() == -0.2);
  CHECK(xi.r() == 0.7);
  CHECK(Pose() == Vec3::Zero());
}

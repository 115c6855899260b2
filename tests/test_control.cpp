// Eq. (12) against J(psi)^T written out with the rotation matrix.
#include <catch2/catch.hpp>
#include <random>

#include "ftcsim/core/control.hpp"
#include "ftcsim/core/kinematics.hpp"

using namespace ftcsim;

TEST_CASE("xi_c = J(psi)^T (eta_d_dot + Kp (eta_d - eta)) with the heading error wrapped") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int n = 0; n < 200; ++n) {
    const Vec3 Kp(0.5 + std::abs(U(rng)), 0.5 + std::abs(U(rng)), 0.5 + std::abs(U(rng)));
    const Reference r{Pose(U(rng), U(rng), U(rng)), Vec3(U(rng), U(rng), U(rng))};
    const Pose eta(U(rng), U(rng), U(rng) * 3);
    Vec3 e = r.eta_d - eta;
    e(2) = std::remainder(e(2), 2 * kPi);
    const Vec3 expected = J(eta(2)).transpose() * (r.eta_d_dot + Kp.cwiseProduct(e));
    const Vec3 got = control_law(Kp, r, {r.eta_d(2), true}, eta, std::cos(eta(2)), std::sin(eta(2)));
    CHECK((got - expected).norm() <= 1e-12 * (1 + expected.norm()));
    // Under LOS the heading rate feed-forward is dropped and psi_c replaces the trajectory's heading.
    const double psi_c = U(rng);
    Vec3 v = r.eta_d_dot + Kp.cwiseProduct(e);
    v(2) = Kp(2) * std::remainder(psi_c - eta(2), 2 * kPi);
    const Vec3 los = control_law(Kp, r, {psi_c, false}, eta, std::cos(eta(2)), std::sin(eta(2)));
    CHECK((los - J(eta(2)).transpose() * v).norm() <= 1e-12 * (1 + v.norm()));
  }
}

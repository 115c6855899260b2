// The virtual axle of B Hhat with two dead wheels: P and the forward axis from the left null space,
// checked against the hand derivation of docs/two-fault-control.md on the preset layouts.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/underactuated.hpp"

using namespace ftcsim;

namespace {

Geometry preset(int configuration, double L, double d) {
  Geometry g{0.05, L, d, {}};
  const auto deg = preset_roller_angles_deg(configuration);
  for (int i = 0; i < kWheels; ++i) g.gamma_rad[i] = deg[i] * kPi / 180.0;
  return g;
}

// Known health with the two wheels (1-based) dead.
Vec4 dead(int a, int b) {
  Vec4 l = Vec4::Ones();
  l(a - 1) = 0;
  l(b - 1) = 0;
  return l;
}

VirtualAxle axle_of(const Geometry& g, const Vec4& lambda) {
  const Kinematics k = make_kinematics(g);
  return virtual_axle(Mat34(k.B * lambda.asDiagonal()), std::hypot(g.L_m, g.d_m));
}

// f parallel to (x, y): |f x (x, y)| = 0 with unit f.
bool parallel(const Vec2& f, double x, double y) {
  const Vec2 u = Vec2(x, y).normalized();
  return std::abs(f.x() * u.y() - f.y() * u.x()) < 1e-12 && std::abs(f.norm() - 1) < 1e-12;
}

}  // namespace

TEST_CASE("configuration 2, failed front pair: axle point (L + d, 0), forward axis body x") {
  for (auto [L, d] : {std::pair{0.30, 0.20}, std::pair{0.25, 0.10}}) {
    const VirtualAxle a = axle_of(preset(2, L, d), dead(1, 4));
    REQUIRE(a.mode == AxleMode::centre_lookahead);
    CHECK(a.P_m.x() == Approx(L + d).epsilon(1e-12));
    CHECK(std::abs(a.P_m.y()) < 1e-12);
    CHECK(parallel(a.f, 1, 0));
    // [f, -rho n] has singular values 1 and |rho|.
    CHECK(a.lookahead_condition == Approx(1.0 / (L + d)).epsilon(1e-12));
  }
}

TEST_CASE("configuration 1, failed front pair: axle point (L - d, 0)") {
  const VirtualAxle a = axle_of(preset(1, 0.25, 0.10), dead(1, 4));
  REQUIRE(a.mode == AxleMode::centre_lookahead);
  CHECK(a.P_m.x() == Approx(0.15).epsilon(1e-12));
  CHECK(std::abs(a.P_m.y()) < 1e-12);
  CHECK(parallel(a.f, 1, 0));
}

TEST_CASE("configuration 2, failed diagonal pairs: axle at the centre, forward axis at +-45 degrees") {
  for (auto [w1, w2] : {std::pair{1, 3}, std::pair{2, 4}}) {
    const VirtualAxle a = axle_of(preset(2, 0.25, 0.10), dead(w1, w2));
    REQUIRE(a.mode == AxleMode::axle_at_centre);
    CHECK(a.P_m.norm() < 1e-12);
    CHECK((parallel(a.f, 1, 1) || parallel(a.f, 1, -1)));
  }
}

TEST_CASE("configuration 2, failed left pair: the right pair drives the body along y") {
  const double L = 0.25, d = 0.10;
  const VirtualAxle a = axle_of(preset(2, L, d), dead(1, 2));
  REQUIRE(a.mode == AxleMode::centre_lookahead);
  CHECK(parallel(a.f, 0, 1));
  CHECK(std::abs(a.P_m.x()) < 1e-12);
  CHECK(std::abs(a.P_m.y()) == Approx(L + d).epsilon(1e-12));
}

TEST_CASE("for any roller angles, every achievable twist moves P along f only, and c spans the left null space") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-80.0, 80.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Geometry g{0.05, 0.3, 0.2, {}};
    for (int i = 0; i < kWheels; ++i) g.gamma_rad[i] = ang(rng) * kPi / 180.0;
    Kinematics k;
    try {
      k = make_kinematics(g);
    } catch (...) {
      continue;
    }
    for (int a = 1; a <= 4; ++a)
      for (int b = a + 1; b <= 4; ++b) {
        const Mat34 BH = k.B * dead(a, b).asDiagonal();
        if (matrix_rank(BH) != 2) continue;
        const VirtualAxle ax = virtual_axle(BH, std::hypot(g.L_m, g.d_m));
        REQUIRE(ax.mode != AxleMode::full);
        CHECK(std::abs(ax.c.norm() - 1) < 1e-12);
        CHECK((ax.c.transpose() * BH).cwiseAbs().maxCoeff() < 1e-12 * BH.cwiseAbs().maxCoeff());
        if (ax.mode == AxleMode::translation_only) continue;
        for (int w = 0; w < kWheels; ++w) {
          const Vec3 xi = BH.col(w);  // an achievable twist
          const Vec2 vP(xi(0) - xi(2) * ax.P_m.y(), xi(1) + xi(2) * ax.P_m.x());
          CHECK(std::abs(ax.n.dot(vP)) < 1e-12 * (1 + xi.norm()));
        }
        ++checked;
      }
  }
  CHECK(checked > 500);
}

TEST_CASE("full rank has no constraint") {
  CHECK(axle_of(preset(1, 0.3, 0.2), Vec4(1, 0, 1, 1)).mode == AxleMode::full);
  CHECK(axle_of(preset(1, 0.3, 0.2), Vec4::Ones()).mode == AxleMode::full);
}

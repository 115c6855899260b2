// Kinematics against independent derivations: the paper's eqs. (1)-(2) and Modern Robotics' H(0).
#include <catch2/catch.hpp>
#include <random>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/kinematics.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

using namespace ftcsim;

namespace {
constexpr double kTol = 1e-12;

Geometry preset(int c, double a = 0.05, double L = 0.3, double d = 0.2) {
  Geometry g{a, L, d, {}};
  for (int i = 0; i < 4; ++i) g.gamma_rad[i] = kConfigurationSigns[c - 1][i] * kPi / 4;
  return g;
}
}  // namespace

TEST_CASE("B W = I3 and W B is the orthogonal projector onto range(W) for every preset") {
  for (int c = 1; c <= 4; ++c) {
    const Kinematics k = make_kinematics(preset(c));
    CHECK((k.B * k.W - Mat3::Identity()).norm() < kTol);
    const Eigen::Matrix4d P = k.W * k.B;
    CHECK((P * P - P).norm() < kTol);
    CHECK((P - P.transpose()).norm() < kTol);
    CHECK(std::abs(P.trace() - 3.0) < kTol);
  }
}

TEST_CASE("configuration 1 reproduces the paper's eqs. (1)-(2) solved by hand") {
  const double a = 0.05, L = 0.3, d = 0.2, phi = kPi / 4;
  const Mat43 W = inverse_kinematics_W(preset(1, a, L, d));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const double u = U(rng), v = U(rng), r = U(rng);
    // eq. (2): contact-point velocities.
    const double vx[4] = {u - d * r, u - d * r, u + d * r, u + d * r};
    const double vy[4] = {v + L * r, v - L * r, v - L * r, v + L * r};
    // eq. (1): v_iy = -+ v_ir cos(phi) (signs -, +, -, +), v_ix = v_iw + v_ir sin(phi).
    const double sign_y[4] = {-1, +1, -1, +1};
    for (int i = 0; i < 4; ++i) {
      const double vr = vy[i] / (sign_y[i] * std::cos(phi));
      const double vw = vx[i] - vr * std::sin(phi);
      CHECK(std::abs(a * (W.row(i) * Vec3(u, v, r))(0) - vw) < kTol);
    }
  }
}

TEST_CASE("the common layout (preset 2) matches Modern Robotics' H(0)") {
  const double a = 0.05, L = 0.3, d = 0.2;
  const Mat43 W = inverse_kinematics_W(preset(2, a, L, d));
  // Modern Robotics eq. (13.10): rows [-(l+w), 1, -1], [l+w, 1, 1], [l+w, 1, -1], [-(l+w), 1, 1] on
  // (omega, vx, vy) for front-left, front-right, rear-right, rear-left; reordered to (u, v, r) and wheels 1..4.
  Mat43 expected;
  expected << 1, -1, -(L + d),  // front_left
      1, 1, -(L + d),           // rear_left
      1, -1, (L + d),           // rear_right
      1, 1, (L + d);            // front_right
  CHECK((W - expected / a).norm() < kTol);
}

TEST_CASE("the common layout (preset 2) matches WPILib's MecanumDriveKinematics") {
  const double a = 0.05, L = 0.3, d = 0.2;
  const Mat43 W = inverse_kinematics_W(preset(2, a, L, d));
  // WPILib setInverseKinematics, rows on (vx, vy, omega) in m/s of wheel rim speed: FL [1, -1, -(x + y)],
  // FR [1, 1, x - y], RL [1, 1, x - y], RR [1, -1, -(x + y)] at the wheel's (x, y); reordered to wheels 1..4.
  auto row = [](double x, double y, bool plus) {
    return plus ? Eigen::RowVector3d(1, 1, x - y) : Eigen::RowVector3d(1, -1, -(x + y));
  };
  Mat43 expected;
  expected.row(0) = row(L, d, false);    // front_left
  expected.row(1) = row(-L, d, true);    // rear_left
  expected.row(2) = row(-L, -d, false);  // rear_right
  expected.row(3) = row(L, -d, true);    // front_right
  CHECK((W - expected / a).norm() < kTol);
  for (const auto& [name, p] : kConfigurationNames) CHECK(p == 2);
}

TEST_CASE("the common layout (preset 2) matches ROS 2's mecanum_drive_controller inverse kinematics") {
  const double a = 0.05, L = 0.3, d = 0.2;
  const Mat43 W = inverse_kinematics_W(preset(2, a, L, d));
  // MecanumDriveController::update_and_write_commands with base_frame_offset 0, k = L + d
  // (sum_of_robot_center_projection_on_X_Y_axis), wheel rates [rad/s] = row . (vx, vy, wz) / wheels_radius:
  // FL (1, -1, -k), FR (1, 1, k), RR (1, -1, k), RL (1, 1, -k); its command interfaces are FL, FR, RR, RL.
  const double k = L + d;
  Mat43 expected;
  expected.row(0) << 1, -1, -k;  // front_left
  expected.row(1) << 1, 1, -k;   // rear_left
  expected.row(2) << 1, -1, k;   // rear_right
  expected.row(3) << 1, 1, k;    // front_right
  CHECK((W - expected / a).norm() < kTol);
}

TEST_CASE("rank-deficient layouts are rejected") {
  Geometry same = preset(1);
  same.gamma_rad = {kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  CHECK_THROWS_WITH(make_kinematics(same), Catch::Contains("rank-deficient"));
  CHECK_THROWS_AS(make_kinematics(preset(1, 0.05, 0.25, 0.25)), ScenarioError);
  CHECK_NOTHROW(make_kinematics(preset(2, 0.05, 0.25, 0.25)));
}

TEST_CASE("B H (B H)^+ = I3 for every single complete fault") {
  for (int c = 1; c <= 4; ++c) {
    const Kinematics k = make_kinematics(preset(c));
    for (int w = 0; w < 4; ++w) {
      Vec4 lambda = Vec4::Ones();
      lambda(w) = 0;
      const Mat34 BH = k.B * lambda.asDiagonal();
      int rank = 0;
      const Mat43 X = weighted_pinv(k.B, lambda, &rank);
      CHECK(rank == 3);
      CHECK((BH * X - Mat3::Identity()).norm() < 1e-10);
      CHECK(X.row(w).norm() == 0.0);
    }
  }
}

TEST_CASE("with two failed wheels (B H)^+ is the least-squares left inverse of eq. 9 on the healthy pair") {
  for (int c = 1; c <= 4; ++c) {
    const Kinematics k = make_kinematics(preset(c));
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        Vec4 lambda = Vec4::Zero();
        lambda(i) = lambda(j) = 1;  // i, j healthy; the other two failed
        int rank = 0;
        const Mat43 X = weighted_pinv(k.B, lambda, &rank);
        Eigen::Matrix<double, 3, 2> B2;
        B2 << k.B.col(i), k.B.col(j);
        const Eigen::Matrix<double, 2, 3> left = (B2.transpose() * B2).inverse() * B2.transpose();
        CHECK(rank == 2);
        for (int w = 0; w < 4; ++w)
          if (w != i && w != j) CHECK(X.row(w).norm() == 0.0);
        CHECK((X.row(i) - left.row(0)).norm() < 1e-10);
        CHECK((X.row(j) - left.row(1)).norm() < 1e-10);
      }
  }
}

TEST_CASE("wheel numbers and names parse alike") {
  CHECK(parse_wheel("1") == 0);
  CHECK(parse_wheel("front_left") == 0);
  CHECK(parse_wheel("rear_right") == 2);
  CHECK(parse_wheel("4") == 3);
  CHECK_FALSE(parse_wheel("5").has_value());
  CHECK_FALSE(parse_wheel("left").has_value());
  // Any case, and '-' or ' ' for '_'; the short names too.
  CHECK(parse_wheel("front-left") == 0);
  CHECK(parse_wheel("Front Left") == 0);
  CHECK(parse_wheel("REAR-RIGHT") == 2);
  CHECK(parse_wheel("FL") == 0);
  CHECK(parse_wheel("fr") == 3);
  CHECK_FALSE(parse_wheel("front--left").has_value());
  CHECK_FALSE(parse_wheel("frontleft").has_value());
}

TEST_CASE("A partly healthy wheel: its command is 4 lambda / (1 + 3 lambda^2) of the healthy one (docs/model.md)") {
  // The minimum-norm command of B H k = xi, with H = diag(lambda on wheel i, 1 elsewhere), computed here with
  // Eigen's complete orthogonal decomposition, against the closed form derived in docs/model.md.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> size(0.05, 0.6), twist(-1.0, 1.0);
  for (int c = 1; c <= 4; ++c)
    for (int trial = 0; trial < 5; ++trial) {
      const Kinematics k = make_kinematics(preset(c, 0.05, size(rng), size(rng)));
      const Twist xi(twist(rng), twist(rng), twist(rng));
      const Vec4 q0 = k.B.completeOrthogonalDecomposition().pseudoInverse() * xi;
      for (int i = 0; i < 4; ++i)
        for (double lambda : {0.1, 0.3, 1.0 / std::sqrt(3.0), 0.9}) {
          Vec4 h = Vec4::Ones();
          h(i) = lambda;
          const Eigen::Matrix<double, 3, 4> BH = k.B * h.asDiagonal();
          const Vec4 kc = BH.completeOrthogonalDecomposition().pseudoInverse() * xi;
          const double f = 1 + 3 * lambda * lambda;
          CHECK(kc(i) == Approx(4 * lambda / f * q0(i)).margin(1e-12));
          for (int j = 0; j < 4; ++j)  // every other wheel moves by the same amount, along n = (1, -1, -1, 1)
            if (j != i) CHECK(std::abs(kc(j) - q0(j)) == Approx(std::abs(q0(i)) * (1 - lambda * lambda) / f).margin(1e-12));
          CHECK((BH * kc - xi).norm() < 1e-12);
        }
    }
}

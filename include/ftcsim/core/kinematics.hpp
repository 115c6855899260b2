// Platform kinematics: wheel layout, W (inverse kinematics), B = W^+ (eq. 3), J(psi) (eq. 5),
// and the rank-revealing Moore-Penrose pseudo-inverse used for every allocation.
#pragma once
#include <array>
#include <cmath>
#include <string_view>
#include <optional>

#include <Eigen/Core>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/field.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

// Wheel numbers as in the paper's eq. (2); index = number - 1.
inline constexpr std::array<std::string_view, kWheels> kWheelNames{"front_left", "rear_left", "rear_right",
                                                                   "front_right"};
// The short names, as front-left / rear-left / rear-right / front-right.
inline constexpr std::array<std::string_view, kWheels> kWheelShortNames{"FL", "RL", "RR", "FR"};
// Parses "1".."4", a wheel name or its short name (names in any case); returns the 0-based index.
std::optional<int> parse_wheel(std::string_view text);

// Roller-angle sign patterns s_i = tan(gamma_i) of the configuration presets 1..4 (docs/model.md:
// 1 is the paper's eq. 1; 2..4 are the project's stated assumption).
inline constexpr std::array<std::array<double, kWheels>, 4> kConfigurationSigns{{
    {+1, -1, +1, -1},
    {-1, +1, -1, +1},
    {-1, -1, +1, +1},
    {+1, +1, -1, -1},
}};

// Names for a preset: the layout of ROS 2's mecanum_drive_controller, WPILib's MecanumDriveKinematics and
// Modern Robotics' eq. (13.10) is preset 2 (docs/model.md derives it).
struct ConfigurationName {
  std::string_view name;
  int preset;
};
inline constexpr std::array<ConfigurationName, 4> kConfigurationNames{
    {{"standard", 2}, {"ros2", 2}, {"wpilib", 2}, {"modern_robotics", 2}}};

// Roller angles of preset c (1..4) [deg]: s_i * kPresetRollerAngle_deg.
inline std::array<double, kWheels> preset_roller_angles_deg(int c) {
  std::array<double, kWheels> deg{};
  for (int i = 0; i < kWheels; ++i) deg[i] = kConfigurationSigns[c - 1][i] * limits::kPresetRollerAngle_deg;
  return deg;
}

struct Geometry {
  double a_m{limits::kDefaultWheelRadius_m};  // wheel radius a [m]
  double L_m{limits::kDefaultHalfLength_m};   // half length L: wheel x offset [m]
  double d_m{limits::kDefaultHalfWidth_m};    // half width d: wheel y offset [m]
  std::array<double, kWheels> gamma_rad{kPi / 4, -kPi / 4, kPi / 4, -kPi / 4};  // roller angles [rad]
};

// Wheel contact point in the body frame [m]: 1 (L, d), 2 (-L, d), 3 (-L, -d), 4 (L, -d).
Vec2 wheel_position(const Geometry& g, int wheel_index);

// Inverse kinematics qdot = W xi; row i = (1/a) [1, s_i, s_i x_i - y_i], s_i = tan(gamma_i).
Mat43 inverse_kinematics_W(const Geometry& g);

// Body-to-inertial rotation J(psi) of eq. (5).
inline Mat3 J(double psi_rad) {
  const double c = std::cos(psi_rad), s = std::sin(psi_rad);
  Mat3 m;
  m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

// Moore-Penrose pseudo-inverse by SVD; singular values <= kRankRelTol * sigma_max count as zero.
// Defined in kinematics.cpp for the sizes the model uses (3x4, 4x3, 3x3): instantiating JacobiSVD in every
// translation unit that includes this header cost about 7 s of compile time each.
template <int R, int C>
Eigen::Matrix<double, C, R> pinv(const Eigen::Matrix<double, R, C>& m, int* rank = nullptr);

template <int R, int C>
int matrix_rank(const Eigen::Matrix<double, R, C>& m) {
  int r = 0;
  pinv(m, &r);
  return r;
}

// Weighted pseudo-inverse (B H)^+ of eq. (11), H = diag(lambda). Rows of dead wheels (lambda = 0) are
// exactly zero: row w of (B H)^+ lies in range((B H)^T), whose component w is 0 when column w of B H is 0.
inline Mat43 weighted_pinv(const Mat34& B, const Vec4& lambda, int* rank = nullptr) {
  Mat43 X = pinv(Mat34(B * lambda.asDiagonal()), rank);
  for (int w = 0; w < kWheels; ++w)
    if (lambda(w) == 0.0) X.row(w).setZero();
  return X;
}

// Whether a health H = diag(lambda) is inside the model's scope: at most limits::kMaxDeadWheels wheels at 0, and
// rank(B H) >= limits::kMinSteeringRank. The one statement of the rule, for the fault schedule and the FDI alike.
enum class HealthScope { ok, too_many_dead, cannot_steer };
inline HealthScope health_scope(const Mat34& B, const Vec4& lambda) {
  int dead = 0;
  for (int i = 0; i < kWheels; ++i) dead += lambda(i) == 0.0;
  if (dead > limits::kMaxDeadWheels) return HealthScope::too_many_dead;
  if (matrix_rank(Mat34(B * lambda.asDiagonal())) < limits::kMinSteeringRank) return HealthScope::cannot_steer;
  return HealthScope::ok;
}

// Forward kinematics xi = B k (eq. 3), B = W^+ (3x4). Throws ScenarioError if rank(W) < 3.
struct Kinematics {
  Geometry geometry;
  Mat43 W;
  Mat34 B;
};
Kinematics make_kinematics(const Geometry& g, FieldId layout_key = FieldId::robot);

}  // namespace ftcsim

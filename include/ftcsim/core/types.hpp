// Fixed-size Eigen types used throughout the core.
#pragma once
#include <limits>
#include <numbers>

#include <Eigen/Core>

namespace ftcsim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;    // pose eta = [x y psi] [m, m, rad] or twist xi = [u v r] [m/s, m/s, rad/s]
using Vec4 = Eigen::Vector4d;    // one value per wheel, wheel order 1..4
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;

inline constexpr int kWheels = 4;
inline constexpr double kPi = std::numbers::pi;
// An absent limit.
inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

}  // namespace ftcsim

// Fixed-size Eigen types used throughout the core.
#pragma once
#include <cstddef>
#include <limits>
#include <numbers>

#include <Eigen/Core>

namespace ftcsim {

// A value's name in the scenario file and the outputs. Each enum has one table of names, in enum order; its
// to_string and the scenario reader both read it.
template <class E>
struct EnumName {
  const char* name;
  E value;
};
template <class E, std::size_t N>
constexpr const char* name_of(const EnumName<E> (&names)[N], E v) {
  for (const auto& n : names)
    if (n.value == v) return n.name;
  return "?";
}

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

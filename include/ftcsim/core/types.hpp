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
using Vec3 = Eigen::Vector3d;    // three components; a pose or a twist is typed (Pose, Twist below)
using Vec4 = Eigen::Vector4d;    // one value per wheel, wheel order 1..4
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;

// A 3-vector with a meaning, as WPILib's Pose2d and ChassisSpeeds: built from a plain Vec3 or an expression only
// explicitly, so a twist cannot be passed where a pose is meant. Arithmetic is Eigen's and yields plain Vec3s.
template <class Tag>
class Typed3 : public Vec3 {
 public:
  Typed3() : Vec3(Vec3::Zero()) {}
  Typed3(double a, double b, double c) : Vec3(a, b, c) {}
  template <class Derived>
  explicit Typed3(const Eigen::MatrixBase<Derived>& v) : Vec3(v) {}
  const Vec3& vec() const { return *this; }
};

struct PoseTag {};
struct TwistTag {};
// Pose eta = [x y psi] in the inertial frame [m, m, rad] (eq. 4).
class Pose : public Typed3<PoseTag> {
 public:
  using Typed3::Typed3;
  double psi() const { return (*this)(2); }
};
// Body twist xi = [u v r] in the body frame [m/s, m/s, rad/s] (eq. 3).
class Twist : public Typed3<TwistTag> {
 public:
  using Typed3::Typed3;
  double u() const { return (*this)(0); }
  double v() const { return (*this)(1); }
  double r() const { return (*this)(2); }
};

inline constexpr int kWheels = 4;
inline constexpr double kPi = std::numbers::pi;
// An absent limit.
inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

}  // namespace ftcsim

#include "ftcsim/core/kinematics.hpp"

#include <cctype>

#include <string>

#include <Eigen/SVD>

#include "ftcsim/core/error.hpp"

namespace ftcsim {

std::optional<int> parse_wheel(std::string_view text) {
  if (text.size() == 1 && text[0] >= '1' && text[0] <= '4') return text[0] - '1';
  // ASCII, ignoring case, with '-' or ' ' for '_': "front-left" and "Front Left" are front_left.
  auto same = [](std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const char c = a[i] == '-' || a[i] == ' ' ? '_' : a[i];
      if (std::tolower(static_cast<unsigned char>(c)) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
    }
    return true;
  };
  for (int i = 0; i < kWheels; ++i)
    if (same(text, kWheelNames[i]) || same(text, kWheelShortNames[i])) return i;
  return std::nullopt;
}

Vec2 wheel_position(const Geometry& g, int i) {
  static constexpr double sx[kWheels] = {+1, -1, -1, +1};
  static constexpr double sy[kWheels] = {+1, +1, -1, -1};
  return {sx[i] * g.L_m, sy[i] * g.d_m};
}

template <int R, int C>
Eigen::Matrix<double, C, R> pinv(const Eigen::Matrix<double, R, C>& m, int* rank) {
  Eigen::JacobiSVD<Eigen::Matrix<double, R, C>> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  const double tol = limits::kRankRelTol * (sv.size() > 0 ? sv(0) : 0.0);
  Eigen::Matrix<double, C, R> out = Eigen::Matrix<double, C, R>::Zero();
  int r = 0;
  for (int i = 0; i < sv.size(); ++i) {
    if (sv(i) > tol && sv(i) > 0.0) {
      out.noalias() += svd.matrixV().col(i) * (1.0 / sv(i)) * svd.matrixU().col(i).transpose();
      ++r;
    }
  }
  if (rank) *rank = r;
  return out;
}

template Mat34 pinv<4, 3>(const Mat43&, int*);
template Mat43 pinv<3, 4>(const Mat34&, int*);
template Mat3 pinv<3, 3>(const Mat3&, int*);

Mat43 inverse_kinematics_W(const Geometry& g) {
  Mat43 W;
  for (int i = 0; i < kWheels; ++i) {
    const double s = std::tan(g.gamma_rad[i]);
    const Vec2 p = wheel_position(g, i);
    W.row(i) << 1.0, s, s * p.x() - p.y();  // eqs. (1)-(2) solved for a*qdot_i
  }
  return W / g.a_m;
}

Kinematics make_kinematics(const Geometry& g, FieldId layout_key) {
  Kinematics k{g, inverse_kinematics_W(g), Mat34::Zero()};
  int rank = 0;
  k.B = pinv(k.W, &rank);
  if (rank < 3)
    throw ScenarioError(layout_key, "roller layout is rank-deficient: the platform cannot move in every direction",
                        "rank(W) = " + std::to_string(rank),
                        "rank 3 (not all rollers alike, and L != d for configuration 1)");
  return k;
}

}  // namespace ftcsim

// The lane type of one case (lanes.hpp): step()'s stages run their shared arithmetic on it.
#pragma once
#include <cmath>

#include "ftcsim/core/lanes.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim::lanes {

struct ScalarLane {
  using D = double;
  using M = bool;
  static constexpr int kLanes = 1;
  static D abs(D x) { return std::abs(x); }
  static D copysign(D mag, D sgn) { return std::copysign(mag, sgn); }
  static D select(M m, D a, D b) { return m ? a : b; }
  static bool all(M m) { return m; }
  static double get(D x, int) { return x; }
  static bool get(M m, int) { return m; }
  static void set(D& x, int, double v) { x = v; }
  // The four wheels as one Array4d, which Eigen evaluates in pairs (GCC does not vectorise them inside the step).
  [[gnu::always_inline]] static D mean_contact_distance(D ux, D uy, D cm1, D sn, const D* px, const D* py) {
    const Eigen::Map<const Eigen::Array4d> x(px), y(py);
    const Eigen::Array4d dx = ux + cm1 * x - sn * y, dy = uy + sn * x + cm1 * y;
    return 0.25 * (dx * dx + dy * dy).sqrt().sum();
  }
};

}  // namespace ftcsim::lanes

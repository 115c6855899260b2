// The linear methods, pinv and weighted_pinv (eq. 11): u = A xi_c with the effectiveness's map, then optionally
// scaled into the limits (WPILib's desaturate), which wls also falls back to.
#include <algorithm>
#include <cmath>

#include "ftcsim/core/allocation/allocator.hpp"

namespace ftcsim {

Vec4 scale_to_limits(const Vec4& u, const Vec4& u_max) {
  double ratio = 0.0;
  for (int w = 0; w < kWheels; ++w)
    if (u(w) != 0.0) ratio = std::max(ratio, std::abs(u(w)) / u_max(w));  // u_max 0 with u != 0: inf, u -> 0
  return ratio > 1.0 ? Vec4(u / ratio) : u;
}

}  // namespace ftcsim

// The linear methods, pinv and weighted_pinv (eq. 11): qdot = A xi_c with the effectiveness's map, then optionally
// scaled into the limits (WPILib's desaturate), which wls also falls back to.
#include <algorithm>
#include <cmath>

#include "ftcsim/core/allocation/allocator.hpp"

namespace ftcsim {

Vec4 scale_to_limits(const Vec4& qdot, const Vec4& qdot_max) {
  double ratio = 0.0;  // a wheel with qdot_max 0 and qdot != 0 makes it infinite: qdot -> 0
  for (int w = 0; w < kWheels; ++w)
    if (qdot(w) != 0.0) ratio = std::max(ratio, std::abs(qdot(w)) / qdot_max(w));
  return ratio > 1.0 ? Vec4(qdot / ratio) : qdot;
}

}  // namespace ftcsim

// Cascaded generalized inverse, or redistributed pseudo-inverse (QCAT's cgi_alloc; Bordignon 1996):
// allocate with the pseudo-inverse of the free wheels, clip and fix the wheels beyond their limits, and
// re-solve the remaining demand with the wheels still free.
#include <algorithm>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/kinematics.hpp"

namespace ftcsim {

void prepare_cgi(const Mat34& B, const Vec4& Hhat, AllocationProblem& P) {
  P.A_subset.resize(16);
  for (unsigned s = 0; s < 16; ++s) {
    Vec4 mask;
    for (int w = 0; w < kWheels; ++w) mask(w) = (s >> w) & 1u ? Hhat(w) : 0.0;
    P.A_subset[s] = weighted_pinv(B, mask);
  }
}

Vec4 allocate_cgi(const AllocationProblem& P, const Vec3& xi_c) {
  unsigned fixed = P.locked;
  Vec4 qdot_fixed = Vec4::Zero();  // wheels fixed at their limits (locked ones at 0)
  Vec4 qdot = Vec4::Zero();
  // Each pass fixes at least one more wheel, so kCgiMaxIterations = kWheels passes always suffice.
  for (int it = 0; it < limits::kCgiMaxIterations; ++it) {
    const unsigned free = ~fixed & 0xFu;
    if (free == 0) break;
    const Vec3 demand = xi_c - P.BH * qdot_fixed;
    const Vec4 qdot_free = P.A_subset[free] * demand;  // rows of the other wheels are exactly zero
    qdot = qdot_fixed + qdot_free;
    unsigned violated = 0;
    for (int w = 0; w < kWheels; ++w)
      if ((free >> w) & 1u && std::abs(qdot(w)) > P.qdot_max(w)) violated |= 1u << w;
    if (violated == 0) return qdot;
    for (int w = 0; w < kWheels; ++w)
      if ((violated >> w) & 1u) qdot_fixed(w) = std::clamp(qdot(w), -P.qdot_max(w), P.qdot_max(w));
    fixed |= violated;
    qdot = qdot_fixed;
  }
  return qdot;
}

}  // namespace ftcsim

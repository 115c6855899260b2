// Plan-time part of allocation: the effectiveness of the wheels for a known health, then the method's tables.
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/kinematics.hpp"

namespace ftcsim {

Effectiveness make_effectiveness(Allocation method, const Mat34& B, const Vec4& Hhat, const Vec4& omega_max) {
  Effectiveness e;
  e.BH = B * Hhat.asDiagonal();
  e.A = method == Allocation::weighted_pinv || limit_aware(method) ? weighted_pinv(B, Hhat) : pinv(B);
  for (int w = 0; w < kWheels; ++w) {
    const bool dead = knows_health(method) && Hhat(w) == 0.0;
    if (dead) e.locked |= 1u << w;
    if (dead && method == Allocation::column_removal) e.A.row(w).setZero();
    e.qdot_max(w) = dead ? 0.0 : omega_max(w);
  }
  return e;
}

AllocationProblem make_allocation_problem(const AllocationSpec& spec, const Mat34& B, const Vec4& Hhat,
                                          const Vec4& omega_max) {
  AllocationProblem P;
  const bool any_limit = (omega_max.array() < kUnlimited).any();
  // Without a speed limit every limit-aware method is the weighted pseudo-inverse (docs/allocation.md).
  P.method = limit_aware(spec.method) && !any_limit ? Allocation::weighted_pinv : spec.method;
  P.desaturation = spec.desaturation;
  static_cast<Effectiveness&>(P) = make_effectiveness(P.method, B, Hhat, omega_max);
  switch (P.method) {
    case Allocation::pinv:
    case Allocation::weighted_pinv:
    case Allocation::column_removal: break;  // the linear map alone (linear.cpp)
    case Allocation::cgi: prepare_cgi(B, Hhat, P); break;
    case Allocation::wls: prepare_wls(spec.wls, P); break;
    case Allocation::direct: prepare_direct(P); break;
  }
  return P;
}

}  // namespace ftcsim

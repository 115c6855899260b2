// The allocator: wheel commands k from the body twist command xi_c, knowing the health Hhat and the
// wheel-speed limits. One problem per health phase is precomputed at plan time; the per-step solve is
// allocate(). Methods and equations: docs/allocation.md.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "ftcsim/core/types.hpp"

namespace ftcsim {

// column_removal: the live wheels' rows of W = B^+ and 0 for the wheels known dead (PX4's actuator removal): right
// when a dead wheel turns freely with the floor (a free-rolling wheel of the dynamic plant), where weighted_pinv's
// (B Hhat)^+ assumes it is dragged in the least-squares sense (docs/allocation.md, docs/dynamics.md).
enum class Allocation { pinv, weighted_pinv, cgi, wls, direct, column_removal };
inline constexpr EnumName<Allocation> kAllocationNames[] = {{"pinv", Allocation::pinv}, {"weighted_pinv", Allocation::weighted_pinv}, {"cgi", Allocation::cgi}, {"wls", Allocation::wls}, {"direct", Allocation::direct}, {"column_removal", Allocation::column_removal}};
inline constexpr const char* to_string(Allocation v) { return name_of(kAllocationNames, v); }
// True for the methods that allocate with the known health Hhat (all but the fault-unaware pinv).
inline constexpr bool knows_health(Allocation a) { return a != Allocation::pinv; }
// True for the methods that enforce the speed limits themselves.
inline constexpr bool limit_aware(Allocation a) {
  return a == Allocation::cgi || a == Allocation::wls || a == Allocation::direct;
}

// Post-processing of the linear methods (pinv, weighted_pinv, column_removal).
enum class Desaturation { none, scale };
inline constexpr EnumName<Desaturation> kDesaturationNames[] = {{"none", Desaturation::none}, {"scale", Desaturation::scale}};
inline constexpr const char* to_string(Desaturation v) { return name_of(kDesaturationNames, v); }

// Härkegård's weighted least squares: min |Wu (qdot - qdot_d)|^2 + gamma |Wv (B Hhat qdot - xi_c)|^2 with Wu = I, qdot_d = 0.
struct WlsParams {
  double gamma{1e6};                 // weight of the twist error [-]
  Vec3 twist_weight{1.0, 1.0, 1.0};  // diag of Wv: u [s/m], v [s/m], r [s/rad]
  std::int64_t max_iterations{100};  // active-set iterations per step before the fallback
};

struct AllocationSpec {
  Allocation method{Allocation::weighted_pinv};
  Desaturation desaturation{Desaturation::none};
  WlsParams wls;
};

// What the wheels can do for one known health, whatever the method (PX4's ActuatorEffectiveness): the twist each
// wheel speed makes, the bounds, the locked wheels, and the linear map every method starts from or falls back to.
struct Effectiveness {
  Mat34 BH{Mat34::Zero()};      // B Hhat: the twist the controller believes each wheel speed makes
  Mat43 A{Mat43::Zero()};       // linear allocation: W = B^+ (pinv), (B Hhat)^+ (eq. 11), W without dead rows (column_removal)
  Vec4 qdot_max{Vec4::Zero()};  // |qdot_i| <= qdot_max_i [rad/s]; 0 for wheels known to be dead; inf: unlimited
  unsigned locked{0};           // bit w: wheel w known dead (bounds 0/0, column zero)
};
// B: forward kinematics; Hhat: the known health (diag of Hhat); omega_max: speed limits [rad/s] (inf: none); method: the one
// in effect (pinv knows no health: its map is B^+ and no wheel is locked).
Effectiveness make_effectiveness(Allocation method, const Mat34& B, const Vec4& Hhat, const Vec4& omega_max);

// One health phase's allocation problem, fixed for the phase: the effectiveness, and the tables of the method
// (PX4's ControlAllocation). Adding a method: an enum value, its file in src/core/allocation/ with prepare_X and
// allocate_X, and its line in make_allocation_problem and allocate() (docs/model.md, "Adding an allocator").
struct AllocationProblem : Effectiveness {
  Allocation method{Allocation::weighted_pinv};  // the method in effect (a limit-aware one without limits: weighted_pinv)
  Desaturation desaturation{Desaturation::none};
  // Tables of one method, filled only for that method (a sweep holds many models: no dead weight).
  std::vector<Mat43> A_subset;  // cgi, 16: (B Hhat restricted to the wheel subset of the index bits)^+
  Mat4 G{Mat4::Identity()};     // wls: gamma BH^T Wv^2 BH + I (the Hessian)
  Mat43 G_xi{Mat43::Zero()};    // wls: gamma BH^T Wv^2, so that the linear term is G_xi xi_c
  std::vector<Mat4> G_free_inv;  // wls, 16: (G restricted to the free wheels of the index bits)^-1, zero elsewhere
  std::int64_t wls_max_iterations{100};
  Vec4 null_dir{Vec4::Zero()};  // direct: unit vector spanning {qdot : B Hhat qdot = 0, qdot_locked = 0}, if any
  bool has_null{false};
};

// Per-run allocator state and counters.
struct AllocatorState {
  Vec4 qdot{Vec4::Zero()};                   // wls warm start: the previous solution [rad/s]
  std::array<std::int8_t, kWheels> active{};  // wls working set: -1 at -qdot_max, +1 at +qdot_max, 0 free
  std::int64_t solves{0};                    // wls solves
  std::int64_t iterations{0};                // wls active-set iterations, summed
  std::int64_t fallbacks{0};                 // wls solves that hit max_iterations (then weighted_pinv + scale)
};

// Builds the phase's problem. B: forward kinematics; Hhat: the known health (diag of Hhat; ones for pinv);
// omega_max: speed limits [rad/s] (inf: none).
AllocationProblem make_allocation_problem(const AllocationSpec& spec, const Mat34& B, const Vec4& Hhat,
                                          const Vec4& omega_max);

// qdot <- qdot / max_i(|qdot_i| / qdot_max_i) when that ratio exceeds 1 (WPILib's desaturate): the direction is kept.
Vec4 scale_to_limits(const Vec4& qdot, const Vec4& qdot_max);
// The plan-time tables of each method (the method's own file).
void prepare_cgi(const Mat34& B, const Vec4& Hhat, AllocationProblem& P);
void prepare_wls(const WlsParams& wls, AllocationProblem& P);
void prepare_direct(AllocationProblem& P);

// Cascaded generalized inverse (QCAT cgi_alloc): solve, clip and fix the saturated wheels, re-solve the rest.
Vec4 allocate_cgi(const AllocationProblem& P, const Vec3& xi_c);
// Active-set WLS (QCAT wls_alloc); warm-started from st; returns false when max_iterations was reached.
bool allocate_wls(const AllocationProblem& P, const Vec3& xi_c, AllocatorState& st, Vec4& qdot);
// Durham's direct allocation: the largest a with B Hhat qdot = a xi_c (its least-squares projection when rank 2)
// within the bounds, a capped at 1.
Vec4 allocate_direct(const AllocationProblem& P, const Vec3& xi_c);

// The wheel commands k [rad/s] for the twist command xi_c.
inline Vec4 allocate(const AllocationProblem& P, const Vec3& xi_c, AllocatorState& st) {
  switch (P.method) {
    case Allocation::pinv:
    case Allocation::weighted_pinv:
    case Allocation::column_removal: {
      const Vec4 qdot = P.A * xi_c;
      return P.desaturation == Desaturation::scale ? scale_to_limits(qdot, P.qdot_max) : qdot;
    }
    case Allocation::cgi: return allocate_cgi(P, xi_c);
    case Allocation::wls: {
      Vec4 qdot;
      if (!allocate_wls(P, xi_c, st, qdot)) {
        ++st.fallbacks;
        qdot = scale_to_limits(P.A * xi_c, P.qdot_max);
        st.qdot = qdot;
        st.active.fill(0);
      }
      return qdot;
    }
    case Allocation::direct: return allocate_direct(P, xi_c);
  }
  return Vec4::Zero();
}

}  // namespace ftcsim

// Durham's direct allocation (Durham 1993): the largest a such that B Hhat qdot = a xi_c with
// -qdot_max <= qdot <= qdot_max.
#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/constants.hpp"

namespace ftcsim {

void prepare_direct(AllocationProblem& P) {
  // Null space of [B Hhat; rows e_w^T of the locked wheels]: the allocations that move nothing.
  Eigen::Matrix<double, 7, 4> S = Eigen::Matrix<double, 7, 4>::Zero();
  S.topRows<3>() = P.BH;
  for (int w = 0; w < kWheels; ++w)
    if (P.locked & (1u << w)) S(3 + w, w) = 1.0;
  Eigen::JacobiSVD<Eigen::Matrix<double, 7, 4>> svd(S, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 4; ++i) rank += sv(i) > limits::kRankRelTol * sv(0);
  // A one-dimensional null space is the generic case with no wheel known dead; a larger one needs a
  // degenerate custom layout and is left unused (then direct allocation scales along (B Hhat)^+ xi_c).
  if (rank == 3) {
    P.null_dir = svd.matrixV().col(3);
    P.has_null = true;
  }
}

namespace {

// Feasible z interval of qdot = a p + z n at a given a; lo > hi when empty.
void z_interval(const AllocationProblem& P, const Vec4& p, double a, double& lo, double& hi) {
  lo = -kUnlimited;
  hi = kUnlimited;
  for (int w = 0; w < kWheels; ++w) {
    const double n = P.null_dir(w), U = P.qdot_max(w);
    if (!std::isfinite(U) || std::abs(n) <= limits::kDirectNullTol) continue;
    const double z1 = (-U - a * p(w)) / n, z2 = (U - a * p(w)) / n;
    lo = std::max(lo, std::min(z1, z2));
    hi = std::min(hi, std::max(z1, z2));
  }
}

}  // namespace

Vec4 allocate_direct(const AllocationProblem& P, const Vec3& xi_c) {
  // p = (B Hhat)^+ xi_c meets B Hhat p = xi_c, or its least-squares projection onto the achievable twists
  // when rank(B Hhat) = 2; rows of wheels known dead are zero. Every allocation with B Hhat qdot = a B Hhat p is
  // qdot = a p + z n, with n spanning the free null space (at most one-dimensional for four wheels and three
  // degrees of freedom, and empty once a wheel is locked at 0).
  const Vec4 p = P.A * xi_c;
  if (p.cwiseAbs().maxCoeff() == 0.0) return Vec4::Zero();
  double a_best = kUnlimited, z_best = 0.0;
  if (!P.has_null) {
    for (int w = 0; w < kWheels; ++w)
      if (p(w) != 0.0) a_best = std::min(a_best, P.qdot_max(w) / std::abs(p(w)));
  } else {
    // The LP max a over the polygon { (a, z) : -U_i <= a p_i + z n_i <= U_i } has two variables, so its optimum
    // is a vertex: the intersection of two of the 8 constraint lines a p_i + z n_i = +-U_i. Enumerating the
    // (at most 28) intersections and keeping the feasible one of largest a solves it exactly, with no LP solver.
    // The polygon contains the origin and is bounded in a, because p is orthogonal to n and not zero.
    struct Line {
      double pa, pz, rhs;
    };
    Line lines[2 * kWheels];
    int nl = 0;
    for (int w = 0; w < kWheels; ++w) {
      if (!std::isfinite(P.qdot_max(w))) continue;
      lines[nl++] = {p(w), P.null_dir(w), P.qdot_max(w)};
      lines[nl++] = {p(w), P.null_dir(w), -P.qdot_max(w)};
    }
    if (nl == 0) return p;  // unlimited: nothing to scale
    double scale = 0.0;
    for (int i = 0; i < nl; ++i) scale = std::max({scale, std::abs(lines[i].pa), std::abs(lines[i].pz)});
    a_best = -kUnlimited;
    for (int i = 0; i < nl; ++i)
      for (int j = i + 1; j < nl; ++j) {
        const Line &l1 = lines[i], &l2 = lines[j];
        const double det = l1.pa * l2.pz - l2.pa * l1.pz;
        if (std::abs(det) <= limits::kDirectNullTol * scale * scale) continue;  // parallel
        const double a = (l1.rhs * l2.pz - l2.rhs * l1.pz) / det;
        const double z = (l1.pa * l2.rhs - l2.pa * l1.rhs) / det;
        if (a <= a_best) continue;
        bool ok = true;
        for (int w = 0; w < kWheels && ok; ++w)
          ok = std::abs(a * p(w) + z * P.null_dir(w)) <= P.qdot_max(w) * (1.0 + limits::kDirectFeasibilityTol);
        if (ok) {
          a_best = a;
          z_best = z;
        }
      }
    if (!(a_best >= 0.0)) a_best = 0.0;  // unreachable for a polygon around the origin; kept as a guard
  }
  // a >= 1: the demand is achievable. Among the allocations that achieve it, take the one nearest zero
  // (z closest to 0, since p is orthogonal to n), which is (B Hhat)^+ xi_c whenever that is within bounds.
  const double a = std::min(a_best, 1.0);
  double z = 0.0;
  if (P.has_null) {
    double lo, hi;
    z_interval(P, p, a, lo, hi);
    z = lo <= hi ? std::clamp(0.0, lo, hi) : z_best;
  }
  Vec4 qdot = a * p + z * P.null_dir;
  for (int w = 0; w < kWheels; ++w) qdot(w) = std::clamp(qdot(w), -P.qdot_max(w), P.qdot_max(w));  // rounding only
  return qdot;
}

}  // namespace ftcsim

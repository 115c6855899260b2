#include "ftcsim/core/underactuated.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "ftcsim/core/constants.hpp"

namespace ftcsim {

VirtualAxle virtual_axle(const Mat34& BH, double length_scale_m) {
  VirtualAxle a;
  Eigen::JacobiSVD<Mat34> svd(BH, Eigen::ComputeFullU);
  const Vec3 sv = svd.singularValues();
  const double tol = limits::kRankRelTol * sv(0);
  if (!(sv(1) > tol) || sv(2) > tol) return a;  // rank 3 (no constraint) or rank < 2 (refused by make_model)
  a.c = svd.matrixU().col(2);                   // spans the left null space: c^T B Hhat = 0
  // A canonical sign (P and every law below are invariant under c -> -c): the largest component positive.
  Eigen::Index imax = 0;
  a.c.cwiseAbs().maxCoeff(&imax);
  if (a.c(imax) < 0) a.c = -a.c;
  const double c12 = std::hypot(a.c(0), a.c(1));
  if (c12 <= limits::kTranslationOnlyTol) {  // c = (0, 0, 1): r = 0
    a.mode = AxleMode::translation_only;
    return a;
  }
  a.n = Vec2(a.c(0), a.c(1)) / c12;
  a.rho_m = a.c(2) / c12;
  a.f = Vec2(a.n.y(), -a.n.x());
  a.P_m = a.rho_m * a.f;
  if (std::abs(a.rho_m) < limits::kAxleAtCentreRel * length_scale_m) {
    a.mode = AxleMode::axle_at_centre;
  } else {
    a.mode = AxleMode::centre_lookahead;
    // [f, -rho n] has orthogonal columns of norms 1 and |rho|.
    const double r = std::abs(a.rho_m);
    a.lookahead_condition = std::max(r, 1.0) / std::min(r, 1.0);
  }
  return a;
}

}  // namespace ftcsim

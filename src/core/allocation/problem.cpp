// Plan-time part of every allocation method: the matrices each one needs for a health phase.
#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/kinematics.hpp"

namespace ftcsim {

AllocationProblem make_allocation_problem(const AllocationSpec& spec, const Mat34& B, const Vec4& lambda_known,
                                          const Vec4& omega_max) {
  AllocationProblem P;
  const bool any_limit = (omega_max.array() < kUnlimited).any();
  // Without a speed limit every limit-aware method is the weighted pseudo-inverse (docs/allocation.md).
  P.method = limit_aware(spec.method) && !any_limit ? Allocation::weighted_pinv : spec.method;
  P.desaturation = spec.desaturation;
  P.BH = B * lambda_known.asDiagonal();
  P.A = P.method == Allocation::pinv ? pinv(B) : weighted_pinv(B, lambda_known);
  for (int w = 0; w < kWheels; ++w) {
    const bool dead = knows_health(P.method) && lambda_known(w) == 0.0;
    if (dead) P.locked |= 1u << w;
    P.u_max(w) = dead ? 0.0 : omega_max(w);
  }
  switch (P.method) {
    case Allocation::cgi:
      P.A_subset.resize(16);
      for (unsigned s = 0; s < 16; ++s) {
        Vec4 mask;
        for (int w = 0; w < kWheels; ++w) mask(w) = (s >> w) & 1u ? lambda_known(w) : 0.0;
        P.A_subset[s] = weighted_pinv(B, mask);
      }
      break;
    case Allocation::wls: {
      const Vec3 wv2 = spec.wls.twist_weight.cwiseAbs2();
      P.G_xi = spec.wls.gamma * P.BH.transpose() * wv2.asDiagonal();
      P.G = P.G_xi * P.BH + Mat4::Identity();
      P.wls_max_iterations = spec.wls.max_iterations;
      // The step of every working set, once per phase: G_FF p_F = g_F becomes p = G_free_inv[F] g.
      P.G_free_inv.assign(16, Mat4::Zero());
      for (unsigned f = 0; f < 16; ++f) {
        int idx[kWheels], n = 0;
        for (int w = 0; w < kWheels; ++w)
          if ((f >> w) & 1u) idx[n++] = w;
        Eigen::MatrixXd Gf(n, n);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) Gf(i, j) = P.G(idx[i], idx[j]);
        const Eigen::MatrixXd inv = n > 0 ? Eigen::MatrixXd(Gf.llt().solve(Eigen::MatrixXd::Identity(n, n))) : Gf;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) P.G_free_inv[f](idx[i], idx[j]) = inv(i, j);
      }
      break;
    }
    case Allocation::direct: {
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
      break;
    }
    default: break;
  }
  return P;
}

Vec4 scale_to_limits(const Vec4& u, const Vec4& u_max) {
  double ratio = 0.0;
  for (int w = 0; w < kWheels; ++w)
    if (u(w) != 0.0) ratio = std::max(ratio, std::abs(u(w)) / u_max(w));  // u_max 0 with u != 0: inf, u -> 0
  return ratio > 1.0 ? Vec4(u / ratio) : u;
}

}  // namespace ftcsim

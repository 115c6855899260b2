// Härkegård's active-set weighted least squares (QCAT wls_alloc; Härkegård 2002), on the normal equations:
//   min_qdot  qdot^T G qdot / 2 - qdot^T h,   G = gamma BH^T Wv^2 BH + I,  h = gamma BH^T Wv^2 xi_c,
//   -qdot_max <= qdot <= qdot_max,
// which is |qdot|^2 + gamma |Wv (BH qdot - xi_c)|^2 up to a constant and a factor 2. G is positive definite (the
// identity term), so the minimiser is unique. Wheels known to be dead are locked at 0 and never freed.
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/constants.hpp"

namespace ftcsim {

void prepare_wls(const WlsParams& wls, AllocationProblem& P) {
  const Vec3 wv2 = wls.twist_weight.cwiseAbs2();
  P.G_xi = wls.gamma * P.BH.transpose() * wv2.asDiagonal();
  P.G = P.G_xi * P.BH + Mat4::Identity();
  P.wls_max_iterations = wls.max_iterations;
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
}

bool allocate_wls(const AllocationProblem& P, const Vec3& xi_c, AllocatorState& st, Vec4& qdot) {
  const Vec4 h = P.G_xi * xi_c;
  const double tol_qdot = limits::kWlsBoundTol;
  const double tol_lambda = limits::kWlsMultiplierTol * std::max(1.0, h.cwiseAbs().maxCoeff());
  // Warm start: the previous solution and working set, made feasible for this phase's bounds.
  std::array<std::int8_t, kWheels> W = st.active;
  qdot = st.qdot;
  for (int w = 0; w < kWheels; ++w) {
    if ((P.locked >> w) & 1u) {
      qdot(w) = 0.0;
      W[w] = 0;
    } else if (W[w] != 0) {
      qdot(w) = W[w] * P.qdot_max(w);
    } else {
      qdot(w) = std::clamp(qdot(w), -P.qdot_max(w), P.qdot_max(w));
    }
  }
  ++st.solves;
  for (std::int64_t iter = 1; iter <= P.wls_max_iterations; ++iter) {
    ++st.iterations;
    int idx[kWheels];
    int nf = 0;
    unsigned free = 0;
    for (int w = 0; w < kWheels; ++w)
      if (!((P.locked >> w) & 1u) && W[w] == 0) {
        idx[nf++] = w;
        free |= 1u << w;
      }
    // Optimal step p over the free wheels, the others held: G_ff p_f = (h - G qdot)_f, factorised per phase.
    const Vec4 p = P.G_free_inv[free] * (h - P.G * qdot);
    bool feasible = true;
    for (int i = 0; i < nf; ++i) {
      const int w = idx[i];
      if (std::abs(qdot(w) + p(w)) > P.qdot_max(w) * (1.0 + tol_qdot)) feasible = false;
    }
    if (feasible) {
      for (int i = 0; i < nf; ++i)
        qdot(idx[i]) = std::clamp(qdot(idx[i]) + p(idx[i]), -P.qdot_max(idx[i]), P.qdot_max(idx[i]));
      // Lagrange multipliers of the active bounds: W_i (h - G qdot)_i >= 0 at the optimum.
      const Vec4 g_opt = h - P.G * qdot;
      int worst = -1;
      double worst_lambda = -tol_lambda;
      for (int w = 0; w < kWheels; ++w) {
        if (W[w] == 0 || ((P.locked >> w) & 1u)) continue;
        const double lambda = W[w] * g_opt(w);
        if (lambda < worst_lambda) {
          worst_lambda = lambda;
          worst = w;
        }
      }
      if (worst < 0) {
        st.qdot = qdot;
        st.active = W;
        return true;
      }
      W[worst] = 0;
    } else {
      // Step as far as the first bound met, and add that bound to the working set.
      double alpha = 1.0;
      int blocking = -1;
      for (int i = 0; i < nf; ++i) {
        const int w = idx[i];
        if (p(w) == 0.0) continue;
        const double bound = p(w) > 0 ? P.qdot_max(w) : -P.qdot_max(w);
        const double a = (bound - qdot(w)) / p(w);
        if (a < alpha) {
          alpha = a;
          blocking = w;
        }
      }
      alpha = std::max(alpha, 0.0);
      for (int i = 0; i < nf; ++i) qdot(idx[i]) += alpha * p(idx[i]);
      if (blocking >= 0) {
        W[blocking] = p(blocking) > 0 ? 1 : -1;
        qdot(blocking) = W[blocking] * P.qdot_max(blocking);
      }
      for (int i = 0; i < nf; ++i) qdot(idx[i]) = std::clamp(qdot(idx[i]), -P.qdot_max(idx[i]), P.qdot_max(idx[i]));
    }
  }
  return false;
}

}  // namespace ftcsim

// Allocation methods against independent computations: brute-force active sets for wls, the interval test
// for direct allocation's optimum, hand-solved redistributions for cgi, and the exact direction of scale.
#include <catch2/catch.hpp>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/kinematics.hpp"

using namespace ftcsim;

namespace {

constexpr double kAgreeTol = 1e-9;  // the bound for wls against brute force [rad/s]

Mat34 B_of(int configuration, double a = 0.05, double L = 0.3, double d = 0.2) {
  Geometry g{a, L, d, {}};
  const auto deg = preset_roller_angles_deg(configuration);
  for (int i = 0; i < 4; ++i) g.gamma_rad[i] = deg[i] * kPi / 180.0;
  return make_kinematics(g).B;
}

struct Sample {
  Mat34 B;
  Vec4 lambda;
  Vec4 omega_max;
  Vec3 xi_c;
};

// Random (xi_c, Hhat, limits, geometry); about a third of the samples have a dead wheel, some two.
Sample random_sample(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  Sample s;
  // Presets 2..4 (1 is drawn as 2): configuration 1 yaws with +-(L - d), ill-conditioned when L is near d.
  const int cfg = 1 + static_cast<int>(U(rng) * 4) % 4;
  s.B = B_of(cfg == 1 ? 2 : cfg, 0.03 + 0.05 * U(rng), 0.15 + 0.3 * U(rng), 0.1 + 0.1 * U(rng));
  for (int w = 0; w < 4; ++w) {
    const double r = U(rng);
    s.lambda(w) = r < 0.6 ? 1.0 : r < 0.85 ? 0.2 + 0.8 * U(rng) : 0.0;
    s.omega_max(w) = 3.0 + 30.0 * U(rng);
  }
  int dead = 0;
  for (int w = 0; w < 4; ++w) dead += s.lambda(w) == 0.0;
  if (dead > 2) s.lambda(0) = s.lambda(1) = 1.0;
  const double scale = 0.1 + 2.0 * U(rng);  // from well inside the limits to far beyond them
  for (int i = 0; i < 3; ++i) s.xi_c(i) = scale * (2 * U(rng) - 1);
  return s;
}

AllocationSpec spec(Allocation m, Desaturation d = Desaturation::none) {
  AllocationSpec s;
  s.method = m;
  s.desaturation = d;
  return s;
}

// min |qdot|^2 + gamma |Wv (BH qdot - xi)|^2 over the box, by enumerating all 3^4 assignments (lower, upper, free)
// of the wheels and solving each equality-constrained least-squares problem with a QR factorisation.
Vec4 wls_brute_force(const Sample& s, const WlsParams& p) {
  const Mat34 BH = s.B * s.lambda.asDiagonal();
  Eigen::Matrix<double, 7, 4> A;
  Eigen::Matrix<double, 7, 1> b;
  A.topRows<3>() = std::sqrt(p.gamma) * p.twist_weight.asDiagonal() * BH;
  A.bottomRows<4>() = Mat4::Identity();
  b.head<3>() = std::sqrt(p.gamma) * p.twist_weight.asDiagonal() * s.xi_c;
  b.tail<4>().setZero();
  Vec4 lo, hi;
  for (int w = 0; w < 4; ++w) {
    const double U = s.lambda(w) == 0.0 ? 0.0 : s.omega_max(w);
    lo(w) = -U;
    hi(w) = U;
  }
  double best = std::numeric_limits<double>::infinity();
  Vec4 best_u = Vec4::Zero();
  for (int code = 0; code < 81; ++code) {
    int c = code, kind[4];
    for (int w = 0; w < 4; ++w, c /= 3) kind[w] = c % 3;  // 0 lower, 1 upper, 2 free
    Vec4 qdot = Vec4::Zero();
    std::vector<int> free;
    for (int w = 0; w < 4; ++w) {
      if (kind[w] == 2 && hi(w) > 0) free.push_back(w);
      else qdot(w) = kind[w] == 1 ? hi(w) : lo(w);
    }
    if (!free.empty()) {
      Eigen::MatrixXd Af(7, free.size());
      for (std::size_t i = 0; i < free.size(); ++i) Af.col(static_cast<Eigen::Index>(i)) = A.col(free[i]);
      const Eigen::VectorXd x = Af.colPivHouseholderQr().solve(Eigen::VectorXd(b - A * qdot));
      for (std::size_t i = 0; i < free.size(); ++i) qdot(free[i]) = x(static_cast<Eigen::Index>(i));
    }
    bool feasible = true;
    for (int w = 0; w < 4; ++w) feasible = feasible && qdot(w) >= lo(w) - 1e-12 * (1 + hi(w)) && qdot(w) <= hi(w) + 1e-12 * (1 + hi(w));
    if (!feasible) continue;
    const double J = (A * qdot - b).squaredNorm();
    if (J < best) {
      best = J;
      best_u = qdot;
    }
  }
  return best_u;
}

bool within(const Vec4& qdot, const Vec4& qdot_max, double rel = 1e-12) {
  for (int w = 0; w < 4; ++w)
    if (std::abs(qdot(w)) > qdot_max(w) * (1 + rel)) return false;
  return true;
}

}  // namespace

TEST_CASE("scale keeps the direction of motion exactly and stays within the limits") {
  std::mt19937_64 rng(42);
  int scaled = 0;
  for (int n = 0; n < 2000; ++n) {
    const Sample s = random_sample(rng);
    for (Allocation m : {Allocation::pinv, Allocation::weighted_pinv}) {
      const AllocationProblem P =
          make_allocation_problem(spec(m, Desaturation::scale), s.B, m == Allocation::pinv ? Vec4::Ones() : s.lambda, s.omega_max);
      AllocatorState st;
      const Vec4 qdot0 = P.A * s.xi_c;
      const Vec4 qdot = allocate(P, s.xi_c, st);
      REQUIRE(within(qdot, P.qdot_max));
      // qdot = c qdot0 with one scalar 0 < c <= 1, so xi = B Hhat qdot = c B Hhat qdot0: the same direction.
      const double c = qdot.norm() / qdot0.norm();
      CHECK((qdot - c * qdot0).norm() <= 1e-12 * qdot0.norm());
      CHECK(c <= 1.0 + 1e-15);
      const Vec3 xi0 = P.BH * qdot0, xi = P.BH * qdot;
      CHECK((xi - c * xi0).norm() <= 1e-12 * xi0.norm() + 1e-300);
      double ratio0 = 0, ratio = 0;  // max |qdot_i| / u_max_i over the wheels that may turn
      for (int w = 0; w < 4; ++w)
        if (P.qdot_max(w) > 0) {
          ratio0 = std::max(ratio0, std::abs(qdot0(w)) / P.qdot_max(w));
          ratio = std::max(ratio, std::abs(qdot(w)) / P.qdot_max(w));
        }
      if (ratio0 > 1) {
        ++scaled;
        CHECK(ratio == Approx(1.0).epsilon(1e-12));  // the most loaded wheel ends exactly at its limit
      } else {
        CHECK(qdot == qdot0);  // within the limits: untouched
      }
    }
  }
  CHECK(scaled > 500);  // the samples do exercise the scaling
}

TEST_CASE("wls equals the brute-force optimum over all 3^4 active sets on 10,000 random samples") {
  std::mt19937_64 rng(7);
  WlsParams p;  // the defaults: gamma 1e6, Wv = I, 100 iterations
  AllocatorState st;  // carried from sample to sample: warm starts from unrelated working sets
  int saturated = 0, fallbacks = 0;
  double worst = 0;
  for (int n = 0; n < 10000; ++n) {
    const Sample s = random_sample(rng);
    AllocationSpec sp = spec(Allocation::wls);
    sp.wls = p;
    const AllocationProblem P = make_allocation_problem(sp, s.B, s.lambda, s.omega_max);
    REQUIRE(P.method == Allocation::wls);
    Vec4 qdot;
    const bool ok = allocate_wls(P, s.xi_c, st, qdot);
    fallbacks += !ok;
    const Vec4 ref = wls_brute_force(s, p);
    worst = std::max(worst, (qdot - ref).cwiseAbs().maxCoeff());
    CHECK((qdot - ref).cwiseAbs().maxCoeff() <= kAgreeTol);
    CHECK(within(qdot, P.qdot_max));
    for (int w = 0; w < 4; ++w)
      if (s.lambda(w) == 0.0) CHECK(qdot(w) == 0.0);  // a wheel known dead stays locked at 0
    saturated += (qdot.cwiseAbs().array() >= P.qdot_max.array() * (1 - 1e-9) && P.qdot_max.array() > 0).any();
  }
  INFO("wls vs brute force: largest difference " << worst << " rad/s, " << saturated << " of 10000 samples with an active bound");
  CHECK(fallbacks == 0);
  CHECK(saturated > 2000);  // many samples have an active bound
}

TEST_CASE("wls counts a fallback to weighted_pinv + scale when it runs out of iterations") {
  const Sample s{B_of(2), Vec4(1, 1, 1, 1), Vec4::Constant(2.0), Vec3(1.0, 0.8, 3.0)};
  AllocationSpec sp = spec(Allocation::wls);
  sp.wls.max_iterations = 1;
  const AllocationProblem P = make_allocation_problem(sp, s.B, s.lambda, s.omega_max);
  AllocatorState st;
  const Vec4 qdot = allocate(P, s.xi_c, st);
  CHECK(st.fallbacks == 1);
  CHECK((qdot - scale_to_limits(P.A * s.xi_c, P.qdot_max)).norm() <= 1e-15);
  sp.wls.max_iterations = 100;
  AllocatorState st2;
  allocate(make_allocation_problem(sp, s.B, s.lambda, s.omega_max), s.xi_c, st2);
  CHECK(st2.fallbacks == 0);
  CHECK(st2.iterations > 1);
}

TEST_CASE("direct reaches at least as far along xi_c as scale, and no further a is feasible") {
  std::mt19937_64 rng(11);
  int better = 0;
  for (int n = 0; n < 10000; ++n) {
    Sample s = random_sample(rng);
    const AllocationProblem P = make_allocation_problem(spec(Allocation::direct), s.B, s.lambda, s.omega_max);
    const AllocationProblem S =
        make_allocation_problem(spec(Allocation::weighted_pinv, Desaturation::scale), s.B, s.lambda, s.omega_max);
    AllocatorState st;
    const Vec4 qdot = allocate(P, s.xi_c, st), us = allocate(S, s.xi_c, st);
    REQUIRE(within(qdot, P.qdot_max, 1e-12));
    // Reach along the (projected) demand: xi = a xi_p, a in [0, 1].
    const Vec3 xi_p = P.BH * (P.A * s.xi_c);
    const Vec3 xi = P.BH * qdot, xis = P.BH * us;
    const double a = xi.dot(xi_p) / xi_p.squaredNorm(), as = xis.dot(xi_p) / xi_p.squaredNorm();
    CHECK((xi - a * xi_p).norm() <= 1e-9 * xi_p.norm());  // the direction is kept
    CHECK(a <= 1.0 + 1e-12);
    CHECK(a >= as - 1e-12);
    better += a > as * (1 + 1e-6);
    if (a < 1.0 - 1e-9 && P.has_null) {
      // Independent check of the optimum: at a slightly larger a, the z interval of qdot = a p + z n is empty.
      const Vec4 p = P.A * s.xi_c;
      const double a2 = a * (1 + 1e-7);
      double lo = -1e300, hi = 1e300;
      for (int w = 0; w < 4; ++w) {
        const double nw = P.null_dir(w), U = P.qdot_max(w);
        if (std::abs(nw) < 1e-14) {
          if (std::abs(a2 * p(w)) > U) lo = 1, hi = 0;
          continue;
        }
        lo = std::max(lo, std::min((-U - a2 * p(w)) / nw, (U - a2 * p(w)) / nw));
        hi = std::min(hi, std::max((-U - a2 * p(w)) / nw, (U - a2 * p(w)) / nw));
      }
      CHECK(lo > hi);
    }
  }
  CHECK(better > 1000);  // the null space often buys reach beyond uniform scaling
}

TEST_CASE("with two dead wheels direct allocation works on the least-squares projection of xi_c") {
  const Mat34 B = B_of(2);
  const Vec4 lambda(1, 0, 0, 1);  // front pair active
  const Vec3 xi_c(0.3, 0.2, 0.5);
  const AllocationProblem P = make_allocation_problem(spec(Allocation::direct), B, lambda, Vec4::Constant(100.0));
  AllocatorState st;
  const Vec4 qdot = allocate(P, xi_c, st);
  const Mat34 BH = B * lambda.asDiagonal();
  // Unlimited in effect: the projection BH (BH)^+ xi_c itself, which differs from xi_c (not achievable).
  const Vec3 proj = BH * pinv(BH) * xi_c;
  CHECK((BH * qdot - proj).norm() <= 1e-12);
  CHECK((proj - xi_c).norm() > 0.01);
  CHECK(qdot(1) == 0.0);
  CHECK(qdot(2) == 0.0);
  // Tight limits: the same direction, shortened.
  const AllocationProblem T = make_allocation_problem(spec(Allocation::direct), B, lambda, Vec4::Constant(2.0));
  const Vec4 ut = allocate(T, xi_c, st);
  const Vec3 xi = BH * ut;
  const double a = xi.dot(proj) / proj.squaredNorm();
  CHECK(a < 1.0);
  CHECK((xi - a * proj).norm() <= 1e-12);
  CHECK(ut.cwiseAbs().maxCoeff() == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("cgi redistributes the demand of a saturated wheel to the free ones, as solved by hand") {
  const Mat34 B = B_of(2);
  const Vec4 lambda = Vec4::Ones();
  const Vec3 xi_c(0.5, 0.1, 0.4);
  const Vec4 qdot0 = pinv(B) * xi_c;
  int j = 0;
  qdot0.cwiseAbs().maxCoeff(&j);
  const double lim = 0.9 * std::abs(qdot0(j));  // only wheel j exceeds its limit at first
  Vec4 omega_max = Vec4::Constant(1e3);
  omega_max(j) = lim;
  const AllocationProblem P = make_allocation_problem(spec(Allocation::cgi), B, lambda, omega_max);
  AllocatorState st;
  const Vec4 qdot = allocate(P, xi_c, st);
  // By hand: wheel j fixed at its limit, the other three solve B_rest u_rest = xi_c - B_j u_j exactly.
  Eigen::Matrix3d Br;
  int c = 0;
  for (int w = 0; w < 4; ++w)
    if (w != j) Br.col(c++) = B.col(w);
  const double uj = std::copysign(lim, qdot0(j));
  const Vec3 rest = Br.inverse() * (xi_c - B.col(j) * uj);
  CHECK(qdot(j) == Approx(uj).epsilon(1e-15));
  c = 0;
  for (int w = 0; w < 4; ++w)
    if (w != j) CHECK(qdot(w) == Approx(rest(c++)).margin(1e-12));
  CHECK((B * qdot - xi_c).norm() <= 1e-12);  // the full demand is still met
}

TEST_CASE("cgi stays within the limits and equals weighted_pinv when nothing saturates") {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 5000; ++n) {
    const Sample s = random_sample(rng);
    const AllocationProblem P = make_allocation_problem(spec(Allocation::cgi), s.B, s.lambda, s.omega_max);
    AllocatorState st;
    const Vec4 qdot = allocate(P, s.xi_c, st);
    CHECK(within(qdot, P.qdot_max));
    const Vec4 qdot_lin = P.A * s.xi_c;
    if (within(qdot_lin, P.qdot_max, 0)) CHECK((qdot - qdot_lin).norm() <= 1e-12 * (1 + qdot_lin.norm()));
  }
}

TEST_CASE("without speed limits every limit-aware method is the weighted pseudo-inverse") {
  const Mat34 B = B_of(4);
  const Vec4 lambda(0, 1, 0.5, 1);
  for (Allocation m : {Allocation::cgi, Allocation::wls, Allocation::direct}) {
    const AllocationProblem P = make_allocation_problem(spec(m), B, lambda, Vec4::Constant(kUnlimited));
    CHECK(P.method == Allocation::weighted_pinv);
    CHECK(P.A == weighted_pinv(B, lambda));
  }
}

TEST_CASE("column_removal: the live wheels' rows of W = B^+ and zero for the dead; a weak wheel is not removed") {
  const Mat34 B = B_of(1);
  const Mat43 W = B.completeOrthogonalDecomposition().pseudoInverse();
  AllocationSpec spec;
  spec.method = Allocation::column_removal;
  // No dead wheel: W itself, the fault-unaware pinv.
  const AllocationProblem healthy = make_allocation_problem(spec, B, Vec4::Ones(), Vec4::Constant(kUnlimited));
  CHECK((healthy.A - W).cwiseAbs().maxCoeff() < 1e-12);
  // A weak wheel is not removed: only a known health of exactly 0 removes it.
  const AllocationProblem weak = make_allocation_problem(spec, B, Vec4(1, 0.3, 1, 1), Vec4::Constant(kUnlimited));
  CHECK((weak.A - W).cwiseAbs().maxCoeff() < 1e-12);
  for (int dead = 0; dead < 4; ++dead) {
    Vec4 H = Vec4::Ones();
    H(dead) = 0.0;
    const AllocationProblem P = make_allocation_problem(spec, B, H, Vec4::Constant(kUnlimited));
    CHECK(P.locked == (1u << dead));
    CHECK(P.A.row(dead).cwiseAbs().maxCoeff() == 0.0);
    for (int w = 0; w < 4; ++w)
      if (w != dead) CHECK((P.A.row(w) - W.row(w)).cwiseAbs().maxCoeff() < 1e-12);
    // The three live rows of W are independent: omega_live = W_live xi fixes xi, so each command is the exact
    // inverse of the live wheels' own no-slip kinematics.
    Eigen::Matrix3d W_live;
    for (int w = 0, r = 0; w < 4; ++w)
      if (w != dead) W_live.row(r++) = W.row(w);
    const Vec3 xi(0.2, -0.1, 0.3);
    Eigen::Vector3d live;
    for (int w = 0, r = 0; w < 4; ++w)
      if (w != dead) live(r++) = (P.A * xi)(w);
    CHECK((W_live.partialPivLu().solve(live) - xi).cwiseAbs().maxCoeff() < 1e-12);
  }
}

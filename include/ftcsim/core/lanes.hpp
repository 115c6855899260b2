// Part of the arithmetic of step()'s stages, written once over a lane type L: ScalarLane (scalar_lane.hpp) in
// step(), one case, and the batch kernel's pack of four cases in SIMD lanes (src/core/batch_kernel.cpp). Each
// function is its stage's operations in step()'s order, so a lane equals step() bit for bit; what the kernel
// still writes out itself: docs/performance.md, "Batched simulation".
// No Eigen and no other core header: the kernel is compiled once per instruction set. Its lane type lives in its
// file's unnamed namespace, so each build's instantiations stay its own and never replace the core's.
//
// A lane type has D (values) and M (masks: bool, or an integer vector of -1 and 0), kLanes, and abs, copysign,
// select(m, a, b) (m ? a : b), all(m), get/set of one lane's value, and
// mean_contact_distance (below), whose four wheels one case computes as two pairs (as Eigen's packets do).
#pragma once
#include <cmath>
#include <numbers>

namespace ftcsim::lanes {

inline constexpr double kPi = std::numbers::pi;  // types.hpp's kPi

// wrap_angle (reference.hpp): inside (-pi, pi] unchanged, else libm's remainder, lane by lane.
template <class L>
[[gnu::always_inline]] inline typename L::D wrap(typename L::D a) {
  const typename L::M inside = (a > -kPi) & (a <= kPi);
  if (L::all(inside)) [[likely]] return a;
  typename L::D w = a;
  for (int i = 0; i < L::kLanes; ++i)
    if (!L::get(inside, i)) {
      double x = std::remainder(L::get(a, i), 2 * kPi);
      if (x <= -kPi) x += 2 * kPi;
      L::set(w, i, x);
    }
  return w;
}

// The pose error [m] (metrics.hpp, pose_error_m): e = eta_d - eta, (c, s) the cos and sin of eta's heading, px
// and py the four contact points [m]. Below series_below_rad the heading error's cos - 1 and sin are series.
template <class L>
[[gnu::always_inline]] inline typename L::D pose_error(typename L::D ex, typename L::D ey, typename L::D epsi, typename L::D c,
                                                       typename L::D s, const typename L::D* px, const typename L::D* py,
                                                       double series_below_rad) {
  using D = typename L::D;
  const D ux = c * ex + s * ey, uy = -s * ex + c * ey;
  const D a = epsi, a2 = a * a;
  D cm1 = a2 * (-1.0 / 2 + a2 * (1.0 / 24 + a2 * (-1.0 / 720 + a2 * (1.0 / 40320 + a2 * (-1.0 / 3628800 + a2 * (1.0 / 479001600))))));
  D sn = a * (1.0 + a2 * (-1.0 / 6 + a2 * (1.0 / 120 + a2 * (-1.0 / 5040 + a2 * (1.0 / 362880 + a2 * (-1.0 / 39916800))))));
  const typename L::M series = L::abs(a) <= series_below_rad;
  if (!L::all(series)) [[unlikely]]
    for (int i = 0; i < L::kLanes; ++i)
      if (!L::get(series, i)) {
        L::set(cm1, i, std::cos(L::get(a, i)) - 1.0);
        L::set(sn, i, std::sin(L::get(a, i)));
      }
  // The mean over the wheels of |(ux, uy) + (R(e_psi) - I) p_w|: each wheel's dx = ux + cm1 px - sn py and
  // dy = uy + sn px + cm1 py, the norms summed as (d0 + d2) + (d1 + d3), then times 0.25.
  return L::mean_contact_distance(ux, uy, cm1, sn, px, py);
}

// Eq. (12)'s last step: xi_c = J(psi)^T v, with (c, s) the cos and sin of the heading the controller sees.
template <class L>
[[gnu::always_inline]] inline void body_command(typename L::D c, typename L::D s, typename L::D v0, typename L::D v1,
                                                typename L::D& xc0, typename L::D& xc1) {
  xc0 = c * v0 + s * v1;
  xc1 = -s * v0 + c * v1;
}

// One wheel's actuator over a step (actuators.hpp, actuate): the command q through the lag (gain 1 - e^(-dt/tau)),
// the acceleration limit (dm_max = max_accel dt) and the speed clip lim; m is the motor speed, updated. rate and
// sat: where the limit acted, and where the motor ends at its speed limit (within saturation_factor = 1 - tol).
template <class L>
[[gnu::always_inline]] inline void actuate_wheel(typename L::D q, typename L::D& m, typename L::M lagged, typename L::D lag_gain,
                                                 typename L::M accel_limited, typename L::D dm_max, typename L::M speed_limited,
                                                 typename L::D lim, double saturation_factor, typename L::M& rate,
                                                 typename L::M& sat) {
  using D = typename L::D;
  D target = L::select(lagged, m + lag_gain * (q - m), q);
  const D dm = target - m;
  rate = accel_limited & (L::abs(dm) > dm_max);
  target = L::select(rate, m + L::copysign(dm_max, dm), target);
  target = L::select(target < -lim, -lim, L::select(lim < target, lim, target));  // std::clamp
  sat = speed_limited & (L::abs(target) >= lim * saturation_factor);
  m = target;
}

// The integrator's Euler step under the held body twist xi (integrator.hpp): eta += dt J(psi) xi.
template <class L>
[[gnu::always_inline]] inline void euler_step(typename L::D& x, typename L::D& y, typename L::D& psi, typename L::D xi0,
                                              typename L::D xi1, typename L::D xi2, typename L::D c, typename L::D s, double dt) {
  x = x + dt * (c * xi0 - s * xi1);
  y = y + dt * (s * xi0 + c * xi1);
  psi = psi + dt * xi2;
}

}  // namespace ftcsim::lanes

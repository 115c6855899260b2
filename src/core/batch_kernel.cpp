// Two variants of step() (simulate.hpp) with Euler over packs of kLanes cases in structure-of-arrays form: the
// fast path (Variant<true, ...>) and the sampled loop of a model with actuator limits or lag under a linear
// allocation (Variant<false, zero_order>), with the health stage and the sensors per sample on the noisy path.
// Compiled twice, FTCSIM_BATCH_ISA = portable (the x86-64 baseline) and avx2
// (-mavx2 -mfma), both with -ffp-contract=off: every operation is the scalar step's, in its order (the stages'
// arithmetic is lanes.hpp's, which step() runs on a double), so a lane equals step() bit for bit when the heading's sin and cos come from libm (GroupInput::libm_sincos), and the two
// builds equal each other bit for bit whichever sin and cos they use (docs/performance.md, "Batched simulation").
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ftcsim/core/batch_kernel.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // vectors passed by value are inlined; no ABI crosses this file
#include "ftcsim/core/lanes.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#ifndef FTCSIM_BATCH_ISA
#error "FTCSIM_BATCH_ISA names the instruction set this file is compiled for"
#endif
#define FTCSIM_BATCH_CAT2(a, b) a##_##b
#define FTCSIM_BATCH_CAT(a, b) FTCSIM_BATCH_CAT2(a, b)
#define FTCSIM_BATCH_FN(name) FTCSIM_BATCH_CAT(name, FTCSIM_BATCH_ISA)


namespace ftcsim::batch {
namespace {

constexpr int L = kLanes;
typedef double vd __attribute__((vector_size(L * 8)));
typedef std::int64_t vi __attribute__((vector_size(L * 8)));
typedef std::uint64_t vu __attribute__((vector_size(L * 8)));

using lanes::kPi;

[[gnu::always_inline]] inline vd splat(double x) { return vd{} + x; }
[[gnu::always_inline]] inline vd vabs(vd x) { return (vd)((vi)x & (vi{} + 0x7fffffffffffffffLL)); }
[[gnu::always_inline]] inline vd vmax(vd a, vd b) { return a < b ? b : a; }  // std::max(a, b)
static_assert(L == 4, "any() and vsqrt() are written for 4 lanes");
#if defined(__AVX__)
[[gnu::always_inline]] inline bool any(vi m) { return _mm256_movemask_pd((__m256d)m) != 0; }
[[gnu::always_inline]] inline vd vsqrt(vd x) { return (vd)_mm256_sqrt_pd((__m256d)x); }
#elif defined(__SSE2__)
[[gnu::always_inline]] inline bool any(vi m) {
  const __m128i lo = {m[0], m[1]}, hi = {m[2], m[3]};
  return _mm_movemask_pd(_mm_castsi128_pd(_mm_or_si128(lo, hi))) != 0;
}
[[gnu::always_inline]] inline vd vsqrt(vd x) {
  const __m128d lo = _mm_sqrt_pd(__m128d{x[0], x[1]}), hi = _mm_sqrt_pd(__m128d{x[2], x[3]});
  return vd{lo[0], lo[1], hi[0], hi[1]};
}
#else
[[gnu::always_inline]] inline bool any(vi m) { return ((m[0] | m[1]) | (m[2] | m[3])) != 0; }
[[gnu::always_inline]] inline vd vsqrt(vd x) {
  vd r{};
  for (int i = 0; i < L; ++i) r[i] = std::sqrt(x[i]);
  return r;
}
#endif
// (sqrt is correctly rounded in every form: each lane is std::sqrt's.)

// The lane type of the stages' arithmetic (lanes.hpp) for a pack: in this file's unnamed namespace, so that the
// portable and AVX2 builds each keep their own instantiations.
struct PackLane {
  using D = vd;
  using M = vi;
  static constexpr int kLanes = L;
  [[gnu::always_inline]] static D abs(D x) { return vabs(x); }
  [[gnu::always_inline]] static D copysign(D mag, D sgn) {
    return (vd)(((vi)mag & (vi{} + INT64_MAX)) | ((vi)sgn & (vi{} + INT64_MIN)));
  }
  [[gnu::always_inline]] static D select(M m, D a, D b) { return m ? a : b; }
  [[gnu::always_inline]] static bool all(M m) { return !any(~m); }
  static double get(D x, int i) { return x[i]; }
  static bool get(M m, int i) { return m[i] != 0; }
  static void set(D& x, int i, double v) { x[i] = v; }
  [[gnu::always_inline]] static D mean_contact_distance(D ux, D uy, D cm1, D sn, const D* px, const D* py) {
    D d[4];
    for (int w = 0; w < 4; ++w) {
      const D dx = ux + cm1 * px[w] - sn * py[w], dy = uy + sn * px[w] + cm1 * py[w];
      d[w] = vsqrt(dx * dx + dy * dy);
    }
    return 0.25 * ((d[0] + d[2]) + (d[1] + d[3]));  // Eigen's sum of an Array4d, in its order
  }
};
using Lane = PackLane;

[[gnu::always_inline]] inline vd wrap(vd a) { return lanes::wrap<Lane>(a); }

// sin and cos: Cody-Waite reduction by pi/2 in three parts (fdlibm's e_rem_pio2.c constants, exact products for
// |n| < 2^20), then fdlibm's k_sin.c and k_cos.c polynomials on [-pi/4, pi/4] (each within 1 ulp there).
// Lanes beyond sincos_max_rad, or not finite, take libm's values.
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - kPio2_1 - kPio2_2
constexpr double kRoundMagic = 6755399441055744.0;       // 1.5 * 2^52: x + it rounds x to an integer
constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                 S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                 C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

[[gnu::always_inline]] inline void sincos_poly(vd x, vd& s, vd& c, double max_rad) {
  const vd y = x * kTwoOverPi + kRoundMagic;
  const vd n = y - kRoundMagic;
  const vi q = (vi)y;  // the low bits of y's significand are n mod 4 (2^51 is a multiple of 4)
  const vd r = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_2t;
  const vd z = r * r;
  const vd sr = r + (z * r) * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  const vd hz = 0.5 * z, w = 1.0 - hz;
  const vd cr = w + (((1.0 - w) - hz) + z * (z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))));
  const vi odd = (q & 1) != 0;
  const vi sign_s = (q & 2) << 62, sign_c = ((q + 1) & 2) << 62;
  s = (vd)((vi)(odd ? cr : sr) ^ sign_s);
  c = (vd)((vi)(odd ? sr : cr) ^ sign_c);
  const vi out = ~(vabs(x) <= max_rad);  // also NaN
  if (any(out)) [[unlikely]]
    for (int i = 0; i < L; ++i)
      if (out[i]) {
        s[i] = std::sin(x[i]);
        c[i] = std::cos(x[i]);
      }
}

[[gnu::always_inline]] inline void sincos_libm(vd x, vd& s, vd& c) {
  for (int i = 0; i < L; ++i) {
    c[i] = std::cos(x[i]);
    s[i] = std::sin(x[i]);
  }
}

// xoshiro256** 1.0 (random.hpp's Rng::next) on one stream per lane: s[0..3] are its words.
[[gnu::always_inline]] inline vu rotl(vu x, int k) { return (x << k) | (x >> (64 - k)); }
[[gnu::always_inline]] inline vu xoshiro_next(vu* s) {
  const vu result = rotl(s[1] * 5, 7) * 9;
  const vu t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

// Rng::normal over lanes: Box-Muller, the cosine returned and the sine held for the next call. The lanes of a
// pack draw in step, so whether a normal is held is the same for all. log, sin and cos are libm's, lane by lane,
// so that every draw is the scalar stream's bit for bit; the rest (the 53-bit uniforms, sqrt) is exact.
struct NormalStream {
  vu s[4];
  vd spare;
  bool has_spare;
};
[[gnu::always_inline]] inline vd normal(NormalStream& g) {
  if (g.has_spare) {
    g.has_spare = false;
    return g.spare;
  }
  const vu a = xoshiro_next(g.s), b = xoshiro_next(g.s);
  const vd u1 = __builtin_convertvector((a >> 11) + 1, vd) * 0x1.0p-53;  // below 2^53 + 1: exact
  const vd u2 = __builtin_convertvector(b >> 11, vd) * 0x1.0p-53;
  vd lg{}, sn{}, cs{};
  const vd ang = (2.0 * kPi) * u2;
  for (int i = 0; i < L; ++i) lg[i] = std::log(u1[i]);
  const vd r = vsqrt(-2.0 * lg);
  for (int i = 0; i < L; ++i) {
    sn[i] = std::sin(ang[i]);
    cs[i] = std::cos(ang[i]);
  }
  g.spare = r * sn;
  g.has_spare = true;
  return r * cs;
}

// One pack's state: the fields of State the fast path moves, lane by lane.
struct Pack {
  vd x, y, psi;
  vd Kp0, Kp1, Kp2;
  vd px[4], py[4];
  vd A[12], M[9];
  vi exact;  // -1 where the lane's phase delivers xi = xi_c exactly (no shortfall to add)
  vi k_steady;
  vd sum[4], sumsq[4], maxabs[4], ss[4], last[4];
  vd pose_sum, pose_sumsq, pose_max, pose_ss, pose_last;
  vi n, ss_n;
  vd peak_cmd[4], peak_del[4];
  vd sf_sumsq[3], sf_max_sq;
  vd phase_peak[4];
  // The sampled loop: the phase's bounds, true health and known-dead wheels; the motors and their limits; B.
  vd qdot_max[4], lam[4];
  vi dead[4];
  vd m[4], max_speed[4], dm_max[4], lag_gain[4], B[12];
  vi scale, speed_limited, accel_limited, lagged;
  vi sat_steps[4], rate_steps[4], act_n;
  // The noisy path: stuck wheels; the encoders' angles, counts and streams.
  vi stuck[4];
  vd stuck_speed[4];
  vd enc_angle[4], enc_count[4], enc_tick, enc_noise;
  NormalStream enc_rng[4];
  // The pose sensor's sigmas and stream.
  vd pose_sigma_xy, pose_sigma_psi;
  NormalStream pose_rng;
  // Per lane: the next phase's first sample, the phase index, the last sample, and whether the lane is over.
  std::int64_t next_phase_k[L];
  int phase[L];
  std::int64_t steps[L];
  bool done[L];
  const LaneSetup* setup[L];
  int hook_lane[L];
};

void load_phase(Pack& p, int i, const PhaseData& ph) {
  for (int j = 0; j < 12; ++j) p.A[j][i] = ph.A[j];
  for (int j = 0; j < 9; ++j) p.M[j][i] = ph.M[j];
  p.exact[i] = ph.delivers_exactly ? -1 : 0;
  p.scale[i] = ph.scale ? -1 : 0;
  for (int w = 0; w < 4; ++w) {
    p.qdot_max[w][i] = ph.qdot_max[w];
    p.lam[w][i] = ph.lambda[w];
    p.dead[w][i] = ((ph.known_dead >> w) & 1u) ? -1 : 0;
    p.stuck[w][i] = ((ph.stuck >> w) & 1u) ? -1 : 0;
    p.stuck_speed[w][i] = ph.stuck_speed_rad_s[w];
  }
}

// pad: lanes that only fill the pack (copies of a real lane): never read, and never hooked.
void init_pack(Pack& p, const LaneSetup* const* lanes, const bool* pad) {
  std::memset(static_cast<void*>(&p), 0, sizeof(Pack));
  for (int i = 0; i < L; ++i) {
    const LaneSetup& ls = *lanes[i];
    p.setup[i] = &ls;
    p.x[i] = ls.eta0[0];
    p.y[i] = ls.eta0[1];
    p.psi[i] = ls.eta0[2];
    p.Kp0[i] = ls.Kp[0];
    p.Kp1[i] = ls.Kp[1];
    p.Kp2[i] = ls.Kp[2];
    for (int w = 0; w < 4; ++w) {
      p.px[w][i] = ls.px_m[w];
      p.py[w][i] = ls.py_m[w];
    }
    p.k_steady[i] = ls.k_steady_begin;
    p.phase[i] = 0;
    p.next_phase_k[i] = ls.n_phases > 1 ? ls.phases[1].k_begin : INT64_MAX;
    p.steps[i] = ls.steps;
    p.done[i] = pad[i];
    p.hook_lane[i] = ls.hook_lane;
    if (ls.hooked) {
      p.next_phase_k[i] = INT64_MAX;  // the health hook loads what the lane uses, from k = 0
      p.enc_tick[i] = ls.enc_tick_rad;
      p.enc_noise[i] = ls.enc_noise_rad_s;
      for (int w = 0; w < 4; ++w)
        for (int j = 0; j < 4; ++j) p.enc_rng[w].s[j][i] = ls.enc_rng[w][j];
      p.pose_sigma_xy[i] = ls.pose_noise_m;
      p.pose_sigma_psi[i] = ls.pose_noise_rad;
      for (int j = 0; j < 4; ++j) p.pose_rng.s[j][i] = ls.pose_rng[j];
    }
    p.speed_limited[i] = ls.speed_limited ? -1 : 0;
    p.accel_limited[i] = ls.accel_limited ? -1 : 0;
    p.lagged[i] = ls.lagged ? -1 : 0;
    for (int w = 0; w < 4; ++w) {
      p.max_speed[w][i] = ls.max_speed_rad_s[w];
      p.dm_max[w][i] = ls.dm_max_rad_s[w];
      p.lag_gain[w][i] = ls.lag_gain[w];
    }
    for (int j = 0; j < 12; ++j) p.B[j][i] = ls.B[j];
    load_phase(p, i, ls.phases[0]);
  }
}

// ActuationAccumulator::fold_phase for lane i.
void fold_phase(Pack& p, int i) {
  const PhaseData& ph = p.setup[i]->phases[p.phase[i]];
  for (int w = 0; w < 4; ++w) {
    const double v = ((ph.known_dead >> w) & 1u) ? 0.0 : p.phase_peak[w][i];
    p.peak_cmd[w][i] = p.peak_cmd[w][i] < v ? v : p.peak_cmd[w][i];
    const double d = p.phase_peak[w][i] * std::abs(ph.lambda[w]);
    p.peak_del[w][i] = p.peak_del[w][i] < d ? d : p.peak_del[w][i];
  }
}

void snapshot(const Pack& p, int i, std::int64_t k, bool diverged, LaneResult& o) {
  o.eta[0] = p.x[i];
  o.eta[1] = p.y[i];
  o.eta[2] = p.psi[i];
  o.k = k;
  o.phase = p.phase[i];
  for (int j = 0; j < 4; ++j) {
    o.sum[j] = p.sum[j][i];
    o.sumsq[j] = p.sumsq[j][i];
    o.maxabs[j] = p.maxabs[j][i];
    o.ss_sum_abs[j] = p.ss[j][i];
    o.last[j] = p.last[j][i];
    o.peak_cmd[j] = p.peak_cmd[j][i];
    o.peak_del[j] = p.peak_del[j][i];
    o.phase_peak_cmd[j] = p.phase_peak[j][i];
  }
  o.pose_sum = p.pose_sum[i];
  o.pose_sumsq = p.pose_sumsq[i];
  o.pose_max = p.pose_max[i];
  o.pose_ss_sum = p.pose_ss[i];
  o.pose_last = p.pose_last[i];
  o.n = p.n[i];
  o.ss_n = p.ss_n[i];
  for (int j = 0; j < 3; ++j) o.sf_sumsq[j] = p.sf_sumsq[j][i];
  o.sf_max_sq = p.sf_max_sq[i];
  for (int w = 0; w < 4; ++w) {
    o.m[w] = p.m[w][i];
    o.sat_steps[w] = p.sat_steps[w][i];
    o.rate_steps[w] = p.rate_steps[w][i];
  }
  o.act_n = p.act_n[i];
  o.diverged = diverged;
  o.fail_step = diverged ? k : -1;
}

// The next sample at which a lane of the pack changes phase or ends.
std::int64_t pack_next_event(const Pack& p) {
  std::int64_t k = INT64_MAX;
  for (int i = 0; i < L; ++i) {
    k = p.next_phase_k[i] < k ? p.next_phase_k[i] : k;
    if (!p.done[i]) k = p.steps[i] < k ? p.steps[i] : k;
  }
  return k;
}

// Samples k0..k1-1 of one pack; ref holds their reference. Each line is the scalar step's (simulate.hpp).
// kSampled: the sampled loop's allocator, actuators and plant (the general variant of step() for a lane with
// actuator limits or lag) in place of the linear map. kNoisy (with kSampled): the health stage per sample and the
// detector in the group's hooks, the encoders here.
template <bool kSampled, bool kNoisy>
[[gnu::always_inline]] inline void run_pack(Pack& p, const GroupInput& in, std::int64_t k0, std::int64_t k1,
                                            const double* ref, LaneResult* const* out) {
  const double dt = in.dt_s;
  std::int64_t next_event = pack_next_event(p);
  PhaseData loaded;  // the noisy path: what the health hook hands over (out of the loop: it is 300 bytes)
  for (std::int64_t k = k0; k < k1; ++k) {
    const bool event = k == next_event;
    // Health: a lane whose next phase begins here folds the last one's peak and loads the new phase.
    for (int i = 0; event && i < L; ++i)
      if (k == p.next_phase_k[i]) {
        if (!kSampled) {
          fold_phase(p, i);
          for (int w = 0; w < 4; ++w) p.phase_peak[w][i] = 0.0;
        }
        const LaneSetup& ls = *p.setup[i];
        const int ph = ++p.phase[i];
        p.next_phase_k[i] = ph + 1 < ls.n_phases ? ls.phases[ph + 1].k_begin : INT64_MAX;
        load_phase(p, i, ls.phases[ph]);
      }
    if constexpr (kNoisy)
      for (int i = 0; i < L; ++i) {
        if (p.done[i]) continue;
        const int h = in.health(in.hook_ctx, p.hook_lane[i], k, &loaded);
        if (h > 0) {
          load_phase(p, i, loaded);
        } else if (h < 0) [[unlikely]] {
          out[i]->left = true;
          p.done[i] = true;
        }
      }
    vd c{}, s{};
    if (in.libm_sincos)
      sincos_libm(p.psi, s, c);
    else
      sincos_poly(p.psi, s, c, in.sincos_max_rad);

    // Reference and tracking error.
    const double* r = ref + (k - k0) * 6;
    const vd e0 = r[0] - p.x, e1 = r[1] - p.y, e2 = wrap(r[2] - p.psi);
    const vd e3 = vsqrt(e0 * e0 + e1 * e1);
    // The pose error (metrics.hpp, pose_error_m), and ErrorAccumulator::add (one case keeps its sums as Eigen's
    // Array4d, which it adds in pairs: written out here).
    const vd pose = lanes::pose_error<Lane>(e0, e1, e2, c, s, p.px, p.py, in.pose_series_below_rad);
    const vd e[4] = {e0, e1, e2, e3};
    const vi steady = (vi{} + k) >= p.k_steady;
    for (int j = 0; j < 4; ++j) {
      const vd aj = vabs(e[j]);
      p.sum[j] += e[j];
      p.sumsq[j] += e[j] * e[j];
      p.maxabs[j] = vmax(p.maxabs[j], aj);
      p.ss[j] = steady ? p.ss[j] + aj : p.ss[j];
      p.last[j] = e[j];
    }
    p.pose_sum += pose;
    p.pose_sumsq += pose * pose;
    p.pose_max = vmax(p.pose_max, pose);
    p.pose_ss = steady ? p.pose_ss + pose : p.pose_ss;
    p.ss_n -= steady;  // steady is -1 where true
    p.pose_last = pose;
    p.n += 1;
    // A lane whose error passed the bound ends here, before its command (as step() returns); it is then stepped
    // on, masked (nothing reads it), from a finite pose.
    const vi failed = ~(e3 <= in.diverged_error_m);
    if (any(failed)) [[unlikely]]
      for (int i = 0; i < L; ++i)
        if (failed[i] && !p.done[i]) {
          snapshot(p, i, k, true, *out[i]);
          p.done[i] = true;
        }

    // The pose sensor (measure_pose: x, y, psi drawn in that order): the control law sees the measured pose and
    // libm's sin and cos of its heading, as step() does; the plant moves with the true one.
    vd ce0 = e0, ce1 = e1, ce2 = e2, cm = c, sm = s;  // the error and heading the control law sees
    if constexpr (kNoisy)
      if (p.setup[0]->pose_noise) {
        const vd nx = normal(p.pose_rng);
        const vd ny = normal(p.pose_rng);
        const vd npsi = normal(p.pose_rng);
        const vd xm = p.x + p.pose_sigma_xy * nx, ym = p.y + p.pose_sigma_xy * ny, psim = p.psi + p.pose_sigma_psi * npsi;
        for (int i = 0; i < L; ++i) {
          cm[i] = std::cos(psim[i]);
          sm[i] = std::sin(psim[i]);
        }
        ce0 = r[0] - xm;
        ce1 = r[1] - ym;
        ce2 = wrap(r[2] - psim);
      }

    // Control law, eq. (12), with the trajectory's heading (no LOS in a batch).
    const vd v0 = r[3] + p.Kp0 * ce0, v1 = r[4] + p.Kp1 * ce1, v2 = r[5] + p.Kp2 * ce2;
    vd xc0, xc1;
    lanes::body_command<Lane>(cm, sm, v0, v1, xc0, xc1);
    const vd xc2 = v2;
    vd xi0, xi1, xi2;
    if constexpr (!kSampled) {
      // The linear map of the phase: qdot = A xi_c, xi = B H A xi_c = M xi_c.
      for (int w = 0; w < 4; ++w) {
        const vd q = p.A[3 * w] * xc0 + p.A[3 * w + 1] * xc1 + p.A[3 * w + 2] * xc2;
        p.phase_peak[w] = vmax(p.phase_peak[w], vabs(q));
      }
      xi0 = p.M[0] * xc0 + p.M[1] * xc1 + p.M[2] * xc2;
      xi1 = p.M[3] * xc0 + p.M[4] * xc1 + p.M[5] * xc2;
      xi2 = p.M[6] * xc0 + (p.M[7] * xc1 + p.M[8] * xc2);  // Eigen's order for the last row of a 3 x 3 product
      if (any(~p.exact)) [[unlikely]] {
        const vd d0 = xc0 - xi0, d1 = xc1 - xi1, d2 = xc2 - xi2;
        const vd q0 = d0 * d0, q1 = d1 * d1, q2 = d2 * d2;
        const vi add = ~p.exact;
        p.sf_sumsq[0] = add ? p.sf_sumsq[0] + q0 : p.sf_sumsq[0];
        p.sf_sumsq[1] = add ? p.sf_sumsq[1] + q1 : p.sf_sumsq[1];
        p.sf_sumsq[2] = add ? p.sf_sumsq[2] + q2 : p.sf_sumsq[2];
        p.sf_max_sq = add ? vmax(p.sf_max_sq, (q0 + q1) + q2) : p.sf_max_sq;
      }
    } else {
      // allocate(): qdot = A xi_c, scaled into the bounds where desaturation is scale (scale_to_limits).
      vd q[4];
      vd ratio = splat(0.0);
      for (int w = 0; w < 4; ++w) {
        q[w] = p.A[3 * w] * xc0 + p.A[3 * w + 1] * xc1 + p.A[3 * w + 2] * xc2;
        ratio = q[w] != 0.0 ? vmax(ratio, vabs(q[w]) / p.qdot_max[w]) : ratio;
      }
      const vi scaled = p.scale & (ratio > 1.0);
      if (any(scaled)) [[unlikely]]
        for (int w = 0; w < 4; ++w) q[w] = scaled ? q[w] / ratio : q[w];
      // actuate(): the lag, the acceleration limit, the speed clip; omega = lambda m.
      vd om[4];
      vi sat[4], rate[4];
      for (int w = 0; w < 4; ++w) {
        lanes::actuate_wheel<Lane>(q[w], p.m[w], p.lagged, p.lag_gain[w], p.accel_limited, p.dm_max[w], p.speed_limited,
                                   p.max_speed[w], in.saturation_factor, rate[w], sat[w]);
        om[w] = p.lam[w] * p.m[w];
        if constexpr (kNoisy) om[w] = p.stuck[w] ? p.stuck_speed[w] : om[w];  // a stuck wheel ignores its motor
      }
      if constexpr (kNoisy) {
        // measure_wheels (sensors.hpp), then the detector of each live lane.
        const LaneSetup& ls0 = *p.setup[0];
        vd y[4];
        for (int w = 0; w < 4; ++w) {
          y[w] = om[w];
          if (!ls0.encoders) continue;
          p.enc_angle[w] += om[w] * dt;
          if (ls0.enc_ticks) {
            const vd turns = p.enc_angle[w] / p.enc_tick;
            vd cnt{};
            for (int i = 0; i < L; ++i) cnt[i] = std::floor(turns[i]);
            y[w] = (cnt - p.enc_count[w]) * p.enc_tick / dt;
            p.enc_count[w] = cnt;
          }
          if (ls0.enc_noise) y[w] += p.enc_noise * normal(p.enc_rng[w]);
        }
        for (int i = 0; i < L; ++i) {
          if (p.done[i]) continue;
          const double mi[4] = {p.m[0][i], p.m[1][i], p.m[2][i], p.m[3][i]};
          const double yi[4] = {y[0][i], y[1][i], y[2][i], y[3][i]};
          in.detect(in.hook_ctx, p.hook_lane[i], k, mi, yi);
        }
      }
      // The plant: xi = B omega, in Eigen's order for a 3 x 4 product.
      xi0 = ((p.B[0] * om[0] + p.B[1] * om[1]) + p.B[2] * om[2]) + p.B[3] * om[3];
      xi1 = ((p.B[4] * om[0] + p.B[5] * om[1]) + p.B[6] * om[2]) + p.B[7] * om[3];
      xi2 = (p.B[8] * om[0] + p.B[9] * om[1]) + (p.B[10] * om[2] + p.B[11] * om[3]);
      // ActuationAccumulator::add, and below add_flags (not at the last sample).
      for (int w = 0; w < 4; ++w) {
        p.peak_cmd[w] = vmax(p.peak_cmd[w], p.dead[w] ? splat(0.0) : vabs(q[w]));
        p.peak_del[w] = vmax(p.peak_del[w], vabs(om[w]));
      }
      const vd d0 = xc0 - xi0, d1 = xc1 - xi1, d2 = xc2 - xi2;
      const vd q0 = d0 * d0, q1 = d1 * d1, q2 = d2 * d2;
      p.sf_sumsq[0] += q0;
      p.sf_sumsq[1] += q1;
      p.sf_sumsq[2] += q2;
      p.sf_max_sq = vmax(p.sf_max_sq, (q0 + q1) + q2);
      p.act_n += 1;
      for (int i = 0; event && i < L; ++i)
        if (k == p.steps[i] && !p.done[i]) {
          snapshot(p, i, k, false, *out[i]);
          p.done[i] = true;
        }
      for (int w = 0; w < 4; ++w) {
        p.sat_steps[w] -= sat[w] & ~p.dead[w];  // a mask is -1 where true
        p.rate_steps[w] -= rate[w];
      }
    }
    // A lane ends at its last sample (and is stepped on, masked).
    for (int i = 0; event && i < L; ++i)
      if (k == p.steps[i] && !p.done[i]) {
        snapshot(p, i, k, false, *out[i]);
        p.done[i] = true;
      }
    if (event) [[unlikely]] next_event = pack_next_event(p);

    // Integrator: Euler under the held twist.
    lanes::euler_step<Lane>(p.x, p.y, p.psi, xi0, xi1, xi2, c, s, dt);
    const vi bad = ~(((vabs(p.x) + vabs(p.y)) + vabs(p.psi)) <= in.diverged_state) | failed;
    if (any(bad)) [[unlikely]]
      for (int i = 0; i < L; ++i) {
        if (!bad[i]) continue;
        if (!p.done[i]) {
          snapshot(p, i, k + 1, true, *out[i]);
          p.done[i] = true;
        }
        p.x[i] = r[0];
        p.y[i] = r[1];
        p.psi[i] = r[2];
      }
  }
}

constexpr std::int64_t kBlockSteps = 512;  // samples of reference computed at a time (6 doubles each)

void run_group(const GroupInput& in, LaneResult* out) {
  const int n_packs = (in.n_lanes + L - 1) / L;
  std::vector<Pack> packs(static_cast<std::size_t>(n_packs));
  std::vector<LaneResult> spare(L);  // results of the padding lanes, discarded
  std::vector<LaneResult*> outs(static_cast<std::size_t>(n_packs) * L);
  std::int64_t last_k = 0;
  for (int pk = 0; pk < n_packs; ++pk) {
    const LaneSetup* lanes[L];
    bool pad[L];
    for (int i = 0; i < L; ++i) {
      const int lane = pk * L + i;
      const bool real = lane < in.n_lanes;
      lanes[i] = &in.lanes[real ? lane : in.n_lanes - 1];
      pad[i] = !real;
      outs[static_cast<std::size_t>(lane)] = real ? &out[lane] : &spare[static_cast<std::size_t>(i)];
    }
    init_pack(packs[static_cast<std::size_t>(pk)], lanes, pad);
    for (int i = 0; i < L; ++i) last_k = lanes[i]->steps > last_k ? lanes[i]->steps : last_k;
  }
  std::vector<double> ref(static_cast<std::size_t>(kBlockSteps) * 6);
  for (std::int64_t k0 = 0; k0 <= last_k; k0 += kBlockSteps) {
    const std::int64_t k1 = k0 + kBlockSteps <= last_k + 1 ? k0 + kBlockSteps : last_k + 1;
    in.fill(in.fill_ctx, k0, k1, ref.data());
    for (int pk = 0; pk < n_packs; ++pk) {
      Pack& p = packs[static_cast<std::size_t>(pk)];
      bool live = false;
      for (int i = 0; i < L; ++i) live = live || !p.done[i];
      if (!live) continue;
      LaneResult* const* o = &outs[static_cast<std::size_t>(pk) * L];
      if (in.lanes[0].hooked)
        run_pack<true, true>(p, in, k0, k1, ref.data(), o);
      else if (in.lanes[0].sampled)
        run_pack<true, false>(p, in, k0, k1, ref.data(), o);
      else
        run_pack<false, false>(p, in, k0, k1, ref.data(), o);
    }
  }
}

}  // namespace

void FTCSIM_BATCH_FN(run_group)(const GroupInput& in, LaneResult* out) { run_group(in, out); }

void FTCSIM_BATCH_FN(sincos)(const double* x, int n, double* s, double* c, double sincos_max_rad) {
  for (int i0 = 0; i0 < n; i0 += L) {
    vd v{};
    for (int i = 0; i < L && i0 + i < n; ++i) v[i] = x[i0 + i];
    vd sv, cv;
    sincos_poly(v, sv, cv, sincos_max_rad);
    for (int i = 0; i < L && i0 + i < n; ++i) {
      s[i0 + i] = sv[i];
      c[i0 + i] = cv[i];
    }
  }
}

}  // namespace ftcsim::batch

// The batch kernel's interface (src/core/batch.cpp <-> src/core/batch_kernel.cpp; batch.hpp is the API): plain
// data, no Eigen, because the kernel is compiled once per instruction set and shares no inline code with the rest
// of the core but lanes.hpp's templates, which it instantiates on its own lane type.
#pragma once
#include <cstdint>

namespace ftcsim::batch {

// Lanes per pack: one 256-bit register of doubles on AVX2, two SSE2 registers on the portable path.
inline constexpr int kLanes = 4;

// One precomputed phase of a lane (Model::phases): the linear map xi = M xi_c, qdot = A xi_c, row-major.
struct PhaseData {
  std::int64_t k_begin{0};
  double A[12]{};  // 4 x 3
  double M[9]{};   // 3 x 3
  double lambda[4]{};
  double qdot_max[4]{};  // the allocation's bounds, and whether it scales into them (the sampled loop)
  bool scale{false};
  unsigned known_dead{0};
  bool delivers_exactly{true};
  unsigned stuck{0};  // bit w: wheel w turns at stuck_speed whatever its motor does (health per sample)
  double stuck_speed_rad_s[4]{};
};

// One case: what its model gives the fast path.
struct LaneSetup {
  double eta0[3]{};
  double Kp[3]{};
  double px_m[4]{}, py_m[4]{};  // contact points, for the pose error
  std::int64_t steps{0};        // N: samples 0..N
  std::int64_t k_steady_begin{0};
  const PhaseData* phases{nullptr};
  int n_phases{0};
  // The sampled loop (actuator limits or lag: allocate and actuate at every sample); its actuators and B.
  bool sampled{false};
  bool speed_limited{false}, accel_limited{false}, lagged{false};
  double max_speed_rad_s[4]{}, dm_max_rad_s[4]{}, lag_gain[4]{};  // dm_max = max_accel dt
  double B[12]{};  // 3 x 4, row-major
  // The noisy path (health per sample, sampled loop): the health stage and the detector run per lane in the
  // group's hooks, on the lane's own State (hook_lane names it); the encoders run here, over lanes, on the same
  // random streams as measure_wheels (sensors.hpp). Every lane of a group has the same flags below.
  bool hooked{false};
  int hook_lane{0};
  bool encoders{false};  // sensors: the encoders measure (else the detector sees nothing new)
  bool enc_ticks{false}, enc_noise{false};  // counted in ticks; Gaussian noise added
  double enc_tick_rad{0}, enc_noise_rad_s{0};
  std::uint64_t enc_rng[4][4]{};  // per wheel, the xoshiro256** words of its stream at k = 0
  // The pose sensor (measure_pose): the control law sees the pose plus noise; its stream's words at k = 0.
  bool pose_noise{false};
  double pose_noise_m{0}, pose_noise_rad{0};
  std::uint64_t pose_rng[4]{};
};

// The parts of State the fast path changes, at the lane's end (its last sample, or the sample it diverged at).
struct LaneResult {
  double eta[3]{};
  std::int64_t k{0};
  int phase{0};
  double sum[4]{}, sumsq[4]{}, maxabs[4]{}, ss_sum_abs[4]{}, last[4]{};
  double pose_sum{0}, pose_sumsq{0}, pose_max{0}, pose_ss_sum{0}, pose_last{0};
  std::int64_t n{0}, ss_n{0};
  double peak_cmd[4]{}, peak_del[4]{};
  double sf_sumsq[3]{}, sf_max_sq{0};
  double phase_peak_cmd[4]{};
  double m[4]{};  // the sampled loop: motor speeds, and steps saturated and rate-limited per wheel
  std::int64_t sat_steps[4]{}, rate_steps[4]{}, act_n{0};
  bool diverged{false};
  std::int64_t fail_step{-1};
  bool left{false};  // a hook took the lane out of the batch (a stage the kernel does not have): run it alone
};

// The reference at samples k0..k1-1, six doubles each (eta_d, eta_d_dot), shared by every lane of the group.
using FillReference = void (*)(const void* ctx, std::int64_t k0, std::int64_t k1, double* out);
// The noisy path's hooks. The health stage at sample k: 0, unchanged; 1, ph holds the lane's new allocation, true
// health and stuck wheels; -1, the lane leaves the batch. The detector after the encoders: motor speeds m and the
// measurement y, 4 each.
using HealthHook = int (*)(void* ctx, int lane, std::int64_t k, PhaseData* ph);
using DetectHook = void (*)(void* ctx, int lane, std::int64_t k, const double* m, const double* y);

struct GroupInput {
  int n_lanes{0};
  const LaneSetup* lanes{nullptr};
  double dt_s{0};
  FillReference fill{nullptr};
  const void* fill_ctx{nullptr};
  HealthHook health{nullptr};
  DetectHook detect{nullptr};
  void* hook_ctx{nullptr};
  bool libm_sincos{false};  // the heading's sin and cos from libm (bit-identical to step()) instead of the polynomial
  // The thresholds of constants.hpp, passed in so that this kernel includes nothing of the core.
  double sincos_max_rad{0}, pose_series_below_rad{0}, diverged_error_m{0}, diverged_state{0};
  double saturation_factor{0};  // 1 - kSaturationRelTol
};

// Runs every lane to its end; out has n_lanes entries. One per instruction set, same results bit for bit.
void run_group_portable(const GroupInput& in, LaneResult* out);
void run_group_avx2(const GroupInput& in, LaneResult* out);

// The kernel's sine and cosine of n values (tests: its error against libm).
void sincos_portable(const double* x, int n, double* s, double* c, double sincos_max_rad);
void sincos_avx2(const double* x, int n, double* s, double* c, double sincos_max_rad);

}  // namespace ftcsim::batch

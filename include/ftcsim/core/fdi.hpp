// Fault detection, isolation and estimation (docs/fdi.md): per wheel, a two-sided CUSUM (Page 1954) on the
// normalised encoder residual raises the alarm and isolates the wheel; a recursive least-squares estimate of
// lambda with forgetting, gated on excitation, gives the health the allocator then uses.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

// Defaults and their reasoning: docs/fdi.md.
struct FdiParams {
  double cusum_drift{limits::kFdiDefaultDrift};                      // kappa [residual sigmas per sample]
  double cusum_threshold{limits::kFdiDefaultThreshold};              // h [residual sigmas]
  double forgetting{limits::kFdiDefaultForgetting};                  // mu of the RLS, per sample [-]
  double min_excitation_rad_s{limits::kFdiDefaultMinExcitation_rad_s};  // RLS updates while |m_i| >= this
  double hysteresis{limits::kFdiDefaultHysteresis};  // Hhat_i follows lambda_hat_i past this difference [-]
  double hold_s{limits::kFdiDefaultHold_s};          // and at least this long after its last change [s]
  double dead_health{limits::kFdiDefaultDeadHealth};  // an estimate below this: a dead wheel, Hhat_i = 0 [-]
  // The speed residual is taken over windows of this length, its mean command against its mean measured speed
  // [s]; absent: default_fdi_window_s (sensors.hpp). The drift and threshold then count windows; the forgetting
  // stays per sample (mu^W per window of W samples).
  std::optional<double> window_s;
};

struct FdiAlarm {
  int wheel{0};
  std::int64_t k{0};  // sample at which the alarm is known (the end of the step that raised it)
};

// Per-wheel detector and estimator state.
struct FdiWheel {
  double g_pos{0.0}, g_neg{0.0};  // CUSUM statistics [sigmas]
  // Sums of m^2 and m omega_meas since each statistic last left 0: the least-squares estimate from the
  // change point Page's CUSUM implies.
  double smm_pos{0.0}, smw_pos{0.0}, smm_neg{0.0}, smw_neg{0.0};
  double lambda_hat{1.0};  // RLS estimate, in [0, 1]
  double P{limits::kFdiInitialCovariance};           // RLS covariance [1/(rad/s)^2]
  bool alarmed{false};     // an alarm was raised on this wheel: Hhat_i follows lambda_hat_i
  bool pending{false};     // alarmed, and waiting for a confident estimate before Hhat_i changes
  std::int64_t last_change_k{0};
  // The lock test (dynamic plant): low-passed torque balance and wheel speed, and whether it has fired.
  double u_f{0.0};   // LPF of tau_meas - b_w omega_meas [N m]
  double w_f{0.0};   // LPF of omega_meas [rad/s]
  bool locked{false};
};

struct FdiState {
  std::array<FdiWheel, kWheels> wheel;
  Vec4 Hhat{Vec4::Ones()};  // the health the allocator uses
  // The health the residual assumes: Hhat on the kinematic plant; on the dynamic plant the torque health, of which
  // the allocator is told only whether it is 0 (docs/fdi.md, "On the dynamic plant").
  Vec4 known{Vec4::Ones()};
  std::vector<FdiAlarm> alarms;
  std::int64_t alarm_count{0};
  std::int64_t rejected_updates{0};  // Hhat updates refused: they would leave fewer than two working wheels
  double cusum(int w) const { return wheel[w].g_pos > wheel[w].g_neg ? wheel[w].g_pos : wheel[w].g_neg; }
};

// What a residual channel measures and how its health reaches the allocator.
enum class FdiChannel {
  speed,   // kinematic plant: y = lambda m in wheel speed [rad/s]; Hhat = the estimate
  torque,  // dynamic plant: y = lambda m in motor torque [N m]; Hhat = 0 for a dead wheel, else 1
};

// One measurement: m is what the controller's model expects before the health (the motor speed on the kinematic
// plant, which is exact there [rad/s]; the PI loop's torque request on the dynamic plant [N m]), y what was measured
// (encoder speed or motor current), sigma the residual's standard deviation, min_excitation the |m| below which
// the RLS does not update, valid: bit w clear skips wheel w this sample (a request at the motor's limit, whose
// delivered torque the model does not know). B is the forward kinematics, k_end the sample at which the
// measurement arrives. Updates s.known and s.Hhat (never to fewer than two working wheels, nor to
// rank(B Hhat) < 2). Returns the alarms raised (bit w: wheel w).
unsigned fdi_update(const FdiParams& prm, FdiChannel channel, double sigma, double min_excitation, double dt_s,
                    const Mat34& B, const Vec4& m, const Vec4& y, unsigned valid, std::int64_t k_end, FdiState& s);

// The lock test of the dynamic plant: a wheel's torque balance J_w omega' = tau - b_w omega - a cos(gamma) f leaves
// the contact torque a cos(gamma) f, which no floor makes larger than a cos(gamma) mu N. traction_Nm is that
// bound times kFdiTractionMargin, per wheel.
struct FdiLockModel {
  double Jw_kgm2{0}, bw_Nms{0};
  Vec4 traction_Nm{Vec4::Zero()};
};

// One sample of the lock test on the measured torques and speeds: a wheel whose low-passed unexplained torque
// exceeds its traction bound is declared locked (Hhat_i = 0, known_i = 0). Returns the alarms raised.
unsigned fdi_lock_update(const FdiLockModel& lm, double dt_s, const Mat34& B, const Vec4& tau_meas,
                         const Vec4& omega_meas, std::int64_t k_end, FdiState& s);

}  // namespace ftcsim

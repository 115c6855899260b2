#include "ftcsim/core/fdi.hpp"

#include <algorithm>
#include <cmath>

#include "ftcsim/core/kinematics.hpp"

namespace ftcsim {

namespace {

double snap(const FdiParams& prm, double lambda) { return lambda < prm.dead_health ? 0.0 : lambda; }

// A proposed Hhat stays inside the model's scope (health_scope).
bool acceptable(const Mat34& B, const Vec4& H) { return health_scope(B, H) == HealthScope::ok; }

// The health the allocator is told for a known health on this channel.
Vec4 allocation_health(FdiChannel ch, const Vec4& known) {
  if (ch == FdiChannel::speed) return known;
  return (known.array() > 0.0).cast<double>().matrix();
}

// Makes wheel i's known health `value` (and Hhat what it implies) unless the allocation would leave the model's scope.
bool set_known(const Mat34& B, FdiChannel ch, int i, double value, FdiState& s) {
  Vec4 known = s.known;
  known(i) = value;
  const Vec4 H = allocation_health(ch, known);
  if (H != s.Hhat && !acceptable(B, H)) return false;
  s.known = known;
  s.Hhat = H;
  return true;
}

void record_alarm(int i, std::int64_t k_end, FdiState& s) {
  ++s.alarm_count;
  if (s.alarms.size() < limits::kFdiMaxStoredAlarms) s.alarms.push_back({i, k_end});
}

}  // namespace

unsigned fdi_update(const FdiParams& prm, FdiChannel channel, double sigma, double min_excitation, double dt_s,
                    const Mat34& B, const Vec4& m, const Vec4& y, unsigned valid, std::int64_t k_end, FdiState& s) {
  unsigned raised = 0;
  const std::int64_t hold_steps = static_cast<std::int64_t>(std::ceil(prm.hold_s / dt_s - limits::kOnsetSlack_steps));
  for (int i = 0; i < kWheels; ++i) {
    FdiWheel& w = s.wheel[i];
    if (!((valid >> i) & 1u) || w.locked) continue;
    const double mi = m(i), yi = y(i);
    // Residual r = (known m - y) / sigma, N(0, 1) while known = lambda.
    const double r = (s.known(i) * mi - yi) / sigma;
    // While an alarm waits for a confident estimate the residual is known to be biased: no new alarm.
    w.g_pos = w.pending ? 0.0 : std::max(0.0, w.g_pos + r - prm.cusum_drift);
    w.g_neg = w.pending ? 0.0 : std::max(0.0, w.g_neg - r - prm.cusum_drift);
    if (w.g_pos > 0) {
      w.smm_pos += mi * mi;
      w.smw_pos += mi * yi;
    } else {
      w.smm_pos = w.smw_pos = 0.0;
    }
    if (w.g_neg > 0) {
      w.smm_neg += mi * mi;
      w.smw_neg += mi * yi;
    } else {
      w.smm_neg = w.smw_neg = 0.0;
    }
    // RLS with forgetting mu on y = lambda m, only with enough excitation.
    if (std::abs(mi) >= min_excitation) {
      const double K = w.P * mi / (prm.forgetting + mi * w.P * mi);
      w.lambda_hat = std::clamp(w.lambda_hat + K * (yi - w.lambda_hat * mi), 0.0, 1.0);
      w.P = (w.P - K * mi * w.P) / prm.forgetting;
    }
    const bool up = w.g_pos > prm.cusum_threshold, down = w.g_neg > prm.cusum_threshold;
    if (up || down) {
      // Restart the estimate from the change point: least squares over the samples since the statistic left 0.
      const double smm = up ? w.smm_pos : w.smm_neg, smw = up ? w.smw_pos : w.smw_neg;
      const double min_info = min_excitation * min_excitation;
      w.lambda_hat = smm >= min_info ? std::clamp(smw / smm, 0.0, 1.0) : 0.0;
      w.P = smm >= min_info ? 1.0 / smm : limits::kFdiInitialCovariance;
      w.g_pos = w.g_neg = 0.0;
      w.smm_pos = w.smw_pos = w.smm_neg = w.smw_neg = 0.0;
      w.alarmed = true;
      w.pending = true;
      raised |= 1u << i;
      record_alarm(i, k_end, s);
    }
    // The known health takes the estimate once its standard error sigma sqrt(P) is below a fraction of the
    // dead-wheel level (at once for a large, fast wheel), then follows it with the hysteresis and the hold.
    const bool confident = sigma * std::sqrt(w.P) < limits::kFdiConfidentFraction * prm.dead_health;
    const bool due = w.pending ? confident
                               : w.alarmed && k_end - w.last_change_k >= hold_steps &&
                                     std::abs(w.lambda_hat - s.known(i)) > prm.hysteresis;
    if (!due) continue;
    const double proposed = snap(prm, w.lambda_hat);
    w.pending = false;
    w.last_change_k = k_end;
    if (proposed == s.known(i)) continue;
    if (set_known(B, channel, i, proposed, s)) {
      // A wheel declared dead is no longer commanded, so no later sample can refine its estimate: it is 0.
      if (proposed == 0.0) w.lambda_hat = 0.0;
    } else {
      ++s.rejected_updates;  // retried after another hold
    }
  }
  return raised;
}

unsigned fdi_lock_update(const FdiLockModel& lm, double dt_s, const Mat34& B, const Vec4& tau_meas,
                         const Vec4& omega_meas, std::int64_t k_end, FdiState& s) {
  unsigned raised = 0;
  const double T = limits::kFdiLockWindow_s;
  const double alpha = dt_s / (T + dt_s);  // backward-Euler low pass of time constant T
  for (int i = 0; i < kWheels; ++i) {
    FdiWheel& w = s.wheel[i];
    w.u_f += alpha * (tau_meas(i) - lm.bw_Nms * omega_meas(i) - w.u_f);
    w.w_f += alpha * (omega_meas(i) - w.w_f);
    if (w.locked || s.known(i) == 0.0) continue;  // a wheel known dead is not commanded: nothing to test
    // The low-passed J_w omega' is (J_w / T) (omega - LPF(omega)), so no speed is differentiated.
    const double unexplained_Nm = w.u_f - lm.Jw_kgm2 / T * (omega_meas(i) - w.w_f);
    if (!(std::abs(unexplained_Nm) > lm.traction_Nm(i))) continue;
    w.locked = true;
    w.alarmed = true;
    w.pending = false;
    w.g_pos = w.g_neg = 0.0;
    w.lambda_hat = 0.0;
    raised |= 1u << i;
    record_alarm(i, k_end, s);
    w.last_change_k = k_end;
    if (!set_known(B, FdiChannel::torque, i, 0.0, s)) ++s.rejected_updates;
  }
  return raised;
}

}  // namespace ftcsim

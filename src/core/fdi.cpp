#include "ftcsim/core/fdi.hpp"

#include <algorithm>
#include <cmath>

#include "ftcsim/core/kinematics.hpp"

namespace ftcsim {

namespace {

double snap(const FdiParams& prm, double lambda) { return lambda < prm.dead_health ? 0.0 : lambda; }

// A proposed Hhat stays inside the model's scope (health_scope).
bool acceptable(const Mat34& B, const Vec4& H) { return health_scope(B, H) == HealthScope::ok; }

}  // namespace

unsigned fdi_update(const FdiParams& prm, double sigma, double dt_s, const Mat34& B, const Vec4& m, const Vec4& omega_meas,
                std::int64_t k_end, FdiState& s) {
  unsigned raised = 0;
  const std::int64_t hold_steps = static_cast<std::int64_t>(std::ceil(prm.hold_s / dt_s - limits::kOnsetSlack_steps));
  for (int i = 0; i < kWheels; ++i) {
    FdiWheel& w = s.wheel[i];
    const double mi = m(i), yi = omega_meas(i);
    // Residual r = (Hhat m - omega_meas) / sigma, N(0, 1) while Hhat = lambda.
    const double r = (s.Hhat(i) * mi - yi) / sigma;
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
    // RLS with forgetting mu on omega_meas = lambda m, only with enough excitation.
    if (std::abs(mi) >= prm.min_excitation_rad_s) {
      const double K = w.P * mi / (prm.forgetting + mi * w.P * mi);
      w.lambda_hat = std::clamp(w.lambda_hat + K * (yi - w.lambda_hat * mi), 0.0, 1.0);
      w.P = (w.P - K * mi * w.P) / prm.forgetting;
    }
    const bool up = w.g_pos > prm.cusum_threshold, down = w.g_neg > prm.cusum_threshold;
    if (up || down) {
      // Restart the estimate from the change point: least squares over the samples since the statistic left 0.
      const double smm = up ? w.smm_pos : w.smm_neg, smw = up ? w.smw_pos : w.smw_neg;
      const double min_info = prm.min_excitation_rad_s * prm.min_excitation_rad_s;
      w.lambda_hat = smm >= min_info ? std::clamp(smw / smm, 0.0, 1.0) : 0.0;
      w.P = smm >= min_info ? 1.0 / smm : limits::kFdiInitialCovariance;
      w.g_pos = w.g_neg = 0.0;
      w.smm_pos = w.smw_pos = w.smm_neg = w.smw_neg = 0.0;
      w.alarmed = true;
      w.pending = true;
      raised |= 1u << i;
      ++s.alarm_count;
      if (s.alarms.size() < limits::kFdiMaxStoredAlarms) s.alarms.push_back({i, k_end});
    }
    // Hhat_i takes the estimate once its standard error sigma sqrt(P) is below a fraction of the dead-wheel
    // level (at once for a large, fast wheel), then follows it with the hysteresis and the hold.
    const bool confident = sigma * std::sqrt(w.P) < limits::kFdiConfidentFraction * prm.dead_health;
    const bool due = w.pending ? confident
                               : w.alarmed && k_end - w.last_change_k >= hold_steps &&
                                     std::abs(w.lambda_hat - s.Hhat(i)) > prm.hysteresis;
    if (!due) continue;
    Vec4 H = s.Hhat;
    H(i) = snap(prm, w.lambda_hat);
    w.pending = false;
    w.last_change_k = k_end;
    if (H(i) == s.Hhat(i)) continue;
    if (acceptable(B, H)) {
      s.Hhat = H;
      // A wheel declared dead is no longer commanded, so no later sample can refine its estimate: it is 0.
      if (H(i) == 0.0) w.lambda_hat = 0.0;
    } else {
      ++s.rejected_updates;  // retried after another hold
    }
  }
  return raised;
}

}  // namespace ftcsim

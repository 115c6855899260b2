#include "ftcsim/core/metrics.hpp"

#include <cmath>

namespace ftcsim {

ErrorStats ErrorAccumulator::stats() const {
  ErrorStats s;
  if (n == 0) return s;
  const double dn = static_cast<double>(n);
  s.rms << (sumsq / dn).sqrt().matrix(), std::sqrt(pose_sumsq / dn);
  s.mean << (sum / dn).matrix(), pose_sum / dn;
  s.max_abs << maxabs.matrix(), pose_max;
  s.final << last.matrix(), pose_last;
  if (ss_n > 0) s.steady_state << (ss_sum_abs / static_cast<double>(ss_n)).matrix(), pose_ss_sum / static_cast<double>(ss_n);
  return s;
}

ActuationStats ActuationAccumulator::stats(double dt_s) const {
  ActuationStats s;
  s.peak_commanded_rad_s = peak_cmd.matrix();
  s.peak_delivered_rad_s = peak_del.matrix();
  for (int w = 0; w < kWheels; ++w) {
    s.saturated_time_s(w) = static_cast<double>(sat_steps[w]) * dt_s;
    s.rate_limited_time_s(w) = static_cast<double>(rate_steps[w]) * dt_s;
  }
  if (n > 0) {
    const double dn = static_cast<double>(n);
    s.shortfall_rms_components = (sf_sumsq / dn).sqrt().matrix();
    s.shortfall_rms = std::sqrt(sf_sumsq.sum() / dn);
  }
  s.shortfall_max = std::sqrt(sf_max_sq);
  return s;
}

}  // namespace ftcsim

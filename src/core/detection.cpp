#include "ftcsim/core/detection.hpp"

#include <algorithm>
#include <cmath>

namespace ftcsim {

namespace {
// The running extremum of a figure that starts as kNoValue.
void keep_max(double& acc, double v) { acc = std::isnan(acc) ? v : std::max(acc, v); }
void keep_min(double& acc, double v) { acc = std::isnan(acc) ? v : std::min(acc, v); }
}  // namespace

DetectionScore score_detection(const Model& model, const RunResult& result) {
  DetectionScore f;
  const FdiLog& log = result.fdi;
  if (!result.dynamic_health) return f;
  double sum_s = 0;
  f.events.resize(model.events.size());
  for (std::size_t i = 0; i < model.events.size(); ++i) {
    const FaultEvent& e = model.events[i];
    EventScore& es = f.events[i];
    es.acted = e.k_on < model.steps;
    if (log.active && log.detected[i] >= 0) {
      es.detected = true;
      es.detected_at_s = static_cast<double>(log.detected[i]) * model.dt_s;
      es.delay_s = static_cast<double>(log.detected[i] - e.k_on) * model.dt_s;  // from the first faulty sample
    }
    es.missed = log.active && es.acted && !es.detected;
    if (!es.acted) continue;  // never acted over a step
    if (!std::isnan(log.onset_speed_rad_s[i])) keep_min(f.onset_speed_min_rad_s, log.onset_speed_rad_s[i]);
    if (!log.active) continue;
    if (!es.detected) {
      ++f.missed;
      continue;
    }
    ++f.detections;
    sum_s += es.delay_s;
    keep_max(f.delay_max_s, es.delay_s);
    if (!is_stuck(e.spec.kind) && e.spec.kind != FaultKind::intermittent && !std::isnan(log.estimate_at_check[i]))
      keep_max(f.estimate_error_check_max, std::abs(log.estimate_at_check[i] - log.lambda_at_check[i]));
  }
  if (f.detections > 0) f.delay_mean_s = sum_s / static_cast<double>(f.detections);
  if (log.active) {
    f.estimate_error_final_max = 0.0;
    for (int w = 0; w < kWheels; ++w) {
      const WheelHealth h = wheel_health(model, w, model.steps, false);
      if (h.stuck) continue;  // a stuck wheel has no lambda to estimate
      f.estimate_error_final_max = std::max(f.estimate_error_final_max, std::abs(result.lambda_hat(w) - h.lambda));
    }
  }
  return f;
}

}  // namespace ftcsim

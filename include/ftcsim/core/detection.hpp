// The detector scored against the truth (docs/fdi.md, "What a run reports"): which fault events it found,
// how late, and how close its estimate came, over the events that acted within the run.
#pragma once
#include <limits>
#include <vector>

#include "ftcsim/core/model.hpp"
#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();  // a figure with nothing to measure

struct EventScore {
  bool acted{false};         // its onset sample lies within the run
  bool detected{false};      // an alarm on its wheel while it was in effect (health estimated)
  bool missed{false};        // acted, and no alarm detected it (health estimated)
  double detected_at_s{kNoValue};  // time of the detecting alarm [s]
  double delay_s{kNoValue};        // from the first faulty sample to the alarm [s]
};

struct DetectionScore {
  std::vector<EventScore> events;  // per fault event, in file order (empty unless the health ran per sample)
  int detections{0}, missed{0};
  double delay_max_s{kNoValue};
  double delay_mean_s{kNoValue};
  double estimate_error_check_max{kNoValue};  // |lambda_hat - lambda| kFdiEstimateCheck_s after onset
  double estimate_error_final_max{kNoValue};  // at the end, over the wheels
  double onset_speed_min_rad_s{kNoValue};     // min |m| of a faulted wheel at onset [rad/s]
};

DetectionScore score_detection(const Model& model, const RunResult& result);

}  // namespace ftcsim

#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

RunResult run_result(const Model& model, const State& st) {
  RunResult res;
  res.status = st.status;
  res.fail_step = st.fail_step;
  res.fail_time_s = st.fail_step >= 0 ? static_cast<double>(st.fail_step) * model.dt_s : 0.0;
  res.samples = st.errors.n;
  res.metrics = st.errors.stats();
  ActuationAccumulator act = st.actuation;
  if (model.stages.linear_map) {
    // The peak |k| of the last phase is still to fold in; omega = lambda k, so the samples are the errors'.
    act.fold_phase(st.phase_peak_cmd, model.phases[st.phase].lambda, model.phases[st.phase].known_dead);
    act.n = st.errors.n;
  }
  res.actuation = act.stats(model.dt_s);
  res.wls_solves = st.alloc.solves;
  res.wls_iterations = st.alloc.iterations;
  res.allocation_fallbacks = st.alloc.fallbacks;
  res.unicycle_engagements = st.uni.engagements;
  res.unicycle_flips = st.uni.flips;
  if (model.stages.dynamic_plant) {
    res.dynamic_plant = true;
    res.dynamics = st.dyn_stats.stats(model.dt_s);
  }
  if (model.stages.health_per_sample) {
    res.dynamic_health = true;
    res.fdi = st.log;
    for (int w = 0; w < kWheels; ++w) {
      res.lambda_hat(w) = st.fdi.wheel[static_cast<std::size_t>(w)].lambda_hat;
      res.lambda_final(w) = wheel_health(model, w, st.k, false).lambda;
    }
    res.Hhat_final = st.Hhat;
    res.alarm_count = st.fdi.alarm_count;
    res.rejected_updates = st.fdi.rejected_updates;
    res.reconfiguration_builds = st.cache.builds;
  }
  return res;
}

RunResult simulate(const Model& model) {
  NullObserver none;
  return simulate(model, none);
}

}  // namespace ftcsim

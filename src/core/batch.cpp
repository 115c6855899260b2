#include "ftcsim/core/batch.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "ftcsim/core/batch_kernel.hpp"

namespace ftcsim {

namespace {

bool cpu_has_avx2() {
#if defined(FTCSIM_BATCH_HAVE_AVX2) && (defined(__x86_64__) || defined(__i386__))
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// Trajectories equal in every parameter give the same reference at every t.
bool same_reference(const Setpoint& a, const Setpoint& b) { return a.target == b.target; }
bool same_reference(const Circle& a, const Circle& b) {
  return a.center_m == b.center_m && a.radius_m == b.radius_m && a.omega_rad_s == b.omega_rad_s &&
         a.phase_rad == b.phase_rad && a.heading == b.heading && a.heading_rad == b.heading_rad;
}
bool same_reference(const Line& a, const Line& b) {
  return a.start_m == b.start_m && a.velocity_m_s == b.velocity_m_s && a.heading == b.heading && a.heading_rad == b.heading_rad;
}
bool same_reference(const FigureEight& a, const FigureEight& b) {
  return a.center_m == b.center_m && a.amplitude_m == b.amplitude_m && a.omega_rad_s == b.omega_rad_s &&
         a.heading == b.heading && a.heading_rad == b.heading_rad;
}
bool same_reference(const Waypoints& a, const Waypoints& b) {
  return a.points == b.points && a.max_speed_m_s == b.max_speed_m_s && a.max_acceleration_m_s2 == b.max_acceleration_m_s2 &&
         a.blend_radius_m == b.blend_radius_m && a.heading == b.heading && a.heading_rad == b.heading_rad;
}
bool same_reference(const Sampled& a, const Sampled& b) {
  if (a.interpolation != b.interpolation) return false;
  if (a.table == b.table) return true;
  return a.table && b.table && a.table->t_s == b.table->t_s && a.table->eta == b.table->eta && a.table->eta_dot == b.table->eta_dot;
}

struct ReferenceSource {
  const Trajectory* traj;
  double dt_s;
};

void fill_reference(const void* ctx, std::int64_t k0, std::int64_t k1, double* out) {
  const auto& src = *static_cast<const ReferenceSource*>(ctx);
  std::visit(
      [&](const auto& traj) {
        for (std::int64_t k = k0; k < k1; ++k) {
          const Reference r = traj.at(static_cast<double>(k) * src.dt_s);  // t as step() computes it
          double* o = out + (k - k0) * 6;
          for (int j = 0; j < 3; ++j) {
            o[j] = r.eta_d(j);
            o[3 + j] = r.eta_d_dot(j);
          }
        }
      },
      *src.traj);
}

// The allocations the sampled loop batches: the linear ones, with or without scale.
bool batched_allocation(const AllocationProblem& a) {
  return (a.method == Allocation::pinv || a.method == Allocation::weighted_pinv || a.method == Allocation::column_removal) &&
         (a.desaturation == Desaturation::none || a.desaturation == Desaturation::scale);
}

// A lane of the noisy path: its model and the State whose health stage and detector the hooks run.
struct HookedLane {
  const Model* model{nullptr};
  State st;
  Vec4 lambda{Vec4::Ones()};  // the true health at the current sample
  // What the kernel holds: the known health, true health and stuck wheels it was last given.
  Vec4 Hhat_loaded{Vec4::Constant(-1.0)}, lambda_loaded{Vec4::Constant(-1.0)}, stuck_speed_loaded{Vec4::Zero()};
  unsigned stuck_loaded{0};
  // Samples at which the true or the told health can change (the events' k_on and k_known, ascending), when every
  // event holds its level (no ramp or intermittent): between two of them health_per_sample() would change nothing
  // unless the detector moved Hhat. Empty otherwise: the stage runs at every sample.
  std::vector<std::int64_t> changes;
  std::size_t next_change{0};
  bool every_sample{true};
};

HookedLane hooked_lane(const Model& md) {
  HookedLane h;
  h.model = &md;
  h.st = initial_state(md);
  h.every_sample = md.estimator_plugin != nullptr;
  for (const FaultEvent& e : md.events) {
    h.every_sample = h.every_sample || e.spec.kind == FaultKind::ramp || e.spec.kind == FaultKind::intermittent;
    h.changes.push_back(e.k_on);
    h.changes.push_back(e.k_known);
  }
  std::sort(h.changes.begin(), h.changes.end());
  return h;
}

int health_hook(void* ctx, int lane, std::int64_t k, batch::PhaseData* out) {
  HookedLane& h = (*static_cast<std::vector<HookedLane>*>(ctx))[static_cast<std::size_t>(lane)];
  if (!h.every_sample && k > 0) {
    while (h.next_change < h.changes.size() && h.changes[h.next_change] < k) ++h.next_change;
    const bool event_now = h.next_change < h.changes.size() && h.changes[h.next_change] == k;
    if (!event_now && (!h.model->stages.estimator || h.st.fdi.Hhat == h.st.Hhat)) return 0;
  }
  Vec4 lambda;
  unsigned stuck = 0;
  Vec4 stuck_speed = Vec4::Zero();
  const Reconfiguration& rc = detail::health_per_sample(*h.model, k, h.st, lambda, stuck, stuck_speed);
  h.lambda = lambda;
  if (h.st.Hhat == h.Hhat_loaded && lambda == h.lambda_loaded && stuck == h.stuck_loaded && stuck_speed == h.stuck_speed_loaded)
    return 0;
  if (rc.line_of_sight || rc.unicycle || !batched_allocation(rc.alloc)) return -1;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) out->A[3 * i + j] = rc.alloc.A(i, j);
  for (int w = 0; w < 4; ++w) {
    out->lambda[w] = lambda(w);
    out->qdot_max[w] = rc.alloc.qdot_max(w);
    out->stuck_speed_rad_s[w] = stuck_speed(w);
  }
  out->scale = rc.alloc.desaturation == Desaturation::scale;
  out->known_dead = known_dead_mask(h.st.Hhat);
  out->stuck = stuck;
  h.Hhat_loaded = h.st.Hhat;
  h.lambda_loaded = lambda;
  h.stuck_loaded = stuck;
  h.stuck_speed_loaded = stuck_speed;
  return 1;
}

void detect_hook(void* ctx, int lane, std::int64_t k, const double* m, const double* y) {
  HookedLane& h = (*static_cast<std::vector<HookedLane>*>(ctx))[static_cast<std::size_t>(lane)];
  h.st.m = Vec4(m[0], m[1], m[2], m[3]);
  if (h.model->stages.sensors) h.st.omega_meas = Vec4(y[0], y[1], y[2], y[3]);
  detail::detect(*h.model, k, h.lambda, h.st, nullptr);
}

batch::PhaseData phase_data(const Phase& ph) {
  batch::PhaseData d;
  d.k_begin = ph.k_begin;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) d.A[3 * i + j] = ph.alloc.A(i, j);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d.M[3 * i + j] = ph.M(i, j);
  for (int w = 0; w < 4; ++w) {
    d.lambda[w] = ph.lambda(w);
    d.qdot_max[w] = ph.alloc.qdot_max(w);
  }
  d.scale = ph.alloc.desaturation == Desaturation::scale;
  d.known_dead = ph.known_dead;
  d.delivers_exactly = ph.delivers_exactly;
  return d;
}

// The State step() would have left, from the lane's, for run_result; hooked: the lane's own State, whose health
// stage and detector the hooks ran.
RunResult lane_result(const Model& model, const batch::LaneResult& o, HookedLane* hooked) {
  State st = hooked ? std::move(hooked->st) : initial_state(model);
  st.k = o.k;
  st.phase = static_cast<std::size_t>(o.phase);
  st.eta = Pose(o.eta[0], o.eta[1], o.eta[2]);
  ErrorAccumulator& e = st.errors;
  for (int j = 0; j < 4; ++j) {
    e.sum(j) = o.sum[j];
    e.sumsq(j) = o.sumsq[j];
    e.maxabs(j) = o.maxabs[j];
    e.ss_sum_abs(j) = o.ss_sum_abs[j];
    e.last(j) = o.last[j];
    st.actuation.peak_cmd(j) = o.peak_cmd[j];
    st.actuation.peak_del(j) = o.peak_del[j];
    st.phase_peak_cmd(j) = o.phase_peak_cmd[j];
  }
  e.pose_sum = o.pose_sum;
  e.pose_sumsq = o.pose_sumsq;
  e.pose_max = o.pose_max;
  e.pose_ss_sum = o.pose_ss_sum;
  e.pose_last = o.pose_last;
  e.n = o.n;
  e.ss_n = o.ss_n;
  for (int j = 0; j < 3; ++j) st.actuation.sf_sumsq(j) = o.sf_sumsq[j];
  st.actuation.sf_max_sq = o.sf_max_sq;
  if (!model.stages.linear_map) {
    for (int w = 0; w < 4; ++w) {
      st.m(w) = o.m[w];
      st.actuation.sat_steps[static_cast<std::size_t>(w)] = o.sat_steps[w];
      st.actuation.rate_steps[static_cast<std::size_t>(w)] = o.rate_steps[w];
    }
    st.actuation.n = o.act_n;
  }
  if (o.diverged) {
    st.status = RunStatus::diverged;
    st.fail_step = o.fail_step;
  }
  return run_result(model, st);
}

}  // namespace

BatchIsa resolve_batch_isa(BatchIsa isa) {
  if (isa == BatchIsa::automatic) return cpu_has_avx2() ? BatchIsa::avx2 : BatchIsa::portable;
  if (isa == BatchIsa::avx2 && !cpu_has_avx2())
    throw std::invalid_argument("the batch kernel for avx2 needs a CPU with AVX2 and FMA (and an x86-64 build)");
  return isa;
}

bool batchable(const Model& model) {
  if (model.stages.dynamic_plant || model.stages.current_sensor || model.integrator != Integrator::euler) return false;
  if (model.stages.pose_noise && !model.stages.health_per_sample) return false;  // the noisy path has the pose sensor
  if (model.allocator_plugin || model.controller_plugin || model.estimator_plugin) return false;
  for (const Phase& ph : model.phases) {
    if (ph.line_of_sight || ph.unicycle) return false;
    // The sampled loop is batched for the linear allocations, with or without scale.
    if (!model.stages.linear_map && !batched_allocation(ph.alloc)) return false;
  }
  return !model.phases.empty();
}

bool same_batch(const Model& a, const Model& b) {
  if (a.dt_s != b.dt_s || a.stages.linear_map != b.stages.linear_map || a.trajectory.index() != b.trajectory.index())
    return false;
  // The noisy path: the same encoder and pose-sensor stages (their lanes draw in step).
  const SensorSpec &sa = a.sensors, &sb = b.sensors;
  if (a.stages.health_per_sample != b.stages.health_per_sample || a.stages.sensors != b.stages.sensors ||
      a.stages.pose_noise != b.stages.pose_noise ||
      (sa.encoder_ticks_per_rev > 0) != (sb.encoder_ticks_per_rev > 0) ||
      (sa.encoder_noise_rad_s > 0) != (sb.encoder_noise_rad_s > 0))
    return false;
  return std::visit(
      [&](const auto& ta) {
        using T = std::decay_t<decltype(ta)>;
        return same_reference(ta, std::get<T>(b.trajectory));
      },
      a.trajectory);
}

void simulate_batch(std::span<const Model* const> models, std::span<RunResult> out, const BatchOptions& opt) {
  if (out.size() != models.size()) throw std::invalid_argument("simulate_batch: one result per model");
  const BatchIsa isa = resolve_batch_isa(opt.isa);
  std::vector<bool> placed(models.size(), false);
  std::vector<std::size_t> members;
  std::vector<std::vector<batch::PhaseData>> phases;
  std::vector<batch::LaneSetup> lanes;
  std::vector<batch::LaneResult> results;
  std::vector<HookedLane> hooked;
  std::vector<int> hook_of;  // member -> index into hooked, or -1
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (placed[i]) continue;
    placed[i] = true;
    const Model& lead = *models[i];
    if (!batchable(lead)) {
      out[i] = simulate(lead);
      continue;
    }
    members.assign(1, i);
    for (std::size_t j = i + 1; j < models.size(); ++j)
      if (!placed[j] && batchable(*models[j]) && same_batch(lead, *models[j])) {
        placed[j] = true;
        members.push_back(j);
      }
    phases.assign(members.size(), {});
    lanes.assign(members.size(), {});
    hooked.clear();
    hooked.reserve(members.size());  // the hooks hold pointers into it: no reallocation
    hook_of.assign(members.size(), -1);
    for (std::size_t m = 0; m < members.size(); ++m) {
      const Model& md = *models[members[m]];
      for (const Phase& ph : md.phases) phases[m].push_back(phase_data(ph));
      batch::LaneSetup& ls = lanes[m];
      for (int j = 0; j < 3; ++j) {
        ls.eta0[j] = md.eta0(j);
        ls.Kp[j] = md.Kp(j);
      }
      for (int w = 0; w < 4; ++w) {
        ls.px_m[w] = md.contacts.x_m(w);
        ls.py_m[w] = md.contacts.y_m(w);
      }
      ls.steps = md.steps;
      ls.k_steady_begin = md.k_steady_begin;
      ls.phases = phases[m].data();
      ls.n_phases = static_cast<int>(phases[m].size());
      if (!md.stages.linear_map) {
        const ActuatorModel& act = md.actuators;
        ls.sampled = true;
        ls.speed_limited = act.speed_limited;
        ls.accel_limited = act.accel_limited;
        ls.lagged = act.lagged;
        for (int w = 0; w < 4; ++w) {
          ls.max_speed_rad_s[w] = act.max_speed_rad_s(w);
          ls.dm_max_rad_s[w] = act.max_accel_rad_s2(w) * md.dt_s;  // as actuate() forms it
          ls.lag_gain[w] = act.lag_gain(w);
        }
        for (int r = 0; r < 3; ++r)
          for (int j = 0; j < 4; ++j) ls.B[4 * r + j] = md.kin.B(r, j);
      }
      if (md.stages.health_per_sample) {
        hook_of[m] = static_cast<int>(hooked.size());
        HookedLane& h = hooked.emplace_back(hooked_lane(md));
        ls.hooked = true;
        ls.hook_lane = hook_of[m];
        const SensorSpec& sn = md.sensors;
        ls.encoders = md.stages.sensors;
        ls.enc_ticks = sn.encoder_ticks_per_rev > 0;
        ls.enc_noise = sn.encoder_noise_rad_s > 0;
        ls.enc_tick_rad = ls.enc_ticks ? 2.0 * kPi / sn.encoder_ticks_per_rev : 0.0;  // as measure_wheels forms it
        ls.enc_noise_rad_s = sn.encoder_noise_rad_s;
        for (int w = 0; w < 4; ++w)
          for (int j = 0; j < 4; ++j) ls.enc_rng[w][j] = h.st.enc.rng[w].words()[j];
        ls.pose_noise = md.stages.pose_noise;
        ls.pose_noise_m = sn.pose_noise_m;
        ls.pose_noise_rad = sn.pose_noise_rad;
        for (int j = 0; j < 4; ++j) ls.pose_rng[j] = h.st.pose_rng.words()[j];
      }
    }
    const ReferenceSource src{&lead.trajectory, lead.dt_s};
    batch::GroupInput in;
    in.n_lanes = static_cast<int>(members.size());
    in.lanes = lanes.data();
    in.dt_s = lead.dt_s;
    in.fill = &fill_reference;
    in.fill_ctx = &src;
    in.health = &health_hook;
    in.detect = &detect_hook;
    in.hook_ctx = &hooked;
    // The noisy path keeps libm's: its detector compares with thresholds, which an ulp can cross.
    in.libm_sincos = opt.sincos == BatchSinCos::libm || lead.stages.health_per_sample;
    in.sincos_max_rad = limits::kBatchSinCosMax_rad;
    in.pose_series_below_rad = limits::kPoseSeriesBelow_rad;
    in.diverged_error_m = limits::kDivergedError_m;
    in.diverged_state = limits::kDivergedState;
    in.saturation_factor = 1.0 - limits::kSaturationRelTol;
    results.assign(members.size(), {});
#if defined(FTCSIM_BATCH_HAVE_AVX2)
    if (isa == BatchIsa::avx2)
      batch::run_group_avx2(in, results.data());
    else
#endif
      batch::run_group_portable(in, results.data());
    for (std::size_t m = 0; m < members.size(); ++m) {
      const Model& md = *models[members[m]];
      if (results[m].left)
        out[members[m]] = simulate(md);  // a reconfiguration the kernel does not have (LOS, unicycle, another allocation)
      else
        out[members[m]] = lane_result(md, results[m], hook_of[m] >= 0 ? &hooked[static_cast<std::size_t>(hook_of[m])] : nullptr);
    }
  }
}

void batch_sincos(BatchIsa isa, std::span<const double> x, std::span<double> s, std::span<double> c) {
  if (s.size() != x.size() || c.size() != x.size()) throw std::invalid_argument("batch_sincos: sizes differ");
  const int n = static_cast<int>(x.size());
#if defined(FTCSIM_BATCH_HAVE_AVX2)
  if (resolve_batch_isa(isa) == BatchIsa::avx2) return batch::sincos_avx2(x.data(), n, s.data(), c.data(), limits::kBatchSinCosMax_rad);
#else
  resolve_batch_isa(isa);
#endif
  batch::sincos_portable(x.data(), n, s.data(), c.data(), limits::kBatchSinCosMax_rad);
}

}  // namespace ftcsim

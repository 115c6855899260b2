#include "ftcsim/core/stepper.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"

namespace ftcsim {

namespace {

// Keeps what the step delivered (not the final sample's: t_N has no step after it).
struct LaneObserver {
  static constexpr bool kWantsSamples = true;
  Vec4& omega;
  Vec4& omega_meas;
  std::int64_t last_k;
  void sample(const Sample& s) {
    if (s.k == last_k) return;
    omega = s.omega;
    omega_meas = s.omega_meas ? *s.omega_meas : s.omega;
  }
};

// The trajectory, its reference computed once for the lanes of a call that sit at the same time (mostly all of
// them): the step asks for t_k, the observation for t_{k+1}. The same function of t, so the same bits.
template <class Traj>
struct SharedReference {
  explicit SharedReference(const Traj& trajectory) : traj(trajectory) {}
  const Traj& traj;
  mutable double t[2]{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  mutable Reference r[2]{};
  mutable int next{0};
  Reference at(double time) const {
    if (time == t[0]) return r[0];
    if (time == t[1]) return r[1];
    const int i = next;
    next ^= 1;
    t[i] = time;
    r[i] = traj.at(time);
    return r[i];
  }
  Vec2 accel_m_s2(double time) const { return traj.accel_m_s2(time); }
};

void write(const Observation& o, std::size_t i, const ObservationArrays& out) {
  auto put = [i](double* a, const auto& v) {
    if (a)
      for (Eigen::Index j = 0; j < v.size(); ++j) a[i * static_cast<std::size_t>(v.size()) + static_cast<std::size_t>(j)] = v(j);
  };
  if (out.k) out.k[i] = o.k;
  if (out.t_s) out.t_s[i] = o.t_s;
  put(out.eta, o.eta);
  put(out.eta_meas, o.eta_meas);
  put(out.eta_d, o.eta_d);
  put(out.H, o.H);
  put(out.Hhat, o.Hhat);
  put(out.omega, o.omega);
  put(out.omega_meas, o.omega_meas);
  if (out.done) out.done[i] = o.done;
  if (out.diverged) out.diverged[i] = o.status == RunStatus::diverged;
}

}  // namespace

Stepper::Stepper(const Model& model, std::size_t lanes)
    : command_(std::make_unique<Command>()), model_(use_plugins(model, command_.get())) {
  for (const FaultEvent& e : model_.events)
    if (e.spec.onset_uniform_s || e.spec.health_uniform) draws_faults_ = true;
  lanes_.resize(lanes);
  for (std::size_t i = 0; i < lanes; ++i) reset(i, model_.seed);
}

void Stepper::reset(std::size_t lane, std::uint64_t seed) {
  if (seed != model_.seed && draws_faults_)
    throw ScenarioError(FieldId::simulation_seed,
                        "the random faults were drawn from the seed when the model was built; a reset cannot redraw them",
                        std::to_string(seed), std::to_string(model_.seed) + ", or a model built with that seed");
  Lane& l = lanes_.at(lane);
  l.st = initial_state(model_, seed);
  l.omega.setZero();
  l.omega_meas.setZero();
  l.done = false;
}

template <class Traj, Integrator kIntegrator>
FTCSIM_FLATTEN void Stepper::step_lanes(const Traj& traj, std::size_t first, std::size_t count, const double* qdot_rad_s,
                                        const ObservationArrays* out) {
  using V = Variant<false, Hold::zero_order>;
  const SharedReference<Traj> shared(traj);
  for (std::size_t i = 0; i < count; ++i) {
    Lane& l = lanes_[first + i];
    if (!l.done) {
      const Vec4 qdot = Eigen::Map<const Vec4>(qdot_rad_s + 4 * i);
      command_->qdot = &qdot;
      LaneObserver obs{l.omega, l.omega_meas, model_.steps};
      // Reaching k = N, a second pass takes the final sample with the same command. One call site: step() is
      // inlined once.
      for (int pass = 0; pass < 2; ++pass) {
        if (!ftcsim::step<SharedReference<Traj>, kIntegrator, V>(model_, shared, l.st, obs)) {
          l.done = true;  // diverged, or the final sample was taken
          break;
        }
        if (l.st.k < model_.steps) break;
      }
    }
    if (out) write(observe(l, shared), first + i, *out);
  }
  command_->qdot = nullptr;
}

void Stepper::step_lanes(std::size_t first, std::size_t count, const double* qdot_rad_s, const ObservationArrays* out) {
  // Every command checked before any lane moves: a bad one changes nothing.
  for (std::size_t i = 0; i < count * kWheels; ++i)
    if (!std::isfinite(qdot_rad_s[i]))
      throw std::invalid_argument("lane " + std::to_string(first + i / kWheels) + ", wheel " +
                                  std::to_string(i % kWheels + 1) + ": the command is " + format_number(qdot_rad_s[i]) +
                                  " (expected a finite wheel speed [rad/s])");
  std::visit(
      [&](const auto& traj) {
        using T = std::decay_t<decltype(traj)>;
        if (model_.integrator == Integrator::euler)
          step_lanes<T, Integrator::euler>(traj, first, count, qdot_rad_s, out);
        else
          step_lanes<T, Integrator::rk4>(traj, first, count, qdot_rad_s, out);
      },
      model_.trajectory);
}

void Stepper::step(const double* qdot_rad_s, const ObservationArrays* out) { step_lanes(0, lanes_.size(), qdot_rad_s, out); }

void Stepper::step(std::size_t lane, const Vec4& qdot_rad_s) {
  if (lane >= lanes_.size()) throw std::out_of_range("lane " + std::to_string(lane) + " of " + std::to_string(lanes_.size()));
  step_lanes(lane, 1, qdot_rad_s.data(), nullptr);
}

template <class Traj>
Observation Stepper::observe(const Lane& l, const Traj& traj) const {
  const State& st = l.st;
  Observation o;
  o.k = st.k;
  o.t_s = static_cast<double>(st.k) * model_.dt_s;  // as the step computes t_k
  o.eta = st.eta;
  o.eta_meas = st.eta;
  if (model_.stages.pose_noise && !l.done) {
    Rng preview = st.pose_rng;  // the draw the next step makes: the stream is the pose sensor's alone
    o.eta_meas = measure_pose(model_.sensors, st.eta, preview);
  }
  o.eta_d = traj.at(o.t_s).eta_d;
  if (model_.stages.health_per_sample) {
    Vec4 known;
    for (int w = 0; w < kWheels; ++w) {
      o.H(w) = wheel_health(model_, w, st.k, false).lambda;
      known(w) = model_.stages.estimator ? estimated_health(model_, st)(w) : wheel_health(model_, w, st.k, true).lambda;
    }
    o.Hhat = reconfiguration_key(model_, known);
  } else {
    const std::size_t ph = st.phase + (st.k == st.next_phase_k ? 1 : 0);  // the step advances the phase first
    o.H = model_.phases[ph].lambda;
    o.Hhat = model_.phases[ph].Hhat;
  }
  o.omega = l.omega;
  o.omega_meas = l.omega_meas;
  o.done = l.done;
  o.status = st.status;
  return o;
}

Observation Stepper::observe(std::size_t lane) const {
  const Lane& l = lanes_.at(lane);
  return std::visit([&](const auto& traj) { return observe(l, traj); }, model_.trajectory);
}

void Stepper::observe(const ObservationArrays& out) const {
  std::visit(
      [&](const auto& traj) {
        const SharedReference<std::decay_t<decltype(traj)>> shared(traj);
        for (std::size_t i = 0; i < lanes_.size(); ++i) write(observe(lanes_[i], shared), i, out);
      },
      model_.trajectory);
}

}  // namespace ftcsim

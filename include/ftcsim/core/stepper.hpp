// Step-by-step simulation (docs/python.md, "Simulator"): the caller gives the wheel commands of each step and the
// one step loop does the rest (motors and limits, the plant, the sensors and the estimator, the metrics), over one
// case or over many lanes of the same model. The commands enter as an allocator plug-in (plugin.hpp), so this is
// the loop's general variant, not a second loop.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ftcsim/core/model.hpp"
#include "ftcsim/core/simulate.hpp"

namespace ftcsim {

// What the caller sees at sample k, before choosing the wheel commands of the step from t_k.
struct Observation {
  std::int64_t k{0};
  double t_s{0.0};
  Pose eta;          // true pose [m, m, rad]
  Pose eta_meas;     // the pose the controller sees at t_k: the pose sensor's draw, else eta [m, m, rad]
  Pose eta_d;        // reference pose at t_k [m, m, rad]
  Vec4 H;            // true health, diag of H [-] (a stuck wheel: 0)
  Vec4 Hhat;         // known health, diag of Hhat, as the built-in allocator would get it [-] (ones under pinv)
  Vec4 omega;        // delivered wheel speeds over the last step [rad/s] (zero at k = 0)
  Vec4 omega_meas;   // the encoders' mean speed over the last step [rad/s] (without encoders: omega)
  bool done{false};  // the run is over: k = N, or it diverged (status)
  RunStatus status{RunStatus::ok};
};

// The observations of every lane, lanes x width row-major arrays the caller owns; a null pointer is not written.
struct ObservationArrays {
  std::int64_t* k{nullptr};     // lanes
  double* t_s{nullptr};         // lanes
  double* eta{nullptr};         // lanes x 3
  double* eta_meas{nullptr};    // lanes x 3
  double* eta_d{nullptr};       // lanes x 3
  double* H{nullptr};           // lanes x 4
  double* Hhat{nullptr};        // lanes x 4
  double* omega{nullptr};       // lanes x 4
  double* omega_meas{nullptr};  // lanes x 4
  bool* done{nullptr};          // lanes
  bool* diverged{nullptr};      // lanes
};

// N lanes of one model, each with its own state and seed, stepped one sample per call.
class Stepper {
 public:
  // Throws ScenarioError where the model cannot take commands (as use_plugins).
  Stepper(const Model& model, std::size_t lanes);
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  std::size_t lanes() const { return lanes_.size(); }
  const Model& model() const { return model_; }
  // Lane back to t = 0 with the random streams of `seed`. Throws ScenarioError (simulation_seed) when the model
  // drew its faults from another seed: the draws are made when the model is built.
  void reset(std::size_t lane, std::uint64_t seed);
  // Every lane one step: qdot_rad_s holds lanes x 4 commanded wheel speeds, row-major. A lane that is done is
  // left as it is. On reaching k = N the lane also takes the final sample (metrics at t_N) with the same command.
  // With `out`, each lane's observation after its step is written there in the same pass. Throws
  // std::invalid_argument, before any lane moves, for a command that is not finite.
  void step(const double* qdot_rad_s, const ObservationArrays* out = nullptr);
  // One lane one step.
  void step(std::size_t lane, const Vec4& qdot_rad_s);
  Observation observe(std::size_t lane) const;
  void observe(const ObservationArrays& out) const;
  bool done(std::size_t lane) const { return lanes_[lane].done; }
  // The run's figures so far (complete once done), as simulate() gives them.
  RunResult result(std::size_t lane) const { return run_result(model_, lanes_[lane].st); }

 private:
  struct Command final : AllocatorPlugin {
    const Vec4* qdot{nullptr};
    Vec4 allocate(const AllocatorCall&) override { return *qdot; }
  };
  struct Lane {
    State st;
    Vec4 omega{Vec4::Zero()}, omega_meas{Vec4::Zero()};
    bool done{false};
  };
  // Lanes first .. first + count - 1; qdot_rad_s holds their commands, out (if any) gets their observations.
  void step_lanes(std::size_t first, std::size_t count, const double* qdot_rad_s, const ObservationArrays* out);
  template <class Traj, Integrator kIntegrator>
  void step_lanes(const Traj& traj, std::size_t first, std::size_t count, const double* qdot_rad_s,
                  const ObservationArrays* out);
  template <class Traj>
  Observation observe(const Lane& lane, const Traj& traj) const;

  std::unique_ptr<Command> command_;
  Model model_;
  bool draws_faults_{false};
  std::vector<Lane> lanes_;
};

}  // namespace ftcsim

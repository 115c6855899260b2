// The model: a validated, immutable description of one run (as MuJoCo's mjModel). Everything the step loop
// needs, with the allocation problem of each health phase computed once.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ftcsim/core/actuators.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/allocation/allocator.hpp"
#include "ftcsim/core/kinematics.hpp"
#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/metrics.hpp"
#include "ftcsim/core/scenario.hpp"
#include "ftcsim/core/underactuated.hpp"
#include "ftcsim/core/unicycle.hpp"

namespace ftcsim {

// What the controller does for one known health Hhat: the allocation, the guidance and the virtual axle. A pure
// function of Hhat (make_reconfiguration), so it is built once per distinct Hhat and reused.
struct Reconfiguration {
  Vec4 Hhat{Vec4::Ones()};  // the known health: diag of Hhat [-], 4 x 1 (ones for pinv)
  AllocationProblem alloc;          // allocation for Hhat and the speed limits; alloc.A is the linear map
  int allocation_rank{3};           // rank of B (pinv) or of B Hhat (the other methods)
  bool line_of_sight{false};        // LOS heading guidance active
  double los_axis_rad{0.0};         // body angle of the axis LOS points at the aim (0: body +x) [rad]
  bool unicycle{false};             // the unicycle law replaces eq. (12) (guidance unicycle, rank(B Hhat) = 2)
  VirtualAxle axle;                 // constraint and virtual axle of B Hhat (mode full when rank 3)
};

// A stretch of samples over which the true health H and the known health Hhat are constant: the reconfiguration
// for Hhat, and what the true H makes of it.
struct Phase : Reconfiguration {
  std::int64_t k_begin{0};     // first sample of the phase
  double t_begin_s{0.0};       // its time [s]
  Vec4 lambda{Vec4::Ones()};   // true health, diag of H (eq. 10) [-], 4 x 1
  Mat3 M{Mat3::Identity()};    // linear map: achieved body twist xi = B H A xi_c [-], 3 x 3
  bool delivers_exactly{true};  // |M - I| <= kExactTwistTol: xi = xi_c, the shortfall is 0 (linear map)
  int effective_rank{3};        // rank of B H A
  unsigned known_dead{0};       // bit w: the controller is told wheel w is dead (the told Hhat_w = 0, any method)
};

// One validated fault event with its sample indices.
struct FaultEvent {
  FaultSpec spec;
  std::int64_t k_on{0};     // first sample at which the event acts
  std::int64_t k_known{0};  // health delayed: first sample at which the controller knows it (k_on otherwise)
  std::int64_t k_check{0};  // first sample kFdiEstimateCheck_s after the onset: lambda_hat is recorded there
  double known_onset_s{0};  // onset + delay (health delayed), else onset [s]
  double prev_level{1.0};   // the wheel's level before the event (1 for its first)
  double level() const { return is_stuck(spec.kind) ? prev_level : spec.health; }
};

// The variant of each stage of step(), chosen once by make_model (as MuJoCo's disable flags): the step branches
// on these flags, never on names, and a stage a scenario does not use costs nothing.
struct Stages {
  // Allocator, actuators and plant as one fixed linear map per phase, xi = M xi_c with M = B H A precomputed
  // (ideal actuators, a linear allocation and no unicycle phase: the paper's model); else allocate() and
  // actuate() at every sample.
  bool linear_map{true};
  // The health stage: H and Hhat evaluated at every sample (ramp, intermittent or stuck events, sensors,
  // estimated health); else the precomputed phases.
  bool health_per_sample{false};
  bool sensors{false};    // encoders (and the pose sensor) measure at every sample
  bool pose_noise{false}; // the controller sees a noisy pose
  bool estimator{false};  // the FDI estimates Hhat from the encoders (health estimated)
  bool dynamic_plant{false};  // the dynamic plant (Model::dyn) replaces actuate() and the kinematic plant
  bool current_sensor{false};  // the dynamic plant's motor currents are measured (sensors with plant dynamic)
  Hold hold{Hold::continuous};
};

// A wheel's true (or known) state at one sample.
struct WheelHealth {
  double lambda{1.0};  // health; 0 for a stuck wheel
  bool stuck{false};
  double stuck_speed_rad_s{0.0};
  int event{-1};  // index into Model::events of the event in effect, or -1
};

// A problem that does not stop the run, e.g. an onset after the end.
struct Model {
  Kinematics kin;
  ContactPoints contacts;  // the wheels' contact points in the body frame, for the pose error [m]
  Trajectory trajectory;
  Vec3 Kp{2, 2, 2};  // diagonal gain [1/s]
  Integrator integrator{Integrator::euler};
  double dt_s{0.001};
  std::int64_t steps{0};           // N; samples are k = 0..N
  std::int64_t k_steady_begin{0};  // first sample of the steady-state window
  double lookahead_s{0.0};
  Pose eta0;  // initial pose [m, m, rad]
  UnicycleGains unicycle;     // gains of guidance unicycle
  bool reference_stands_still{false};  // a set-point (or a line at zero velocity): the polar law and the capture
  ActuatorModel actuators;    // ideal unless a limit or a lag is set
  DynamicPlant dyn;           // the dynamic plant (stages.dynamic_plant only)
  AllocationSpec allocation;  // as the scenario asks; each phase's alloc.method is the one in effect
  Stages stages;               // which variant of each stage runs (chosen here, once)
  // Sorted by k_begin, phases[0].k_begin == 0. With health per sample they validate the schedule and seed the
  // reconfiguration cache; the step evaluates H and Hhat itself.
  std::vector<Phase> phases;
  std::vector<FaultEvent> events;  // the events in file order (each wheel's own in time order)
  HealthMode health_mode{HealthMode::true_health};
  FdiParams fdi;
  SensorSpec sensors;
  double encoder_sigma_rad_s{0.0};  // sigma of one encoder speed (sensors.hpp, encoder_sigma)
  // The speed residual (kinematic plant, health estimated): its window in samples, the sigma of a speed averaged
  // over it (the residual's normalisation), and the FDI parameters per window (forgetting mu^W).
  int fdi_window_steps{1};
  double fdi_sigma_rad_s{0.0};
  FdiParams fdi_per_window;
  double current_sigma_Nm{0.0};     // sigma_tau of the motor-current sensors (stages.current_sensor)
  FdiLockModel fdi_lock;            // the lock test's wheel model and traction bounds (dynamic plant, estimated)
  std::uint64_t seed{0};
  Guidance guidance{Guidance::automatic};
  LosAxis los_axis{LosAxis::body_x};
  double half_diagonal_m{0.0};  // sqrt(L^2 + d^2)
  std::vector<Warning> warnings;
  // A user's stages in place of the built-in ones (plugin.hpp), not owned; set on a copy by the caller that runs
  // it, with use_plugins(). The model is then run by one thread at a time.
  AllocatorPlugin* allocator_plugin{nullptr};
  ControllerPlugin* controller_plugin{nullptr};
  EstimatorPlugin* estimator_plugin{nullptr};
};

// Puts plug-in stages into a copy of a model: the loop's general variant then runs (a plug-in is called every
// step), so the paper's linear-map fast path does not. Throws ScenarioError where a plug-in cannot run: a
// continuous hold with RK4 evaluates the law inside the step, which a once-a-step stage cannot follow, and an
// estimator needs the health estimated (controller.health: estimated).
Model use_plugins(Model model, const Plugins& plugins);
inline Model use_plugins(Model model, AllocatorPlugin* allocator) { return use_plugins(std::move(model), Plugins{allocator}); }

// Wheel w at sample k: the true state, or (known) the state the controller knows with health true or delayed.
WheelHealth wheel_health(const Model& model, int w, std::int64_t k, bool known);

// The allocation, guidance and axle for the known health Hhat (ones for the fault-unaware pinv).
Reconfiguration make_reconfiguration(const Model& model, const Vec4& Hhat);
// The health the reconfiguration is keyed by: Hhat, or ones for a method that does not use it.
Vec4 reconfiguration_key(const Model& model, const Vec4& Hhat);
// A phase: the reconfiguration for Hhat under the true health lambda.
Phase make_phase(const Model& model, const Vec4& lambda, const Vec4& Hhat);

// Phases made for earlier models, kept so that a later model with the same inputs copies them: the cases of a
// sweep share most (the healthy phase, the faulty one across onsets). A phase, and the health checks before it,
// are pure functions of the model's B, allocation, speed limits, half diagonal, guidance and LOS axis (Inputs)
// and of the phase's lambda, Hhat and worst health; every input is compared bit for bit. One per thread.
class PhaseMemo {
 public:
  struct Inputs {
    Mat34 B{Mat34::Zero()};
    AllocationSpec allocation;
    Vec4 max_speed_rad_s{Vec4::Zero()};
    double half_diagonal_m{0.0};
    Guidance guidance{Guidance::automatic};
    LosAxis los_axis{LosAxis::body_x};
  };
  static Inputs inputs_of(const Model& model);
  // The phase made for these inputs, or null.
  const Phase* find(const Inputs& in, const Vec4& lambda, const Vec4& Hhat, const Vec4& worst) const;
  void add(const Inputs& in, const Vec4& lambda, const Vec4& Hhat, const Vec4& worst, const Phase& ph);
  std::size_t hits() const { return hits_; }

 private:
  struct Entry {
    Vec4 lambda, Hhat, worst;
    Phase phase;
  };
  Inputs inputs_;
  std::vector<Entry> entries_;  // all made for inputs_; at most kPhaseMemoEntries, the oldest replaced
  std::size_t next_{0};
  mutable std::size_t hits_{0};
};

// Validates the scenario (throws ScenarioError naming the key) and builds the model; with a memo, copies the
// phases it holds for the same inputs instead of making them (the same model bit for bit).
Model make_model(const Scenario& s, PhaseMemo* memo = nullptr);

}  // namespace ftcsim

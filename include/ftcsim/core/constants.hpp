// Every numerical threshold and limit of ftcsim, in one place (docs/model.md explains each).
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace ftcsim::limits {

// A singular value below kRankRelTol * sigma_max counts as zero in the pseudo-inverse and the rank.
inline constexpr double kRankRelTol = 1e-9;
// duration / dt must be an integer within max(kStepRatioAbsTol, kStepRatioUlps * eps * duration / dt):
// the rounding of the division itself, never a fraction of a step.
inline constexpr double kStepRatioAbsTol = 1e-9;
inline constexpr double kStepRatioUlps = 4.0;
// A pose component beyond this magnitude counts as diverged, like a non-finite one: squared errors of
// such a state would overflow the statistics [m or rad].
inline constexpr double kDivergedState = 1e100;
// A position error beyond this counts as diverged: no tracking task is 1000 km off, and an exponentially
// growing error crosses it within a few dozen steps, long before the statistics overflow [m].
inline constexpr double kDivergedError_m = 1e6;
// Kp dt at which the linear error dynamics e' = -Kp e become unstable under the integrator: explicit Euler
// |1 - x| > 1; classical RK4 |1 - x + x^2/2 - x^3/6 + x^4/24| > 1, whose real root is 2.7853 [-].
inline constexpr double kEulerUnstableKpDt = 2.0;
inline constexpr double kRk4UnstableKpDt = 2.785;
// Euler's error factor 1 - Kp dt turns negative beyond this: the error changes sign every step [-].
inline constexpr double kEulerOscillatesKpDt = 1.0;
// A health from this up to 100 is taken for a percentage in the error's hint (1.5 is more likely a typo) [-].
inline constexpr double kHealthPercentHintMin = 2.0;
// Robot sizes outside these get a warning (a unit slip, most likely): wheel radius and L, d [m].
inline constexpr double kPlausibleWheelRadiusMin_m = 0.005;
inline constexpr double kPlausibleWheelRadiusMax_m = 1.0;
inline constexpr double kPlausibleHalfSizeMin_m = 0.01;
inline constexpr double kPlausibleHalfSizeMax_m = 10.0;
// Actuator limits outside these get a warning. Speed at the wheel: a 0.05 m mecanum wheel at 1 rad/s moves 5 cm/s,
// at 200 rad/s 10 m/s, beyond any mecanum base (gear motors of such bases run at 10..100 rad/s at the output, e.g.
// goBILDA 5203 312 rpm = 32.7 rad/s). Acceleration: 30 rad/s reached in 3 ms to 30 s. Motor time constant: the
// mechanical time constant of small DC gear motors, 1 ms .. 1 s.
inline constexpr double kPlausibleWheelSpeedMin_rad_s = 1.0, kPlausibleWheelSpeedMax_rad_s = 200.0;
inline constexpr double kPlausibleWheelAccelMin_rad_s2 = 1.0, kPlausibleWheelAccelMax_rad_s2 = 1.0e4;
inline constexpr double kPlausibleMotorTimeConstantMin_s = 1.0e-3, kPlausibleMotorTimeConstantMax_s = 1.0;
inline constexpr double kRadPerSecondPerRpm = 2.0 * std::numbers::pi / 60.0;
// An onset t0 takes effect at the first sample k with k*dt >= t0 - kOnsetSlack_steps*dt.
inline constexpr double kOnsetSlack_steps = 1e-9;
// A time that far beyond any run (kMaxSteps) maps to this sample: "never", with no overflow of the index.
inline constexpr std::int64_t kNeverSample = std::int64_t{1} << 62;
// Inside this distance of the LOS point the last LOS heading is kept [m].
inline constexpr double kLosHoldDistance_m = 1e-3;
// Refuse runs longer than this, before anything is allocated.
inline constexpr std::int64_t kMaxSteps = 1'000'000'000;
// Roller angles must satisfy |gamma| < kMaxRollerAngle_deg.
inline constexpr double kMaxRollerAngle_deg = 90.0;
// Largest scenario or sweep file read [bytes].
inline constexpr std::size_t kMaxInputFileBytes = 4u * 1024u * 1024u;
// Deepest YAML nesting accepted in a scenario or sweep file.
inline constexpr int kMaxYamlDepth = 64;
// Most YAML nodes accepted in one file (guards against alias expansion).
inline constexpr std::size_t kMaxYamlNodes = 200'000;
// Most cases in one sweep.
inline constexpr std::size_t kMaxSweepCases = 10'000'000;
// An integer key read as a YAML number must be within this: every integer up to 2^53 is exact in a double.
inline constexpr double kMaxIntegerMagnitude = 1e15;
// Cases a sweep runs ahead of the oldest unfinished one (its memory bound): this many per thread, at least the
// minimum.
inline constexpr std::size_t kCaseWindowPerThread = 16;
inline constexpr std::size_t kCaseWindowMin = 64;
// The time-series bytes held before they are written [bytes].
inline constexpr std::size_t kOutputBufferBytes = std::size_t{1} << 20;
// Output directories (docs/robustness.md): the longest --out accepted, so that every file ftcsim writes below it
// (at most 40 more characters) stays within Linux's PATH_MAX of 4096, and NAME_MAX for one part of it.
inline constexpr std::size_t kMaxOutputPathChars = 4000;
inline constexpr std::size_t kMaxPathComponentChars = 255;
// Longest runs.csv record and runs.jsonl line that merge reads [bytes]; a row is a few kB, with 1,000 stored
// alarms under 100 kB.
inline constexpr std::size_t kMaxRunsLineBytes = std::size_t{4} << 20;
// Room reserved for a runs.jsonl line and a runs.csv row as they are built [bytes]: a kinematic case's are about
// 2,100 and 860, so neither grows by copying; a longer one grows as any string.
inline constexpr std::size_t kRowJsonBytes = 4096;
inline constexpr std::size_t kRowCsvBytes = 2048;
// Buffer of runs.csv and runs.jsonl as a sweep appends its rows [bytes], flushed at least this often: a
// signal ends the process with the buffer unwritten, so it loses at most the rows of the last interval (or of
// 64 kB), which --resume runs again.
inline constexpr std::size_t kRowsBufferBytes = std::size_t{64} << 10;
inline constexpr std::chrono::milliseconds kRowsFlushInterval{1000};
// Largest marker (DIR/.ftcsim) read [bytes]; ftcsim writes under 300.
inline constexpr std::size_t kMaxMarkerBytes = 65536;

// --- defaults written once ---
// The robot when a scenario gives no size (docs/scenario-format.md): wheel radius a, half length L, half width d [m].
inline constexpr double kDefaultWheelRadius_m = 0.05;
inline constexpr double kDefaultHalfLength_m = 0.30;
inline constexpr double kDefaultHalfWidth_m = 0.20;
// Steady-state window when the scenario gives none: this fraction of the duration.
inline constexpr double kDefaultSteadyWindowFraction = 0.1;
// |gamma| of every configuration preset [deg]; the presets differ only in the signs.
inline constexpr double kPresetRollerAngle_deg = 45.0;

// --- paths (docs/trajectories.md) ---
// Relative slack of a path's fit checks and of the rounding of a suggested value, so that a value the message
// suggests is accepted [-].
inline constexpr double kPathRelTol = 1e-12;
// A waypoint whose turn is below this is passed straight, without a blend arc [rad].
inline constexpr double kStraightTurn_rad = 1e-9;
// A turn within this of pi reverses the path: no blend arc can take it [rad].
inline constexpr double kReversalTurnMargin_rad = 1e-6;
// Largest reference CSV file read [bytes], and most rows.
inline constexpr std::size_t kMaxReferenceFileBytes = 64u * 1024u * 1024u;
// Rows of a CSV reference: what the resolved scenario, which holds every row, can carry and ftcsim read back
// (kMaxYamlNodes: 8 nodes a row of 7 columns; kMaxInputFileBytes: at most 191 bytes a row).
inline constexpr std::size_t kMaxReferenceRows = 20'000;
// Waypoints lie within this of the origin, so that every segment length, speed and time derived from them is
// finite (1e9 m: beyond any floor; a squared length stays far below the largest double) [m].
inline constexpr double kMaxPathCoordinate_m = 1e9;
// Consecutive psi samples further apart than this get a warning: the heading is interpolated as written,
// so a wrapped angle (3.1 then -3.1) turns the robot almost a full turn [rad].
// A sampled reference whose psi column steps by more than this between two rows gets the wrap warning [rad].
inline constexpr double kSampledHeadingJump_rad = std::numbers::pi;

// --- actuators and allocation (docs/allocation.md) ---
// A wheel whose motor speed is within this relative distance of omega_max counts as saturated.
inline constexpr double kSaturationRelTol = 1e-9;
// A phase whose delivered map B H A is within this of I (entrywise) delivers xi_c exactly, up to rounding: the
// fast path counts its twist shortfall as 0 instead of summing rounding noise.
inline constexpr double kExactTwistTol = 1e-12;
// Reconfigurations a run keeps beyond the model's phases (state.hpp, ReconfigurationCache): an intermittent
// fault or an estimate needs a few; a ramp's Hhat never repeats, so more would only hold memory (about 4 KB each
// with wls) [-].
inline constexpr std::size_t kReconfigurationCacheSize = 64;
// Phases a PhaseMemo keeps (make_model across the cases of a sweep on one thread): the healthy phase and the
// faulty ones of the last few cases, which differ in the onset only [-].
inline constexpr std::size_t kPhaseMemoEntries = 8;
// cgi: each pass fixes at least one wheel, so four passes always finish.
inline constexpr int kCgiMaxIterations = 4;
// wls: a step is feasible up to this relative overshoot of a bound (then clipped onto it).
inline constexpr double kWlsBoundTol = 1e-12;
// wls: a Lagrange multiplier above -kWlsMultiplierTol * max(1, |h|_inf) counts as non-negative.
inline constexpr double kWlsMultiplierTol = 1e-12;
// wls: the largest max_iterations a scenario may set.
inline constexpr std::int64_t kWlsMaxIterationsLimit = 10'000;
// direct: null-direction components and line determinants below this (relative) count as zero.
inline constexpr double kDirectNullTol = 1e-12;
// direct: a vertex is feasible up to this relative overshoot of a bound.
inline constexpr double kDirectFeasibilityTol = 1e-12;

// --- two failed wheels (docs/two-fault-control.md) ---
// The model's scope: at most this many dead wheels, and rank(B H) at least kMinSteeringRank (kinematics.hpp,
// health_scope); a third dead wheel leaves a single direction of motion.
inline constexpr int kMaxDeadWheels = 2;
inline constexpr int kMinSteeringRank = 2;
// |(c_u, c_v)| <= this (c a unit vector): the constraint is r = 0, the platform can only translate.
inline constexpr double kTranslationOnlyTol = 1e-9;
// |rho| below this fraction of the half diagonal sqrt(L^2 + d^2): the axle point counts as the centre.
inline constexpr double kAxleAtCentreRel = 1e-3;
// A captured set-point is released when the distance grows past this multiple of the capture radius.
inline constexpr double kCaptureReleaseFactor = 2.0;
// sin(a)/a is its series 1 - a^2/6 below this |a|: the next term, a^4/120, is under 1e-18 there [rad].
inline constexpr double kSincSeriesBelow_rad = 1e-4;
// The pose error takes cos(a) - 1 and sin(a) from their series to a^12 and a^11 below this |a|: the first terms
// left out, a^14/14! and a^13/13!, are under 5e-20 and 3e-18 there, below half an ulp of the values [rad].
inline constexpr double kPoseSeriesBelow_rad = 0.25;
// Two unit constraint vectors c within this (entrywise) are the same constraint: the unicycle law stays engaged.
inline constexpr double kSameConstraintTol = 1e-9;
// Below this reference speed the reference direction is held, and its rate counts as 0 [m/s].
inline constexpr double kUnicycleMinRefSpeed_m_s = 1e-9;
// The alignment phase on engaging a moving reference ends (Kanayama takes over) once both the forward axis and
// the reference direction are within asin(0.05) = 2.9 deg of eq. (12)'s velocity: the turn is done and the
// position error is small beside the reference speed (|Kp e| < 0.05 v_r across it) [-].
inline constexpr double kAlignedSin = 0.05;
// The held yaw rate of the alignment phase turns the heading error e by -k_psi dt sin(e) per step, whatever the
// integrator: it overshoots (changes sign every step) from k_psi dt = 1 and diverges from 2 [-].
inline constexpr double kAlignOscillatesGainDt = 1.0;
inline constexpr double kAlignUnstableGainDt = 2.0;

// --- sensors and fault detection (docs/fdi.md) ---
// sigma_enc of a sensors section that does not give one [rad/s].
inline constexpr double kDefaultEncoderNoise_rad_s = 0.05;
// Counts per wheel revolution of an encoder a sensors section does not describe: a 512-line optical incremental
// encoder read in quadrature (4 counts a line) on the wheel shaft, read at every control step (docs/fdi.md,
// "Sensors"). At 1 kHz one count is 3.07 rad/s: 0.89 rad/s RMS for one reading, 1.25 rad/s for a speed.
inline constexpr double kDefaultEncoderTicksPerRev = 2048;
// The speed residual's default window: long enough that one tick over it is at most this speed, so that the
// quantisation of counted speeds (bounded, and telescoping over a window) stays below the faults the detector
// is asked to see (docs/fdi.md, "The window") [rad/s]. 2048 counts at 1 kHz: 11 samples, 11 ms.
inline constexpr double kFdiWindowTickSpeed_rad_s = 0.3;
// CUSUM drift kappa and threshold h, in residual standard deviations: h = 7 gives a one-sided in-control run
// length of about 1.9e13 samples (Siegmund's approximation): 2.6 million hours per wheel, both sides, at 1 ms.
inline constexpr double kFdiDefaultDrift = 2.0;
inline constexpr double kFdiDefaultThreshold = 7.0;
// RLS forgetting factor per sample: a memory of dt / (1 - mu) = 1 s at dt = 1 ms.
inline constexpr double kFdiDefaultForgetting = 0.999;
// The RLS updates only while |m_i| >= this: slower wheels carry little information about lambda [rad/s].
inline constexpr double kFdiDefaultMinExcitation_rad_s = 0.5;
// Hhat_i follows lambda_hat_i when they differ by more than this, at most once per hold (PX4's failure
// detector holds 100 ms).
inline constexpr double kFdiDefaultHysteresis = 0.01;
inline constexpr double kFdiDefaultHold_s = 0.1;
// An estimate below this counts as a dead wheel (Hhat_i = 0), so the allocator drops it cleanly.
inline constexpr double kFdiDefaultDeadHealth = 0.05;
// RLS covariance before any information [1/(rad/s)^2].
inline constexpr double kFdiInitialCovariance = 1e6;
// Alarms kept with their times in a run's output (the count is always complete).
inline constexpr std::size_t kFdiMaxStoredAlarms = 1000;
// Hhat_i takes a wheel's estimate once its standard error is below this fraction of dead_health [-].
inline constexpr double kFdiConfidentFraction = 0.5;
// lambda_hat is compared with lambda this long after each onset [s].
inline constexpr double kFdiEstimateCheck_s = 1.0;
// On the dynamic plant (docs/fdi.md, "On the dynamic plant"): sigma of the motor-current sensor, as torque at the
// wheel, when the sensors section gives none [N m] (25 mA rms on a 6 A stall current of 2.38 N m).
inline constexpr double kDefaultCurrentNoise_Nm = 0.01;
// The torque RLS updates only while the expected torque is at least this [N m] (2 sigma of the default sensor).
inline constexpr double kFdiDefaultMinExcitation_Nm = 0.02;
// The lock test: the wheel's unexplained torque, low-passed over this window [s], may not exceed the most the floor
// can exert, a cos(gamma) mu N, times this margin (mu is not known better than that).
inline constexpr double kFdiLockWindow_s = 0.05;
inline constexpr double kFdiTractionMargin = 1.25;

// --- the dynamic plant (docs/dynamics.md, "Defaults", which gives the source of each) ---
// A 15 kg four-mecanum base, 0.6 m x 0.4 m, with 0.05 m wheels on 19.2:1 gear motors (312 rpm, 2.38 N m stall).
inline constexpr double kDefaultMass_kg = 15.0;
inline constexpr double kDefaultYawInertia_kgm2 = 0.65;      // a uniform 0.6 m x 0.4 m plate: m (l^2 + w^2) / 12
inline constexpr double kDefaultWheelInertia_kgm2 = 1.0e-3;  // 0.4 kg wheel (5e-4) + reflected rotor (about 4.4e-4)
inline constexpr double kDefaultWheelDamping_Nms = 2.0e-3;   // no-load torque at free speed / free speed
inline constexpr double kDefaultFriction = 0.7;              // rubber rollers on an indoor floor
inline constexpr double kDefaultSlipVelocity_m_s = 0.01;     // regularisation of Coulomb friction, not a material value
inline constexpr double kDefaultRollingResistance = 0.03;    // roller bearings and tread along the roller axis
inline constexpr double kDefaultStallTorque_Nm = 2.38;       // 24.3 kg cm
inline constexpr double kDefaultFreeSpeed_rad_s = 32.7;      // 312 rpm
inline constexpr double kDefaultMotorKp_Nms = 0.5;           // pole 0.5 on a bare (slipping) wheel at T = 1 ms
inline constexpr double kDefaultMotorKi_Nm = 10.0;           // integral time Kp / Ki = 50 ms
inline constexpr double kDefaultMotorPeriod_s = 1.0e-3;      // motor controllers run at 1 kHz
inline constexpr double kGravity_m_s2 = 9.80665;
// Most plant steps per motor period, and motor periods per control step.
inline constexpr int kMaxPlantSubsteps = 1000;
inline constexpr std::int64_t kMaxMotorStepsPerControlStep = 100000;
// Values outside these get a warning (a unit slip, most likely).
inline constexpr double kPlausibleMassMin_kg = 0.5, kPlausibleMassMax_kg = 500.0;
inline constexpr double kPlausibleFrictionMin = 0.05, kPlausibleFrictionMax = 2.0;
inline constexpr double kPlausibleStallTorqueMax_Nm = 200.0;
inline constexpr double kPlausibleRadiusMismatch = 0.2;      // |plant.wheel_radius / robot.wheel_radius - 1|
inline constexpr double kPlausibleFreeSpeedMax_rad_s = 500.0;
// Newton's method of the implicit plant step stops when no slip changes by more than kNewtonSlipTol v_s, or after
// kMaxNewtonIterations (counted in the run's figures).
inline constexpr double kNewtonSlipTol = 1e-3;
inline constexpr int kMaxNewtonIterations = 50;
inline constexpr int kMaxLineSearchHalvings = 30;
// A wheel whose slip across the roller exceeds this counts as slipping in the metrics [m/s].
inline constexpr double kSlippingSpeed_m_s = 0.05;

// Batched simulation (batch.hpp). The kernel's sin and cos reduce by pi/2 with products exact below 2^20
// multiples; beyond kBatchSinCosMax_rad (or not finite) a lane takes libm's. Within that range they are within
// kBatchSinCosMaxUlp of libm (tests/test_batch.cpp measures it).
inline constexpr double kBatchSinCosMax_rad = 1.0e5;
inline constexpr double kBatchSinCosMaxUlp = 2.0;
// Cases a sweep worker takes at a time and steps together where they can share packs: large enough to fill them,
// small enough to keep the sweep's window of outcomes (kCaseWindowPerThread) and its memory as they were.
inline constexpr std::size_t kBatchCases = 32;
// Near the end of a sweep a worker takes fewer, down to one pack of kBatchTailCases, so that the workers finish
// together (a chunk is at most a 1 / (kBatchChunksPerWorker x workers) share of the cases left).
inline constexpr std::size_t kBatchTailCases = 4;
inline constexpr std::size_t kBatchChunksPerWorker = 2;
// Axis values a thread reads, at least, when a sweep is loaded on several: each thread parses the base once, which
// costs about as much as reading one value.
inline constexpr std::size_t kSweepValuesPerThread = 64;
// Axis values applied in turn to one clone of the base when they are read: each keeps its nodes in the clone
// until it goes (yaml-cpp frees a document's nodes together), so this bounds what the clone holds.
inline constexpr std::size_t kSweepValuesPerClone = 32;

}  // namespace ftcsim::limits

// The sensors (docs/fdi.md, "Sensors"): the encoders measure each wheel's delivered speed over a step,
// optionally counted in ticks, plus Gaussian noise; the pose sensor adds Gaussian noise to eta. The controller
// sees only these; the metrics stay on the true pose.
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/random.hpp"
#include "ftcsim/core/types.hpp"

namespace ftcsim {

struct SensorSpec {
  bool present{false};            // a sensors section: the general loop runs and the time series shows them
  double encoder_noise_rad_s{limits::kDefaultEncoderNoise_rad_s};  // sigma_enc when sensors are present
  double encoder_ticks_per_rev{limits::kDefaultEncoderTicksPerRev};  // counts per revolution; 0: no quantisation
  double pose_noise_m{0.0};         // sigma_xy
  double pose_noise_rad{0.0};       // sigma_psi
  // The motor-current sensors of the dynamic plant, as torque at the wheel: sigma_tau [N m] as given (sensors.current);
  // absent: kDefaultCurrentNoise_Nm when the plant is dynamic (Model::current_sensor).
  std::optional<double> current_noise_Nm;
  bool current_given{false};  // a sensors.current key (refused with the kinematic plant)
};

// The encoders' per-run state: wheel angles and tick counts.
struct EncoderState {
  Vec4 angle_rad{Vec4::Zero()};
  Vec4 count{Vec4::Zero()};  // floor(angle / tick) at the start of the step
  Rng rng[kWheels];
};

// Standard deviation of the measured speed averaged over `samples` steps of dt_s [rad/s]: the noise, sigma^2 / samples,
// and the quantisation of a difference of two tick counts, (tick / (samples dt))^2 / 6 (two independent uniform
// rounding errors; the counts in between cancel).
inline double encoder_sigma(const SensorSpec& s, double dt_s, int samples = 1) {
  const double n = static_cast<double>(samples);
  double var = s.encoder_noise_rad_s * s.encoder_noise_rad_s / n;
  if (s.encoder_ticks_per_rev > 0) {
    const double q = 2.0 * kPi / s.encoder_ticks_per_rev / (n * dt_s);
    var += q * q / 6.0;
  }
  return std::sqrt(var);
}

// The speed residual's window when controller.fdi.window is absent [s]: one sample for an encoder without ticks; else
// the whole number of samples over which one tick is at most kFdiWindowTickSpeed_rad_s.
inline double default_fdi_window_s(const SensorSpec& s, double dt_s) {
  if (!(s.encoder_ticks_per_rev > 0)) return dt_s;
  const double tick_rad = 2.0 * kPi / s.encoder_ticks_per_rev;
  return std::max(1.0, std::ceil(tick_rad / limits::kFdiWindowTickSpeed_rad_s / dt_s - limits::kOnsetSlack_steps)) * dt_s;
}

// Measured speeds over the step of dt_s in which the wheels delivered omega [rad/s].
inline Vec4 measure_wheels(const SensorSpec& s, double dt_s, const Vec4& omega, EncoderState& e) {
  Vec4 y;
  for (int w = 0; w < kWheels; ++w) {
    e.angle_rad(w) += omega(w) * dt_s;
    if (s.encoder_ticks_per_rev > 0) {
      const double tick = 2.0 * kPi / s.encoder_ticks_per_rev;
      const double c = std::floor(e.angle_rad(w) / tick);
      y(w) = (c - e.count(w)) * tick / dt_s;
      e.count(w) = c;
    } else {
      y(w) = omega(w);
    }
    if (s.encoder_noise_rad_s > 0) y(w) += s.encoder_noise_rad_s * e.rng[w].normal();
  }
  return y;
}

// Measured motor torques [N m]: the mean delivered torque over the step plus Gaussian noise of sigma_Nm.
inline Vec4 measure_current(double sigma_Nm, const Vec4& tau_mean, Rng (&rng)[kWheels]) {
  Vec4 y = tau_mean;
  if (sigma_Nm > 0)
    for (int w = 0; w < kWheels; ++w) y(w) += sigma_Nm * rng[w].normal();
  return y;
}

// The pose the controller sees: eta plus noise (x, y, psi drawn in that order).
inline Pose measure_pose(const SensorSpec& s, const Pose& eta, Rng& rng) {
  const double nx = rng.normal(), ny = rng.normal(), npsi = rng.normal();
  return {eta(0) + s.pose_noise_m * nx, eta(1) + s.pose_noise_m * ny, eta(2) + s.pose_noise_rad * npsi};
}

}  // namespace ftcsim

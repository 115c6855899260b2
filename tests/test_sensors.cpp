// The sensors stage: encoder quantisation and noise, the residual sigma, and the pose sensor.
#include <catch2/catch.hpp>
#include <cmath>

#include "ftcsim/core/sensors.hpp"

using namespace ftcsim;

TEST_CASE("encoder_sigma adds the noise and the quantisation of two tick counts in quadrature") {
  SensorSpec s;
  s.encoder_noise_rad_s = 0.05;
  s.encoder_ticks_per_rev = 0;
  CHECK(encoder_sigma(s, 0.001) == 0.05);
  s.encoder_ticks_per_rev = 2048;
  const double q = 2 * kPi / 2048 / 0.001;  // one tick per step [rad/s]
  CHECK(encoder_sigma(s, 0.001) == Approx(std::sqrt(0.05 * 0.05 + q * q / 6)).epsilon(1e-14));
}

TEST_CASE("a noise-free encoder without ticks measures the delivered speed exactly") {
  SensorSpec s;
  s.encoder_noise_rad_s = 0;
  s.encoder_ticks_per_rev = 0;  // ticks_per_revolution: none
  EncoderState e;
  const Vec4 omega(1.0, -2.0, 0.0, 3.5);
  for (int k = 0; k < 10; ++k) CHECK(measure_wheels(s, 0.01, omega, e) == omega);
  CHECK(e.angle_rad(3) == Approx(0.35).epsilon(1e-14));
}

TEST_CASE("ticks: each measurement is a whole number of ticks per step, and their mean is the speed") {
  SensorSpec s;
  s.encoder_noise_rad_s = 0;
  s.encoder_ticks_per_rev = 100;
  const double dt = 0.001, tick = 2 * kPi / 100;
  EncoderState e;
  const Vec4 omega = Vec4::Constant(10.0);  // 10 rad/s: 0.01 rad, 0.159 ticks per step
  double sum = 0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const Vec4 y = measure_wheels(s, dt, omega, e);
    const double ticks = y(0) * dt / tick;
    CHECK(std::abs(ticks - std::round(ticks)) < 1e-9);
    CHECK((ticks == Approx(0.0).margin(1e-9) || ticks == Approx(1.0).margin(1e-9)));
    sum += y(0);
  }
  // The counts telescope: the mean is floor(angle / tick) tick / (n dt), within one tick over the whole run.
  CHECK(std::abs(sum / n - 10.0) <= tick / (n * dt));
}

TEST_CASE("encoder noise has the given standard deviation and zero mean, and is reproducible from the seed") {
  SensorSpec s;
  s.encoder_noise_rad_s = 0.2;
  s.encoder_ticks_per_rev = 0;  // the noise alone
  EncoderState a, b;
  for (int w = 0; w < kWheels; ++w) a.rng[w] = b.rng[w] = Rng(7, kStreamEncoder0 + static_cast<std::uint64_t>(w));
  const int n = 200000;
  double sum = 0, sumsq = 0;
  for (int k = 0; k < n; ++k) {
    const Vec4 y = measure_wheels(s, 0.001, Vec4::Constant(1.0), a);
    CHECK(measure_wheels(s, 0.001, Vec4::Constant(1.0), b) == y);
    sum += y(1) - 1.0;
    sumsq += (y(1) - 1.0) * (y(1) - 1.0);
  }
  const double mean = sum / n, sd = std::sqrt(sumsq / n - mean * mean);
  CHECK(std::abs(mean) < 5 * 0.2 / std::sqrt(n));              // 5 standard errors of the mean
  CHECK(std::abs(sd - 0.2) < 5 * 0.2 / std::sqrt(2.0 * n));      // 5 standard errors of the sd
}

TEST_CASE("the pose sensor adds its noise per component, and nothing when the noise is zero") {
  SensorSpec s;
  Rng rng(3, kStreamPose);
  const Pose eta(1.0, 2.0, 0.5);
  CHECK(measure_pose(s, eta, rng) == eta);
  s.pose_noise_m = 0.01;
  s.pose_noise_rad = 0.0;
  Rng r1(3, kStreamPose), r2(3, kStreamPose);
  const Vec3 y = measure_pose(s, eta, r1);
  const double nx = r2.normal(), ny = r2.normal();
  CHECK(y(0) == eta(0) + 0.01 * nx);
  CHECK(y(1) == eta(1) + 0.01 * ny);
  CHECK(y(2) == eta(2));
}

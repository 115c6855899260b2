// Streamed statistics against their definitions computed directly on a short series.
#include <catch2/catch.hpp>
#include <vector>

#include "ftcsim/core/metrics.hpp"

using namespace ftcsim;

TEST_CASE("error statistics equal rms, mean, max, final and steady-state mean |e| of the series") {
  const std::vector<double> e = {0.5, -1.0, 0.25, 2.0, -0.75};
  ErrorAccumulator acc;
  for (std::size_t k = 0; k < e.size(); ++k) acc.add(Eigen::Array4d(e[k], 2 * e[k], -e[k], std::abs(e[k])), 3 * std::abs(e[k]), k >= 3);
  const ErrorStats s = acc.stats();
  double sq = 0, sum = 0;
  for (double x : e) sq += x * x, sum += x;
  CHECK(s.rms(0) == Approx(std::sqrt(sq / 5)));
  CHECK(s.rms(1) == Approx(2 * std::sqrt(sq / 5)));
  CHECK(s.mean(2) == Approx(-sum / 5));
  CHECK(s.max_abs(0) == 2.0);
  CHECK(s.final(0) == -0.75);
  CHECK(s.steady_state(0) == Approx((2.0 + 0.75) / 2));
  // The pose component (here 3 |e|) has the same statistics, from its own sums.
  CHECK(s.rms(4) == Approx(3 * std::sqrt(sq / 5)));
  CHECK(s.mean(4) == Approx(3 * (0.5 + 1.0 + 0.25 + 2.0 + 0.75) / 5));
  CHECK(s.max_abs(4) == 6.0);
  CHECK(s.final(4) == 2.25);
  CHECK(s.steady_state(4) == Approx(3 * (2.0 + 0.75) / 2));
}

TEST_CASE("actuation statistics: peaks, saturated time in steps times dt, and the twist shortfall") {
  ActuationAccumulator acc;
  acc.add(Vec4(1, -5, 0, 2), Vec4(1, -2.5, 0, 0), Vec3(0.3, 0, -0.4), 0u);
  acc.add_flags(0b0010u, 0b0001u, 0u);
  acc.add(Vec4(-3, 1, 0, 0), Vec4(-3, 0.5, 0, 0), Vec3(0, 0, 0), 0u);
  acc.add_flags(0b0011u, 0u, 0u);
  // Wheel 4 told dead: its command of 9 and its saturation do not count; its delivered speed does.
  acc.add(Vec4(0, 0, 0, 9), Vec4(0, 0, 0, 0.5), Vec3(0, 0, 0), 0b1000u);
  acc.add_flags(0b1000u, 0u, 0b1000u);
  const ActuationStats s = acc.stats(0.01);
  CHECK(s.peak_commanded_rad_s == Vec4(3, 5, 0, 2));
  CHECK(s.peak_delivered_rad_s == Vec4(3, 2.5, 0, 0.5));
  CHECK(s.saturated_time_s(0) == Approx(0.01));
  CHECK(s.saturated_time_s(1) == Approx(0.02));
  CHECK(s.saturated_time_s(3) == 0.0);
  CHECK(s.rate_limited_time_s(0) == Approx(0.01));
  CHECK(s.shortfall_max == Approx(0.5));
  CHECK(s.shortfall_rms == Approx(std::sqrt(0.25 / 3)));
  CHECK(s.shortfall_rms_components(2) == Approx(std::sqrt(0.16 / 3)));
}

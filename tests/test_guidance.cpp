// Line-of-sight heading: aim point, look-ahead and the hold radius.
#include <catch2/catch.hpp>

#include "ftcsim/core/guidance.hpp"

using namespace ftcsim;

TEST_CASE("without LOS the heading reference is the trajectory's, with feed-forward") {
  Circle c;
  c.derive();
  LosState los{0.0};
  const Reference r = c.at(2.0);
  const HeadingReference h = heading_reference(false, c, r, 2.0, 0.0, 0.0, Pose(5, 5, 1), los, true);
  CHECK(h.psi_c_rad == r.eta_d(2));
  CHECK(h.feed_forward);
}

TEST_CASE("LOS aims at the reference point, or at the one lookahead seconds ahead") {
  Circle c;
  c.radius_m = 1.0;
  c.speed_m_s = 0.5;
  c.derive();
  LosState los{0.0};
  const Pose eta(0, 0, 0);  // at the centre: the aim point is where the reference is
  const double t = 1.0, la = 0.8;
  const Reference r = c.at(t);
  const HeadingReference now = heading_reference(true, c, r, t, 0.0, 0.0, eta, los, true);
  CHECK(now.psi_c_rad == Approx(0.5 * t));  // the angle of the reference point seen from the centre
  CHECK_FALSE(now.feed_forward);
  const HeadingReference ahead = heading_reference(true, c, r, t, la, 0.0, eta, los, true);
  CHECK(ahead.psi_c_rad == Approx(0.5 * (t + la)));
  CHECK(los.held_rad == Approx(0.5 * (t + la)));
}

TEST_CASE("inside the hold radius the last LOS heading is kept; RK4 stages never update it") {
  const Setpoint sp{Pose(1, 1, 0)};
  LosState los{0.25};
  const Reference r = sp.at(0);
  const HeadingReference far = heading_reference(true, sp, r, 0, 0, 0.0, Pose(0, 0, 0), los, false);
  CHECK(far.psi_c_rad == Approx(kPi / 4));
  CHECK(los.held_rad == 0.25);  // update_hold false
  heading_reference(true, sp, r, 0, 0, 0.0, Pose(0, 0, 0), los, true);
  CHECK(los.held_rad == Approx(kPi / 4));
  const double d = 0.5 * limits::kLosHoldDistance_m;
  const HeadingReference near = heading_reference(true, sp, r, 0, 0, 0.0, Pose(1 - d, 1 + d * 0.3, 0), los, true);
  CHECK(near.psi_c_rad == Approx(kPi / 4));
}

// Every trajectory's eta_d_dot against a central finite difference of its eta_d, and its position acceleration
// against a central finite difference of eta_d_dot.
#include <catch2/catch.hpp>

#include "ftcsim/core/reference.hpp"

using namespace ftcsim;

namespace {
constexpr double kStep_s = 1e-5;   // central difference step
constexpr double kFdTol = 1e-7;    // O(h^2) truncation plus rounding at these amplitudes

void check_derivative(const Trajectory& tr, const char* what) {
  for (double t : {0.0, 0.37, 3.1, 17.9, 42.0}) {
    const Reference r = reference_at(tr, t);
    const Reference a = reference_at(tr, t + kStep_s), b = reference_at(tr, t - kStep_s);
    Vec3 fd = (a.eta_d - b.eta_d) / (2 * kStep_s);
    fd(2) = wrap_angle(a.eta_d(2) - b.eta_d(2)) / (2 * kStep_s);  // across the +-pi seam
    INFO(what << " at t = " << t);
    CHECK((fd - r.eta_d_dot).cwiseAbs().maxCoeff() <= kFdTol);
    const Vec2 fd_acc = (a.eta_d_dot.head<2>() - b.eta_d_dot.head<2>()) / (2 * kStep_s);
    const Vec2 acc = std::visit([t](const auto& x) { return x.accel_m_s2(t); }, tr);
    CHECK((fd_acc - acc).cwiseAbs().maxCoeff() <= kFdTol);
  }
}
}  // namespace

TEST_CASE("eta_d_dot and the acceleration equal central finite differences for every trajectory") {
  check_derivative(Setpoint{Pose(1, 2, 0.3)}, "setpoint");
  for (bool cw : {false, true})
    for (HeadingMode h : {HeadingMode::fixed, HeadingMode::tangent})
      for (double period : {0.0, 9.0}) {
        Circle c;
        c.center_m = Vec2(0.5, -1);
        c.radius_m = 1.7;
        c.speed_m_s = 0.4;
        c.period_s = period;
        c.clockwise = cw;
        c.phase_rad = 0.3;
        c.heading = h;
        c.heading_rad = 0.2;
        c.derive();
        check_derivative(c, cw ? "clockwise circle" : "counter-clockwise circle");
      }
  for (HeadingMode h : {HeadingMode::fixed, HeadingMode::tangent}) {
    Line l;
    l.start_m = Vec2(1, 1);
    l.velocity_m_s = Vec2(-0.2, 0.35);
    l.heading = h;
    check_derivative(l, "line");
    FigureEight e;
    e.amplitude_m = Vec2(1.5, 0.7);
    e.period_s = 23.0;
    e.heading = h;
    e.derive();
    check_derivative(e, "figure eight");
  }
}

TEST_CASE("a clockwise circle runs clockwise with the tangent heading pointing along the motion") {
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.5;
  c.clockwise = true;
  c.heading = HeadingMode::tangent;
  c.derive();
  CHECK(c.omega_rad_s == Approx(-0.25));
  const Reference r = c.at(1.0);
  const Vec2 v = r.eta_d_dot.head<2>();
  CHECK(v.norm() == Approx(0.5));
  CHECK(std::cos(r.eta_d(2)) * v.x() + std::sin(r.eta_d(2)) * v.y() == Approx(0.5));  // heading along v
  const Vec2 p = r.eta_d.head<2>();
  CHECK(p.x() * v.y() - p.y() * v.x() < 0);  // angular momentum about the centre is negative: clockwise
}

// Waypoint paths and sampled references: times from the trapezoid formula, corner behaviour, and every
// derivative against a central finite difference.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/reference.hpp"

using namespace ftcsim;

namespace {

constexpr double kStep_s = 1e-5;  // central difference step
constexpr double kFdTol = 1e-7;

Waypoints square(double blend_m, HeadingMode h = HeadingMode::fixed) {
  Waypoints w;
  w.points = {Vec3(0, 0, 0), Vec3(2, 0, 0.5), Vec3(2, 2, 1.5), Vec3(0, 2, 3.0), Vec3(0, 0, 4.0)};
  w.max_speed_m_s = 0.3;
  w.max_acceleration_m_s2 = 0.5;
  w.blend_radius_m = blend_m;
  w.heading = h;
  w.derive();
  return w;
}

// Times at least `margin` away from every speed-phase boundary, where the acceleration jumps.
std::vector<double> interior_times(const Waypoints& w, int n, double margin) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, w.plan->end_time_s);
  std::vector<double> out;
  while (static_cast<int>(out.size()) < n) {
    const double t = u(rng);
    bool ok = t > margin && t < w.plan->end_time_s - margin;
    for (const auto& ph : w.plan->phases) ok = ok && std::abs(t - ph.t0_s) > margin;
    if (ok) out.push_back(t);
  }
  return out;
}

template <class Traj>
void check_fd(const Traj& tr, double t) {
  const Reference r = tr.at(t), a = tr.at(t + kStep_s), b = tr.at(t - kStep_s);
  INFO("t = " << t);
  const Vec3 fd = (a.eta_d - b.eta_d) / (2 * kStep_s);
  CHECK((fd - r.eta_d_dot).cwiseAbs().maxCoeff() <= kFdTol);
  const Vec2 fd_acc = (a.eta_d_dot.head<2>() - b.eta_d_dot.head<2>()) / (2 * kStep_s);
  CHECK((fd_acc - tr.accel_m_s2(t)).cwiseAbs().maxCoeff() <= kFdTol);
}

}  // namespace

TEST_CASE("A square without blends stops at every corner and takes four trapezoids") {
  const Waypoints w = square(0.0);
  // One side: accelerate to v over v/a, cruise, decelerate: T = L / v + v / a (v^2 / a = 0.18 m <= L = 2 m).
  const double side_s = 2.0 / 0.3 + 0.3 / 0.5;
  CHECK(w.plan->end_time_s == Approx(4 * side_s).epsilon(1e-12));
  CHECK(w.plan->length_m == Approx(8.0).epsilon(1e-12));
  const Vec2 corners[] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}};
  for (int k = 0; k <= 4; ++k) {
    const Reference r = w.at(k * side_s);
    INFO("corner " << k);
    CHECK((r.eta_d.head<2>() - corners[k]).norm() < 1e-9);
    CHECK(r.eta_d_dot.head<2>().norm() < 1e-9);
  }
  // Mid-side: cruising at max_speed along the side's direction.
  const Reference mid = w.at(1.5 * side_s);
  CHECK(mid.eta_d(0) == Approx(2.0).margin(1e-12));
  CHECK(mid.eta_d(1) == Approx(1.0).margin(1e-9));
  CHECK(mid.eta_d_dot(1) == Approx(0.3).epsilon(1e-12));
  // Before the start and after the end the reference holds still.
  CHECK(w.at(-1.0).eta_d_dot.norm() == 0.0);
  CHECK(w.at(w.plan->end_time_s + 5).eta_d_dot.norm() == 0.0);
  CHECK(w.at(w.plan->end_time_s + 5).eta_d.head<2>().norm() < 1e-12);
}

TEST_CASE("A segment too short to reach max_speed gets a triangle profile") {
  Waypoints w;
  w.points = {Vec3(0, 0, 0), Vec3(0.03, 0.04, 0)};  // 0.05 m < v^2 / a = 0.18 m
  w.max_speed_m_s = 0.3;
  w.max_acceleration_m_s2 = 0.5;
  w.derive();
  CHECK(w.plan->end_time_s == Approx(2 * std::sqrt(0.05 / 0.5)).epsilon(1e-12));
  const double peak = w.at(w.plan->end_time_s / 2).eta_d_dot.head<2>().norm();
  CHECK(peak == Approx(std::sqrt(0.05 * 0.5)).epsilon(1e-12));  // v_peak = sqrt(L a)
}

TEST_CASE("Blended corners keep the speed and cut each corner by the arc") {
  const double r = 0.2;  // sqrt(a r) = 0.316 m/s >= max_speed: the arcs are taken at full speed
  const Waypoints w = square(r);
  // Each of the 3 corners replaces 2 r of line by a quarter circle.
  const double length = 8.0 - 3 * (2 * r - kPi * r / 2);
  CHECK(w.plan->length_m == Approx(length).epsilon(1e-12));
  CHECK(w.plan->end_time_s == Approx(length / 0.3 + 0.3 / 0.5).epsilon(1e-12));  // one trapezoid for the whole path
  // Mid-arc of the first corner: at full speed, r (sqrt 2 - 1) from the corner (2, 0).
  double closest = 1e9, speed_there = 0;
  for (double t = 5; t < 9; t += 1e-3) {
    const Reference q = w.at(t);
    const double d = (q.eta_d.head<2>() - Vec2(2, 0)).norm();
    if (d < closest) {
      closest = d;
      speed_there = q.eta_d_dot.head<2>().norm();
    }
  }
  CHECK(closest == Approx(r * (std::sqrt(2.0) - 1)).epsilon(1e-5));
  CHECK(speed_there == Approx(0.3).epsilon(1e-12));
  // The speed never exceeds max_speed, and the path is C1: no velocity jump anywhere.
  Vec2 prev = w.at(0).eta_d_dot.head<2>();
  for (double t = 1e-3; t < w.plan->end_time_s; t += 1e-3) {
    const Vec2 v = w.at(t).eta_d_dot.head<2>();
    CHECK(v.norm() <= 0.3 * (1 + 1e-12));
    CHECK((v - prev).norm() <= 0.3 / 0.2 * 0.3 * 1e-3 * 1.01 + 0.5 * 1e-3);  // |dv| <= (v^2/r + a) dt
    prev = v;
  }
}

TEST_CASE("A tight blend slows to sqrt(a r) on the arc and accelerates again after it") {
  const double r = 0.1, vmax = 0.3, a = 0.5, v_arc = std::sqrt(a * r);  // 0.2236 < 0.3
  const Waypoints w = square(r);
  double v_min_near_corner = 1e9, v_peak = 0;
  for (double t = 0; t < w.plan->end_time_s; t += 1e-3) {
    const Reference q = w.at(t);
    const double v = q.eta_d_dot.head<2>().norm();
    v_peak = std::max(v_peak, v);
    if ((q.eta_d.head<2>() - Vec2(2, 0)).norm() < 0.05) v_min_near_corner = std::min(v_min_near_corner, v);
    // Centripetal plus tangential acceleration: the tangential part is at most a, the centripetal v^2 / r <= a.
    const Vec2 acc = w.accel_m_s2(t);
    CHECK(acc.norm() <= std::sqrt(2.0) * a * (1 + 1e-9));
  }
  CHECK(v_peak == Approx(vmax).epsilon(1e-12));
  CHECK(v_min_near_corner == Approx(v_arc).epsilon(1e-9));
}

TEST_CASE("Waypoint paths: eta_d_dot and the acceleration equal central finite differences") {
  for (double blend : {0.0, 0.2, 0.1})
    for (HeadingMode h : {HeadingMode::fixed, HeadingMode::tangent, HeadingMode::waypoints}) {
      const Waypoints w = square(blend, h);
      INFO("blend " << blend << ", heading " << to_string(h));
      for (double t : interior_times(w, 40, 1e-3)) check_fd(w, t);
    }
}

TEST_CASE("Waypoint headings: tangent follows the arcs, waypoints are met at their stations") {
  const Waypoints t = square(0.2, HeadingMode::tangent);
  CHECK(t.at(1.0).eta_d(2) == Approx(0.0).margin(1e-12));
  CHECK(t.at(t.plan->end_time_s).eta_d(2) == Approx(3 * kPi / 2).epsilon(1e-12));  // unwrapped: three left turns
  const Waypoints p = square(0.0, HeadingMode::waypoints);
  const double side_s = 2.0 / 0.3 + 0.3 / 0.5;
  for (int k = 0; k <= 4; ++k) CHECK(p.at(k * side_s).eta_d(2) == Approx(p.points[static_cast<std::size_t>(k)](2)).margin(1e-9));
  // Mid-side the heading is half-way: linear in arc length.
  CHECK(p.at(1.5 * side_s).eta_d(2) == Approx(1.0).margin(1e-9));
}

TEST_CASE("Waypoint paths that cannot be planned name the key and the fix") {
  auto fails = [](Waypoints w, Field key, const std::string& text) {
    try {
      w.derive();
      FAIL("no error");
    } catch (const ScenarioError& e) {
      CHECK(e.field() == key);
      CHECK_THAT(e.problem() + " (" + e.expected() + ")", Catch::Contains(text));
    }
  };
  Waypoints w = square(0.0);
  w.plan.reset();
  w.points[2] = w.points[1];
  fails(w, Field(FieldId::trajectory_points, 2), "zero length");
  w = square(0.0);
  w.blend_radius_m = 1.5;  // the middle sides are 2 m and carry a 1 r cut at each end
  fails(w, FieldId::trajectory_blend_radius, "at most 1 m");
  w = square(0.0);
  w.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
  w.blend_radius_m = 0.1;
  fails(w, Field(FieldId::trajectory_points, 1), "turns back on itself");
  w.points = {Vec3(0, 0, 0)};
  fails(w, FieldId::trajectory_points, "at least 2");
}

TEST_CASE("Sampled references: linear reproduces a line, Hermite a cubic, the spline interpolates its knots") {
  auto table = [](std::vector<double> t, auto f, bool with_velocity, auto df) {
    auto tb = std::make_shared<SampleTable>();
    for (double x : t) {
      tb->t_s.push_back(x);
      tb->eta.push_back(f(x));
      if (with_velocity) tb->eta_dot.push_back(df(x));
    }
    return tb;
  };
  const std::vector<double> knots = {0.0, 0.7, 1.1, 2.5, 3.0, 4.2, 5.0};
  auto line = [](double t) { return Vec3(1 + 0.2 * t, -0.5 + 0.1 * t, 0.3 - 0.05 * t); };
  auto dline = [](double) { return Vec3(0.2, 0.1, -0.05); };
  auto cubic = [](double t) { return Vec3(0.1 * t * t * t - t, 0.5 * t * t, std::sin(0.0) + 0.02 * t * t * t); };
  auto dcubic = [](double t) { return Vec3(0.3 * t * t - 1, t, 0.06 * t * t); };

  Sampled lin;
  lin.table = table(knots, line, false, dline);
  lin.derive();
  Sampled herm;
  herm.table = table(knots, cubic, true, dcubic);
  herm.interpolation = Interpolation::cubic;
  herm.derive();
  Sampled spl;
  spl.table = table(knots, cubic, false, dcubic);
  spl.interpolation = Interpolation::cubic;
  spl.derive();
  for (double t = 0.013; t < 5.0; t += 0.0917) {
    INFO("t = " << t);
    CHECK((lin.at(t).eta_d - line(t)).norm() < 1e-12);
    CHECK((lin.at(t).eta_d_dot - dline(t)).norm() < 1e-12);
    CHECK((herm.at(t).eta_d - cubic(t)).norm() < 1e-12);  // Hermite is exact for cubics
    CHECK((herm.at(t).eta_d_dot - dcubic(t)).norm() < 1e-11);
    check_fd(herm, t);
    check_fd(spl, t);
    bool near_knot = false;
    for (double k : knots) near_knot = near_knot || std::abs(t - k) < 1e-3;
    if (!near_knot) check_fd(lin, t);
  }
  for (double k : knots) CHECK((spl.at(k).eta_d - cubic(k)).norm() < 1e-12);
  // Natural end conditions, and a continuous slope at every inner knot.
  CHECK(spl.accel_m_s2(0.0).norm() < 1e-12);
  CHECK(spl.accel_m_s2(5.0).norm() < 1e-12);
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    const Vec3 left = spl.at(knots[i] - 1e-9).eta_d_dot, right = spl.at(knots[i] + 1e-9).eta_d_dot;
    CHECK((left - right).norm() < 1e-7);
  }
  // Outside the table: the first and last rows, at rest.
  CHECK((spl.at(-1).eta_d - cubic(0)).norm() < 1e-12);
  CHECK(spl.at(-1).eta_d_dot.norm() == 0.0);
  CHECK((spl.at(9).eta_d - cubic(5)).norm() < 1e-12);
  CHECK(spl.at(9).eta_d_dot.norm() == 0.0);
}

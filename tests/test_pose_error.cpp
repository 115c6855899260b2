// The pose error (mean displacement of the wheel contact points) against hand values and a world-frame
// computation, and the actuation figures that leave out a wheel the controller is told is dead.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

constexpr double kL = 0.30, kD = 0.20;  // half length and half width [m]

ContactPoints rectangle() {
  ContactPoints p;
  p.x_m << kL, -kL, -kL, kL;  // wheel order front_left, rear_left, rear_right, front_right
  p.y_m << kD, kD, -kD, -kD;
  return p;
}

// Independent of pose_error_m: each contact point placed in the world by both poses, libm's cos and sin.
double world_frame(const ContactPoints& p, const Pose& eta, const Pose& eta_d) {
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    const double px = p.x_m(i), py = p.y_m(i);
    const double ax = eta(0) + std::cos(eta(2)) * px - std::sin(eta(2)) * py;
    const double ay = eta(1) + std::sin(eta(2)) * px + std::cos(eta(2)) * py;
    const double dx = eta_d(0) + std::cos(eta_d(2)) * px - std::sin(eta_d(2)) * py;
    const double dy = eta_d(1) + std::sin(eta_d(2)) * px + std::cos(eta_d(2)) * py;
    sum += std::hypot(dx - ax, dy - ay);
  }
  return sum / 4;
}

double pose_of(const ContactPoints& p, const Pose& eta, const Pose& eta_d) {
  Vec3 e = eta_d - eta;
  e(2) = wrap_angle(e(2));
  return pose_error_m(p, e, std::cos(eta(2)), std::sin(eta(2)));
}

struct Samples {
  static constexpr bool kWantsSamples = true;
  std::vector<double> pose, pos, t;
  std::vector<Pose> eta, eta_d;
  std::vector<Vec4> qdot;
  std::vector<unsigned> saturated, known_dead;
  void sample(const Sample& s) {
    pose.push_back(s.e_pose_m);
    pos.push_back(s.e_pos_m);
    t.push_back(s.t_s);
    eta.push_back(s.eta);
    eta_d.push_back(s.eta_d);
    qdot.push_back(s.qdot);
    saturated.push_back(s.saturated);
    known_dead.push_back(s.known_dead);
  }
};

}  // namespace

TEST_CASE("pure translation: the pose error is the position error, whatever the heading") {
  const ContactPoints p = rectangle();
  for (double psi : {0.0, 0.7, -2.9, 3.1})
    CHECK(pose_of(p, Pose(1.0, 2.0, psi), Pose(1.03, 1.96, psi)) == Approx(0.05).epsilon(1e-14));
}

TEST_CASE("pure rotation: every contact point moves 2 sin(|e_psi| / 2) sqrt(L^2 + d^2)") {
  const ContactPoints p = rectangle();
  const double r = std::sqrt(kL * kL + kD * kD);
  // Both sides of the series' bound (0.25 rad), and angles past pi that wrap.
  for (double e : {1e-9, 1e-3, 0.1, 0.2499999, 0.25, 0.2500001, 1.0, 3.0, -2.0, 4.0}) {
    const double expect = 2 * std::abs(std::sin(e / 2)) * r;
    INFO("e_psi " << e);
    CHECK(pose_of(p, Pose(0.4, -0.3, 0.0), Pose(0.4, -0.3, e)) == Approx(expect).epsilon(1e-14));
  }
}

TEST_CASE("a translation and a quarter turn, worked by hand") {
  // eta = (0, 0, 0), eta_d = (0, 0.1, pi/2): front_left (0.3, 0.2) goes to (-0.2, 0.4), a displacement (-0.5, 0.2);
  // rear_left (-0.3, 0.2) to (-0.2, -0.2): (0.1, -0.4); rear_right (-0.3, -0.2) to (0.2, -0.2): (0.5, 0);
  // front_right (0.3, -0.2) to (0.2, 0.4): (-0.1, 0.6).
  const double expect = (std::sqrt(0.29) + std::sqrt(0.17) + 0.5 + std::sqrt(0.37)) / 4;
  CHECK(pose_of(rectangle(), Pose(0, 0, 0), Pose(0, 0.1, kPi / 2)) == Approx(expect).epsilon(1e-14));
  // The same relative pose seen from a robot turned by 1 rad and moved: the error does not depend on the frame.
  const double c = std::cos(1.0), s = std::sin(1.0);
  const Pose eta(2.0, -1.0, 1.0), eta_d(2.0 - 0.1 * s, -1.0 + 0.1 * c, 1.0 + kPi / 2);
  CHECK(pose_of(rectangle(), eta, eta_d) == Approx(expect).epsilon(1e-13));
}

TEST_CASE("random poses: the body-frame formula equals the contact points placed in the world") {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> xy(-3, 3), ang(-4, 4), small(-0.3, 0.3);
  const ContactPoints p = rectangle();
  for (int i = 0; i < 2000; ++i) {
    const Pose eta(xy(g), xy(g), ang(g));
    // Half of the cases with a heading error near the series' bound.
    const Pose eta_d(eta(0) + small(g), eta(1) + small(g), eta(2) + (i % 2 ? ang(g) : small(g)));
    const double w = world_frame(p, eta, eta_d);
    REQUIRE(std::abs(pose_of(p, eta, eta_d) - w) <= 1e-14 + 1e-12 * w);
  }
}

TEST_CASE("the run's pose statistics are those of its samples; with no heading error they are the position's") {
  Scenario s;
  s.robot.configuration = 4;
  s.robot.half_length_m = kL;
  s.robot.half_width_m = kD;
  s.trajectory = Setpoint{Pose(0.0, 0.0, 0.0)};
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 5.0;
  SECTION("a heading error: rms, mean, max, final and steady state from the samples, placed in the world") {
    s.initial_pose = Pose(-0.8, 0.8, -1.2);
    const Model model = make_model(s);
    Samples rec;
    const RunResult r = simulate(model, rec);
    REQUIRE(r.status == RunStatus::ok);
    double sumsq = 0, sum = 0, mx = 0, ss = 0;
    std::int64_t ss_n = 0;
    for (std::size_t k = 0; k < rec.pose.size(); ++k) {
      const double w = world_frame(model.contacts, rec.eta[k], rec.eta_d[k]);
      REQUIRE(rec.pose[k] == Approx(w).epsilon(1e-12).margin(1e-15));
      // The contact points are centred: the mean of the norms is at least the norm of the mean, |e_xy|.
      REQUIRE(rec.pose[k] >= rec.pos[k] * (1 - 1e-15));
      sumsq += w * w;
      sum += w;
      mx = std::max(mx, w);
      if (static_cast<std::int64_t>(k) >= model.k_steady_begin) {
        ss += w;
        ++ss_n;
      }
    }
    const double n = static_cast<double>(rec.pose.size());
    CHECK(r.metrics.rms(4) == Approx(std::sqrt(sumsq / n)).epsilon(1e-12));
    CHECK(r.metrics.mean(4) == Approx(sum / n).epsilon(1e-12));
    CHECK(r.metrics.max_abs(4) == Approx(mx).epsilon(1e-12));
    CHECK(r.metrics.final(4) == Approx(world_frame(model.contacts, rec.eta.back(), rec.eta_d.back())).epsilon(1e-12));
    CHECK(r.metrics.steady_state(4) == Approx(ss / static_cast<double>(ss_n)).epsilon(1e-12));
    // The heading error adds to the position error: 1.2 rad at the start, on top of 1.13 m.
    CHECK(r.metrics.max_abs(4) > r.metrics.max_abs(3) + 0.01);
    CHECK(r.metrics.rms(4) > r.metrics.rms(3));
  }
  SECTION("no heading error: the pose error is the position error at every sample") {
    s.initial_pose = Pose(-0.8, 0.8, 0.0);
    const Model model = make_model(s);
    Samples rec;
    const RunResult r = simulate(model, rec);
    for (std::size_t k = 0; k < rec.pose.size(); ++k) REQUIRE(rec.pose[k] == Approx(rec.pos[k]).epsilon(1e-12).margin(1e-15));
    CHECK(r.metrics.rms(4) == Approx(r.metrics.rms(3)).epsilon(1e-12));
  }
}

namespace {
// The circle with front_left dead from onset_s, the fault-unaware pinv (which keeps commanding it), the health true.
Scenario pinv_circle(double onset_s, double max_speed_rad_s) {
  Scenario s;
  s.robot.configuration = 4;
  Circle c;
  c.radius_m = 2.0;
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Pose(2.1, -0.1, 0.1);
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 30.0;
  FaultSpec f;
  f.wheel = 0;
  f.health = 0.0;
  f.onset_s = onset_s;
  s.faults = {f};
  s.controller.allocation = Allocation::pinv;
  s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(max_speed_rad_s);
  return s;
}
}  // namespace

TEST_CASE("peak commanded speed leaves out a wheel while the controller is told it is dead") {
  for (double limit : {kUnlimited, 1e6}) {  // the fast path, and the sampled loop with limits that never bind
    INFO("limit " << limit);
    const Model model = make_model(pinv_circle(20.0, limit));
    REQUIRE(model.stages.linear_map == std::isinf(limit));
    Samples rec;
    const RunResult r = simulate(model, rec);
    REQUIRE(r.status == RunStatus::ok);
    double before = 0, after = 0, other = 0;
    for (std::size_t k = 0; k < rec.qdot.size(); ++k) {
      const bool dead = rec.t[k] >= 20.0 - 1e-9;
      REQUIRE(rec.known_dead[k] == (dead ? 1u : 0u));
      (dead ? after : before) = std::max(dead ? after : before, std::abs(rec.qdot[k](0)));
      other = std::max(other, std::abs(rec.qdot[k](1)));
    }
    REQUIRE(after > 0.5);  // pinv keeps commanding the dead wheel: leaving it out matters
    CHECK(r.actuation.peak_commanded_rad_s(0) == before);
    CHECK(r.actuation.peak_commanded_rad_s(1) == other);
    CHECK(r.actuation.peak_delivered_rad_s(0) == Approx(before).epsilon(1e-15));  // lambda = 1 before the onset
  }
}

TEST_CASE("saturated time leaves out a wheel while the controller is told it is dead") {
  // A limit the circle's wheels reach (about 4 to 5.7 rad/s at 0.2 m/s): every wheel saturates, the dead one too.
  const Model model = make_model(pinv_circle(10.0, 3.0));
  Samples rec;
  const RunResult r = simulate(model, rec);
  REQUIRE(r.status == RunStatus::ok);
  std::int64_t counted[4] = {}, dead_saturated = 0;
  for (std::size_t k = 0; k + 1 < rec.saturated.size(); ++k) {  // the last sample takes no step
    for (int w = 0; w < 4; ++w)
      if (((rec.saturated[k] >> w) & 1u) && !((rec.known_dead[k] >> w) & 1u)) ++counted[w];
    dead_saturated += (rec.saturated[k] & rec.known_dead[k] & 1u);
  }
  REQUIRE(dead_saturated > 100);  // the dead wheel's command is clipped after the onset: leaving it out matters
  REQUIRE(counted[0] > 100);      // and before it
  for (int w = 0; w < 4; ++w) CHECK(r.actuation.saturated_time_s(w) == Approx(static_cast<double>(counted[w]) * 1e-3).epsilon(1e-12));
}

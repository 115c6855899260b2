// guidance: unicycle. The command is exactly achievable, respects wheel limits, converges without chattering,
// and leaves every case with rank 3 to eq. (12).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "ftcsim/core/simulate.hpp"

using namespace ftcsim;

namespace {

struct Recorder {
  static constexpr bool kWantsSamples = true;
  std::vector<double> t, r_c, e_pos, psi, psi_c;
  std::vector<Vec3> xi_c;
  std::vector<Vec4> qdot;
  std::vector<bool> uni;
  void sample(const Sample& s) {
    t.push_back(s.t_s);
    r_c.push_back(s.xi_c(2));
    e_pos.push_back(s.e_pos_m);
    psi.push_back(s.eta(2));
    psi_c.push_back(s.psi_c_rad);
    xi_c.push_back(s.xi_c);
    qdot.push_back(s.qdot);
    uni.push_back(s.unicycle);
  }
  // Sign changes of the commanded yaw rate over t >= t0 (exact zeros carry no sign).
  int sign_changes(double t0) const {
    int n = 0, last = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < t0 - 1e-9) continue;
      const int sg = (r_c[k] > 0) - (r_c[k] < 0);
      if (sg != 0) {
        if (last != 0 && sg != last) ++n;
        last = sg;
      }
    }
    return n;
  }
  double peak_from(double t0) const {
    double m = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 - 1e-9) m = std::max(m, e_pos[k]);
    return m;
  }
  double rms_from(double t0) const {
    double s = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 - 1e-9) {
        s += e_pos[k] * e_pos[k];
        ++n;
      }
    return std::sqrt(s / n);
  }
};

const std::pair<int, int> kPairs[6] = {{1, 2}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {3, 4}};

// The Table 3 platform and start (docs/paper-reproduction.md), a target 3 m away, 30 s.
Scenario setpoint_case(int configuration, std::pair<int, int> pair, Guidance g) {
  Scenario s;
  s.robot.half_length_m = 0.25;
  s.robot.half_width_m = 0.10;
  s.robot.configuration = configuration;
  s.faults = {{pair.first - 1, 0.0, 0.0}, {pair.second - 1, 0.0, 0.0}};
  s.controller.guidance = g;
  s.trajectory = Setpoint{Pose(2.4, 1.8, 0.0)};
  s.initial_pose = Pose();
  s.simulation.dt_s = 0.1;
  s.simulation.duration_s = 30.0;
  return s;
}

// The Table 4 base: circle of 13 m at 0.2 m/s, faults at 20 s.
Scenario circle_case(int configuration, std::pair<int, int> pair, Guidance g) {
  Scenario s = setpoint_case(configuration, pair, g);
  s.faults = {{pair.first - 1, 0.0, 20.0}, {pair.second - 1, 0.0, 20.0}};
  Circle c;
  c.radius_m = 13.0 / (2 * kPi);
  c.speed_m_s = 0.2;
  s.trajectory = c;
  s.initial_pose = Pose(c.radius_m + 0.09, -0.12, 0.1);
  s.simulation.duration_s = 65.0;
  return s;
}

}  // namespace

TEST_CASE("the unicycle command satisfies c . xi = 0 to 1e-12 in every mode") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int cfg = 1; cfg <= 4; ++cfg)
    for (auto pair : kPairs)
      for (int task = 0; task < 2; ++task) {
        const Scenario s = task == 0 ? setpoint_case(cfg, pair, Guidance::unicycle) : circle_case(cfg, pair, Guidance::unicycle);
        const Model model = make_model(s);
        const Phase& ph = model.phases.back();
        REQUIRE(ph.unicycle);
        UnicycleState st;
        for (int trial = 0; trial < 200; ++trial) {
          const Pose eta(u(rng), u(rng), u(rng));
          const double t = 20 + std::abs(u(rng));
          const Reference r = reference_at(model.trajectory, t);
          const UnicycleCommand cmd = std::visit(
              [&](const auto& tr) {
                return unicycle_command(UnicyclePlatform{model.unicycle, model.Kp, ph.axle, ph.alloc.A,
                                                         model.actuators.max_speed_rad_s, false, model.reference_stands_still},
                                        tr, UnicycleSample{r, t, eta, std::cos(eta(2)), std::sin(eta(2))}, st);
              },
              model.trajectory);
          CHECK(std::abs(ph.axle.c.dot(cmd.xi_c)) <= 1e-12 * std::max(1.0, cmd.xi_c.norm()));
          // Achievable: B Hhat (B Hhat)^+ xi = xi.
          const Mat34 BH = model.kin.B * ph.Hhat.asDiagonal();
          CHECK((BH * ph.alloc.A * cmd.xi_c - cmd.xi_c).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, cmd.xi_c.norm()));
        }
      }
}

TEST_CASE("translation_only (constraint r = 0): eq. (12)'s translation with no yaw rate") {
  VirtualAxle ax;
  ax.mode = AxleMode::translation_only;
  ax.c = Vec3(0, 0, 1);
  const Vec3 Kp(2, 3, 2);
  const Reference r{Pose(1.0, -2.0, 0.5), Vec3(0.1, 0.2, 0.0)};
  const Pose eta(0.5, -1.0, 0.3);
  UnicycleState st;
  const UnicycleGains gains;
  const Mat43 A = Mat43::Zero();
  const Vec4 unlimited = Vec4::Constant(kUnlimited);
  const UnicycleCommand u = unicycle_command(UnicyclePlatform{gains, Kp, ax, A, unlimited, false, false}, Circle{},
                                             UnicycleSample{r, 0.0, eta, std::cos(eta(2)), std::sin(eta(2))}, st);
  const Vec3 w(0.1 + 2 * 0.5, 0.2 + 3 * -1.0, 0.0);
  const Vec3 expected = J(eta(2)).transpose() * w;
  CHECK(u.xi_c(2) == 0.0);
  CHECK(u.xi_c(0) == Approx(expected(0)).epsilon(1e-14));
  CHECK(u.xi_c(1) == Approx(expected(1)).epsilon(1e-14));
  CHECK(st.engagements == 1);
}

TEST_CASE("set-points: all 24 cases end within 0.02 m, with at most two yaw-rate sign changes in the last 10 s") {
  for (int cfg = 1; cfg <= 4; ++cfg)
    for (auto pair : kPairs) {
      INFO("configuration " << cfg << ", failed wheels " << pair.first << " and " << pair.second);
      const Model model = make_model(setpoint_case(cfg, pair, Guidance::unicycle));
      REQUIRE_FALSE(model.stages.linear_map);
      Recorder rec;
      REQUIRE(simulate(model, rec).status == RunStatus::ok);
      CHECK(rec.e_pos.back() < 0.02);
      CHECK(rec.sign_changes(20.0) <= 2);
      CHECK(rec.uni.front());
    }
}

TEST_CASE("set-points at 10 rad/s wheel limits: commands within the limits, and every case converges") {
  for (int cfg = 1; cfg <= 4; ++cfg)
    for (auto pair : kPairs) {
      INFO("configuration " << cfg << ", failed wheels " << pair.first << " and " << pair.second);
      Scenario s = setpoint_case(cfg, pair, Guidance::unicycle);
      s.robot.max_wheel_speed_rad_s.value = Vec4::Constant(10.0);
      const Model model = make_model(s);
      Recorder rec;
      const RunResult res = simulate(model, rec);
      REQUIRE(res.status == RunStatus::ok);
      CHECK(rec.e_pos.back() < 0.02);
      for (const Vec4& q : rec.qdot) CHECK(q.cwiseAbs().maxCoeff() <= 10.0 * (1 + 1e-12));
      CHECK(res.actuation.saturated_time_s.maxCoeff() > 0);  // the limit does act
    }
}

TEST_CASE("circle: the unicycle law beats LOS after the onset in all 24 cases, and does not chatter") {
  int half = 0;
  for (int cfg = 1; cfg <= 4; ++cfg)
    for (auto pair : kPairs) {
      INFO("configuration " << cfg << ", failed wheels " << pair.first << " and " << pair.second);
      Recorder los, uni;
      REQUIRE(simulate(make_model(circle_case(cfg, pair, Guidance::automatic)), los).status == RunStatus::ok);
      REQUIRE(simulate(make_model(circle_case(cfg, pair, Guidance::unicycle)), uni).status == RunStatus::ok);
      const double r_los = los.rms_from(20.0), r_uni = uni.rms_from(20.0);
      CHECK(r_uni < r_los);
      half += r_uni <= 0.5 * r_los;
      CHECK(uni.sign_changes(25.0) * 10 <= los.sign_changes(25.0));
    }
  CHECK(half >= 22);
}

// The Table 4 base on a circle of radius r at speed v, centred so that the start is where the base's is
// relative to the circle (0.09 m outside, 0.12 m behind).
Scenario small_circle_case(int configuration, std::pair<int, int> pair, Guidance g, double r_m, double v_m_s) {
  Scenario s = circle_case(configuration, pair, g);
  Circle& c = std::get<Circle>(s.trajectory);
  c.center_m = Vec2(c.radius_m - r_m, 0.0);
  c.radius_m = r_m;
  c.speed_m_s = v_m_s;
  return s;
}

TEST_CASE("circles of radius 1-3 m at 0.1-0.3 m/s: unicycle's whole-run RMS below LOS's for every configuration "
          "and pair") {
  const double radii_m[] = {1.0, 1.5, 2.0, 3.0}, speeds_m_s[] = {0.1, 0.2, 0.3};
  for (const double dt : {0.1, 0.001})
    for (int cfg = 1; cfg <= 4; ++cfg)
      for (auto pair : kPairs) {
        const bool axle_at_centre = cfg <= 2 && (pair == std::pair{1, 3} || pair == std::pair{2, 4});
        if (dt < 0.1 && !axle_at_centre) continue;  // the centre law has no alignment to do; dt 0.1 covers it
        for (const double r : radii_m)
          for (const double v : speeds_m_s) {
            INFO("dt " << dt << " s, configuration " << cfg << ", failed wheels " << pair.first << " and "
                       << pair.second << ", radius " << r << " m, speed " << v << " m/s");
            Scenario los = small_circle_case(cfg, pair, Guidance::automatic, r, v);
            Scenario uni = small_circle_case(cfg, pair, Guidance::unicycle, r, v);
            los.simulation.dt_s = uni.simulation.dt_s = dt;
            const RunResult a = simulate(make_model(los)), b = simulate(make_model(uni));
            REQUIRE(b.status == RunStatus::ok);
            CHECK(b.metrics.rms(3) < a.metrics.rms(3));  // rms(3): position [m]
          }
      }
}

TEST_CASE("the alignment phase: the transient is about v_r e0 / k_psi, a fraction of Kanayama's alone") {
  // Configuration 2, front-left and rear-right dead (the axle at the centre), r = 3 m at 0.1 m/s, dt 1 ms: at the
  // onset the forward axis is e0 = 1.45 rad off the reference direction, and Kanayama's turn rate is v_r k_theta.
  Scenario s = small_circle_case(2, {1, 3}, Guidance::unicycle, 3.0, 0.1);
  s.simulation.dt_s = 0.001;
  Recorder fast, kanayama;
  REQUIRE(simulate(make_model(s), fast).status == RunStatus::ok);
  s.controller.unicycle.emplace().k_psi_1_s = 0.0;
  REQUIRE(simulate(make_model(s), kanayama).status == RunStatus::ok);
  std::size_t k0 = 0;
  while (!fast.uni[k0]) ++k0;
  const double e0 = std::abs(wrap_angle(fast.psi_c[k0] - fast.psi[k0]));
  CHECK(e0 > 1.3);  // the case is a hard one
  const double bound_m = 0.1 * e0 / UnicycleGains{}.k_psi_1_s;  // |w| times the integral of sin e_h
  CHECK(fast.peak_from(20.0) <= fast.e_pos[k0] + bound_m);
  CHECK(kanayama.peak_from(20.0) >= 3 * fast.peak_from(20.0));
  CHECK(fast.rms_from(20.0) <= 0.25 * kanayama.rms_from(20.0));
  // Both settle to the same tracking: the alignment phase hands over to the same Kanayama law.
  CHECK(fast.rms_from(60.0) < 1e-4);
  CHECK(kanayama.rms_from(60.0) < 1e-3);
  CHECK(fast.sign_changes(25.0) == 0);
}

TEST_CASE("identical models give identical runs: configurations 1 and 3 with wheels 2 and 3 failed") {
  Recorder a, b;
  const RunResult ra = simulate(make_model(circle_case(1, {2, 3}, Guidance::unicycle)), a);
  const RunResult rb = simulate(make_model(circle_case(3, {2, 3}, Guidance::unicycle)), b);
  CHECK(std::abs(ra.metrics.rms(3) - rb.metrics.rms(3)) <= 1e-9 * ra.metrics.rms(3));
  CHECK(std::abs(a.rms_from(20.0) - b.rms_from(20.0)) <= 1e-9 * a.rms_from(20.0));
}

TEST_CASE("with rank 3 the unicycle guidance is eq. (12), bit for bit, on the fast path") {
  Scenario s = circle_case(2, {1, 2}, Guidance::unicycle);
  s.faults = {{2, 0.0, 20.0}};  // one dead wheel: rank 3 throughout
  const Model pu = make_model(s);
  REQUIRE(pu.stages.linear_map);
  REQUIRE(pu.warnings.size() == 1);
  CHECK(pu.warnings[0].field == Field(FieldId::controller_guidance));
  s.controller.guidance = Guidance::automatic;
  const Model pa = make_model(s);
  Recorder a, b;
  simulate(pu, a);
  simulate(pa, b);
  REQUIRE(a.e_pos.size() == b.e_pos.size());
  for (std::size_t k = 0; k < a.e_pos.size(); ++k) REQUIRE(a.e_pos[k] == b.e_pos[k]);
}

TEST_CASE("the unicycle law engages at the onset and runs eq. (12) before it") {
  Recorder rec;
  const Model model = make_model(circle_case(2, {1, 3}, Guidance::unicycle));
  const RunResult res = simulate(model, rec);
  CHECK(res.unicycle_engagements == 1);
  for (std::size_t k = 0; k < rec.t.size(); ++k) CHECK(rec.uni[k] == (rec.t[k] >= 20.0 - 1e-9));
}

TEST_CASE("a later partial fault of a working wheel keeps the law engaged, with its axis sign") {
  Scenario s = circle_case(2, {1, 3}, Guidance::unicycle);
  s.faults.push_back({1, 0.5, 40.0});  // rear_left at half health: same dead pair, same constraint
  const Model model = make_model(s);
  REQUIRE(model.phases.size() == 3);
  REQUIRE(model.phases[2].unicycle);
  Recorder rec;
  const RunResult res = simulate(model, rec);
  CHECK(res.unicycle_engagements == 1);
  // The yaw-rate command stays continuous across t = 40 s (no re-engagement, no turn-around).
  const std::size_t k40 = 400;
  CHECK(std::abs(rec.r_c[k40] - rec.r_c[k40 - 1]) < 0.05);
}

namespace {

// The sampled Euler loop with ideal wheels, but the law sees the pose through Gaussian noise (sigma_xy [m],
// sigma_psi [rad]); the errors are measured on the true pose. Returns the time series of the true run.
Recorder run_with_pose_noise(const Model& model, double sigma_xy, double sigma_psi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nxy(0.0, sigma_xy), npsi(0.0, sigma_psi);
  Recorder rec;
  Pose eta = model.eta0;
  UnicycleState ust;
  LosState los{eta(2)};
  std::size_t iph = 0;
  for (std::int64_t k = 0; k <= model.steps; ++k) {
    const double t = static_cast<double>(k) * model.dt_s;
    while (iph + 1 < model.phases.size() && model.phases[iph + 1].k_begin <= k) ++iph;
    const Phase& ph = model.phases[iph];
    const Pose meas(eta + Vec3(nxy(rng), nxy(rng), npsi(rng)));
    const double c = std::cos(meas(2)), s = std::sin(meas(2));
    const Reference r = reference_at(model.trajectory, t);
    Twist xi_c;
    if (ph.unicycle) {
      xi_c = std::visit(
          [&](const auto& tr) {
            return unicycle_command(UnicyclePlatform{model.unicycle, model.Kp, ph.axle, ph.alloc.A,
                                                     model.actuators.max_speed_rad_s, false, model.reference_stands_still},
                                    tr, UnicycleSample{r, t, meas, c, s}, ust)
                .xi_c;
          },
          model.trajectory);
    } else {
      ust.engaged = false;
      const HeadingReference h = std::visit(
          [&](const auto& tr) {
            return heading_reference(ph.line_of_sight, tr, r, t, model.lookahead_s, ph.los_axis_rad, meas, los, true);
          },
          model.trajectory);
      xi_c = control_law(model.Kp, r, h, meas, c, s);
    }
    Vec3 e = r.eta_d - eta;
    rec.t.push_back(t);
    rec.r_c.push_back(xi_c(2));
    rec.e_pos.push_back(std::hypot(e(0), e(1)));
    const Vec3 xi = ph.M * xi_c;
    const double ct = std::cos(eta(2)), st = std::sin(eta(2));
    eta += model.dt_s * Vec3(ct * xi(0) - st * xi(1), st * xi(0) + ct * xi(1), xi(2));
  }
  return rec;
}

}  // namespace

TEST_CASE("with 2 mm / 2 mrad pose noise the unicycle law tracks, does not chatter, and does not hunt") {
  constexpr double kSigmaXy_m = 0.002, kSigmaPsi_rad = 0.002;
  int side_pairs = 0;
  for (int cfg = 1; cfg <= 4; ++cfg)
    for (int ip = 0; ip < 6; ++ip) {
      const auto pair = kPairs[ip];
      INFO("configuration " << cfg << ", failed wheels " << pair.first << " and " << pair.second);
      const std::uint64_t seed = 100 * static_cast<std::uint64_t>(cfg) + static_cast<std::uint64_t>(ip);
      const Model pc = make_model(circle_case(cfg, pair, Guidance::unicycle));
      const Recorder circle = run_with_pose_noise(pc, kSigmaXy_m, kSigmaPsi_rad, seed);
      const Recorder los = run_with_pose_noise(make_model(circle_case(cfg, pair, Guidance::automatic)), kSigmaXy_m,
                                               kSigmaPsi_rad, seed);
      CHECK(circle.rms_from(25.0) < 3 * kSigmaXy_m);
      CHECK(circle.rms_from(25.0) < 0.1 * los.rms_from(25.0));
      // The yaw-rate noise is Kp sigma / |rho|. Where |rho| >= 0.15 m (or the axle is the centre) it stays well
      // below the body's turn rate on the circle (0.097 rad/s): the sign holds. At |rho| = 0.071 m (side pairs
      // of configurations 3-4) Kp = 2/s flips it about once a second; Kp = 1/s tracks as well and holds it.
      const VirtualAxle& ax = pc.phases.back().axle;
      if (ax.mode == AxleMode::centre_lookahead && std::abs(ax.rho_m) < 0.1) {
        ++side_pairs;
        CHECK(circle.sign_changes(25.0) > 20);  // the documented case: if this fails, update docs
        Scenario slow = circle_case(cfg, pair, Guidance::unicycle);
        slow.controller.gain = Vec3::Constant(1.0);
        const Recorder c1 = run_with_pose_noise(make_model(slow), kSigmaXy_m, kSigmaPsi_rad, seed);
        CHECK(c1.sign_changes(25.0) <= 5);  // of 400 samples
        CHECK(c1.rms_from(25.0) < 3 * kSigmaXy_m);
      } else {
        CHECK(circle.sign_changes(25.0) <= 5);
      }
      // Set-point: a capture radius above the noise (10 mm, released at 20 mm) stops the robot for good.
      Scenario sp = setpoint_case(cfg, pair, Guidance::unicycle);
      sp.controller.unicycle.emplace().capture_radius_m = 0.01;
      const Recorder setpoint = run_with_pose_noise(make_model(sp), kSigmaXy_m, kSigmaPsi_rad, seed + 50);
      CHECK(setpoint.e_pos.back() < 0.02);
      CHECK(setpoint.sign_changes(20.0) <= 2);
    }
  CHECK(side_pairs == 4);
}

TEST_CASE("LOS with los_axis forward turns the achievable axis, and equals body_x where that axis is body x") {
  // Configuration 2, failed front pair: the forward axis is body x, so both options are the same law.
  Scenario s = circle_case(2, {1, 4}, Guidance::line_of_sight);
  const Model bx = make_model(s);
  s.controller.los_axis = LosAxis::forward;
  const Model fw = make_model(s);
  CHECK(fw.phases.back().los_axis_rad == 0.0);
  Recorder a, b;
  simulate(bx, a);
  simulate(fw, b);
  for (std::size_t k = 0; k < a.e_pos.size(); ++k) REQUIRE(a.e_pos[k] == b.e_pos[k]);
  // Side pair: the axis is body y.
  Scenario side = circle_case(2, {1, 2}, Guidance::line_of_sight);
  side.controller.los_axis = LosAxis::forward;
  CHECK(std::abs(make_model(side).phases.back().los_axis_rad) == Approx(kPi / 2));
}

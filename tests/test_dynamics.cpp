// The dynamic plant (docs/dynamics.md): the rigid limit, the power balance, closed-form accelerations, mirror
// symmetry, the motor loop and the validation of the plant section.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <vector>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/io/output/run.hpp"

using namespace ftcsim;

namespace {

struct PoseRecorder {
  static constexpr bool kWantsSamples = true;
  std::vector<Pose> eta;
  std::vector<Vec4> tau, slip;
  void sample(const Sample& s) {
    eta.push_back(s.eta);
    if (s.dyn_step) {
      tau.push_back(s.dyn_step->tau);
      slip.push_back(s.dyn_step->slip);
    }
  }
};

// The paper's Tables 1-2 circle (scenarios/paper/table12_base.yaml) without its fault.
Scenario table1_circle() {
  Scenario s;
  s.robot.wheel_radius_m = 0.05;
  s.robot.half_length_m = 0.25;
  s.robot.half_width_m = 0.10;
  s.robot.configuration = 4;
  s.controller.allocation = Allocation::weighted_pinv;
  s.controller.gain = Vec3::Constant(2.0);
  Circle c;
  c.radius_m = 13.0 / (2.0 * kPi);
  c.speed_m_s = 0.2;
  c.heading = HeadingMode::fixed;
  s.trajectory = c;
  s.initial_pose = Pose(c.radius_m + 0.09, -0.12, 0.1);
  s.simulation.dt_s = 0.1;
  s.simulation.duration_s = 65.0;
  return s;
}

PlantSpec dynamic_plant() {
  PlantSpec p;
  p.type = PlantType::dynamic;
  return p;
}

std::vector<Pose> poses(const Scenario& s) {
  const Model m = make_model(s);
  PoseRecorder rec;
  const RunResult r = simulate(m, rec);
  REQUIRE(r.status == RunStatus::ok);
  return rec.eta;
}

double rms_position_difference(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  REQUIRE(a.size() == b.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k].head<2>() - b[k].head<2>()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.size()));
}

// A plant built through make_model (so that the geometry, loads and mass matrix are the model's).
DynamicPlant plant_of(const PlantSpec& p, int configuration = 1) {
  Scenario s;
  s.robot.configuration = configuration;
  s.plant = p;
  s.trajectory = Setpoint{};
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 1.0;
  return make_model(s).dyn;
}

}  // namespace

TEST_CASE("rigid limit: as the contact and the motor loop stiffen, the dynamic plant converges to the kinematic one") {
  Scenario kin = table1_circle();
  kin.controller.hold = Hold::zero_order;  // the dynamic plant holds the command over the step
  const std::vector<Pose> reference = poses(kin);
  // Stiffer at each setting: friction up, slip scale down; unlimited torque; a loop of about 1000 rad/s.
  const double mu[] = {1, 3, 10, 30}, vs[] = {1e-2, 1e-3, 1e-4, 1e-5};
  std::vector<double> diff;
  for (int i = 0; i < 4; ++i) {
    Scenario s = table1_circle();
    PlantSpec p = dynamic_plant();
    p.friction = mu[i];
    p.slip_velocity_m_s = vs[i];
    p.motor.stall_torque_Nm = p.motor.max_torque_Nm = 1e6;
    p.motor.free_speed_rad_s = 1e6;
    p.motor.period_s = 1e-4;
    p.motor.kp_Nms = 10.0;   // Kp T / J_w = 1: stable on a slipping wheel
    p.motor.ki_Nm = 100.0;
    s.plant = p;
    diff.push_back(rms_position_difference(poses(s), reference));
  }
  INFO("RMS position difference [m] per setting: " << diff[0] << ", " << diff[1] << ", " << diff[2] << ", " << diff[3]);
  for (int i = 1; i < 4; ++i) CHECK(diff[i] < diff[i - 1]);
  CHECK(diff[3] < 1e-3);
}

TEST_CASE("energy: with no torque and no damping the kinetic energy never increases, and stays once slip is gone") {
  PlantSpec p = dynamic_plant();
  p.wheel_damping_Nms = 0.0;
  p.rolling_resistance = 0.0;
  for (int config : {1, 4}) {
    for (const Vec2& c : {Vec2(0, 0), Vec2(0.05, -0.03)}) {
      p.com_offset_m = c;
      const DynamicPlant P = plant_of(p, config);
      // The body moves and turns and no wheel matches it: every wheel slips.
      DynamicState x;
      x.nu = Twist(0.4, -0.3, 0.8);
      x.omega = Vec4(3.0, -5.0, 1.0, 0.0);
      Pose eta(0, 0, 0);
      const double e0 = kinetic_energy(P, x);
      double prev = e0, max_rise = -1.0;
      for (int k = 0; k < 5000; ++k) {
        plant_substep(P, 1e-3, Vec4::Zero(), 0u, x, eta);
        const double e = kinetic_energy(P, x);
        max_rise = std::max(max_rise, e - prev);
        prev = e;
      }
      INFO("configuration " << config << ", offset " << c.transpose() << ": E0 " << e0 << " J, largest rise " << max_rise << " J");
      CHECK(max_rise <= 1e-13 * e0);  // rounding only
      CHECK(prev < 0.9 * e0);
    }
  }
  // Straight ahead with the wheels too slow (8 rad/s would roll): by symmetry no side force and no turn, so the slip
  // dies out (a turning body needs slip for its centripetal force, so there it never does); then the energy stays.
  p.com_offset_m = Vec2::Zero();
  const DynamicPlant P = plant_of(p);
  DynamicState x;
  x.nu = Twist(0.4, 0.0, 0.0);
  x.omega = Vec4::Constant(3.0);
  Pose eta(0, 0, 0);
  for (int k = 0; k < 5000; ++k) plant_substep(P, 1e-3, Vec4::Zero(), 0u, x, eta);
  CHECK(contact_forces(P, x.nu, x.omega).sigma.cwiseAbs().maxCoeff() < 1e-9 * P.vs);
  const double settled = kinetic_energy(P, x);
  for (int k = 0; k < 5000; ++k) plant_substep(P, 1e-3, Vec4::Zero(), 0u, x, eta);
  CHECK(std::abs(kinetic_energy(P, x) - settled) <= 1e-12 * settled);
  CHECK(settled > 0.0);
}

TEST_CASE("straight-line acceleration from rest: (m + 4 J_w / a^2) u' = 4 tau / a without slip, mu g cos(gamma) sliding") {
  PlantSpec p = dynamic_plant();
  p.wheel_damping_Nms = 0.0;
  p.rolling_resistance = 0.0;
  p.friction = 0.7;
  const DynamicPlant P = plant_of(p);
  const double a = 0.05, m = p.mass_kg, Jw = p.wheel_inertia_kgm2, g = limits::kGravity_m_s2;
  // Rollers at 45 deg alternate, so equal torques drive straight ahead (the y forces cancel).
  SECTION("gripping: tau well below the traction limit a cos(gamma) mu N") {
    const double tau = 0.1;  // the traction limit is 0.05 / sqrt(2) * 0.7 * 36.8 = 0.91 N m
    DynamicState x;
    Pose eta(0, 0, 0);
    const double h = 1e-4;
    double u_prev = 0.0;
    for (int k = 0; k < 20000; ++k) {
      u_prev = x.nu(0);
      plant_substep(P, h, Vec4::Constant(tau), 0u, x, eta);
    }
    const double expected = 4 * tau / a / (m + 4 * Jw / (a * a));
    CHECK((x.nu(0) - u_prev) / h == Approx(expected).epsilon(1e-6));
    CHECK(std::abs(x.nu(1)) < 1e-12);
    CHECK(std::abs(x.nu(2)) < 1e-12);
  }
  SECTION("sliding: every wheel spins; the floor pushes mu N cos(gamma) per wheel") {
    const double tau = 2.0;  // above the traction limit
    DynamicState x;
    Pose eta(0, 0, 0);
    const double h = 1e-4;
    double u_prev = 0.0, w_prev = 0.0;
    for (int k = 0; k < 5000; ++k) {
      u_prev = x.nu(0);
      w_prev = x.omega(0);
      plant_substep(P, h, Vec4::Constant(tau), 0u, x, eta);
    }
    // |sigma| / v_s is in the hundreds by now: sat() is 1 to a few 1e-6.
    const double N = m * g / 4, c = 1 / std::sqrt(2.0);
    CHECK((x.nu(0) - u_prev) / h == Approx(4 * 0.7 * N * c / m).epsilon(1e-4));
    CHECK((x.omega(0) - w_prev) / h == Approx((tau - a * c * 0.7 * N) / Jw).epsilon(1e-4));
  }
}

TEST_CASE("mirror-image faults give mirror-image paths") {
  // Configuration 1 is symmetric about the body x axis: front_left <-> front_right, rear_left <-> rear_right.
  Scenario s;
  s.robot.configuration = 1;
  Line l;
  l.velocity_m_s = Vec2(0.3, 0.0);
  s.trajectory = l;
  s.initial_pose = Pose(0, 0, 0);
  s.simulation.dt_s = 0.001;
  s.simulation.duration_s = 10.0;
  s.plant = dynamic_plant();
  FaultSpec f;
  f.onset_s = 2.0;
  for (FaultKind kind : {FaultKind::locked, FaultKind::free_rolling, FaultKind::step}) {
    f.kind = kind;
    f.health = 0.3;
    Scenario a = s, b = s;
    f.wheel = 0;  // front_left
    a.faults = {f};
    f.wheel = 3;  // front_right
    b.faults = {f};
    const std::vector<Pose> pa = poses(a), pb = poses(b);
    double worst = 0.0, travel = 0.0;
    for (std::size_t k = 0; k < pa.size(); ++k) {
      worst = std::max({worst, std::abs(pa[k](0) - pb[k](0)), std::abs(pa[k](1) + pb[k](1)), std::abs(pa[k](2) + pb[k](2))});
      travel = std::max(travel, std::abs(pa[k](1)) + std::abs(pa[k](2)));
    }
    INFO(to_string(kind) << ": worst mirror mismatch " << worst << ", largest |y| + |psi| " << travel);
    CHECK(worst < 1e-12);
    CHECK(travel > 1e-6);  // the fault does steer the path off the axis, so the check is not trivial
  }
}

TEST_CASE("the motor loop: torque-speed line, conditional integration, and a locked wheel held at 0") {
  DynamicPlant P = plant_of(dynamic_plant());
  // The line: full stall torque at rest, none at free speed, half at half speed; a torque against the motion is
  // not limited by it (only by tau_max).
  CHECK(torque_limit(P, 10.0, 0.0) == Approx(P.tau_stall));
  CHECK(torque_limit(P, 10.0, P.w_free / 2) == Approx(P.tau_stall / 2));
  CHECK(torque_limit(P, 10.0, P.w_free * 1.5) == 0.0);
  CHECK(torque_limit(P, -10.0, P.w_free / 2) == Approx(-P.tau_max));
  CHECK(torque_limit(P, 0.3, 1.0) == 0.3);
  // A command far above the free speed: the request stays clipped, and the integrator does not wind up.
  DynamicState x;
  Pose eta(0, 0, 0);
  for (int k = 0; k < 2000; ++k) {
    const DynamicStep d = advance_dynamic(P, Vec4::Constant(1000.0), Vec4::Ones(), 0u, Vec4::Zero(), 0u, x, eta);
    CHECK(d.torque_limited == 0xFu);
  }
  CHECK(x.integral.cwiseAbs().maxCoeff() == 0.0);
  // A locked wheel: its speed stays exactly 0 while the others drive.
  DynamicState y;
  for (int k = 0; k < 1000; ++k) advance_dynamic(P, Vec4::Constant(5.0), Vec4::Ones(), 0b0010u, Vec4::Zero(), 0u, y, eta);
  CHECK(y.omega(1) == 0.0);
  CHECK(y.omega(0) > 1.0);
}

TEST_CASE("the plant section is validated at its keys") {
  const auto refused = [](const Scenario& s, FieldId id, const std::string& fragment) {
    try {
      (void)make_model(s);
      FAIL("accepted");
    } catch (const ScenarioError& e) {
      CHECK(e.field().id == id);
      CHECK_THAT(e.problem(), Catch::Contains(fragment));
    }
  };
  Scenario s;
  s.trajectory = Setpoint{};
  s.simulation.dt_s = 0.01;
  s.simulation.duration_s = 1.0;
  s.plant = dynamic_plant();
  {
    Scenario t = s;
    t.plant->motor.period_s = 0.01;  // Kp T / J_w = 5
    refused(t, FieldId::plant_motor_kp, "unstable on a wheel that slips");
  }
  {
    Scenario t = s;
    t.plant->motor.period_s = 0.003;
    refused(t, FieldId::plant_motor_period, "whole number of motor periods");
  }
  {
    Scenario t = s;
    t.plant->com_offset_m = Vec2(0.2, 0.1);  // 0.2 / 0.3 + 0.1 / 0.2 > 1
    refused(t, FieldId::plant_com_offset, "lifts a wheel");
  }
  {
    Scenario t = s;
    t.robot.motor_time_constant_s.value = Vec4::Constant(0.05);
    refused(t, FieldId::robot_motor_time_constant, "no meaning with the dynamic plant");
  }
  {
    Scenario t = s;
    t.simulation.integrator = Integrator::rk4;
    refused(t, FieldId::simulation_integrator, "its own integrator");
  }
  {
    Scenario t = s;
    t.plant->friction = 0.0;
    refused(t, FieldId::plant_friction, "must be positive");
  }
  {
    Scenario t = s;
    t.plant.reset();
    FaultSpec f;
    f.kind = FaultKind::free_rolling;
    t.faults = {f};
    refused(t, FieldId::fault_type, "needs the dynamic plant");
  }
  // The default period at dt = 0.01 s is 1 ms: ten motor samples per control step.
  CHECK(make_model(s).dyn.motor_steps == 10);
  CHECK(make_model(s).dyn.period_s == Approx(1e-3));
}

TEST_CASE("halving dt changes the RMS error by less than 1 % on the shipped dynamic examples, healthy, free-rolling and locked") {
  namespace fs = std::filesystem;
  int examples = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(FTCSIM_SOURCE_DIR) / "scenarios/examples")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("dynamic_", 0) != 0 || entry.path().extension() != ".yaml") continue;
    ++examples;
    for (const char* faults : {"[]", "[{wheel: 2, type: free_rolling, onset: 20}]", "[{wheel: 2, type: locked, onset: 20}]"}) {
      double rms[2];
      for (int half = 0; half < 2; ++half) {
        const io::PreparedRun base = io::prepare_file(entry.path().string(), {std::string("faults=") + faults});
        const std::string dt = format_number(base.model.dt_s / (half ? 2.0 : 1.0));
        const io::PreparedRun p =
            io::prepare_file(entry.path().string(), {std::string("faults=") + faults, "simulation.dt=" + dt});
        REQUIRE(p.model.stages.dynamic_plant);
        const RunResult r = simulate(p.model);
        REQUIRE(r.status == RunStatus::ok);
        rms[half] = r.metrics.rms(3);
      }
      INFO(name << " with faults " << faults << ": RMS " << rms[0] << " m at dt, " << rms[1] << " m at dt / 2");
      CHECK(std::abs(rms[1] - rms[0]) < 0.01 * rms[0]);
    }
  }
  CHECK(examples >= 1);
}

TEST_CASE("a plant radius unlike the controller's: the robot drives at the true radius times the wheel speed") {
  // Straight ahead every wheel turns at u / a (configuration 1); with no rolling resistance nothing loads the
  // contact in steady state, so the PI loops hold the command and the platform moves at a_plant * omega.
  for (const double ratio : {1.0, 1.02, 0.97}) {
    PlantSpec p = dynamic_plant();
    p.rolling_resistance = 0.0;
    p.wheel_radius_m = 0.05 * ratio;
    const DynamicPlant P = plant_of(p);
    DynamicState x;
    Pose eta(0, 0, 0);
    const double omega_c = 4.0;  // [rad/s]: 0.2 m/s at a = 0.05 m
    for (int k = 0; k < 5000; ++k) advance_dynamic(P, Vec4::Constant(omega_c), Vec4::Ones(), 0u, Vec4::Zero(), 0u, x, eta);
    INFO("ratio " << ratio << ": u " << x.nu(0) << " m/s, omega " << x.omega.transpose());
    CHECK(x.nu(0) == Approx(0.05 * ratio * omega_c).epsilon(1e-6));
    CHECK(std::abs(x.nu(1)) < 1e-9);
    CHECK(x.omega.cwiseAbs().minCoeff() == Approx(omega_c).epsilon(1e-6));
  }
  // Validation: a radius at the key, and a warning beyond 20 % of the controller's.
  Scenario s;
  s.trajectory = Setpoint{};
  s.simulation.duration_s = 1.0;
  PlantSpec p = dynamic_plant();
  p.wheel_radius_m = -0.05;
  s.plant = p;
  try {
    make_model(s);
    FAIL("a negative plant radius was accepted");
  } catch (const ScenarioError& e) {
    CHECK(e.field().id == FieldId::plant_wheel_radius);
  }
  s.plant->wheel_radius_m = 0.07;
  const Model m = make_model(s);
  REQUIRE(m.warnings.size() == 1);
  CHECK(m.warnings[0].field.id == FieldId::plant_wheel_radius);
}

TEST_CASE("column removal: with a free-rolling wheel the three live wheels realise the command, weighted_pinv does not") {
  // A free wheel exerts no force across its rollers (no torque), so in the rigid limit the live wheels' no-slip
  // constraints W_live nu = omega_live fix the twist: commanding omega_live = W_live xi_c realises xi_c, and the
  // robot tracks as if healthy; what remains is the free wheel's drag (its inertia, damping and roller resistance),
  // small against the live wheels' traction. weighted_pinv's (B Hhat)^+ assumes the dead wheel is dragged in the
  // least-squares sense and realises another twist. The run starts on the reference, so the error is the fault's.
  const auto rms_with = [](Allocation a, bool fault) {
    Scenario s = table1_circle();
    s.simulation.dt_s = 0.001;
    s.initial_pose.reset();
    s.plant = dynamic_plant();
    s.plant->yaw_inertia_kgm2 = 0.36;  // a uniform 0.5 m x 0.2 m plate of 15 kg
    s.controller.allocation = a;
    if (fault) {
      FaultSpec f;
      f.wheel = 1;
      f.kind = FaultKind::free_rolling;
      f.onset_s = 20.0;
      s.faults.push_back(f);
    }
    const Model m = make_model(s);
    NullObserver none;
    const RunResult r = simulate(m, none);
    REQUIRE(r.status == RunStatus::ok);
    return r.metrics.rms(3);
  };
  const double healthy = rms_with(Allocation::column_removal, false);
  const double removed = rms_with(Allocation::column_removal, true);
  const double weighted = rms_with(Allocation::weighted_pinv, true);
  INFO("RMS position [m]: healthy " << healthy << ", column_removal " << removed << ", weighted_pinv " << weighted);
  CHECK(removed < 2.5 * healthy);
  CHECK(weighted > 10.0 * removed);
}

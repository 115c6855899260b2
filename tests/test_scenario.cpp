// Scenario loading: every default, and each kind of bad input names the key and the line.
#include <catch2/catch.hpp>

#include <set>

#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/output/run.hpp"

using namespace ftcsim;
using namespace ftcsim::io;

namespace {

PreparedRun load(const std::string& yaml) {
  const Document d = Document::load_text(yaml, "s.yaml");
  return prepare(d, d.root());
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kMinimal =
    "trajectory: {type: setpoint, target: [1, 0, 0]}\n"
    "simulation: {duration: 10}\n";

const std::string kCircle =
    "robot:\n"
    "  configuration: 2\n"
    "faults:\n"
    "  - {wheel: 1, health: 0.0, onset: 20.0}\n"
    "controller:\n"
    "  allocation: weighted_pinv\n"
    "  gain: 2.0\n"
    "trajectory:\n"
    "  type: circle\n"
    "  radius: 2.0\n"
    "  speed: 0.2\n"
    "simulation:\n"
    "  dt: 0.001\n"
    "  duration: 65.0\n";

}  // namespace

TEST_CASE("the default of every key") {
  const PreparedRun r = load(kMinimal);
  const Scenario& s = r.scenario;
  CHECK(s.name.empty());
  CHECK(s.robot.wheel_radius_m == 0.05);
  CHECK(s.robot.half_length_m == 0.30);
  CHECK(s.robot.half_width_m == 0.20);
  CHECK(s.robot.configuration == 1);
  CHECK(s.faults.empty());
  CHECK(s.controller.allocation == Allocation::weighted_pinv);
  CHECK(s.controller.gain == Vec3(2, 2, 2));
  CHECK(s.controller.gain_is_scalar);
  CHECK(s.controller.guidance == Guidance::automatic);
  CHECK(s.controller.detection_delay_s == 0.0);
  CHECK(s.controller.lookahead_s == 0.0);
  CHECK_FALSE(s.initial_pose.has_value());
  CHECK(r.model.eta0 == Vec3(1, 0, 0));  // the reference pose at t = 0
  CHECK(s.simulation.dt_s == 0.001);
  CHECK(s.simulation.integrator == Integrator::euler);
  CHECK(r.model.steps == 10000);
  CHECK(r.model.k_steady_begin == 9000);  // last 10 % of the duration

  const PreparedRun c = load("trajectory: {type: circle, radius: 2, speed: 0.2}\nsimulation: {duration: 1}\n"
                             "faults: [{wheel: rear_left}]\n");
  const Circle& circ = std::get<Circle>(c.scenario.trajectory);
  CHECK(circ.center_m == Vec2(0, 0));
  CHECK(circ.phase_rad == 0.0);
  CHECK_FALSE(circ.clockwise);
  CHECK(circ.heading == HeadingMode::fixed);
  CHECK(circ.heading_rad == 0.0);
  CHECK(c.scenario.faults[0].wheel == 1);
  CHECK(c.scenario.faults[0].health == 0.0);
  CHECK(c.scenario.faults[0].onset_s == 0.0);
  CHECK(c.model.eta0 == Vec3(2, 0, 0));
}

TEST_CASE("the resolved scenario reads back to the same plan and the same text") {
  const PreparedRun a = load(kCircle);
  const PreparedRun b = load(a.resolved_yaml);
  CHECK(b.resolved_yaml == a.resolved_yaml);
  CHECK(b.sha256 == a.sha256);
  CHECK(b.model.eta0 == a.model.eta0);
  CHECK(b.model.steps == a.model.steps);
  CHECK(std::get<Circle>(b.model.trajectory).omega_rad_s == std::get<Circle>(a.model.trajectory).omega_rad_s);
}

TEST_CASE("bad input names the file and line and key and value and what was expected") {
  using Catch::Contains;
  CHECK_THAT(error_of("controler: {gain: 2}\n" + kMinimal),
             Contains("s.yaml:1:1: controler: unknown key; did you mean 'controller'?") && Contains("got 'controler'"));
  CHECK_THAT(error_of(kMinimal + "controller:\n  gain: fast\n"),
             Contains("s.yaml:4:9: controller.gain: wrong type") && Contains("got 'fast'; expected a number"));
  CHECK_THAT(error_of(kMinimal + "controller: {gain: [1, 2]}\n"),
             Contains("s.yaml:3:") && Contains("controller.gain: wrong type or length"));
  CHECK_THAT(error_of(kMinimal + "controller: {gain: '2'}\n"), Contains("controller.gain: wrong type: a quoted string"));
  CHECK_THAT(error_of(kMinimal + "controller: {gain: -1}\n"),
             Contains("s.yaml:3:20: controller.gain: must be positive (got -1; expected a number > 0)"));
  CHECK_THAT(error_of(kMinimal + "faults:\n  - {wheel: 2, health: 1.5}\n"),
             Contains("s.yaml:4:") && Contains("faults.0.health: health out of range (got 1.5; expected 0 <= health <= 1)"));
  CHECK_THAT(error_of(kMinimal + "faults:\n  - {wheel: 7}\n"),
             Contains("s.yaml:4:13: faults.0.wheel: no such wheel (got 7;"));
  CHECK_THAT(error_of(kMinimal + "faults:\n  - {wheel: frontleft}\n"), Contains("faults.0.wheel: no such wheel"));
  CHECK_THAT(error_of(kMinimal + "faults:\n  - {wheel: 2}\n  - {wheel: rear_left}\n"),
             Contains("s.yaml:5:") && Contains("faults.1.onset: events of one wheel must not overlap (got onset 0 s after step at 0 s"));
  CHECK_THAT(error_of("trajectory: {type: setpoint, target: [1, 0, 0]}\nsimulation: {duration: 10, dt: 0.003}\n"),
             Contains("s.yaml:2:") && Contains("simulation.dt: duration / dt must be a whole number of steps"));
  CHECK_THAT(error_of(kMinimal + "robot: {roller_angles_deg: [45, 45, 45, 45]}\n"),
             Contains("s.yaml:3:") && Contains("robot.roller_angles_deg: roller layout is rank-deficient"));
  CHECK_THAT(error_of(kMinimal + "robot: {configuration: 1, half_length: 0.2, half_width: 0.2}\n"),
             Contains("robot.configuration: roller layout is rank-deficient"));
  CHECK_THAT(error_of(kMinimal + "faults: [{wheel: 1}, {wheel: 2}, {wheel: 3}]\n"),
             Contains("s.yaml:3:") && Contains("faults: fewer than two working wheels"));
  CHECK_THAT(error_of(kMinimal + "simulation: {duration: 5}\n"), Contains("s.yaml:3:1: simulation: duplicate key"));
  CHECK_THAT(error_of(kMinimal + "controller: {gain: .nan}\n"), Contains("controller.gain: not a number"));
  CHECK_THAT(error_of(kMinimal + "controller: {gain: 1e999}\n"), Contains("controller.gain: number out of range"));
  CHECK_THAT(error_of(kMinimal + "controller: {allocation: weighted}\n"),
             Contains("controller.allocation: unknown value") && Contains("pinv | weighted_pinv"));
  CHECK_THAT(error_of("trajectory: {type: circle, radius: 1}\nsimulation: {duration: 1}\n"),
             Contains("trajectory.speed: missing speed or period"));
  CHECK_THAT(error_of("simulation: {duration: 1}\n"), Contains("trajectory: missing required section"));
  CHECK_THAT(error_of("trajectory: {type: setpoint, target: [1, 0, 0]}\n"),
             Contains("simulation: missing required section"));
  CHECK_THAT(error_of(""), Contains("s.yaml:1:1: the file is empty"));
  CHECK_THAT(error_of("- 1\n- 2\n"), Contains("the top level is not a mapping"));
  CHECK_THAT(error_of("a: [1, 2\n"), Contains("s.yaml:") && Contains("YAML syntax error"));
  CHECK_THAT(error_of(kMinimal + "simulation2: 1\n"), Contains("did you mean 'simulation'?"));
}

TEST_CASE("set overrides keys and list elements and whole sections") {
  Document d = Document::load_text(kCircle, "s.yaml");
  d.apply_set("controller.gain=[1, 2, 3]");
  d.apply_set("faults.0.wheel=rear_right");
  d.apply_set("robot.half_width=0.25");
  d.apply_set("initial_pose=[2.1, 0, 0]");
  const PreparedRun r = prepare(d, d.root());
  CHECK(r.scenario.controller.gain == Vec3(1, 2, 3));
  CHECK(r.scenario.faults[0].wheel == 2);
  CHECK(r.scenario.robot.half_width_m == 0.25);
  CHECK(r.model.eta0 == Vec3(2.1, 0, 0));

  Document e = Document::load_text(kCircle, "s.yaml");
  e.apply_set("faults=[{wheel: 2, health: 2}]");
  try {
    prepare(e, e.root());
    FAIL("no error");
  } catch (const InputError& err) {
    CHECK_THAT(err.what(), Catch::Contains("--set faults=[{wheel: 2, health: 2}]:1:") &&
                               Catch::Contains("faults.0.health: health out of range"));
  }
  Document f = Document::load_text(kCircle, "s.yaml");
  CHECK_THROWS_WITH(f.apply_set("faults.3.health=1"), Catch::Contains("no such list element"));
  CHECK_THROWS_WITH(f.apply_set("nonsense"), Catch::Contains("expected KEY.PATH=VALUE"));
}

TEST_CASE("an onset after the end is a warning and not an error") {
  const PreparedRun r = load(kMinimal + "faults: [{wheel: 1, onset: 50}]\n");
  REQUIRE(r.warnings.size() == 1);
  CHECK_THAT(r.warnings[0], Catch::Contains("s.yaml:3:") && Catch::Contains("faults.0.onset") &&
                                Catch::Contains("after the end of the run"));
}

namespace {
const std::string kCircleOnly =
    "faults: [{wheel: 1, health: 0.0, onset: 2.0}]\n"
    "trajectory: {type: circle, radius: 2.0, speed: 0.2}\n"
    "initial_pose: [2.1, -0.1, 0.1]\n"
    "simulation: {dt: 0.001, duration: 10.0}\n";
}  // namespace

TEST_CASE("actuator limits and allocation settings are read, resolved and read back unchanged") {
  const std::string yaml = kCircleOnly +
                           "robot: {max_wheel_speed: [10, 12, unlimited, 12], max_wheel_acceleration: 200, "
                           "motor_time_constant: 0.05}\n"
                           "controller: {allocation: wls, wls: {gamma: 1e7, twist_weight: [1, 1, 0.5]}}\n";
  const PreparedRun a = load(yaml);
  const ActuatorModel& act = a.model.actuators;
  CHECK(act.max_speed_rad_s == Vec4(10, 12, kUnlimited, 12));
  CHECK(act.max_accel_rad_s2 == Vec4::Constant(200));
  CHECK(act.lag_gain(0) == Approx(1 - std::exp(-a.model.dt_s / 0.05)));
  CHECK_FALSE(a.model.stages.linear_map);
  CHECK(a.scenario.controller.wls->gamma == 1e7);
  CHECK(a.scenario.controller.wls->max_iterations == 100);  // the default
  const PreparedRun b = load(a.resolved_yaml);
  CHECK(b.resolved_yaml == a.resolved_yaml);
  CHECK(b.model.actuators.max_speed_rad_s == act.max_speed_rad_s);
  CHECK(simulate(b.model).metrics.rms == simulate(a.model).metrics.rms);
}

TEST_CASE("no actuator key means ideal wheels and the fast path; unlimited means the same") {
  const PreparedRun a = load(kCircleOnly);
  CHECK(a.model.stages.linear_map);
  CHECK(a.model.actuators.ideal());
  const PreparedRun b = load(kCircleOnly + "robot: {max_wheel_speed: unlimited, motor_time_constant: 0}\n");
  CHECK(b.model.stages.linear_map);
  CHECK(simulate(b.model).metrics.rms == simulate(a.model).metrics.rms);
}

TEST_CASE("settings that cannot act are refused or warned about, at their key") {
  using Catch::Contains;
  CHECK_THAT(error_of(kCircleOnly + "controller: {allocation: direct, desaturation: scale}\n"),
             Contains("s.yaml:5:48: controller.desaturation: desaturation applies to the linear methods pinv, weighted_pinv and column_removal only"));
  CHECK_THAT(error_of(kCircleOnly + "controller: {allocation: weighted_pinv, wls: {gamma: 1e7}}\n"),
             Contains("controller.wls: wls settings given, but the allocation is not wls"));
  const PreparedRun a = load(kCircleOnly + "controller: {allocation: wls}\n");
  REQUIRE(a.warnings.size() == 1);
  CHECK_THAT(a.warnings[0], Contains("controller.allocation: wls without robot.max_wheel_speed is the weighted pseudo-inverse"));
  CHECK(a.model.phases[0].alloc.method == Allocation::weighted_pinv);
  const PreparedRun b = load(kCircleOnly + "robot: {max_wheel_speed: 8}\ncontroller: {allocation: wls}\n");
  CHECK(b.warnings.empty());
  CHECK(b.model.phases[0].alloc.method == Allocation::wls);
}

TEST_CASE("guidance unicycle and its gains, and los_axis, are read, resolved and read back unchanged") {
  const std::string yaml = kCircle.substr(0, kCircle.find("trajectory:")) +
                           "  guidance: unicycle\n"
                           "  unicycle: {k_x: 1.5, k_y: 16, k_theta: 8, k_psi: 3.5, polar_gamma: 0.4, polar_k: 3, polar_h: 0.5, "
                           "capture_radius: 0.004}\n" +
                           kCircle.substr(kCircle.find("trajectory:"));
  const std::string with_double = [&] {
    std::string s = yaml;
    s.replace(s.find("  - {wheel: 1, health: 0.0, onset: 20.0}\n"), 41,
              "  - {wheel: 1, health: 0.0, onset: 20.0}\n  - {wheel: 3, health: 0.0, onset: 20.0}\n");
    return s;
  }();
  const PreparedRun a = load(with_double);
  const UnicycleGains& g = a.model.unicycle;
  CHECK(g.k_x_1_s == 1.5);
  CHECK(g.k_y_1_m2 == 16);
  CHECK(g.k_theta_1_m == 8);
  CHECK(g.k_psi_1_s == 3.5);
  CHECK(g.polar_gamma_1_s == 0.4);
  CHECK(g.polar_k_1_s == 3);
  CHECK(g.polar_h == 0.5);
  CHECK(g.capture_radius_m == 0.004);
  CHECK(a.model.phases.back().unicycle);
  CHECK_FALSE(a.model.stages.linear_map);
  const PreparedRun b = load(a.resolved_yaml);
  CHECK(b.resolved_yaml == a.resolved_yaml);
  CHECK(b.model.unicycle.capture_radius_m == 0.004);
  CHECK(b.model.unicycle.k_psi_1_s == 3.5);
  CHECK(simulate(b.model).metrics.rms == simulate(a.model).metrics.rms);

  const PreparedRun c = load(kCircle.substr(0, kCircle.find("trajectory:")) + "  los_axis: forward\n" +
                             kCircle.substr(kCircle.find("trajectory:")));
  CHECK(c.scenario.controller.los_axis == LosAxis::forward);
  CHECK(load(c.resolved_yaml).resolved_yaml == c.resolved_yaml);
  CHECK(c.resolved_yaml.find("los_axis: forward") != std::string::npos);
  // The default resolves explicitly too.
  CHECK(load(kCircle).resolved_yaml.find("los_axis: body_x") != std::string::npos);
}

TEST_CASE("k_psi dt of 1 or more is warned about at the key, on moving references only") {
  // At dt 0.1 s: k_psi 5 (the default) gives 0.5, 10 gives 1 (overshoot), 20 gives 2 (the error grows).
  const auto warnings = [](const std::string& unicycle, const std::string& trajectory) {
    return load("robot: {configuration: 2}\n"
                "faults: [{wheel: 1, health: 0, onset: 20}, {wheel: 3, health: 0, onset: 20}]\n"
                "controller: {gain: 2.0, guidance: unicycle" + unicycle + "}\n"
                "trajectory: " + trajectory + "\n"
                "simulation: {dt: 0.1, duration: 30}\n")
        .warnings;
  };
  const std::string circle = "{type: circle, radius: 2.0, speed: 0.2}";
  CHECK(warnings("", circle).empty());
  const auto over = warnings(", unicycle: {k_psi: 10}", circle);
  REQUIRE(over.size() == 1);
  CHECK_THAT(over[0], Catch::Contains("controller.unicycle.k_psi: k_psi dt = 1:") && Catch::Contains("overshoots") &&
                          Catch::Contains("use dt < 0.1 s"));
  const auto unstable = warnings(", unicycle: {k_psi: 20}", circle);
  REQUIRE(unstable.size() == 1);
  CHECK_THAT(unstable[0], Catch::Contains("k_psi dt = 2:") && Catch::Contains("makes the heading error grow") && Catch::Contains("dt < 0.1 s"));
  // A set-point never runs the alignment phase (the polar law reaches it): no warning.
  CHECK(warnings(", unicycle: {k_psi: 20}", "{type: setpoint, target: [1, 1, 0]}").empty());
}

TEST_CASE("wheels by short name in any case, a health in per cent, and sizes typed in the wrong unit") {
  // FL, RL, RR, FR and the full names, in any case, are wheels 1..4 (as numbered in the paper's eq. 2).
  const std::pair<const char*, int> names[] = {{"FL", 0}, {"rl", 1}, {"Rr", 2}, {"fr", 3}, {"FRONT_LEFT", 0},
                                               {"Rear_Right", 2}, {"4", 3}};
  for (const auto& [name, wheel] : names) {
    INFO(name);
    const PreparedRun r = load(kMinimal + "faults: [{wheel: " + name + ", health: 0, onset: 1}]\n");
    REQUIRE(r.scenario.faults.size() == 1);
    CHECK(r.scenario.faults[0].wheel == wheel);
  }
  CHECK_THAT(error_of(kMinimal + "faults: [{wheel: FX, onset: 1}]\n"),
             Catch::Contains("s.yaml:3:18") && Catch::Contains("no such wheel") && Catch::Contains("FL, RL, RR, FR"));
  // A health of 30 is read as a percentage slip; 1.5 and 150 get no guess.
  CHECK_THAT(error_of(kMinimal + "faults: [{wheel: 1, health: 30, onset: 1}]\n"),
             Catch::Contains("faults.0.health: health out of range; did you mean 0.3?"));
  CHECK_THAT(error_of(kMinimal + "faults: [{wheel: 1, health: 150, onset: 1}]\n"),
             !Catch::Contains("did you mean") && Catch::Contains("health out of range"));
  // 47.5 typed for 47.5 mm: a warning at its line, and the run still runs as written.
  const PreparedRun big = load("robot: {wheel_radius: 47.5}\n" + kMinimal);
  REQUIRE(big.warnings.size() == 1);
  CHECK_THAT(big.warnings[0], Catch::Contains("s.yaml:1:23") && Catch::Contains("robot.wheel_radius") &&
                                  Catch::Contains("implausible") && Catch::Contains("did you mean 0.0475 (47.5 mm)?"));
  CHECK(big.scenario.robot.wheel_radius_m == 47.5);
  const PreparedRun tiny = load("robot: {half_width: 0.0002}\n" + kMinimal);
  REQUIRE(tiny.warnings.size() == 1);
  CHECK_THAT(tiny.warnings[0], Catch::Contains("robot.half_width") && Catch::Contains("implausible") &&
                                   !Catch::Contains("did you mean"));
  CHECK(load(kCircle).warnings.empty());
}

TEST_CASE("waypoint and CSV scenarios resolve to a text that reads back the same and runs the same") {
  for (const char* name : {"square_waypoints", "csv_reference"}) {
    INFO(name);
    const PreparedRun a = prepare_file(std::string(FTCSIM_SOURCE_DIR) + "/scenarios/examples/" + name + ".yaml", {});
    const PreparedRun b = load(a.resolved_yaml);
    CHECK(b.resolved_yaml == a.resolved_yaml);
    CHECK(b.sha256 == a.sha256);
    const RunResult ra = simulate(a.model), rb = simulate(b.model);
    CHECK(ra.metrics.rms == rb.metrics.rms);
    CHECK(ra.metrics.rms(3) > 0);
  }
  // The CSV's 41 rows are inlined, exactly: the resolved scenario needs no file.
  const PreparedRun c = prepare_file(std::string(FTCSIM_SOURCE_DIR) + "/scenarios/examples/csv_reference.yaml", {});
  const auto& tb = *std::get<Sampled>(c.model.trajectory).table;
  CHECK(tb.t_s.size() == 41);
  CHECK(tb.eta[1](1) == 0.099335);
  CHECK(c.resolved_yaml.find("    - [1, 0.2, 0.099335, 0.455642]\n") != std::string::npos);
}

TEST_CASE("the blend radius of a waypoint path can be swept, and a changed CSV changes the scenario hash") {
  const std::string base =
      "trajectory: {type: waypoints, points: [[0, 0], [2, 0], [2, 2]], max_speed: 0.3, max_acceleration: 0.5}\n"
      "simulation: {duration: 20, dt: 0.01}\n";
  const PreparedRun stop = load(base);
  Document d = Document::load_text(base, "s.yaml");
  d.apply_set("trajectory.blend_radius=0.2");
  const PreparedRun blend = prepare(d, d.root());
  CHECK(std::get<Waypoints>(blend.model.trajectory).plan->end_time_s <
        std::get<Waypoints>(stop.model.trajectory).plan->end_time_s);
  CHECK(blend.sha256 != stop.sha256);
  const std::string samples_a = "trajectory: {type: csv, samples: [[0, 0, 0, 0], [1, 1, 0, 0]]}\nsimulation: {duration: 1}\n";
  const std::string samples_b = "trajectory: {type: csv, samples: [[0, 0, 0, 0], [1, 1, 0.5, 0]]}\nsimulation: {duration: 1}\n";
  CHECK(load(samples_a).sha256 != load(samples_b).sha256);
}

TEST_CASE("configuration by name: standard, ros2, wpilib and modern_robotics are preset 2, in any case") {
  for (const char* name : {"standard", "ROS2", "wpilib", "WPILib", "modern_robotics", "Modern_Robotics"}) {
    INFO(name);
    const PreparedRun r = load(std::string("robot: {configuration: ") + name + "}\n" + kMinimal);
    CHECK(r.scenario.robot.configuration == 2);
    CHECK(r.resolved_yaml == load("robot: {configuration: 2}\n" + kMinimal).resolved_yaml);
  }
  CHECK_THAT(error_of("robot: {configuration: ros}\n" + kMinimal), Catch::Contains("did you mean 'ros2'?"));
  CHECK_THAT(error_of("robot: {configuration: x}\n" + kMinimal), Catch::Contains("unknown configuration name"));
}

TEST_CASE("io names the core's fields as the file does, and spells out hints and mentions") {
  using ftcsim::io::error_message;
  using ftcsim::io::field_key;
  CHECK(field_key(Field(FieldId::fault_onset_uniform, 1).at(0)) == "faults.1.onset.uniform.0");
  CHECK(field_key(Field(FieldId::trajectory_samples, 3).at(2)) == "trajectory.samples.3.2");
  CHECK(field_key(Field(FieldId::robot_max_wheel_speed).at(2)) == "robot.max_wheel_speed.2");
  CHECK(field_key(FieldId::controller_fdi_dead_health) == "controller.fdi.dead_health");
  CHECK(field_key(FieldId::simulation_steady_window) == "simulation.steady_window");
  std::set<std::string> keys;
  for (int i = 1; i < static_cast<int>(FieldId::count_); ++i) {
    const std::string k = field_key(Field(static_cast<FieldId>(i), 0));
    CHECK(!k.empty());
    CHECK(k.find('#') == std::string::npos);
    keys.insert(k);
  }
  CHECK(keys.size() == static_cast<std::size_t>(FieldId::count_) - 1);  // one key per id
  const ScenarioError e(Field(FieldId::fault_health, 0), "health out of range", "30", "0 <= health <= 1",
                        Hint{HintKind::fraction_not_percent, 30});
  CHECK(error_message(e) ==
        "faults.0.health: health out of range; did you mean 0.3? (health is a fraction, not a percentage) (got 30; "
        "expected 0 <= health <= 1)");
  const ScenarioError m(FieldId::robot_configuration, "unknown configuration preset", "7", "1 .. 4, or {0}", Hint{},
                        {FieldId::robot_roller_angles_deg});
  CHECK(error_message(m) ==
        "robot.configuration: unknown configuration preset (got 7; expected 1 .. 4, or robot.roller_angles_deg)");
}

// Sweep expansion, order, determinism, shards, failures; the built binary for the CLI parts.
#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/format/scenario_io.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "sweep_internal.hpp"  // src/io/batch: groups.csv built as the rows come

using namespace ftcsim::io;
namespace fs = std::filesystem;

namespace {

fs::path dir_for(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftcsim_sweep_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

int sh(const std::string& cmd) {
  const int s = std::system(cmd.c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

// sweep.json with the rows of runs.jsonl under "runs".
nlohmann::json read_runs(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "sweep.json"));
  j["runs"] = nlohmann::json::array();
  std::istringstream lines(slurp(dir / "runs.jsonl"));
  for (std::string line; std::getline(lines, line);) j["runs"].push_back(nlohmann::json::parse(line));
  return j;
}

const std::string kBin = FTCSIM_BIN;
const std::string kSrc = FTCSIM_SOURCE_DIR;

const std::string kSmallBase =
    "base:\n"
    "  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n"
    "  initial_pose: [1.1, 0, 0]\n"
    "  simulation: {dt: 0.01, duration: 10}\n";

}  // namespace

TEST_CASE("named fault sets have 1 and 4 and 6 and 11 cases") {
  CHECK(named_fault_set("none")->size() == 1);
  CHECK(named_fault_set("single")->size() == 4);
  CHECK(named_fault_set("double")->size() == 6);
  CHECK(named_fault_set("all")->size() == 11);
  CHECK_FALSE(named_fault_set("triple").has_value());
  // Pair names are the paper's row labels: the pair that stays active.
  const auto dbl = *named_fault_set("double");
  CHECK(dbl[0] == std::vector<int>{1, 2});  // front (1, 4) active: rear wheels 2, 3 fail
  CHECK(active_pair_name({1, 2}) == "front");
  CHECK(active_pair_name({0, 3}) == "rear");
  CHECK(active_pair_name({2, 3}) == "left");
  CHECK(active_pair_name({0, 1}) == "right");
  CHECK(active_pair_name({1, 3}) == "primary_diagonal");
  CHECK(active_pair_name({0, 2}) == "secondary_diagonal");
}

TEST_CASE("the grid is the Cartesian product with the first key outermost") {
  const fs::path d = dir_for("order");
  const fs::path f = write(d / "s.yaml", kSmallBase +
                                             "grid:\n"
                                             "  robot.configuration: [1, 2]\n"
                                             "  faults: {wheels: [none, 3], health: [0, 0.5]}\n"
                                             "  controller.gain: [1, 2, 3]\n");
  const Sweep sw = load_sweep(f.string(), {});
  // none is one case whatever the health list (a run without a fault has no health): 1 + 2 fault values.
  REQUIRE(sw.case_count == 2 * 3 * 3);
  auto value = [&](std::size_t i, const char* key) {
    for (const auto& o : sw.case_at(i).overrides)
      if (o.key == key) return o.yaml;
    return std::string();
  };
  CHECK(value(0, "robot.configuration") == "1");
  CHECK(value(9, "robot.configuration") == "2");
  CHECK(value(0, "controller.gain") == "1");
  CHECK(value(1, "controller.gain") == "2");
  CHECK(value(3, "controller.gain") == "1");
  CHECK(value(0, "faults") == "[]");
  CHECK(value(3, "faults") == "[{wheel: 3, health: 0, onset: 0}]");
  CHECK(value(6, "faults") == "[{wheel: 3, health: 0.5, onset: 0}]");
  CHECK(sw.warnings.empty());
  CHECK(shard_cases(24, Shard{2, 3}) == std::vector<std::size_t>{1, 4, 7, 10, 13, 16, 19, 22});
  CHECK_THROWS_AS(parse_shard("0/3"), InputError);
  CHECK_THROWS_AS(parse_shard("4/3"), InputError);
  CHECK_THROWS_AS(parse_shard("x"), InputError);
}

TEST_CASE("the plant columns: present when a case can be dynamic, empty for a kinematic case, never a clash with a grid key") {
  const fs::path d = dir_for("plant_columns");
  // A grid over the whole plant section: its column is named "plant", so the figure may not be.
  const fs::path f = write(d / "s.yaml", kSmallBase +
                                             "grid:\n"
                                             "  plant: [{type: kinematic}, {type: dynamic, friction: 0.5}]\n");
  const Sweep sw = load_sweep(f.string(), {});
  CHECK(sw.plant_columns);
  const std::vector<std::string> cols = runs_columns(sw);
  CHECK(std::find(cols.begin(), cols.end(), "plant") != cols.end());
  // A grid column is a scenario key path, so a figure named like a section would be a duplicate JSON key.
  for (const std::string& k : run_figure_keys()) {
    INFO("figure key " << k);
    for (std::string_view section : ftcsim::io::kScenarioSections) CHECK(k != section);
  }
  REQUIRE(sh(kBin + " sweep " + f.string() + " -q --out " + (d / "out").string()) == 0);
  const nlohmann::json runs = read_runs(d / "out");
  REQUIRE(runs["runs"].size() == 2);
  CHECK(runs["runs"][0]["plant"] == "{type: kinematic}");
  CHECK_FALSE(runs["runs"][0].contains("dynamic_plant"));
  CHECK(runs["runs"][1]["dynamic_plant"]["wheels"]["front_left"].contains("slip_rms_m_s"));
  // runs.csv: the plant columns after the metrics, empty for the kinematic case, numbers for the dynamic one.
  std::istringstream csv(slurp(d / "out" / "runs.csv"));
  std::string header, kin, dyn;
  std::getline(csv, header);
  std::getline(csv, kin);
  std::getline(csv, dyn);
  CHECK(header.find(",slip_rms_front_left_m_s,") != std::string::npos);
  CHECK(header.find(",energy_total_J,newton_mean_iterations,plant_unconverged_steps,scenario_sha256") != std::string::npos);
  const auto tail = [](const std::string& row, int n) {  // the n fields before the hash
    std::size_t pos = row.rfind(',');
    for (int i = 0; i < n; ++i) pos = row.rfind(',', pos - 1);
    return row.substr(pos + 1, row.rfind(',') - pos - 1);
  };
  const auto n_plant = static_cast<int>(plant_column_names().size());
  CHECK(tail(kin, n_plant) == std::string(static_cast<std::size_t>(n_plant - 1), ','));
  CHECK(tail(dyn, 1) == "0");  // plant_unconverged_steps
  // A sweep with no dynamic case keeps the columns it always had.
  const fs::path g = write(d / "k.yaml", kSmallBase + "grid:\n  controller.gain: [1, 2]\n");
  const Sweep kinematic = load_sweep(g.string(), {});
  CHECK_FALSE(kinematic.plant_columns);
  const std::vector<std::string> kcols = runs_columns(kinematic);
  CHECK(std::find(kcols.begin(), kcols.end(), "energy_total_J") == kcols.end());
}

TEST_CASE("a seed axis over cases that draw nothing from the seed is warned about once") {
  const fs::path d = dir_for("seed_warning");
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  controller.gain: [1, 2]\n  seed: {count: 3}\n");
  const Sweep sw = load_sweep(f.string(), {});
  REQUIRE(sw.warnings.size() == 1);
  CHECK_THAT(sw.warnings[0], Catch::Matchers::Contains("s.yaml:") &&
                                 Catch::Matchers::Contains("simulation.seed: no case draws anything from the seed") &&
                                 Catch::Matchers::Contains("all 3 seeds give the same result"));
  REQUIRE(sh(kBin + " sweep " + f.string() + " -q --out " + (d / "out").string() + " 2>" + (d / "err").string()) == 0);
  const std::string err = slurp(d / "err");
  CHECK(err.find("warning: ") == 0);
  CHECK(err.find("warning: ", 1) == std::string::npos);  // once, not per case
  // Noisy encoders (in the base or in a grid value) or a drawn onset use the seed: no warning.
  const fs::path g = write(d / "n.yaml", kSmallBase + "grid:\n  sensors: [{encoders: {noise: 0.01}}]\n  seed: [1, 2]\n");
  CHECK(load_sweep(g.string(), {}).warnings.empty());
  const fs::path h = write(d / "u.yaml", kSmallBase + "grid:\n  faults: {wheels: [1], onset: [{uniform: [1, 2]}]}\n  seed: [1, 2]\n");
  CHECK(load_sweep(h.string(), {}).warnings.empty());
}

TEST_CASE("sweep via the binary: jobs and shards give byte-identical files") {
  const fs::path d = dir_for("bytes");
  const std::string sweep = kSrc + "/scenarios/sweeps/one_fault_all_wheels.yaml";
  REQUIRE(sh(kBin + " sweep " + sweep + " -q --jobs 1 --out " + (d / "j1").string()) == 0);
  REQUIRE(sh(kBin + " sweep " + sweep + " -q --jobs 2 --out " + (d / "j2").string()) == 0);
  CHECK(slurp(d / "j1/runs.csv") == slurp(d / "j2/runs.csv"));
  CHECK(slurp(d / "j1/runs.jsonl") == slurp(d / "j2/runs.jsonl"));
  CHECK(slurp(d / "j1/sweep.json") == slurp(d / "j2/sweep.json"));
  std::string shards;
  for (int i = 1; i <= 3; ++i) {
    const fs::path s = d / ("s" + std::to_string(i));
    REQUIRE(sh(kBin + " sweep " + sweep + " -q --shard " + std::to_string(i) + "/3 --out " + s.string()) == 0);
    shards += " " + s.string();
  }
  REQUIRE(sh(kBin + " merge" + shards + " --out " + (d / "m").string()) == 0);
  CHECK(slurp(d / "m/runs.csv") == slurp(d / "j1/runs.csv"));
  CHECK(slurp(d / "m/runs.jsonl") == slurp(d / "j1/runs.jsonl"));
  CHECK(slurp(d / "m/sweep.json") == slurp(d / "j1/sweep.json"));
  CHECK(sh(kBin + " merge " + (d / "s1").string() + " " + (d / "s2").string() + " --out " + (d / "m2").string() +
           " 2>/dev/null") == 2);
  // 88 rows: 4 configurations x 11 fault sets x 2 allocations, plus the header.
  const std::string csv = slurp(d / "j1/runs.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 89);
}

namespace {

// Every number of a within rel of b's (relative to the larger magnitude), everything else equal.
void check_close(const nlohmann::json& a, const nlohmann::json& b, double rel, const std::string& where) {
  INFO(where);
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    CHECK(std::abs(x - y) <= rel * std::max(std::abs(x), std::abs(y)));
  } else if (a.is_object() && b.is_object()) {
    REQUIRE(a.size() == b.size());
    for (auto it = a.begin(); it != a.end(); ++it) {
      REQUIRE(b.contains(it.key()));
      check_close(it.value(), b[it.key()], rel, where + "." + it.key());
    }
  } else if (a.is_array() && b.is_array()) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) check_close(a[i], b[i], rel, where + "[" + std::to_string(i) + "]");
  } else {
    CHECK(a == b);
  }
}

}  // namespace

TEST_CASE("sweep --batch: exact under either instruction set is --batch off byte for byte, fast within 1e-12 and marked") {
  const fs::path d = dir_for("batch");
  // 88 cases: the one-fault ones on the fast path run batched, the two-fault ones with LOS alone.
  const std::string sweep = kSrc + "/scenarios/sweeps/one_fault_all_wheels.yaml -q";
  REQUIRE(sh(kBin + " sweep " + sweep + " --batch off --out " + (d / "off").string()) == 0);
  for (const std::string isa : {"auto", "portable"}) {
    const fs::path o = d / ("exact_" + isa);
    REQUIRE(sh(kBin + " sweep " + sweep + " --isa " + isa + " --out " + o.string()) == 0);
    for (const char* f : {"runs.csv", "runs.jsonl", "sweep.json"}) CHECK(slurp(o / f) == slurp(d / "off" / f));
  }
  REQUIRE(sh(kBin + " sweep " + sweep + " --batch fast --isa portable --out " + (d / "fast").string()) == 0);
  const nlohmann::json off = read_runs(d / "off"), fast = read_runs(d / "fast");
  CHECK(fast["batch"]["sincos"] == "polynomial");
  CHECK_FALSE(off.contains("batch"));
  REQUIRE(off["runs"].size() == 88);
  for (std::size_t i = 0; i < off["runs"].size(); ++i)
    check_close(fast["runs"][i], off["runs"][i], 1e-12, "case " + std::to_string(i));
  CHECK(slurp(d / "fast/runs.csv") != slurp(d / "off/runs.csv"));  // not bit for bit, as documented
  // Shards of an exact and a fast sweep are not one sweep.
  REQUIRE(sh(kBin + " sweep " + sweep + " --shard 1/2 --out " + (d / "s1").string()) == 0);
  REQUIRE(sh(kBin + " sweep " + sweep + " --shard 2/2 --batch fast --out " + (d / "s2").string()) == 0);
  CHECK(sh(kBin + " merge " + (d / "s1").string() + " " + (d / "s2").string() + " --out " + (d / "m").string() +
           " 2>/dev/null") == 2);
  CHECK_FALSE(fs::exists(d / "m"));
  // Bad values: exit 2, nothing written.
  CHECK(sh(kBin + " sweep " + sweep + " --batch quick --out " + (d / "bad").string() + " 2>/dev/null") == 2);
  CHECK(sh(kBin + " sweep " + sweep + " --isa sse9 --out " + (d / "bad").string() + " 2>/dev/null") == 2);
  CHECK_FALSE(fs::exists(d / "bad"));
}

TEST_CASE("a failing case records its error and the sweep exits 4") {
  const fs::path d = dir_for("fail");
  const fs::path f = write(d / "s.yaml", kSmallBase +
                                             "grid:\n"
                                             "  faults: [[1, 2, 3], none]\n");
  const int rc = sh(kBin + " sweep " + f.string() + " --out " + (d / "o").string() + " 2>" + (d / "err").string());
  CHECK(rc == 4);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("1 of 2 cases failed"));
  const std::string csv = slurp(d / "o/runs.csv");
  CHECK_THAT(csv, Catch::Contains("\n0,1,3,1;2;3,front_left;rear_left;rear_right,,0;0;0,0;0;0,weighted_pinv,none,invalid,") &&
                      Catch::Contains("fewer than two working wheels"));
  CHECK_THAT(csv, Catch::Contains("\n1,1,0,,,,,,weighted_pinv,none,ok,,"));
}

TEST_CASE("a case whose state becomes non-finite gets a diverged row and the sweep exits 4") {
  const fs::path d = dir_for("nonfinite");
  // Kp dt = 1e4: explicit Euler diverges from the 0.1 m initial offset.
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  controller.gain: [2, 1.0e6]\n");
  CHECK(sh(kBin + " sweep " + f.string() + " -q --out " + (d / "o").string() + " 2>/dev/null") == 4);
  const auto j = read_runs(d / "o");
  CHECK(j["failed"] == 1);
  CHECK(j["runs"][0]["status"] == "ok");
  CHECK(j["runs"][1]["status"] == "diverged");
  CHECK_THAT(j["runs"][1]["error"].get<std::string>(), Catch::StartsWith("the run diverged (position error beyond 1e6 m, or a non-finite state) at step "));
  CHECK(j["runs"][1]["metrics"].is_null());
}

TEST_CASE("set on a sweep changes every case and may not fight the grid") {
  const fs::path d = dir_for("set");
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  controller.allocation: [pinv, weighted_pinv]\n");
  REQUIRE(sh(kBin + " sweep " + f.string() + " -q --out " + (d / "a").string()) == 0);
  REQUIRE(sh(kBin + " sweep " + f.string() + " -q --set initial_pose=[1.3,0,0] --out " + (d / "b").string()) == 0);
  const auto a = read_runs(d / "a"), b = read_runs(d / "b");
  // The reference starts at (1, 0): the initial x error is 0.1 m, and 0.3 m with the override.
  for (int i = 0; i < 2; ++i) {
    CHECK(a["runs"][i]["metrics"]["max_abs"]["x"].get<double>() == Approx(0.1).epsilon(1e-12));
    CHECK(b["runs"][i]["metrics"]["max_abs"]["x"].get<double>() == Approx(0.3).epsilon(1e-12));
  }
  CHECK(sh(kBin + " sweep " + f.string() + " --set controller.allocation=pinv --out " + (d / "c").string() +
           " 2>" + (d / "err").string()) == 2);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("the grid also varies controller.allocation"));
}

TEST_CASE("a malformed sweep file exits 2 with FILE:LINE:COL and the key and writes nothing") {
  const fs::path d = dir_for("bad");
  const fs::path f1 = write(d / "a.yaml", kSmallBase + "grid:\n  controller.allocation: [pinv, weigthed]\n");
  CHECK(sh(kBin + " sweep " + f1.string() + " --out " + (d / "o1").string() + " 2>" + (d / "e1").string()) == 2);
  CHECK_THAT(slurp(d / "e1"), Catch::StartsWith("error: " + f1.string() + ":6:33: base.controller.allocation: unknown value"));
  CHECK_FALSE(fs::exists(d / "o1/runs.csv"));
  const fs::path f2 = write(d / "b.yaml", kSmallBase + "grid:\n  faults: [singel]\n");
  CHECK(sh(kBin + " sweep " + f2.string() + " --out " + (d / "o2").string() + " 2>" + (d / "e2").string()) == 2);
  CHECK_THAT(slurp(d / "e2"), Catch::StartsWith("error: " + f2.string() + ":6:12: grid.faults.0: unknown fault set"));
  const fs::path f3 = write(d / "c.yaml", kSmallBase + "grd:\n  a: [1]\n");
  CHECK(sh(kBin + " sweep " + f3.string() + " --out " + (d / "o3").string() + " 2>" + (d / "e3").string()) == 2);
  CHECK_THAT(slurp(d / "e3"), Catch::StartsWith("error: " + f3.string() + ":5:1: grd: unknown key; did you mean 'grid'?"));
  const fs::path f4 = write(d / "d.yaml", kSmallBase + "grid:\n  controller.gain: 3\n");
  CHECK(sh(kBin + " sweep " + f4.string() + " --out " + (d / "o4").string() + " 2>" + (d / "e4").string()) == 2);
  CHECK_THAT(slurp(d / "e4"), Catch::StartsWith("error: " + f4.string() + ":6:20: grid.controller.gain: wrong type"));
}

TEST_CASE("dry run lists the cases without running them") {
  const fs::path d = dir_for("dry");
  const std::string out = (d / "list.csv").string();
  REQUIRE(sh(kBin + " sweep " + kSrc + "/scenarios/sweeps/partial_faults.yaml --dry-run > " + out) == 0);
  const std::string s = slurp(out);
  CHECK(std::count(s.begin(), s.end(), '\n') == 1 + 4 * 4 * 2);
  CHECK_THAT(s, Catch::StartsWith("case,configuration,fault_count,failed_wheels,failed_wheel_names,active_pair,health,"
                                  "onset_s,allocation,desaturation,status,error\n0,4,1,1,front_left,,0,20,pinv,none,ready,\n"));
}

TEST_CASE("grid values, grid keys and shards are read as strictly as a scenario file") {
  const fs::path d = dir_for("strict");
  auto rejected = [&](const std::string& name, const std::string& grid, const std::string& fragment,
                      const std::string& args = "") {
    const fs::path f = write(d / (name + ".yaml"), kSmallBase + "grid:\n" + grid);
    const fs::path out = d / ("o_" + name), err = d / ("e_" + name);
    CHECK(sh(kBin + " sweep " + f.string() + " -q " + args + " --out " + out.string() + " 2>" + err.string()) == 2);
    CHECK_THAT(slurp(err), Catch::StartsWith("error: ") && Catch::Contains(fragment));
    CHECK_FALSE(fs::exists(out));
  };
  // A quoted number stays a string, as in a scenario file or --set.
  rejected("quoted", "  controller.gain: [\"2\", 3]\n",
           d.string() + "/quoted.yaml:6:21: base.controller.gain: wrong type: a quoted string (got '2'");
  rejected("quoted_nested", "  controller: [{gain: '2'}]\n", "base.controller.gain: wrong type: a quoted string");
  // ~ is not the default.
  rejected("null", "  controller.gain: [~, 3]\n", d.string() + "/null.yaml:6:21: base.controller.gain: empty value");
  rejected("empty_grid", "", "grid: empty grid");
  // One key inside another would overwrite its values and label the cases wrongly.
  rejected("overlap", "  controller: [{gain: 1}]\n  controller.gain: [3, 4]\n",
           d.string() + "/overlap.yaml:7:3: grid.controller.gain: overlaps the grid key 'controller' (" + d.string() +
               "/overlap.yaml:6:3)");
  rejected("overlap_faults", "  faults: [single]\n  faults.0.health: [0.5]\n", "overlaps the grid key 'faults'");
  rejected("seed_twice", "  seed: {count: 2}\n  simulation.seed: [1]\n", "overlaps the grid key 'simulation.seed'");
  // Shards: strictly positive integers, I <= N.
  for (const std::string spec : {"1/-3", "-1/3", "+1/3", " 1/3", "0/3", "4/3", "1/0", "1/3x", "1.0/3", "/3", "1/"})
    rejected("shard", "  controller.gain: [2, 3]\n", "--shard: expected I/N with 1 <= I <= N (got '" + spec + "')",
             "--shard '" + spec + "'");
  // The same grid without those faults runs.
  const fs::path ok = write(d / "ok.yaml", kSmallBase + "grid:\n  controller.gain: [2, 3]\n  seed: {count: 2}\n");
  CHECK(sh(kBin + " sweep " + ok.string() + " -q --shard 2/3 --out " + (d / "o_ok").string()) == 0);
}

TEST_CASE("a case whose values clash only in combination is an invalid row, and the other cases run") {
  const fs::path d = dir_for("combination");
  // heading_rad is refused with heading: tangent. Each value is fine against the base alone.
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  trajectory.heading: [fixed, tangent]\n"
                                                      "  trajectory.heading_rad: [0.5]\n");
  CHECK(sh(kBin + " sweep " + f.string() + " -q --out " + (d / "o").string() + " 2>" + (d / "err").string()) == 4);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("1 of 2 cases failed"));
  const auto j = read_runs(d / "o");
  CHECK(j["runs"][0]["status"] == "ok");
  CHECK(j["runs"][1]["status"] == "invalid");
  CHECK_THAT(j["runs"][1]["error"].get<std::string>(),
             Catch::StartsWith(f.string() + ":7:28: base.trajectory.heading_rad: heading_rad is only used with heading: fixed"));
  CHECK(j["runs"][1]["trajectory.heading"] == "tangent");
  CHECK(j["runs"][1]["configuration"].is_null());
  // A value that is wrong against the base alone still stops the sweep before anything runs.
  const fs::path g = write(d / "t.yaml", kSmallBase + "grid:\n  trajectory.heading: [fixed, sideways]\n");
  CHECK(sh(kBin + " sweep " + g.string() + " -q --out " + (d / "p").string() + " 2>/dev/null") == 2);
  CHECK_FALSE(fs::exists(d / "p"));
}

TEST_CASE("a 10-million-case grid is never expanded: any case is computed from its index") {
  const fs::path d = dir_for("lazy");
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  controller.gain: [1, 2, 3, 4, 5]\n"
                                                      "  seed: {count: 2000000, first: 7}\n");
  const Sweep sw = load_sweep(f.string(), {});
  CHECK(sw.case_count == 10'000'000);
  // Mixed radix, the last axis fastest: case i has gain index i / 2e6 and seed 7 + i % 2e6.
  const SweepCase c = sw.case_at(7'654'321);
  REQUIRE(c.overrides.size() == 2);
  CHECK(c.overrides[0].yaml == "4");
  CHECK(c.overrides[1].yaml == std::to_string(7 + 7'654'321 % 2'000'000));
  const std::string out = (d / "list.csv").string();
  REQUIRE(sh(kBin + " sweep " + f.string() + " --dry-run --shard 10000000/10000000 > " + out) == 0);
  const std::string s = slurp(out);
  CHECK(std::count(s.begin(), s.end(), '\n') == 2);
  CHECK_THAT(s, Catch::Contains("\n9999999,") && Catch::Contains(",5,2000006,ready,\n"));
}

TEST_CASE("merge refuses every input it cannot vouch for, with exit 2 and one line, and writes nothing") {
  const fs::path d = dir_for("merge_hostile");
  // A grid label with a newline: legitimate, quoted in runs.csv, and merged like any other.
  const fs::path f = write(d / "s.yaml", kSmallBase + "grid:\n  name: [\"two\\nlines\", plain, third]\n"
                                                      "  controller.gain: [1, 2]\n");
  const std::string sw = f.string();
  REQUIRE(sh(kBin + " sweep " + sw + " -q --out " + (d / "ref").string()) == 0);
  for (int i = 1; i <= 2; ++i)
    REQUIRE(sh(kBin + " sweep " + sw + " -q --shard " + std::to_string(i) + "/2 --out " + (d / ("s" + std::to_string(i))).string()) == 0);
  const std::string s1 = (d / "s1").string(), s2 = (d / "s2").string();
  REQUIRE(sh(kBin + " merge " + s1 + " " + s2 + " --out " + (d / "m").string()) == 0);
  for (const char* file : {"runs.csv", "runs.jsonl", "sweep.json"}) CHECK(slurp(d / "m" / file) == slurp(d / "ref" / file));
  CHECK_THAT(slurp(d / "m/runs.csv"), Catch::Contains("\"two\nlines\""));

  int n = 0;
  auto refused = [&](const std::string& inputs, const std::string& fragment, const std::string& out_dir = "") {
    const fs::path out = out_dir.empty() ? d / ("o" + std::to_string(++n)) : fs::path(out_dir);
    const fs::path err = d / ("e" + std::to_string(n));
    CHECK(sh(kBin + " merge " + inputs + " --out " + out.string() + " 2>" + err.string()) == 2);
    const std::string e = slurp(err);
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_THAT(e, Catch::StartsWith("error: ") && Catch::Contains(fragment));
    if (out_dir.empty()) CHECK_FALSE(fs::exists(out / "sweep.json"));
  };
  auto copy_of = [&](const std::string& name) {
    const fs::path c = d / name;
    fs::copy(d / "s2", c, fs::copy_options::recursive);
    return c;
  };
  // A shard run with another --set, which the manifest records.
  REQUIRE(sh(kBin + " sweep " + sw + " -q --shard 2/2 --set initial_pose=[1.2,0,0] --out " + (d / "other_set").string()) == 0);
  refused(s1 + " " + (d / "other_set").string(), "their sweep.json differ in sweep.sets");
  // A truncated runs.csv row.
  const fs::path cut = copy_of("cut");
  const std::string csv = slurp(cut / "runs.csv");
  write(cut / "runs.csv", csv.substr(0, csv.size() - 40));
  refused(s1 + " " + cut.string(), "is cut off (no final newline): a truncated file");
  // A field ftcsim does not write, in a line that is otherwise whole: refused, not copied into the merge.
  const fs::path foreign = copy_of("foreign");
  std::string fj = slurp(foreign / "runs.jsonl");
  fj.insert(fj.find("{\"case\":") + 1, "\"injected\":1,");
  write(foreign / "runs.jsonl", fj);
  refused(s1 + " " + foreign.string(), "runs.jsonl: line 1 has the key \"injected\", which ftcsim does not write");
  // The same, nested inside a figure and inside a column: the line would still be copied whole.
  const fs::path nested = copy_of("nested");
  std::string nj = slurp(nested / "runs.jsonl");
  nj.insert(nj.find("\"rms\":{") + 7, "\"injected\":1,");
  write(nested / "runs.jsonl", nj);
  refused(s1 + " " + nested.string(), "line 1 has the key \"metrics.rms.injected\", which ftcsim does not write");
  const fs::path in_column = copy_of("in_column");
  std::string cj = slurp(in_column / "runs.jsonl");
  const auto status_at = cj.find("\"status\":\"ok\"");
  REQUIRE(status_at != std::string::npos);
  cj.replace(status_at, 13, "\"status\":{\"ok\":{\"injected\":1}}");
  write(in_column / "runs.jsonl", cj);
  refused(s1 + " " + in_column.string(), "line 1 has the key \"status.ok\", which ftcsim does not write");
  // A line longer than ftcsim ever writes (a 300 MB one took 1.47 GB): refused before it fills memory.
  const fs::path huge = copy_of("huge");
  write(huge / "runs.jsonl", slurp(huge / "runs.jsonl") + std::string(std::size_t{5} << 20, 'x') + "\n");
  refused(s1 + " " + huge.string(), "runs.jsonl: line 4 is longer than 4194304 bytes");
  const fs::path huge_csv = copy_of("huge_csv");
  write(huge_csv / "runs.csv", slurp(huge_csv / "runs.csv") + std::string(std::size_t{5} << 20, 'x') + "\n");
  refused(s1 + " " + huge_csv.string(), "runs.csv: line 6: a record longer than 4194304 bytes");
  // runs.csv disagreeing with runs.jsonl: one RMS value changed in the CSV only.
  const fs::path edited = copy_of("edited");
  std::string e = slurp(edited / "runs.csv");
  const auto last_line = e.rfind('\n', e.size() - 2) + 1;
  const auto ok_at = e.find(",ok,,,", last_line);  // status ok, no error, no warnings
  REQUIRE(ok_at != std::string::npos);
  e.insert(ok_at + 6, "9");  // the first metric column, rms_x_m, gains a leading digit
  write(edited / "runs.csv", e);
  refused(s1 + " " + edited.string(), "runs.csv and runs.jsonl disagree in column rms_x_m");
  // Deeply nested JSON does not crash the merge.
  const fs::path deep = copy_of("deep");
  write(deep / "sweep.json", std::string(100000, '[') + std::string(100000, ']'));
  refused(s1 + " " + deep.string(), "JSON nested deeper than 32 levels");
  const fs::path deep_row = copy_of("deep_row");
  std::string rows = slurp(deep_row / "runs.jsonl");
  rows.replace(0, rows.find('\n'), std::string(5000, '[') + std::string(5000, ']'));
  write(deep_row / "runs.jsonl", rows);
  refused(s1 + " " + deep_row.string(), "JSON nested deeper than 32 levels");
  // Counts that are not non-negative integers: a float beyond any integer (the cast was undefined; found by
  // fuzzing), a fraction, a negative index, a string.
  auto with_count = [&](const std::string& name, const std::string& from, const std::string& to) {
    const fs::path c = copy_of(name);
    std::string m = slurp(c / "sweep.json");
    const auto at = m.find(from);
    REQUIRE(at != std::string::npos);
    m.replace(at, from.size(), to);
    write(c / "sweep.json", m);
    return c.string();
  };
  refused(s1 + " " + with_count("huge_total", "\"cases_total\": 6", "\"cases_total\": 6.1e111"),
          "sweep.cases_total is 6.1e+111, expected a non-negative integer");
  refused(s1 + " " + with_count("fraction", "\"cases_total\": 6", "\"cases_total\": 6.5"),
          "sweep.cases_total is 6.5, expected a non-negative integer");
  refused(s1 + " " + with_count("negative", "\"index\": 2", "\"index\": -2"),
          "shard.index is -2, expected a non-negative integer");
  refused(s1 + " " + with_count("text", "\"count\": 2", "\"count\": \"2\""),
          "shard.count is \"2\", expected a non-negative integer");
  // An incomplete directory (no manifest), a shard given twice, a shard missing.
  const fs::path incomplete = copy_of("incomplete");
  fs::remove(incomplete / "sweep.json");
  refused(s1 + " " + incomplete.string(), "is not a complete sweep output (no sweep.json");
  refused(s1 + " " + s1, "shard 1 is given twice");
  refused(s1, "got 1 of 2 shards");
  // --out an input, or inside one: the inputs are never overwritten.
  const std::string before = slurp(d / "s1/runs.csv");
  refused(s1 + " " + s2, "is the input", s1);
  refused(s1 + " " + s2, "is inside the input", (d / "s1" / "sub").string());
  CHECK(slurp(d / "s1/runs.csv") == before);
}

TEST_CASE("a sweep directory has one writer, --resume checks its inputs, and stale case directories go") {
  const fs::path d = dir_for("writer");
  const std::string sw = kSrc + "/bench/sweep_200.yaml", out = (d / "o").string();
  // A second sweep into a directory that a running one holds is refused at once.
  const std::string slow = " --set simulation.dt=0.0001 --jobs 1";
  const std::string bg = kBin + " sweep " + sw + " -q" + slow + " --out " + out + " & echo $! > " + (d / "pid").string();
  REQUIRE(sh(bg) == 0);
  // It holds the lock from before it writes .sweep-partial/inputs.json until it has written sweep.json.
  for (int i = 0; i < 200 && !fs::exists(d / "o/.sweep-partial/inputs.json"); ++i) sh("sleep 0.02");
  REQUIRE(fs::exists(d / "o/.sweep-partial/inputs.json"));
  CHECK(sh(kBin + " sweep " + sw + " -q --out " + out + " 2>" + (d / "err").string()) == 2);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("another ftcsim run, sweep or merge is writing into this directory"));
  sh("kill -KILL $(cat " + (d / "pid").string() + ") 2>/dev/null; sleep 0.2");
  CHECK_FALSE(fs::exists(d / "o/sweep.json"));  // killed: the directory says it is incomplete
  // --resume with other inputs than the interrupted run's.
  CHECK(sh(kBin + " sweep " + sw + " -q --set simulation.dt=0.0002 --out " + out + " --resume 2>" + (d / "err2").string()) == 2);
  CHECK_THAT(slurp(d / "err2"), Catch::Contains("was started with other inputs (they differ in sweep.sets)"));
  CHECK(sh(kBin + " sweep " + sw + " -q --out " + (d / "fresh").string() + " --resume 2>/dev/null") == 2);
  CHECK_FALSE(fs::exists(d / "fresh"));  // a refused --resume creates nothing
  // Case directories of an earlier --per-run sweep do not stay beside the results of a later one.
  const std::string small = kSrc + "/scenarios/sweeps/one_fault_all_wheels.yaml";
  REQUIRE(sh(kBin + " sweep " + small + " -q --per-run --out " + (d / "p").string()) == 0);
  CHECK(fs::exists(d / "p/cases/000000/summary.json"));
  REQUIRE(sh(kBin + " sweep " + small + " -q --out " + (d / "p").string()) == 0);
  CHECK_FALSE(fs::exists(d / "p/cases"));
  CHECK_FALSE(fs::exists(d / "p/.sweep-partial"));
}

// A case prepared from the base and axis values read once must equal the case parsed from YAML: rows, errors
// and hashes alike. Without a planner, prepare falls back to the parsing path, the reference.
namespace {
void check_planned_equals_parsed(const Sweep& sw, std::size_t max_cases) {
  INFO(sw.file);
  REQUIRE(sw.planner);
  SweepOptions opt;
  opt.jobs = 2;
  opt.shard.count = std::max<std::size_t>(1, (sw.case_count + max_cases - 1) / max_cases);
  const auto planned = run_sweep(sw, opt);
  Sweep parsed = sw;
  parsed.planner.reset();
  const auto reference = run_sweep(parsed, opt);
  REQUIRE(planned.size() == reference.size());
  REQUIRE(!planned.empty());
  for (std::size_t i = 0; i < planned.size(); ++i) {
    INFO("case " << planned[i].index);
    CHECK(planned[i].csv_row == reference[i].csv_row);
    CHECK(planned[i].json_row == reference[i].json_row);
    if (planned[i].status == CaseStatus::invalid) continue;
    // The warnings, with their locations (not in the rows).
    CHECK(prepare_sweep_case(sw, planned[i].index).warnings == prepare_sweep_case(parsed, planned[i].index).warnings);
  }
}
}  // namespace

TEST_CASE("Planned cases equal parsed cases on every shipped sweep") {
  for (const char* dir : {"scenarios/sweeps", "scenarios/paper"})
    for (const auto& e : fs::directory_iterator(kSrc + "/" + dir)) {
      if (e.path().extension() != ".yaml" || slurp(e.path()).find("\ngrid:") == std::string::npos) continue;
      check_planned_equals_parsed(load_sweep(e.path().string(), {}), 24);
    }
  check_planned_equals_parsed(load_sweep(kSrc + "/bench/sweep_10k.yaml", {}), 24);
}

TEST_CASE("axis values read on several threads: the same cases, and the first bad value's error, as on one") {
  const fs::path d = dir_for("threads");
  // 400 gains, one per line from line 8, so that every thread count splits them (and, below, three bad ones).
  std::string grid = "grid:\n  controller.allocation: [pinv, weighted_pinv]\n  controller.gain:\n";
  const int first_line = 8;  // kSmallBase is 4 lines, then "grid:", the allocation axis, "controller.gain:"
  auto gains = [&](const std::vector<int>& bad) {
    std::string g;
    for (int i = 0; i < 400; ++i)
      g += std::find(bad.begin(), bad.end(), i) != bad.end() ? "    - '2'\n" : "    - " + std::to_string(1.0 + 0.01 * i) + "\n";
    return g;
  };
  const std::string good = write(d / "good.yaml", kSmallBase + grid + gains({})).string();
  const Sweep one = load_sweep(good, {}, 1);
  SweepOptions opt;
  opt.jobs = 2;
  opt.shard.count = 40;  // 20 cases from each
  const auto rows_one = run_sweep(one, opt);
  for (unsigned jobs : {2u, 3u, 8u}) {
    INFO("jobs " << jobs);
    const Sweep many = load_sweep(good, {}, jobs);
    const auto rows = run_sweep(many, opt);
    REQUIRE(rows.size() == rows_one.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      CHECK(rows[i].csv_row == rows_one[i].csv_row);
      CHECK(rows[i].json_row == rows_one[i].json_row);
    }
    check_planned_equals_parsed(many, 20);
  }
  // The bad values at 390, 157 and 158 (in file order 157 first): every thread count names line 8 + 157.
  const std::string bad = write(d / "bad.yaml", kSmallBase + grid + gains({390, 157, 158})).string();
  const std::string expected =
      bad + ":" + std::to_string(first_line + 157) + ":7: base.controller.gain: wrong type: a quoted string";
  for (unsigned jobs : {1u, 2u, 3u, 8u}) {
    INFO("jobs " << jobs);
    try {
      (void)load_sweep(bad, {}, jobs);
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::StartsWith(expected));
    }
  }
  // The CLI passes its --jobs, and gives the same message.
  const fs::path err = d / "err";
  CHECK(sh(kBin + " sweep " + bad + " -q --jobs 2 --out " + (d / "o").string() + " 2>" + err.string()) == 2);
  CHECK_THAT(slurp(err), Catch::StartsWith("error: " + expected));
  CHECK_FALSE(fs::exists(d / "o"));
}

TEST_CASE("axis values read one after another on one copy of the base: each case has its own value only") {
  const fs::path d = dir_for("one_copy");
  // A sensors axis the base lacks, whose second value has no encoders: were the first value's kept, its cases
  // would have noisy encoders. A dotted key that creates maps on its way down. 70 gains: more than
  // kSweepValuesPerClone, so the copy is made again within the axis. Each case against its own parse.
  std::string gains = "  controller.gain: [";
  for (int i = 0; i < 70; ++i) gains += (i ? ", " : "") + std::to_string(0.5 + 0.05 * i);
  const auto sw = load_sweep(write(d / "s.yaml", kSmallBase +
                                                     "  faults: [{wheel: 1, health: 0.5, onset: 2.0}]\n"
                                                     "grid:\n"
                                                     "  sensors: [{encoders: {noise: 0.1}}, {pose: {noise_xy: 0.01, noise_psi: 0.001}},"
                                                     " {encoders: {noise: 0.2, ticks_per_revolution: 1024}}]\n"
                                                     "  controller.fdi.hold: [0.1, 0.3]\n" +
                                                     gains + "]\n"
                                                     "  seed: [5]\n")
                                 .string(),
                             {"controller.health=estimated"});
  REQUIRE(sw.case_count == 3 * 2 * 70);
  check_planned_equals_parsed(sw, 420);
  // And directly: the pose-only value's cases have the default encoders, not the first value's 0.1 rad/s.
  const PreparedRun pose_only = prepare_sweep_case(sw, 1 * 2 * 70 + 3);
  CHECK(pose_only.scenario.sensors.encoder_noise_rad_s == ftcsim::limits::kDefaultEncoderNoise_rad_s);
  CHECK(pose_only.scenario.sensors.encoder_ticks_per_rev == ftcsim::limits::kDefaultEncoderTicksPerRev);
  CHECK(pose_only.scenario.sensors.pose_noise_m == 0.01);
  CHECK(pose_only.scenario.controller.gain(0) == Approx(0.5 + 0.05 * 3));
}

TEST_CASE("a faults-axis value is the faults its YAML text reads as, without reading it") {
  // Every kind of value the axis makes: no fault, one and two wheels, numbers (a negative zero, the smallest
  // normal, many digits) and {uniform: [a, b]} for either key. Each value's faults, as the grid made them,
  // against the scenario reader's on the value's own text.
  const fs::path d = dir_for("typed_faults");
  const auto sw = load_sweep(write(d / "s.yaml", kSmallBase +
                                                     "grid:\n"
                                                     "  faults: {wheels: [none, single, [1, 3]], health: [-0.0, 2.2250738585072014e-308,"
                                                     " 0.1234567890123456789, {uniform: [0.25, 0.75]}], onset: [0, 1.5, {uniform: [1e-3, 2]}]}\n")
                                 .string(),
                             {});
  REQUIRE(sw.axes.size() == 1);
  const auto& values = sw.axes[0].values;
  REQUIRE(values.size() == 1 + (4 + 1) * 4 * 3);
  std::size_t uniform_health = 0, uniform_onset = 0;
  for (const GridOverride& v : values) {
    INFO(v.yaml);
    REQUIRE(v.faults);
    const Document doc = Document::load_text("faults: " + v.yaml + "\n", "value.yaml");
    const ftcsim::Scenario read = read_scenario_section(doc, doc.root(), "", kFaults);
    REQUIRE(v.faults->size() == read.faults.size());
    for (std::size_t i = 0; i < read.faults.size(); ++i) {
      const ftcsim::FaultSpec &a = (*v.faults)[i], &b = read.faults[i];
      CHECK(a.wheel == b.wheel);
      CHECK(a.kind == b.kind);
      // Bit for bit, so that a negative zero stays one.
      CHECK(std::signbit(a.health) == std::signbit(b.health));
      CHECK(a.health == b.health);
      CHECK(a.onset_s == b.onset_s);
      CHECK(a.duration_s == b.duration_s);
      CHECK(a.period_s == b.period_s);
      CHECK(a.duty == b.duty);
      CHECK(a.stuck_speed_rad_s == b.stuck_speed_rad_s);
      CHECK(a.health_uniform.has_value() == b.health_uniform.has_value());
      if (a.health_uniform && b.health_uniform) CHECK(*a.health_uniform == *b.health_uniform);
      CHECK(a.onset_uniform_s.has_value() == b.onset_uniform_s.has_value());
      if (a.onset_uniform_s && b.onset_uniform_s) CHECK(*a.onset_uniform_s == *b.onset_uniform_s);
      CHECK(a.detection_delay_s.has_value() == b.detection_delay_s.has_value());
      CHECK(a.known_health.has_value() == b.known_health.has_value());
      uniform_health += b.health_uniform.has_value();
      uniform_onset += b.onset_uniform_s.has_value();
    }
  }
  // The uniform draws were among them: 6 faults per health and onset pair (4 single wheels, the pair's 2), one
  // uniform health of 4 and one uniform onset of 3.
  CHECK(uniform_health == 6 * 1 * 3);
  CHECK(uniform_onset == 6 * 4 * 1);
  check_planned_equals_parsed(sw, 61);
}

namespace {
bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }
}  // namespace

TEST_CASE("a model whose phases come from a PhaseMemo is the model made without one, bit for bit") {
  // Every case of every shipped sweep in grid order (the order a worker prepares them in), through one memo: the
  // allocations (pinv, weighted_pinv, wls, cgi, column_removal, direct), guidance (LOS, unicycle), limits,
  // ramps and intermittent faults they hold. The memo must have been used, and each phase must equal the one
  // made afresh in every field a run reads.
  ftcsim::PhaseMemo memo;
  std::size_t cases = 0, phases = 0;
  for (const char* dir : {"scenarios/sweeps", "scenarios/paper"})
    for (const auto& e : fs::directory_iterator(kSrc + "/" + dir)) {
      if (e.path().extension() != ".yaml" || slurp(e.path()).find("\ngrid:") == std::string::npos) continue;
      const Sweep sw = load_sweep(e.path().string(), {});
      SweepCasePreparer preparer(sw);  // and a worker's memos as the public API gives them
      for (std::size_t i = 0; i < std::min<std::size_t>(sw.case_count, 400); ++i) {
        INFO(e.path().filename().string() << " case " << i);
        PreparedRun alone;
        try {
          alone = prepare_sweep_case(sw, i);
        } catch (const InputError&) {
          CHECK_THROWS_AS(preparer.prepare(i), InputError);
          continue;  // an invalid case: nothing more to compare
        }
        const PreparedRun kept_run = preparer.prepare(i);
        CHECK(kept_run.resolved_yaml == alone.resolved_yaml);
        CHECK(kept_run.sha256 == alone.sha256);
        CHECK(kept_run.warnings == alone.warnings);
        CHECK(kept_run.model.phases.size() == alone.model.phases.size());
        const ftcsim::Scenario s = alone.scenario;
        const ftcsim::Model fresh = ftcsim::make_model(s);
        const ftcsim::Model kept = ftcsim::make_model(s, &memo);
        REQUIRE(kept.phases.size() == fresh.phases.size());
        CHECK(kept.stages.linear_map == fresh.stages.linear_map);
        CHECK(kept.stages.hold == fresh.stages.hold);
        CHECK(kept.warnings.size() == fresh.warnings.size());
        for (std::size_t p = 0; p < fresh.phases.size(); ++p) {
          const ftcsim::Phase &a = kept.phases[p], &b = fresh.phases[p];
          CHECK(a.k_begin == b.k_begin);
          CHECK(same_bits(&a.t_begin_s, &b.t_begin_s, 1));
          CHECK(same_bits(a.lambda.data(), b.lambda.data(), 4));
          CHECK(same_bits(a.Hhat.data(), b.Hhat.data(), 4));
          CHECK(same_bits(a.M.data(), b.M.data(), 9));
          CHECK(same_bits(a.alloc.A.data(), b.alloc.A.data(), 12));
          CHECK(same_bits(a.alloc.BH.data(), b.alloc.BH.data(), 12));
          CHECK(same_bits(a.alloc.qdot_max.data(), b.alloc.qdot_max.data(), 4));
          CHECK(a.alloc.locked == b.alloc.locked);
          CHECK(a.alloc.method == b.alloc.method);
          CHECK(a.alloc.desaturation == b.alloc.desaturation);
          CHECK(a.alloc.A_subset.size() == b.alloc.A_subset.size());
          CHECK(a.allocation_rank == b.allocation_rank);
          CHECK(a.effective_rank == b.effective_rank);
          CHECK(a.delivers_exactly == b.delivers_exactly);
          CHECK(a.known_dead == b.known_dead);
          CHECK(a.line_of_sight == b.line_of_sight);
          CHECK(same_bits(&a.los_axis_rad, &b.los_axis_rad, 1));
          CHECK(a.unicycle == b.unicycle);
          CHECK(a.axle.mode == b.axle.mode);
          CHECK(same_bits(a.axle.c.data(), b.axle.c.data(), 3));
          CHECK(same_bits(&a.axle.rho_m, &b.axle.rho_m, 1));
          ++phases;
        }
        ++cases;
      }
    }
  INFO(cases << " cases, " << phases << " phases, " << memo.hits() << " from the memo");
  CHECK(cases > 500);
  CHECK(memo.hits() > phases / 2);
  CHECK(memo.hits() < phases);
}

TEST_CASE("Planned cases equal parsed cases when axes share a section, clash, or vary the seed") {
  const fs::path d = dir_for("planned");
  // controller.allocation x controller.gain share a section (read per combination); heading_rad clashes with a
  // tangent heading in some cases only; wheel 1 at health 0 with pinv makes no fault clash; the seed list and
  // the dt axis share the simulation section; a --set reaches every case.
  const auto sw = load_sweep(write(d / "s.yaml", kSmallBase +
                                                     "  sensors: {encoders: {noise: 0.05}}\n"
                                                     "  controller: {health: estimated}\n"
                                                     "  robot: {half_width: 0.005}\n"
                                                     "grid:\n"
                                                     "  controller.allocation: [pinv, weighted_pinv, wls]\n"
                                                     "  controller.gain: [1, 2.5, 60]\n"
                                                     "  trajectory.heading: [fixed, tangent]\n"
                                                     "  trajectory.heading_rad: [0.5]\n"
                                                     "  faults: {wheels: [single], health: [0.0, 0.5], onset: [2.0]}\n"
                                                     "  simulation.dt: [0.01, 0.02]\n"
                                                     "  seed: [3, 7]\n")
                                 .string(),
                             {"robot.max_wheel_speed=12"});
  check_planned_equals_parsed(sw, 1000);
  // Warnings from the base (an implausible half width) and from a grid value (Kp dt = 0.6 or 1.2): located in
  // the sweep file, at the base key or at the grid value.
  // Case 322: weighted_pinv, gain 60, heading fixed, wheel 1 at health 0, dt 0.02, seed 3 (mixed radix
  // 3, 3, 2, 1, 8, 2, 2).
  const auto w = prepare_sweep_case(sw, 322).warnings;
  REQUIRE(w.size() == 2);
  CHECK_THAT(w[0], Catch::Contains("s.yaml:7:") && Catch::Contains("base.robot.half_width"));
  CHECK_THAT(w[1], Catch::Contains("s.yaml:10:") && Catch::Contains("base.controller.gain") && Catch::Contains("Kp dt = 1.2"));
  const auto rows = run_sweep(sw, SweepOptions{});
  std::size_t invalid = 0;
  for (const auto& r : rows) invalid += r.status == CaseStatus::invalid;
  CHECK(invalid == rows.size() / 2);  // every tangent case
}

TEST_CASE("groups.csv: interleaved groups, failed rows, and the same bytes whatever the memory budget") {
  const fs::path d = dir_for("groups");
  // Two groups (configuration 1 and 2) interleaved row by row, as when the seed axis is not the last; an invalid
  // and a diverged row count as runs but not as ok; a quoted label with a comma and a newline stays one field.
  const fs::path runs = write(d / "runs.csv",
                              "case,configuration,label,simulation.seed,status,error,rms_pos_m,fdi_false_alarms,scenario_sha256\n"
                              "0,1,\"a,\nb\",1,ok,,1,0,h\n"
                              "1,2,c,1,ok,,10,1,h\n"
                              "2,1,\"a,\nb\",2,ok,,2,0,h\n"
                              "3,2,c,2,diverged,\"the run diverged\",,,\n"
                              "4,1,\"a,\nb\",3,invalid,\"bad, very\",,,\n"
                              "5,1,\"a,\nb\",4,ok,,4,1,h\n"
                              "6,2,c,3,ok,,20,0,h\n"
                              "7,1,\"a,\nb\",5,ok,,3,0,h\n");
  auto groups = [&](std::size_t budget) {
    std::string out;
    REQUIRE(write_groups_csv(runs.string(), [&](std::string_view s) { out += s; }, budget));
    return out;
  };
  const std::string whole = groups(kGroupStatsBudgetBytes), one_by_one = groups(1);
  CHECK(whole == one_by_one);
  const fs::path g = write(d / "groups.csv", whole);
  // Read back with an independent reader: Python's csv module.
  const fs::path py = write(d / "read.py",
                            "import csv, sys\n"
                            "rows = list(csv.DictReader(open(sys.argv[1], newline='')))\n"
                            "for r in rows:\n"
                            "    print(r['group'], repr(r['label']), r['runs'], r['ok'], r['false_alarm_rate'], r['rms_pos_m_mean'],"
                            " r['rms_pos_m_sd'], r['rms_pos_m_min'], r['rms_pos_m_p5'], r['rms_pos_m_p50'], r['rms_pos_m_p95'],"
                            " r['rms_pos_m_max'])\n");
  REQUIRE(sh("python3 '" + py.string() + "' '" + g.string() + "' >'" + (d / "out.txt").string() + "'") == 0);
  std::istringstream lines(slurp(d / "out.txt"));
  std::string id, label;
  std::size_t n = 0, ok = 0;
  double fa = 0, mean = 0, sd = 0, mn = 0, p5 = 0, p50 = 0, p95 = 0, mx = 0;
  // Group 0: rms 1, 2, 4, 3 over 4 ok runs of 5; numpy's linear percentiles of [1, 2, 3, 4]: h = 3p.
  REQUIRE(lines >> id >> label >> n >> ok >> fa >> mean >> sd >> mn >> p5 >> p50 >> p95 >> mx);
  CHECK(id == "0");
  CHECK(label == "'a,\\nb'");
  CHECK(n == 5);
  CHECK(ok == 4);
  CHECK(fa == Approx(0.25));
  CHECK(mean == Approx(2.5));
  CHECK(sd == Approx(std::sqrt(5.0 / 3.0)));
  CHECK(mn == 1);
  CHECK(p5 == Approx(1.15));
  CHECK(p50 == Approx(2.5));
  CHECK(p95 == Approx(3.85));
  CHECK(mx == 4);
  // Group 1: rms 10 and 20 over 2 ok runs of 3.
  REQUIRE(lines >> id >> label >> n >> ok >> fa >> mean >> sd >> mn >> p5 >> p50 >> p95 >> mx);
  CHECK(id == "1");
  CHECK(n == 3);
  CHECK(ok == 2);
  CHECK(fa == Approx(0.5));
  CHECK(mean == Approx(15));
  CHECK(sd == Approx(std::sqrt(50.0)));
  CHECK(p5 == Approx(10.5));
  CHECK(p95 == Approx(19.5));
  CHECK_FALSE(lines >> id);
}


// groups.csv as the rows come (sweep_internal.hpp's StreamedGroups) against the pass over the file above: the
// same bytes, or it gives up and the pass is used.
TEST_CASE("groups.csv built as the rows come: the file pass's bytes, or it gives up") {
  const fs::path d = dir_for("groups_streamed");
  const std::string head =
      "case,configuration,label,simulation.seed,status,error,rms_pos_m,fdi_false_alarms,scenario_sha256\n";
  // Group 0 (5 rows: 1 invalid) and group 1 (3 rows: 1 diverged), interleaved or one after the other.
  const std::vector<std::string> a = {"0,1,\"a,\nb\",1,ok,,1,0,h", "2,1,\"a,\nb\",2,ok,,2,0,h",
                                      "4,1,\"a,\nb\",3,invalid,\"bad, very\",,,", "5,1,\"a,\nb\",4,ok,,4,1,h",
                                      "7,1,\"a,\nb\",5,ok,,3,0,h"};
  const std::vector<std::string> b = {"1,2,c,1,ok,,10,1,h", "3,2,c,2,diverged,\"the run diverged\",,,",
                                      "6,2,c,3,ok,,20,0,h"};
  const std::vector<std::string> interleaved = {a[0], b[0], a[1], b[1], a[2], a[3], b[2], a[4]};
  std::vector<std::string> contiguous = a;  // as when the seed axis is the last
  contiguous.insert(contiguous.end(), b.begin(), b.end());
  const auto pass = [&](const std::vector<std::string>& rows) {
    std::string text = head;
    for (const auto& r : rows) text += r + "\n";
    const fs::path runs = write(d / "runs.csv", text);
    std::string out;
    REQUIRE(write_groups_csv(runs.string(), [&](std::string_view s) { out += s; }));
    return out;
  };
  std::istringstream hs(head);
  CsvReader hr(hs);
  CsvRecord hrec;
  REQUIRE(hr.next(hrec));
  const detail::GroupColumns cols(hrec.value);
  REQUIRE(cols.valid());
  detail::RowSampler sampler(cols);
  // (finished, bytes) of the streamed build over rows, each group complete at group_rows rows.
  const auto streamed = [&](const std::vector<std::string>& rows, std::size_t group_rows, std::size_t budget) {
    std::string out;
    detail::StreamedGroups sg(cols, group_rows, budget, [&](std::string_view s) { out += s; });
    detail::GroupSample s;
    for (const auto& r : rows) {
      sampler.sample(r, s);
      sg.add(s);
    }
    const bool done = sg.finish();
    return std::make_pair(done, out);
  };
  for (const std::vector<std::string>* rows : std::vector<const std::vector<std::string>*>{&interleaved, &contiguous}) {
    const std::string want = pass(*rows);
    // Each group's size known: group 0 completes at its 5th row, group 1 (3 rows) only at the end.
    const auto [ok5, got5] = streamed(*rows, 5, kGroupStatsBudgetBytes);
    CHECK(ok5);
    CHECK(got5 == want);
    // Both groups at 3 rows: group 0's 4th row comes after it was complete.
    CHECK_FALSE(streamed(*rows, 3, kGroupStatsBudgetBytes).first);
    // More than the budget held.
    CHECK_FALSE(streamed(*rows, 5, 64).first);
  }
  // Group 1's rows all come before group 0's last ones: at 3 rows a group, group 0's 4th row comes after it
  // was complete; at 5, group 1 (3 rows) is completed at the end.
  const std::vector<std::string> b_first = {a[0], b[0], b[1], b[2], a[1], a[2], a[3], a[4]};
  CHECK_FALSE(streamed(b_first, 3, kGroupStatsBudgetBytes).first);
  const auto [ok_b, got_b] = streamed(b_first, 5, kGroupStatsBudgetBytes);
  CHECK(ok_b);
  CHECK(got_b == pass(b_first));
  // Two groups of 3 rows, group 1 complete while group 0 is open: its line waits, and the lines come in the
  // order of the groups' first rows.
  const std::vector<std::string> waits = {a[0], b[0], b[1], b[2], a[1], a[3]};
  const auto [ok_w, got_w] = streamed(waits, 3, kGroupStatsBudgetBytes);
  CHECK(ok_w);
  CHECK(got_w == pass(waits));
  CHECK(got_w.find("\n0,") < got_w.find("\n1,"));
}

TEST_CASE("a sweep's groups.csv is the pass's over its runs.csv, the seed axis inside the others or not") {
  const fs::path d = dir_for("groups_sweep");
  const std::string noisy = "  sensors: {encoders: {noise: 0.05}}\n  controller: {health: estimated}\n"
                            "  faults: [{wheel: 2, health: 0.3, onset: 4}]\n";
  for (const std::string grid : {"grid:\n  controller.gain: [1, 2, 3]\n  seed: {count: 4}\n",
                                 "grid:\n  seed: {count: 4}\n  controller.gain: [1, 2, 3]\n",
                                 "grid:\n  controller.gain: [1, 2]\n  seed: [5, 9, 2]\n  robot.configuration: [1, 2]\n"}) {
    CAPTURE(grid);
    const fs::path f = write(d / "s.yaml", kSmallBase + noisy + grid);
    const fs::path out = d / "out";
    fs::remove_all(out);
    REQUIRE(sh(kBin + " sweep " + f.string() + " -q --jobs 2 --out " + out.string()) == 0);
    std::string want;
    REQUIRE(write_groups_csv((out / "runs.csv").string(), [&](std::string_view s) { want += s; }));
    CHECK(slurp(out / "groups.csv") == want);
    CHECK(std::count(want.begin(), want.end(), '\n') == (grid.find("configuration") != std::string::npos ? 5 : 4));
  }
}

// Provenance (docs/sweep-format.md): every file a case reads is hashed into the inputs that --resume and merge
// compare, so are the outputs asked for; the spelling of a path is not.
TEST_CASE("resume and merge refuse an edited CSV reference or other outputs, and accept ./s.yaml for s.yaml") {
  const fs::path d = dir_for("provenance");
  write(d / "ref.csv", "t,x,y,psi\n0,0,0,0\n1,0.1,0,0\n2,0.2,0,0\n");
  write(d / "s.yaml",
        "base:\n  trajectory: {type: csv, file: ref.csv}\n  simulation: {dt: 0.0002, duration: 2}\n"
        "grid:\n  controller.gain: [1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6, 6.5]\n");
  // 10 M steps a case: 0.3 s on the fast path of a 2026 desktop core, so the kill lands mid-sweep (1e6 steps did not).
  // Under the sanitizers a step is about 50 x slower (0.8 M steps/s on a 2-core machine) and 1 M steps a case does.
#if defined(__SANITIZE_ADDRESS__)
  const std::string slow = " --set simulation.dt=0.000002";
#else
  const std::string slow = " --set simulation.dt=0.0000002";
#endif
  const auto manifest = [&](const std::string& dir) { return nlohmann::json::parse(slurp(d / dir / "sweep.json")); };
  REQUIRE(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q --out a") == 0);
  const auto files = manifest("a")["sweep"]["files_read"];
  REQUIRE(files.size() == 1);
  CHECK(files[0]["file"] == "ref.csv");
  // The SHA-256 of the bytes, computed apart: sha256sum.
  REQUIRE(sh("cd " + d.string() + " && sha256sum ref.csv | cut -c1-64 > ref.sha") == 0);
  CHECK(files[0]["sha256"].get<std::string>() + "\n" == slurp(d / "ref.sha"));
  CHECK(manifest("a")["outputs"] == nlohmann::json{{"per_run", false}, {"timeseries", false}});
  // An interrupted sweep (killed once a few rows are in), resumed after the CSV changed: refused.
  const auto interrupted = [&](const std::string& out, const std::string& flags) {
    REQUIRE(sh("cd " + d.string() + " && (" + kBin + " sweep s.yaml -q --jobs 1" + slow + flags + " --out " + out +
               " & echo $! > pid)") == 0);
    for (int i = 0; i < 300 && !fs::exists(d / out / ".sweep-partial/inputs.json"); ++i) sh("sleep 0.02");
    sh("sleep 0.3; kill -KILL $(cat " + (d / "pid").string() + "); sleep 0.2");
    REQUIRE_FALSE(fs::exists(d / out / "sweep.json"));
  };
  interrupted("b", "");
  write(d / "ref.csv", "t,x,y,psi\n0,0,0,0\n1,0.1,0,0\n2,0.3,0,0\n");
  CHECK(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q --jobs 1" + slow + " --out b --resume 2>err") == 2);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("was started with other inputs (they differ in sweep.files_read"));
  // Shards run before and after the edit do not merge.
  REQUIRE(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q --shard 1/2 --out s1") == 0);
  write(d / "ref.csv", "t,x,y,psi\n0,0,0,0\n1,0.1,0,0\n2,0.2,0,0\n");
  REQUIRE(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q --shard 2/2 --out s2") == 0);
  CHECK(sh("cd " + d.string() + " && " + kBin + " merge s1 s2 --out m 2>err") == 2);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("their sweep.json differ in sweep.files_read"));
  // --per-run asked for on resume but not at the start: refused.
  interrupted("c", "");
  CHECK(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q --jobs 1" + slow + " --per-run --out c --resume 2>err") == 2);
  CHECK_THAT(slurp(d / "err"), Catch::Contains("(they differ in outputs.per_run)"));
  // ./s.yaml is s.yaml: the resume finishes, byte-identical to an uninterrupted run.
  CHECK(sh("cd " + d.string() + " && " + kBin + " sweep ./s.yaml -q --jobs 1" + slow + " --out c --resume") == 0);
  REQUIRE(sh("cd " + d.string() + " && " + kBin + " sweep s.yaml -q" + slow + " --out whole") == 0);
  for (const char* f : {"runs.csv", "runs.jsonl"}) CHECK(slurp(d / "c" / f) == slurp(d / "whole" / f));
  // And shards of ./s.yaml and s.yaml merge.
  REQUIRE(sh("cd " + d.string() + " && " + kBin + " sweep ./s.yaml -q --shard 1/2 --out t1") == 0);
  CHECK(sh("cd " + d.string() + " && " + kBin + " merge t1 s2 --out m2") == 0);
  CHECK(slurp(d / "m2/runs.csv") == slurp(d / "a/runs.csv"));
}

TEST_CASE("a case's warnings are in its row, in runs.jsonl, and counted on stderr, for a sweep and a merge") {
  const fs::path d = dir_for("warnings");
  const fs::path f = write(d / "s.yaml", kSmallBase + "  faults: [{wheel: 1, health: 0, onset: 2}]\n"
                                                      "grid:\n  faults.0.onset: [2, 20]\n");
  const std::string warning = "faults.0.onset: onset 20 s is after the end of the run (10 s); this fault never acts";
  for (const std::string how : {"sweep", "merge"}) {
    INFO(how);
    const fs::path out = d / how;
    if (how == "sweep") {
      REQUIRE(sh(kBin + " sweep " + f.string() + " --out " + out.string() + " 2>" + (d / "err").string()) == 0);
    } else {
      for (const char* s : {"1", "2"})
        REQUIRE(sh(kBin + " sweep " + f.string() + " -q --shard " + s + "/2 --out " + (d / s).string()) == 0);
      REQUIRE(sh(kBin + " merge " + (d / "1").string() + " " + (d / "2").string() + " --out " + out.string() + " 2>" +
                 (d / "err").string()) == 0);
    }
    CHECK_THAT(slurp(d / "err"), Catch::Contains("warning: 1 of 2 cases have warnings; see the warnings column of " +
                                                 out.string() + "/runs.csv"));
    const auto j = read_runs(out);
    CHECK(j["runs"][0]["warnings"] == nlohmann::json::array());
    CHECK(j["runs"][1]["warnings"] == nlohmann::json::array({warning}));
    std::istringstream csv(slurp(out / "runs.csv"));
    std::string header, row0, row1;
    std::getline(csv, header);
    std::getline(csv, row0);
    std::getline(csv, row1);
    CHECK_THAT(header, Catch::Contains(",status,error,warnings,rms_x_m,"));
    CHECK_THAT(row0, Catch::Contains(",ok,,,"));
    CHECK_THAT(row1, Catch::Contains(",ok,," + warning + ","));  // no comma in it: not quoted
  }
}

TEST_CASE("merge accepts every key ftcsim writes: shards with estimated health, sensors and limits") {
  const fs::path d = dir_for("merge_keys");
  const fs::path f = write(d / "s.yaml", "base: " + kSrc + "/scenarios/examples/circle_one_fault_estimated.yaml\n"
                                         "grid:\n  controller.gain: [1.5, 2]\n  robot.max_wheel_speed: [unlimited, 30]\n");
  REQUIRE(sh(kBin + " sweep " + f.string() + " -q --set simulation.duration=3 --out " + (d / "ref").string()) == 0);
  for (const char* s : {"1", "2", "3"})
    REQUIRE(sh(kBin + " sweep " + f.string() + " -q --set simulation.duration=3 --shard " + s + "/3 --out " + (d / s).string()) == 0);
  CHECK(sh(kBin + " merge " + (d / "1").string() + " " + (d / "2").string() + " " + (d / "3").string() + " --out " +
           (d / "m").string()) == 0);
  CHECK_THAT(slurp(d / "m/runs.jsonl"), Catch::Contains("\"health_stage\""));
  for (const char* file : {"runs.csv", "runs.jsonl", "sweep.json"}) CHECK(slurp(d / "m" / file) == slurp(d / "ref" / file));
}

// The built binary, as a user runs it.
#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftcsim_cli_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `ftcsim ARGS` through the shell from the source directory.
Result ftcsim(const std::string& args) {
  const fs::path dir = scratch("io");
  const std::string cmd = std::string("cd '") + FTCSIM_SOURCE_DIR + "' && '" + FTCSIM_BIN + "' " + args + " >'" +
                          (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err")};
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

const std::string kExample = "scenarios/examples/circle_one_fault_weighted.yaml";

}  // namespace

TEST_CASE("cli: run prints the error table") {
  const Result r = ftcsim("run " + kExample);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("rms") && Catch::Contains("x [m]") && Catch::Contains("steady |e|"));
  CHECK(r.err.empty());
}

TEST_CASE("cli: --json is the summary and --out writes the three files and the hash is sha256sum of the resolved file") {
  const fs::path out = scratch("out");
  const Result r = ftcsim("run " + kExample + " --json --out '" + out.string() + "'");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "ok");
  for (const char* stat : {"rms", "mean", "max_abs", "final", "steady_state"})
    for (const char* c : {"x", "y", "psi", "pos"}) CHECK(j["metrics"][stat][c].is_number());
  CHECK(j["phases"].size() == 2);
  CHECK(j["phases"][1]["allocation_rank"] == 3);
  CHECK(j["peak_wheel_speed_rad_s"]["front_left"].is_number());
  CHECK(j["ftcsim"]["commit"].is_string());
  REQUIRE(fs::exists(out / "summary.json"));
  REQUIRE(fs::exists(out / "summary.csv"));
  REQUIRE(fs::exists(out / "scenario.resolved.yaml"));
  CHECK(nlohmann::json::parse(slurp(out / "summary.json")) == j);
  const std::string csv = slurp(out / "summary.csv");
  CHECK(lines(csv) == 2);
  CHECK_THAT(csv, Catch::StartsWith("name,status,steps,dt_s,rms_x_m,rms_y_m,rms_psi_rad,rms_pos_m,"));
  // Independent hash of the file on disk.
  const std::string cmd = "sha256sum '" + (out / "scenario.resolved.yaml").string() + "' > '" +
                          (out / "sum.txt").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(slurp(out / "sum.txt").substr(0, 64) == j["scenario"]["sha256"].get<std::string>());
}

TEST_CASE("cli: running the resolved scenario repeats the run exactly") {
  const fs::path a = scratch("rerun_a"), b = scratch("rerun_b");
  REQUIRE(ftcsim("run " + kExample + " -q --out '" + a.string() + "'").code == 0);
  REQUIRE(ftcsim("run '" + (a / "scenario.resolved.yaml").string() + "' -q --out '" + b.string() + "'").code == 0);
  CHECK(slurp(a / "summary.csv") == slurp(b / "summary.csv"));
  CHECK(slurp(a / "scenario.resolved.yaml") == slurp(b / "scenario.resolved.yaml"));
}

TEST_CASE("cli: --set changes the run like an edited file") {
  const Result a = ftcsim("run " + kExample + " --json --set controller.allocation=pinv");
  const Result b = ftcsim("run " + kExample + " --json --set 'faults=[{wheel: 2, health: 0, onset: 20}]'");
  const Result c = ftcsim("run " + kExample + " --json");
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out), jc = nlohmann::json::parse(c.out);
  CHECK(ja["metrics"]["rms"]["pos"].get<double>() > jc["metrics"]["rms"]["pos"].get<double>());
  CHECK(jb["phases"][1]["health"][1] == 0.0);
  CHECK(jb["phases"][1]["health"][0] == 1.0);
}

TEST_CASE("cli: --timeseries streams N + 1 rows") {
  const fs::path out = scratch("ts");
  const Result r = ftcsim("run " + kExample + " -q --timeseries --set simulation.duration=2 --out '" + out.string() + "'");
  REQUIRE(r.code == 0);
  const std::string ts = slurp(out / "timeseries.csv");
  CHECK(lines(ts) == 1 + 2001);
  CHECK_THAT(ts, Catch::StartsWith("t_s,x_m,y_m,psi_rad,x_d_m,y_d_m,psi_d_rad,e_x_m,e_y_m,e_psi_rad,e_pos_m,e_pose_m,psi_c_rad,"
                                   "qdot_1_front_left_rad_s"));
}

TEST_CASE("cli: validate") {
  const Result ok = ftcsim("validate " + kExample);
  CHECK(ok.code == 0);
  CHECK_THAT(ok.out, Catch::StartsWith("ok: "));
  const Result bad = ftcsim("validate " + kExample + " --set controller.gain=0");
  CHECK(bad.code == 2);
  CHECK(lines(bad.err) == 1);
  CHECK_THAT(bad.err, Catch::StartsWith("error: --set controller.gain=0:1:1: controller.gain: must be positive"));
  CHECK(bad.out.empty());
}

TEST_CASE("cli: invalid input exits 2 with one line and writes nothing") {
  const fs::path out = scratch("bad");
  const Result r = ftcsim("run " + kExample + " --set simulation.duration=65.0005 --out '" + out.string() + "'");
  CHECK(r.code == 2);
  CHECK(lines(r.err) == 1);
  // The offending key is dt, read from the file (line 23, column 7), though duration came from --set.
  CHECK_THAT(r.err, Catch::StartsWith("error: " + kExample + ":23:7: simulation.dt: duration / dt must be"));
  CHECK(fs::is_empty(out));
  CHECK(ftcsim("run does/not/exist.yaml").code == 2);
  CHECK(ftcsim("run scenarios").code == 2);
  CHECK(ftcsim("run " + kExample + " --no-such-flag").code == 2);
  CHECK(ftcsim("").code == 2);
}

TEST_CASE("cli: a non-finite run exits 3 and leaves no file and earlier results survive") {
  const fs::path out = scratch("nonfinite");
  REQUIRE(ftcsim("run " + kExample + " -q --out '" + out.string() + "'").code == 0);
  const std::string before = slurp(out / "summary.csv");
  const Result r = ftcsim("run " + kExample + " --timeseries --set controller.gain=1e6 --out '" + out.string() + "'");
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Catch::Contains(": the run diverged (position error beyond 1e6 m, or a non-finite state) at step "));
  CHECK(slurp(out / "summary.csv") == before);
  CHECK_FALSE(fs::exists(out / "timeseries.csv"));
  for (const auto& e : fs::directory_iterator(out)) CHECK((e.path().filename() == ".ftcsim" || e.path().filename().string()[0] != '.'));
}

TEST_CASE("cli: --version and --help") {
  const Result v = ftcsim("--version");
  CHECK(v.code == 0);
  CHECK_THAT(v.out, Catch::StartsWith("ftcsim 0."));
  const Result h = ftcsim("run --help");
  CHECK(h.code == 0);
  CHECK_THAT(h.out, Catch::Contains("--set") && Catch::Contains("--timeseries") && Catch::Contains("--out"));
}

TEST_CASE("cli: --every N writes every Nth row of the full time series, and the last row") {
  const fs::path full = scratch("every_full"), sparse = scratch("every_sparse");
  const std::string sc = "scenarios/examples/square_waypoints.yaml --set simulation.dt=0.01";
  REQUIRE(ftcsim("run " + sc + " -q --timeseries --out '" + full.string() + "'").code == 0);
  REQUIRE(ftcsim("run " + sc + " -q --timeseries --every 700 --out '" + sparse.string() + "'").code == 0);
  std::vector<std::string> a, b;
  std::istringstream fa(slurp(full / "timeseries.csv")), fb(slurp(sparse / "timeseries.csv"));
  for (std::string l; std::getline(fa, l);) a.push_back(l);
  for (std::string l; std::getline(fb, l);) b.push_back(l);
  // 3000 steps: the header, k = 0, 700, ..., 2800, and k = 3000.
  REQUIRE(a.size() == 3002);
  REQUIRE(b.size() == 1 + 5 + 1);
  CHECK(b[0] == a[0]);
  for (std::size_t i = 0; i < 5; ++i) CHECK(b[1 + i] == a[1 + 700 * i]);
  CHECK(b.back() == a.back());
  CHECK(slurp(full / "summary.json") == slurp(sparse / "summary.json"));  // the metrics use every sample
  CHECK(ftcsim("run " + sc + " -q --every 10 --out '" + sparse.string() + "'").code == 2);
  CHECK(ftcsim("run " + sc + " -q --timeseries --every 0 --out '" + sparse.string() + "'").code == 2);
}

TEST_CASE("cli: sweep --print-case N prints the case's resolved scenario, whose hash is its scenario_sha256") {
  const fs::path dir = scratch("print_case");
  const std::string sweep = "scenarios/sweeps/two_fault_saturation.yaml --set simulation.dt=0.05";
  REQUIRE(ftcsim("sweep " + sweep + " -q --per-run --out '" + dir.string() + "'").code == 0);
  for (int c : {0, 17, 47}) {
    const Result r = ftcsim("sweep " + sweep + " --print-case " + std::to_string(c));
    REQUIRE(r.code == 0);
    char name[16];
    std::snprintf(name, sizeof name, "%06d", c);
    CHECK(r.out == slurp(dir / "cases" / name / "scenario.resolved.yaml"));
  }
  const Result past = ftcsim("sweep " + sweep + " --print-case 48");
  CHECK(past.code == 2);
  CHECK_THAT(past.err, Catch::Contains("has 48 case(s), 0 .. 47"));
  CHECK(ftcsim("sweep " + sweep + " --print-case 1 --dry-run").code == 2);
}

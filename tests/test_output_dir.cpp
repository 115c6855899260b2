// Output directories ftcsim owns (docs/robustness.md): user files are never touched, a run or sweep replaces
// exactly its own set, all or nothing, and a publish cut off part-way is undone by the next writer.
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/output_dir.hpp"

using namespace ftcsim::io;
namespace fs = std::filesystem;

namespace {

const std::string kBin = FTCSIM_BIN;
const std::string kSrc = FTCSIM_SOURCE_DIR;
const std::string kScenario = kSrc + "/scenarios/examples/circle_no_fault.yaml";
const std::string kSweep = kSrc + "/scenarios/sweeps/one_fault_all_wheels.yaml";

fs::path dir_for(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftcsim_outdir_test_" + std::to_string(::getpid())) / name;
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

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

struct Result {
  int code;
  std::string err;
};
Result sh(const std::string& cmd) {
  const std::string err = (fs::temp_directory_path() / ("ftcsim_outdir_err_" + std::to_string(::getpid()))).string();
  const int s = std::system((cmd + " 2>" + err).c_str());
  return {WIFEXITED(s) ? WEXITSTATUS(s) : -1, slurp(err)};
}

// Every entry below `d` with its content ("/" for a directory): two equal snapshots are the same tree.
std::map<std::string, std::string> snapshot(const fs::path& d) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(d))
    s[fs::relative(e.path(), d).string()] = e.is_directory() ? "/" : slurp(e.path());
  return s;
}

// User files under the names ftcsim writes, and some others.
void seed_user_files(const fs::path& d) {
  for (const char* f : {"cases/input1.yaml", "runs.json", "runs.csv", "groups.csv", "summary.json", ".profile.tmp.1",
                        ".runs.csv.tmp.abcdef", "notes.txt"})
    write(d / f, std::string("mine: ") + f + "\n");
}

std::vector<std::string> marker_files(const fs::path& d) {
  return nlohmann::json::parse(slurp(d / kMarkerFile))["files"].get<std::vector<std::string>>();
}

}  // namespace

TEST_CASE("every subcommand refuses a directory of user files and changes nothing in it, --force included") {
  const fs::path d = dir_for("user");
  REQUIRE(sh(kBin + " sweep " + kSweep + " -q --shard 1/2 --out " + (d / "s1").string()).code == 0);
  REQUIRE(sh(kBin + " sweep " + kSweep + " -q --shard 2/2 --out " + (d / "s2").string()).code == 0);
  const fs::path u = d / "u";
  seed_user_files(u);
  const auto before = snapshot(u);
  const std::string shards = (d / "s1").string() + " " + (d / "s2").string();
  for (const std::string& cmd :
       {"run " + kScenario + " -q --out ", "run " + kScenario + " -q --timeseries --out ", "sweep " + kSweep + " -q --out ",
        "sweep " + kSweep + " -q --per-run --timeseries --out ", "merge " + shards + " --out "}) {
    INFO(cmd);
    const Result r = sh(kBin + " " + cmd + u.string());
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("is not empty (it holds .profile.tmp.1, .runs.csv.tmp.abcdef, cases, groups.csv") &&
                          Catch::Contains("has no ftcsim marker") && Catch::Contains("--force"));
    CHECK(snapshot(u) == before);
    // --force adopts only ftcsim's names; a user's file inside cases/ still refuses the sweep.
    const Result f = sh(kBin + " " + cmd + u.string() + " --force");
    if (cmd.rfind("run", 0) == 0) {
      CHECK(f.code == 0);
      CHECK_THAT(f.err, Catch::Contains("warning: --force: replaced " + u.string() + "/summary.json, which ftcsim had not written"));
      for (const auto& [k, v] : before)
        if (k != "summary.json") CHECK((v == "/" ? fs::is_directory(u / k) : slurp(u / k) == v));
      fs::remove_all(u);
      seed_user_files(u);
    } else {
      CHECK(f.code == 2);
      CHECK_THAT(f.err, Catch::Contains(u.string() + "/cases/input1.yaml: not a file ftcsim wrote"));
      CHECK(snapshot(u) == before);
    }
  }
  // Without the file in cases/, --force replaces runs.csv, groups.csv and runs.json, and nothing else.
  fs::remove(u / "cases/input1.yaml");
  const Result f = sh(kBin + " sweep " + kSweep + " -q --out " + u.string() + " --force");
  CHECK(f.code == 0);
  CHECK_THAT(f.err, Catch::Contains("/runs.json, which ftcsim had not written") && Catch::Contains("/groups.csv, which ftcsim had not written"));
  CHECK_FALSE(fs::exists(u / "runs.json"));
  CHECK_FALSE(fs::exists(u / "groups.csv"));  // the sweep has no seed axis: no groups
  REQUIRE(sh(kBin + " sweep " + kSweep + " -q --out " + (d / "ref").string()).code == 0);
  CHECK(slurp(u / "runs.csv") == slurp(d / "ref/runs.csv"));
  for (const char* k : {"summary.json", ".profile.tmp.1", ".runs.csv.tmp.abcdef", "notes.txt"}) CHECK(slurp(u / k) == before.at(k));
  CHECK(marker_files(u) == std::vector<std::string>{"runs.csv", "runs.jsonl", "sweep.json"});
}

TEST_CASE("a file of the user's under a name ftcsim writes, in a directory ftcsim marked, is never replaced") {
  const fs::path d = dir_for("unlisted");
  const std::string seeded = (d / "seeded.yaml").string();
  write(seeded,
        "base:\n  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n  simulation: {dt: 0.01, duration: 2}\n"
        "grid:\n  simulation.seed: [1, 2]\n");
  REQUIRE(sh(kBin + " sweep " + kSweep + " -q --out " + (d / "o").string()).code == 0);
  REQUIRE_FALSE(fs::exists(d / "o/groups.csv"));
  write(d / "o/groups.csv", "my groups\n");  // the marker does not list it: it is the user's
  const Result r = sh(kBin + " sweep " + seeded + " -q --out " + (d / "o").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains((d / "o/groups.csv").string() + ": not written by ftcsim (" + (d / "o").string() +
                                    "/.ftcsim does not list it), and a sweep writes that name"));
  CHECK(slurp(d / "o/groups.csv") == "my groups\n");
  const Result f = sh(kBin + " sweep " + seeded + " -q --out " + (d / "o").string() + " --force");
  CHECK(f.code == 0);
  CHECK_THAT(f.err, Catch::Contains("warning: --force: replaced " + (d / "o").string() + "/groups.csv, which ftcsim had not written"));
  CHECK(slurp(d / "o/groups.csv") != "my groups\n");
}

TEST_CASE("a marker ftcsim did not write, or one of another kind, is refused and nothing is removed") {
  const fs::path d = dir_for("marker");
  REQUIRE(sh(kBin + " run " + kScenario + " -q --out " + (d / "r").string()).code == 0);
  const auto run_dir = snapshot(d / "r");
  const Result k = sh(kBin + " sweep " + kSweep + " -q --out " + (d / "r").string());
  CHECK(k.code == 2);
  CHECK_THAT(k.err, Catch::Contains("holds ftcsim's run output") && Catch::Contains("a sweep writes only into"));
  CHECK(snapshot(d / "r") == run_dir);
  // A marker listing a path outside ftcsim's names.
  write(d / "h/keep/precious.txt", "mine\n");
  write(d / "h" / kMarkerFile, R"({"ftcsim_output": "run", "files": ["../h/keep", "summary.json"]})");
  const auto hostile = snapshot(d / "h");
  const Result h = sh(kBin + " run " + kScenario + " -q --out " + (d / "h").string());
  CHECK(h.code == 2);
  CHECK_THAT(h.err, Catch::Contains("not ftcsim's marker of an output directory (files lists \"../h/keep\""));
  CHECK(snapshot(d / "h") == hostile);
  write(d / "j" / kMarkerFile, "{not json");
  CHECK(sh(kBin + " run " + kScenario + " -q --out " + (d / "j").string()).code == 2);
}

TEST_CASE("run --out replaces its own set: no stale time series, one lock, and nothing left by a failed run") {
  const fs::path d = dir_for("run");
  const std::string out = (d / "o").string();
  REQUIRE(sh(kBin + " run " + kScenario + " -q --timeseries --out " + out).code == 0);
  CHECK(fs::exists(d / "o/timeseries.csv"));
  REQUIRE(sh(kBin + " run " + kScenario + " -q --out " + out).code == 0);
  CHECK_FALSE(fs::exists(d / "o/timeseries.csv"));
  CHECK(marker_files(d / "o") == std::vector<std::string>{"scenario.resolved.yaml", "summary.csv", "summary.json"});
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d / "o")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{".ftcsim", "scenario.resolved.yaml", "summary.csv", "summary.json"});
  // Bad names are exit 2 with the reason.
  const Result empty = sh(kBin + " run " + kScenario + " -q --out ''");
  CHECK(empty.code == 2);
  CHECK_THAT(empty.err, Catch::Contains("--out: the directory name is empty"));
  const Result lng = sh(kBin + " run " + kScenario + " -q --out " + std::string(5000, 'a'));
  CHECK(lng.code == 2);
  CHECK_THAT(lng.err, Catch::Contains("--out: the directory name is 5000 characters long; expected at most 4000"));
  const Result part = sh(kBin + " run " + kScenario + " -q --out " + (d / std::string(300, 'b')).string());
  CHECK(part.code == 2);
  CHECK_THAT(part.err, Catch::Contains("a part of the directory name is 300 characters long; expected at most 255"));
  // A diverged run into a new directory (and its new parent) leaves neither.
  const Result div = sh(kBin + " run " + kScenario + " -q --set controller.gain=1e6 --out " + (d / "new/deeper").string());
  CHECK(div.code == 3);
  CHECK_FALSE(fs::exists(d / "new"));
  // ... and into an empty directory of the user's, leaves it empty.
  fs::create_directories(d / "empty");
  CHECK(sh(kBin + " run " + kScenario + " -q --set controller.gain=1e6 --out " + (d / "empty").string()).code == 3);
  CHECK(fs::is_empty(d / "empty"));
  // Two runs into one directory: the second is refused while the first holds the lock.
  const std::string slow = " -q --set simulation.dt=0.00001 --timeseries --out " + out;
  REQUIRE(std::system((kBin + " run " + kScenario + slow + " & echo $! > " + (d / "pid").string()).c_str()) == 0);
  for (int i = 0; i < 200 && !fs::exists(d / "o/.run-partial"); ++i) ::usleep(20000);
  const Result second = sh(kBin + " run " + kScenario + " -q --out " + out);
  CHECK(second.code == 2);
  CHECK_THAT(second.err, Catch::Contains("another ftcsim run, sweep or merge is writing into this directory"));
  // Until the process has gone (its handler removes the staging directory first).
  const std::string pid = "$(cat " + (d / "pid").string() + ")";
  CHECK(std::system(("kill -TERM " + pid + "; for i in $(seq 200); do kill -0 " + pid +
                     " 2>/dev/null || break; sleep 0.05; done").c_str()) == 0);
  CHECK_FALSE(fs::exists(d / "o/.run-partial"));
  CHECK(marker_files(d / "o") == std::vector<std::string>{"scenario.resolved.yaml", "summary.csv", "summary.json"});
}

TEST_CASE("a sweep's diverged cases leave no case directory, and merge leaves no old cases/ beside its output") {
  const fs::path d = dir_for("cases");
  write(d / "s.yaml",
        "base:\n  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n  initial_pose: [1.1, 0, 0]\n"
        "  simulation: {dt: 0.01, duration: 10}\ngrid:\n  controller.gain: [2, 1.0e6]\n");
  CHECK(sh(kBin + " sweep " + (d / "s.yaml").string() + " -q --per-run --out " + (d / "o").string()).code == 4);
  CHECK(fs::exists(d / "o/cases/000000/summary.json"));
  CHECK_FALSE(fs::exists(d / "o/cases/000001"));
  // Shards inside the merge's --out (scripts/sweep-parallel.sh's layout) are its inputs, not foreign files.
  REQUIRE(sh(kBin + " sweep " + kSweep + " -q --per-run --out " + (d / "m").string()).code == 0);
  REQUIRE(fs::exists(d / "m/cases"));
  for (const char* s : {"1/2", "2/2"})
    REQUIRE(sh(kBin + " sweep " + kSweep + " -q --shard " + s + " --out " + (d / "m" / ("shard-" + std::string(1, s[0]))).string()).code == 0);
  const Result r = sh(kBin + " merge " + (d / "m/shard-1").string() + " " + (d / "m/shard-2").string() + " --out " + (d / "m").string());
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  CHECK_FALSE(fs::exists(d / "m/cases"));
  CHECK(fs::exists(d / "m/shard-1/sweep.json"));
}

namespace {
std::size_t g_fail_at = 0;
void fail_at_step(std::size_t step) {
  if (step == g_fail_at) throw OutputError("injected failure at step " + std::to_string(step));
}
void exit_at_step(std::size_t step) {
  if (step == g_fail_at) ::_exit(0);
}
}  // namespace

TEST_CASE("a publish that fails at any step leaves the previous result, and one cut off is undone next time") {
  const fs::path d = dir_for("publish");
  const Sweep first = load_sweep(kSweep, {}), second = load_sweep(kSweep, {"controller.gain=3"});
  SweepOptions opt;
  opt.jobs = 2;
  opt.per_run_dir = "";  // any value: the cases go into the staging directory
  run_sweep_to_dir(second, opt, (d / "want").string(), false);
  const auto want = snapshot(d / "want");
  const fs::path o = d / "o";
  run_sweep_to_dir(first, opt, o.string(), false);
  const auto old = snapshot(o);
  REQUIRE(old != want);
  // Old set: runs.csv, runs.jsonl, cases, sweep.json out; the new set in: 8 renames.
  constexpr std::size_t kSteps = 8;
  for (g_fail_at = 0; g_fail_at < kSteps; ++g_fail_at) {
    INFO("failure at step " << g_fail_at);
    ftcsim::io::detail::publish_step_hook = fail_at_step;
    CHECK_THROWS_WITH(run_sweep_to_dir(second, opt, o.string(), false),
                      Catch::Contains("injected failure") && Catch::Contains("the previous result is unchanged"));
    ftcsim::io::detail::publish_step_hook = nullptr;
    auto now = snapshot(o);
    for (auto it = now.begin(); it != now.end();)  // the new result waits for --resume
      it = it->first.rfind(".sweep-partial", 0) == 0 ? now.erase(it) : std::next(it);
    CHECK(now == old);
  }
  // A process that dies at any step: the next writer puts the previous set back first, and --resume then
  // publishes the finished new one.
  for (g_fail_at = 0; g_fail_at < kSteps; ++g_fail_at) {
    INFO("killed at step " << g_fail_at);
    fs::remove_all(o);
    run_sweep_to_dir(first, opt, o.string(), false);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ftcsim::io::detail::publish_step_hook = exit_at_step;
      try {
        run_sweep_to_dir(second, opt, o.string(), false);
      } catch (...) {
      }
      ::_exit(1);  // not reached: the hook ends the process first
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(nlohmann::json::parse(slurp(o / kMarkerFile)).contains("publishing"));
    {
      OutputDir claim("--out", o, OutputKind::sweep, false);  // only the claim, as --resume makes it
      claim.keep_staging();
    }
    auto now = snapshot(o);
    for (auto it = now.begin(); it != now.end();)
      it = it->first.rfind(".sweep-partial", 0) == 0 ? now.erase(it) : std::next(it);
    CHECK(now == old);
    run_sweep_to_dir(second, opt, o.string(), true);
    CHECK(snapshot(o) == want);
  }
}

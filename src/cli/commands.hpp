// Subcommands, one file each (cmd_x.cpp): an arguments struct XArgs, setup_x(CLI::App&, XArgs&) and
// run_x(const XArgs&).
#pragma once
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ftcsim/io/output/run.hpp"

namespace ftcsim::cli {

enum class Exit : int {
  ok = 0,
  failure = 1,       // could not write outputs, internal error
  invalid = 2,       // invalid usage, scenario or sweep
  diverged = 3,      // the run failed numerically (position error beyond 1e6 m, or a non-finite state)
  cases_failed = 4,  // a sweep finished, but some cases failed
};

// The --set help of run and validate.
inline constexpr const char* kSetHelp =
    "Override a scenario key with a YAML value, e.g. --set controller.gain=3 or "
    "--set 'faults=[{wheel: 2, health: 0, onset: 20}]'. Lists are indexed by number (faults.0.health). Repeatable.";

// The --force help of run, sweep and merge.
inline constexpr const char* kForceHelp =
    "Also write into a --out DIR that is not empty and that ftcsim did not mark as its own (DIR/.ftcsim): "
    "replaces only the names ftcsim writes there (listed on stderr) and keeps everything else";

// What --force adopted in an unmarked directory, on stderr.
inline void print_adopted(const std::string& dir, const std::vector<std::string>& adopted) {
  for (const auto& n : adopted)
    std::fprintf(stderr, "warning: --force: replaced %s/%s, which ftcsim had not written\n", dir.c_str(), n.c_str());
}

// The scenario's warnings on stderr, one line each.
inline void print_warnings(const io::PreparedRun& r) {
  for (const auto& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

struct RunArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out_dir;
  bool out_given{false};  // --out '' is an error, not the absence of --out
  bool force{false};
  bool timeseries{false};
  std::int64_t every{1};
  bool json{false};
  bool quiet{false};
};
void setup_run(CLI::App& app, RunArgs& o);
Exit run_run(const RunArgs& o);

struct ValidateArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool print_resolved{false};
};
void setup_validate(CLI::App& app, ValidateArgs& o);
Exit run_validate(const ValidateArgs& o);

struct SweepArgs {
  std::string sweep;
  std::vector<std::string> sets;
  unsigned jobs{0};  // 0: all cores
  std::string shard{"1/1"};
  bool dry_run{false};
  std::string out_dir;
  bool per_run{false};
  bool timeseries{false};
  bool quiet{false};
  bool resume{false};
  bool force{false};
  std::optional<std::size_t> print_case;  // print this case's resolved scenario and stop
  std::string batch{"exact"};  // exact, fast or off (core/batch.hpp)
  std::string isa{"auto"};     // auto, avx2 or portable
};
void setup_sweep(CLI::App& app, SweepArgs& o);
Exit run_sweep(const SweepArgs& o);

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool force{false};
};
void setup_merge(CLI::App& app, MergeArgs& o);
Exit run_merge(const MergeArgs& o);

}  // namespace ftcsim::cli

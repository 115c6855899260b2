// Subcommands: each has an options struct, setup_x(CLI::App&) and run_x(const XOptions&).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ftcsim::cli {

enum class Exit : int {
  ok = 0,
  failure = 1,       // could not write outputs, internal error
  invalid = 2,       // invalid usage, scenario or sweep
  diverged = 3,      // the run failed numerically (position error beyond 1e6 m, or a non-finite state)
  cases_failed = 4,  // a sweep finished, but some cases failed
};

struct RunOptions {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out_dir;
  bool timeseries{false};
  std::int64_t every{1};
  bool json{false};
  bool quiet{false};
};
void setup_run(CLI::App& app, RunOptions& o);
Exit run_run(const RunOptions& o);

struct ValidateOptions {
  std::string scenario;
  std::vector<std::string> sets;
  bool print_resolved{false};
};
void setup_validate(CLI::App& app, ValidateOptions& o);
Exit run_validate(const ValidateOptions& o);

}  // namespace ftcsim::cli

namespace ftcsim::cli {

struct SweepOptions {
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
  std::optional<std::size_t> print_case;  // print this case's resolved scenario and stop
};
void setup_sweep(CLI::App& app, SweepOptions& o);
Exit run_sweep(const SweepOptions& o);

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
};
void setup_merge(CLI::App& app, MergeOptions& o);
Exit run_merge(const MergeOptions& o);

}  // namespace ftcsim::cli

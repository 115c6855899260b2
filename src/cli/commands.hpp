// Subcommands: each has an options struct, setup_x(CLI::App&) and run_x(const XOptions&).
#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ftcsim::cli {

enum class Exit : int {
  ok = 0,
  failure = 1,       // could not write outputs, internal error
  invalid = 2,       // invalid usage, scenario or sweep
  non_finite = 3,    // the run failed numerically
  cases_failed = 4,  // a sweep finished, but some cases failed
};

struct RunOptions {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out_dir;
  bool timeseries{false};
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

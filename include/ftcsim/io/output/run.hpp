// One scenario from file to results: load, override, validate, run, write. Used by `run` and `sweep`.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/format/scenario_io.hpp"

namespace ftcsim::io {

struct PreparedRun {
  std::string file;
  Scenario scenario;
  Model model;
  std::string resolved_yaml;
  std::string sha256;                 // of resolved_yaml
  std::vector<std::string> warnings;  // located, one line each
};

// Throws InputError with FILE:LINE:COL.
PreparedRun prepare(const Document& doc, const YAML::Node& node, const std::string& key_prefix = "");
// The second half of prepare(): validate a scenario already read from `doc`, resolve it and hash it.
PreparedRun prepare_plan(const Document& doc, Scenario scenario, const std::string& key_prefix = "");
PreparedRun prepare_file(const std::string& path, const std::vector<std::string>& sets);

struct RunOutputs {
  // Write summary.json/.csv and scenario.resolved.yaml here: a directory inside one ftcsim owns (a sweep's case
  // directory), created when absent. A user's --out goes through execute_to_dir.
  std::optional<std::string> out_dir;
  bool timeseries{false};              // also timeseries.csv (needs out_dir)
  std::int64_t timeseries_every{1};    // every Nth sample, and the last
};

// Runs and writes the outputs atomically; nothing is written (and no directory is left) when the run fails
// numerically.
// result: the run's result computed already (a batch), used unless a time series is asked for.
RunReport execute(const PreparedRun& run, const RunOutputs& out, const RunResult* result = nullptr);

// execute() into a user's output directory, claimed as an OutputDir (output_dir.hpp): the files appear
// together or not at all, and none of an earlier run's stays beside them. `adopted` receives the names that
// --force adopted in an unmarked directory.
RunReport execute_to_dir(const PreparedRun& run, const std::string& dir, RunOutputs out, bool force,
                         std::vector<std::string>* adopted = nullptr);

}  // namespace ftcsim::io

// Run outputs: summary JSON/CSV, the stdout table, and the streamed time series.
#pragma once
#include <limits>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/io/output/json_text.hpp"

namespace ftcsim::io {

// The status of a run or sweep case, one word in summary.json, runs.csv and runs.jsonl. `invalid` is a sweep
// case that could not be read or planned; a run that cannot be read never starts.
enum class CaseStatus { ok, invalid, diverged };
inline constexpr const char* to_string(CaseStatus s) {
  return s == CaseStatus::ok ? "ok" : s == CaseStatus::invalid ? "invalid" : "diverged";
}
inline CaseStatus status_of(const RunResult& r) { return r.status == RunStatus::ok ? CaseStatus::ok : CaseStatus::diverged; }

// Why a run stopped early, the same words for run and sweep: "the run diverged (...) at step K (t = T s)".
inline std::string diverged_message(const RunResult& r) {
  static_assert(limits::kDivergedError_m == 1e6, "the message below names the bound");
  return fmt::format("the run diverged (position error beyond 1e6 m, or a non-finite state) at step {} (t = {} s)",
                     r.fail_step, format_number(r.fail_time_s));
}

struct RunReport {
  std::string scenario_name;
  std::string scenario_file;
  std::string scenario_sha256;  // of the resolved scenario text
  const Scenario* scenario{nullptr};
  const Model* model{nullptr};
  RunResult result;
};

// Ordered (column, value) pairs of the metrics, with units in the names; shared by summary.csv and sweeps.
std::vector<std::pair<std::string, std::string>> metric_columns(const RunReport& r);
// The values alone, in the same order (a sweep's rows).
std::vector<std::string> metric_values(const RunReport& r);
// The same values, each after a ',', appended to a runs.csv row without a string per value.
void append_metric_values(const RunReport& r, std::string& row);
const std::vector<std::string>& metric_column_names();
// The dynamic plant's columns (docs/dynamics.md, "Outputs"): in summary.csv of a dynamic run and in runs.csv
// of a sweep where some case has the dynamic plant, after the metrics; plant_values is empty strings for a
// kinematic run.
const std::vector<std::string>& plant_column_names();
std::vector<std::string> plant_values(const RunReport& r);
void append_plant_values(const RunReport& r, std::string& row);  // as append_metric_values
// The run's figures (metrics, wheels, twist shortfall, allocation counters) as JSON members; shared by
// summary.json and the sweep's runs.jsonl rows, so that the two never disagree.
nlohmann::ordered_json run_figures_json(const RunReport& r);
// The same members written into an open object of W: JsonText (a runs.jsonl line) or JsonBuilder.
template <class W>
void write_run_figures(W& w, const RunReport& r);
// Every key write_run_figures can write, as a tree (null leaves; a list holds its element's tree): a runs.jsonl
// row holds these, its columns and nothing else.
const nlohmann::ordered_json& run_figure_schema();
// Its top-level keys.
const std::vector<std::string>& run_figure_keys();
// The dotted path of the first key in the figure `key` = value that the schema lacks ("" if none; "#" for a
// list element); `key` itself when it is not a figure.
std::string unknown_run_figure_key(const std::string& key, const nlohmann::ordered_json& value);

std::string summary_json(const RunReport& r);  // pretty, newline-terminated
// The model's warnings, one line each ("KEY: what"), as summary.json and a sweep's warnings column hold them.
std::vector<std::string> warning_lines(const Model& model);
std::string summary_csv(const RunReport& r);   // header + one row
std::string summary_table(const RunReport& r);  // aligned text for a terminal

// RFC 4180 field quoting.
std::string csv_field(const std::string& s);
void append_csv_field(std::string& out, std::string_view s);  // the same, appended to out

// The time series' columns, as timeseries.csv and the Python module's run(timeseries=True) hold them. They depend
// on the model: sensors add the measured pose and wheel speeds, health estimated adds lambda_hat and the CUSUM
// statistics, the dynamic plant its state, slips and torques.
class TimeseriesColumns {
 public:
  static constexpr std::size_t kMaxColumns = 38 + 7 + 8 + 15 + 4;  // base, sensors, fdi, dynamic plant, currents
  explicit TimeseriesColumns(const Model& model);
  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return names_.size(); }
  // Writes the sample's values, in names() order, to out[0 .. size()).
  void row(const Sample& s, double* out) const;

 private:
  std::vector<std::string> names_;
  bool sensors_{false}, fdi_{false}, dynamic_{false}, current_{false};
  const Model* model_{nullptr};
  std::int64_t last_k_{0};
};

// Streams every sample to a CSV file without holding the series in memory.
class TimeseriesWriter {
 public:
  static constexpr bool kWantsSamples = true;
  // every: write samples k = 0, every, 2 every, ... and always the last one (k = N).
  TimeseriesWriter(std::FILE* f, const Model& model, std::int64_t every = 1);
  ~TimeseriesWriter();
  void sample(const Sample& s);
  void flush();  // throws OutputError on a write error

 private:
  std::FILE* f_;
  TimeseriesColumns columns_;
  std::int64_t every_{1}, last_k_{0};
  fmt::memory_buffer buf_;
  bool failed_{false};
};

}  // namespace ftcsim::io

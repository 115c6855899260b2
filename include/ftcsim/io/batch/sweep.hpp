// Running sweeps: planning, running, writing, groups and merging of the cases of a sweep file
// (format/sweep_file.hpp). Format: docs/sweep-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftcsim/core/batch.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/format/sweep_file.hpp"
#include "ftcsim/io/output/run.hpp"

namespace ftcsim::io {

// Reads and checks the sweep file, sizes the grid and reads every axis value once (the planner), on up to `jobs`
// threads; the result and any error are the same for any jobs. Throws InputError.
Sweep load_sweep(const std::string& path, const std::vector<std::string>& sets, unsigned jobs = 1);
Sweep load_sweep(const Document& doc, const std::string& path, const std::vector<std::string>& sets, unsigned jobs = 1);

struct CaseOutcome {
  std::size_t index{0};
  CaseStatus status{CaseStatus::ok};
  std::string error;   // one line, empty when ok
  std::size_t warnings{0};  // the case's warnings (its warnings column)
  std::string csv_row;
  std::string json_row;  // one compact JSON object
};

struct SweepOptions {
  Shard shard;
  unsigned jobs{1};
  std::optional<std::string> per_run_dir;  // write each case's outputs into DIR/cases/NNNNNN
  bool timeseries{false};
  // Cases that batchable() accepts and that share a trajectory and step are stepped together, up to kBatchCases
  // at a time per worker (core/batch.hpp); off: one case at a time. Either way every row is the same, unless
  // batch_options asks for the polynomial sin and cos (then within 1e-12; sweep_inputs records it).
  bool batch{true};
  BatchOptions batch_options{BatchIsa::automatic, BatchSinCos::libm};
  std::function<void(std::size_t done, std::size_t total)> progress;  // called from worker threads
};

// Prepares and runs the shard's cases from its `first` (0-based within the shard) on `jobs` threads, and hands
// each outcome to `sink` in case order, one at a time. A case that cannot be read or planned (its values clash
// only in combination) is an `invalid` row, never an abort; an exception of the sink or of a case's output
// stops the sweep and is rethrown.
void run_cases(const Sweep& sweep, const SweepOptions& opt, std::size_t first,
               const std::function<void(CaseOutcome&&)>& sink);
// The same, collected (tests, small sweeps).
std::vector<CaseOutcome> run_sweep(const Sweep& sweep, const SweepOptions& opt);

// The columns of runs.csv, and the header line.
std::vector<std::string> runs_columns(const Sweep& sweep);
std::string runs_csv_header(const Sweep& sweep);
std::string runs_csv(const Sweep& sweep, const std::vector<CaseOutcome>& outcomes);
// What makes a shard's output what it is: ftcsim build, sweep and base files and hashes, the files the cases
// read and their hashes, --set, shard, columns, and the outputs asked for (--per-run, --timeseries). sweep.json
// is this plus `failed`; --resume and merge compare it (sweep_identity).
// polynomial_sincos: the rows came from the batch's polynomial sin and cos (recorded as "batch").
nlohmann::ordered_json sweep_inputs(const Sweep& sweep, Shard shard, bool per_run = false, bool timeseries = false,
                                    bool polynomial_sincos = false);
// What two manifests must share to be one sweep: sweep_inputs without the spellings of the file names (their
// hashes cover the contents: ./s.yaml and s.yaml are one sweep); `for_merge` also drops what differs between
// the shards of one sweep (the shard's index and cases, the outputs, `failed`).
nlohmann::ordered_json sweep_identity(nlohmann::ordered_json manifest, bool for_merge);
// A JSON value as its runs.csv field (arrays joined by ';', null empty, strings quoted as needed).
std::string csv_value(const nlohmann::ordered_json& v);

// groups.csv from the runs.csv file at `runs_csv`, when the sweep varies simulation.seed (else false, nothing
// written): one row per group of cases that differ only in the seed, with mean, sd, min, p5, p50, p95 and max
// of every metric over its ok runs. Handed to `out` a line at a time; memory is 4 bytes a row plus the values
// of the groups in hand (at most `budget_bytes` of them, re-reading the file per block of groups; one group
// at least).
inline constexpr std::size_t kGroupStatsBudgetBytes = std::size_t{32} << 20;
bool write_groups_csv(const std::string& runs_csv, const std::function<void(std::string_view)>& out,
                      std::size_t budget_bytes = kGroupStatsBudgetBytes);

// Case i of the grid, read and planned as the sweep runs it; InputError with its message when it is invalid.
PreparedRun prepare_sweep_case(const Sweep& sweep, std::size_t index);

namespace detail {
struct CaseMemo;  // src/io/batch/sweep_internal.hpp
}
// Cases prepared one after another as a sweep worker prepares them: each copies what the one before shares with
// it (the model, when only the seed differs; the phases made for the same inputs). The same PreparedRun as
// prepare_sweep_case, bit for bit. One per thread.
class SweepCasePreparer {
 public:
  explicit SweepCasePreparer(const Sweep& sweep);
  ~SweepCasePreparer();
  SweepCasePreparer(const SweepCasePreparer&) = delete;
  SweepCasePreparer& operator=(const SweepCasePreparer&) = delete;
  PreparedRun prepare(std::size_t index);

 private:
  const Sweep& sweep_;
  std::unique_ptr<detail::CaseMemo> memo_;
};

// The case list of a shard without running it (CSV: case, the varied parameters, status).
std::string dry_run_listing(const Sweep& sweep, Shard shard);

struct SweepTotals {
  std::size_t cases{0}, failed{0}, resumed{0};  // resumed: cases kept from an interrupted run
  std::size_t warned{0};                        // cases with a warning (of those run now, and kept)
  std::vector<std::string> adopted;             // names --force adopted in an unmarked directory
};
// Runs the shard into out_dir, claimed as an OutputDir (output_dir.hpp: its marker and lock): streams
// runs.csv and runs.jsonl into out_dir/.sweep-partial/, then switches the new set (runs.csv, runs.jsonl,
// groups.csv, cases/, sweep.json last) for the previous one, all or nothing. `resume` continues an interrupted
// run of the same inputs. Throws InputError (exit 2) for a directory ftcsim does not own, a held lock or a
// resume that does not match, OutputError for I/O.
SweepTotals run_sweep_to_dir(const Sweep& sweep, const SweepOptions& opt, const std::string& out_dir, bool resume,
                             bool force = false);

// Joins shard directories into exactly the files an unsharded run writes, after checking every input
// (docs/sweep-format.md), and publishes them into out_dir as run_sweep_to_dir does. Throws InputError with a
// one-line reason for any doubt.
SweepTotals merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir, bool force = false);

}  // namespace ftcsim::io

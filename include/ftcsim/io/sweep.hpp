// Sweeps: a base scenario and a grid of key paths to value lists; the cases are the Cartesian product.
// Format: docs/sweep-format.md.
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

#include "ftcsim/io/outputs.hpp"
#include "ftcsim/io/run.hpp"

namespace ftcsim::io {

namespace detail {
struct CasePlanner;  // the base and axis values, read once (src/io/sweep_planner.cpp)
}

// The named double-fault sets, in the order of the paper's Tables 3-4. Names are the paper's row labels,
// which name the pair of wheels that stays *active*; the other two fail.
struct NamedPair {
  const char* name;
  int active[2];  // 0-based wheel indices
};
inline constexpr NamedPair kNamedPairs[6] = {
    {"front", {0, 3}}, {"rear", {1, 2}}, {"left", {0, 1}},
    {"right", {2, 3}}, {"primary_diagonal", {0, 2}}, {"secondary_diagonal", {1, 3}},
};
// Failed-wheel sets (0-based) of a named fault set: none (1 empty set), single (4), double (6), all (11).
std::optional<std::vector<std::vector<int>>> named_fault_set(const std::string& name);
// Name of the active pair when exactly the complement of `failed` works, else "".
std::string active_pair_name(const std::vector<int>& failed);

struct GridOverride {
  std::string key;       // scenario key path, e.g. "controller.allocation"
  std::string yaml;      // value as YAML text
  std::string location;  // FILE:LINE:COL of the value in the sweep file
  std::string label;     // readable value for the output column
};

struct SweepCase {
  std::size_t index{0};  // 0-based position in grid order
  std::vector<GridOverride> overrides;
  std::vector<std::size_t> value_index;  // the value of each axis (empty: not from the grid)
};

// One grid key: a list of values, or a range of seeds (first, first + 1, ...) that is never stored.
struct GridAxis {
  std::vector<GridOverride> values;
  std::size_t seed_count{0};
  std::uint64_t seed_first{0};
  std::string seed_location;
  std::size_t size() const { return seed_count != 0 ? seed_count : values.size(); }
  GridOverride at(std::size_t i) const;
};

struct Sweep {
  std::string file, sha256;            // the sweep file and the SHA-256 of its bytes
  std::string name;
  std::string base_file, base_sha256;  // base scenario file (empty when inline)
  std::string base_text, base_source;  // text parsed for every case, and its name for messages
  std::string base_prefix;             // "base" when the base is inline in the sweep file
  std::vector<std::string> sets;       // --set on every case's base
  std::vector<std::string> extra_columns;  // grid keys shown as their own columns
  std::vector<GridAxis> axes;           // in file order, the first outermost
  std::size_t case_count{1};
  std::shared_ptr<const detail::CasePlanner> planner;  // set by load_sweep
  // Case i of the grid, computed from its index (mixed radix over the axes, the last fastest).
  SweepCase case_at(std::size_t i) const;
};

// Reads and checks the sweep file and expands the grid. Throws InputError.
Sweep load_sweep(const std::string& path, const std::vector<std::string>& sets);

struct Shard {
  std::size_t index{1};  // 1-based
  std::size_t count{1};
};
// Parses "I/N" with 1 <= I <= N. Throws InputError.
Shard parse_shard(const std::string& text);
std::vector<std::size_t> shard_cases(std::size_t total, Shard s);
// Number of cases in shard s of `total`, and the case number of its n-th (0-based) case.
inline std::size_t shard_size(std::size_t total, Shard s) {
  return total >= s.index ? (total - s.index) / s.count + 1 : 0;
}
inline std::size_t shard_case(Shard s, std::size_t n) { return s.index - 1 + n * s.count; }

struct CaseOutcome {
  std::size_t index{0};
  CaseStatus status{CaseStatus::ok};
  std::string error;   // one line, empty when ok
  std::string csv_row;
  std::string json_row;  // one compact JSON object
};

struct SweepOptions {
  Shard shard;
  unsigned jobs{1};
  std::optional<std::string> per_run_dir;  // write each case's outputs into DIR/cases/NNNNNN
  bool timeseries{false};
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
// What makes a shard's output what it is: ftcsim build, sweep and base files and hashes, --set, shard, columns.
// sweep.json is this plus `failed`; --resume and merge compare it.
nlohmann::ordered_json sweep_inputs(const Sweep& sweep, Shard shard);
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

// The case list of a shard without running it (CSV: case, the varied parameters, status).
std::string dry_run_listing(const Sweep& sweep, Shard shard);

struct SweepTotals {
  std::size_t cases{0}, failed{0}, resumed{0};  // resumed: cases kept from an interrupted run
};
// Runs the shard into out_dir: claims the directory (flock), streams runs.csv and runs.jsonl into
// out_dir/.sweep-partial/, then moves them (and groups.csv, cases/) into place and writes sweep.json last,
// which marks the directory complete. `resume` continues an interrupted run of the same inputs.
// Throws InputError (exit 2) for a held lock or a resume that does not match, OutputError for I/O.
SweepTotals run_sweep_to_dir(const Sweep& sweep, const SweepOptions& opt, const std::string& out_dir, bool resume);

// Joins shard directories into exactly the files an unsharded run writes, after checking every input
// (docs/sweep-format.md). Throws InputError with a one-line reason for any doubt.
SweepTotals merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace ftcsim::io

// What the files of the sweep layer share (src/io/sweep_*.cpp); not part of the public API.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/io/format/text.hpp"
#include "ftcsim/io/output/run.hpp"
#include "ftcsim/io/batch/sweep.hpp"

namespace ftcsim::io::detail {

// Columns every sweep has, before the grid's own columns (sweep_case.cpp).
extern const std::vector<std::string> kDescriptorColumns;

struct Prepared {
  std::optional<PreparedRun> run;
  std::optional<Scenario> scenario;  // read even when the plan is invalid, for the descriptor columns
  std::string error;
};

// Reads and plans one case by parsing the base text and applying the case's values as YAML: the reference
// path, and the one that gives located messages. `strict` (the up-front check of every axis value): an
// unreadable case throws. Otherwise it is an invalid row: its values clash only in this combination.
Prepared prepare_case_parsed(const Sweep& sw, const SweepCase& c, bool strict = false);
// The model of a worker's previous case, and its values on the axes other than the seed.
struct CaseMemo {
  std::vector<std::size_t> key;
  std::optional<Model> model;
  std::string resolved_yaml;  // its resolved scenario, which differs from this case's in the seed line only
  PhaseMemo phases;           // the phases of the worker's earlier cases, for make_model
};
// The same result without YAML (sweep_planner.cpp): the base and every axis value were read once by
// plan_sweep; a case that fails is redone by prepare_case_parsed for its message. memo: a case that differs
// from the previous one only in its seed, and draws no fault from it, copies its model (make_model reads the
// seed for nothing else) and its resolved scenario with the seed line replaced, instead of building them; any
// other case's model copies the phases the worker made before for the same inputs (PhaseMemo).
Prepared prepare_case(const Sweep& sw, const SweepCase& c, CaseMemo* memo = nullptr);
// A thread that runs f with SIGINT and SIGTERM blocked, so that the handler runs on the thread that started it
// (docs/robustness.md): the sweep's workers, and the threads that read axis values.
std::thread worker_thread(std::function<void()> f);
// Reads the base and every axis value (strictly: a bad value throws InputError) and stores them in sw.planner,
// on up to `jobs` threads.
void plan_sweep(Sweep& sw, unsigned jobs = 1);
// Combinations of values read and kept per scenario section when several axes change it (bounded memory).
inline constexpr std::size_t kMaxSectionMemo = 65536;
// The case's runs.csv row and runs.jsonl line.
CaseOutcome outcome_of(const Sweep& sw, const SweepCase& c, const Prepared& p, const RunReport* rep);

// The output directory (sweep_dir.cpp; its ownership: output_dir.hpp).
inline constexpr const char* kPartialDir = ".sweep-partial";
// Deepest nesting accepted in sweep.json and runs.jsonl: ftcsim writes 4 levels.
inline constexpr int kMaxJsonDepth = 32;
// The entries of a sweep directory in the order a publish moves them in: sweep.json, which marks the directory
// complete, last.
inline const std::vector<std::string> kSweepPublished{"runs.csv", "runs.jsonl", "groups.csv", "cases", "sweep.json"};
// Temporaries of an atomic write that a killed process left below `dir` (.NAME.tmp.XXXXXX).
void remove_stale_temporaries_below(const std::filesystem::path& dir);
std::string read_all(const std::filesystem::path& p, const char* what);
// Parses JSON after checking its nesting depth (kMaxJsonDepth); InputError naming `where` otherwise.
nlohmann::ordered_json parse_json(const std::string& text, const std::string& where);
// groups.csv from a runs.csv, written atomically; false (nothing written) when it has no seed column.
bool write_groups_file(const std::filesystem::path& runs_csv, const std::filesystem::path& groups_csv);

// A runs.csv row's share of groups.csv: its group's key and, for an ok row, its metric values.
struct GroupSample {
  std::string key;  // the key fields as groups.csv writes them, each followed by ','
  bool ok{false};
  signed char rate[2]{-1, -1};   // false alarms, missed faults: > 0 (1), 0 (0), or no value (-1)
  std::vector<double> x;          // per metric column
  std::vector<unsigned char> has;  // 0 where the field is empty or not a number
};
// groups.csv's columns over a runs.csv header: the key columns, the metric columns, and how a row is read.
class GroupColumns {
 public:
  explicit GroupColumns(const std::vector<std::string>& head);
  bool valid() const { return valid_; }  // false without a seed or a status column: no groups.csv
  std::size_t metric_count() const { return metric_cols_.size(); }
  std::string header_line() const;
  std::string key_of(const std::vector<std::string>& fields) const;
  void sample(const std::vector<std::string>& fields, GroupSample& s) const;

 private:
  std::vector<std::string> head_;
  bool valid_{false};
  std::size_t status_col_{0};
  std::optional<std::size_t> rate_cols_[2];
  std::vector<std::size_t> key_cols_, metric_cols_;
};
// One group's runs and values, and its groups.csv line.
struct GroupStats {
  std::string key;
  std::size_t runs{0}, ok{0}, rate_n[2]{0, 0}, rate_hit[2]{0, 0};
  std::vector<std::vector<double>> x;  // per metric column, over the ok runs
  void add(const GroupSample& s, std::size_t metric_count);
  std::string line(std::size_t group);  // sorts x
  static std::size_t row_bytes(std::size_t metric_count);  // what a row holds, as the budget counts it
};
// Reads runs.csv rows from their text with the file pass's reader, on a worker thread (one per thread).
class RowSampler {
 public:
  explicit RowSampler(const GroupColumns& cols);
  void sample(const std::string& csv_row, GroupSample& s);

 private:
  const GroupColumns& cols_;
  std::istringstream text_;
  CsvReader reader_;
  CsvRecord rec_;
};
// groups.csv built while the rows are written, in case order: a group is complete at `group_rows` rows (the
// seed axis's length; its values are reserved for that many when it opens) and its line is written once the
// groups before it are. It gives up (finish() false, and the caller discards what it wrote and runs the pass
// over the file, write_groups_csv) when more than budget_bytes would be held, or when a complete group's key
// comes again or two keys share a hash. So its bytes are always the pass's.
class StreamedGroups {
 public:
  StreamedGroups(const GroupColumns& cols, std::size_t group_rows, std::size_t budget_bytes,
                 std::function<void(std::string_view)> out);
  void add(const GroupSample& s);
  bool finish();
  bool failed() const { return failed_; }

 private:
  void give_up();
  void flush();
  const GroupColumns& cols_;
  std::size_t group_rows_, budget_, held_{0};
  std::function<void(std::string_view)> out_;
  bool failed_{false};
  std::uint32_t next_id_{0}, written_{0};
  std::unordered_map<std::uint64_t, std::uint32_t> by_hash_;
  std::map<std::uint32_t, GroupStats> open_;
  std::map<std::uint32_t, std::string> pending_;
};
// run_cases with a GroupSample of each row taken on its worker (when `groups` is set), handed to the sink with it;
// workers stop sampling once `sampling` is false (the sink's StreamedGroups gave up). `tick`, when set, is called
// every kRowsFlushInterval while the workers run, on the calling thread and never beside the sink (the writer
// flushes its rows then).
void run_cases_sampled(const Sweep& sw, const SweepOptions& opt, std::size_t first, const GroupColumns* groups,
                       const std::atomic<bool>* sampling,
                       const std::function<void(CaseOutcome&&, const GroupSample*)>& sink,
                       const std::function<void()>& tick = {});
// sweep.json: the inputs plus `failed`.
std::string manifest_text(nlohmann::ordered_json inputs, std::size_t failed);
// The first key path where two manifests differ ("" when equal), for a one-line reason.
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& path = "");

}  // namespace ftcsim::io::detail

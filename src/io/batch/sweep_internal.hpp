// What the files of the sweep layer share (src/io/sweep_*.cpp); not part of the public API.
#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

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
};
// The same result without YAML (sweep_planner.cpp): the base and every axis value were read once by
// plan_sweep; a case that fails is redone by prepare_case_parsed for its message. memo: a case that differs
// from the previous one only in its seed, and draws no fault from it, copies its model (make_model reads the
// seed for nothing else) and its resolved scenario with the seed line replaced, instead of building them.
Prepared prepare_case(const Sweep& sw, const SweepCase& c, CaseMemo* memo = nullptr);
// Reads the base and every axis value (strictly: a bad value throws InputError) and stores them in sw.planner.
void plan_sweep(Sweep& sw);
// Combinations of values read and kept per scenario section when several axes change it (bounded memory).
inline constexpr std::size_t kMaxSectionMemo = 65536;
// The descriptor and grid columns of a case (all null but the grid's when it could not be read).
std::vector<std::pair<std::string, nlohmann::ordered_json>> descriptors(const Sweep& sw, const SweepCase& c,
                                                                        const std::optional<Scenario>& sc);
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
// sweep.json: the inputs plus `failed`.
std::string manifest_text(nlohmann::ordered_json inputs, std::size_t failed);
// The first key path where two manifests differ ("" when equal), for a one-line reason.
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& path = "");

}  // namespace ftcsim::io::detail

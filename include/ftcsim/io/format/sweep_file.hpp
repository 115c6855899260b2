// Sweep files: a base scenario and a grid of key paths to value lists; the cases are the Cartesian product.
// Format: docs/sweep-format.md. Reading only; planning and running them is io/batch.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftcsim/core/scenario.hpp"

namespace ftcsim::io {

class Document;  // format/yaml_tree.hpp

namespace detail {
struct CasePlanner;  // the base and axis values, read once (src/io/batch/sweep_planner.cpp)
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
  // A faults-axis value as read from `yaml` (step_fault), so that reading it needs no YAML; else null.
  std::shared_ptr<const std::vector<FaultSpec>> faults;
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
  bool plant_columns{false};  // the base or an axis value has the dynamic plant: runs.csv has plant_column_names()
  std::vector<std::string> warnings;  // about the sweep as a whole (FILE:LINE:COL: key: text), set by load_sweep
  std::shared_ptr<const detail::CasePlanner> planner;  // set by load_sweep
  // Every file the cases read besides the sweep and base (CSV references), as named, with the SHA-256 of its
  // bytes: set by load_sweep, part of the provenance that --resume and merge check.
  std::map<std::string, std::string> files_read;
  // Case i of the grid, computed from its index (mixed radix over the axes, the last fastest).
  SweepCase case_at(std::size_t i) const;
};

// Reads and checks the sweep file and sizes the grid, without planning its cases (batch/sweep.hpp's
// load_sweep does both). Throws InputError.
Sweep read_sweep(const std::string& path, const std::vector<std::string>& sets);
// The same for a document already read (the Python module's dicts); `path` names it and locates a relative base.
Sweep read_sweep(const Document& doc, const std::string& path, const std::vector<std::string>& sets);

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

}  // namespace ftcsim::io

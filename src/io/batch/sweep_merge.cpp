// Merging shard directories into the files of the unsharded sweep, after checking everything it joins.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/core/constants.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/output/output_dir.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/output/version.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using namespace detail;

namespace {

// A count in a manifest: a non-negative integer, as ftcsim writes it. nlohmann's get<std::size_t> converts a
// float or a negative value by a cast, undefined beyond the range (6.1e111 was found by fuzzing merge).
std::size_t manifest_count(const ordered_json& v, const std::string& file, const char* key) {
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<std::size_t>::max())
    throw InputError(file + ": not a ftcsim sweep manifest: " + key + " is " + v.dump() +
                     ", expected a non-negative integer");
  return v.get<std::size_t>();
}

// runs.csv of a shard, a record at a time; a record without its final newline is an error (a truncated file).
class RunsCsv {
 public:
  explicit RunsCsv(const fs::path& p)
      : path_(p.string()), in_(p, std::ios::binary), reader_(in_, false, limits::kMaxRunsLineBytes) {
    if (!in_) throw InputError(path_ + ": cannot read (expected a sweep output's runs.csv)");
  }
  // False at the end of the file.
  bool next(CsvRecord& r) {
    try {
      if (!reader_.next(r)) return false;
    } catch (const InputError& e) {
      throw InputError("merge: " + path_ + ": " + e.what());
    }
    ++records_;
    if (!r.terminated)
      throw InputError(path_ + ": row " + std::to_string(records_) + " is cut off (no final newline): a truncated file");
    return true;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  CsvReader reader_;
  std::size_t records_{0};
};

// One line of runs.jsonl, read in blocks and bounded (kMaxRunsLineBytes): none at the end of the file, cut when
// the last line has no newline.
enum class Line { none, whole, cut };
Line read_line(std::istream& in, std::string& line, const fs::path& file, std::size_t line_no) {
  line.clear();
  char buf[65536];
  for (;;) {
    in.get(buf, sizeof buf, '\n');
    line.append(buf, static_cast<std::size_t>(in.gcount()));
    if (line.size() > limits::kMaxRunsLineBytes)
      throw InputError("merge: " + file.string() + ": line " + std::to_string(line_no) + " is longer than " +
                       std::to_string(limits::kMaxRunsLineBytes) + " bytes; ftcsim writes a few kB a case");
    if (in.eof()) return line.empty() ? Line::none : Line::cut;
    in.clear();  // get() fails when it reads nothing: an empty line
    const int c = in.peek();
    if (c == '\n') {
      in.get();
      return Line::whole;
    }
    if (c == EOF) return line.empty() ? Line::none : Line::cut;
  }
}

std::string join_columns(const ordered_json& columns) {
  std::string h;
  for (const auto& c : columns) h += (h.empty() ? "" : ",") + csv_field(c.get<std::string>());
  return h;
}

// runs.csv and runs.jsonl say the same of one case: every column that is a plain JSON field, and the
// tracking-error statistics (metrics.STAT.COMPONENT = column STAT_COMPONENT_UNIT).
void check_row_agrees(const ordered_json& j, const CsvRecord& row, const std::vector<std::string>& cols,
                      const std::string& where) {
  auto mismatch = [&](const std::string& col, std::string_view csv, const std::string& json) {
    throw InputError(where + ": runs.csv and runs.jsonl disagree in column " + col + " (csv '" + std::string(csv) + "', jsonl '" +
                     json + "')");
  };
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const auto it = j.find(cols[k]);
    if (it == j.end() || it->is_object()) continue;
    const std::string v = csv_value(*it);
    if (v != row.raw(k)) mismatch(cols[k], row.raw(k), v);
  }
  const auto m = j.find("metrics");
  if (m == j.end() || !m->is_object()) return;
  for (const auto& [stat, comps] : m->items()) {
    if (!comps.is_object()) continue;
    for (const auto& [comp, val] : comps.items())
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (cols[k].rfind(stat + "_" + comp + "_", 0) == 0 && cols[k].find('_', stat.size() + comp.size() + 2) == std::string::npos) {
          const std::string v = csv_value(val);
          if (v != row.raw(k)) mismatch(cols[k], row.raw(k), v);
        }
  }
}

}  // namespace

SweepTotals merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir, bool force) {
  if (dirs.empty()) throw InputError("merge: expected at least one shard directory");
  if (out_dir.empty()) throw InputError("merge: --out: the directory name is empty; expected a directory to write into");
  // Canonical, and without a trailing separator ("out/" is "out").
  const auto canonical = [](const fs::path& p) {
    const fs::path c = fs::weakly_canonical(fs::absolute(p));
    return c.filename().empty() ? c.parent_path() : c;
  };
  const fs::path out = canonical(out_dir);
  struct Part {
    fs::path dir;
    ordered_json manifest;
  };
  std::map<std::size_t, Part> parts;  // by shard index
  ordered_json first, first_manifest;  // the first shard's identity, and its whole manifest
  std::size_t count = 0;
  std::vector<std::string> inputs_in_out;  // shards that are entries of --out (scripts/sweep-parallel.sh's layout)
  for (const auto& d : dirs) {
    const fs::path dir(d);
    const fs::path canon = canonical(dir);
    if (canon.parent_path() == out) inputs_in_out.push_back(canon.filename().string());
    const auto [a, b] = std::mismatch(canon.begin(), canon.end(), out.begin(), out.end());
    if (a == canon.end())
      throw InputError("merge: --out " + out_dir + " is " + (b == out.end() ? "the input " : "inside the input ") + d +
                       "; write the merge elsewhere");
    if (!fs::exists(dir / "sweep.json"))
      throw InputError("merge: " + d + " is not a complete sweep output (no sweep.json: the sweep did not finish, or "
                       "this is not a sweep directory)");
    ordered_json m = parse_json(read_all(dir / "sweep.json", "a sweep output's manifest"), (dir / "sweep.json").string());
    std::size_t idx = 0, cnt = 0;
    try {
      const std::string file = (dir / "sweep.json").string();
      idx = manifest_count(m.at("shard").at("index"), file, "shard.index");
      cnt = manifest_count(m.at("shard").at("count"), file, "shard.count");
      manifest_count(m.at("failed"), file, "failed");
      m.at("columns").get<std::vector<std::string>>();
      manifest_count(m.at("sweep").at("cases_total"), file, "sweep.cases_total");
      manifest_count(m.at("shard").at("cases"), file, "shard.cases");
    } catch (const nlohmann::json::exception& e) {
      throw InputError((dir / "sweep.json").string() + ": not a ftcsim sweep manifest: " + e.what());
    }
    ordered_json identity = sweep_identity(m, true);
    if (first.is_null()) {
      first = identity;
      first_manifest = m;
      count = cnt;
    } else if (const std::string diff = first_difference(first, identity); !diff.empty()) {
      throw InputError("merge: " + d + " does not belong with " + dirs[0] + ": their sweep.json differ in " + diff);
    }
    if (idx < 1 || idx > cnt) throw InputError((dir / "sweep.json").string() + ": shard index " + std::to_string(idx) + " is not in 1.." + std::to_string(cnt));
    if (parts.count(idx)) throw InputError("merge: shard " + std::to_string(idx) + " is given twice (" + parts[idx].dir.string() + " and " + d + ")");
    parts[idx] = {dir, std::move(m)};
  }
  if (parts.size() != count)
    throw InputError("merge: got " + std::to_string(parts.size()) + " of " + std::to_string(count) + " shards; every shard 1.." +
                     std::to_string(count) + " is needed");
  if (first["ftcsim"]["commit"] != git_commit() || first["ftcsim"]["version"] != version())
    throw InputError("merge: the shards were written by ftcsim " + first["ftcsim"].dump() + ", this is " + version() + " (" +
                     git_commit() + ")");
  const std::size_t total = first["sweep"]["cases_total"].get<std::size_t>();
  const std::vector<std::string> cols = first["columns"].get<std::vector<std::string>>();
  const std::string header = join_columns(first["columns"]) + "\n";
  const bool seeded = std::find(cols.begin(), cols.end(), "simulation.seed") != cols.end();

  // Shard s holds cases s-1, s-1+N, ...: the merge reads the shards round-robin, one row of each at a time.
  struct Reader {
    std::unique_ptr<RunsCsv> csv;
    std::ifstream jsonl;
    std::size_t rows{0}, failed{0};
  };
  std::vector<Reader> readers(count);
  for (std::size_t s = 0; s < count; ++s) {
    const Part& p = parts[s + 1];
    Reader& r = readers[s];
    r.csv = std::make_unique<RunsCsv>(p.dir / "runs.csv");
    r.jsonl.open(p.dir / "runs.jsonl", std::ios::binary);
    if (!r.jsonl) throw InputError((p.dir / "runs.jsonl").string() + ": cannot read (expected a sweep output's runs.jsonl)");
    CsvRecord head;
    if (!r.csv->next(head) || head.text + "\n" != header)
      throw InputError(r.csv->path() + ": its header is not the columns of its sweep.json");
  }
  OutputDir od("--out", out_dir, OutputKind::sweep, force, inputs_in_out);
  const fs::path part = od.staging(true);
  AtomicFile csv_out((part / "runs.csv").string()), jsonl_out((part / "runs.jsonl").string());
  csv_out.write(header);
  std::size_t failed = 0, warned = 0;
  const std::set<std::string> columns(cols.begin(), cols.end());
  std::string jline;
  CsvRecord row;
  for (std::size_t i = 0; i < total; ++i) {
    const std::size_t s = i % count;
    Reader& r = readers[s];
    const std::string where = parts[s + 1].dir.string() + " (case " + std::to_string(i) + ")";
    if (!r.csv->next(row))
      throw InputError("merge: " + r.csv->path() + " ends after " + std::to_string(r.rows) + " rows; case " +
                       std::to_string(i) + " is missing");
    if (row.value.size() != cols.size())
      throw InputError("merge: " + r.csv->path() + ": case " + std::to_string(i) + " has " + std::to_string(row.value.size()) +
                       " fields, expected " + std::to_string(cols.size()));
    if (row.value[0] != std::to_string(i))
      throw InputError("merge: " + r.csv->path() + ": row " + std::to_string(r.rows + 1) + " is case " + row.value[0] +
                       ", expected case " + std::to_string(i) + " (each case once, in order)");
    if (read_line(r.jsonl, jline, parts[s + 1].dir / "runs.jsonl", r.rows + 1) != Line::whole)
      throw InputError("merge: " + (parts[s + 1].dir / "runs.jsonl").string() + " ends before case " + std::to_string(i) +
                       " (or its last line is cut off)");
    const ordered_json j = parse_json(jline, (parts[s + 1].dir / "runs.jsonl").string());
    if (!j.is_object() || !j.contains("case") || j["case"] != i)
      throw InputError("merge: " + (parts[s + 1].dir / "runs.jsonl").string() + ": line " + std::to_string(r.rows + 1) +
                       " is not case " + std::to_string(i));
    for (const auto& [key, value] : j.items()) {  // the line is copied as it is: nothing foreign may ride along
      // A column holds a value or a list of values; a figure holds what run_figure_schema() says, at every depth.
      std::string unknown;
      if (!columns.count(key))
        unknown = unknown_run_figure_key(key, value);
      else if (value.is_object() || (value.is_array() && std::any_of(value.begin(), value.end(), [](const ordered_json& v) {
                                        return v.is_object() || v.is_array();
                                      })))
        unknown = key + (value.is_object() ? "." + (value.empty() ? std::string("{}") : value.begin().key()) : ".#");
      if (!unknown.empty())
        throw InputError("merge: " + (parts[s + 1].dir / "runs.jsonl").string() + ": line " + std::to_string(r.rows + 1) +
                         " has the key " + ordered_json(unknown).dump() + ", which ftcsim does not write");
    }
    check_row_agrees(j, row, cols, where);
    const bool bad = j.value("status", "") != to_string(CaseStatus::ok);
    failed += bad;
    r.failed += bad;
    warned += j.contains("warnings") && j["warnings"].is_array() && !j["warnings"].empty();
    ++r.rows;
    csv_out.write(row.text + "\n");
    jsonl_out.write(jline + "\n");
  }
  for (std::size_t s = 0; s < count; ++s) {
    Reader& r = readers[s];
    const Part& p = parts[s + 1];
    if (r.csv->next(row)) throw InputError("merge: " + r.csv->path() + " holds more rows than its shard's cases");
    if (read_line(r.jsonl, jline, p.dir / "runs.jsonl", r.rows + 1) != Line::none) throw InputError("merge: " + (p.dir / "runs.jsonl").string() + " holds more lines than its shard's cases");
    if (r.rows != p.manifest["shard"]["cases"].get<std::size_t>() || r.failed != p.manifest["failed"].get<std::size_t>())
      throw InputError("merge: " + (p.dir / "sweep.json").string() + " says " + p.manifest["shard"]["cases"].dump() +
                       " cases, " + p.manifest["failed"].dump() + " failed; its files hold " + std::to_string(r.rows) +
                       ", " + std::to_string(r.failed));
  }
  ordered_json manifest = first_manifest;
  manifest["outputs"] = {{"per_run", false}, {"timeseries", false}};  // a merge writes no case directories
  manifest["shard"] = {{"index", 1}, {"count", 1}, {"cases", total}};
  ordered_json ordered;  // the key order of an unsharded run's sweep.json
  for (const char* k : {"ftcsim", "sweep", "shard", "outputs", "columns"}) ordered[k] = manifest[k];
  csv_out.commit();
  jsonl_out.commit();
  if (seeded) write_groups_file(part / "runs.csv", part / "groups.csv");
  AtomicFile m((part / "sweep.json").string());
  m.write(manifest_text(ordered, failed));
  m.commit();
  SweepTotals t;
  t.cases = total;
  t.failed = failed;
  t.warned = warned;
  t.adopted = od.adopted();
  od.publish(kSweepPublished);
  return t;
}

}  // namespace ftcsim::io

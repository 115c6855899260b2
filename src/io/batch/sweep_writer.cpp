// Running a sweep into its output directory: rows streamed into .sweep-partial/, --resume, and the new set
// published with sweep.json last. Format: docs/sweep-format.md.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/output_dir.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/output/version.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using namespace detail;

namespace {

struct Appender {
  std::vector<char> buffer;  // outlives f: the destructor closes f first
  std::FILE* f{nullptr};
  std::string path;
  Appender(const fs::path& p, const char* mode) : buffer(limits::kRowsBufferBytes), path(p.string()) {
    f = std::fopen(path.c_str(), mode);
    if (!f) throw OutputError("cannot open " + path + ": " + errno_text());
    // stdio's own block (4 kB) made a write call every row or two. glibc takes a size only with a buffer.
    std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  }
  Appender(const Appender&) = delete;
  Appender& operator=(const Appender&) = delete;
  ~Appender() {
    if (f) std::fclose(f);
  }
  void write(std::string_view s) {
    if (std::fwrite(s.data(), 1, s.size(), f) != s.size()) throw OutputError("cannot write " + path + ": " + errno_text());
  }
  void flush() {
    if (std::fflush(f) != 0) throw OutputError("cannot write " + path + ": " + errno_text());
  }
  void close() {
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    const int rc = std::fclose(f);
    f = nullptr;
    if (!ok || rc != 0) throw OutputError("cannot write " + path + ": " + errno_text());
  }
};

// How much of an interrupted run's partial files is whole: the rows both files hold completely, checked
// against the case numbers they must have. Truncates both to that and counts them.
struct Recovered {
  std::size_t rows{0}, failed{0}, warned{0};
};
Recovered recover(const fs::path& part, const Sweep& sw, Shard shard, const std::string& header) {
  const fs::path csv_path = part / "runs.csv", jsonl_path = part / "runs.jsonl";
  std::ifstream jin(jsonl_path, std::ios::binary);
  std::vector<std::uintmax_t> json_end;  // byte offset after each complete line
  std::vector<bool> json_failed, json_warned;
  std::string line;
  std::uintmax_t off = 0;
  for (char c; jin.get(c);) {
    ++off;
    if (c != '\n') {
      line += c;
      continue;
    }
    ordered_json j;
    try {
      j = ordered_json::parse(line);
    } catch (const std::exception&) {
      break;
    }
    const std::size_t n = json_end.size();
    if (!j.is_object() || j.value("case", static_cast<std::size_t>(-1)) != shard_case(shard, n)) break;
    json_end.push_back(off);
    json_failed.push_back(j.value("status", "") != to_string(CaseStatus::ok));
    json_warned.push_back(j.contains("warnings") && j["warnings"].is_array() && !j["warnings"].empty());
    line.clear();
  }
  // The CSV: its header, then records; a record ends at a newline outside quotes.
  if (!fs::exists(csv_path))
    throw InputError("--resume: " + csv_path.string() +
                     " is missing: the interrupted run had begun moving its files into place; start the sweep "
                     "again without --resume");
  std::ifstream cin(csv_path, std::ios::binary);
  std::vector<std::uintmax_t> csv_end;
  std::string rec;
  bool quoted = false, have_header = false;
  std::uintmax_t header_end = 0;
  off = 0;
  for (char c; cin.get(c);) {
    ++off;
    if (c == '"') quoted = !quoted;
    if (c != '\n' || quoted) {
      rec += c;
      continue;
    }
    if (!have_header) {
      if (rec + "\n" != header) throw InputError("--resume: " + csv_path.string() + ": its header is not this sweep's");
      have_header = true;
      header_end = off;
    } else {
      const std::size_t n = csv_end.size();
      if (rec.substr(0, rec.find(',')) != std::to_string(shard_case(shard, n))) break;
      csv_end.push_back(off);
    }
    rec.clear();
  }
  if (!have_header) throw InputError("--resume: " + csv_path.string() + ": no header; start the sweep again without --resume");
  const std::size_t k = std::min({json_end.size(), csv_end.size(), shard_size(sw.case_count, shard)});
  std::error_code ec;
  fs::resize_file(csv_path, k ? csv_end[k - 1] : header_end, ec);
  if (!ec) fs::resize_file(jsonl_path, k ? json_end[k - 1] : 0, ec);
  if (ec) throw OutputError("--resume: cannot truncate the partial files in " + part.string() + ": " + ec.message());
  Recovered r;
  r.rows = k;
  for (std::size_t i = 0; i < k; ++i) {
    r.failed += json_failed[i];
    r.warned += json_warned[i];
  }
  return r;
}

// The number of seeds the grid gives each combination of the other axes (0 without a seed axis).
std::size_t seed_axis_length(const Sweep& sw) {
  for (const GridAxis& a : sw.axes)
    if (a.size() > 0 && a.at(0).key == "simulation.seed") return a.size();
  return 0;
}

// The fields of a CSV line, as the file pass reads them.
std::vector<std::string> csv_header_fields(const std::string& line) {
  std::istringstream in(line);
  CsvReader r(in);
  CsvRecord rec;
  r.next(rec);
  return rec.value;
}

}  // namespace

SweepTotals run_sweep_to_dir(const Sweep& sw, const SweepOptions& opt_in, const std::string& out_dir, bool resume,
                             bool force) {
  OutputDir od("--out", out_dir, OutputKind::sweep, force);
  const fs::path dir(out_dir), part = dir / kPartialDir;
  const ordered_json inputs = sweep_inputs(sw, opt_in.shard, opt_in.per_run_dir.has_value(), opt_in.timeseries,
                                           opt_in.batch && opt_in.batch_options.sincos == BatchSinCos::polynomial);
  const std::string inputs_text = inputs.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const std::string header = runs_csv_header(sw);
  SweepTotals t;
  t.cases = shard_size(sw.case_count, opt_in.shard);
  if (resume) {
    if (fs::exists(part)) od.keep_staging();  // a --resume that is refused leaves the interrupted run as it was
    if (!fs::exists(part / "inputs.json"))
      throw InputError("--resume: " + dir.string() + " holds no interrupted sweep (no " + kPartialDir +
                       "/inputs.json); run without --resume");
    const ordered_json before = parse_json(read_all(part / "inputs.json", "an interrupted sweep's inputs"),
                                           (part / "inputs.json").string());
    const std::string d = first_difference(sweep_identity(before, false), sweep_identity(inputs, false));
    if (!d.empty())
      throw InputError("--resume: " + dir.string() + " was started with other inputs (they differ in " + d +
                       "); run without --resume to start again");
    const Recovered r = recover(part, sw, opt_in.shard, header);
    t.resumed = r.rows;
    t.failed = r.failed;
    t.warned = r.warned;
    remove_stale_temporaries_below(part);  // per-run files a killed process was writing
  } else {
    od.staging(true);  // a dead run's partial files go
    Appender in(part / "inputs.json", "wb");
    in.write(inputs_text);
    in.close();
    Appender c(part / "runs.csv", "wb");
    c.write(header);
    c.close();
    Appender j(part / "runs.jsonl", "wb");
    j.close();
  }
  od.keep_staging();  // from here an interrupted run can be resumed
  t.adopted = od.adopted();
  SweepOptions opt = opt_in;
  if (opt.per_run_dir) opt.per_run_dir = part.string();
  Appender csv(part / "runs.csv", "ab"), jsonl(part / "runs.jsonl", "ab");
  // Monte Carlo statistics only over the whole grid: a shard's groups would be partial (merge writes them).
  const auto& extra = sw.extra_columns;
  const bool seeded = opt.shard.count == 1 && std::find(extra.begin(), extra.end(), "simulation.seed") != extra.end();
  // groups.csv as the rows are written, when each group's rows come together (the seed axis inside the others);
  // else, or after a resume, the pass over runs.csv.
  std::optional<GroupColumns> group_cols;
  std::optional<AtomicFile> groups_file;
  std::optional<StreamedGroups> streamed;
  const std::size_t group_rows = seed_axis_length(sw);
  if (seeded && t.resumed == 0 && group_rows > 0) {
    group_cols.emplace(csv_header_fields(header));
    if (group_cols->valid()) {
      groups_file.emplace((part / "groups.csv").string());
      streamed.emplace(*group_cols, group_rows, kGroupStatsBudgetBytes,
                       [&](std::string_view s) { groups_file->write(s); });
    }
  }
  std::atomic<bool> sampling{true};
  run_cases_sampled(sw, opt, t.resumed, streamed ? &*group_cols : nullptr, &sampling,
                    [&](CaseOutcome&& o, const GroupSample* s) {
                      csv.write(o.csv_row);
                      csv.write("\n");
                      jsonl.write(o.json_row);
                      jsonl.write("\n");
                      t.failed += o.status != CaseStatus::ok;
                      t.warned += o.warnings > 0;
                      if (s && !streamed->failed()) {
                        streamed->add(*s);
                        if (streamed->failed()) sampling = false;
                      }
                    },
                    // A signal ends the process without a flush: this bounds what it loses to a second's rows.
                    [&] {
                      csv.flush();
                      jsonl.flush();
                    });
  csv.close();
  jsonl.close();
  if (streamed && streamed->finish()) {
    groups_file->commit();
  } else {
    groups_file.reset();  // removes what it wrote
    if (seeded) write_groups_file(part / "runs.csv", part / "groups.csv");
  }
  AtomicFile m((part / "sweep.json").string());
  m.write(manifest_text(inputs, t.failed));
  m.commit();
  od.publish(kSweepPublished);
  return t;
}

}  // namespace ftcsim::io

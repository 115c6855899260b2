// A sweep's output directory: the lock, the streamed and resumable partial files, the manifest written last,
// and the merge of shard directories that checks everything it joins. Format: docs/sweep-format.md.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/atomic_file.hpp"
#include "ftcsim/io/error.hpp"
#include "ftcsim/io/outputs.hpp"
#include "ftcsim/io/sweep.hpp"
#include "ftcsim/io/version.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kPartialDir = ".sweep-partial";
// Deepest nesting accepted in sweep.json and runs.jsonl: ftcsim writes 4 levels.
constexpr int kMaxJsonDepth = 32;

std::string errno_text() { return std::strerror(errno); }

// An exclusive flock on the directory itself, held for the run: a second writer gets a clear error.
class DirLock {
 public:
  explicit DirLock(const fs::path& dir) {
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) throw OutputError("--out " + dir.string() + ": cannot open the directory: " + errno_text());
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError("--out " + dir.string() +
                       ": another ftcsim sweep or merge is writing into this directory (its lock is held); wait for it "
                       "or choose another --out");
    }
  }
  ~DirLock() { ::close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_{-1};
};

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw OutputError("--out " + dir.string() + ": cannot create the directory");
}

// Temporaries of an atomic write that a killed process left behind (.NAME.tmp.XXXXXX); the lock says no
// ftcsim sweep is writing here now.
bool is_temporary(const fs::directory_entry& e) {
  const std::string n = e.path().filename().string();
  return n.size() > 1 && n[0] == '.' && n.find(".tmp.") != std::string::npos && e.is_regular_file();
}
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (is_temporary(e)) fs::remove(e.path(), ec);
}
void remove_stale_temporaries_below(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (is_temporary(*it)) stale.push_back(it->path());
  for (const auto& p : stale) fs::remove(p, ec);
}

std::string read_all(const fs::path& p, const char* what) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string() + ": cannot read (" + what + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Nesting depth of a JSON text, counted before parsing so that a hostile file cannot exhaust the stack.
int json_depth(const std::string& t) {
  int depth = 0, worst = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      worst = std::max(worst, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return worst;
}

ordered_json parse_json(const std::string& text, const std::string& where) {
  if (json_depth(text) > kMaxJsonDepth)
    throw InputError(where + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  try {
    return ordered_json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(where + ": not valid JSON: " + e.what());
  }
}

// One RFC 4180 record per call, from a stream: the raw text of each field (quotes kept) and its value.
class CsvReader {
 public:
  explicit CsvReader(const fs::path& p) : path_(p.string()), in_(p, std::ios::binary) {
    if (!in_) throw InputError(path_ + ": cannot read (expected a sweep output's runs.csv)");
  }
  // False at the end of the file. A record without its final newline is an error (a truncated file).
  bool next(std::string& line, std::vector<std::string>& raw, std::vector<std::string>& value) {
    line.clear();
    raw.assign(1, "");
    value.assign(1, "");
    bool quoted = false;
    int ch;
    while ((ch = in_.get()) != EOF) {
      const char c = static_cast<char>(ch);
      if (!quoted && c == '\n') {
        ++record_;
        return true;
      }
      line += c;
      if (quoted) {
        raw.back() += c;
        if (c == '"') {
          if (in_.peek() == '"') {
            raw.back() += static_cast<char>(in_.get());
            line += '"';
            value.back() += '"';
          } else {
            quoted = false;
          }
        } else {
          value.back() += c;
        }
      } else if (c == ',') {
        raw.emplace_back();
        value.emplace_back();
      } else {
        raw.back() += c;
        if (c == '"') quoted = true;
        else value.back() += c;
      }
    }
    if (line.empty() && !quoted) return false;
    throw InputError(path_ + ": row " + std::to_string(record_ + 1) + " is cut off (no final newline): a truncated file");
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t record_{0};
};

std::string join_columns(const ordered_json& columns) {
  std::string h;
  for (const auto& c : columns) h += (h.empty() ? "" : ",") + csv_field(c.get<std::string>());
  return h;
}

// runs.csv and runs.jsonl say the same of one case: every column that is a plain JSON field, and the
// tracking-error statistics (metrics.STAT.COMPONENT = column STAT_COMPONENT_UNIT).
void check_row_agrees(const ordered_json& j, const std::vector<std::string>& raw, const std::vector<std::string>& cols,
                      const std::string& where) {
  auto mismatch = [&](const std::string& col, const std::string& csv, const std::string& json) {
    throw InputError(where + ": runs.csv and runs.jsonl disagree in column " + col + " (csv '" + csv + "', jsonl '" +
                     json + "')");
  };
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const auto it = j.find(cols[k]);
    if (it == j.end() || it->is_object()) continue;
    const std::string v = csv_value(*it);
    if (v != raw[k]) mismatch(cols[k], raw[k], v);
  }
  const auto m = j.find("metrics");
  if (m == j.end() || !m->is_object()) return;
  for (const auto& [stat, comps] : m->items()) {
    if (!comps.is_object()) continue;
    for (const auto& [comp, val] : comps.items())
      for (std::size_t k = 0; k < cols.size(); ++k)
        if (cols[k].rfind(stat + "_" + comp + "_", 0) == 0 && cols[k].find('_', stat.size() + comp.size() + 2) == std::string::npos) {
          const std::string v = csv_value(val);
          if (v != raw[k]) mismatch(cols[k], raw[k], v);
        }
  }
}

std::string manifest_text(ordered_json inputs, std::size_t failed) {
  inputs["failed"] = failed;
  return inputs.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// The name of the first key where two manifests differ, for a one-line reason.
std::string first_difference(const ordered_json& a, const ordered_json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!b.contains(k)) return p;
      const std::string d = first_difference(v, b[k], p);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return path.empty() ? k : path + "." + k;
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole file)" : path);
}

// Moves the finished files into place; sweep.json goes last and marks the directory complete.
void publish(const fs::path& dir, const fs::path& part, const std::string& manifest, const std::optional<std::string>& groups,
             bool per_run) {
  std::error_code ec;
  fs::remove(dir / "sweep.json", ec);  // from here until the end the directory is incomplete
  {
    std::vector<std::pair<std::string, std::string>> files;
    if (groups) files.emplace_back((dir / "groups.csv").string(), *groups);
    write_files_atomic(files);
  }
  if (!groups) fs::remove(dir / "groups.csv", ec);  // never a stale one beside new runs
  fs::remove(dir / "runs.json", ec);                // the format before runs.jsonl
  for (const char* f : {"runs.csv", "runs.jsonl"})
    if (std::rename((part / f).c_str(), (dir / f).c_str()) != 0)
      throw OutputError("cannot move " + (part / f).string() + " onto " + (dir / f).string() + ": " + errno_text());
  // Case directories of an earlier sweep never stay beside new results.
  fs::remove_all(dir / "cases", ec);
  if (per_run && fs::exists(part / "cases") && std::rename((part / "cases").c_str(), (dir / "cases").c_str()) != 0)
    throw OutputError("cannot move " + (part / "cases").string() + " onto " + (dir / "cases").string() + ": " + errno_text());
  AtomicFile m((dir / "sweep.json").string());
  m.write(manifest);
  m.commit();
  fs::remove_all(part, ec);
}

struct Appender {
  std::FILE* f{nullptr};
  std::string path;
  Appender(const fs::path& p, const char* mode) : path(p.string()) {
    f = std::fopen(path.c_str(), mode);
    if (!f) throw OutputError("cannot open " + path + ": " + errno_text());
  }
  ~Appender() {
    if (f) std::fclose(f);
  }
  void write(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), f) != s.size()) throw OutputError("cannot write " + path + ": " + errno_text());
  }
  void close() {
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    const int rc = std::fclose(f);
    f = nullptr;
    if (!ok || rc != 0) throw OutputError("cannot write " + path + ": " + errno_text());
  }
};

// How much of an interrupted run's partial files is whole: the rows both files hold completely, checked
// against the case numbers they must have. Truncates both to that and returns {rows, failed among them}.
std::pair<std::size_t, std::size_t> recover(const fs::path& part, const Sweep& sw, Shard shard, const std::string& header) {
  const fs::path csv_path = part / "runs.csv", jsonl_path = part / "runs.jsonl";
  std::ifstream jin(jsonl_path, std::ios::binary);
  std::vector<std::uintmax_t> json_end;  // byte offset after each complete line
  std::vector<bool> json_failed;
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
    json_failed.push_back(j.value("status", "") != "ok");
    line.clear();
  }
  // The CSV: its header, then records; a record ends at a newline outside quotes.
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
  std::size_t failed = 0;
  for (std::size_t i = 0; i < k; ++i) failed += json_failed[i];
  return {k, failed};
}

}  // namespace

SweepTotals run_sweep_to_dir(const Sweep& sw, const SweepOptions& opt_in, const std::string& out_dir, bool resume) {
  const fs::path dir(out_dir), part = dir / kPartialDir;
  make_dir(dir);
  const DirLock lock(dir);
  remove_stale_temporaries(dir);
  const ordered_json inputs = sweep_inputs(sw, opt_in.shard);
  const std::string inputs_text = inputs.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const std::string header = runs_csv_header(sw);
  SweepTotals t;
  t.cases = shard_size(sw.case_count, opt_in.shard);
  if (resume) {
    if (!fs::exists(part / "inputs.json"))
      throw InputError("--resume: " + dir.string() + " holds no interrupted sweep (no " + kPartialDir +
                       "/inputs.json); run without --resume");
    const ordered_json before = parse_json(read_all(part / "inputs.json", "an interrupted sweep's inputs"),
                                           (part / "inputs.json").string());
    const std::string d = first_difference(before, inputs);
    if (!d.empty())
      throw InputError("--resume: " + dir.string() + " was started with other inputs (they differ in " + d +
                       "); run without --resume to start again");
    std::tie(t.resumed, t.failed) = recover(part, sw, opt_in.shard, header);
    remove_stale_temporaries_below(part);  // per-run files a killed process was writing
  } else {
    std::error_code ec;
    fs::remove_all(part, ec);  // a dead run's partial files
    make_dir(part);
    Appender in(part / "inputs.json", "wb");
    in.write(inputs_text);
    in.close();
    Appender c(part / "runs.csv", "wb");
    c.write(header);
    c.close();
    Appender j(part / "runs.jsonl", "wb");
    j.close();
  }
  SweepOptions opt = opt_in;
  if (opt.per_run_dir) opt.per_run_dir = part.string();
  Appender csv(part / "runs.csv", "ab"), jsonl(part / "runs.jsonl", "ab");
  run_cases(sw, opt, t.resumed, [&](CaseOutcome&& o) {
    csv.write(o.csv_row + "\n");
    jsonl.write(o.json_row + "\n");
    t.failed += o.status != "ok";
  });
  csv.close();
  jsonl.close();
  // Monte Carlo statistics only over the whole grid: a shard's groups would be partial (merge writes them).
  // (Read back only when the grid varies the seed: it holds every row in memory.)
  std::optional<std::string> groups;
  const auto& extra = sw.extra_columns;
  if (opt.shard.count == 1 && std::find(extra.begin(), extra.end(), "simulation.seed") != extra.end())
    groups = groups_csv(read_all(part / "runs.csv", "the sweep's rows"));
  publish(dir, part, manifest_text(inputs, t.failed), groups, opt.per_run_dir.has_value());
  return t;
}

SweepTotals merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("merge: expected at least one shard directory");
  const fs::path out = fs::weakly_canonical(fs::absolute(out_dir));
  struct Part {
    fs::path dir;
    ordered_json manifest;
  };
  std::map<std::size_t, Part> parts;  // by shard index
  ordered_json first;
  std::size_t count = 0;
  for (const auto& d : dirs) {
    const fs::path dir(d);
    const fs::path canon = fs::weakly_canonical(fs::absolute(dir));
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
      idx = m.at("shard").at("index").get<std::size_t>();
      cnt = m.at("shard").at("count").get<std::size_t>();
      m.at("failed").get<std::size_t>();
      m.at("columns").get<std::vector<std::string>>();
      m.at("sweep").at("cases_total").get<std::size_t>();
      m.at("shard").at("cases").get<std::size_t>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError((dir / "sweep.json").string() + ": not a ftcsim sweep manifest: " + e.what());
    }
    ordered_json identity = m;
    identity.erase("failed");
    identity["shard"].erase("index");
    identity["shard"].erase("cases");
    if (first.is_null()) {
      first = identity;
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
    std::unique_ptr<CsvReader> csv;
    std::ifstream jsonl;
    std::size_t rows{0}, failed{0};
  };
  std::vector<Reader> readers(count);
  for (std::size_t s = 0; s < count; ++s) {
    const Part& p = parts[s + 1];
    Reader& r = readers[s];
    r.csv = std::make_unique<CsvReader>(p.dir / "runs.csv");
    r.jsonl.open(p.dir / "runs.jsonl", std::ios::binary);
    if (!r.jsonl) throw InputError((p.dir / "runs.jsonl").string() + ": cannot read (expected a sweep output's runs.jsonl)");
    std::string line;
    std::vector<std::string> raw, value;
    if (!r.csv->next(line, raw, value) || line + "\n" != header)
      throw InputError(r.csv->path() + ": its header is not the columns of its sweep.json");
  }
  make_dir(out);
  const DirLock lock(out);
  remove_stale_temporaries(out);
  AtomicFile csv_out((out / "runs.csv").string()), jsonl_out((out / "runs.jsonl").string());
  csv_out.write(header);
  std::string csv_text = seeded ? header : std::string();
  std::size_t failed = 0;
  std::string line, jline;
  std::vector<std::string> raw, value;
  for (std::size_t i = 0; i < total; ++i) {
    const std::size_t s = i % count;
    Reader& r = readers[s];
    const std::string where = parts[s + 1].dir.string() + " (case " + std::to_string(i) + ")";
    if (!r.csv->next(line, raw, value))
      throw InputError("merge: " + r.csv->path() + " ends after " + std::to_string(r.rows) + " rows; case " +
                       std::to_string(i) + " is missing");
    if (raw.size() != cols.size())
      throw InputError("merge: " + r.csv->path() + ": case " + std::to_string(i) + " has " + std::to_string(raw.size()) +
                       " fields, expected " + std::to_string(cols.size()));
    if (value[0] != std::to_string(i))
      throw InputError("merge: " + r.csv->path() + ": row " + std::to_string(r.rows + 1) + " is case " + value[0] +
                       ", expected case " + std::to_string(i) + " (each case once, in order)");
    if (!std::getline(r.jsonl, jline) || r.jsonl.eof())
      throw InputError("merge: " + (parts[s + 1].dir / "runs.jsonl").string() + " ends before case " + std::to_string(i) +
                       " (or its last line is cut off)");
    const ordered_json j = parse_json(jline, (parts[s + 1].dir / "runs.jsonl").string());
    if (!j.is_object() || !j.contains("case") || j["case"] != i)
      throw InputError("merge: " + (parts[s + 1].dir / "runs.jsonl").string() + ": line " + std::to_string(r.rows + 1) +
                       " is not case " + std::to_string(i));
    check_row_agrees(j, raw, cols, where);
    const bool bad = j.value("status", "") != "ok";
    failed += bad;
    r.failed += bad;
    ++r.rows;
    csv_out.write(line + "\n");
    jsonl_out.write(jline + "\n");
    if (seeded) csv_text += line + "\n";
  }
  for (std::size_t s = 0; s < count; ++s) {
    Reader& r = readers[s];
    const Part& p = parts[s + 1];
    if (r.csv->next(line, raw, value)) throw InputError("merge: " + r.csv->path() + " holds more rows than its shard's cases");
    if (std::getline(r.jsonl, jline)) throw InputError("merge: " + (p.dir / "runs.jsonl").string() + " holds more lines than its shard's cases");
    if (r.rows != p.manifest["shard"]["cases"].get<std::size_t>() || r.failed != p.manifest["failed"].get<std::size_t>())
      throw InputError("merge: " + (p.dir / "sweep.json").string() + " says " + p.manifest["shard"]["cases"].dump() +
                       " cases, " + p.manifest["failed"].dump() + " failed; its files hold " + std::to_string(r.rows) +
                       ", " + std::to_string(r.failed));
  }
  ordered_json manifest = first;
  manifest["shard"] = {{"index", 1}, {"count", 1}, {"cases", total}};
  ordered_json ordered;  // the key order of an unsharded run's sweep.json
  for (const char* k : {"ftcsim", "sweep", "shard", "columns"}) ordered[k] = manifest[k];
  std::optional<std::string> groups;
  if (seeded) groups = groups_csv(csv_text);
  std::error_code ec;
  fs::remove(out / "sweep.json", ec);
  csv_out.commit();
  jsonl_out.commit();
  {
    std::vector<std::pair<std::string, std::string>> files;
    if (groups) files.emplace_back((out / "groups.csv").string(), *groups);
    write_files_atomic(files);
  }
  if (!groups) fs::remove(out / "groups.csv", ec);
  fs::remove(out / "runs.json", ec);
  AtomicFile m((out / "sweep.json").string());
  m.write(manifest_text(ordered, failed));
  m.commit();
  return {total, failed, 0};
}

}  // namespace ftcsim::io

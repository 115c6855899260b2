// groups.csv: Monte Carlo statistics over the cases of a sweep that differ only in their seed.
#include <charconv>
#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unordered_map>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;

namespace {

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

std::optional<double> parse_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// Percentile p in [0, 1] of sorted x by linear interpolation between closest ranks (numpy's default).
double percentile(const std::vector<double>& x, double p) {
  const double h = (static_cast<double>(x.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

std::string collision_message(const std::string& runs_csv) {
  return "groups.csv: two groups of " + runs_csv + " share a 64-bit key hash; please report this";
}

}  // namespace

namespace detail {

GroupColumns::GroupColumns(const std::vector<std::string>& head) : head_(head) {
  const auto col = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return i;
    return std::nullopt;
  };
  const auto seed_col = col("simulation.seed");
  const auto status_col = col("status");
  if (!seed_col || !status_col) return;
  valid_ = true;
  status_col_ = *status_col;
  rate_cols_[0] = col("fdi_false_alarms");
  rate_cols_[1] = col("fdi_missed");
  const std::vector<std::string>& metrics = metric_column_names();
  // A drawn value may warn for some seeds only (an onset after the end): warnings do not split a group.
  const std::set<std::string> not_key = {"case", "simulation.seed", "status", "error", "warnings", "scenario_sha256"};
  std::set<std::string> metric_set(metrics.begin(), metrics.end());
  metric_set.insert(plant_column_names().begin(), plant_column_names().end());
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (metric_set.count(head[i])) {
      if (head[i] != "line_of_sight_used") metric_cols_.push_back(i);
    } else if (!not_key.count(head[i])) {
      key_cols_.push_back(i);
    }
  }
}

std::string GroupColumns::header_line() const {
  std::string line = "group";
  for (std::size_t c : key_cols_) line += "," + csv_field(head_[c]);
  line += ",runs,ok,false_alarm_rate,miss_rate";
  for (std::size_t c : metric_cols_)
    for (const char* st : {"mean", "sd", "min", "p5", "p50", "p95", "max"}) line += "," + head_[c] + "_" + st;
  return line + "\n";
}

std::string GroupColumns::key_of(const std::vector<std::string>& fields) const {
  std::string key;
  for (std::size_t c : key_cols_) key += csv_field(fields.at(c)) + ",";
  return key;
}

void GroupColumns::sample(const std::vector<std::string>& fields, GroupSample& s) const {
  s.key = key_of(fields);
  s.ok = fields.at(status_col_) == "ok";
  s.x.assign(metric_cols_.size(), 0.0);
  s.has.assign(metric_cols_.size(), 0);
  s.rate[0] = s.rate[1] = -1;
  if (!s.ok) return;
  for (int k = 0; k < 2; ++k)
    if (const auto v = rate_cols_[k] ? parse_double(fields.at(*rate_cols_[k])) : std::nullopt) s.rate[k] = *v > 0;
  for (std::size_t m = 0; m < metric_cols_.size(); ++m)
    if (const auto v = parse_double(fields.at(metric_cols_[m]))) {
      s.x[m] = *v;
      s.has[m] = 1;
    }
}

void GroupStats::add(const GroupSample& s, std::size_t metric_count) {
  if (x.empty()) x.resize(metric_count);
  ++runs;
  if (!s.ok) return;
  ++ok;
  // Fraction of the ok runs with a fault detector that had at least one false alarm / missed fault.
  for (int k = 0; k < 2; ++k)
    if (s.rate[k] >= 0) {
      ++rate_n[k];
      rate_hit[k] += s.rate[k] > 0;
    }
  for (std::size_t m = 0; m < s.x.size(); ++m)
    if (s.has[m]) x[m].push_back(s.x[m]);
}

std::string GroupStats::line(std::size_t group) {
  std::string line = std::to_string(group) + "," + key + std::to_string(runs) + "," + std::to_string(ok);
  for (int k = 0; k < 2; ++k)
    line += "," + (rate_n[k] ? format_number(static_cast<double>(rate_hit[k]) / static_cast<double>(rate_n[k]))
                             : std::string());
  for (auto& v : x) {
    if (v.empty()) {
      line += ",,,,,,,";
      continue;
    }
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double a : v) mean += a;
    mean /= static_cast<double>(v.size());
    double ss = 0;
    for (double a : v) ss += (a - mean) * (a - mean);
    const std::string sd = v.size() > 1 ? format_number(std::sqrt(ss / static_cast<double>(v.size() - 1))) : "";
    line += "," + format_number(mean) + "," + sd + "," + format_number(v.front()) + "," +
            format_number(percentile(v, 0.05)) + "," + format_number(percentile(v, 0.5)) + "," +
            format_number(percentile(v, 0.95)) + "," + format_number(v.back());
  }
  return line + "\n";
}

std::size_t GroupStats::row_bytes(std::size_t metric_count) { return (metric_count + 1) * sizeof(double); }

RowSampler::RowSampler(const GroupColumns& cols) : cols_(cols), reader_(text_) {}

void RowSampler::sample(const std::string& csv_row, GroupSample& s) {
  text_.str(csv_row);
  reader_.seek(0, 1);
  if (!reader_.next(rec_)) rec_.value.assign(1, std::string());
  cols_.sample(rec_.value, s);
}

StreamedGroups::StreamedGroups(const GroupColumns& cols, std::size_t group_rows, std::size_t budget_bytes,
                               std::function<void(std::string_view)> out)
    : cols_(cols), group_rows_(group_rows), budget_(budget_bytes), out_(std::move(out)) {
  out_(cols_.header_line());
}

void StreamedGroups::give_up() {
  failed_ = true;
  by_hash_.clear();
  open_.clear();
  pending_.clear();
}

void StreamedGroups::add(const GroupSample& s) {
  if (failed_) return;
  const auto [it, fresh] = by_hash_.try_emplace(fnv1a64(s.key), next_id_);
  std::map<std::uint32_t, GroupStats>::iterator g;
  const std::size_t group_bytes = s.key.size() + group_rows_ * GroupStats::row_bytes(cols_.metric_count());
  if (fresh) {
    // A group's values are reserved whole when it opens, so that what is held is what is counted.
    if (held_ + group_bytes > budget_) return give_up();
    g = open_.emplace(next_id_++, GroupStats{}).first;
    g->second.key = s.key;
    g->second.x.resize(cols_.metric_count());
    for (auto& x : g->second.x) x.reserve(group_rows_);
    held_ += group_bytes;
  } else {
    g = open_.find(it->second);
    // A key seen again after its group was complete, or a hash shared by two keys: the pass over the file decides.
    if (g == open_.end() || g->second.key != s.key) return give_up();
  }
  g->second.add(s, cols_.metric_count());
  if (g->second.runs == group_rows_) {
    held_ -= group_bytes;
    std::string line = g->second.line(g->first);
    held_ += line.size();
    pending_.emplace(g->first, std::move(line));
    open_.erase(g);
    flush();
  }
  if (held_ > budget_) give_up();
}

void StreamedGroups::flush() {
  for (auto p = pending_.begin(); p != pending_.end() && p->first == written_; p = pending_.erase(p), ++written_) {
    out_(p->second);
    held_ -= p->second.size();
  }
}

bool StreamedGroups::finish() {
  if (failed_) return false;
  // Groups with fewer rows than the seed axis (an invalid case's descriptors are null): complete now.
  for (auto& [id, g] : open_) pending_.emplace(id, g.line(id));
  open_.clear();
  flush();
  return pending_.empty();
}

}  // namespace detail

using namespace detail;

bool write_groups_csv(const std::string& runs_csv, const std::function<void(std::string_view)>& out,
                      std::size_t budget_bytes) {
  std::ifstream in(runs_csv, std::ios::binary);
  if (!in) throw OutputError("cannot read " + runs_csv + " for groups.csv");
  CsvReader rec(in);
  CsvRecord head_rec, row;
  if (!rec.next(head_rec)) return false;
  const GroupColumns cols(head_rec.value);
  if (!cols.valid()) return false;
  const std::vector<std::string>& f = row.value;
  // Pass 1: each row's group, the groups in the order of their first case. Only a hash of each key is kept;
  // the passes below compare the keys themselves, so a collision is an error, never a wrong group.
  struct Group {
    std::uint64_t first_offset{0}, first_line{0}, first_row{0}, last_row{0}, rows{0};
  };
  std::vector<Group> groups;
  std::vector<std::uint32_t> row_group;
  std::unordered_map<std::uint64_t, std::uint32_t> by_hash;
  for (std::uint64_t r = 0; rec.next(row); ++r) {
    const auto [it, fresh] = by_hash.try_emplace(fnv1a64(cols.key_of(f)), static_cast<std::uint32_t>(groups.size()));
    if (fresh) groups.push_back({row.offset, row.line, r, r, 0});
    Group& g = groups[it->second];
    g.last_row = r;
    ++g.rows;
    row_group.push_back(it->second);
  }
  out(cols.header_line());
  // Then blocks of groups whose values fit the budget, each read from its first row to its last.
  const std::size_t row_bytes = GroupStats::row_bytes(cols.metric_count());
  GroupSample s;
  for (std::size_t g0 = 0; g0 < groups.size();) {
    std::size_t g1 = g0, bytes = 0;
    std::uint64_t last_row = 0;
    while (g1 < groups.size() && (g1 == g0 || bytes + groups[g1].rows * row_bytes <= budget_bytes)) {
      bytes += groups[g1].rows * row_bytes;
      last_row = std::max(last_row, groups[g1].last_row);
      ++g1;
    }
    std::vector<GroupStats> st(g1 - g0);
    for (std::size_t g = g0; g < g1; ++g) {  // exact capacity: the budget is what is held
      st[g - g0].x.resize(cols.metric_count());
      for (auto& x : st[g - g0].x) x.reserve(groups[g].rows);
    }
    rec.seek(groups[g0].first_offset, groups[g0].first_line);
    for (std::uint64_t r = groups[g0].first_row; r <= last_row; ++r) {
      if (!rec.next(row)) throw OutputError(runs_csv + ": changed while groups.csv was computed");
      const std::uint32_t gid = row_group[r];
      if (gid < g0 || gid >= g1) continue;
      GroupStats& st_g = st[gid - g0];
      cols.sample(f, s);
      if (st_g.runs == 0)
        st_g.key = std::move(s.key);
      else if (s.key != st_g.key)
        throw OutputError(collision_message(runs_csv));
      st_g.add(s, cols.metric_count());
    }
    for (std::size_t g = g0; g < g1; ++g) out(st[g - g0].line(g));
    g0 = g1;
  }
  return true;
}

namespace detail {
bool write_groups_file(const fs::path& runs_csv, const fs::path& groups_csv) {
  AtomicFile g(groups_csv.string());
  if (!write_groups_csv(runs_csv.string(), [&](std::string_view s) { g.write(s); })) return false;
  g.commit();
  return true;
}
}  // namespace detail

}  // namespace ftcsim::io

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

}  // namespace

bool write_groups_csv(const std::string& runs_csv, const std::function<void(std::string_view)>& out,
                      std::size_t budget_bytes) {
  std::ifstream in(runs_csv, std::ios::binary);
  if (!in) throw OutputError("cannot read " + runs_csv + " for groups.csv");
  CsvReader rec(in);
  CsvRecord head_rec, row;
  if (!rec.next(head_rec)) return false;
  const std::vector<std::string>& head = head_rec.value;
  const std::vector<std::string>& f = row.value;
  const auto col = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return i;
    return std::nullopt;
  };
  const auto seed_col = col("simulation.seed");
  const auto status_col = col("status");
  if (!seed_col || !status_col) return false;
  const std::vector<std::string>& metrics = metric_column_names();
  std::vector<std::size_t> key_cols, metric_cols;
  // A drawn value may warn for some seeds only (an onset after the end): warnings do not split a group.
  const std::set<std::string> not_key = {"case", "simulation.seed", "status", "error", "warnings", "scenario_sha256"};
  std::set<std::string> metric_set(metrics.begin(), metrics.end());
  metric_set.insert(plant_column_names().begin(), plant_column_names().end());
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (metric_set.count(head[i])) {
      if (head[i] != "line_of_sight_used") metric_cols.push_back(i);
    } else if (!not_key.count(head[i])) {
      key_cols.push_back(i);
    }
  }
  const auto key_of = [&](const std::vector<std::string>& fields) {
    std::string key;
    for (std::size_t c : key_cols) key += csv_field(fields.at(c)) + ",";
    return key;
  };
  // Pass 1: each row's group, the groups in the order of their first case. Only a hash of each key is kept;
  // the passes below compare the keys themselves, so a collision is an error, never a wrong group.
  struct Group {
    std::uint64_t first_offset{0}, first_line{0}, first_row{0}, last_row{0}, rows{0};
  };
  std::vector<Group> groups;
  std::vector<std::uint32_t> row_group;
  std::unordered_map<std::uint64_t, std::uint32_t> by_hash;
  for (std::uint64_t r = 0; rec.next(row); ++r) {
    const auto [it, fresh] = by_hash.try_emplace(fnv1a64(key_of(f)), static_cast<std::uint32_t>(groups.size()));
    if (fresh) groups.push_back({row.offset, row.line, r, r, 0});
    Group& g = groups[it->second];
    g.last_row = r;
    ++g.rows;
    row_group.push_back(it->second);
  }
  std::string line = "group";
  for (std::size_t c : key_cols) line += "," + csv_field(head[c]);
  line += ",runs,ok,false_alarm_rate,miss_rate";
  for (std::size_t c : metric_cols)
    for (const char* st : {"mean", "sd", "min", "p5", "p50", "p95", "max"}) line += "," + head[c] + "_" + st;
  out(line + "\n");
  const auto fa_col = col("fdi_false_alarms"), miss_col = col("fdi_missed");
  struct Stats {
    std::string key;
    std::size_t runs{0}, ok{0}, rate_n[2]{0, 0}, rate_hit[2]{0, 0};
    std::vector<std::vector<double>> x;  // per metric column, over the ok runs
  };
  // Then blocks of groups whose values fit the budget, each read from its first row to its last.
  const std::size_t row_bytes = (metric_cols.size() + 1) * sizeof(double);
  for (std::size_t g0 = 0; g0 < groups.size();) {
    std::size_t g1 = g0, bytes = 0;
    std::uint64_t last_row = 0;
    while (g1 < groups.size() && (g1 == g0 || bytes + groups[g1].rows * row_bytes <= budget_bytes)) {
      bytes += groups[g1].rows * row_bytes;
      last_row = std::max(last_row, groups[g1].last_row);
      ++g1;
    }
    std::vector<Stats> st(g1 - g0);
    for (std::size_t g = g0; g < g1; ++g) {  // exact capacity: the budget is what is held
      st[g - g0].x.resize(metric_cols.size());
      for (auto& x : st[g - g0].x) x.reserve(groups[g].rows);
    }
    rec.seek(groups[g0].first_offset, groups[g0].first_line);
    for (std::uint64_t r = groups[g0].first_row; r <= last_row; ++r) {
      if (!rec.next(row)) throw OutputError(runs_csv + ": changed while groups.csv was computed");
      const std::uint32_t gid = row_group[r];
      if (gid < g0 || gid >= g1) continue;
      Stats& s = st[gid - g0];
      std::string key = key_of(f);
      if (s.runs == 0)
        s.key = std::move(key);
      else if (key != s.key)
        throw OutputError("groups.csv: two groups of " + runs_csv + " share a 64-bit key hash; please report this");
      ++s.runs;
      if (f.at(*status_col) != "ok") continue;
      ++s.ok;
      // Fraction of the ok runs with a fault detector that had at least one false alarm / missed fault.
      const std::optional<std::size_t> rate_cols[2] = {fa_col, miss_col};
      for (int k = 0; k < 2; ++k)
        if (const auto v = rate_cols[k] ? parse_double(f.at(*rate_cols[k])) : std::nullopt) {
          ++s.rate_n[k];
          s.rate_hit[k] += *v > 0;
        }
      for (std::size_t m = 0; m < metric_cols.size(); ++m)
        if (const auto v = parse_double(f.at(metric_cols[m]))) s.x[m].push_back(*v);
    }
    for (std::size_t g = g0; g < g1; ++g) {
      Stats& s = st[g - g0];
      line = std::to_string(g) + "," + s.key + std::to_string(s.runs) + "," + std::to_string(s.ok);
      for (int k = 0; k < 2; ++k)
        line += "," + (s.rate_n[k] ? format_number(static_cast<double>(s.rate_hit[k]) / static_cast<double>(s.rate_n[k]))
                                   : std::string());
      for (auto& x : s.x) {
        if (x.empty()) {
          line += ",,,,,,,";
          continue;
        }
        std::sort(x.begin(), x.end());
        double mean = 0;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        double ss = 0;
        for (double v : x) ss += (v - mean) * (v - mean);
        const std::string sd = x.size() > 1 ? format_number(std::sqrt(ss / static_cast<double>(x.size() - 1))) : "";
        line += "," + format_number(mean) + "," + sd + "," + format_number(x.front()) + "," +
                format_number(percentile(x, 0.05)) + "," + format_number(percentile(x, 0.5)) + "," +
                format_number(percentile(x, 0.95)) + "," + format_number(x.back());
      }
      out(line + "\n");
    }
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

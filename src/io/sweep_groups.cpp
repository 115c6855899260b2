// groups.csv: Monte Carlo statistics over the cases of a sweep that differ only in their seed.
#include <charconv>
#include <cmath>

#include <algorithm>
#include <filesystem>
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
#include "ftcsim/io/error.hpp"
#include "ftcsim/io/outputs.hpp"
#include "ftcsim/io/sweep.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

namespace {

// RFC 4180 records of a CSV text (quoted fields may hold commas, quotes and newlines).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
      any = true;
    } else if (ch == ',') {
      row.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (ch == '\n') {
      row.push_back(std::move(field));
      field.clear();
      rows.push_back(std::move(row));
      row.clear();
      any = false;
    } else {
      field += ch;
      any = true;
    }
  }
  if (any) {
    row.push_back(std::move(field));
    rows.push_back(std::move(row));
  }
  return rows;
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

std::optional<std::string> groups_csv(const std::string& runs_csv_text) {
  const auto rows = parse_csv(runs_csv_text);
  if (rows.empty()) return std::nullopt;
  const auto& head = rows[0];
  const auto col = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return i;
    return std::nullopt;
  };
  const auto seed_col = col("simulation.seed");
  const auto status_col = col("status");
  if (!seed_col || !status_col) return std::nullopt;
  const std::vector<std::string>& metrics = metric_column_names();
  std::vector<std::size_t> key_cols, metric_cols;
  const std::set<std::string> not_key = {"case", "simulation.seed", "status", "error", "scenario_sha256"};
  const std::set<std::string> metric_set(metrics.begin(), metrics.end());
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (metric_set.count(head[i])) {
      if (head[i] != "line_of_sight_used") metric_cols.push_back(i);
    } else if (!not_key.count(head[i])) {
      key_cols.push_back(i);
    }
  }
  // Groups in the order of their first case.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> members;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::string key;
    for (std::size_t c : key_cols) key += csv_field(rows[r].at(c)) + ",";
    auto [it, fresh] = members.try_emplace(key);
    if (fresh) order.push_back(key);
    it->second.push_back(r);
  }
  std::string out = "group";
  for (std::size_t c : key_cols) out += "," + csv_field(head[c]);
  out += ",runs,ok,false_alarm_rate,miss_rate";
  for (std::size_t c : metric_cols)
    for (const char* st : {"mean", "sd", "min", "p5", "p50", "p95", "max"}) out += "," + head[c] + "_" + st;
  out += "\n";
  const auto fa_col = col("fdi_false_alarms"), miss_col = col("fdi_missed");
  std::size_t g = 0;
  for (const auto& key : order) {
    const auto& idx = members[key];
    std::vector<std::size_t> ok;
    for (std::size_t r : idx)
      if (rows[r].at(*status_col) == "ok") ok.push_back(r);
    out += std::to_string(g++) + "," + key + std::to_string(idx.size()) + "," + std::to_string(ok.size());
    // Fraction of the ok runs with a fault detector that had at least one false alarm / missed fault.
    for (const auto& cc : {fa_col, miss_col}) {
      std::size_t n = 0, hit = 0;
      for (std::size_t r : ok) {
        const auto v = cc ? parse_double(rows[r].at(*cc)) : std::nullopt;
        if (!v) continue;
        ++n;
        hit += *v > 0;
      }
      out += "," + (n ? format_number(static_cast<double>(hit) / static_cast<double>(n)) : std::string());
    }
    for (std::size_t c : metric_cols) {
      std::vector<double> x;
      for (std::size_t r : ok)
        if (const auto v = parse_double(rows[r].at(c))) x.push_back(*v);
      if (x.empty()) {
        out += ",,,,,,,";
        continue;
      }
      std::sort(x.begin(), x.end());
      double mean = 0;
      for (double v : x) mean += v;
      mean /= static_cast<double>(x.size());
      double ss = 0;
      for (double v : x) ss += (v - mean) * (v - mean);
      const std::string sd = x.size() > 1 ? format_number(std::sqrt(ss / static_cast<double>(x.size() - 1))) : "";
      out += "," + format_number(mean) + "," + sd + "," + format_number(x.front()) + "," +
             format_number(percentile(x, 0.05)) + "," + format_number(percentile(x, 0.5)) + "," +
             format_number(percentile(x, 0.95)) + "," + format_number(x.back());
    }
    out += "\n";
  }
  return out;
}

}  // namespace ftcsim::io

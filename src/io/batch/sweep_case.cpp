// One case of a sweep: read and planned from the base and its overrides, and turned into its rows.
#include <yaml-cpp/yaml.h>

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
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/output/version.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

using nlohmann::ordered_json;

namespace detail {

// Columns every sweep has, before the grid's own columns.
const std::vector<std::string> kDescriptorColumns = {
    "configuration", "fault_count", "failed_wheels", "failed_wheel_names", "active_pair", "health", "onset_s",
    "allocation", "desaturation"};

Prepared prepare_case_parsed(const Sweep& sw, const SweepCase& c, bool strict) {
  // The base text was checked (limits, duplicate keys) when the sweep was loaded: parse it only.
  Document doc = Document::load_text(sw.base_text, sw.base_source, Document::kChecked);
  for (const auto& s : sw.sets) doc.apply_set(s, sw.base_prefix);
  for (const auto& o : c.overrides) doc.apply_value(join_key(sw.base_prefix, o.key), o.yaml, o.location);
  YAML::Node base = doc.root();
  if (!sw.base_prefix.empty()) base.reset(doc.root()[sw.base_prefix]);
  Prepared p;
  try {
    p.scenario = read_scenario(doc, base, sw.base_prefix);
  } catch (const InputError& e) {
    if (strict) throw;
    p.error = e.what();
    return p;
  }
  try {
    p.run = prepare_plan(doc, *p.scenario, sw.base_prefix);
  } catch (const InputError& e) {
    p.error = e.what();
  }
  return p;
}

std::vector<std::pair<std::string, ordered_json>> descriptors(const Sweep& sw, const SweepCase& c,
                                                              const std::optional<Scenario>& sc) {
  std::vector<std::pair<std::string, ordered_json>> d;
  auto grid_columns = [&] {
    for (const auto& col : sw.extra_columns) {
      std::string v;
      for (const auto& o : c.overrides)
        if (o.key == col) v = o.label;
      d.emplace_back(col, v);
    }
  };
  if (!sc) {  // unreadable: only the grid's own values are known
    for (const auto& col : kDescriptorColumns) d.emplace_back(col, nullptr);
    grid_columns();
    return d;
  }
  const Scenario& s = *sc;
  if (s.robot.configuration != 0) {
    d.emplace_back("configuration", s.robot.configuration);
  } else {
    std::vector<std::string> a;
    for (double x : s.robot.roller_angles_deg) a.push_back(format_number(x));
    d.emplace_back("configuration", "angles " + join(a, ";"));
  }
  std::vector<int> failed;
  ordered_json wheels = ordered_json::array(), names = ordered_json::array(), health = ordered_json::array(),
               onset = ordered_json::array();
  // The specification: a drawn value shows its range (the value drawn is in fault_onsets_s, fault_healths).
  auto spec = [](double v, const std::optional<Vec2>& u) {
    return u ? ordered_json("uniform(" + format_number(u->x()) + ".." + format_number(u->y()) + ")") : ordered_json(v);
  };
  for (const auto& f : s.faults) {
    failed.push_back(f.wheel);
    wheels.push_back(f.wheel + 1);
    names.push_back(std::string(kWheelNames[f.wheel]));
    health.push_back(spec(f.health, f.health_uniform));
    onset.push_back(spec(f.onset_s, f.onset_uniform_s));
  }  d.emplace_back("fault_count", static_cast<int>(s.faults.size()));
  d.emplace_back("failed_wheels", wheels);
  d.emplace_back("failed_wheel_names", names);
  const std::string pair = active_pair_name(failed);
  d.emplace_back("active_pair", pair.empty() ? ordered_json(nullptr) : ordered_json(pair));
  d.emplace_back("health", health);
  d.emplace_back("onset_s", onset);
  d.emplace_back("allocation", to_string(s.controller.allocation));
  d.emplace_back("desaturation", limit_aware(s.controller.allocation) ? ordered_json(nullptr)
                                                                      : ordered_json(to_string(s.controller.desaturation)));
  grid_columns();
  return d;
}

CaseOutcome outcome_of(const Sweep& sw, const SweepCase& c, const Prepared& p, const RunReport* rep) {
  CaseOutcome o;
  o.index = c.index;
  const auto desc = descriptors(sw, c, p.scenario);
  JsonText j;  // the bytes ordered_json::dump() would give, without the tree
  j.reserve(limits::kRowJsonBytes);
  std::string row;
  row.reserve(limits::kRowCsvBytes);
  row += std::to_string(c.index);
  j.begin_object().key("case").value(c.index);
  for (const auto& [k, v] : desc) {
    j.key(k).value(v);
    row += ',';
    append_csv_value(row, v);
  }
  if (!p.run) {
    o.status = CaseStatus::invalid;
    o.error = one_line(p.error);
  } else {
    o.status = status_of(rep->result);
    if (o.status != CaseStatus::ok) o.error = diverged_message(rep->result);
  }
  j.key("status").value(to_string(o.status)).key("error");
  if (o.error.empty())
    j.value(nullptr);
  else
    j.value(o.error);
  row += ',';
  row += to_string(o.status);
  row += ',';
  append_csv_field(row, o.error);
  // Warnings of a case that ran (an invalid one has its error instead).
  const std::vector<std::string> warnings = p.run ? warning_lines(p.run->model) : std::vector<std::string>{};
  o.warnings = warnings.size();
  j.key("warnings").begin_array();
  for (const auto& w : warnings) j.value(w);
  j.end_array();
  row += ',';
  if (!warnings.empty()) append_csv_value(row, ordered_json(warnings));  // as every list column: ';' between items
  const std::size_t n_metric = metric_column_names().size() + (sw.plant_columns ? plant_column_names().size() : 0);
  if (o.status == CaseStatus::ok) {
    append_metric_values(*rep, row);
    if (sw.plant_columns) append_plant_values(*rep, row);
    row += ',';
    row += p.run->sha256;
    write_run_figures(j, *rep);
    j.key("scenario_sha256").value(p.run->sha256);
  } else {
    row.append(n_metric + 1, ',');
    j.key("metrics").value(nullptr);
  }
  j.end_object();
  o.csv_row = std::move(row);
  o.json_row = std::move(j).str();
  return o;
}

}  // namespace detail

using namespace detail;

void append_csv_value(std::string& out, const nlohmann::ordered_json& v) {
  if (v.is_null()) return;
  if (v.is_string()) return append_csv_field(out, v.get_ref<const std::string&>());
  if (v.is_array()) {
    std::string joined;
    for (const auto& x : v) {
      if (&x != &v.front()) joined += ';';
      if (x.is_string())
        joined += x.get_ref<const std::string&>();
      else if (x.is_number_float())
        append_number(joined, x.get<double>());
      else
        joined += x.dump();
    }
    return append_csv_field(out, joined);
  }
  if (v.is_number_float()) return append_number(out, v.get<double>());
  out += v.dump();
}

std::string csv_value(const nlohmann::ordered_json& v) {
  std::string s;
  append_csv_value(s, v);
  return s;
}

std::vector<std::string> runs_columns(const Sweep& sw) {
  std::vector<std::string> cols{"case"};
  for (const auto& c : kDescriptorColumns) cols.push_back(c);
  for (const auto& c : sw.extra_columns) cols.push_back(c);
  cols.push_back("status");
  cols.push_back("error");
  cols.push_back("warnings");
  for (const auto& c : metric_column_names()) cols.push_back(c);
  if (sw.plant_columns)
    for (const auto& c : plant_column_names()) cols.push_back(c);
  cols.push_back("scenario_sha256");
  return cols;
}

nlohmann::ordered_json sweep_inputs(const Sweep& sw, Shard shard, bool per_run, bool timeseries, bool polynomial_sincos) {
  ordered_json files = ordered_json::array();
  for (const auto& [file, sha] : sw.files_read) files.push_back({{"file", file}, {"sha256", sha}});
  ordered_json j;
  j["ftcsim"] = {{"version", version()}, {"commit", git_commit()}};
  j["sweep"] = {{"name", sw.name},
                {"file", sw.file},
                {"sha256", sw.sha256},
                {"base_file", sw.base_file},
                {"base_sha256", sw.base_sha256},
                {"sets", sw.sets},
                {"files_read", files},
                {"cases_total", sw.case_count}};
  j["shard"] = {{"index", shard.index}, {"count", shard.count}, {"cases", shard_size(sw.case_count, shard)}};
  j["outputs"] = {{"per_run", per_run}, {"timeseries", timeseries}};
  j["columns"] = runs_columns(sw);
  // Rows within 1e-12 of the exact ones (core/batch.hpp): a different sweep for --resume and merge.
  if (polynomial_sincos) j["batch"] = {{"sincos", to_string(BatchSinCos::polynomial)}};
  return j;
}

nlohmann::ordered_json sweep_identity(nlohmann::ordered_json m, bool for_merge) {
  if (m.contains("sweep") && m["sweep"].is_object()) {
    m["sweep"].erase("file");
    m["sweep"].erase("base_file");
    if (m["sweep"].contains("files_read") && m["sweep"]["files_read"].is_array())
      for (auto& f : m["sweep"]["files_read"])
        if (f.is_object()) f.erase("file");
  }
  if (for_merge) {
    m.erase("failed");
    m.erase("outputs");
    if (m.contains("shard") && m["shard"].is_object()) {
      m["shard"].erase("index");
      m["shard"].erase("cases");
    }
  }
  return m;
}

std::string runs_csv_header(const Sweep& sw) {
  std::string h;
  for (const auto& c : runs_columns(sw)) h += (h.empty() ? "" : ",") + csv_field(c);
  return h + "\n";
}

std::string runs_csv(const Sweep& sw, const std::vector<CaseOutcome>& outcomes) {
  std::string s = runs_csv_header(sw);
  for (const auto& o : outcomes) s += o.csv_row + "\n";
  return s;
}

PreparedRun prepare_sweep_case(const Sweep& sw, std::size_t index) {
  Prepared p = prepare_case(sw, sw.case_at(index));
  if (!p.run) throw InputError(p.error);
  return std::move(*p.run);
}

std::string dry_run_listing(const Sweep& sw, Shard shard) {
  std::string s = "case";
  for (const auto& c : kDescriptorColumns) s += "," + c;
  for (const auto& c : sw.extra_columns) s += "," + csv_field(c);
  s += ",status,error\n";
  for (std::size_t n = 0, count = shard_size(sw.case_count, shard); n < count; ++n) {
    const SweepCase c = sw.case_at(shard_case(shard, n));
    const Prepared p = prepare_case(sw, c);
    s += std::to_string(c.index);
    for (const auto& [k, v] : descriptors(sw, c, p.scenario)) s += "," + csv_value(v);
    s += p.run ? ",ready," : ",invalid," + csv_field(one_line(p.error));
    s += "\n";
  }
  return s;
}

}  // namespace ftcsim::io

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

namespace {

// The descriptor and grid columns, written into a runs.jsonl line (when json is set) and a runs.csv row at
// once: each value as ordered_json's dump and csv_value would give it, without building either.
class DescriptorOut {
 public:
  DescriptorOut(JsonText* json, std::string& row) : json_(json), row_(row) {}
  void null(std::string_view k) {
    if (json_) json_->key(k).value(nullptr);
    row_ += ',';
  }
  void integer(std::string_view k, long long v) {
    if (json_) json_->key(k).value(v);
    row_ += ',';
    row_ += std::to_string(v);
  }
  void text(std::string_view k, std::string_view v) {
    if (json_) json_->key(k).value(v);
    row_ += ',';
    append_csv_field(row_, v);
  }
  // A list: a JSON array, and in runs.csv its items joined by ';' as one field.
  void begin_list(std::string_view k) {
    if (json_) json_->key(k).begin_array();
    list_.clear();
    items_ = 0;
  }
  void item(long long v) {
    if (json_) json_->value(v);
    separate();
    list_ += std::to_string(v);
  }
  void item(double v) {
    if (json_) json_->value(v);
    separate();
    append_number(list_, v);
  }
  void item(std::string_view v) {
    if (json_) json_->value(v);
    separate();
    list_ += v;
  }
  void end_list() {
    if (json_) json_->end_array();
    row_ += ',';
    append_csv_field(row_, list_);
  }

 private:
  void separate() {
    if (items_++) list_ += ';';
  }
  JsonText* json_;
  std::string& row_;
  std::string list_;
  std::size_t items_{0};
};

// The descriptor and grid columns of a case (all null but the grid's when it could not be read).
void write_descriptors(const Sweep& sw, const SweepCase& c, const std::optional<Scenario>& sc, DescriptorOut& out) {
  auto grid_columns = [&] {
    for (const auto& col : sw.extra_columns) {
      std::string_view v;
      for (const auto& o : c.overrides)
        if (o.key == col) v = o.label;
      out.text(col, v);
    }
  };
  if (!sc) {  // unreadable: only the grid's own values are known
    for (const auto& col : kDescriptorColumns) out.null(col);
    grid_columns();
    return;
  }
  const Scenario& s = *sc;
  if (s.robot.configuration != 0) {
    out.integer("configuration", s.robot.configuration);
  } else {
    std::string a = "angles ";
    for (std::size_t i = 0; i < s.robot.roller_angles_deg.size(); ++i) {
      if (i) a += ';';
      append_number(a, s.robot.roller_angles_deg[i]);
    }
    out.text("configuration", a);
  }
  std::vector<int> failed;
  for (const auto& f : s.faults) failed.push_back(f.wheel);
  out.integer("fault_count", static_cast<long long>(s.faults.size()));
  out.begin_list("failed_wheels");
  for (const auto& f : s.faults) out.item(static_cast<long long>(f.wheel + 1));
  out.end_list();
  out.begin_list("failed_wheel_names");
  for (const auto& f : s.faults) out.item(kWheelNames[f.wheel]);
  out.end_list();
  const std::string pair = active_pair_name(failed);
  if (pair.empty())
    out.null("active_pair");
  else
    out.text("active_pair", pair);
  // The specification: a drawn value shows its range (the value drawn is in fault_onsets_s, fault_healths).
  const auto spec = [&out](double v, const std::optional<Vec2>& u) {
    if (u)
      out.item("uniform(" + format_number(u->x()) + ".." + format_number(u->y()) + ")");
    else
      out.item(v);
  };
  out.begin_list("health");
  for (const auto& f : s.faults) spec(f.health, f.health_uniform);
  out.end_list();
  out.begin_list("onset_s");
  for (const auto& f : s.faults) spec(f.onset_s, f.onset_uniform_s);
  out.end_list();
  out.text("allocation", to_string(s.controller.allocation));
  if (limit_aware(s.controller.allocation))
    out.null("desaturation");
  else
    out.text("desaturation", to_string(s.controller.desaturation));
  grid_columns();
}

}  // namespace

CaseOutcome outcome_of(const Sweep& sw, const SweepCase& c, const Prepared& p, const RunReport* rep) {
  CaseOutcome o;
  o.index = c.index;
  JsonText j;  // the bytes ordered_json::dump() would give, without the tree
  j.reserve(limits::kRowJsonBytes);
  std::string row;
  row.reserve(limits::kRowCsvBytes);
  row += std::to_string(c.index);
  j.begin_object().key("case").value(c.index);
  DescriptorOut desc(&j, row);
  write_descriptors(sw, c, p.scenario, desc);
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
  std::string joined;  // as every list column: ';' between items
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    if (i) joined += ';';
    joined += warnings[i];
  }
  row += ',';
  append_csv_field(row, joined);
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

std::string csv_value(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get_ref<const std::string&>());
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
    return csv_field(joined);
  }
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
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

SweepCasePreparer::SweepCasePreparer(const Sweep& sweep) : sweep_(sweep), memo_(std::make_unique<detail::CaseMemo>()) {}
SweepCasePreparer::~SweepCasePreparer() = default;

PreparedRun SweepCasePreparer::prepare(std::size_t index) {
  Prepared p = prepare_case(sweep_, sweep_.case_at(index), memo_.get());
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
    DescriptorOut desc(nullptr, s);
    write_descriptors(sw, c, p.scenario, desc);
    s += p.run ? ",ready," : ",invalid," + csv_field(one_line(p.error));
    s += "\n";
  }
  return s;
}

}  // namespace ftcsim::io

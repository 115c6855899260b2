#include "ftcsim/io/sweep.hpp"

#include <cctype>
#include <algorithm>
#include <charconv>
#include <condition_variable>
#include <mutex>
#include <cmath>
#include <atomic>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/atomic_file.hpp"
#include "ftcsim/io/error.hpp"
#include "ftcsim/io/sha256.hpp"
#include "ftcsim/io/version.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// Columns every sweep has, before the grid's own columns.
const std::vector<std::string> kDescriptorColumns = {
    "configuration", "fault_count", "failed_wheels", "failed_wheel_names", "active_pair", "health", "onset_s",
    "allocation", "desaturation"};

std::string loc(const std::string& file, const YAML::Node& n) {
  return fmt::format("{}:{}:{}", file, n.Mark().line + 1, n.Mark().column + 1);
}

// A quoted scalar stays quoted, so that the scenario reader refuses "2" for a number as it does in a file.
void emit_flow(YAML::Emitter& e, const YAML::Node& n) {
  if (n.IsSequence()) {
    e << YAML::BeginSeq;
    for (const auto& x : n) emit_flow(e, x);
    e << YAML::EndSeq;
  } else if (n.IsMap()) {
    e << YAML::BeginMap;
    for (const auto& kv : n) {
      e << YAML::Key;
      emit_flow(e, kv.first);
      e << YAML::Value;
      emit_flow(e, kv.second);
    }
    e << YAML::EndMap;
  } else if (n.IsScalar() && n.Tag() == "!") {
    e << YAML::DoubleQuoted << n.Scalar();
  } else {
    e << n;
  }
}

std::string flow_yaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  emit_flow(e, n);
  return e.c_str();
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// health and onset are YAML texts: a number, or {uniform: [a, b]}.
std::string faults_yaml(const std::vector<int>& wheels, const std::string& health, const std::string& onset) {
  std::vector<std::string> items;
  for (int w : wheels) items.push_back(fmt::format("{{wheel: {}, health: {}, onset: {}}}", w + 1, health, onset));
  return "[" + join(items, ", ") + "]";
}

std::string wheel_set_label(const std::vector<int>& wheels) {
  if (wheels.empty()) return "none";
  const std::string pair = active_pair_name(wheels);
  if (!pair.empty()) return pair;
  std::vector<std::string> n;
  for (int w : wheels) n.push_back(std::to_string(w + 1));
  return join(n, ";");
}

// One wheel-set item of the faults grid: a named set, a wheel, or a list of wheels.
std::vector<std::vector<int>> read_wheel_item(const Document& doc, const YAML::Node& item, const std::string& key) {
  if (item.IsScalar()) {
    if (auto named = named_fault_set(item.Scalar())) return *named;
    if (auto w = parse_wheel(item.Scalar())) return {{*w}};
    doc.fail(key, item, "unknown fault set or wheel", describe(item),
             "none | single | double | all, a wheel 1..4 or its name, or a list of wheels");
  }
  if (item.IsSequence()) {
    std::vector<int> ws;
    for (std::size_t i = 0; i < item.size(); ++i) {
      const std::string k = key + "." + std::to_string(i);
      const std::string t = read_string(doc, item[i], k);
      const auto w = parse_wheel(t);
      if (!w) doc.fail(k, item[i], "no such wheel", describe(item[i]), "1..4 or front_left, rear_left, rear_right, front_right");
      if (std::find(ws.begin(), ws.end(), *w) != ws.end())
        doc.fail(k, item[i], "the same wheel appears twice", describe(item[i]), "each wheel at most once");
      ws.push_back(*w);
    }
    return {ws};
  }
  doc.fail(key, item, "wrong type", describe(item), "a fault set name, a wheel, or a list of wheels");
}

// A list of numbers, or of {uniform: [a, b]} draws; returned as YAML texts.
std::vector<std::string> read_value_list(const Document& doc, const YAML::Node& n, const std::string& key) {
  constexpr const char* kExpected = "a non-empty list of numbers or {uniform: [a, b]}";
  if (!n.IsSequence() || n.size() == 0) doc.fail(key, n, "wrong type", describe(n), kExpected);
  std::vector<std::string> v;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ki = key + "." + std::to_string(i);
    if (n[i].IsMap()) {
      check_keys(doc, n[i], ki, {"uniform"});
      const YAML::Node u = n[i]["uniform"];
      if (!u.IsDefined() || !u.IsSequence() || u.size() != 2) doc.fail(ki + ".uniform", n[i], "wrong type", describe(n[i]), "uniform: [a, b]");
      v.push_back("{uniform: [" + format_number(read_number(doc, u[0], ki + ".uniform.0")) + ", " +
                  format_number(read_number(doc, u[1], ki + ".uniform.1")) + "]}");
    } else {
      v.push_back(format_number(read_number(doc, n[i], ki)));
    }
  }
  return v;
}

// The faults axis: sequence of wheel-set items, or {wheels: [...], health: [...], onset: [...]}.
std::vector<GridOverride> read_faults_axis(const Document& doc, const YAML::Node& n, const std::string& key) {
  YAML::Node wheels = n;
  std::vector<std::string> health{"0"}, onset{"0"};
  std::string wkey = key;
  if (n.IsMap()) {
    check_keys(doc, n, key, {"wheels", "health", "onset"});
    if (!n["wheels"].IsDefined()) doc.fail(key + ".wheels", n, "missing required key 'wheels'", "", "a list of fault sets");
    wheels.reset(n["wheels"]);
    wkey = key + ".wheels";
    if (n["health"].IsDefined()) health = read_value_list(doc, n["health"], key + ".health");
    if (n["onset"].IsDefined()) onset = read_value_list(doc, n["onset"], key + ".onset");
  }
  if (!wheels.IsSequence() || wheels.size() == 0)
    doc.fail(wkey, wheels, "wrong type", describe(wheels), "a non-empty list, e.g. [single, double]");
  std::vector<GridOverride> axis;
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const std::string ki = wkey + "." + std::to_string(i);
    for (const auto& ws : read_wheel_item(doc, wheels[i], ki))
      for (const auto& h : health)
        for (const auto& o : onset) {
          std::string label = wheel_set_label(ws);
          axis.push_back({"faults", faults_yaml(ws, h, o), loc(doc.source(), wheels[i]), label});
        }
  }
  return axis;
}

// The Monte Carlo axis: a list of seeds, or {count: N, first: S} for S, S+1, ..., S+N-1 (a range, not stored).
GridAxis read_seed_axis(const Document& doc, const YAML::Node& n, const std::string& key) {
  GridAxis axis;
  const std::string where = loc(doc.source(), n);
  if (n.IsMap()) {
    check_keys(doc, n, key, {"count", "first"});
    if (!n["count"].IsDefined()) doc.fail(key + ".count", n, "missing required key 'count'", "", "count: the number of seeds, >= 1");
    const long long count = read_integer(doc, n["count"], key + ".count");
    if (count < 1 || static_cast<unsigned long long>(count) > limits::kMaxSweepCases)
      doc.fail(key + ".count", n["count"], "out of range", describe(n["count"]),
               "1 .. " + std::to_string(limits::kMaxSweepCases));
    const std::uint64_t first = n["first"].IsDefined() ? read_seed(doc, n["first"], key + ".first") : 1;
    if (first > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(count - 1))
      doc.fail(key + ".first", n["first"], "the seeds run past 2^64 - 1", describe(n["first"]), "a smaller first seed");
    axis.seed_count = static_cast<std::size_t>(count);
    axis.seed_first = first;
    axis.seed_location = where;
  } else if (n.IsSequence() && n.size() > 0) {
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::uint64_t v = read_seed(doc, n[i], key + "." + std::to_string(i));
      if (!seen.insert(v).second) doc.fail(key + "." + std::to_string(i), n[i], "duplicate seed", describe(n[i]), "distinct seeds");
      const std::string t = std::to_string(v);
      axis.values.push_back({"simulation.seed", t, where, t});
    }
  } else {
    doc.fail(key, n, "wrong type", describe(n), "a non-empty list of seeds, or {count: N, first: S}");
  }
  return axis;
}

bool key_overlaps(const std::string& a, const std::string& b) {
  auto prefix = [](const std::string& p, const std::string& k) {
    return k == p || (k.size() > p.size() && k.compare(0, p.size(), p) == 0 && k[p.size()] == '.');
  };
  return prefix(a, b) || prefix(b, a);
}

struct Prepared {
  std::optional<PreparedRun> run;
  std::optional<Scenario> scenario;  // read even when the plan is invalid, for the descriptor columns
  std::string error;
};

// Reads and plans one case. `strict` (the up-front check of every axis value): an unreadable case throws.
// Otherwise it is an invalid row: its values clash only in this combination.
Prepared prepare_case(const Sweep& sw, const SweepCase& c, bool strict = false) {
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

}  // namespace

std::string csv_value(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  if (v.is_array()) {
    std::vector<std::string> parts;
    for (const auto& x : v) parts.push_back(x.is_string() ? x.get<std::string>() : x.is_number_float() ? format_number(x.get<double>()) : x.dump());
    return csv_field(join(parts, ";"));
  }
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
}

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

CaseOutcome outcome_of(const Sweep& sw, const SweepCase& c, const Prepared& p, const RunReport* rep) {
  CaseOutcome o;
  o.index = c.index;
  const auto desc = descriptors(sw, c, p.scenario);
  ordered_json j;
  j["case"] = c.index;
  std::string row = std::to_string(c.index);
  for (const auto& [k, v] : desc) {
    j[k] = v;
    row += "," + csv_value(v);
  }
  if (!p.run) {
    o.status = "invalid";
    o.error = one_line(p.error);
  } else if (rep->result.status != RunStatus::ok) {
    o.status = to_string(rep->result.status);
    o.error = diverged_message(rep->result);
  } else {
    o.status = "ok";
  }
  j["status"] = o.status;
  j["error"] = o.error.empty() ? ordered_json(nullptr) : ordered_json(o.error);
  row += "," + o.status + "," + csv_field(o.error);
  const std::size_t n_metric = metric_column_names().size();
  if (o.status == "ok") {
    for (const auto& [k, v] : metric_columns(*rep)) row += "," + v;
    row += "," + p.run->sha256;
    const ordered_json figures = run_figures_json(*rep);
    for (const auto& [k, v] : figures.items()) j[k] = v;
    j["scenario_sha256"] = p.run->sha256;
  } else {
    row += std::string(n_metric + 1, ',');
    j["metrics"] = nullptr;
  }
  o.csv_row = row;
  o.json_row = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return o;
}

// The text every case parses for an inline base: the sweep file with the lines of its other top-level keys
// (the grid can be most of the file) emptied, so that line and column numbers stay those of the file. Only for
// block style with each top-level key at column 0; otherwise the whole text.
std::string inline_base_text(const Document& doc) {
  std::vector<std::pair<int, std::string>> keys;
  for (auto it = doc.root().begin(); it != doc.root().end(); ++it) {
    const YAML::Mark m = it->first.Mark();
    if (m.column != 0 || m.line < 0) return doc.text();
    keys.emplace_back(m.line, it->first.Scalar());
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) return doc.text();
  std::vector<std::string> lines;
  std::string cur;
  for (char c : doc.text()) {
    if (c == '\n') {
      lines.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  lines.push_back(std::move(cur));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].second == "base") continue;
    const std::size_t end = i + 1 < keys.size() ? static_cast<std::size_t>(keys[i + 1].first) : lines.size();
    for (std::size_t l = static_cast<std::size_t>(keys[i].first); l < end && l < lines.size(); ++l) lines[l].clear();
  }
  std::string out;
  for (std::size_t l = 0; l < lines.size(); ++l) out += lines[l] + (l + 1 < lines.size() ? "\n" : "");
  // It must still parse to the same base; if not (an unusual layout), every case parses the whole file.
  try {
    const Document check = Document::load_text(out, doc.source());
    if (check.root()["base"].IsMap() && check.root().size() == 1) return out;
  } catch (const InputError&) {
  }
  return doc.text();
}

}  // namespace

std::vector<std::string> runs_columns(const Sweep& sw) {
  std::vector<std::string> cols{"case"};
  for (const auto& c : kDescriptorColumns) cols.push_back(c);
  for (const auto& c : sw.extra_columns) cols.push_back(c);
  cols.push_back("status");
  cols.push_back("error");
  for (const auto& c : metric_column_names()) cols.push_back(c);
  cols.push_back("scenario_sha256");
  return cols;
}

nlohmann::ordered_json sweep_inputs(const Sweep& sw, Shard shard) {
  ordered_json j;
  j["ftcsim"] = {{"version", version()}, {"commit", git_commit()}};
  j["sweep"] = {{"name", sw.name},
                {"file", sw.file},
                {"sha256", sw.sha256},
                {"base_file", sw.base_file},
                {"base_sha256", sw.base_sha256},
                {"sets", sw.sets},
                {"cases_total", sw.case_count}};
  j["shard"] = {{"index", shard.index}, {"count", shard.count}, {"cases", shard_size(sw.case_count, shard)}};
  j["columns"] = runs_columns(sw);
  return j;
}

std::optional<std::vector<std::vector<int>>> named_fault_set(const std::string& name) {
  std::vector<std::vector<int>> none{{}}, single{{0}, {1}, {2}, {3}}, dbl;
  for (const auto& p : kNamedPairs) {
    std::vector<int> failed;
    for (int w = 0; w < 4; ++w)
      if (w != p.active[0] && w != p.active[1]) failed.push_back(w);
    dbl.push_back(failed);
  }
  if (name == "none") return none;
  if (name == "single") return single;
  if (name == "double") return dbl;
  if (name == "all") {
    std::vector<std::vector<int>> all = none;
    all.insert(all.end(), single.begin(), single.end());
    all.insert(all.end(), dbl.begin(), dbl.end());
    return all;
  }
  return std::nullopt;
}

std::string active_pair_name(const std::vector<int>& failed) {
  if (failed.size() != 2) return "";
  for (const auto& p : kNamedPairs) {
    const bool a = std::find(failed.begin(), failed.end(), p.active[0]) != failed.end();
    const bool b = std::find(failed.begin(), failed.end(), p.active[1]) != failed.end();
    if (!a && !b) return p.name;
  }
  return "";
}

GridOverride GridAxis::at(std::size_t i) const {
  if (seed_count == 0) return values[i];
  const std::string t = std::to_string(seed_first + static_cast<std::uint64_t>(i));
  return {"simulation.seed", t, seed_location, t};
}

SweepCase Sweep::case_at(std::size_t i) const {
  SweepCase c;
  c.index = i;
  c.overrides.resize(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
    c.overrides[a] = axes[a].at(i % axes[a].size());
    i /= axes[a].size();
  }
  return c;
}

Sweep load_sweep(const std::string& path, const std::vector<std::string>& sets) {
  const Document doc = Document::load_file(path);
  Sweep sw;
  sw.file = path;
  sw.sha256 = sha256_hex(doc.text());
  sw.sets = sets;
  const YAML::Node& root = doc.root();
  check_keys(doc, root, "", {"name", "base", "grid"});
  if (root["name"].IsDefined()) sw.name = read_string(doc, root["name"], "name");
  const YAML::Node base = root["base"];
  if (!base.IsDefined() || base.IsNull())
    doc.fail("base", root, "missing required key 'base'", "", "a scenario file path or an inline scenario mapping");
  if (base.IsScalar()) {
    const fs::path rel = base.Scalar();
    const fs::path p = rel.is_absolute() ? rel : fs::path(path).parent_path() / rel;
    sw.base_file = p.lexically_normal().string();
    Document bdoc = [&] {
      try {
        return Document::load_file(sw.base_file);
      } catch (const InputError& e) {
        doc.fail("base", base, "cannot use the base scenario", describe(base), std::string("a readable scenario: ") + e.what());
      }
    }();
    sw.base_text = bdoc.text();
    sw.base_source = sw.base_file;
    sw.base_sha256 = sha256_hex(bdoc.text());
  } else if (base.IsMap()) {
    sw.base_text = inline_base_text(doc);
    sw.base_source = path;
    sw.base_prefix = "base";
  } else {
    doc.fail("base", base, "wrong type", describe(base), "a scenario file path or an inline scenario mapping");
  }

  // Each grid key is one axis; the cases are their Cartesian product, the first key outermost.
  std::vector<GridAxis>& axes = sw.axes;
  const YAML::Node grid = root["grid"];
  if (grid.IsDefined()) {
    if (!grid.IsMap())
      doc.fail("grid", grid, grid.IsNull() ? "empty grid" : "wrong type", describe(grid),
               "a mapping of key paths to value lists, or no grid key for the base alone");
    std::vector<std::pair<std::string, YAML::Node>> seen;  // grid keys so far, seed under its full name
    for (auto it = grid.begin(); it != grid.end(); ++it) {
      const std::string k = it->first.Scalar();
      const std::string gk = "grid." + k;
      const YAML::Node v = it->second;
      const std::string full = k == "seed" ? "simulation.seed" : k;
      for (const auto& [other, node] : seen)
        if (key_overlaps(other, full))
          doc.fail(gk, it->first, "overlaps the grid key '" + other + "' (" + loc(path, node) + ")", "'" + k + "'",
                   "grid keys of which none contains another (one would overwrite the other's values)");
      seen.emplace_back(full, it->first);
      for (const auto& s : sets) {
        const std::string sk = s.substr(0, s.find('='));
        if (key_overlaps(sk, k))
          throw InputError("--set " + s + ": " + sk + ": the grid also varies " + k + " (" + loc(path, it->first) +
                           "); change the grid instead");
      }
      if (k == "faults") {
        GridAxis fa;
        fa.values = read_faults_axis(doc, v, gk);
        axes.push_back(std::move(fa));
        continue;
      }
      if (k == "seed" || k == "simulation.seed") {
        axes.push_back(read_seed_axis(doc, v, gk));
        sw.extra_columns.push_back("simulation.seed");
        continue;
      }
      if (!v.IsSequence() || v.size() == 0)
        doc.fail(gk, v, "wrong type", describe(v), "a non-empty list of values for " + k);
      std::vector<GridOverride> axis;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string text = flow_yaml(v[i]);
        axis.push_back({k, text, loc(path, v[i]), v[i].IsScalar() ? v[i].Scalar() : text});
      }
      GridAxis ga;
      ga.values = std::move(axis);
      axes.push_back(std::move(ga));
      if (k != "robot.configuration" && k != "controller.allocation") sw.extra_columns.push_back(k);
    }
  }
  std::size_t total = 1;
  for (const auto& a : axes) {
    if (total > limits::kMaxSweepCases / a.size())
      doc.fail("grid", grid, "too many cases", "more than " + std::to_string(limits::kMaxSweepCases),
               "at most " + std::to_string(limits::kMaxSweepCases) + " cases");
    total *= a.size();
  }
  sw.case_count = total;
  // Every axis value is read now against the base alone, so a malformed value fails before anything runs; a
  // clash that only some combinations have is an invalid row later.
  prepare_case(sw, SweepCase{}, true);
  for (const GridAxis& a : axes)
    for (std::size_t v = 0; v < a.size(); ++v) {
      prepare_case(sw, SweepCase{0, {a.at(v)}}, true);
      if (a.seed_count != 0) break;  // the seeds of a range differ only in value: read one
    }
  return sw;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    // Digits only: stoul alone would take "-3" (as a huge number), " 3" and "+3".
    for (std::size_t i = 0; i < text.size(); ++i)
      if (i != slash && !std::isdigit(static_cast<unsigned char>(text[i]))) throw std::invalid_argument("not a digit");
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t pos = 0;
    s.index = std::stoul(text.substr(0, slash), &pos);
    if (pos != slash) throw std::invalid_argument("index");
    const std::string n = text.substr(slash + 1);
    s.count = std::stoul(n, &pos);
    if (pos != n.size()) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw InputError("--shard: expected I/N with 1 <= I <= N (got '" + text + "')");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw InputError("--shard: expected I/N with 1 <= I <= N (got '" + text + "')");
  return s;
}

std::vector<std::size_t> shard_cases(std::size_t total, Shard s) {
  std::vector<std::size_t> v;
  for (std::size_t i = s.index - 1; i < total; i += s.count) v.push_back(i);
  return v;
}

void run_cases(const Sweep& sw, const SweepOptions& opt, std::size_t first,
               const std::function<void(CaseOutcome&&)>& sink) {
  const std::size_t n_cases = shard_size(sw.case_count, opt.shard);
  const unsigned jobs =
      std::max(1u, std::min<unsigned>(opt.jobs, static_cast<unsigned>(std::max<std::size_t>(n_cases - std::min(first, n_cases), 1))));
  // Outcomes reach the sink in case order through a window of at most `window` cases: a worker does not start
  // a case that far ahead of the oldest unfinished one, so memory does not grow with the sweep.
  const std::size_t window = std::max<std::size_t>(64, 16 * static_cast<std::size_t>(jobs));
  std::mutex m;
  std::condition_variable cv;
  std::map<std::size_t, CaseOutcome> ready;
  std::size_t next = first, emitted = first, done = first;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      std::size_t n;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return error || next >= n_cases || next < emitted + window; });
        if (error || next >= n_cases) return;
        n = next++;
      }
      CaseOutcome out;
      try {
        const SweepCase c = sw.case_at(shard_case(opt.shard, n));
        const Prepared p = prepare_case(sw, c);
        if (!p.run) {
          out = outcome_of(sw, c, p, nullptr);
        } else {
          RunOutputs ro;
          if (opt.per_run_dir) {
            ro.out_dir = (fs::path(*opt.per_run_dir) / "cases" / fmt::format("{:06}", c.index)).string();
            ro.timeseries = opt.timeseries;
          }
          const RunReport rep = execute(*p.run, ro);
          out = outcome_of(sw, c, p, &rep);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        cv.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(m);
      if (error) return;
      ready.emplace(n, std::move(out));
      try {
        for (auto it = ready.begin(); it != ready.end() && it->first == emitted; it = ready.erase(it), ++emitted)
          sink(std::move(it->second));
      } catch (...) {
        error = std::current_exception();
      }
      ++done;
      if (opt.progress) opt.progress(done, n_cases);
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < jobs; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::vector<CaseOutcome> run_sweep(const Sweep& sw, const SweepOptions& opt) {
  std::vector<CaseOutcome> out;
  run_cases(sw, opt, 0, [&](CaseOutcome&& o) { out.push_back(std::move(o)); });
  return out;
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
  const std::vector<std::string> metrics = metric_column_names();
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

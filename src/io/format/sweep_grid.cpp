// Sweep files: the grid's axes, read and checked once, and any case computed from its index.
#include <cctype>
#include <limits>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ftcsim/io/format/sha256.hpp"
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
#include "ftcsim/io/format/sweep_file.hpp"
#include "ftcsim/io/format/text.hpp"
#include "ftcsim/io/format/scenario_io.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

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

// A health or onset of the faults axis: its YAML text (a number, or {uniform: [a, b]}) and its value.
struct AxisNumber {
  std::string yaml;
  NumberOrUniform value;
};

// One value of the faults axis: its YAML text, and the faults that text reads as (without reading it).
GridOverride faults_value(const std::vector<int>& wheels, const AxisNumber& health, const AxisNumber& onset,
                          std::string location, std::string label) {
  std::vector<std::string> items;
  auto faults = std::make_shared<std::vector<FaultSpec>>();
  for (int w : wheels) {
    items.push_back(fmt::format("{{wheel: {}, health: {}, onset: {}}}", w + 1, health.yaml, onset.yaml));
    faults->push_back(step_fault(w, health.value, onset.value));
  }
  return {"faults", "[" + join(items, ", ") + "]", std::move(location), std::move(label), std::move(faults)};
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
      if (!w) doc.fail(k, item[i], "no such wheel", describe(item[i]), "1..4 or front_left, rear_left, rear_right, front_right (or FL, RL, RR, FR)");
      if (std::find(ws.begin(), ws.end(), *w) != ws.end())
        doc.fail(k, item[i], "the same wheel appears twice", describe(item[i]), "each wheel at most once");
      ws.push_back(*w);
    }
    return {ws};
  }
  doc.fail(key, item, "wrong type", describe(item), "a fault set name, a wheel, or a list of wheels");
}

// A list of numbers, or of {uniform: [a, b]} draws; returned as their YAML texts and values.
std::vector<AxisNumber> read_value_list(const Document& doc, const YAML::Node& n, const std::string& key) {
  constexpr const char* kExpected = "a non-empty list of numbers or {uniform: [a, b]}";
  if (!n.IsSequence() || n.size() == 0) doc.fail(key, n, "wrong type", describe(n), kExpected);
  std::vector<AxisNumber> v;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ki = key + "." + std::to_string(i);
    if (n[i].IsMap()) {
      check_keys(doc, n[i], ki, {"uniform"});
      const YAML::Node u = n[i]["uniform"];
      if (!u.IsDefined() || !u.IsSequence() || u.size() != 2) doc.fail(ki + ".uniform", n[i], "wrong type", describe(n[i]), "uniform: [a, b]");
      const double a = read_number(doc, u[0], ki + ".uniform.0"), b = read_number(doc, u[1], ki + ".uniform.1");
      v.push_back({"{uniform: [" + format_number(a) + ", " + format_number(b) + "]}", {0.0, Vec2(a, b)}});
    } else {
      const double x = read_number(doc, n[i], ki);
      v.push_back({format_number(x), {x, std::nullopt}});  // the shortest text that reads back as x
    }
  }
  return v;
}

// The faults axis: sequence of wheel-set items, or {wheels: [...], health: [...], onset: [...]}.
std::vector<GridOverride> read_faults_axis(const Document& doc, const YAML::Node& n, const std::string& key) {
  YAML::Node wheels = n;
  std::vector<AxisNumber> health{{"0", {}}}, onset{{"0", {}}};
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
  bool have_none = false;  // a run without a fault has no health or onset: one case, not one per value
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const std::string ki = wkey + "." + std::to_string(i);
    for (const auto& ws : read_wheel_item(doc, wheels[i], ki)) {
      if (ws.empty()) {
        if (!have_none) axis.push_back(faults_value(ws, health[0], onset[0], loc(doc.source(), wheels[i]), wheel_set_label(ws)));
        have_none = true;
        continue;
      }
      for (const auto& h : health)
        for (const auto& o : onset)
          axis.push_back(faults_value(ws, h, o, loc(doc.source(), wheels[i]), wheel_set_label(ws)));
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
      axis.values.push_back({"simulation.seed", t, where, t, nullptr});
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
  return {"simulation.seed", t, seed_location, t, nullptr};
}

SweepCase Sweep::case_at(std::size_t i) const {
  SweepCase c;
  c.index = i;
  c.overrides.resize(axes.size());
  c.value_index.resize(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
    c.value_index[a] = i % axes[a].size();
    c.overrides[a] = axes[a].at(c.value_index[a]);
    i /= axes[a].size();
  }
  return c;
}

Sweep read_sweep(const std::string& path, const std::vector<std::string>& sets) {
  return read_sweep(Document::load_file(path), path, sets);
}

Sweep read_sweep(const Document& doc, const std::string& path, const std::vector<std::string>& sets) {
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
        return Document::load_file(sw.base_file, true);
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
        axis.push_back({k, text, loc(path, v[i]), v[i].IsScalar() ? v[i].Scalar() : text, nullptr});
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

}  // namespace ftcsim::io

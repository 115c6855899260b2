// Case preparation without YAML: the base is parsed and read once, each axis value once, and a case is the
// base's Scenario with the sections its values change copied in (docs/sweep-format.md, "How a case is
// prepared"). Any failure is redone by the parsing path, which gives the message with its file and line.
#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <variant>
#include <vector>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/format/sha256.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io::detail {

namespace {

// A case's Scenario is the base's with the sections its values change replaced (kScenarioSections).
// In Section order.
using SectionValue = std::variant<std::string, RobotSpec, std::vector<FaultSpec>, ControllerSpec, Trajectory,
                                  std::optional<Pose>, SensorSpec, std::optional<PlantSpec>, SimulationSpec>;

SectionValue get_section(const Scenario& s, int sec) {
  switch (sec) {
    case kName: return SectionValue(std::in_place_index<kName>, s.name);
    case kRobot: return SectionValue(std::in_place_index<kRobot>, s.robot);
    case kFaults: return SectionValue(std::in_place_index<kFaults>, s.faults);
    case kController: return SectionValue(std::in_place_index<kController>, s.controller);
    case kTrajectory: return SectionValue(std::in_place_index<kTrajectory>, s.trajectory);
    case kInitialPose: return SectionValue(std::in_place_index<kInitialPose>, s.initial_pose);
    case kSensors: return SectionValue(std::in_place_index<kSensors>, s.sensors);
    case kPlant: return SectionValue(std::in_place_index<kPlant>, s.plant);
    default: return SectionValue(std::in_place_index<kSimulation>, s.simulation);
  }
}

void set_section(Scenario& s, const SectionValue& v) {
  switch (v.index()) {
    case kName: s.name = std::get<kName>(v); break;
    case kRobot: s.robot = std::get<kRobot>(v); break;
    case kFaults: s.faults = std::get<kFaults>(v); break;
    case kController: s.controller = std::get<kController>(v); break;
    case kTrajectory: s.trajectory = std::get<kTrajectory>(v); break;
    case kInitialPose: s.initial_pose = std::get<kInitialPose>(v); break;
    case kSensors: s.sensors = std::get<kSensors>(v); break;
    case kPlant: s.plant = std::get<kPlant>(v); break;
    default: s.simulation = std::get<kSimulation>(v); break;
  }
}

int section_of(const std::string& key) {
  const std::string top = key.substr(0, key.find('.'));
  for (int s = 0; s < kSections; ++s)
    if (top == kScenarioSections[s]) return s;
  return -1;
}

bool under(const std::string& key, const std::string& k) {
  return key == k || (key.size() > k.size() && key.compare(0, k.size(), k) == 0 && key[k.size()] == '.');
}

}  // namespace

struct CasePlanner {
  struct Axis {
    int section{-1};  // -1: the seed axis, set as a number
    std::vector<SectionValue> values;
  };
  Document base_doc;  // the base text parsed once, --set applied
  Scenario base;
  std::vector<Axis> axes;
  std::vector<std::size_t> section_axes[kSections];  // the (non-seed) axes that change each section
  // Sections changed by more than one axis: read once per combination of their values. The mutex also guards
  // every use of base_doc's nodes from the worker threads (clones, locations): yaml-cpp is not thread-safe.
  mutable std::mutex memo_mutex;
  mutable std::map<std::vector<std::size_t>, std::optional<SectionValue>> memo[kSections];
};

namespace {

// The base text parsed, --set applied; each thread that reads values has its own (yaml-cpp is not thread-safe).
Document parse_base(const Sweep& sw) {
  // The base text was checked (limits, duplicate keys) when the sweep was loaded: parse it only.
  Document doc = Document::load_text(sw.base_text, sw.base_source, Document::kChecked);
  for (const auto& s : sw.sets) doc.apply_set(s, sw.base_prefix);
  return doc;
}

// The Scenario of `doc` with the overrides applied to it in place (p.run stays empty; whether it plans is
// decided per case); with `section` (>= 0), only that section is read, the rest left at its defaults. A failure
// is redone by parsing, for its message, and `applied` is false: doc may then hold part of the overrides.
Prepared read_applied(const Sweep& sw, Document& doc, const std::vector<GridOverride>& ovs, bool strict, bool& applied,
                      int section = -1) {
  applied = true;
  try {
    for (const auto& o : ovs) doc.apply_value(join_key(sw.base_prefix, o.key), o.yaml, o.location);
    YAML::Node node = doc.root();
    if (!sw.base_prefix.empty()) node.reset(doc.root()[sw.base_prefix]);
    Prepared p;
    p.scenario = section < 0 ? read_scenario(doc, node, sw.base_prefix)
                             : read_scenario_section(doc, node, sw.base_prefix, static_cast<Section>(section));
    return p;
  } catch (const InputError&) {
    applied = false;
    return prepare_case_parsed(sw, SweepCase{0, ovs, {}}, strict);
  }
}

std::uint64_t seed_value(const GridAxis& a, std::size_t i) {
  return a.seed_count != 0 ? a.seed_first + static_cast<std::uint64_t>(i) : std::stoull(a.values[i].yaml);
}

// The section `sec` of a case whose values change it on more than one axis; nullopt when they clash.
std::optional<SectionValue> combined_section(const Sweep& sw, const CasePlanner& pl, int sec, const SweepCase& c) {
  std::vector<std::size_t> key;
  for (std::size_t a : pl.section_axes[sec]) key.push_back(c.value_index[a]);
  std::lock_guard<std::mutex> lock(pl.memo_mutex);  // also serialises the clones: misses are rare
  auto& memo = pl.memo[sec];
  if (const auto it = memo.find(key); it != memo.end()) return it->second;
  std::optional<SectionValue> v;
  try {
    Document doc = pl.base_doc.clone();
    for (std::size_t a : pl.section_axes[sec]) {
      const GridOverride o = sw.axes[a].at(c.value_index[a]);
      doc.apply_value(join_key(sw.base_prefix, o.key), o.yaml, o.location);
    }
    YAML::Node node = doc.root();
    if (!sw.base_prefix.empty()) node.reset(doc.root()[sw.base_prefix]);
    v = get_section(read_scenario(doc, node, sw.base_prefix), sec);
  } catch (const InputError&) {
  }
  if (memo.size() < kMaxSectionMemo) memo.emplace(std::move(key), v);
  return v;
}

}  // namespace

namespace {

// Every axis value read against the base alone, in value order (a seed axis: its first value only, as seeds
// differ only in value; a generated faults value: as it was made, with no YAML). On `jobs` threads, each with
// its own parse of the base; the error thrown is the one the first bad value in that order gives, as on one.
void read_axis_values(const Sweep& sw, CasePlanner& pl, unsigned jobs) {
  struct Task {
    std::size_t axis, value;
  };
  std::vector<Task> tasks;
  for (std::size_t ai = 0; ai < sw.axes.size(); ++ai) {
    CasePlanner::Axis ax;
    if (sw.axes[ai].at(0).key != "simulation.seed") ax.section = section_of(sw.axes[ai].at(0).key);
    const std::size_t n = ax.section < 0 ? 1 : sw.axes[ai].size();
    ax.values.resize(ax.section < 0 ? 0 : n);
    for (std::size_t v = 0; v < n; ++v) {
      const GridAxis& ga = sw.axes[ai];
      if (ga.seed_count == 0 && ga.values[v].faults)  // a faults-axis value, read as it was made
        ax.values[v] = SectionValue(std::in_place_index<kFaults>, *ga.values[v].faults);
      else
        tasks.push_back({ai, v});
    }
    if (ax.section >= 0) pl.section_axes[ax.section].push_back(ai);
    pl.axes.push_back(std::move(ax));
  }
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0}, first_error{tasks.size()};
  const auto work = [&](const Document& base_doc) {
    // The base with values of one key applied in turn, each replacing the one before: a clone per
    // kSweepValuesPerClone values, not per value (the clones were a fifth of a sweep's start).
    std::optional<Document> doc;
    std::optional<std::string> doc_key;  // the key of the values doc has had; none: a fresh clone first
    std::size_t doc_values = 0;
    for (std::size_t t; (t = next.fetch_add(1)) < first_error.load();) {  // later than a failure: not needed
      try {
        CasePlanner::Axis& ax = pl.axes[tasks[t].axis];
        const GridOverride o = sw.axes[tasks[t].axis].at(tasks[t].value);
        if (doc_key != o.key || doc_values == limits::kSweepValuesPerClone) {
          doc_key.reset();
          doc.emplace(base_doc.clone());
          doc_key = o.key;
          doc_values = 0;
        }
        ++doc_values;
        bool applied = true;
        const Prepared p = read_applied(sw, *doc, {o}, true, applied, ax.section);
        if (!applied) doc_key.reset();  // part of the value may be in doc
        if (ax.section >= 0) ax.values[tasks[t].value] = get_section(*p.scenario, ax.section);
      } catch (...) {
        doc_key.reset();
        errors[t] = std::current_exception();
        for (std::size_t e = first_error.load(); t < e && !first_error.compare_exchange_weak(e, t);) {
        }
      }
    }
  };
  const std::size_t threads =
      std::clamp<std::size_t>(tasks.size() / limits::kSweepValuesPerThread, 1, std::max(1u, jobs));
  std::vector<std::thread> pool;
  pool.reserve(threads);  // push_back cannot throw with a thread started
  std::vector<std::exception_ptr> thread_errors(threads);
  for (std::size_t i = 1; i < threads; ++i) {
    try {
      pool.push_back(worker_thread([&, i] {
        try {
          work(parse_base(sw));
        } catch (...) {  // the parse itself (this thread parsed the same text): out of memory, say
          thread_errors[i] = std::current_exception();
          next.store(tasks.size());
        }
      }));
    } catch (const std::system_error&) {  // no more threads: the ones started read the rest
      break;
    }
  }
  work(pl.base_doc);
  for (auto& th : pool) th.join();
  if (first_error.load() < tasks.size()) std::rethrow_exception(errors[first_error.load()]);
  for (const auto& e : thread_errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

void plan_sweep(Sweep& sw, unsigned jobs) {
  auto pl = std::make_shared<CasePlanner>();
  pl->base_doc = parse_base(sw);
  // Every axis value is read now against the base alone, so a malformed value fails before anything runs; a
  // clash that only some combinations have is an invalid row later.
  bool applied = true;
  pl->base = *read_applied(sw, pl->base_doc, {}, true, applied).scenario;  // no overrides: base_doc unchanged
  read_axis_values(sw, *pl, jobs);
  // A seed axis over cases that draw nothing from the seed: every seed gives the same result. A case can draw
  // only through sensors (noise) or a drawn onset or health, from the base or a sensors or faults value.
  const auto random = [](const Scenario& s) {
    return s.sensors.present || std::any_of(s.faults.begin(), s.faults.end(), [](const FaultSpec& f) {
             return f.onset_uniform_s || f.health_uniform;
           });
  };
  bool can_draw = random(pl->base);
  for (const auto& ax : pl->axes)
    for (const auto& v : ax.values) {
      if (v.index() == kSensors) can_draw = can_draw || std::get<kSensors>(v).present;
      if (v.index() == kFaults)
        for (const FaultSpec& f : std::get<kFaults>(v)) can_draw = can_draw || f.onset_uniform_s || f.health_uniform;
    }
  for (std::size_t ai = 0; ai < sw.axes.size(); ++ai)
    if (pl->axes[ai].section < 0 && !can_draw)
      sw.warnings.push_back(sw.axes[ai].at(0).location + ": simulation.seed: no case draws anything from the seed (no "
                            "sensors section, no onset or health {uniform: [a, b]}), so all " +
                            std::to_string(sw.axes[ai].size()) + " seeds give the same result");
  // The plant columns: a case can be dynamic only through the base or a plant-section value.
  const auto dynamic = [](const std::optional<PlantSpec>& p) { return p && p->type == PlantType::dynamic; };
  sw.plant_columns = dynamic(pl->base.plant);
  for (const auto& ax : pl->axes)
    for (const auto& v : ax.values)
      if (v.index() == kPlant && dynamic(std::get<kPlant>(v))) sw.plant_columns = true;
  // The files the cases read: the base's and every axis value's (each was read above).
  const auto note = [&sw](const Trajectory& t) {
    if (const auto* s = std::get_if<Sampled>(&t); s && s->table && !s->table->source.empty())
      sw.files_read[s->table->source] = s->table->source_sha256;
  };
  note(pl->base.trajectory);
  for (const auto& ax : pl->axes)
    for (const auto& v : ax.values)
      if (v.index() == kTrajectory) note(std::get<kTrajectory>(v));
  sw.planner = std::move(pl);
}

Prepared prepare_case(const Sweep& sw, const SweepCase& c, CaseMemo* memo) {
  const CasePlanner* pl = sw.planner.get();
  if (!pl || c.value_index.size() != sw.axes.size()) return prepare_case_parsed(sw, c);
  Scenario s = pl->base;
  for (int sec = 0; sec < kSections; ++sec) {
    const auto& ax = pl->section_axes[sec];
    if (ax.size() == 1) {
      set_section(s, pl->axes[ax[0]].values[c.value_index[ax[0]]]);
    } else if (ax.size() > 1) {
      const auto v = combined_section(sw, *pl, sec, c);
      if (!v) return prepare_case_parsed(sw, c);
      set_section(s, *v);
    }
  }
  for (std::size_t a = 0; a < sw.axes.size(); ++a)
    if (pl->axes[a].section < 0) {
      s.simulation.seed = seed_value(sw.axes[a], c.value_index[a]);
    }
  Prepared p;
  p.run.emplace();
  PreparedRun& r = *p.run;
  std::vector<std::size_t> memo_key;
  const bool draws = std::any_of(s.faults.begin(), s.faults.end(), [](const FaultSpec& f) { return f.onset_uniform_s || f.health_uniform; });
  if (memo && !draws)
    for (std::size_t a = 0; a < sw.axes.size(); ++a)
      if (pl->axes[a].section >= 0) memo_key.push_back(c.value_index[a]);
  bool yaml_done = false;
  if (memo && !draws && memo->model && memo->key == memo_key) {
    const std::string before = resolved_seed_line(memo->model->seed);
    r.model = *memo->model;
    r.model.seed = s.simulation.seed.value_or(0);  // as make_model sets it
    const std::size_t at = memo->resolved_yaml.find(before);
    if (at != std::string::npos && memo->resolved_yaml.find(before, at + 1) == std::string::npos) {
      r.resolved_yaml = memo->resolved_yaml;
      r.resolved_yaml.replace(at, before.size(), resolved_seed_line(r.model.seed));
      yaml_done = true;
    }
  } else {
    try {
      r.model = make_model(s, memo ? &memo->phases : nullptr);
    } catch (const ScenarioError&) {
      return prepare_case_parsed(sw, c);
    }
    if (memo) {
      memo->model.reset();
      if (!draws) {
        memo->key = std::move(memo_key);
        memo->model = r.model;
      }
    }
  }
  r.file = pl->base_doc.source();
  r.scenario = s;
  if (!yaml_done) r.resolved_yaml = resolved_yaml(r.scenario, r.model);
  if (memo && memo->model) {
    memo->model->seed = r.model.seed;  // the seed line memo->resolved_yaml holds
    memo->resolved_yaml = r.resolved_yaml;
  }
  r.sha256 = sha256_hex(r.resolved_yaml);
  for (const auto& w : r.model.warnings) {
    const std::string key = join_key(sw.base_prefix, field_key(w.field));
    std::string where;  // as Document::where: the last value whose key holds this one, else the base file
    for (auto it = c.overrides.rbegin(); it != c.overrides.rend() && where.empty(); ++it)
      if (under(key, join_key(sw.base_prefix, it->key))) where = it->location;
    if (where.empty()) {
      std::lock_guard<std::mutex> lock(pl->memo_mutex);
      where = pl->base_doc.where(key);
    }
    r.warnings.push_back(where + ": " + key + ": " + warning_message(w));
  }
  p.scenario = std::move(s);
  return p;
}

}  // namespace ftcsim::io::detail

namespace ftcsim::io {

Sweep load_sweep(const std::string& path, const std::vector<std::string>& sets, unsigned jobs) {
  return load_sweep(Document::load_file(path), path, sets, jobs);
}

Sweep load_sweep(const Document& doc, const std::string& path, const std::vector<std::string>& sets, unsigned jobs) {
  Sweep sw = read_sweep(doc, path, sets);
  detail::plan_sweep(sw, jobs);
  return sw;
}

}  // namespace ftcsim::io

#include "ftcsim/io/output/outputs.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ftcsim/core/detection.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/output/version.hpp"

namespace ftcsim::io {

namespace {

constexpr const char* kComponents[kErrorComponents] = {"x", "y", "psi", "pos", "pose"};
constexpr const char* kUnits[kErrorComponents] = {"m", "m", "rad", "m", "m"};
constexpr const char* kStatNames[5] = {"rms", "mean", "max_abs", "final", "steady_state"};

const ErrorVec& stat(const ErrorStats& m, int i) {
  switch (i) {
    case 0: return m.rms;
    case 1: return m.mean;
    case 2: return m.max_abs;
    case 3: return m.final;
    default: return m.steady_state;
  }
}


std::string health_text(const Vec4& l) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    if (l(i) != 1.0) s += (s.empty() ? "" : ", ") + std::string(kWheelNames[i]) + " " + format_number(l(i));
  return s.empty() ? "healthy" : s;
}

int min_rank(const Model& model) {
  int r = 3;
  for (const auto& ph : model.phases) r = std::min(r, ph.allocation_rank);
  return r;
}

}  // namespace

void append_csv_field(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string csv_field(const std::string& s) {
  std::string o;
  append_csv_field(o, s);
  return o;
}

namespace {
bool line_of_sight_used(const Model& model) {
  for (const auto& ph : model.phases)
    if (ph.line_of_sight) return true;
  return false;
}
double wls_mean_iterations(const RunResult& r) {
  return r.wls_solves > 0 ? static_cast<double>(r.wls_iterations) / static_cast<double>(r.wls_solves) : 0.0;
}

// What the metric columns are computed from, once per run.
struct MetricInputs {
  const RunReport& r;
  DetectionScore det;
  bool dyn;  // the health ran per sample: the ranks and LOS come from what the run did
  bool est;  // health estimated: the detection columns have values
};
// One column's value: a number, an integer, text, or empty; written as text only where it is placed.
struct Cell {
  enum class Kind { empty, number, integer, text } kind{Kind::empty};
  double number{0};
  long long integer{0};
  std::string text;
  static Cell of(double v) { return {Kind::number, v, 0, {}}; }
  static Cell count(long long v) { return {Kind::integer, 0, v, {}}; }
  static Cell opt(double v) { return std::isnan(v) ? Cell{} : of(v); }  // NaN: no value
  static Cell words(std::string t) { return {Kind::text, 0, 0, std::move(t)}; }
  void append_to(std::string& out) const {
    switch (kind) {
      case Kind::empty: break;
      case Kind::number: append_number(out, number); break;
      case Kind::integer: {
        char buf[24];
        out.append(buf, std::to_chars(buf, buf + sizeof buf, integer).ptr);  // as std::to_string
        break;
      }
      case Kind::text: out += text; break;
    }
  }
};
using MetricValue = Cell (*)(const MetricInputs&, int arg);
struct MetricColumn {
  std::string name;
  MetricValue value;
  int arg;  // the statistic, component or wheel the column is of
};

// The metric columns of runs.csv and summary.csv: each name beside its value, in column order.
std::vector<MetricColumn> make_metric_columns() {
  std::vector<MetricColumn> cols;
  auto add = [&](std::string name, MetricValue v, int arg = 0) { cols.push_back({std::move(name), v, arg}); };
  for (int s = 0; s < 5; ++s)
    for (int c = 0; c < kErrorComponents; ++c)
      add(fmt::format("{}_{}_{}", kStatNames[s], kComponents[c], kUnits[c]),
          [](const MetricInputs& in, int sc) {
            return Cell::of(stat(in.r.result.metrics, sc / kErrorComponents)(sc % kErrorComponents));
          },
          s * kErrorComponents + c);
  for (int w = 0; w < 4; ++w)
    add(fmt::format("peak_qdot_{}_rad_s", kWheelNames[w]),
        [](const MetricInputs& in, int i) { return Cell::of(in.r.result.actuation.peak_commanded_rad_s(i)); }, w);
  add("min_allocation_rank", [](const MetricInputs& in, int) {
    return Cell::count(in.dyn ? in.r.result.fdi.min_allocation_rank : min_rank(*in.r.model));
  });
  add("line_of_sight_used", [](const MetricInputs& in, int) {
    return Cell::words((in.dyn ? in.r.result.fdi.line_of_sight_used : line_of_sight_used(*in.r.model)) ? "true" : "false");
  });
  for (int w = 0; w < 4; ++w)
    add(fmt::format("peak_delivered_{}_rad_s", kWheelNames[w]),
        [](const MetricInputs& in, int i) { return Cell::of(in.r.result.actuation.peak_delivered_rad_s(i)); }, w);
  for (int w = 0; w < 4; ++w)
    add(fmt::format("saturated_time_{}_s", kWheelNames[w]),
        [](const MetricInputs& in, int i) { return Cell::of(in.r.result.actuation.saturated_time_s(i)); }, w);
  for (int w = 0; w < 4; ++w)
    add(fmt::format("rate_limited_time_{}_s", kWheelNames[w]),
        [](const MetricInputs& in, int i) { return Cell::of(in.r.result.actuation.rate_limited_time_s(i)); }, w);
  add("twist_shortfall_rms", [](const MetricInputs& in, int) { return Cell::of(in.r.result.actuation.shortfall_rms); });
  add("twist_shortfall_max", [](const MetricInputs& in, int) { return Cell::of(in.r.result.actuation.shortfall_max); });
  for (const auto& [name, c] : {std::pair{"twist_shortfall_rms_u_m_s", 0}, std::pair{"twist_shortfall_rms_v_m_s", 1},
                                std::pair{"twist_shortfall_rms_r_rad_s", 2}})
    add(name, [](const MetricInputs& in, int i) { return Cell::of(in.r.result.actuation.shortfall_rms_components(i)); }, c);
  add("allocation_fallbacks", [](const MetricInputs& in, int) { return Cell::count(in.r.result.allocation_fallbacks); });
  add("wls_mean_iterations", [](const MetricInputs& in, int) { return Cell::of(wls_mean_iterations(in.r.result)); });
  // Fault detection: empty unless the health is estimated (or, for the onset speed, the health stage ran).
  add("fdi_alarms", [](const MetricInputs& in, int) { return in.est ? Cell::count(in.r.result.alarm_count) : Cell{}; });
  add("fdi_detections", [](const MetricInputs& in, int) { return in.est ? Cell::count(in.det.detections) : Cell{}; });
  add("fdi_missed", [](const MetricInputs& in, int) { return in.est ? Cell::count(in.det.missed) : Cell{}; });
  add("fdi_false_alarms",
      [](const MetricInputs& in, int) { return in.est ? Cell::count(in.r.result.fdi.false_alarm_count) : Cell{}; });
  add("detection_delay_max_s", [](const MetricInputs& in, int) { return in.est ? Cell::opt(in.det.delay_max_s) : Cell{}; });
  add("detection_delay_mean_s", [](const MetricInputs& in, int) { return in.est ? Cell::opt(in.det.delay_mean_s) : Cell{}; });
  add("estimate_error_1s_max",
      [](const MetricInputs& in, int) { return in.est ? Cell::opt(in.det.estimate_error_check_max) : Cell{}; });
  add("estimate_error_final_max",
      [](const MetricInputs& in, int) { return in.est ? Cell::opt(in.det.estimate_error_final_max) : Cell{}; });
  add("onset_speed_min_rad_s", [](const MetricInputs& in, int) { return Cell::opt(in.det.onset_speed_min_rad_s); });
  // The fault values in effect (drawn from the seed where the scenario asks), ;-joined per event.
  add("fault_onsets_s", [](const MetricInputs& in, int) {
    std::string onsets;
    for (const FaultEvent& e : in.r.model->events) {
      if (!onsets.empty()) onsets += ';';
      append_number(onsets, e.spec.onset_s);
    }
    return Cell::words(std::move(onsets));
  });
  add("fault_healths", [](const MetricInputs& in, int) {
    std::string healths;
    for (const FaultEvent& e : in.r.model->events) {
      if (!healths.empty()) healths += ';';
      if (e.spec.kind == FaultKind::step || e.spec.kind == FaultKind::ramp || e.spec.kind == FaultKind::intermittent)
        append_number(healths, e.spec.health);
      else
        healths += to_string(e.spec.kind);
    }
    return Cell::words(std::move(healths));
  });
  return cols;
}

const std::vector<MetricColumn>& metric_table() {
  static const std::vector<MetricColumn> cols = make_metric_columns();
  return cols;
}

// The dynamic plant's per-wheel figures: runs.jsonl's plant.wheels keys and, with the wheel's name inserted
// before the unit, runs.csv's columns (slip_rms_front_left_m_s).
struct PlantWheelFigure {
  const char* key;   // in runs.jsonl
  const char* stem;  // of the column
  const char* unit;
  const Vec4 DynamicStats::*value;
};
constexpr PlantWheelFigure kPlantWheelFigures[] = {
    {"slip_rms_m_s", "slip_rms", "m_s", &DynamicStats::slip_rms_m_s},
    {"slipping_time_s", "slipping_time", "s", &DynamicStats::slipping_time_s},
    {"peak_torque_Nm", "peak_torque", "Nm", &DynamicStats::peak_torque_Nm},
    {"torque_limited_time_s", "torque_limited_time", "s", &DynamicStats::torque_limited_time_s},
    {"energy_J", "energy", "J", &DynamicStats::energy_J},
};
}  // namespace

const std::vector<std::string>& plant_column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kPlantWheelFigures)
      for (int w = 0; w < 4; ++w) n.push_back(fmt::format("{}_{}_{}", f.stem, kWheelNames[w], f.unit));
    n.insert(n.end(), {"energy_total_J", "newton_mean_iterations", "plant_unconverged_steps"});
    return n;
  }();
  return names;
}

std::vector<std::string> plant_values(const RunReport& r) {
  std::vector<std::string> out;
  out.reserve(plant_column_names().size());
  if (!r.result.dynamic_plant) {
    out.resize(plant_column_names().size());  // a kinematic case in a sweep that also has dynamic ones
    return out;
  }
  const DynamicStats& d = r.result.dynamics;
  for (const auto& f : kPlantWheelFigures)
    for (int w = 0; w < 4; ++w) out.push_back(format_number((d.*f.value)(w)));
  out.push_back(format_number(d.energy_J.sum()));
  out.push_back(format_number(d.newton_mean_iterations));
  out.push_back(std::to_string(d.unconverged_steps));
  return out;
}

void append_plant_values(const RunReport& r, std::string& row) {
  if (!r.result.dynamic_plant) {
    row.append(plant_column_names().size(), ',');
    return;
  }
  const DynamicStats& d = r.result.dynamics;
  for (const auto& f : kPlantWheelFigures)
    for (int w = 0; w < 4; ++w) {
      row += ',';
      append_number(row, (d.*f.value)(w));
    }
  row += ',';
  append_number(row, d.energy_J.sum());
  row += ',';
  append_number(row, d.newton_mean_iterations);
  row += ',';
  row += std::to_string(d.unconverged_steps);
}

const std::vector<std::string>& metric_column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : metric_table()) n.push_back(c.name);
    return n;
  }();
  return names;
}

std::vector<std::pair<std::string, std::string>> metric_columns(const RunReport& r) {
  const auto& names = metric_column_names();
  std::vector<std::string> values = metric_values(r);
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < values.size(); ++i) out.emplace_back(names[i], std::move(values[i]));
  if (r.result.dynamic_plant) {
    std::vector<std::string> pv = plant_values(r);
    for (std::size_t i = 0; i < pv.size(); ++i) out.emplace_back(plant_column_names()[i], std::move(pv[i]));
  }
  return out;
}

std::vector<std::string> metric_values(const RunReport& r) {
  const MetricInputs in{r, score_detection(*r.model, r.result), r.result.dynamic_health, r.result.fdi.active};
  std::vector<std::string> out;
  out.reserve(metric_table().size());
  for (const auto& c : metric_table()) c.value(in, c.arg).append_to(out.emplace_back());
  return out;
}

void append_metric_values(const RunReport& r, std::string& row) {
  const MetricInputs in{r, score_detection(*r.model, r.result), r.result.dynamic_health, r.result.fdi.active};
  for (const auto& c : metric_table()) {
    row += ',';
    c.value(in, c.arg).append_to(row);
  }
}

namespace {
template <class W>
void write_vec4(W& w, const Vec4& v) {
  w.begin_array();
  for (int i = 0; i < 4; ++i) w.value(v(i) + 0.0);  // no -0
  w.end_array();
}
template <class W>
void write_opt(W& w, double v) {
  if (std::isnan(v))
    w.value(nullptr);
  else
    w.value(v);
}

// The health stage: mode, sensors, and what the detector did, classified against the true events. Written
// straight into the writer: a tree per case cost a tenth of a sweep's time.
template <class W>
void write_health_stage(W& w, const RunReport& r) {
  const Model& model = *r.model;
  const FdiLog& log = r.result.fdi;
  const DetectionScore score = score_detection(model, r.result);
  w.begin_object();
  w.key("health").value(to_string(model.health_mode));
  w.key("seed").value(model.seed);
  w.key("sensors");
  if (model.sensors.present) {
    w.begin_object().key("encoder_noise_rad_s").value(model.sensors.encoder_noise_rad_s).key("encoder_ticks_per_revolution");
    if (model.sensors.encoder_ticks_per_rev > 0)
      w.value(static_cast<std::int64_t>(model.sensors.encoder_ticks_per_rev));
    else
      w.value(nullptr);
    w.key("encoder_sigma_rad_s").value(model.encoder_sigma_rad_s);
    w.key("pose_noise_m").value(model.sensors.pose_noise_m);
    w.key("pose_noise_rad").value(model.sensors.pose_noise_rad);
    if (model.stages.current_sensor) w.key("current_noise_Nm").value(model.current_sigma_Nm);  // dynamic plant only
    w.end_object();
  } else {
    w.value(nullptr);
  }
  if (model.health_mode == HealthMode::estimated && !model.stages.dynamic_plant) {  // the speed residual's window
    w.key("fdi_window_s").value(static_cast<double>(model.fdi_window_steps) * model.dt_s);
    w.key("fdi_residual_sigma_rad_s").value(model.fdi_sigma_rad_s);
  }
  w.key("reconfigurations").value(log.reconfigurations);
  w.key("events").begin_array();
  for (std::size_t i = 0; i < model.events.size(); ++i) {
    const FaultEvent& e = model.events[i];
    w.begin_object()
        .key("event").value(i)
        .key("wheel").value(e.spec.wheel + 1)
        .key("wheel_name").value(kWheelNames[e.spec.wheel])
        .key("type").value(to_string(e.spec.kind))
        .key("onset_s").value(e.spec.onset_s)
        .key("speed_at_onset_rad_s");
    write_opt(w, log.onset_speed_rad_s[i]);
    if (log.active) {
      const EventScore& es = score.events[i];
      w.key("detected").value(es.detected);
      w.key("detected_at_s");
      write_opt(w, es.detected_at_s);
      w.key("delay_s");
      write_opt(w, es.delay_s);
      w.key("missed").value(es.missed);
      w.key("lambda_hat_at_1s");
      write_opt(w, log.estimate_at_check[i]);
      w.key("lambda_at_1s");
      write_opt(w, log.lambda_at_check[i]);
    }
    w.end_object();
  }
  w.end_array();
  if (log.active) {
    w.key("alarms").value(r.result.alarm_count);
    w.key("detections").value(score.detections);
    w.key("missed").value(score.missed);
    w.key("false_alarms").begin_object().key("count").value(log.false_alarm_count).key("times_s").begin_array();
    for (const auto& a : log.false_alarms) w.value(static_cast<double>(a.k) * model.dt_s);
    w.end_array().key("wheels").begin_array();
    for (const auto& a : log.false_alarms) w.value(a.wheel + 1);
    w.end_array().key("times_listed").value(log.false_alarms.size()).end_object();
    w.key("repeat_alarms").value(log.repeat_alarms);
    w.key("rejected_updates").value(r.result.rejected_updates);
    Vec4 err;
    for (int i = 0; i < kWheels; ++i) err(i) = std::abs(r.result.lambda_hat(i) - r.result.lambda_final(i));
    w.key("final").begin_object().key("lambda_hat");
    write_vec4(w, r.result.lambda_hat);
    w.key("health_known");
    write_vec4(w, r.result.Hhat_final);
    w.key("health");
    write_vec4(w, r.result.lambda_final);
    w.key("lambda_hat_error");
    write_vec4(w, err);
    w.end_object();
  }
  w.end_object();
}
}  // namespace

template <class W>
void write_run_figures(W& w, const RunReport& r) {
  const ActuationStats& a = r.result.actuation;
  w.key("metrics").begin_object();
  for (int s = 0; s < 5; ++s) {
    w.key(kStatNames[s]).begin_object();
    for (int c = 0; c < kErrorComponents; ++c) w.key(kComponents[c]).value(stat(r.result.metrics, s)(c));
    w.end_object();
  }
  w.end_object();
  w.key("peak_wheel_speed_rad_s").begin_object();
  for (int i = 0; i < 4; ++i) w.key(kWheelNames[i]).value(a.peak_commanded_rad_s(i));
  w.end_object();
  w.key("wheels").begin_object();
  for (int i = 0; i < 4; ++i)
    w.key(kWheelNames[i])
        .begin_object()
        .key("peak_commanded_rad_s").value(a.peak_commanded_rad_s(i))
        .key("peak_delivered_rad_s").value(a.peak_delivered_rad_s(i))
        .key("saturated_time_s").value(a.saturated_time_s(i))
        .key("rate_limited_time_s").value(a.rate_limited_time_s(i))
        .end_object();
  w.end_object();
  w.key("twist_shortfall")
      .begin_object()
      .key("rms").value(a.shortfall_rms)
      .key("max").value(a.shortfall_max)
      .key("rms_u_m_s").value(a.shortfall_rms_components(0))
      .key("rms_v_m_s").value(a.shortfall_rms_components(1))
      .key("rms_r_rad_s").value(a.shortfall_rms_components(2))
      .end_object();
  const Scenario& s = *r.scenario;
  w.key("allocator").begin_object().key("method").value(to_string(s.controller.allocation)).key("desaturation");
  if (limit_aware(s.controller.allocation))
    w.value(nullptr);
  else
    w.value(to_string(s.controller.desaturation));
  w.key("fallbacks").value(r.result.allocation_fallbacks)
      .key("wls_solves").value(r.result.wls_solves)
      .key("wls_mean_iterations").value(wls_mean_iterations(r.result))
      .end_object();
  const bool dyn = r.result.dynamic_health;
  w.key("min_allocation_rank").value(dyn ? r.result.fdi.min_allocation_rank : min_rank(*r.model));
  w.key("line_of_sight_used").value(dyn ? r.result.fdi.line_of_sight_used : line_of_sight_used(*r.model));
  if (dyn) {
    w.key("health_stage");
    write_health_stage(w, r);
  }
  if (r.result.dynamic_plant) {
    const DynamicStats& d = r.result.dynamics;
    w.key("dynamic_plant").begin_object().key("type").value("dynamic").key("motor_period_s").value(r.model->dyn.period_s);
    w.key("wheels").begin_object();
    for (int i = 0; i < 4; ++i) {
      w.key(kWheelNames[i]).begin_object();
      for (const auto& f : kPlantWheelFigures) w.key(f.key).value((d.*f.value)(i));
      w.end_object();
    }
    w.end_object();
    w.key("energy_J").value(d.energy_J.sum())
        .key("newton_mean_iterations").value(d.newton_mean_iterations)
        .key("unconverged_steps").value(d.unconverged_steps)
        .end_object();
  }
}
template void write_run_figures<JsonText>(JsonText&, const RunReport&);

// Written beside write_run_figures and write_health_stage, from the same names: a key added there and not here is
// refused by merge, which the merge tests of every kind of run catch.
const nlohmann::ordered_json& run_figure_schema() {
  using nlohmann::ordered_json;
  static const ordered_json schema = [] {
    const ordered_json leaf;  // null: a number, string, bool, null or list of those
    ordered_json j;
    ordered_json stats;
    for (const char* s : kStatNames)
      for (const char* c : kComponents) stats[s][c] = leaf;
    j["metrics"] = stats;
    ordered_json per_wheel, wheels;
    for (const std::string_view wv : kWheelNames) {
      const std::string w(wv);
      per_wheel[w] = leaf;
      for (const char* k : {"peak_commanded_rad_s", "peak_delivered_rad_s", "saturated_time_s", "rate_limited_time_s"})
        wheels[w][k] = leaf;
    }
    j["peak_wheel_speed_rad_s"] = per_wheel;
    j["wheels"] = wheels;
    for (const char* k : {"rms", "max", "rms_u_m_s", "rms_v_m_s", "rms_r_rad_s"}) j["twist_shortfall"][k] = leaf;
    for (const char* k : {"method", "desaturation", "fallbacks", "wls_solves", "wls_mean_iterations"}) j["allocator"][k] = leaf;
    j["min_allocation_rank"] = leaf;
    j["line_of_sight_used"] = leaf;
    ordered_json hs;
    for (const char* k : {"health", "seed", "reconfigurations", "alarms", "detections", "missed", "repeat_alarms", "rejected_updates",
                          "fdi_window_s", "fdi_residual_sigma_rad_s"})
      hs[k] = leaf;
    for (const char* k : {"encoder_noise_rad_s", "encoder_ticks_per_revolution", "encoder_sigma_rad_s", "pose_noise_m", "pose_noise_rad",
                          "current_noise_Nm"})
      hs["sensors"][k] = leaf;
    ordered_json ev;
    for (const char* k : {"event", "wheel", "wheel_name", "type", "onset_s", "speed_at_onset_rad_s", "detected", "detected_at_s",
                          "delay_s", "missed", "lambda_hat_at_1s", "lambda_at_1s"})
      ev[k] = leaf;
    hs["events"] = ordered_json::array({ev});
    for (const char* k : {"count", "times_s", "wheels", "times_listed"}) hs["false_alarms"][k] = leaf;
    for (const char* k : {"lambda_hat", "health_known", "health", "lambda_hat_error"}) hs["final"][k] = leaf;
    j["health_stage"] = hs;
    ordered_json pl;
    for (const char* k : {"type", "motor_period_s", "energy_J", "newton_mean_iterations", "unconverged_steps"}) pl[k] = leaf;
    for (const std::string_view wv : kWheelNames)
      for (const auto& f : kPlantWheelFigures) pl["wheels"][std::string(wv)][f.key] = leaf;
    j["dynamic_plant"] = pl;
    return j;
  }();
  return schema;
}

const std::vector<std::string>& run_figure_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& [key, value] : run_figure_schema().items()) k.push_back(key);
    return k;
  }();
  return keys;
}

namespace {
// The first key under `path` that `schema` does not have, or "" (lists are checked element by element).
std::string unknown_key(const nlohmann::ordered_json& value, const nlohmann::ordered_json& schema, const std::string& path) {
  if (schema.is_null()) {
    if (value.is_object()) return path + "." + (value.empty() ? std::string("{}") : value.begin().key());
    if (value.is_array())
      for (const auto& v : value)
        if (v.is_object() || v.is_array()) return path + ".#";
    return "";
  }
  if (schema.is_array()) {
    if (!value.is_array()) return value.is_null() ? "" : path;
    for (const auto& v : value)
      if (std::string u = unknown_key(v, schema[0], path + ".#"); !u.empty()) return u;
    return "";
  }
  if (!value.is_object()) return value.is_null() ? "" : path;
  for (const auto& [key, v] : value.items()) {
    const auto it = schema.find(key);
    if (it == schema.end()) return path + "." + key;
    if (std::string u = unknown_key(v, *it, path + "." + key); !u.empty()) return u;
  }
  return "";
}
}  // namespace

std::string unknown_run_figure_key(const std::string& key, const nlohmann::ordered_json& value) {
  const auto& schema = run_figure_schema();
  const auto it = schema.find(key);
  if (it == schema.end()) return key;
  return unknown_key(value, *it, key);
}
template void write_run_figures<JsonBuilder>(JsonBuilder&, const RunReport&);

nlohmann::ordered_json run_figures_json(const RunReport& r) {
  JsonBuilder b;
  b.begin_object();
  write_run_figures(b, r);
  b.end_object();
  return b.take();
}

namespace {
nlohmann::ordered_json axle_json(const VirtualAxle& a) {
  if (a.mode == AxleMode::full) return {{"mode", "full"}};
  auto z = [](double v) { return v + 0.0; };  // no -0 in the output
  return {{"mode", to_string(a.mode)},
          {"constraint_c", {z(a.c(0)), z(a.c(1)), z(a.c(2))}},
          {"axle_point_m", {z(a.P_m.x()), z(a.P_m.y())}},
          {"forward_axis", {z(a.f.x()), z(a.f.y())}},
          {"rho_m", a.rho_m},
          {"lookahead_condition", a.lookahead_condition}};
}
}  // namespace

std::string summary_json(const RunReport& r) {
  using nlohmann::ordered_json;
  const Model& model = *r.model;
  ordered_json j;
  j["ftcsim"] = {{"version", version()}, {"commit", git_commit()}};
  j["scenario"] = {{"name", r.scenario_name}, {"file", r.scenario_file}, {"sha256", r.scenario_sha256}};
  j["status"] = to_string(status_of(r.result));
  if (r.result.status != RunStatus::ok) {
    j["failure"] = {{"step", r.result.fail_step}, {"t_s", r.result.fail_time_s}};
  }
  j["steps"] = model.steps;
  j["samples"] = r.result.samples;
  j["dt_s"] = model.dt_s;
  j["duration_s"] = static_cast<double>(model.steps) * model.dt_s;
  j["steady_window_begin_s"] = static_cast<double>(model.k_steady_begin) * model.dt_s;
  j["units"] = {{"x", "m"},
                {"y", "m"},
                {"psi", "rad"},
                {"pos", "m"},
                {"pose", "m, mean displacement of the wheel contact points"},
                {"peak_wheel_speed", "rad/s"},
                {"twist_shortfall", "norm of [m/s, m/s, rad/s], body frame"}};
  const ActuatorModel& act = model.actuators;
  auto limits_json = [](const Vec4& v, bool finite_means_set) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (int w = 0; w < 4; ++w) a.push_back(std::isinf(v(w)) || !finite_means_set ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v(w)));
    return a;
  };
  j["actuators"] = {{"ideal", act.ideal()},
                    {"max_wheel_speed_rad_s", limits_json(act.max_speed_rad_s, act.speed_limited)},
                    {"max_wheel_acceleration_rad_s2", limits_json(act.max_accel_rad_s2, act.accel_limited)},
                    {"motor_time_constant_s", {act.time_constant_s(0), act.time_constant_s(1), act.time_constant_s(2), act.time_constant_s(3)}}};
  const ordered_json figures = run_figures_json(r);
  for (const auto& [k, v] : figures.items()) j[k] = v;
  ordered_json phases = ordered_json::array();
  for (const auto& ph : model.phases) {
    phases.push_back({{"t_begin_s", ph.t_begin_s},
                      {"step_begin", ph.k_begin},
                      {"health", {ph.lambda(0), ph.lambda(1), ph.lambda(2), ph.lambda(3)}},
                      {"health_known", {ph.Hhat(0), ph.Hhat(1), ph.Hhat(2), ph.Hhat(3)}},
                      {"allocation_rank", ph.allocation_rank},
                      {"effective_rank", ph.effective_rank},
                      {"guidance", ph.unicycle ? "unicycle" : ph.line_of_sight ? "line_of_sight" : "none"},
                      {"los_axis_rad", ph.los_axis_rad},
                      {"axle", axle_json(ph.axle)}});
  }
  j["phases"] = phases;
  ordered_json events = ordered_json::array();
  for (std::size_t i = 0; i < model.events.size(); ++i) {
    const FaultSpec& f = model.events[i].spec;
    ordered_json ev = {{"wheel", f.wheel + 1}, {"wheel_name", kWheelNames[f.wheel]}, {"type", to_string(f.kind)},
                       {"onset_s", f.onset_s}, {"onset_drawn", f.onset_uniform_s.has_value()}};
    if (is_stuck(f.kind)) {
      ev["speed_rad_s"] = f.stuck_speed_rad_s;
    } else if (f.kind != FaultKind::free_rolling) {
      ev["health"] = f.health;
      ev["health_drawn"] = f.health_uniform.has_value();
    }
    if (f.kind == FaultKind::ramp) ev["duration_s"] = f.duration_s;
    if (f.kind == FaultKind::intermittent) {
      ev["period_s"] = f.period_s;
      ev["duty"] = f.duty;
    }
    if (model.health_mode == HealthMode::delayed) ev["known_at_s"] = model.events[i].known_onset_s;
    events.push_back(ev);
  }
  j["fault_events"] = events;
  if (std::any_of(model.phases.begin(), model.phases.end(), [](const Phase& ph) { return ph.unicycle; }))
    j["unicycle"] = {{"engagements", r.result.unicycle_engagements},
                     {"forward_axis_reversals", r.result.unicycle_flips}};
  j["warnings"] = warning_lines(model);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::vector<std::string> warning_lines(const Model& model) {
  std::vector<std::string> out;
  for (const auto& w : model.warnings) out.push_back(field_key(w.field) + ": " + warning_message(w));
  return out;
}

std::string summary_csv(const RunReport& r) {
  std::vector<std::pair<std::string, std::string>> cols = {
      {"name", r.scenario_name},
      {"status", to_string(status_of(r.result))},
      {"steps", std::to_string(r.model->steps)},
      {"dt_s", format_number(r.model->dt_s)},
  };
  for (auto& c : metric_columns(r)) cols.push_back(std::move(c));
  cols.emplace_back("scenario_sha256", r.scenario_sha256);
  cols.emplace_back("ftcsim_version", version());
  cols.emplace_back("ftcsim_commit", git_commit());
  std::string head, row;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    head += (i ? "," : "") + csv_field(cols[i].first);
    row += (i ? "," : "") + csv_field(cols[i].second);
  }
  return head + "\n" + row + "\n";
}

std::string summary_table(const RunReport& r) {
  const Model& model = *r.model;
  const Scenario& s = *r.scenario;
  std::string o;
  o += fmt::format("{} | {} | {} | {} | {} steps of {} s\n", r.scenario_name.empty() ? r.scenario_file : r.scenario_name,
                   trajectory_type(s.trajectory), to_string(s.controller.allocation), to_string(s.simulation.integrator),
                   model.steps, format_number(model.dt_s));
  o += fmt::format("{:<14}{:>13}{:>13}{:>13}{:>13}{:>13}\n", "error", "x [m]", "y [m]", "psi [rad]", "pos [m]", "pose [m]");
  const char* labels[5] = {"rms", "mean", "max |e|", "final", "steady |e|"};
  for (int st = 0; st < 5; ++st) {
    const ErrorVec& v = stat(r.result.metrics, st);
    o += fmt::format("{:<14}{:>13.6g}{:>13.6g}{:>13.6g}{:>13.6g}{:>13.6g}\n", labels[st], v(0), v(1), v(2), v(3), v(4));
  }
  o += "pose: mean displacement of the wheel contact points from the reference pose's\n";
  o += fmt::format("steady window: last {} s (from t = {} s)\n",
                   format_number(static_cast<double>(model.steps - model.k_steady_begin) * model.dt_s),
                   format_number(static_cast<double>(model.k_steady_begin) * model.dt_s));
  const ActuationStats& a = r.result.actuation;
  o += "peak |qdot| [rad/s]:";  // a wheel the controller is told is dead is left out (docs/model.md)
  for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], a.peak_commanded_rad_s(w));
  o += "\n";
  if (r.result.dynamic_plant) {
    const DynamicStats& d = r.result.dynamics;
    o += "dynamic plant, slip RMS [m/s]:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], d.slip_rms_m_s(w));
    o += "\npeak torque [N m]:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], d.peak_torque_Nm(w));
    o += fmt::format("\nenergy [J]: {:.4g}; time at the torque limit [s]:", d.energy_J.sum());
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], d.torque_limited_time_s(w));
    o += "\n";
    if (d.unconverged_steps > 0)
      o += fmt::format("warning: {} plant steps stopped at {} Newton iterations (plant.substeps may help)\n",
                       d.unconverged_steps, limits::kMaxNewtonIterations);
  }
  if (!model.actuators.ideal()) {
    o += "peak delivered [rad/s]:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], a.peak_delivered_rad_s(w));
    o += "\n";
  }
  if (model.actuators.speed_limited) {
    o += "saturated [s]:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], a.saturated_time_s(w));
    o += fmt::format("; twist shortfall rms {:.4g}, max {:.4g} (norm of [m/s, m/s, rad/s])\n", a.shortfall_rms,
                     a.shortfall_max);
  }
  if (model.actuators.accel_limited) {
    o += "acceleration-limited [s]:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], a.rate_limited_time_s(w));
    o += "\n";
  }
  if (r.result.wls_solves > 0)
    o += fmt::format("wls: {:.3f} iterations per step on average, {} fallback(s) to weighted_pinv + scale\n",
                     static_cast<double>(r.result.wls_iterations) / static_cast<double>(r.result.wls_solves),
                     r.result.allocation_fallbacks);
  for (const auto& ph : model.phases)
    o += fmt::format("phase from t = {} s: health {}; allocation rank {}{}\n", format_number(ph.t_begin_s),
                     health_text(ph.lambda), ph.allocation_rank,
                     ph.unicycle ? fmt::format("; unicycle law ({}, axle point [{:.4g}, {:.4g}] m)", to_string(ph.axle.mode),
                                               ph.axle.P_m.x() + 0.0, ph.axle.P_m.y() + 0.0)  // + 0.0: no "-0"
                     : ph.line_of_sight ? "; line-of-sight heading" : "");
  if (r.result.dynamic_health && r.result.fdi.active) {
    const FdiLog& log = r.result.fdi;
    o += fmt::format("fault detection (health estimated, seed {}): {} alarm(s), {} of them repeats while a detected "
                     "fault was in effect",
                     model.seed, r.result.alarm_count, log.repeat_alarms);
    for (std::size_t i = 0; i < model.events.size(); ++i) {
      const FaultEvent& e = model.events[i];
      if (log.detected[i] >= 0)
        o += fmt::format("; {} {} at {} s detected after {:.4g} s", kWheelNames[e.spec.wheel], to_string(e.spec.kind),
                         format_number(e.spec.onset_s), static_cast<double>(log.detected[i] - e.k_on) * model.dt_s);
      else if (e.k_on < model.steps)
        o += fmt::format("; {} {} at {} s MISSED", kWheelNames[e.spec.wheel], to_string(e.spec.kind), format_number(e.spec.onset_s));
    }
    o += fmt::format("; {} false alarm(s)\n", log.false_alarm_count);
    o += "final lambda_hat:";
    for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4f}", kWheelNames[w], r.result.lambda_hat(w));
    o += "\n";
  }
  if (r.result.status != RunStatus::ok)
    o += "FAILED: " + diverged_message(r.result) + "\n";
  return o;
}

namespace {
// Shortest round-trip text of v appended at p (health values and exact zeros are the common short cases).
inline char* put(char* p, char* end, double v) {
  if (v == 0.0 && !std::signbit(v)) {
    *p++ = '0';
  } else if (v == 1.0) {
    *p++ = '1';
  } else {
    p = std::to_chars(p, end, v).ptr;
  }
  return p;
}
}  // namespace

TimeseriesColumns::TimeseriesColumns(const Model& model)
    : sensors_(model.sensors.present), fdi_(model.health_mode == HealthMode::estimated),
      dynamic_(model.stages.dynamic_plant), current_(model.stages.current_sensor), model_(&model),
      last_k_(model.steps) {
  for (const char* n : {"t_s", "x_m", "y_m", "psi_rad", "x_d_m", "y_d_m", "psi_d_rad", "e_x_m", "e_y_m",
                        "e_psi_rad", "e_pos_m", "e_pose_m", "psi_c_rad"})
    names_.emplace_back(n);
  auto per_wheel = [this](const char* stem, const char* unit) {
    for (int w = 0; w < 4; ++w) names_.push_back(fmt::format("{}_{}_{}{}", stem, w + 1, kWheelNames[w], unit));
  };
  per_wheel("qdot", "_rad_s");
  per_wheel("health", "");
  per_wheel("omega", "_rad_s");
  per_wheel("health_known", "");
  per_wheel("saturated", "");
  for (const char* n : {"xi_c_u_m_s", "xi_c_v_m_s", "xi_c_r_rad_s", "line_of_sight", "unicycle"}) names_.emplace_back(n);
  if (sensors_) {
    for (const char* n : {"x_meas_m", "y_meas_m", "psi_meas_rad"}) names_.emplace_back(n);
    per_wheel("omega_meas", "_rad_s");
  }
  if (fdi_) {
    per_wheel("lambda_hat", "");
    per_wheel("cusum", "");
  }
  if (dynamic_) {
    for (const char* n : {"u_m_s", "v_m_s", "r_rad_s"}) names_.emplace_back(n);
    per_wheel("wheel_speed", "_rad_s");
    per_wheel("slip", "_m_s");
    per_wheel("torque", "_Nm");
  }
  if (current_) per_wheel("current_meas", "_Nm");
  if (names_.size() > kMaxColumns) throw std::logic_error("TimeseriesColumns: more columns than kMaxColumns");
}

void TimeseriesColumns::row(const Sample& s, double* out) const {
  const double v[] = {s.t_s,           s.eta(0),        s.eta(1),        s.eta(2),        s.eta_d(0),
                             s.eta_d(1),      s.eta_d(2),      s.e(0),          s.e(1),          s.e(2),
                             s.e_pos_m,       s.e_pose_m,      s.psi_c_rad,     s.qdot(0),   s.qdot(1),   s.qdot(2),
                             s.qdot(3),   s.lambda(0),     s.lambda(1),     s.lambda(2),     s.lambda(3),
                             s.omega(0),      s.omega(1),      s.omega(2),      s.omega(3),      s.Hhat(0),
                             s.Hhat(1), s.Hhat(2), s.Hhat(3),
                             static_cast<double>(s.saturated & 1u), static_cast<double>((s.saturated >> 1) & 1u),
                             static_cast<double>((s.saturated >> 2) & 1u), static_cast<double>((s.saturated >> 3) & 1u),
                             s.xi_c(0),       s.xi_c(1),       s.xi_c(2),       s.line_of_sight ? 1.0 : 0.0,
                             s.unicycle ? 1.0 : 0.0};
  double* p = std::copy(std::begin(v), std::end(v), out);
  if (sensors_) {
    for (int i = 0; i < 3; ++i) *p++ = (*s.eta_meas)(i);
    for (int w = 0; w < 4; ++w) *p++ = (*s.omega_meas)(w);
  }
  if (fdi_) {
    for (int w = 0; w < 4; ++w) *p++ = s.fdi->wheel[static_cast<std::size_t>(w)].lambda_hat;
    for (int w = 0; w < 4; ++w) *p++ = s.fdi->cusum(w);
  }
  if (dynamic_) {
    const DynamicState& x = *s.dyn;
    const ContactForces c = contact_forces(model_->dyn, x.nu, x.omega);
    const double d[] = {x.nu(0),  x.nu(1),  x.nu(2),  x.omega(0), x.omega(1), x.omega(2), x.omega(3), c.sigma(0),
                        c.sigma(1), c.sigma(2), c.sigma(3), s.dyn_step->tau_start(0), s.dyn_step->tau_start(1),
                        s.dyn_step->tau_start(2), s.dyn_step->tau_start(3)};
    p = std::copy(std::begin(d), std::end(d), p);
  }
  if (current_)
    for (int w = 0; w < 4; ++w)  // no step, no current from the last sample
      *p++ = s.k == last_k_ ? std::numeric_limits<double>::quiet_NaN() : (*s.tau_meas)(w);
}

TimeseriesWriter::TimeseriesWriter(std::FILE* f, const Model& model, std::int64_t every)
    : f_(f), columns_(model), every_(every), last_k_(model.steps) {
  const auto& names = columns_.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) buf_.push_back(',');
    buf_.append(names[i]);
  }
  buf_.push_back('\n');
}

TimeseriesWriter::~TimeseriesWriter() = default;

void TimeseriesWriter::sample(const Sample& s) {
  if (every_ > 1 && s.k % every_ != 0 && s.k != last_k_) return;
  double v[TimeseriesColumns::kMaxColumns];
  columns_.row(s, v);
  const std::size_t n = columns_.size();
  constexpr std::size_t kRowMax = TimeseriesColumns::kMaxColumns * 25;  // at most 24 characters a value, and a separator
  const std::size_t used = buf_.size();
  buf_.resize(used + kRowMax);
  char* const begin = buf_.data() + used;
  char* const end = begin + kRowMax;
  char* p = begin;
  for (std::size_t i = 0; i < n; ++i) {
    p = put(p, end, v[i]);
    *p++ = ',';
  }
  p[-1] = '\n';
  buf_.resize(used + static_cast<std::size_t>(p - begin));
  if (buf_.size() > limits::kOutputBufferBytes) flush();
}

void TimeseriesWriter::flush() {
  if (buf_.size() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) failed_ = true;
  buf_.clear();
  if (failed_) throw OutputError("cannot write the time series (disk full?)");
}

}  // namespace ftcsim::io

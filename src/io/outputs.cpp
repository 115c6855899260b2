#include "ftcsim/io/outputs.hpp"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "ftcsim/core/error.hpp"
#include "ftcsim/io/error.hpp"
#include "ftcsim/io/version.hpp"

namespace ftcsim::io {

namespace {

constexpr const char* kComponents[4] = {"x", "y", "psi", "pos"};
constexpr const char* kUnits[4] = {"m", "m", "rad", "m"};
constexpr const char* kStatNames[5] = {"rms", "mean", "max_abs", "final", "steady_state"};

const Vec4& stat(const ErrorStats& m, int i) {
  switch (i) {
    case 0: return m.rms;
    case 1: return m.mean;
    case 2: return m.max_abs;
    case 3: return m.final;
    default: return m.steady_state;
  }
}

const char* status_text(RunStatus s) { return s == RunStatus::ok ? "ok" : "non_finite"; }

std::string health_text(const Vec4& l) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    if (l(i) != 1.0) s += (s.empty() ? "" : ", ") + std::string(kWheelNames[i]) + " " + format_number(l(i));
  return s.empty() ? "healthy" : s;
}

int min_rank(const Plan& p) {
  int r = 3;
  for (const auto& ph : p.phases) r = std::min(r, ph.allocation_rank);
  return r;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::vector<std::string> metric_column_names() {
  std::vector<std::string> names;
  for (int s = 0; s < 5; ++s)
    for (int c = 0; c < 4; ++c) names.push_back(fmt::format("{}_{}_{}", kStatNames[s], kComponents[c], kUnits[c]));
  for (int w = 0; w < 4; ++w) names.push_back(fmt::format("peak_qdot_{}_rad_s", kWheelNames[w]));
  names.push_back("min_allocation_rank");
  names.push_back("line_of_sight_used");
  return names;
}

std::vector<std::pair<std::string, std::string>> metric_columns(const RunReport& r) {
  const auto names = metric_column_names();
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t i = 0;
  for (int s = 0; s < 5; ++s)
    for (int c = 0; c < 4; ++c) out.emplace_back(names[i++], format_number(stat(r.result.metrics, s)(c)));
  for (int w = 0; w < 4; ++w) out.emplace_back(names[i++], format_number(r.result.peak_qdot_rad_s(w)));
  bool los = false;
  for (const auto& ph : r.plan->phases) los = los || ph.line_of_sight;
  out.emplace_back(names[i++], std::to_string(min_rank(*r.plan)));
  out.emplace_back(names[i++], los ? "true" : "false");
  return out;
}

std::string summary_json(const RunReport& r) {
  using nlohmann::ordered_json;
  const Plan& p = *r.plan;
  ordered_json j;
  j["ftcsim"] = {{"version", version()}, {"commit", git_commit()}};
  j["scenario"] = {{"name", r.scenario_name}, {"file", r.scenario_file}, {"sha256", r.scenario_sha256}};
  j["status"] = status_text(r.result.status);
  if (r.result.status != RunStatus::ok) {
    j["failure"] = {{"step", r.result.fail_step}, {"t_s", r.result.fail_time_s}};
  }
  j["steps"] = p.steps;
  j["samples"] = r.result.samples;
  j["dt_s"] = p.dt_s;
  j["duration_s"] = static_cast<double>(p.steps) * p.dt_s;
  j["steady_window_begin_s"] = static_cast<double>(p.k_steady_begin) * p.dt_s;
  j["units"] = {{"x", "m"}, {"y", "m"}, {"psi", "rad"}, {"pos", "m"}, {"peak_wheel_speed", "rad/s"}};
  ordered_json m;
  for (int s = 0; s < 5; ++s) {
    ordered_json row;
    for (int c = 0; c < 4; ++c) row[kComponents[c]] = stat(r.result.metrics, s)(c);
    m[kStatNames[s]] = row;
  }
  j["metrics"] = m;
  ordered_json peaks;
  for (int w = 0; w < 4; ++w) peaks[std::string(kWheelNames[w])] = r.result.peak_qdot_rad_s(w);
  j["peak_wheel_speed_rad_s"] = peaks;
  ordered_json phases = ordered_json::array();
  for (const auto& ph : p.phases) {
    phases.push_back({{"t_begin_s", ph.t_begin_s},
                      {"step_begin", ph.k_begin},
                      {"health", {ph.lambda(0), ph.lambda(1), ph.lambda(2), ph.lambda(3)}},
                      {"health_known", {ph.lambda_known(0), ph.lambda_known(1), ph.lambda_known(2), ph.lambda_known(3)}},
                      {"allocation_rank", ph.allocation_rank},
                      {"effective_rank", ph.effective_rank},
                      {"guidance", ph.line_of_sight ? "line_of_sight" : "none"}});
  }
  j["phases"] = phases;
  ordered_json warnings = ordered_json::array();
  for (const auto& w : p.warnings) warnings.push_back(w.key + ": " + w.message);
  j["warnings"] = warnings;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string summary_csv(const RunReport& r) {
  std::vector<std::pair<std::string, std::string>> cols = {
      {"name", r.scenario_name},
      {"status", status_text(r.result.status)},
      {"steps", std::to_string(r.plan->steps)},
      {"dt_s", format_number(r.plan->dt_s)},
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
  const Plan& p = *r.plan;
  const Scenario& s = *r.scenario;
  std::string o;
  o += fmt::format("{} | {} | {} | {} | {} steps of {} s\n", r.scenario_name.empty() ? r.scenario_file : r.scenario_name,
                   trajectory_type(s.trajectory), to_string(s.controller.allocation), to_string(s.simulation.integrator),
                   p.steps, format_number(p.dt_s));
  o += fmt::format("{:<14}{:>13}{:>13}{:>13}{:>13}\n", "error", "x [m]", "y [m]", "psi [rad]", "pos [m]");
  const char* labels[5] = {"rms", "mean", "max |e|", "final", "steady |e|"};
  for (int st = 0; st < 5; ++st) {
    const Vec4& v = stat(r.result.metrics, st);
    o += fmt::format("{:<14}{:>13.6g}{:>13.6g}{:>13.6g}{:>13.6g}\n", labels[st], v(0), v(1), v(2), v(3));
  }
  o += fmt::format("steady window: last {} s (from t = {} s)\n",
                   format_number(static_cast<double>(p.steps - p.k_steady_begin) * p.dt_s),
                   format_number(static_cast<double>(p.k_steady_begin) * p.dt_s));
  o += "peak |qdot| [rad/s]:";
  for (int w = 0; w < 4; ++w) o += fmt::format(" {} {:.4g}", kWheelNames[w], r.result.peak_qdot_rad_s(w));
  o += "\n";
  for (const auto& ph : p.phases)
    o += fmt::format("phase from t = {} s: health {}; allocation rank {}{}\n", format_number(ph.t_begin_s),
                     health_text(ph.lambda), ph.allocation_rank, ph.line_of_sight ? "; line-of-sight heading" : "");
  if (r.result.status != RunStatus::ok)
    o += fmt::format("FAILED: the state diverged (non-finite, or beyond 1e100) at step {} (t = {} s)\n", r.result.fail_step,
                     format_number(r.result.fail_time_s));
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

TimeseriesWriter::TimeseriesWriter(std::FILE* f) : f_(f) {
  fmt::format_to(std::back_inserter(buf_),
                 "t_s,x_m,y_m,psi_rad,x_d_m,y_d_m,psi_d_rad,e_x_m,e_y_m,e_psi_rad,e_pos_m,psi_c_rad");
  for (int w = 0; w < 4; ++w) fmt::format_to(std::back_inserter(buf_), ",qdot_{}_{}_rad_s", w + 1, kWheelNames[w]);
  for (int w = 0; w < 4; ++w) fmt::format_to(std::back_inserter(buf_), ",health_{}_{}", w + 1, kWheelNames[w]);
  buf_.push_back('\n');
}

TimeseriesWriter::~TimeseriesWriter() = default;

void TimeseriesWriter::sample(const Sample& s) {
  constexpr std::size_t kRowMax = 20 * 25;  // 20 values of at most 24 characters, separators
  const std::size_t used = buf_.size();
  buf_.resize(used + kRowMax);
  char* const begin = buf_.data() + used;
  char* const end = begin + kRowMax;
  char* p = begin;
  const double v[20] = {s.t_s,         s.eta(0),    s.eta(1),      s.eta(2),      s.eta_d(0),
                        s.eta_d(1),    s.eta_d(2),  s.e(0),        s.e(1),        s.e(2),
                        s.e_pos_m,     s.psi_c_rad, s.qdot_cmd(0), s.qdot_cmd(1), s.qdot_cmd(2),
                        s.qdot_cmd(3), s.lambda(0), s.lambda(1),   s.lambda(2),   s.lambda(3)};
  for (int i = 0; i < 20; ++i) {
    p = put(p, end, v[i]);
    *p++ = i == 19 ? '\n' : ',';
  }
  buf_.resize(used + static_cast<std::size_t>(p - begin));
  if (buf_.size() > (1u << 20)) flush();
}

void TimeseriesWriter::flush() {
  if (buf_.size() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) failed_ = true;
  buf_.clear();
  if (failed_) throw OutputError("cannot write the time series (disk full?)");
}

}  // namespace ftcsim::io

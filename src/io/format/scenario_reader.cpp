#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <span>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/format/scenario_io.hpp"

namespace ftcsim::io {

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string list_of(std::span<const std::string_view> options) {
  std::string s;
  for (auto o : options) s += (s.empty() ? "" : ", ") + std::string(o);
  return s;
}

// "a | b | c" of a name table.
template <class Enum>
std::string choices(std::span<const EnumName<Enum>> options) {
  std::string names;
  for (const auto& o : options) names += (names.empty() ? "" : " | ") + std::string(o.name);
  return names;
}

template <class Enum>
Enum read_choice(const Document& doc, const YAML::Node& n, const std::string& key, std::span<const EnumName<Enum>> options) {
  const std::string v = read_string(doc, n, key);
  for (const auto& [name, e] : options)
    if (v == name) return e;
  std::string hint;
  std::size_t best = 3;
  for (const auto& [name, e] : options) {
    const std::size_t d = edit_distance(v, name);
    if (d < best) {
      best = d;
      hint = "; did you mean '" + std::string(name) + "'?";
    }
  }
  doc.fail(key, n, "unknown value" + hint, "'" + v + "'", choices(options));
}

// A circle's direction: counter-clockwise (the default) or clockwise (true).
constexpr EnumName<bool> kDirectionNames[] = {{"ccw", false}, {"cw", true}};

Vec3 read_vec3(const Document& doc, const YAML::Node& n, const std::string& key, const char* what) {
  if (!n.IsSequence() || n.size() != 3) doc.fail(key, n, "wrong type or length", describe(n), what);
  return {read_number(doc, n[0], key + ".0"), read_number(doc, n[1], key + ".1"), read_number(doc, n[2], key + ".2")};
}
Vec2 read_vec2(const Document& doc, const YAML::Node& n, const std::string& key, const char* what) {
  if (!n.IsSequence() || n.size() != 2) doc.fail(key, n, "wrong type or length", describe(n), what);
  return {read_number(doc, n[0], key + ".0"), read_number(doc, n[1], key + ".1")};
}

// A mapping's keys with typed getters.
class Fields {
 public:
  Fields(const Document& doc, const YAML::Node& node, std::string key, std::initializer_list<std::string_view> allowed)
      : Fields(doc, node, std::move(key), std::span(allowed.begin(), allowed.size())) {}
  Fields(const Document& doc, const YAML::Node& node, std::string key, std::span<const std::string_view> allowed)
      : doc_(doc), node_(node), key_(std::move(key)) {
    check_keys(doc, node, key_, allowed);
    // The scalar keys once, in order: YAML::Node::operator[] converts every key of the map on each lookup.
    if (node_.IsMap())
      for (const auto& kv : node_)
        if (kv.first.IsScalar()) entries_.emplace_back(kv.first.Scalar(), kv.second);
  }
  // A key given with no value (~, null, or nothing after the colon) is refused, never read as its default.
  bool has(const char* k) const {
    const YAML::Node* v = find(k);
    if (!v) return false;
    if (v->IsNull()) {
      // Point at the value when it is written (~, null), at the key when nothing follows the colon.
      YAML::Node at = node_[k];
      for (const auto& kv : node_)
        if (kv.first.IsScalar() && kv.first.Scalar() == k && kv.second.Mark().line != kv.first.Mark().line) at = kv.first;
      doc_.fail(key(k), at, "empty value", "nothing", "a value, or no " + std::string(k) + " key for the default");
    }
    return true;
  }
  YAML::Node get(const char* k) const {
    const YAML::Node* v = find(k);
    return v ? *v : node_[k];  // node_[k]: the undefined node yaml-cpp gives for a missing key
  }
  std::string key(const char* k) const { return join_key(key_, k); }
  double number(const char* k, double def) const { return has(k) ? read_number(doc_, get(k), key(k)) : def; }
  double required_number(const char* k, const char* expected) const {
    require(k, expected);
    return read_number(doc_, get(k), key(k));
  }
  void require(const char* k, const char* expected) const {
    if (!has(k)) doc_.fail(key(k), node_, "missing required key '" + std::string(k) + "'", "", expected);
  }
  const YAML::Node& node() const { return node_; }

 private:
  // The first entry of key k, as operator[] would find it; null when there is none.
  const YAML::Node* find(const char* k) const {
    for (const auto& [name, value] : entries_)
      if (name == k) return value.IsDefined() ? &value : nullptr;
    return nullptr;
  }
  const Document& doc_;
  YAML::Node node_;
  std::string key_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

// A per-wheel actuator parameter: a number, a list of 4 numbers (wheels 1..4), or, when `unlimited_ok`, the
// word `unlimited` (= absent).
PerWheel read_per_wheel(const Document& doc, const YAML::Node& n, const std::string& key, const char* unit,
                        bool unlimited_ok) {
  const std::string expected = std::string("a number [") + unit + "] or a list of 4 (wheels 1..4)" +
                               (unlimited_ok ? ", or unlimited" : "");
  // One value: `unlimited` where allowed; a word or an infinity gets a message that names the choices.
  auto value = [&](const YAML::Node& e, const std::string& k) {
    const bool plain = e.IsScalar() && e.Tag() != "!";
    const std::string t = plain ? e.Scalar() : std::string();
    if (unlimited_ok && t == "unlimited") return kUnlimited;
    const bool word = !t.empty() && std::isalpha(static_cast<unsigned char>(t[0]));
    const bool infinity = t.find("inf") != std::string::npos || t.find("Inf") != std::string::npos ||
                          t.find("INF") != std::string::npos;
    if (word || (unlimited_ok && infinity)) {
      const char* hint = !unlimited_ok                         ? ""
                         : infinity                              ? "; write unlimited for no limit"
                         : edit_distance(t, "unlimited") <= 3 ? "; did you mean 'unlimited'?"
                                                                  : "";
      doc.fail(k, e, std::string("wrong type") + hint, "'" + t + "'", expected);
    }
    return read_number(doc, e, k);
  };
  PerWheel v;
  if (n.IsSequence()) {
    if (n.size() != 4) doc.fail(key, n, "wrong length", describe(n), expected);
    v.per_wheel = true;
    for (std::size_t i = 0; i < 4; ++i) v.value(static_cast<int>(i)) = value(n[i], key + "." + std::to_string(i));
    return v;
  }
  if (!n.IsScalar()) doc.fail(key, n, "wrong type", describe(n), expected);
  v.value = Vec4::Constant(value(n, key));
  return v;
}

HeadingMode read_heading(const Document& doc, const Fields& f, double* heading_rad, bool per_waypoint = false) {
  HeadingMode h = HeadingMode::fixed;
  if (f.has("heading")) {
    if (per_waypoint)
      h = read_choice<HeadingMode>(doc, f.get("heading"), f.key("heading"), kHeadingModeNames);
    else
      h = read_choice<HeadingMode>(doc, f.get("heading"), f.key("heading"),
                                   std::span(kHeadingModeNames).first(2));  // fixed, tangent
  }
  if (h != HeadingMode::fixed && f.has("heading_rad"))
    doc.fail(f.key("heading_rad"), f.get("heading_rad"), "heading_rad is only used with heading: fixed",
             describe(f.get("heading_rad")), std::string("no heading_rad with heading: ") + to_string(h));
  *heading_rad = f.number("heading_rad", 0.0);
  return h;
}

Waypoints read_waypoints(const Document& doc, const YAML::Node& node, const std::string& key) {
  Fields f(doc, node, key, {"type", "points", "max_speed", "max_acceleration", "blend_radius", "heading", "heading_rad"});
  Waypoints w;
  w.heading = read_heading(doc, f, &w.heading_rad, true);
  const bool with_psi = w.heading == HeadingMode::waypoints;
  const char* shape = with_psi ? "[x m, y m, psi rad] (heading: waypoints)" : "[x m, y m]";
  f.require("points", "points: a list of [x m, y m]");
  const YAML::Node pts = f.get("points");
  if (!pts.IsSequence() || pts.size() < 2)
    doc.fail(f.key("points"), pts, "wrong type or length", describe(pts), std::string("a list of 2 or more ") + shape);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string k = join_key(f.key("points"), std::to_string(i));
    const YAML::Node p = pts[i];
    const std::size_t width = with_psi ? 3 : 2;
    if (!p.IsSequence() || p.size() != width) {
      const char* why = p.IsSequence() && p.size() == 3 ? "psi is only used with heading: waypoints"
                        : p.IsSequence() && p.size() == 2 && with_psi ? "heading: waypoints needs psi at every waypoint"
                                                                        : "wrong type or length";
      doc.fail(k, p, why, describe(p), shape);
    }
    Vec3 v = Vec3::Zero();
    for (std::size_t c = 0; c < width; ++c) v(static_cast<int>(c)) = read_number(doc, p[c], k + "." + std::to_string(c));
    w.points.push_back(v);
  }
  w.max_speed_m_s = f.required_number("max_speed", "max_speed [m/s] > 0");
  w.max_acceleration_m_s2 = f.required_number("max_acceleration", "max_acceleration [m/s^2] > 0");
  w.blend_radius_m = f.number("blend_radius", 0.0);
  return w;
}

Sampled read_sampled(const Document& doc, const YAML::Node& node, const std::string& key) {
  Fields f(doc, node, key, {"type", "file", "samples", "interpolation"});
  Sampled sm;
  if (f.has("interpolation"))
    sm.interpolation = read_choice<Interpolation>(doc, f.get("interpolation"), f.key("interpolation"), kInterpolationNames);
  if (f.has("file") == f.has("samples"))
    doc.fail(f.key("file"), node, f.has("file") ? "give file or samples, not both" : "missing file or samples", "",
             "file: a CSV with columns t, x, y, psi (relative to this file), or samples: [[t, x, y, psi], ...]");
  if (f.has("file")) {
    const std::string name = read_string(doc, f.get("file"), f.key("file"));
    try {
      sm.table = std::make_shared<const SampleTable>(read_reference_csv(name, doc.source()));
    } catch (const InputError& e) {
      // The CSV's own location comes first; the scenario key that named it follows.
      throw InputError(std::string(e.what()) + " [named by " + doc.where(f.key("file"), f.get("file")) + ": " +
                       f.key("file") + "]");
    }
    return sm;
  }
  const YAML::Node rows = f.get("samples");
  constexpr const char* kRow = "[t s, x m, y m, psi rad] or [t, x, y, psi, x_dot m/s, y_dot m/s, psi_dot rad/s]";
  if (!rows.IsSequence() || rows.size() < 2)
    doc.fail(f.key("samples"), rows, "wrong type or length", describe(rows), std::string("a list of 2 or more ") + kRow);
  auto tb = std::make_shared<SampleTable>();
  std::size_t width = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string k = join_key(f.key("samples"), std::to_string(i));
    const YAML::Node r = rows[i];
    if (!r.IsSequence() || (r.size() != 4 && r.size() != 7) || (width != 0 && r.size() != width))
      doc.fail(k, r, "wrong type or length", describe(r), width ? "a row of " + std::to_string(width) + " numbers, like the first" : kRow);
    width = r.size();
    double v[7];
    for (std::size_t c = 0; c < width; ++c) v[c] = read_number(doc, r[c], k + "." + std::to_string(c));
    tb->t_s.push_back(v[0]);
    tb->eta.emplace_back(v[1], v[2], v[3]);
    if (width == 7) tb->eta_dot.emplace_back(v[4], v[5], v[6]);
  }
  sm.table = std::move(tb);
  return sm;
}

Trajectory read_trajectory(const Document& doc, const YAML::Node& node, const std::string& key) {
  if (!node.IsDefined() || node.IsNull()) doc.fail(key, node, "missing required section", "", "a trajectory mapping");
  if (!node.IsMap()) doc.fail(key, node, "wrong type", describe(node), "a mapping with a 'type' key");
  const YAML::Node type_node = node["type"];
  if (!type_node.IsDefined())
    doc.fail(join_key(key, "type"), node, "missing required key 'type'", "",
             choices<TrajectoryType>(kTrajectoryTypeNames));
  using T = TrajectoryType;
  const T type = read_choice<T>(doc, type_node, join_key(key, "type"), kTrajectoryTypeNames);
  switch (type) {
    case T::setpoint: {
      Fields f(doc, node, key, {"type", "target"});
      f.require("target", "target: [x m, y m, psi rad]");
      return Setpoint{Pose(read_vec3(doc, f.get("target"), f.key("target"), "[x m, y m, psi rad]"))};
    }
    case T::circle: {
      Fields f(doc, node, key,
               {"type", "center", "radius", "speed", "period", "phase_rad", "direction", "heading", "heading_rad"});
      Circle c;
      if (f.has("center")) c.center_m = read_vec2(doc, f.get("center"), f.key("center"), "[x m, y m]");
      c.radius_m = f.required_number("radius", "radius [m] > 0");
      if (f.has("speed") == f.has("period"))
        doc.fail(f.key("speed"), node, f.has("speed") ? "give speed or period, not both" : "missing speed or period",
                 "", "speed [m/s] > 0 or period [s] > 0");
      if (f.has("speed")) {
        c.speed_m_s = f.number("speed", 0);
        c.period_s = 0;
      } else {
        c.period_s = f.number("period", 0);
        if (!(c.period_s > 0))
          doc.fail(f.key("period"), f.get("period"), "must be positive", describe(f.get("period")), "a number > 0");
        c.speed_m_s = 0;
      }
      c.phase_rad = f.number("phase_rad", 0.0);
      if (f.has("direction"))
        c.clockwise = read_choice<bool>(doc, f.get("direction"), f.key("direction"), kDirectionNames);
      c.heading = read_heading(doc, f, &c.heading_rad);
      return c;
    }
    case T::line: {
      Fields f(doc, node, key, {"type", "start", "velocity", "heading", "heading_rad"});
      Line l;
      if (f.has("start")) l.start_m = read_vec2(doc, f.get("start"), f.key("start"), "[x m, y m]");
      f.require("velocity", "velocity: [vx m/s, vy m/s]");
      l.velocity_m_s = read_vec2(doc, f.get("velocity"), f.key("velocity"), "[vx m/s, vy m/s]");
      l.heading = read_heading(doc, f, &l.heading_rad);
      return l;
    }
    case T::figure_eight: {
      Fields f(doc, node, key, {"type", "center", "amplitude", "period", "heading", "heading_rad"});
      FigureEight e;
      if (f.has("center")) e.center_m = read_vec2(doc, f.get("center"), f.key("center"), "[x m, y m]");
      f.require("amplitude", "amplitude: [ax m, ay m]");
      e.amplitude_m = read_vec2(doc, f.get("amplitude"), f.key("amplitude"), "[ax m, ay m]");
      e.period_s = f.required_number("period", "period [s] > 0");
      e.heading = read_heading(doc, f, &e.heading_rad);
      return e;
    }
    case T::waypoints: return read_waypoints(doc, node, key);
    case T::csv: return read_sampled(doc, node, key);
  }
  return Setpoint{};
}

}  // namespace

std::string join_key(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string closest(std::string_view word, std::initializer_list<std::string_view> options) {
  return closest(word, std::span(options.begin(), options.size()));
}
std::string closest(std::string_view word, std::span<const std::string_view> options) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, word.size() / 3 + 1);
  for (auto o : options) {
    const std::size_t d = edit_distance(word, o);
    if (d < best_d) {
      best_d = d;
      best = std::string(o);
    }
  }
  return best;
}

void check_keys(const Document& doc, const YAML::Node& node, const std::string& key,
                std::initializer_list<std::string_view> allowed) {
  check_keys(doc, node, key, std::span(allowed.begin(), allowed.size()));
}
void check_keys(const Document& doc, const YAML::Node& node, const std::string& key,
                std::span<const std::string_view> allowed) {
  if (!node.IsMap()) doc.fail(key, node, "wrong type", describe(node), "a mapping");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    const std::string guess = closest(k, allowed);
    doc.fail(join_key(key, k), it->first, "unknown key" + (guess.empty() ? "" : "; did you mean '" + guess + "'?"),
             "'" + k + "'", "one of " + list_of(allowed));
  }
}

double read_number(const Document& doc, const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || n.IsNull()) doc.fail(key, n, "missing value", "nothing", "a number");
  if (!n.IsScalar()) doc.fail(key, n, "wrong type", describe(n), "a number");
  if (n.Tag() == "!") doc.fail(key, n, "wrong type: a quoted string", describe(n), "a number without quotes");
  const std::string& s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == ".NAN")
    doc.fail(key, n, "not a number", s, "a finite number");
  if (s == ".inf" || s == "+.inf" || s == "-.inf" || s == ".Inf" || s == "-.Inf" || s == ".INF" || s == "-.INF")
    doc.fail(key, n, "infinite", s, "a finite number");
  std::string_view v = s;
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  double out = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range)
    doc.fail(key, n, "number out of range", s, "a finite number within +-1.8e308");
  if (r.ec != std::errc{} || r.ptr != v.data() + v.size() || v.empty())
    doc.fail(key, n, "wrong type", "'" + s + "'", "a number");
  if (!std::isfinite(out)) doc.fail(key, n, "not finite", s, "a finite number");
  return out;
}

long long read_integer(const Document& doc, const YAML::Node& n, const std::string& key) {
  const double v = read_number(doc, n, key);
  if (v != std::floor(v) || std::abs(v) > limits::kMaxIntegerMagnitude) doc.fail(key, n, "not an integer", describe(n), "an integer");
  return static_cast<long long>(v);
}

std::uint64_t read_seed(const Document& doc, const YAML::Node& n, const std::string& key) {
  constexpr const char* kExpected = "an unsigned 64-bit integer, 0 .. 18446744073709551615";
  if (!n.IsDefined() || n.IsNull()) doc.fail(key, n, "missing value", "nothing", kExpected);
  if (!n.IsScalar()) doc.fail(key, n, "wrong type", describe(n), kExpected);
  if (n.Tag() == "!") doc.fail(key, n, "wrong type: a quoted string", describe(n), kExpected);
  const std::string& v = n.Scalar();
  std::uint64_t out = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out, 10);
  if (r.ec == std::errc::result_out_of_range) doc.fail(key, n, "seed out of range", v, kExpected);
  if (v.empty() || r.ec != std::errc{} || r.ptr != v.data() + v.size() || !std::isdigit(static_cast<unsigned char>(v[0])))
    doc.fail(key, n, "not an unsigned integer", "'" + v + "'", kExpected);
  return out;
}

namespace {
// Position of the first byte that is not part of valid UTF-8, or npos.
std::size_t invalid_utf8_at(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (len == 0 || i + len > s.size() || (len == 2 && c < 0xc2)) return i;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return i;
    i += len;
  }
  return std::string::npos;
}
}  // namespace

std::string read_string(const Document& doc, const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || n.IsNull()) doc.fail(key, n, "missing value", "nothing", "a string");
  if (!n.IsScalar()) doc.fail(key, n, "wrong type", describe(n), "a string");
  const std::size_t bad = invalid_utf8_at(n.Scalar());
  if (bad != std::string::npos)
    doc.fail(key, n, "not valid UTF-8", "byte " + std::to_string(bad + 1) + " of the value", "UTF-8 text");
  return n.Scalar();
}

namespace {

// The sections of `sections` (bit i: Section i) into s, from their defaults (s holds them: a fresh Scenario).
void read_sections(const Document& doc, const YAML::Node& root, const std::string& pre, unsigned sections, Scenario& s) {
  Fields top(doc, root, pre, kScenarioSections);
  const auto wanted = [sections](Section sec) { return ((sections >> sec) & 1u) != 0; };
  if (wanted(kName) && top.has("name")) s.name = read_string(doc, top.get("name"), top.key("name"));

  if (wanted(kRobot) && top.has("robot")) {
    Fields f(doc, top.get("robot"), top.key("robot"),
             {"wheel_radius", "half_length", "half_width", "configuration", "roller_angles_deg", "max_wheel_speed",
              "max_wheel_acceleration", "motor_time_constant"});
    RobotSpec& r = s.robot;
    r.wheel_radius_m = f.number("wheel_radius", r.wheel_radius_m);
    r.half_length_m = f.number("half_length", r.half_length_m);
    r.half_width_m = f.number("half_width", r.half_width_m);
    if (f.has("configuration") && f.has("roller_angles_deg"))
      doc.fail(f.key("roller_angles_deg"), f.get("roller_angles_deg"), "give configuration or roller_angles_deg, not both",
               "", "one of them");
    if (f.has("configuration")) {
      const YAML::Node cn = f.get("configuration");
      constexpr const char* kPresets =
          "1, 2, 3 or 4, or standard (= 2, the layout of ROS 2, WPILib and Modern Robotics; also ros2, wpilib, "
          "modern_robotics), or robot.roller_angles_deg";
      const bool word = cn.IsScalar() && !cn.Scalar().empty() && std::isalpha(static_cast<unsigned char>(cn.Scalar()[0]));
      if (word) {
        std::string v = read_string(doc, cn, f.key("configuration"));
        for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        r.configuration = 0;
        for (const auto& [name, preset] : kConfigurationNames)
          if (v == name) r.configuration = preset;
        if (r.configuration == 0) {
          const std::string guess = closest(v, {"standard", "ros2", "wpilib", "modern_robotics"});
          doc.fail(f.key("configuration"), cn,
                   "unknown configuration name" + (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"),
                   describe(cn), kPresets);
        }
      } else {
        const long long c = read_integer(doc, cn, f.key("configuration"));
        if (c < 1 || c > 4) doc.fail(f.key("configuration"), cn, "unknown configuration preset", describe(cn), kPresets);
        r.configuration = static_cast<int>(c);
      }
    } else if (f.has("roller_angles_deg")) {
      const YAML::Node a = f.get("roller_angles_deg");
      const std::string k = f.key("roller_angles_deg");
      if (!a.IsSequence() || a.size() != 4)
        doc.fail(k, a, "wrong type or length", describe(a), "a list of 4 roller angles [deg], wheels 1..4");
      r.configuration = 0;
      for (std::size_t i = 0; i < 4; ++i) r.roller_angles_deg[i] = read_number(doc, a[i], k + "." + std::to_string(i));
    }
    if (r.configuration != 0) r.roller_angles_deg = preset_roller_angles_deg(r.configuration);
    if (f.has("max_wheel_speed"))
      r.max_wheel_speed_rad_s = read_per_wheel(doc, f.get("max_wheel_speed"), f.key("max_wheel_speed"), "rad/s", true);
    if (f.has("max_wheel_acceleration"))
      r.max_wheel_acceleration_rad_s2 =
          read_per_wheel(doc, f.get("max_wheel_acceleration"), f.key("max_wheel_acceleration"), "rad/s^2", true);
    if (f.has("motor_time_constant"))
      r.motor_time_constant_s = read_per_wheel(doc, f.get("motor_time_constant"), f.key("motor_time_constant"), "s", false);
  }

  if (wanted(kFaults) && top.has("faults")) {
    const YAML::Node fl = top.get("faults");
    const std::string k = top.key("faults");
    if (!fl.IsSequence()) doc.fail(k, fl, "wrong type", describe(fl), "a list of {wheel, health, onset}");
    for (std::size_t i = 0; i < fl.size(); ++i) {
      const std::string ki = k + "." + std::to_string(i);
      Fields f(doc, fl[i], ki,
               {"wheel", "type", "health", "onset", "duration", "period", "duty", "speed", "detection_delay", "known_health"});
      f.require("wheel", "wheel: 1..4 or front_left | rear_left | rear_right | front_right (or FL | RL | RR | FR)");
      const YAML::Node w = f.get("wheel");
      const std::string wtext = read_string(doc, w, f.key("wheel"));
      const auto idx = parse_wheel(wtext);
      if (!idx)
        doc.fail(f.key("wheel"), w, "no such wheel", describe(w), "1..4 or front_left, rear_left, rear_right, front_right (or FL, RL, RR, FR)");
      FaultSpec fs;
      fs.wheel = *idx;
      if (f.has("type"))
        fs.kind = read_choice<FaultKind>(doc, f.get("type"), f.key("type"), kFaultKindNames);
      // Each key belongs to some types only; a key another type needs is a mistake, not a no-op.
      auto only_with = [&](const char* key, std::initializer_list<FaultKind> kinds, const char* expected) {
        if (!f.has(key)) return;
        for (FaultKind kind : kinds)
          if (kind == fs.kind) return;
        doc.fail(f.key(key), f.get(key), std::string("'") + key + "' does not apply to a " + to_string(fs.kind) + " fault",
                 describe(f.get(key)), expected);
      };
      only_with("health", {FaultKind::step, FaultKind::ramp, FaultKind::intermittent},
                "no health with type stuck (the wheel delivers speed)");
      only_with("duration", {FaultKind::ramp}, "duration with type ramp only");
      only_with("period", {FaultKind::intermittent}, "period with type intermittent only");
      only_with("duty", {FaultKind::intermittent}, "duty with type intermittent only");
      only_with("speed", {FaultKind::stuck}, "speed with type stuck only");
      if (fs.kind == FaultKind::ramp) f.require("duration", "duration [s] > 0 of the ramp");
      if (fs.kind == FaultKind::intermittent) {
        f.require("period", "period [s] > 0");
        f.require("duty", "duty: the fraction of each period the fault is on, 0 < duty < 1");
      }
      if (fs.kind == FaultKind::stuck) f.require("speed", "speed [rad/s] the stuck wheel delivers");
      // onset and health: a number, or {uniform: [a, b]} drawn from the seed.
      auto uniform = [&](const char* name, std::optional<Vec2>& out) {
        if (!f.has(name) || !f.get(name).IsMap()) return false;
        Fields u(doc, f.get(name), f.key(name), {"uniform"});
        u.require("uniform", "uniform: [a, b]");
        out = read_vec2(doc, u.get("uniform"), u.key("uniform"), "[a, b], a <= b");
        return true;
      };
      if (!uniform("health", fs.health_uniform)) fs.health = f.number("health", 0.0);
      if (!uniform("onset", fs.onset_uniform_s)) fs.onset_s = f.number("onset", 0.0);
      if (fs.health_uniform) fs.health = fs.health_uniform->x();
      if (fs.onset_uniform_s) fs.onset_s = fs.onset_uniform_s->x();
      fs.duration_s = f.number("duration", 0.0);
      fs.period_s = f.number("period", 0.0);
      fs.duty = f.number("duty", 0.0);
      fs.stuck_speed_rad_s = f.number("speed", 0.0);
      if (f.has("detection_delay")) fs.detection_delay_s = f.number("detection_delay", 0.0);
      if (f.has("known_health")) fs.known_health = f.number("known_health", 0.0);
      s.faults.push_back(fs);
    }
  }

  if (wanted(kController) && top.has("controller")) {
    Fields f(doc, top.get("controller"), top.key("controller"),
             {"allocation", "desaturation", "wls", "gain", "guidance", "los_axis", "unicycle", "health",
              "detection_delay", "fdi", "lookahead", "hold"});
    ControllerSpec& c = s.controller;
    if (f.has("allocation"))
      c.allocation = read_choice<Allocation>(doc, f.get("allocation"), f.key("allocation"), kAllocationNames);
    if (f.has("desaturation"))
      c.desaturation = read_choice<Desaturation>(doc, f.get("desaturation"), f.key("desaturation"), kDesaturationNames);
    if (f.has("wls")) {
      Fields w(doc, f.get("wls"), f.key("wls"), {"gamma", "twist_weight", "max_iterations"});
      WlsParams& q = c.wls.emplace();
      q.gamma = w.number("gamma", q.gamma);
      if (w.has("twist_weight"))
        q.twist_weight = read_vec3(doc, w.get("twist_weight"), w.key("twist_weight"), "[w_u s/m, w_v s/m, w_r s/rad]");
      if (w.has("max_iterations")) {
        q.max_iterations = read_integer(doc, w.get("max_iterations"), w.key("max_iterations"));  // range: make_model
      }
    }
    if (f.has("gain")) {
      const YAML::Node g = f.get("gain");
      if (g.IsSequence()) {
        c.gain = read_vec3(doc, g, f.key("gain"), "a number or [kx, ky, kpsi] [1/s]");
        c.gain_is_scalar = false;
      } else {
        const double kp = read_number(doc, g, f.key("gain"));
        c.gain = Vec3::Constant(kp);
        c.gain_is_scalar = true;
      }
    }
    if (f.has("guidance"))
      c.guidance = read_choice<Guidance>(doc, f.get("guidance"), f.key("guidance"), kGuidanceNames);
    if (f.has("los_axis")) {
      c.los_axis = read_choice<LosAxis>(doc, f.get("los_axis"), f.key("los_axis"), kLosAxisNames);
    }
    if (f.has("unicycle")) {
      Fields u(doc, f.get("unicycle"), f.key("unicycle"),
               {"k_x", "k_y", "k_theta", "k_psi", "polar_gamma", "polar_k", "polar_h", "capture_radius"});
      UnicycleGains& g = c.unicycle.emplace();
      g.k_x_1_s = u.number("k_x", g.k_x_1_s);
      g.k_y_1_m2 = u.number("k_y", g.k_y_1_m2);
      g.k_theta_1_m = u.number("k_theta", g.k_theta_1_m);
      g.k_psi_1_s = u.number("k_psi", g.k_psi_1_s);
      g.polar_gamma_1_s = u.number("polar_gamma", g.polar_gamma_1_s);
      g.polar_k_1_s = u.number("polar_k", g.polar_k_1_s);
      g.polar_h = u.number("polar_h", g.polar_h);
      g.capture_radius_m = u.number("capture_radius", g.capture_radius_m);
    }
    if (f.has("health")) {
      c.health = read_choice<HealthMode>(doc, f.get("health"), f.key("health"), kHealthModeNames);
    }
    if (f.has("fdi")) {
      Fields d(doc, f.get("fdi"), f.key("fdi"),
               {"cusum_drift", "cusum_threshold", "forgetting", "min_excitation", "hysteresis", "hold", "dead_health", "window"});
      FdiParams& q = c.fdi.emplace();
      q.cusum_drift = d.number("cusum_drift", q.cusum_drift);
      q.cusum_threshold = d.number("cusum_threshold", q.cusum_threshold);
      q.forgetting = d.number("forgetting", q.forgetting);
      q.min_excitation_rad_s = d.number("min_excitation", q.min_excitation_rad_s);
      q.hysteresis = d.number("hysteresis", q.hysteresis);
      q.hold_s = d.number("hold", q.hold_s);
      q.dead_health = d.number("dead_health", q.dead_health);
      if (d.has("window")) q.window_s = d.number("window", 0.0);
    }
    c.detection_delay_s = f.number("detection_delay", 0.0);
    c.lookahead_s = f.number("lookahead", 0.0);
    if (f.has("hold"))
      c.hold = read_choice<Hold>(doc, f.get("hold"), f.key("hold"), kHoldNames);
  }

  if (wanted(kTrajectory)) s.trajectory = read_trajectory(doc, top.get("trajectory"), top.key("trajectory"));

  if (wanted(kInitialPose) && top.has("initial_pose"))
    s.initial_pose = Pose(read_vec3(doc, top.get("initial_pose"), top.key("initial_pose"), "[x m, y m, psi rad]"));

  if (wanted(kSensors) && top.node().IsMap() && top.get("sensors").IsDefined()) {
    const YAML::Node sn = top.get("sensors");
    if (sn.IsNull())
      doc.fail(top.key("sensors"), sn, "empty sensors section", "nothing",
               "a mapping; sensors: {} for the default encoders (noise " +
                   format_number(limits::kDefaultEncoderNoise_rad_s) + " rad/s)");
    SensorSpec& d = s.sensors;
    d.present = true;
    {
      Fields f(doc, sn, top.key("sensors"), {"encoders", "pose", "current"});
      if (f.has("encoders")) {
        Fields e(doc, f.get("encoders"), f.key("encoders"), {"noise", "ticks_per_revolution"});
        d.encoder_noise_rad_s = e.number("noise", d.encoder_noise_rad_s);
        if (e.has("ticks_per_revolution")) {
          const YAML::Node t_node = e.get("ticks_per_revolution");
          if (t_node.IsScalar() && t_node.Scalar() == "none") {
            d.encoder_ticks_per_rev = 0;  // an ideal encoder: no quantisation
          } else {
            const long long t = read_integer(doc, t_node, e.key("ticks_per_revolution"));
            if (t < 1)
              doc.fail(e.key("ticks_per_revolution"), t_node, "must be positive", describe(t_node),
                       "an integer >= 1, or none for no quantisation (default " +
                           format_number(limits::kDefaultEncoderTicksPerRev) + ")");
            d.encoder_ticks_per_rev = static_cast<double>(t);
          }
        }
      }
      if (f.has("current")) {
        Fields q(doc, f.get("current"), f.key("current"), {"noise"});
        d.current_given = true;
        if (q.has("noise")) d.current_noise_Nm = q.number("noise", 0.0);
      }
      if (f.has("pose")) {
        Fields q(doc, f.get("pose"), f.key("pose"), {"noise_xy", "noise_psi"});
        d.pose_noise_m = q.number("noise_xy", d.pose_noise_m);
        d.pose_noise_rad = q.number("noise_psi", d.pose_noise_rad);
      }
    }
  }

  if (wanted(kPlant) && top.has("plant")) {
    // Every key but type belongs to the dynamic plant: given with the kinematic one, it is an error at that key.
    Fields f(doc, top.get("plant"), top.key("plant"),
             {"type", "mass", "yaw_inertia", "com_offset", "wheel_inertia", "wheel_damping", "friction", "slip_velocity",
              "rolling_resistance", "wheel_radius", "substeps", "motor"});
    PlantSpec& p = s.plant.emplace();
    if (f.has("type")) p.type = read_choice<PlantType>(doc, f.get("type"), f.key("type"), kPlantTypeNames);
    if (p.type == PlantType::kinematic)
      for (const char* k : {"mass", "yaw_inertia", "com_offset", "wheel_inertia", "wheel_damping", "friction", "slip_velocity",
                            "rolling_resistance", "wheel_radius", "substeps", "motor"})
        if (f.has(k))
          doc.fail(f.key(k), f.get(k), "a key of the dynamic plant, but the plant is kinematic",
                   f.has("type") ? "plant.type kinematic" : "no plant.type (the default is kinematic)",
                   "plant.type: dynamic, or no " + std::string(k) + " key");
    p.mass_kg = f.number("mass", p.mass_kg);
    p.yaw_inertia_kgm2 = f.number("yaw_inertia", p.yaw_inertia_kgm2);
    if (f.has("com_offset")) p.com_offset_m = read_vec2(doc, f.get("com_offset"), f.key("com_offset"), "[c_x m, c_y m]");
    p.wheel_inertia_kgm2 = f.number("wheel_inertia", p.wheel_inertia_kgm2);
    p.wheel_damping_Nms = f.number("wheel_damping", p.wheel_damping_Nms);
    p.friction = f.number("friction", p.friction);
    p.slip_velocity_m_s = f.number("slip_velocity", p.slip_velocity_m_s);
    p.rolling_resistance = f.number("rolling_resistance", p.rolling_resistance);
    if (f.has("wheel_radius")) p.wheel_radius_m = f.number("wheel_radius", 0.0);
    if (f.has("substeps")) {
      const long long n = read_integer(doc, f.get("substeps"), f.key("substeps"));
      if (n < 1 || n > limits::kMaxPlantSubsteps)
        doc.fail(f.key("substeps"), f.get("substeps"), "out of range", describe(f.get("substeps")),
                 "an integer 1 .. " + std::to_string(limits::kMaxPlantSubsteps));
      p.substeps = static_cast<int>(n);
    }
    if (f.has("motor")) {
      Fields m(doc, f.get("motor"), f.key("motor"), {"stall_torque", "free_speed", "max_torque", "kp", "ki", "period"});
      MotorSpec& mo = p.motor;
      mo.stall_torque_Nm = m.number("stall_torque", mo.stall_torque_Nm);
      mo.free_speed_rad_s = m.number("free_speed", mo.free_speed_rad_s);
      // tau_max defaults to the stall torque given (no current limit below it).
      mo.max_torque_Nm = m.number("max_torque", mo.stall_torque_Nm);
      mo.kp_Nms = m.number("kp", mo.kp_Nms);
      mo.ki_Nm = m.number("ki", mo.ki_Nm);
      if (m.has("period")) mo.period_s = m.number("period", 0.0);
    }
  }

  if (wanted(kSimulation)) {
    if (!top.has("simulation"))
      doc.fail(top.key("simulation"), root, "missing required section 'simulation'", "", "simulation: {duration: ...}");
    Fields f(doc, top.get("simulation"), top.key("simulation"), {"dt", "duration", "integrator", "seed", "steady_window"});
    SimulationSpec& sim = s.simulation;
    sim.dt_s = f.number("dt", sim.dt_s);
    sim.duration_s = f.required_number("duration", "duration [s] > 0");
    if (f.has("integrator"))
      sim.integrator = read_choice<Integrator>(doc, f.get("integrator"), f.key("integrator"), kIntegratorNames);
    if (f.has("seed")) {
      sim.seed = read_seed(doc, f.get("seed"), f.key("seed"));
    }
    if (f.has("steady_window")) sim.steady_window_s = f.number("steady_window", 0.0);
  }
}

}  // namespace

Scenario read_scenario(const Document& doc, const YAML::Node& root, const std::string& pre) {
  Scenario s;
  read_sections(doc, root, pre, (1u << kSections) - 1, s);
  return s;
}

Scenario read_scenario_section(const Document& doc, const YAML::Node& root, const std::string& pre, Section section) {
  Scenario s;
  read_sections(doc, root, pre, 1u << section, s);
  return s;
}

FaultSpec step_fault(int wheel, const NumberOrUniform& health, const NumberOrUniform& onset) {
  FaultSpec fs;  // type step; duration, period, duty and speed 0, as read_sections leaves them without their keys
  fs.wheel = wheel;
  fs.health_uniform = health.uniform;
  fs.health = health.uniform ? health.uniform->x() : health.value;
  fs.onset_uniform_s = onset.uniform;
  fs.onset_s = onset.uniform ? onset.uniform->x() : onset.value;
  return fs;
}

Model plan_scenario(const Document& doc, const Scenario& s, const std::string& pre) {
  try {
    return make_model(s);
  } catch (const ScenarioError& e) {
    const std::string key = join_key(pre, field_key(e.field()));
    // Keys derived from speed/period point at whichever the file gave.
    throw InputError(doc.where(key) + ": " + join_key(pre, error_message(e)));
  }
}

}  // namespace ftcsim::io

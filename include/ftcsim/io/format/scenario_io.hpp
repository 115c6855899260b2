// Scenario YAML <-> ftcsim::Scenario, and core validation errors mapped to file locations.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ftcsim/core/model.hpp"
#include "ftcsim/io/format/yaml_tree.hpp"

namespace ftcsim::io {

// The top-level sections of a scenario, in the order of Section. read_scenario reads each into its own member of
// Scenario and looks at no other key for it (the sweep planner relies on that).
enum Section : int { kName, kRobot, kFaults, kController, kTrajectory, kInitialPose, kSensors, kPlant, kSimulation, kSections };
inline constexpr std::string_view kScenarioSections[kSections] = {"name",       "robot",        "faults",  "controller",
                                                                  "trajectory", "initial_pose", "sensors", "plant",
                                                                  "simulation"};

// Reads the scenario keys of `node` (the document root, or an inline sweep base). Throws InputError.
Scenario read_scenario(const Document& doc, const YAML::Node& node, const std::string& key_prefix = "");
// Only the section `section` of `node`, into a Scenario otherwise at its defaults: the same as read_scenario's
// for a document whose other sections read without error.
Scenario read_scenario_section(const Document& doc, const YAML::Node& node, const std::string& key_prefix, Section section);
// A number, or {uniform: [a, b]} drawn from the seed (a fault's health or onset).
struct NumberOrUniform {
  double value{0.0};
  std::optional<Vec2> uniform;
};
// The fault the faults section reads from {wheel: W, health: H, onset: O} (wheel 0-based), without YAML: the
// sweep grid's faults axis (tests/test_sweep.cpp holds the two equal).
FaultSpec step_fault(int wheel, const NumberOrUniform& health, const NumberOrUniform& onset);
// make_model with each ScenarioError turned into an InputError at the offending key's location.
Model plan_scenario(const Document& doc, const Scenario& s, const std::string& key_prefix = "");

// A reference CSV (columns t, x, y, psi and optionally x_dot, y_dot, psi_dot, by name, in any order). `file` is
// taken relative to the directory of `relative_to` (the scenario that names it) unless it is absolute. Throws
// InputError at FILE:LINE:COL.
SampleTable read_reference_csv(const std::string& file, const std::string& relative_to);

// The scenario with every default explicit, as canonical YAML: running it gives the same result.
std::string resolved_yaml(const Scenario& s, const Model& model);
// Its seed line, with the newline before and after (written only when a case draws from the seed).
std::string resolved_seed_line(std::uint64_t seed);

// --- typed accessors shared with the sweep reader ---
double read_number(const Document& doc, const YAML::Node& n, const std::string& key);
long long read_integer(const Document& doc, const YAML::Node& n, const std::string& key);
// simulation.seed: a plain decimal unsigned 64-bit integer (a double would lose digits above 2^53).
std::uint64_t read_seed(const Document& doc, const YAML::Node& n, const std::string& key);
std::string read_string(const Document& doc, const YAML::Node& n, const std::string& key);
// Checks that `node` is a mapping whose keys are all in `allowed`; suggests the closest one.
void check_keys(const Document& doc, const YAML::Node& node, const std::string& key,
                std::initializer_list<std::string_view> allowed);
void check_keys(const Document& doc, const YAML::Node& node, const std::string& key,
                std::span<const std::string_view> allowed);
std::string closest(std::string_view word, std::initializer_list<std::string_view> options);
std::string closest(std::string_view word, std::span<const std::string_view> options);
std::string join_key(const std::string& prefix, const std::string& key);

}  // namespace ftcsim::io

// The one exception type for invalid scenarios. It names the field, the value and what was expected; the io
// layer turns the field into the file's key path and adds FILE:LINE:COL.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "ftcsim/core/field.hpp"

namespace ftcsim {

class ScenarioError : public std::runtime_error {
 public:
  // problem and expected may name other fields as {0}, {1}, ...: the entries of `mentions`.
  // got: the offending value as text (may be empty).
  ScenarioError(Field field, std::string problem, std::string got = {}, std::string expected = {}, Hint hint = {},
                std::vector<Field> mentions = {});

  const Field& field() const { return field_; }
  const std::string& problem() const { return problem_; }
  const std::string& got() const { return got_; }
  const std::string& expected() const { return expected_; }
  const Hint& hint() const { return hint_; }
  const std::vector<Field>& mentions() const { return mentions_; }

 private:
  Field field_;
  std::string problem_, got_, expected_;
  Hint hint_;
  std::vector<Field> mentions_;
};

// A warning of make_model: the scenario is valid but likely not what was meant. Same conventions.
struct Warning {
  Field field;
  std::string message;
  Hint hint{};
  std::vector<Field> mentions{};
};

}  // namespace ftcsim

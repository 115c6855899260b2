// The one exception type for invalid scenarios. It names the key path, the value and what was expected;
// the I/O layer adds FILE:LINE:COL from the key path.
#pragma once
#include <stdexcept>
#include <string>

namespace ftcsim {

class ScenarioError : public std::runtime_error {
 public:
  // key: dotted key path, e.g. "faults.1.wheel"; got: the offending value as text (may be empty).
  ScenarioError(std::string key, std::string problem, std::string got = {}, std::string expected = {});

  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  const std::string& got() const { return got_; }
  const std::string& expected() const { return expected_; }
  // "KEY: problem (got VALUE; expected ...)"
  std::string message() const;

 private:
  std::string key_, problem_, got_, expected_;
};

}  // namespace ftcsim

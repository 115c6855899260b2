#include "ftcsim/core/error.hpp"


namespace ftcsim {

namespace {
std::string compose(const std::string& key, const std::string& problem, const std::string& got,
                    const std::string& expected) {
  std::string m = key.empty() ? problem : key + ": " + problem;
  if (!got.empty() || !expected.empty()) {
    m += " (";
    if (!got.empty()) m += "got " + got;
    if (!got.empty() && !expected.empty()) m += "; ";
    if (!expected.empty()) m += "expected " + expected;
    m += ")";
  }
  return m;
}
}  // namespace

ScenarioError::ScenarioError(std::string key, std::string problem, std::string got, std::string expected)
    : std::runtime_error(compose(key, problem, got, expected)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      got_(std::move(got)),
      expected_(std::move(expected)) {}

std::string ScenarioError::message() const { return what(); }

}  // namespace ftcsim

#include "ftcsim/core/error.hpp"

namespace ftcsim {

// what() is the problem alone: only io knows the field's name in the file.
ScenarioError::ScenarioError(Field field, std::string problem, std::string got, std::string expected, Hint hint,
                             std::vector<Field> mentions)
    : std::runtime_error(problem),
      field_(field),
      problem_(std::move(problem)),
      got_(std::move(got)),
      expected_(std::move(expected)),
      hint_(hint),
      mentions_(std::move(mentions)) {}

}  // namespace ftcsim

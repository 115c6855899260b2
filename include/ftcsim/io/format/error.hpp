// Input errors carry a complete one-line message: "FILE:LINE:COL: KEY: what (got VALUE; expected ...)".
#pragma once
#include <stdexcept>
#include <string>

namespace ftcsim::io {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "KEY: problem (got GOT; expected EXPECTED)", leaving out what is empty.
std::string problem_message(const std::string& key, const std::string& problem, const std::string& got = {},
                            const std::string& expected = {});
// "LOC: " and the problem_message.
std::string input_message(const std::string& loc, const std::string& key, const std::string& problem,
                          const std::string& got = {}, const std::string& expected = {});

// Output could not be written (disk, permissions).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ftcsim::io

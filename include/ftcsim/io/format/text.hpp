// Small text helpers shared by the io layers.
#pragma once
#include <string>
#include <vector>

namespace ftcsim::io {

// The items with `sep` between them.
std::string join(const std::vector<std::string>& v, const char* sep);
// The text on one line: newlines and carriage returns become spaces (a runs.csv error field).
std::string one_line(std::string s);

}  // namespace ftcsim::io

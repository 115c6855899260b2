// Small text helpers shared by the io layers.
#pragma once
#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace ftcsim::io {

// The items with `sep` between them.
std::string join(const std::vector<std::string>& v, const char* sep);
// The text on one line: newlines and carriage returns become spaces (a runs.csv error field).
std::string one_line(std::string s);
// All of `in`, read in blocks; nothing once it passes `max_bytes` (a pipe, device or growing file reports no
// size that could be trusted). Check in.bad() after.
std::optional<std::string> read_at_most(std::istream& in, std::size_t max_bytes);

}  // namespace ftcsim::io

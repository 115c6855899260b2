// Numbers as text for messages: the shortest text that reads back as the same double.
#pragma once
#include <string>

namespace ftcsim {

std::string format_number(double v);
// The same text appended to out, without a temporary (the rows of a sweep).
void append_number(std::string& out, double v);
// For derived figures in warnings, where the last bits mean nothing: `digits` significant digits, %g style.
std::string format_significant(double v, int digits);

}  // namespace ftcsim

// Numbers as text for messages: the shortest text that reads back as the same double.
#pragma once
#include <string>

namespace ftcsim {

std::string format_number(double v);
// For derived figures in warnings, where the last bits mean nothing: `digits` significant digits, %g style.
std::string format_significant(double v, int digits);

}  // namespace ftcsim

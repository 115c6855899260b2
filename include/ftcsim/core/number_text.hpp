// Numbers as text for messages: the shortest text that reads back as the same double.
#pragma once
#include <string>

namespace ftcsim {

std::string format_number(double v);

}  // namespace ftcsim

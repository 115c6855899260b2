#include "ftcsim/core/number_text.hpp"

#include <charconv>
#include <cmath>

namespace ftcsim {

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
  } else if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
  } else {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
  }
}

std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

std::string format_significant(double v, int digits) {
  if (!std::isfinite(v)) return format_number(v);
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  return std::string(buf, r.ptr);
}

}  // namespace ftcsim

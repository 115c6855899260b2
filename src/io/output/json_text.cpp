#include "ftcsim/io/output/json_text.hpp"

#include <cmath>

namespace ftcsim::io {

void JsonText::element() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!empty_.empty()) {
    if (!empty_.back()) text_ += ',';
    empty_.back() = false;
  }
}

JsonText& JsonText::open(char bracket) {
  element();
  text_ += bracket;
  empty_.push_back(true);
  return *this;
}
JsonText& JsonText::close(char bracket) {
  text_ += bracket;
  empty_.pop_back();
  return *this;
}

JsonText& JsonText::key(std::string_view k) {
  value(k);
  text_ += ':';
  after_key_ = true;
  return *this;
}

JsonText& JsonText::value(double v) {
  element();
  if (!std::isfinite(v)) {
    text_ += "null";
    return *this;
  }
  char buf[64];
  char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, v);  // the digits nlohmann's dump writes
  text_.append(buf, end);
  return *this;
}

JsonText& JsonText::value(bool v) {
  element();
  text_ += v ? "true" : "false";
  return *this;
}

JsonText& JsonText::value(std::nullptr_t) {
  element();
  text_ += "null";
  return *this;
}

JsonText& JsonText::value(std::string_view v) {
  element();
  bool plain = true;  // printable ASCII without quote or backslash: written as it is
  for (const char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') {
      plain = false;
      break;
    }
  }
  if (plain) {
    text_ += '"';
    text_ += v;
    text_ += '"';
  } else {
    text_ += nlohmann::ordered_json(std::string(v)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return *this;
}

JsonText& JsonText::value(const nlohmann::ordered_json& v) {
  using T = nlohmann::ordered_json::value_t;
  switch (v.type()) {
    case T::null: return value(nullptr);
    case T::boolean: return value(v.get<bool>());
    case T::number_integer: return value(v.get<std::int64_t>());
    case T::number_unsigned: return value(v.get<std::uint64_t>());
    case T::number_float: return value(v.get<double>());
    case T::string: return value(v.get_ref<const std::string&>());
    case T::array:
      begin_array();
      for (const auto& e : v) value(e);
      return end_array();
    case T::object:
      begin_object();
      for (const auto& [k, e] : v.items()) key(k).value(e);
      return end_object();
    default:  // binary and discarded: not written by ftcsim
      element();
      text_ += v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      return *this;
  }
}

nlohmann::ordered_json& JsonBuilder::place(nlohmann::ordered_json v) {
  if (open_.empty()) {
    root_ = std::move(v);
    return root_;
  }
  nlohmann::ordered_json& parent = *open_.back();
  if (parent.is_array()) {
    parent.push_back(std::move(v));
    return parent.back();
  }
  return parent[key_] = std::move(v);
}

}  // namespace ftcsim::io

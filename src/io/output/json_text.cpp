#include "ftcsim/io/output/json_text.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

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

namespace {
constexpr std::uint64_t kOnes = 0x0101010101010101ULL, kHighs = 0x8080808080808080ULL;
// Any byte of w below n (n <= 128), as a nonzero word: exact, no false positive.
constexpr std::uint64_t any_below(std::uint64_t w, std::uint64_t n) { return (w - kOnes * n) & ~w & kHighs; }
constexpr std::uint64_t any_zero(std::uint64_t w) { return any_below(w, 1); }
bool plain_byte(unsigned char c) { return c >= 0x20 && c <= 0x7e && c != '"' && c != '\\'; }
// Printable ASCII without quote or backslash: written between quotes as it is. Eight bytes at a time.
bool plain(std::string_view v) {
  const char* p = v.data();
  std::size_t n = v.size();
  for (; n >= 8; p += 8, n -= 8) {
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    if ((w & kHighs) | any_below(w, 0x20) | any_zero(w ^ (kOnes * 0x7f)) | any_zero(w ^ (kOnes * '"')) |
        any_zero(w ^ (kOnes * '\\')))
      return false;
  }
  for (; n > 0; ++p, --n)
    if (!plain_byte(static_cast<unsigned char>(*p))) return false;
  return true;
}
}  // namespace

// `"k"` and a suffix in one append (a key's colon).
void JsonText::quoted(std::string_view v, std::string_view suffix) {
  if (!plain(v)) {
    text_ += nlohmann::ordered_json(std::string(v)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    text_ += suffix;
    return;
  }
  const std::size_t n = text_.size();
  text_.resize(n + v.size() + 2 + suffix.size());
  char* p = text_.data() + n;
  *p++ = '"';
  if (!v.empty()) std::memcpy(p, v.data(), v.size());
  p += v.size();
  *p++ = '"';
  if (!suffix.empty()) std::memcpy(p, suffix.data(), suffix.size());
}

JsonText& JsonText::key(std::string_view k) {
  element();
  quoted(k, ":");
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
  quoted(v, {});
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

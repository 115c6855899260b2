// JSON written as it is built, byte for byte what nlohmann::ordered_json::dump() gives for the same document
// (compact, UTF-8 kept, invalid UTF-8 replaced), without building the tree: a sweep writes one line a case.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace ftcsim::io {

class JsonText {
 public:
  JsonText& begin_object() { return open('{'); }
  JsonText& end_object() { return close('}'); }
  JsonText& begin_array() { return open('['); }
  JsonText& end_array() { return close(']'); }
  JsonText& key(std::string_view k);
  JsonText& value(double v);  // shortest round-trip digits as nlohmann writes them; NaN and infinities: null
  JsonText& value(bool v);
  JsonText& value(std::nullptr_t);
  JsonText& value(std::string_view v);
  JsonText& value(const char* v) { return value(std::string_view(v)); }
  JsonText& value(const std::string& v) { return value(std::string_view(v)); }
  JsonText& value(const nlohmann::ordered_json& v);
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonText& value(T v) {
    element();
    char buf[24];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);  // std::to_string's digits
    return *this;
  }
  const std::string& str() const& { return text_; }
  std::string str() && { return std::move(text_); }
  void reserve(std::size_t bytes) { text_.reserve(bytes); }

 private:
  JsonText& open(char bracket);
  JsonText& close(char bracket);
  void element();  // the comma before an element, unless it follows a key or opens its container
  void quoted(std::string_view v, std::string_view suffix);
  std::string text_;
  std::vector<bool> empty_;  // per open container: nothing written into it yet
  bool after_key_{false};
};

// The same calls building an ordered_json, so that one writer function serves summary.json and runs.jsonl.
class JsonBuilder {
 public:
  JsonBuilder& begin_object() { return open(nlohmann::ordered_json::object()); }
  JsonBuilder& end_object() { return close(); }
  JsonBuilder& begin_array() { return open(nlohmann::ordered_json::array()); }
  JsonBuilder& end_array() { return close(); }
  JsonBuilder& key(std::string_view k) {
    key_ = std::string(k);
    return *this;
  }
  template <class T>
  JsonBuilder& value(T&& v) {
    place(nlohmann::ordered_json(std::forward<T>(v)));
    return *this;
  }
  nlohmann::ordered_json take() { return std::move(root_); }

 private:
  nlohmann::ordered_json& place(nlohmann::ordered_json v);
  JsonBuilder& open(nlohmann::ordered_json v) {
    open_.push_back(&place(std::move(v)));
    return *this;
  }
  JsonBuilder& close() {
    open_.pop_back();
    return *this;
  }
  nlohmann::ordered_json root_;
  std::vector<nlohmann::ordered_json*> open_;  // the open containers, innermost last (a parent does not grow
                                               // while its child is open, so the pointers stay valid)
  std::string key_;
};

}  // namespace ftcsim::io

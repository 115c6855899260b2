#include "ftcsim/io/format/yaml_tree.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/text.hpp"

namespace ftcsim::io {

std::string problem_message(const std::string& key, const std::string& problem, const std::string& got,
                            const std::string& expected) {
  std::string m = key.empty() ? problem : key + ": " + problem;
  if (!got.empty() || !expected.empty()) {
    m += " (";
    if (!got.empty()) m += "got " + got;
    if (!got.empty() && !expected.empty()) m += "; ";
    if (!expected.empty()) m += "expected " + expected;
    m += ")";
  }
  return m;
}

std::string input_message(const std::string& loc, const std::string& key, const std::string& problem,
                          const std::string& got, const std::string& expected) {
  return loc + ": " + problem_message(key, problem, got, expected);
}

namespace {

std::string compose(const std::string& loc, const std::string& key, const std::string& problem,
                    const std::string& got, const std::string& expected) {
  return input_message(loc, key, problem, got, expected);
}

std::string at(const std::string& source, int line0, int col0) {
  return fmt::format("{}:{}:{}", source, line0 + 1, col0 + 1);
}

// Streams parser events to bound depth and alias expansion before any node tree is built.
class LimitChecker : public YAML::EventHandler {
 public:
  explicit LimitChecker(std::string source) : source_(std::move(source)) {}
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents_ > 1) throw InputError(compose(at(source_, m.line, m.pos >= 0 ? m.column : 0), "",
                                                   "more than one YAML document", "'---'", "a single document"));
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    for (const Open& o : stack_)
      if (o.anchor == a)
        throw InputError(compose(at(source_, m.line, m.column), "", "an alias refers to a node that contains it",
                                 "a cycle", "aliases only to complete nodes"));
    auto it = sizes_.find(a);
    add(m, it == sizes_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t start;
  };
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    if (a) sizes_[a] = 1;
  }
  void add(const YAML::Mark& m, std::size_t n) {
    nodes_ += n;
    if (nodes_ > limits::kMaxYamlNodes)
      throw InputError(compose(at(source_, m.line, m.column), "", "too many YAML nodes (alias expansion?)",
                               "more than " + std::to_string(limits::kMaxYamlNodes),
                               "at most " + std::to_string(limits::kMaxYamlNodes) + " after expanding aliases"));
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    stack_.push_back({a, nodes_});
    if (static_cast<int>(stack_.size()) > limits::kMaxYamlDepth)
      throw InputError(compose(at(source_, m.line, m.column), "", "YAML nested too deeply",
                               "depth " + std::to_string(stack_.size()),
                               "at most " + std::to_string(limits::kMaxYamlDepth) + " levels"));
  }
  void close() {
    const Open o = stack_.back();
    stack_.pop_back();
    if (o.anchor) sizes_[o.anchor] = nodes_ - o.start + 1;
  }
  std::string source_;
  int documents_{0};
  std::size_t nodes_{0};
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, std::size_t> sizes_;
};

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

void check_yaml_limits(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    LimitChecker checker(source);
    while (parser.HandleNextDocument(checker)) {
    }
  } catch (const YAML::ParserException& e) {
    throw InputError(compose(at(source, e.mark.line, e.mark.column), "", "YAML syntax error: " + e.msg, "", ""));
  }
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) {
    std::string s;
    for (unsigned char c : n.Scalar()) {
      if (c < 0x20 || c == 0x7f)
        s += fmt::format("\\x{:02x}", c);  // keep the message on one printable line
      else
        s += static_cast<char>(c);
    }
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return n.Tag() == "!" ? "'" + s + "'" : s;
  }
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  return "a mapping";
}

Document Document::load_text(const std::string& text, const std::string& source, Checks checks) {
  if (checks == kCheck) check_yaml_limits(text, source);
  Document d;
  d.source_ = source;
  d.text_ = text;
  try {
    d.root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(compose(at(source, e.mark.line, e.mark.column), "", "YAML syntax error: " + e.msg, "", ""));
  }
  if (!d.root_.IsDefined() || d.root_.IsNull())
    throw InputError(compose(source + ":1:1", "", "the file is empty", "", "a YAML mapping"));
  if (!d.root_.IsMap())
    throw InputError(compose(d.where("", d.root_), "", "the top level is not a mapping", describe(d.root_),
                             "a mapping of keys to values"));
  if (checks == kCheck) check_duplicate_keys(d, d.root_, "");
  return d;
}

Document Document::clone() const {
  Document d(*this);
  d.root_.reset(YAML::Clone(root_));  // reset, not =: assignment would rebind the shared node itself
  return d;
}

Document Document::load_file(const std::string& path, bool regular_only) {
  const bool from_stdin = path == "-";
  const std::string name = from_stdin ? "<stdin>" : path;
  struct stat st {};
  if (!from_stdin) {
    if (::stat(path.c_str(), &st) != 0)
      throw InputError(compose(path, "", "cannot open file", "no such file", "an existing YAML file"));
    if (S_ISDIR(st.st_mode)) throw InputError(compose(path, "", "is a directory", "a directory", "a YAML file"));
    if (regular_only && !S_ISREG(st.st_mode))
      throw InputError(compose(path, "", "is not a regular file", "a FIFO, socket or device", "a YAML file"));
    if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > limits::kMaxInputFileBytes)
      throw InputError(compose(path, "", "file too large", std::to_string(st.st_size) + " bytes",
                               "at most " + std::to_string(limits::kMaxInputFileBytes) + " bytes"));
  }
  std::ifstream file;
  if (!from_stdin) {
    file.open(path, std::ios::binary);
    if (!file) throw InputError(compose(path, "", "cannot read file", "permission denied or unreadable", "a readable file"));
  }
  std::istream& in = from_stdin ? std::cin : file;
  // Bounded read: pipes and devices report no size.
  const std::optional<std::string> text = read_at_most(in, limits::kMaxInputFileBytes);
  if (!text)
    throw InputError(compose(name, "", "file too large", "more than " + std::to_string(limits::kMaxInputFileBytes) + " bytes",
                             "at most " + std::to_string(limits::kMaxInputFileBytes) + " bytes"));
  if (in.bad()) throw InputError(compose(name, "", "cannot read file", "read error", "a readable file"));
  return load_text(*text, name);
}

void check_duplicate_keys(const Document& doc, const YAML::Node& node, const std::string& key, int depth) {
  if (depth > limits::kMaxYamlDepth)  // the event check refuses this first; a bound for the recursion anyway
    doc.fail(key, node, "YAML nested too deeply", "depth " + std::to_string(depth),
             "at most " + std::to_string(limits::kMaxYamlDepth) + " levels");
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) doc.fail(key, k, "mapping keys must be plain names", describe(k), "a name");
      const std::string child = key.empty() ? k.Scalar() : key + "." + k.Scalar();
      if (!seen.insert(k.Scalar()).second)
        throw InputError(compose(doc.where(child, k), child, "duplicate key", k.Scalar() + " given twice",
                                 "each key once per mapping"));
      check_duplicate_keys(doc, it->second, child, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_duplicate_keys(doc, node[i], key.empty() ? std::to_string(i) : key + "." + std::to_string(i), depth + 1);
  }
}

void Document::apply_set(const std::string& assignment, const std::string& prefix) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(compose("--set " + assignment, "", "expected KEY.PATH=VALUE", assignment,
                             "for example controller.gain=3"));
  const std::string user_key = assignment.substr(0, eq);
  const std::string key = prefix.empty() ? user_key : prefix + "." + user_key;
  const std::string text = assignment.substr(eq + 1);
  const std::string src = "--set " + user_key;
  check_yaml_limits(text, src);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(compose(fmt::format("{}={}:1:{}", src, text, e.mark.column + 1), key, "YAML syntax error: " + e.msg, "", ""));
  }
  overrides_.push_back({key, fmt::format("--set {}={}", user_key, text), true});
  check_duplicate_keys(*this, value, key);
  assign(key, value, src);
}

void Document::apply_value(const std::string& key, const std::string& value_text, const std::string& location) {
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(compose(location, key, "YAML syntax error: " + e.msg, "", ""));
  }
  overrides_.push_back({key, location, false});
  assign(key, value, location);
}

void Document::assign(const std::string& key, const YAML::Node& value, const std::string& src) {
  // Counted before anything is built: a key deeper than a file may nest names nothing ftcsim reads, and
  // building its path took quadratic time.
  if (const auto n = static_cast<std::size_t>(std::count(key.begin(), key.end(), '.')) + 1;
      n > static_cast<std::size_t>(limits::kMaxYamlDepth))
    throw InputError(compose(src, key.substr(0, 80) + (key.size() > 80 ? "..." : ""), "key too deep",
                             std::to_string(n) + " parts", "at most " + std::to_string(limits::kMaxYamlDepth)));
  const auto parts = split_key(key);
  YAML::Node cur = root_;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part.empty()) throw InputError(compose(src, key, "empty key in path", key, "names separated by single dots"));
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      if (!is_index(part) || std::stoul(part) >= cur.size())
        throw InputError(compose(src, key, "no such list element", part,
                                 "an index below " + std::to_string(cur.size()) + " for " +
                                     (path.empty() ? std::string("the top level") : path)));
      YAML::Node next = cur[std::stoul(part)];
      if (last) {
        next = value;
        return;
      }
      cur.reset(next);
    } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
      YAML::Node next = cur[part];
      if (last) {
        next = value;
        return;
      }
      if (!next.IsDefined() || next.IsNull()) {
        next = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node tmp = cur[part];
      cur.reset(tmp);
    } else {
      throw InputError(compose(src, key, "cannot descend into a value", path + " is " + describe(cur),
                               "a path through mappings and lists"));
    }
    path = path.empty() ? part : path + "." + part;
  }
}

std::string Document::where(const std::string& key, const YAML::Node& node) const {
  // The last --set whose key is a prefix of `key` owns the node.
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    const std::string& k = it->key;
    if (key == k || (key.size() > k.size() && key.compare(0, k.size(), k) == 0 && key[k.size()] == '.')) {
      if (!it->from_cli) return it->label;  // a sweep grid value: its place in the sweep file
      const int col = node.IsDefined() ? node.Mark().column : 0;
      return fmt::format("{}:1:{}", it->label, (col >= 0 ? col : 0) + 1);
    }
  }
  // A key that an override created on its way down (e.g. "controler" of --set controler.gain=2).
  if (!node.IsDefined() || node.Mark().line < 0) {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
      if (it->key.size() > key.size() && it->key.compare(0, key.size(), key) == 0 && it->key[key.size()] == '.')
        return it->from_cli ? it->label + ":1:1" : it->label;
    return source_ + ":1:1";
  }
  return at(source_, node.Mark().line, node.Mark().column);
}

std::string Document::where(const std::string& key) const {
  YAML::Node cur = root_;
  YAML::Node best = root_;
  std::string reached;
  if (!key.empty()) {
    for (const auto& part : split_key(key)) {
      // A missing key yields an invalid node, which may be copied but not assigned from.
      const YAML::Node next = [&]() -> YAML::Node {
        if (cur.IsMap()) {
          const YAML::Node& ccur = cur;
          return ccur[part];
        }
        if (cur.IsSequence() && is_index(part) && std::stoul(part) < cur.size()) {
          const YAML::Node& ccur = cur;  // const: a non-const operator[] writes into the node
          return ccur[std::stoul(part)];
        }
        return YAML::Node(YAML::NodeType::Undefined);
      }();
      if (!next.IsDefined()) break;
      best.reset(next);
      cur.reset(next);
      reached = reached.empty() ? part : reached + "." + part;
    }
  }
  return where(reached, best);
}

void Document::fail(const std::string& key, const YAML::Node& node, const std::string& problem, const std::string& got,
                    const std::string& expected) const {
  throw InputError(compose(where(key, node), key, problem, got, expected));
}

}  // namespace ftcsim::io

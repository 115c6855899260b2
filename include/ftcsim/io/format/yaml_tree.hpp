// A YAML document read under limits, with duplicate-key detection, --set overrides and locations for
// error messages.
#pragma once
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace ftcsim::io {

class Document {
 public:
  // Reads and parses a file; throws InputError (missing, unreadable, too large, syntax, limits).
  // "-" reads standard input. `regular_only`: a file that another file names (a sweep's base) must be a
  // regular file: a FIFO or device there would block or never end.
  static Document load_file(const std::string& path, bool regular_only = false);
  // Parses text as if it were the file named `source`. kChecked skips the limit and duplicate-key checks, for
  // a text that passed them before (a sweep's base, parsed again for every case).
  enum Checks { kCheck, kChecked };
  static Document load_text(const std::string& text, const std::string& source, Checks checks = kCheck);
  // A deep copy that can be changed without touching this one. Its nodes have no marks, so its messages
  // carry no line numbers: redo a failure on a parsed copy for the message.
  Document clone() const;

  // Applies "KEY.PATH=VALUE" (VALUE is YAML) to the node at `prefix` (empty: the root). Throws InputError.
  void apply_set(const std::string& assignment, const std::string& prefix = "");
  // Sets KEY.PATH to the YAML `value_text`; errors under KEY are reported at `location` (e.g. the grid
  // value's FILE:LINE:COL in a sweep file).
  void apply_value(const std::string& key, const std::string& value_text, const std::string& location);

  const YAML::Node& root() const { return root_; }
  YAML::Node& root() { return root_; }
  const std::string& source() const { return source_; }
  const std::string& text() const { return text_; }

  // "FILE:LINE:COL" (1-based) of `node`, which was reached by `key` ("a.b.0.c"); --set values are
  // reported as "--set KEY=VALUE:COL".
  std::string where(const std::string& key, const YAML::Node& node) const;
  // Location of the deepest existing node along `key`.
  std::string where(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const YAML::Node& node, const std::string& problem,
                         const std::string& got = {}, const std::string& expected = {}) const;

 private:
  struct Override {
    std::string key;
    std::string label;  // "--set KEY=VALUE" (a column is appended per node), or a fixed FILE:LINE:COL
    bool from_cli{false};
  };
  void assign(const std::string& key, const YAML::Node& value, const std::string& src);
  YAML::Node root_;
  std::string source_;
  std::string text_;
  std::vector<Override> overrides_;
};

// Checks depth, expanded node count and single-document-ness by streaming events; throws InputError.
void check_yaml_limits(const std::string& text, const std::string& source);
// Throws InputError at the second occurrence of a duplicated mapping key, or at a non-scalar key.
void check_duplicate_keys(const Document& doc, const YAML::Node& node, const std::string& key, int depth = 0);

// Text of a scalar for messages, shortened.
std::string describe(const YAML::Node& n);

}  // namespace ftcsim::io

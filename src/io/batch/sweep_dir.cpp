// A sweep's output directory: stale temporaries in its staging, the manifest and JSON read with a depth limit.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/output/version.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io::detail {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// Temporaries of an atomic write that a killed process left behind (.NAME.tmp.XXXXXX) in a sweep's staging
// directory, which only ftcsim writes; the lock says no ftcsim process is writing there now.
namespace {
bool is_temporary(const fs::directory_entry& e) {
  const std::string n = e.path().filename().string();
  return n.size() > 1 && n[0] == '.' && n.find(".tmp.") != std::string::npos && e.is_regular_file();
}
}  // namespace

void remove_stale_temporaries_below(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (is_temporary(*it)) stale.push_back(it->path());
  for (const auto& p : stale) fs::remove(p, ec);
}

std::string read_all(const fs::path& p, const char* what) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string() + ": cannot read (" + what + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Nesting depth of a JSON text, counted before parsing so that a hostile file cannot exhaust the stack.
namespace {
int json_depth(const std::string& t) {
  int depth = 0, worst = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      worst = std::max(worst, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return worst;
}

}  // namespace

ordered_json parse_json(const std::string& text, const std::string& where) {
  if (json_depth(text) > kMaxJsonDepth)
    throw InputError(where + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  try {
    return ordered_json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(where + ": not valid JSON: " + e.what());
  }
}

std::string manifest_text(ordered_json inputs, std::size_t failed) {
  inputs["failed"] = failed;
  return inputs.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// The name of the first key where two manifests differ, for a one-line reason.
std::string first_difference(const ordered_json& a, const ordered_json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!b.contains(k)) return p;
      const std::string d = first_difference(v, b[k], p);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return path.empty() ? k : path + "." + k;
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole file)" : path);
}

}  // namespace ftcsim::io::detail

// libFuzzer target: merge inputs. The input is split at lines "#FILE NAME" into the files of one or more
// shard directories (NAME: s1/sweep.json, s1/runs.csv, s2/runs.jsonl, ...), which are merged into a scratch
// directory. Any doubt must end as an InputError; anything else (a crash, a sanitizer report, another
// exception, a merge that succeeds from inputs that do not hold every case once) is a finding. Built and run
// by scripts/fuzz.sh merge.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/batch/sweep.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const fs::path root = fs::temp_directory_path() / ("ftcsim-fuzz-merge-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(root, ec);
  fs::create_directories(root / "in", ec);
  std::set<std::string> dirs;
  std::size_t pos = text.rfind("#FILE ", 0) == 0 ? 0 : text.find("\n#FILE ");
  while (pos != std::string::npos) {
    const std::size_t name_at = text[pos] == '\n' ? pos + 7 : pos + 6;
    const std::size_t name_end = text.find('\n', name_at);
    if (name_end == std::string::npos) break;
    const std::string name = text.substr(name_at, name_end - name_at);
    const std::size_t next = text.find("\n#FILE ", name_end);
    const std::string body = text.substr(name_end + 1, next == std::string::npos ? std::string::npos : next - name_end);
    // NAME is DIR/FILE with plain names only: the fuzzer must not write outside its scratch directory.
    const auto slash = name.find('/');
    const bool plain = slash != std::string::npos && slash > 0 && slash + 1 < name.size() &&
                       name.find('/', slash + 1) == std::string::npos && name.find("..") == std::string::npos &&
                       name.find('\0') == std::string::npos && name.size() < 64;
    if (plain) {
      fs::create_directories(root / "in" / name.substr(0, slash), ec);
      std::ofstream(root / "in" / name, std::ios::binary) << body;
      dirs.insert((root / "in" / name.substr(0, slash)).string());
    }
    pos = next;
  }
  if (dirs.empty()) return 0;
  try {
    const ftcsim::io::SweepTotals t = ftcsim::io::merge_shards({dirs.begin(), dirs.end()}, (root / "out").string());
    // A merge that succeeded wrote every case exactly once: as many JSONL lines as cases.
    std::ifstream in(root / "out" / "runs.jsonl", std::ios::binary);
    std::size_t lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    if (lines != t.cases) {
      std::fprintf(stderr, "merge reported %zu cases but wrote %zu lines\n", t.cases, lines);
      std::abort();
    }
  } catch (const ftcsim::io::InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}

// libFuzzer target: sweep files. The input is written to a file and read with load_sweep (with the "#SET "
// lines after the YAML as --set assignments), then up to 16 of its cases, spread over the grid, are listed
// (each read and planned, as a sweep does before it runs one). Bad input must end as an InputError; anything else (a crash, a
// sanitizer report, another exception) is a finding. Built and run by scripts/fuzz.sh sweep.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/batch/sweep.hpp"

namespace {
constexpr std::size_t kMaxListed = 16;  // cases read and planned per input
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t pos = text.find("\n#SET "); pos != std::string::npos; pos = text.find("\n#SET ", pos + 1)) {
    const std::size_t end = text.find('\n', pos + 1);
    sets.push_back(text.substr(pos + 6, end == std::string::npos ? std::string::npos : end - pos - 6));
  }
  static const std::string path = "/tmp/ftcsim-fuzz-sweep-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path, std::ios::binary) << text;
  try {
    const ftcsim::io::Sweep sw = ftcsim::io::load_sweep(path, sets);
    const std::size_t every = sw.case_count / kMaxListed + 1;
    ftcsim::io::dry_run_listing(sw, ftcsim::io::Shard{1, every});
  } catch (const ftcsim::io::InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}

// libFuzzer target: scenario parsing, --set overrides, validation, the resolved-scenario round trip and a
// short bounded run. Bad input must end as an InputError; anything else (a crash, a sanitizer report, another
// exception, a round trip that changes the scenario) is a finding. Built and run by scripts/fuzz.sh.
//
// Input: YAML text; lines starting with "#SET " after the YAML are applied as --set assignments.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ftcsim/core/simulate.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/run.hpp"

namespace {
constexpr std::int64_t kMaxFuzzSteps = 20000;  // keeps each input fast; the full range is validated anyway
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t pos = text.find("\n#SET "); pos != std::string::npos; pos = text.find("\n#SET ", pos + 1)) {
    const std::size_t end = text.find('\n', pos + 1);
    sets.push_back(text.substr(pos + 6, end == std::string::npos ? std::string::npos : end - pos - 6));
  }
  try {
    ftcsim::io::Document doc = ftcsim::io::Document::load_text(text, "fuzz.yaml");
    for (const auto& s : sets) doc.apply_set(s);
    const ftcsim::io::PreparedRun run = ftcsim::io::prepare(doc, doc.root());
    // The resolved scenario must read back to exactly itself.
    const ftcsim::io::Document again = ftcsim::io::Document::load_text(run.resolved_yaml, "resolved.yaml");
    const ftcsim::io::PreparedRun rerun = ftcsim::io::prepare(again, again.root());
    if (rerun.resolved_yaml != run.resolved_yaml) {
      std::fprintf(stderr, "resolved scenario changed on re-reading:\n%s\n---\n%s\n", run.resolved_yaml.c_str(),
                   rerun.resolved_yaml.c_str());
      std::abort();
    }
    ftcsim::Model plan = run.model;
    if (plan.steps > kMaxFuzzSteps) {
      plan.steps = kMaxFuzzSteps;
      plan.k_steady_begin = std::min(plan.k_steady_begin, plan.steps);
    }
    const ftcsim::RunResult r = ftcsim::simulate(plan);
    if (r.status == ftcsim::RunStatus::ok && !(r.metrics.rms.allFinite() && r.metrics.mean.allFinite())) {
      std::fprintf(stderr, "a run reported ok with non-finite metrics\n");
      std::abort();
    }
  } catch (const ftcsim::io::InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}
